//! Shared fixtures: solved presets, built once per test binary.

#![allow(dead_code, missing_docs, clippy::unwrap_used, clippy::expect_used)]

use std::sync::OnceLock;

use omnicap_control::{Controller, ControllerOptions, Lookup, Side, Situation};
use omnicap_core::{Config, Problem, Solve};

type Solved = Vec<(u32, Problem, Vec<u8>)>;

pub fn solved(m: u32) -> (Problem, Vec<u8>) {
    static CACHE: OnceLock<std::sync::Mutex<Solved>> = OnceLock::new();
    let cache = CACHE.get_or_init(Default::default);
    let mut guard = cache.lock().unwrap();
    if let Some((_, p, l)) = guard.iter().find(|(mm, _, _)| *mm == m) {
        return (p.clone(), l.clone());
    }
    let mut c = Config::nao_paper();
    c.analysis.grid = m;
    let p = Problem::new(&c).unwrap();
    let basin = Solve::new(&p).run().unwrap();
    guard.push((m, p.clone(), basin.levels().to_vec()));
    (p, basin.into_levels())
}

pub fn controller(m: u32, lookup: Lookup, refine: u32) -> Controller {
    let (p, l) = solved(m);
    Controller::new(p, l, ControllerOptions { lookup, refine }).unwrap()
}

/// The paper's Fig. 6 situation (model.md section 9).
pub fn fig6() -> Situation {
    Situation {
        com_world: [0.0, 0.0].into(),
        com_vel_world: [-0.260, -0.140].into(),
        support_side: Side::Right,
        support_world: [0.0, 0.0].into(),
        swing_world: [0.0, 0.10].into(),
        reference_world: [0.0, 0.10].into(),
    }
}

/// A deterministic pseudo-random situation around a support foot.
pub fn random_situation(rng: &mut impl rand::Rng, side: Side) -> Situation {
    let support = [rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0)];
    let sgn = if side == Side::Right { 1.0 } else { -1.0 };
    let r_sw = rng.gen_range(0.09..0.22);
    let t_sw: f64 = rng.gen_range(0.35..2.79);
    let r_cp = rng.gen_range(0.0..0.2);
    let t_cp: f64 = rng.gen_range(0.0..std::f64::consts::TAU);
    let com_off = [rng.gen_range(-0.03..0.03), rng.gen_range(-0.03..0.03)];
    let omega0 = (9.81f64 / 0.3).sqrt();
    let icp = [r_cp * t_cp.cos(), r_cp * t_cp.sin()];
    Situation {
        com_world: [support[0] + com_off[0], support[1] + sgn * com_off[1]].into(),
        com_vel_world: [
            (icp[0] - com_off[0]) * omega0,
            sgn * (icp[1] - com_off[1]) * omega0,
        ]
        .into(),
        support_side: side,
        support_world: support.into(),
        swing_world: [
            support[0] + r_sw * t_sw.cos(),
            support[1] + sgn * r_sw * t_sw.sin(),
        ]
        .into(),
        reference_world: [
            support[0] + rng.gen_range(-0.1..0.1),
            support[1] + sgn * rng.gen_range(0.05..0.25),
        ]
        .into(),
    }
}
