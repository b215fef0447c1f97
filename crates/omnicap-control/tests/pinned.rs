//! Pins of the M = 20 preset's level tables and of a set of controller
//! decisions: a refactoring that changes a single table byte or a single
//! decision fails here. The hashes were recorded from the code before the
//! solver's and controller's refactorings; change them only with a change of behaviour that
//! is meant (and say so in the commit).

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{controller, random_situation, solved};
use omnicap_control::{Decision, Lookup, OutcomeKind, Side};
use omnicap_core::{Config, Problem, Solve, ZeroStep};
use rand::SeedableRng;

/// FNV-1a, 64 bits.
fn fnv(bytes: impl IntoIterator<Item = u8>) -> u64 {
    bytes.into_iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

fn decision_bytes(d: &Decision) -> Vec<u8> {
    let mut v = vec![match d.outcome.kind() {
        OutcomeKind::Balanced => 0u8,
        OutcomeKind::Step => 1,
        OutcomeKind::NotCapturable => 2,
        OutcomeKind::InvalidInput => 3,
    }];
    v.push(d.steps().unwrap_or(254));
    v.extend((d.candidate().map_or(u64::MAX, |k| k as u64)).to_le_bytes());
    for x in d.landing_world().unwrap_or([f64::NAN; 2]) {
        v.extend(x.to_bits().to_le_bytes());
    }
    v.extend(
        d.step_duration_s()
            .unwrap_or(f64::NAN)
            .to_bits()
            .to_le_bytes(),
    );
    v.push(d.input_level());
    v
}

#[test]
fn m20_disk_level_table_is_pinned() {
    let (_, levels) = solved(20);
    assert_eq!(levels.len(), 194_481);
    assert_eq!(fnv(levels.iter().copied()), DISK_TABLE);
}

#[test]
fn m20_capsule_level_table_is_pinned() {
    let mut c = Config::nao_paper();
    c.analysis.zero_step = ZeroStep::Capsule;
    let p = Problem::new(&c).unwrap();
    let levels = Solve::new(&p).run().unwrap().into_levels();
    assert_eq!(fnv(levels.iter().copied()), CAPSULE_TABLE);
}

#[test]
fn m20_decisions_are_pinned() {
    let mut got = Vec::new();
    for (lookup, refine) in [
        (Lookup::Exact, 1),
        (Lookup::NearestGrid, 1),
        (Lookup::Exact, 2),
    ] {
        let ctl = controller(20, lookup, refine);
        let mut rng = rand::rngs::SmallRng::seed_from_u64(2026);
        let mut bytes = Vec::new();
        let mut kinds = [0usize; 4];
        for i in 0..400 {
            let side = if i % 2 == 0 { Side::Right } else { Side::Left };
            let mut s = random_situation(&mut rng, side);
            if i % 5 == 0 {
                s.com_vel_world[0] *= 4.0; // some not capturable
            }
            let d = ctl.decide(&s);
            let b = decision_bytes(&d);
            kinds[b[0] as usize] += 1;
            bytes.extend(b);
        }
        assert!(kinds[0] > 0 && kinds[1] > 0 && kinds[2] > 0, "{kinds:?}");
        got.push(fnv(bytes));
    }
    assert_eq!(got, DECISIONS);
}

const DISK_TABLE: u64 = 3_187_363_852_079_230_827;
/// Changed on purpose once (the capsule zero-step test is
/// evaluated in the old support frame, where r_cp = w is exact); before it:
/// 9_243_984_729_758_007_360.
const CAPSULE_TABLE: u64 = 4_384_071_115_612_293_258;
const DECISIONS: [u64; 3] = [
    5_632_785_166_793_396_891,
    10_552_318_540_261_103_697,
    11_720_413_476_600_500_214,
];
