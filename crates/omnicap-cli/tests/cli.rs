//! The `omnicap` binary from the outside: error messages, refusals and
//! warnings a user sees.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;
use common::*;
use std::process::Command;

#[test]
fn every_cause_is_printed_once() {
    let o = omnicap(&["info", "/nonexistent/x.ocdb"]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert_eq!(e.matches("No such file or directory").count(), 1, "{e}");
    assert_eq!(e.matches("/nonexistent/x.ocdb").count(), 1, "{e}");
}

#[test]
fn a_different_configuration_is_not_overwritten_without_force() {
    let d = dir("force");
    let db = compute_small(&d, "4");
    let before = std::fs::read(&db).unwrap();
    // same configuration: recomputing in place is fine
    let o = omnicap(&["compute", "--grid", "4", "--out", s(&db)]);
    assert!(o.status.success(), "{}", stderr(&o));
    // a different one is refused, naming the file and the difference
    let o = omnicap(&["compute", "--grid", "5", "--out", s(&db)]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains(s(&db)) && e.contains("analysis.grid") && e.contains("--force"),
        "{e}"
    );
    assert_eq!(std::fs::read(&db).unwrap(), before);
    // something that is not a database is refused too
    let other = d.join("notes.txt");
    std::fs::write(&other, "my notes").unwrap();
    let o = omnicap(&["compute", "--grid", "4", "--out", s(&other)]);
    assert!(!o.status.success());
    assert_eq!(std::fs::read_to_string(&other).unwrap(), "my notes");
    // --force replaces
    let o = omnicap(&["compute", "--grid", "5", "--out", s(&db), "--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_ne!(std::fs::read(&db).unwrap(), before);
    std::fs::remove_dir_all(&d).unwrap();
}

#[cfg(target_os = "linux")]
#[test]
fn text_into_a_full_stdout_is_an_error_not_a_panic() {
    let d = dir("full");
    let db = compute_small(&d, "4");
    for args in [
        vec!["config"],
        vec!["info", s(&db)],
        vec!["info", s(&db), "--json"],
        vec!["conventional", "--tau-s", "0.1", "--icp", "0.064,72"],
        vec!["compare", "--db", s(&db)],
    ] {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_omnicap"))
            .args(&args)
            .stdout(full)
            .output()
            .unwrap();
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {e}");
        assert!(!e.contains("panicked"), "{args:?}: {e}");
        assert!(e.contains("writing to standard output"), "{args:?}: {e}");
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn an_empty_basin_warns_in_text_and_json() {
    let d = dir("empty");
    let db = d.join("g2.ocdb");
    let o = omnicap(&["compute", "--grid", "2", "--out", s(&db)]);
    assert!(o.status.success());
    assert!(stderr(&o).contains("the basin is empty"), "{}", stderr(&o));
    let o = omnicap(&["info", s(&db)]);
    assert!(stderr(&o).contains("the basin is empty"));
    assert!(stdout(&o).contains("no capturable states"));
    let o = omnicap(&["info", s(&db), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["warnings"].as_array().unwrap().len(), 1);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn robot_flags_with_db_are_rejected() {
    let d = dir("dbflags");
    let db = compute_small(&d, "4");
    for extra in [["--grid", "10"], ["--zero-step", "capsule"]] {
        let mut args = vec![
            "query",
            "--db",
            s(&db),
            "--com",
            "0,0",
            "--com-vel",
            "0,0",
            "--support",
            "right",
            "--support-pos",
            "0,0",
            "--swing",
            "0,0.1",
            "--reference",
            "0,0.1",
        ];
        args.extend(extra);
        let o = omnicap(&args);
        assert!(!o.status.success());
        assert!(stderr(&o).contains(extra[0]), "{}", stderr(&o));
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn negative_numbers_are_values() {
    let o = omnicap(&["conventional", "--tau-s", "-1"]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(!e.contains("unexpected argument"), "{e}");
    assert!(e.contains("tau_s") && e.contains("-1"), "{e}");
    let o = omnicap(&["compute", "--grid", "-3"]);
    let e = stderr(&o);
    assert!(
        !e.contains("unexpected argument") && e.contains("-3"),
        "{e}"
    );
}

#[test]
fn zero_threads_are_refused_the_same_everywhere() {
    for args in [
        vec!["compute", "--threads", "0"],
        vec!["sweep", "--threads", "0"],
        vec!["predict-check", "--threads", "0"],
        vec!["bench", "solve", "--threads", "0"],
    ] {
        let o = omnicap(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(
            stderr(&o).contains("must be at least 1"),
            "{args:?}: {}",
            stderr(&o)
        );
    }
}

#[test]
fn logs_into_a_pipe_carry_no_colour_codes() {
    let d = dir("ansi");
    let db = d.join("m4.ocdb");
    let o = omnicap(&["-v", "compute", "--grid", "4", "--out", s(&db)]);
    assert!(o.status.success());
    let e = stderr(&o);
    // the CLI's form of log lines: `info: ...`, no timestamp
    assert!(e.lines().any(|l| l.starts_with("info: ")), "{e}");
    assert!(!e.contains("INFO"), "{e}");
    assert!(!e.contains('\u{1b}'), "{e:?}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn info_shows_angles_in_degrees() {
    let d = dir("deg");
    let db = compute_small(&d, "4");
    let t = stdout(&omnicap(&["info", s(&db)]));
    assert!(
        t.contains("theta_cp_deg") && t.contains("360.0000] deg"),
        "{t}"
    );
    assert!(!t.contains("6.283"), "{t}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn too_large_a_solve_is_refused_with_its_estimate() {
    let o = omnicap(&["compute", "--grid", "40", "--max-memory", "1M"]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("M = 40") && e.contains("estimated") && e.contains("--max-memory"),
        "{e}"
    );
}

#[test]
fn export_npz_and_npy() {
    let d = dir("npz");
    let db = compute_small(&d, "4");
    let npz = d.join("l.npz");
    let npy = d.join("l.npy");
    let o = omnicap(&["export", s(&db), "--npz", s(&npz), "--npy", s(&npy)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let z = std::fs::read(&npz).unwrap();
    assert_eq!(&z[..4], b"PK\x03\x04");
    assert!(std::fs::read(&npy).unwrap().starts_with(b"\x93NUMPY"));
    // into a directory: refused, nothing left behind
    let sub = d.join("sub");
    std::fs::create_dir(&sub).unwrap();
    let o = omnicap(&["export", s(&db), "--npz", s(&sub)]);
    assert!(!o.status.success());
    let mut names: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names, ["l.npy", "l.npz", "m4.ocdb", "sub"]);
    // nothing to export
    assert!(!omnicap(&["export", s(&db)]).status.success());
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn simulate_rejects_bad_scenarios_with_the_field() {
    let d = dir("scen");
    let db = compute_small(&d, "6");
    let head = "[initial]\nsupport = \"right\"\n";
    for (body, want) in [
        (
            "support_foot_m = [0, 0, 5]\nswing_foot_m = [0.0, 0.1]\n",
            "two numbers",
        ),
        (
            "support_foot_m = [0.0, 0.0]\nswing_foot_m = [0.0, 0.0]\n",
            "overlap",
        ),
        (
            "support_foot_m = [0.0, 0.0]\nswing_foot_m = [0.0, 0.1]\n[sim]\ncontrol_period_s = 1e-9\n",
            "sim.control_period_s",
        ),
        (
            "support_foot_m = [0.0, 0.0]\nswing_foot_m = [0.0, 0.1]\n[[impulse]]\ntime_s = 10.0\ndelta_velocity_mps = [0.1, 0.0]\n",
            "never act",
        ),
    ] {
        let f = d.join("s.toml");
        std::fs::write(&f, format!("{head}{body}")).unwrap();
        let o = omnicap(&["simulate", "--db", s(&db), "--scenario", s(&f)]);
        assert!(!o.status.success(), "{body}");
        assert!(stderr(&o).contains(want), "{body}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"));
    }
    let f = d.join("far.toml");
    std::fs::write(
        &f,
        format!("{head}support_foot_m = [0.0, 0.0]\nswing_foot_m = [0.0, 3.0]\n"),
    )
    .unwrap();
    let o = omnicap(&["simulate", "--db", s(&db), "--scenario", s(&f)]);
    assert!(
        stderr(&o).contains("warning: initial.swing_foot_m"),
        "{}",
        stderr(&o)
    );
    assert!(!stdout(&o).contains("Some("), "{}", stdout(&o));
    std::fs::remove_dir_all(&d).unwrap();
}

/// The `.npz` export opens in NumPy (when a Python with NumPy is at hand:
/// `$OMNICAP_PYTHON`, else `python3`; skipped otherwise).
#[test]
fn npz_loads_in_numpy_when_available() {
    let python = std::env::var("OMNICAP_PYTHON").unwrap_or_else(|_| "python3".into());
    let has_numpy = Command::new(&python)
        .args(["-c", "import numpy"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !has_numpy {
        eprintln!("skipped: no NumPy for {python}");
        return;
    }
    let d = dir("numpy");
    let db = compute_small(&d, "6");
    let npz = d.join("l.npz");
    assert!(
        omnicap(&["export", s(&db), "--npz", s(&npz)])
            .status
            .success()
    );
    let script = format!(
        "import numpy as np, math\nz = np.load({:?})\nassert z['levels'].shape == (7,)*4 and z['levels'].dtype == np.uint8\nassert z['theta_cp_rad'][0] == 0 and abs(z['theta_cp_rad'][-1] - 2*math.pi) < 1e-12\nassert (z['levels'][:, 0] == z['levels'][:, -1]).all()\nprint(sorted(z.files))",
        s(&npz)
    );
    let o = Command::new(&python)
        .args(["-c", &script])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("theta_sw_rad"));
    std::fs::remove_dir_all(&d).unwrap();
}

/// `--refine` is range-checked by `ControllerOptions::validate` alone, the
/// same for every command and every value: `plot region` used
/// to skip the check for `--refine 0` and draw the unrefined grid.
#[test]
fn refine_is_refused_by_the_controllers_validation_everywhere() {
    let d = dir("refine");
    let db = compute_small(&d, "4");
    let png = d.join("r.png");
    for refine in ["0", "17"] {
        for args in [
            vec![
                "query",
                "--com",
                "0,0",
                "--com-vel",
                "0.1,0",
                "--support",
                "right",
                "--support-pos",
                "0,0",
                "--swing",
                "0,0.1",
                "--reference",
                "0,0.1",
            ],
            vec![
                "plot",
                "region",
                "--state",
                "0.05,10,0.09,70",
                "--out",
                s(&png),
            ],
            vec!["predict-check", "--samples", "1"],
        ] {
            let mut argv = args.clone();
            argv.extend(["--db", s(&db), "--refine", refine]);
            let o = omnicap(&argv);
            assert!(!o.status.success(), "{argv:?}");
            let e = stderr(&o);
            assert!(
                e.contains("`refine`") && e.contains("1..=16"),
                "{argv:?}: {e}"
            );
        }
    }
    assert!(!png.exists());
}

/// `while hi - lo > tol` never ended for a tolerance no
/// float reaches; the tolerance is bounded (the bound in the error) before
/// anything is loaded or solved, for `sweep` and `compare-models` alike.
#[test]
fn a_sweep_tolerance_below_the_bound_is_refused_at_once() {
    let d = dir("tolerance");
    let out = d.join("cmp");
    for args in [
        vec!["sweep", "--tolerance", "1e-17"],
        vec![
            "compare-models",
            "--grid",
            "4",
            "--tolerance",
            "1e-17",
            "--out",
            s(&out),
        ],
    ] {
        let o = omnicap(&args);
        assert!(!o.status.success(), "{args:?}");
        let e = stderr(&o);
        assert!(
            e.contains("--tolerance") && e.contains("1e-6") && e.contains("1e-17"),
            "{args:?}: {e}"
        );
    }
    let o = omnicap(&["sweep", "--max-dv", "1e300"]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("--max-dv") && e.contains("100") && e.contains("1e300"),
        "{e}"
    );
}

/// `simulate --json` says whether the run ended at rest
/// and how fast the CoM still moved; captured implies at rest.
#[test]
fn simulate_reports_at_rest_and_the_final_com_speed() {
    let d = dir("at-rest");
    let db = compute_small(&d, "4");
    for controller in ["omnicap", "conventional", "one-step"] {
        let o = omnicap(&[
            "simulate",
            "--db",
            s(&db),
            "--controller",
            controller,
            "--json",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let at_rest = v["at_rest"].as_bool().unwrap();
        let speed = v["final_com_speed_mps"].as_f64().unwrap();
        assert!(speed.is_finite() && speed >= 0.0);
        if v["captured"].as_bool().unwrap() {
            assert!(at_rest && speed < 0.05 * (9.81f64 * 0.3).sqrt(), "{v}");
        }
    }
}

/// A database not cached yet is announced before it is solved (the first
/// `query` used to solve in silence), and a cache file it cannot use is a
/// `warning: ...` line, not a timestamped `WARN` log line; `--json` hides
/// the announcement.
#[test]
fn cache_misses_are_announced_and_cache_warnings_read_as_warnings() {
    let d = dir("cache-notes");
    let cache = d.join("cache");
    let query = |json: bool| {
        let mut args = vec![
            "query",
            "--grid",
            "4",
            "--com",
            "0,0",
            "--com-vel",
            "-0.26,-0.14",
            "--support",
            "right",
            "--support-pos",
            "0,0",
            "--swing",
            "0,0.1",
            "--reference",
            "0,0.1",
        ];
        if json {
            args.push("--json");
        }
        let o = command(&args)
            .env("OMNICAP_CACHE_DIR", &cache)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
        stderr(&o)
    };
    let e = query(false);
    assert!(
        e.lines()
            .any(|l| l.starts_with("nao-paper-m4-disk: not cached yet; solving it once")),
        "{e}"
    );
    // cached now: nothing to announce
    assert_eq!(query(false), "");
    let file = std::fs::read_dir(&cache)
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    std::fs::write(&file, b"not a database").unwrap();
    let e = query(true);
    let warning = e
        .lines()
        .find(|l| l.contains("cached database unusable"))
        .unwrap_or_else(|| panic!("{e}"));
    assert!(warning.starts_with("warning: "), "{e}");
    assert!(!e.contains("WARN") && !e.contains("not cached yet"), "{e}");
    std::fs::remove_dir_all(&d).unwrap();
}
