//! Shared fixtures: a solved database written to a temporary file and
//! loaded through the C API, and random situations.

#![allow(dead_code, missing_docs, clippy::unwrap_used, clippy::expect_used)]

use std::ffi::{CStr, CString};
use std::path::PathBuf;
use std::ptr;

use omnicap::*;
use omnicap_core::{Config, Problem, Solve};

/// A database of the nao-paper preset at grid `m`, saved to a file unique
/// to this process and test.
pub fn database_file(m: u32, tag: &str) -> PathBuf {
    let mut config = Config::nao_paper();
    config.analysis.grid = m;
    config_database_file(config, tag)
}

/// A database of `config`, saved to a file unique to this process and test.
pub fn config_database_file(config: Config, tag: &str) -> PathBuf {
    let m = config.analysis.grid;
    let problem = Problem::new(&config).unwrap();
    let basin = Solve::new(&problem).run().unwrap();
    let db = omnicap_io::Database::new(config, basin).unwrap();
    let path = std::env::temp_dir().join(format!(
        "omnicap-capi-test-{}-{tag}-m{m}.ocdb",
        std::process::id()
    ));
    db.save(&path).unwrap();
    path
}

pub fn c_path(path: &std::path::Path) -> CString {
    CString::new(path.to_str().unwrap()).unwrap()
}

/// Loads a database through the C API.
pub fn load(path: &std::path::Path) -> *mut omnicap_database {
    let mut db = ptr::null_mut();
    // SAFETY: a valid C string and out pointer.
    let status = unsafe { omnicap_database_load(c_path(path).as_ptr(), &mut db) };
    assert_eq!(status, omnicap_status::OMNICAP_OK, "{}", last_error());
    assert!(!db.is_null());
    db
}

/// A controller through the C API (the database is freed right away: the
/// controller owns its copy).
pub fn controller(m: u32, options: Option<omnicap_controller_options>) -> *mut omnicap_controller {
    let path = database_file(m, "ctl");
    let db = load(&path);
    let _ = std::fs::remove_file(&path);
    let mut ctl = ptr::null_mut();
    let options_ptr = options.as_ref().map_or(ptr::null(), |o| o as *const _);
    // SAFETY: live database, valid or NULL options, valid out pointer.
    let status = unsafe { omnicap_controller_new(db, options_ptr, &mut ctl) };
    // SAFETY: allocated above, freed once.
    unsafe { omnicap_database_free(db) };
    assert_eq!(status, omnicap_status::OMNICAP_OK, "{}", last_error());
    ctl
}

pub fn last_error() -> String {
    // SAFETY: never NULL, NUL-terminated.
    unsafe { CStr::from_ptr(omnicap_last_error_message()) }
        .to_string_lossy()
        .into_owned()
}

pub fn fig6() -> omnicap_situation {
    omnicap_situation {
        com: [0.0, 0.0],
        com_vel: [-0.26, -0.14],
        support_side: omnicap_side::OMNICAP_SIDE_RIGHT,
        support_pos: [0.0, 0.0],
        swing: [0.0, 0.10],
        reference: [0.0, 0.10],
    }
}

/// A pseudo-random situation around a support foot (both sides, ICPs from
/// balanced to hopeless).
pub fn random_situation(rng: &mut impl rand::Rng) -> omnicap_situation {
    let left = rng.gen_bool(0.5);
    let sgn = if left { -1.0 } else { 1.0 };
    let support = [rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0)];
    let r_sw = rng.gen_range(0.09..0.22);
    let t_sw: f64 = rng.gen_range(0.35..2.79);
    let r_cp = rng.gen_range(0.0..0.25);
    let t_cp: f64 = rng.gen_range(0.0..std::f64::consts::TAU);
    let omega0 = (9.81f64 / 0.3).sqrt();
    let com_off = [rng.gen_range(-0.03..0.03), rng.gen_range(-0.03..0.03)];
    let icp = [r_cp * t_cp.cos(), r_cp * t_cp.sin()];
    let reference = [rng.gen_range(-0.2..0.2), rng.gen_range(0.0..0.2)];
    omnicap_situation {
        com: [support[0] + com_off[0], support[1] + sgn * com_off[1]],
        com_vel: [
            (icp[0] - com_off[0]) * omega0,
            sgn * (icp[1] - com_off[1]) * omega0,
        ],
        support_side: if left {
            omnicap_side::OMNICAP_SIDE_LEFT
        } else {
            omnicap_side::OMNICAP_SIDE_RIGHT
        },
        support_pos: support,
        swing: [
            support[0] + r_sw * t_sw.cos(),
            support[1] + sgn * r_sw * t_sw.sin(),
        ],
        reference: [support[0] + reference[0], support[1] + sgn * reference[1]],
    }
}

/// Uninitialised storage for a decision with only `struct_size` set (what
/// `OMNICAP_DECISION_INIT` does in C, less the zeroing).
pub fn sized_out() -> std::mem::MaybeUninit<omnicap_decision> {
    let mut d = std::mem::MaybeUninit::<omnicap_decision>::uninit();
    // SAFETY: writes one field of the (uninitialised) struct in place.
    unsafe { (&raw mut (*d.as_mut_ptr()).struct_size).write(OMNICAP_DECISION_MIN_SIZE) };
    d
}

/// Calls decide and returns status and decision.
pub fn decide(
    ctl: *const omnicap_controller,
    s: &omnicap_situation,
) -> (omnicap_status, omnicap_decision) {
    let mut d = sized_out();
    // SAFETY: live controller, valid situation, writable out.
    let status = unsafe { omnicap_controller_decide(ctl, s, d.as_mut_ptr()) };
    // SAFETY: decide writes *out on every path with a non-NULL out.
    (status, unsafe { d.assume_init() })
}
