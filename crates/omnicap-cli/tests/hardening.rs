//! The `omnicap` binary under bad input: writes that must not
//! replace what is at the path, files that must not be read, bounds on
//! counts, and the messages a user sees.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;
use common::*;
use std::path::Path;
use std::process::Command;
use std::time::Duration;

#[cfg(unix)]
fn mkfifo(p: &Path) {
    assert!(Command::new("mkfifo").arg(p).status().unwrap().success());
}

/// Item 1: `compute --out --force`, `export --npy/--npz` and the figure
/// writers refuse a target that is not a regular file (here a FIFO and a
/// symbolic link) and leave it as it was.
#[cfg(unix)]
#[test]
fn writers_refuse_targets_that_are_not_regular_files() {
    use std::os::unix::fs::FileTypeExt;
    let d = dir("targets");
    let db = compute_small(&d, "4");
    let fifo = d.join("out.fifo");
    mkfifo(&fifo);
    let victim = d.join("victim.png");
    std::fs::write(&victim, b"keep").unwrap();
    let link = d.join("link.png");
    std::os::unix::fs::symlink(&victim, &link).unwrap();
    let fifo_png = d.join("fifo.png");
    mkfifo(&fifo_png);
    for (args, target) in [
        (
            vec!["compute", "--grid", "4", "--force", "--out", s(&fifo)],
            &fifo,
        ),
        (vec!["export", s(&db), "--npy", s(&fifo)], &fifo),
        (vec!["export", s(&db), "--npz", s(&link)], &link),
        (
            vec!["plot", "basin", "--db", s(&db), "--out", s(&link)],
            &link,
        ),
        (
            vec!["plot", "basin", "--db", s(&db), "--out", s(&fifo_png)],
            &fifo_png,
        ),
    ] {
        let o = omnicap_within(&args, Duration::from_secs(60))
            .unwrap_or_else(|| panic!("{args:?} hung on {}", target.display()));
        assert!(!o.status.success(), "{args:?}");
        let e = stderr(&o);
        assert!(
            e.contains(s(target)) && e.contains("is not a regular file"),
            "{args:?}: {e}"
        );
    }
    assert!(
        std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_fifo()
    );
    assert!(
        std::fs::symlink_metadata(&fifo_png)
            .unwrap()
            .file_type()
            .is_fifo()
    );
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(std::fs::read(&victim).unwrap(), b"keep");
    std::fs::remove_dir_all(&d).unwrap();
}

/// Item 13: `export` never replaces its own input, and two outputs on one
/// path are refused before anything is written.
#[test]
fn export_refuses_its_input_and_one_path_twice() {
    let d = dir("export");
    let db = compute_small(&d, "4");
    let before = std::fs::read(&db).unwrap();
    for args in [
        vec!["export", s(&db), "--npz", s(&db)],
        vec!["export", s(&db), "--npy", s(&db)],
    ] {
        let o = omnicap(&args);
        assert!(!o.status.success(), "{args:?}");
        assert!(
            stderr(&o).contains("the database being exported"),
            "{}",
            stderr(&o)
        );
        assert_eq!(std::fs::read(&db).unwrap(), before);
    }
    // the same input through another spelling of its path
    let other = format!("{}/./{}", s(&d), db.file_name().unwrap().to_str().unwrap());
    let o = omnicap(&["export", s(&db), "--npz", &other]);
    assert!(!o.status.success());
    assert_eq!(std::fs::read(&db).unwrap(), before);
    let p = d.join("levels.out");
    let o = omnicap(&["export", s(&db), "--npy", s(&p), "--npz", s(&p)]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("same file"), "{}", stderr(&o));
    assert!(!p.exists());
    // another database is not replaced without --force
    let second = d.join("second.ocdb");
    std::fs::copy(&db, &second).unwrap();
    let o = omnicap(&["export", s(&db), "--npz", s(&second)]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    assert_eq!(std::fs::read(&second).unwrap(), before);
    let o = omnicap(&["export", s(&db), "--npz", s(&second), "--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read(&second).unwrap().starts_with(b"PK"));
    std::fs::remove_dir_all(&d).unwrap();
}

/// Item 7: `--config` and `simulate --scenario` read regular files only,
/// with a size cap: a FIFO used to hang, /dev/zero to read gigabytes.
#[cfg(unix)]
#[test]
fn config_and_scenario_files_must_be_regular_and_small() {
    let d = dir("read");
    let db = compute_small(&d, "4");
    let fifo = d.join("c.fifo");
    mkfifo(&fifo);
    let big = d.join("big.toml");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(2 << 20).unwrap();
    for path in [&fifo, &big] {
        for args in [
            vec!["config", "--config", s(path)],
            vec!["compare-models", "--config", s(path), "--out", s(&d)],
            vec!["simulate", "--db", s(&db), "--scenario", s(path)],
        ] {
            let o = omnicap_within(&args, Duration::from_secs(20))
                .unwrap_or_else(|| panic!("{args:?} hung"));
            assert!(!o.status.success(), "{args:?}");
            let e = stderr(&o);
            assert!(e.contains(s(path)), "{args:?}: {e}");
            assert!(
                e.contains("is not a regular file") || e.contains("more than"),
                "{args:?}: {e}"
            );
        }
    }
    for dev in ["/dev/zero", "/dev/urandom"] {
        let o = omnicap_within(&["config", "--config", dev], Duration::from_secs(20))
            .unwrap_or_else(|| panic!("--config {dev} hung"));
        assert!(
            stderr(&o).contains("is not a regular file (it is a character device)"),
            "{}",
            stderr(&o)
        );
    }
    std::fs::remove_dir_all(&d).unwrap();
}

/// Item 3 and 14: sample and repeat counts are bounded, with the bound in
/// the error (`--samples 1e12` used to abort allocating 88 TB).
#[test]
fn sample_and_repeat_counts_are_bounded() {
    let d = dir("samples");
    let db = compute_small(&d, "4");
    for args in [
        vec![
            "compare-models",
            "--grid",
            "4",
            "--models",
            "paper",
            "--samples",
            "1000000000000",
        ],
        vec!["compare-models", "--grid", "4", "--samples", "0"],
        vec!["compare-models", "--grid", "4", "--repeats", "0"],
        vec!["compare-models", "--grid", "4", "--repeats", "1000000000"],
        vec![
            "bench",
            "query",
            "--db",
            s(&db),
            "--samples",
            "1000000000000",
        ],
        vec!["bench", "query", "--db", s(&db), "--repeats", "0"],
        vec!["bench", "solve", "--runs", "0"],
        vec!["bench", "solve", "--runs", "1000000000"],
    ] {
        let mut argv = args.clone();
        if argv[0] == "compare-models" {
            argv.extend(["--out", s(&d)]);
        }
        let o = omnicap(&argv);
        assert_eq!(o.status.code(), Some(2), "{argv:?}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains("1..=10000000") || e.contains("1..=1000"),
            "{argv:?}: {e}"
        );
    }
    std::fs::remove_dir_all(&d).unwrap();
}

/// Item 14: with the fixed tables alone over `--max-memory`, the refusal
/// comes from their sizes (no level-1 sampling, no calibration solve) and
/// says so; small limits print in bytes or KiB, not as "0.0 MiB".
#[test]
fn max_memory_refuses_from_the_fixed_tables_first() {
    let o = omnicap(&[
        "compute",
        "--grid",
        "20",
        "--cop-rings",
        "4",
        "--cop-directions",
        "4",
        "--max-memory",
        "1K",
    ]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("needs an estimated at least") && e.contains("limit of 1.0 KiB"),
        "{e}"
    );
    let o = omnicap(&["compute", "--grid", "4", "--max-memory", "1"]);
    let e = stderr(&o);
    assert!(e.contains("limit of 1 B (--max-memory)"), "{e}");
    assert!(!e.contains("0.0 MiB"), "{e}");
}

/// Low items: an `--out` that names a file is refused before the work, in
/// words (it used to say "creating X: File exists" after all of it).
#[test]
fn compare_models_out_must_be_a_directory() {
    let d = dir("outfile");
    let f = d.join("report");
    std::fs::write(&f, b"x").unwrap();
    let o = omnicap(&[
        "compare-models",
        "--grid",
        "4",
        "--models",
        "paper",
        "--directions",
        "4",
        "--samples",
        "10",
        "--out",
        s(&f),
    ]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains(s(&f)) && e.contains("is not a directory") && !e.contains("File exists"),
        "{e}"
    );
    assert!(!e.contains("solving"), "refused only after the solves: {e}");
    std::fs::remove_dir_all(&d).unwrap();
}

/// Low items: `-inf` and `-1x-1` are values, not flags (the README says
/// negative numbers are accepted as values).
#[test]
fn negative_values_that_are_not_plain_numbers_are_values() {
    let o = omnicap(&["conventional", "--tau-s", "-inf"]);
    let e = stderr(&o);
    assert!(!o.status.success());
    assert!(
        !e.contains("unexpected argument") && e.contains("tau_s") && e.contains("-inf"),
        "{e}"
    );
    let o = omnicap(&[
        "plot",
        "conventional",
        "--tau-s",
        "0.32",
        "--size",
        "-1x-1",
        "--out",
        "x.png",
    ]);
    let e = stderr(&o);
    assert!(!o.status.success());
    assert!(
        !e.contains("unexpected argument") && e.contains("\"-1\""),
        "{e}"
    );
    // a path still does not swallow the next flag
    let o = omnicap(&["compute", "--out", "--json"]);
    assert_eq!(o.status.code(), Some(2));
}

/// Low items: huge and tiny numbers print compactly in messages.
#[test]
fn extreme_numbers_print_compactly() {
    for (v, want) in [("1e300", "1e300"), ("5e-324", "5e-324")] {
        let o = omnicap(&["config", "--double-support", v]);
        let e = stderr(&o);
        assert!(!o.status.success(), "{v}");
        assert!(e.contains(want) && !e.contains("00000000000"), "{v}: {e}");
    }
}

/// Low items: `plot region --compare` refuses a model given twice, as
/// `compare-models --models` does.
#[test]
fn plot_region_refuses_a_model_given_twice() {
    let d = dir("dup");
    let db = compute_small(&d, "4");
    let png = d.join("r.png");
    let o = omnicap(&[
        "plot",
        "region",
        "--db",
        s(&db),
        "--state",
        "0.05,10,0.09,70",
        "--compare",
        "cop:2x8,cop:2x8",
        "--out",
        s(&png),
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("given twice"), "{}", stderr(&o));
    assert!(!png.exists());
    // the database's own model beside itself is a duplicate too
    let o = omnicap(&[
        "plot",
        "region",
        "--db",
        s(&db),
        "--state",
        "0.05,10,0.09,70",
        "--compare",
        "paper",
        "--out",
        s(&png),
    ]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("the database's own model"),
        "{}",
        stderr(&o)
    );
    std::fs::remove_dir_all(&d).unwrap();
}

/// The same pattern as `conventional_radii(steps=10**7)`: `--steps` out of
/// range is refused with the range, not clamped in silence (10^7 printed
/// 1000 radii, 0 printed one).
#[test]
fn conventional_steps_out_of_range_are_refused() {
    let d = dir("steps");
    let png = d.join("never.png");
    for (args, range) in [
        (
            vec!["conventional", "--tau-s", "0.3", "--steps", "0"],
            "1..=1000",
        ),
        (
            vec!["conventional", "--tau-s", "0.3", "--steps", "10000000"],
            "1..=1000",
        ),
        (
            vec![
                "plot",
                "conventional",
                "--tau-s",
                "0.3",
                "--steps",
                "11",
                "--out",
                s(&png),
            ],
            "1..=10",
        ),
    ] {
        let o = omnicap(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(range), "{args:?}: {}", stderr(&o));
    }
    assert!(!png.exists());
    std::fs::remove_dir_all(&d).unwrap();
}

/// Like `compare-models --out`: `sweep --plot` that names a file is refused
/// before the sweep runs (the sweep's own refusal of `--directions 0` comes
/// after it), in words.
#[test]
fn sweep_plot_must_be_a_directory_before_the_sweep() {
    let d = dir("sweepplot");
    let db = compute_small(&d, "4");
    let f = d.join("plots");
    std::fs::write(&f, b"x").unwrap();
    let o = omnicap(&[
        "sweep",
        "--db",
        s(&db),
        "--directions",
        "0",
        "--plot",
        s(&f),
    ]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("--plot") && e.contains("is not a directory") && !e.contains("directions"),
        "{e}"
    );
    std::fs::remove_dir_all(&d).unwrap();
}

/// A figure's `--out` is judged before the figure is computed (the
/// `--compare` models solved): a wrong extension, a missing directory and
/// a target that is not a regular file are refused at once, naming it.
#[test]
fn figure_outputs_are_checked_before_the_work() {
    let d = dir("figout");
    let db = compute_small(&d, "4");
    std::fs::create_dir(d.join("sub.png")).unwrap();
    for (out, want) in [
        (d.join("r.jpg"), "must end in .png or .svg"),
        (d.join("missing").join("r.png"), "No such file or directory"),
        (
            d.join("sub.png"),
            "is not a regular file (it is a directory)",
        ),
    ] {
        let o = omnicap(&[
            "plot",
            "region",
            "--db",
            s(&db),
            "--state",
            "0.05,10,0.09,70",
            "--compare",
            "cop:3x5",
            "--out",
            s(&out),
        ]);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{}: {}",
            out.display(),
            stderr(&o)
        );
        assert!(
            stderr(&o).contains(want),
            "{}: {}",
            out.display(),
            stderr(&o)
        );
    }
    std::fs::remove_dir_all(&d).unwrap();
}
