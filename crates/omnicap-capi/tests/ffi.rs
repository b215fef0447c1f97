//! The C API against the Rust controller: the Fig. 6 decision, parity on
//! random situations, every error kind, NULL and non-finite input, and
//! several threads on one controller.

#![allow(clippy::unwrap_used, clippy::expect_used)]
#![allow(unsafe_code)] // calling the C API

mod common;

use std::ffi::c_char;
use std::ptr;

use common::*;
use omnicap::omnicap_outcome::*;
use omnicap::omnicap_status::*;
use omnicap::*;
use omnicap_control::{Controller, ControllerOptions, Lookup, Side, Situation};
use rand::SeedableRng;

fn rust_situation(s: &omnicap_situation) -> Situation {
    Situation {
        com_world: s.com.into(),
        com_vel_world: s.com_vel.into(),
        support_side: match s.support_side {
            omnicap_side::OMNICAP_SIDE_RIGHT => Side::Right,
            omnicap_side::OMNICAP_SIDE_LEFT => Side::Left,
        },
        support_world: s.support_pos.into(),
        swing_world: s.swing.into(),
        reference_world: s.reference.into(),
    }
}

fn same_f64(a: f64, b: Option<f64>) -> bool {
    match b {
        Some(b) => a.to_bits() == b.to_bits(),
        None => a.is_nan(),
    }
}

/// Field for field: the C decision is the Rust decision.
fn assert_same(c: &omnicap_decision, r: &omnicap_control::Decision) {
    let outcome = match r.outcome.kind() {
        omnicap_control::OutcomeKind::Balanced => OMNICAP_OUTCOME_BALANCED,
        omnicap_control::OutcomeKind::Step => OMNICAP_OUTCOME_STEP,
        omnicap_control::OutcomeKind::NotCapturable => OMNICAP_OUTCOME_NOT_CAPTURABLE,
        omnicap_control::OutcomeKind::InvalidInput => OMNICAP_OUTCOME_INVALID,
    };
    assert_eq!(c.outcome, outcome, "{c:?} vs {r:?}");
    assert_eq!(
        c.capturable,
        matches!(c.outcome, OMNICAP_OUTCOME_BALANCED | OMNICAP_OUTCOME_STEP)
    );
    assert_eq!(c.steps, r.steps().map_or(-1, i32::from), "{c:?} vs {r:?}");
    for k in 0..2 {
        assert!(same_f64(c.landing[k], r.landing_world().map(|l| l[k])));
        assert!(same_f64(c.icp[k], r.icp_world.map(|p| p[k])));
    }
    assert!(same_f64(c.step_duration_s, r.step_duration_s()));
    assert!(same_f64(
        c.landing_support_polar[0],
        r.landing_support().map(|u| u.r)
    ));
    assert!(same_f64(c.state[0], Some(r.state.icp.r)));
    assert!(same_f64(c.state[3], Some(r.state.swing.theta)));
    assert_eq!(c.input_level, u32::from(r.input_level()));
    assert_eq!(
        c.cop_choice,
        r.landing()
            .map_or(-1, |l| i32::try_from(l.cop_choice).unwrap())
    );
    for k in 0..2 {
        assert!(same_f64(c.cop[k], r.cop_world().map(|p| p[k])));
    }
    assert!(same_f64(c.double_support_s, r.double_support_s()));
    assert_eq!(c.struct_size, OMNICAP_DECISION_MIN_SIZE);
}

fn assert_invalid(d: &omnicap_decision) {
    assert_eq!(d.outcome, OMNICAP_OUTCOME_INVALID);
    assert!(!d.capturable);
    assert_eq!(d.steps, -1);
    assert!(d.landing.iter().all(|v| v.is_nan()));
    assert_eq!(d.cop_choice, -1);
    assert!(d.cop.iter().all(|v| v.is_nan()));
    assert!(d.double_support_s.is_nan());
}

#[test]
fn fig6_needs_two_steps_as_in_rust() {
    let path = database_file(20, "fig6");
    let ctl = controller(20, None);
    let (status, d) = decide(ctl, &fig6());
    assert_eq!(status, OMNICAP_OK);
    assert_eq!(d.outcome, OMNICAP_OUTCOME_STEP);
    assert!(d.capturable);
    assert_eq!(d.steps, 2, "{d:?}");
    assert!(d.landing[0] < 0.0, "{d:?}");
    let db = omnicap_io::Database::load(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    let rust = Controller::new(
        db.problem().unwrap(),
        db.levels().to_vec(),
        ControllerOptions::default(),
    )
    .unwrap();
    assert_same(&d, &rust.decide(&rust_situation(&fig6())));
    // SAFETY: created above, freed once.
    unsafe { omnicap_controller_free(ctl) };
}

#[test]
fn random_situations_equal_the_rust_controller() {
    let path = database_file(10, "parity");
    let db = omnicap_io::Database::load(&path).unwrap();
    let c_db = load(&path);
    let _ = std::fs::remove_file(&path);
    let mut seen = [0usize; 4];
    for (lookup, c_lookup, refine) in [
        (Lookup::Exact, omnicap_lookup::OMNICAP_LOOKUP_EXACT, 1),
        (
            Lookup::NearestGrid,
            omnicap_lookup::OMNICAP_LOOKUP_NEAREST_GRID,
            1,
        ),
        (Lookup::Exact, omnicap_lookup::OMNICAP_LOOKUP_EXACT, 2),
    ] {
        let rust = Controller::new(
            db.problem().unwrap(),
            db.levels().to_vec(),
            ControllerOptions { lookup, refine },
        )
        .unwrap();
        let options = omnicap_controller_options {
            lookup: c_lookup,
            refine,
        };
        let mut ctl = ptr::null_mut();
        // SAFETY: live database, valid options and out.
        let status = unsafe { omnicap_controller_new(c_db, &options, &mut ctl) };
        assert_eq!(status, OMNICAP_OK, "{}", last_error());
        let mut rng = rand::rngs::SmallRng::seed_from_u64(8);
        for _ in 0..400 {
            let s = random_situation(&mut rng);
            let (status, d) = decide(ctl, &s);
            assert_eq!(status, OMNICAP_OK);
            assert_same(&d, &rust.decide(&rust_situation(&s)));
            seen[d.outcome as usize] += 1;
        }
        // SAFETY: created above, freed once.
        unsafe { omnicap_controller_free(ctl) };
    }
    // the sample covers balanced, step and not-capturable decisions
    assert!(seen[1] > 0 && seen[2] > 0 && seen[3] > 0, "{seen:?}");
    // SAFETY: loaded above, freed once.
    unsafe { omnicap_database_free(c_db) };
}

/// The extended model (E1 CoP choices, E2 double support) through the C
/// API: the CoP, its choice and T_ds are the Rust controller's, and some
/// decisions hold a CoP other than the paper's.
#[test]
fn extended_model_decisions_equal_the_rust_controller() {
    let mut config = omnicap_core::Config::nao_paper();
    config.analysis.grid = 6;
    config.analysis.zero_step = omnicap_core::ZeroStep::Capsule;
    config.analysis.cop.rings = 2;
    config.analysis.cop.directions = 4;
    config.robot.double_support_s = 0.05;
    let path = config_database_file(config, "extended");
    let db = omnicap_io::Database::load(&path).unwrap();
    let c_db = load(&path);
    let _ = std::fs::remove_file(&path);
    let rust = Controller::new(
        db.problem().unwrap(),
        db.levels().to_vec(),
        ControllerOptions::default(),
    )
    .unwrap();
    let mut ctl = ptr::null_mut();
    // SAFETY: live database, default options, valid out.
    let status = unsafe { omnicap_controller_new(c_db, ptr::null(), &mut ctl) };
    assert_eq!(status, OMNICAP_OK, "{}", last_error());
    let mut rng = rand::rngs::SmallRng::seed_from_u64(10);
    let (mut steps, mut other_cop) = (0, 0);
    for _ in 0..400 {
        let s = random_situation(&mut rng);
        let (status, d) = decide(ctl, &s);
        assert_eq!(status, OMNICAP_OK);
        assert_same(&d, &rust.decide(&rust_situation(&s)));
        if d.outcome == OMNICAP_OUTCOME_STEP {
            steps += 1;
            assert_eq!(d.double_support_s, 0.05);
            other_cop += usize::from(d.cop_choice > 0);
        }
    }
    assert!(
        steps > 0 && other_cop > 0,
        "{steps} steps, {other_cop} off the paper's CoP"
    );
    // SAFETY: created above, each freed once.
    unsafe {
        omnicap_controller_free(ctl);
        omnicap_database_free(c_db);
    }
}

/// The paper's model reports its CoP too: choice 0, inside the support
/// foot on the ICP's side, and no double support.
#[test]
fn paper_model_reports_the_paper_cop() {
    let ctl = controller(10, None);
    let (status, d) = decide(ctl, &fig6());
    assert_eq!(status, OMNICAP_OK);
    assert_eq!(d.cop_choice, 0);
    assert_eq!(d.double_support_s, 0.0);
    let r = d.cop[0].hypot(d.cop[1]);
    assert!((r - 0.04).abs() < 1e-12, "{d:?}");
    // towards the ICP
    assert!(d.cop[0] * d.icp[0] + d.cop[1] * d.icp[1] > 0.0, "{d:?}");
    // SAFETY: created above, freed once.
    unsafe { omnicap_controller_free(ctl) };
}

/// The decision is versioned by size: an unset (or pre-versioning)
/// `struct_size` is refused and nothing is written; a caller whose struct
/// is longer (a newer header) gets the library's fields only, with
/// `struct_size` saying how many bytes were written.
#[test]
fn decision_struct_size_is_checked_and_respected() {
    let ctl = controller(6, None);
    // struct_size 0 (a caller that never set it): refused, bytes untouched
    let mut bytes = [0xA5u8; 256];
    bytes[..4].copy_from_slice(&0u32.to_ne_bytes());
    let before = bytes;
    // SAFETY: 256 writable bytes, aligned enough for unaligned access.
    let status = unsafe { omnicap_controller_decide(ctl, &fig6(), bytes.as_mut_ptr().cast()) };
    assert_eq!(status, OMNICAP_INVALID_ARGUMENT);
    assert!(last_error().contains("struct_size"), "{}", last_error());
    assert_eq!(bytes, before);
    // one byte short of the smallest versioned struct: refused too
    bytes[..4].copy_from_slice(&(OMNICAP_DECISION_MIN_SIZE - 1).to_ne_bytes());
    let before = bytes;
    // SAFETY: as above.
    let status = unsafe { omnicap_controller_decide(ctl, &fig6(), bytes.as_mut_ptr().cast()) };
    assert_eq!(status, OMNICAP_INVALID_ARGUMENT);
    assert_eq!(bytes, before);

    // a "newer" caller: the decision followed by a field this library
    // does not know
    #[repr(C)]
    struct Newer {
        d: omnicap_decision,
        extra: f64,
    }
    let mut newer = std::mem::MaybeUninit::<Newer>::uninit();
    // SAFETY: writes two fields of the uninitialised struct in place.
    unsafe {
        let p = newer.as_mut_ptr();
        (&raw mut (*p).d.struct_size).write(size_of::<Newer>() as u32);
        (&raw mut (*p).extra).write(-7.5);
    }
    // SAFETY: the struct is writable for struct_size bytes.
    let status = unsafe { omnicap_controller_decide(ctl, &fig6(), newer.as_mut_ptr().cast()) };
    assert_eq!(status, OMNICAP_OK);
    // SAFETY: the library wrote the decision; `extra` was written above.
    let newer = unsafe { newer.assume_init() };
    assert_eq!(newer.d.struct_size, OMNICAP_DECISION_MIN_SIZE);
    assert_eq!(newer.extra, -7.5);
    assert_eq!(newer.d, decide(ctl, &fig6()).1);
    assert_ne!(newer.d.outcome, OMNICAP_OUTCOME_INVALID);
    // SAFETY: created above, freed once.
    unsafe { omnicap_controller_free(ctl) };
}

#[test]
fn null_pointers_are_errors() {
    let mut db = ptr::null_mut();
    // SAFETY: NULL path, valid out.
    assert_eq!(
        unsafe { omnicap_database_load(ptr::null(), &mut db) },
        OMNICAP_NULL_POINTER
    );
    assert!(db.is_null());
    assert!(last_error().contains("path is NULL"), "{}", last_error());
    // SAFETY: valid path, NULL out.
    assert_eq!(
        unsafe { omnicap_database_load(c"x.ocdb".as_ptr(), ptr::null_mut()) },
        OMNICAP_NULL_POINTER
    );
    let mut ctl = ptr::dangling_mut::<omnicap_controller>(); // must be reset to NULL
    // SAFETY: NULL database, NULL options, valid out.
    assert_eq!(
        unsafe { omnicap_controller_new(ptr::null(), ptr::null(), &mut ctl) },
        OMNICAP_NULL_POINTER
    );
    assert!(ctl.is_null());
    assert!(last_error().contains("database is NULL"));

    let (status, d) = decide(ptr::null(), &fig6());
    assert_eq!(status, OMNICAP_NULL_POINTER);
    assert_invalid(&d);
    assert!(last_error().contains("controller is NULL"));

    let ctl = controller(6, None);
    let mut d = sized_out();
    // SAFETY: live controller, NULL situation, writable out.
    let status = unsafe { omnicap_controller_decide(ctl, ptr::null(), d.as_mut_ptr()) };
    assert_eq!(status, OMNICAP_NULL_POINTER);
    // SAFETY: written on this path.
    assert_invalid(&unsafe { d.assume_init() });
    // SAFETY: live controller, valid situation, NULL out.
    let status = unsafe { omnicap_controller_decide(ctl, &fig6(), ptr::null_mut()) };
    assert_eq!(status, OMNICAP_NULL_POINTER);
    assert!(last_error().contains("out is NULL"));
    // SAFETY: freeing NULL is a no-op; ctl is freed once.
    unsafe {
        omnicap_database_free(ptr::null_mut());
        omnicap_controller_free(ptr::null_mut());
        omnicap_controller_free(ctl);
    }
}

#[test]
fn non_finite_input_is_invalid_and_names_the_field() {
    let ctl = controller(6, None);
    type Field = fn(&mut omnicap_situation) -> &mut [f64; 2];
    let fields: [(&str, Field); 5] = [
        ("com", |s| &mut s.com),
        ("com_vel", |s| &mut s.com_vel),
        ("support_pos", |s| &mut s.support_pos),
        ("swing", |s| &mut s.swing),
        ("reference", |s| &mut s.reference),
    ];
    for (name, field) in fields {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for k in 0..2 {
                let mut s = fig6();
                field(&mut s)[k] = bad;
                let (status, d) = decide(ctl, &s);
                assert_eq!(status, OMNICAP_NON_FINITE_INPUT, "{name}[{k}] = {bad}");
                assert_invalid(&d);
                let message = last_error();
                assert!(
                    message.contains(&format!("situation->{name} is not finite")),
                    "{message}"
                );
            }
        }
    }
    // SAFETY: created above, freed once.
    unsafe { omnicap_controller_free(ctl) };
}

/// A finite position farther than 1e6 m from the world origin (the
/// controller's `MAX_WORLD_COORD_M`) has its own status, appended to the
/// enumeration, and a message naming the C field; velocities may be any
/// finite value.
#[test]
fn positions_beyond_1e6_m_have_their_own_status_and_name_the_field() {
    // the values C code already knows keep their numbers
    assert_eq!(OMNICAP_NON_FINITE_INPUT as u32, 3);
    assert_eq!(OMNICAP_INTERNAL_ERROR as u32, 15);
    assert_eq!(OMNICAP_POSITION_OUT_OF_RANGE as u32, 16);
    let ctl = controller(6, None);
    type Field = fn(&mut omnicap_situation) -> &mut [f64; 2];
    let fields: [(&str, Field); 4] = [
        ("com", |s| &mut s.com),
        ("support_pos", |s| &mut s.support_pos),
        ("swing", |s| &mut s.swing),
        ("reference", |s| &mut s.reference),
    ];
    for (name, field) in fields {
        for far in [1.000_001e6, -2e6, 1e300, f64::MAX] {
            for k in 0..2 {
                let mut s = fig6();
                field(&mut s)[k] = far;
                let (status, d) = decide(ctl, &s);
                assert_eq!(status, OMNICAP_POSITION_OUT_OF_RANGE, "{name}[{k}] = {far}");
                assert_invalid(&d);
                let message = last_error();
                assert!(
                    message.contains(&format!("situation->{name} ")) && message.contains("1e6 m"),
                    "{name}: {message}"
                );
            }
        }
        // at the bound: decided
        let mut s = fig6();
        field(&mut s)[0] = 1e6;
        let (status, _) = decide(ctl, &s);
        assert_eq!(status, OMNICAP_OK, "{name} at 1e6 m: {}", last_error());
    }
    // a finite velocity is never out of range
    let mut s = fig6();
    s.com_vel = [1e5, -1e5];
    let (status, _) = decide(ctl, &s);
    assert_eq!(status, OMNICAP_OK, "{}", last_error());
    // SAFETY: created above, freed once.
    unsafe { omnicap_controller_free(ctl) };
}

/// The C layout with the enumerations as integers, to pass values C code
/// could store but no Rust enum can hold.
#[repr(C)]
struct AnySituation {
    com: [f64; 2],
    com_vel: [f64; 2],
    support_side: u32,
    support_pos: [f64; 2],
    swing: [f64; 2],
    reference: [f64; 2],
}

#[test]
fn out_of_range_enumerations_are_rejected() {
    let ctl = controller(6, None);
    let s = fig6();
    let any = AnySituation {
        com: s.com,
        com_vel: s.com_vel,
        support_side: 2,
        support_pos: s.support_pos,
        swing: s.swing,
        reference: s.reference,
    };
    let mut d = sized_out();
    // SAFETY: same layout as omnicap_situation; the library reads the side as an integer.
    let status = unsafe {
        omnicap_controller_decide(ctl, (&any as *const AnySituation).cast(), d.as_mut_ptr())
    };
    assert_eq!(status, OMNICAP_INVALID_ARGUMENT);
    // SAFETY: written on this path.
    assert_invalid(&unsafe { d.assume_init() });
    assert!(last_error().contains("support_side"), "{}", last_error());

    let path = database_file(6, "enum");
    let db = load(&path);
    let _ = std::fs::remove_file(&path);
    let bad_lookup: [u32; 2] = [7, 1];
    let mut out = ptr::null_mut();
    // SAFETY: [u32; 2] has the layout of omnicap_controller_options.
    let status = unsafe { omnicap_controller_new(db, bad_lookup.as_ptr().cast(), &mut out) };
    assert_eq!(status, OMNICAP_INVALID_ARGUMENT);
    assert!(out.is_null());
    assert!(last_error().contains("options->lookup"), "{}", last_error());
    for refine in [0, 17] {
        let options = omnicap_controller_options {
            lookup: omnicap_lookup::OMNICAP_LOOKUP_EXACT,
            refine,
        };
        // SAFETY: live database, valid options and out.
        let status = unsafe { omnicap_controller_new(db, &options, &mut out) };
        assert_eq!(status, OMNICAP_INVALID_OPTION);
        assert!(out.is_null());
        assert!(last_error().contains("refine"), "{}", last_error());
    }
    // SAFETY: created above, freed once.
    unsafe {
        omnicap_database_free(db);
        omnicap_controller_free(ctl);
    }
}

fn load_status(bytes: &[u8], tag: &str) -> (omnicap_status, String) {
    let path = std::env::temp_dir().join(format!(
        "omnicap-capi-test-{}-bad-{tag}.ocdb",
        std::process::id()
    ));
    std::fs::write(&path, bytes).unwrap();
    let mut db = ptr::dangling_mut::<omnicap_database>(); // must be reset to NULL
    // SAFETY: valid path and out.
    let status = unsafe { omnicap_database_load(c_path(&path).as_ptr(), &mut db) };
    let _ = std::fs::remove_file(&path);
    if status == OMNICAP_OK {
        assert!(!db.is_null());
        // SAFETY: loaded above, freed once.
        unsafe { omnicap_database_free(db) };
    } else {
        assert!(db.is_null());
    }
    (status, last_error())
}

#[test]
fn each_database_error_kind_has_its_status() {
    let path = database_file(4, "kinds");
    let good = std::fs::read(&path).unwrap();
    let _ = std::fs::remove_file(&path);

    let missing = std::env::temp_dir().join("omnicap-capi-test-no-such-file.ocdb");
    let mut db = ptr::null_mut();
    // SAFETY: valid path and out.
    let status = unsafe { omnicap_database_load(c_path(&missing).as_ptr(), &mut db) };
    assert_eq!(status, OMNICAP_FILE_ERROR);
    let message = last_error();
    assert_eq!(message.matches("no-such-file").count(), 1, "{message}");
    // the OS's cause is in the message too
    assert!(message.contains("No such file"), "{message}");

    // A directory is not a regular file: a file error, not a database one.
    let dir = std::env::temp_dir();
    // SAFETY: valid path and out.
    let status = unsafe { omnicap_database_load(c_path(&dir).as_ptr(), &mut db) };
    assert_eq!(status, OMNICAP_FILE_ERROR);
    assert!(
        last_error().contains("not a regular file"),
        "{}",
        last_error()
    );

    let (status, message) = load_status(b"PK\x03\x04 a zip file, not ours", "magic");
    assert_eq!(status, OMNICAP_NOT_A_DATABASE, "{message}");
    assert!(
        message.contains("bad-magic.ocdb: not an omnicap database"),
        "{message}"
    );

    let mut newer = good.clone();
    newer[8..12].copy_from_slice(&99u32.to_le_bytes());
    assert_eq!(load_status(&newer, "new").0, OMNICAP_DATABASE_TOO_NEW);
    let mut older = good.clone();
    older[8..12].copy_from_slice(&0u32.to_le_bytes());
    assert_eq!(load_status(&older, "old").0, OMNICAP_DATABASE_TOO_OLD);

    let (status, message) = load_status(&good[..good.len() - 3], "short");
    assert_eq!(status, OMNICAP_DATABASE_TRUNCATED, "{message}");
    assert!(message.contains("truncated"), "{message}");

    let mut flipped = good.clone();
    let last = flipped.len() - 1;
    flipped[last] ^= 0x40;
    assert_eq!(load_status(&flipped, "crc").0, OMNICAP_DATABASE_CHECKSUM);

    let mut reserved = good.clone();
    reserved[16] = 1;
    let crc = crc32fast::hash(&reserved[..28]);
    reserved[28..32].copy_from_slice(&crc.to_le_bytes());
    assert_eq!(
        load_status(&reserved, "corrupt").0,
        OMNICAP_DATABASE_CORRUPT
    );

    // and the good bytes load
    assert_eq!(load_status(&good, "good").0, OMNICAP_OK);
}

#[test]
fn last_error_is_per_thread() {
    let mut db = ptr::null_mut();
    // SAFETY: NULL path, valid out.
    unsafe { omnicap_database_load(ptr::null(), &mut db) };
    assert!(last_error().contains("path is NULL"));
    let other = std::thread::spawn(last_error).join().unwrap();
    assert_eq!(other, "", "a fresh thread has no error");
    // a success leaves the message alone
    // SAFETY: a static string.
    assert!(!unsafe { std::ffi::CStr::from_ptr(omnicap_version()) }.is_empty());
    assert!(last_error().contains("path is NULL"));
}

#[test]
fn one_controller_serves_several_threads() {
    let ctl = controller(10, None);
    let mut rng = rand::rngs::SmallRng::seed_from_u64(21);
    let situations: Vec<omnicap_situation> =
        (0..2000).map(|_| random_situation(&mut rng)).collect();
    let serial: Vec<omnicap_decision> = situations.iter().map(|s| decide(ctl, s).1).collect();
    struct Shared(*const omnicap_controller);
    // SAFETY: the controller is immutable and its decide takes &self.
    unsafe impl Sync for Shared {}
    let shared = Shared(ctl);
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..4)
            .map(|t| {
                let (shared, situations, serial) = (&shared, &situations, &serial);
                scope.spawn(move || {
                    for round in 0..3 {
                        for j in 0..situations.len() {
                            // each thread starts at another place
                            let i = (j + 500 * t + 7 * round) % situations.len();
                            let (status, d) = decide(shared.0, &situations[i]);
                            assert_eq!(status, OMNICAP_OK);
                            let e = &serial[i];
                            assert_eq!((d.outcome, d.steps), (e.outcome, e.steps));
                            assert_eq!(d.landing.map(f64::to_bits), e.landing.map(f64::to_bits));
                        }
                    }
                })
            })
            .collect();
        for h in handles {
            h.join().unwrap();
        }
    });
    // SAFETY: created above, freed once, no thread uses it any more.
    unsafe { omnicap_controller_free(ctl) };
}

#[test]
fn version_is_a_c_string() {
    // SAFETY: a static NUL-terminated string.
    let v = unsafe { std::ffi::CStr::from_ptr(omnicap_version() as *const c_char) };
    assert_eq!(v.to_str().unwrap(), env!("CARGO_PKG_VERSION"));
}
