//! `omnicap compare-models` at a small grid: the files it writes, the JSON
//! keys, and what the models must satisfy (the E1 basin contains the
//! paper's, so |P_inf| cannot shrink; the capsule P0 contains the disk).
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use std::process::Command;

fn omnicap(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_omnicap"))
        .args(args)
        .env_remove("RUST_LOG")
        .output()
        .expect("the binary runs")
}

#[test]
fn compare_models_writes_the_table_json_and_plot() {
    let d = std::env::temp_dir().join(format!("omnicap-cli-cmp-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    let out = d.to_str().unwrap();
    let o = omnicap(&[
        "compare-models",
        "--grid",
        "6",
        "--directions",
        "4",
        "--tolerance",
        "0.02",
        "--scan-step",
        "0",
        "--samples",
        "200",
        "--repeats",
        "1",
        "--threads",
        "2",
        "--out",
        out,
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let file: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("compare-models.json")).unwrap()).unwrap();
    assert_eq!(v, file, "--json prints what compare-models.json holds");
    for key in [
        "grid",
        "robot",
        "extensions",
        "peak_memory",
        "latency_options",
        "initial",
        "models",
        "sweep",
        "configs",
        "files",
        "seconds",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["grid"], 6);
    let models = v["models"].as_array().unwrap();
    let names: Vec<&str> = models
        .iter()
        .map(|m| m["model"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["paper", "capsule", "cop", "ds", "cop+ds"]);
    for m in models {
        for key in [
            "zero_step",
            "cop_rings",
            "cop_directions",
            "double_support_s",
            "inputs",
            "p1_states",
            "p_inf_states",
            "converged_n",
            "solve_s",
            "peak_heap_bytes",
            "latency_p50_us",
            "latency_p99_us",
            "latency",
            "push_mean_dv_mps",
            "push_min_dv_mps",
            "push_dv_mps",
            "warnings",
        ] {
            assert!(m.get(key).is_some(), "{}: missing {key}", m["model"]);
        }
        assert_eq!(m["push_dv_mps"].as_array().unwrap().len(), 4);
        assert!(m["peak_heap_bytes"].as_u64().unwrap() > 0);
        assert!(m["latency_p99_us"].as_f64().unwrap() >= m["latency_p50_us"].as_f64().unwrap());
    }
    let p_inf = |i: usize| models[i]["p_inf_states"].as_u64().unwrap();
    let p1 = |i: usize| models[i]["p1_states"].as_u64().unwrap();
    // E1 contains the paper's basin; the capsule P0 contains the disk
    assert!(p_inf(2) >= p_inf(0), "{} < {}", p_inf(2), p_inf(0));
    assert!(p1(2) >= p1(0) && p1(1) >= p1(0));
    assert!(p_inf(4) >= p_inf(3));
    assert_eq!(models[2]["inputs"], 49 * 16);
    assert_eq!(models[3]["double_support_s"], 0.05);
    // the sweep ran every model's controller under the model's name
    let ctls: Vec<&str> = v["sweep"]["controllers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["controller"].as_str().unwrap())
        .collect();
    assert_eq!(ctls, names);
    let md = std::fs::read_to_string(d.join("compare-models.md")).unwrap();
    assert_eq!(
        md.lines().filter(|l| l.starts_with("| ")).count(),
        6,
        "{md}"
    );
    assert!(md.contains("| cop+ds | capsule | 2 x 8 | 0.05 |"), "{md}");
    let png = std::fs::read(d.join("compare-models-polar.png")).unwrap();
    assert!(png.starts_with(b"\x89PNG"));
    let svg = std::fs::read_to_string(d.join("compare-models-polar.svg")).unwrap();
    for name in names {
        assert!(
            svg.contains(&format!("{name} (mean")),
            "legend lacks {name}"
        );
    }
    // a subset and a refused duplicate
    let o = omnicap(&[
        "compare-models",
        "--models",
        "paper,paper",
        "--grid",
        "4",
        "--out",
        out,
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("paper given twice"));
    let o = omnicap(&["compare-models", "--models", "e1", "--out", out]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("unknown model \"e1\""));
    let _ = std::fs::remove_dir_all(&d);
}

/// The `sole` row (model.md section 11) beside the paper's disk: feet.md
/// F5's basin sizes at M = 10 for both soles, the push sweep and latency
/// columns as every row's, and the foot column.
#[test]
fn compare_models_sole_row() {
    let d = std::env::temp_dir().join(format!("omnicap-cli-cmp-sole-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    let out = d.to_str().unwrap();
    let run = |extra: &[&str]| {
        let mut argv = vec![
            "compare-models",
            "--grid",
            "10",
            "--directions",
            "4",
            "--tolerance",
            "0.02",
            "--scan-step",
            "0",
            "--samples",
            "200",
            "--repeats",
            "1",
            "--threads",
            "2",
            "--out",
            out,
            "--json",
        ];
        argv.extend_from_slice(extra);
        let o = omnicap(&argv);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    let v = run(&["--models", "paper,sole"]);
    let models = v["models"].as_array().unwrap();
    let sizes = |m: &serde_json::Value| {
        (
            m["p1_states"].as_u64().unwrap(),
            m["p_inf_states"].as_u64().unwrap(),
        )
    };
    assert_eq!(models[0]["model"], "paper");
    assert_eq!(models[1]["model"], "sole");
    // feet.md F5: the disk 1609 .. 3004, the sole 0.10 x 0.08 m 4084 .. 4292
    assert_eq!(sizes(&models[0]), (1609, 3004));
    assert_eq!(sizes(&models[1]), (4084, 4292));
    assert_eq!(models[0]["foot"], "disk 0.04 m");
    assert_eq!(models[1]["foot"], "sole 0.10 x 0.08 m");
    assert_eq!(models[1]["sole_m"], serde_json::json!([0.10, 0.08]));
    assert!(models[0]["sole_m"].is_null());
    assert_eq!(v["configs"]["sole"]["robot"]["sole"]["length_m"], 0.10);
    for m in models {
        assert_eq!(m["push_dv_mps"].as_array().unwrap().len(), 4);
        assert!(m["latency_p99_us"].as_f64().unwrap() >= m["latency_p50_us"].as_f64().unwrap());
    }
    // the sole's ankles hold more than the disk's in every direction swept
    let dv = |m: &serde_json::Value| -> Vec<f64> {
        m["push_dv_mps"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    for (s, p) in dv(&models[1]).iter().zip(dv(&models[0])) {
        assert!(*s >= p, "sole {s} < disk {p}");
    }
    let md = std::fs::read_to_string(d.join("compare-models.md")).unwrap();
    assert!(
        md.contains("| sole | disk | 1 x 1 | 0 | sole 0.10 x 0.08 m |"),
        "{md}"
    );
    let svg = std::fs::read_to_string(d.join("compare-models-polar.svg")).unwrap();
    assert!(svg.contains("sole (mean"));
    // --sole sets the row's sole: F5's second row
    let v = run(&["--models", "sole", "--sole", "0.127x0.078"]);
    assert_eq!(sizes(&v["models"][0]), (4565, 4741));
    assert_eq!(v["models"][0]["foot"], "sole 0.127 x 0.078 m");
    // a configuration with a sole: the disk rows take its inscribed disk,
    // the sole row its sole
    let cfg = d.join("sole.toml");
    let o = omnicap(&["config"]);
    let text = String::from_utf8(o.stdout).unwrap();
    let text: String = text
        .lines()
        .filter(|l| !l.starts_with("foot_radius_m"))
        .map(|l| {
            if l == "[analysis]" {
                "[robot.sole]\nlength_m = 0.127\nwidth_m = 0.078\n\n[analysis]\n".to_string()
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    std::fs::write(&cfg, text).unwrap();
    let v = run(&["--config", cfg.to_str().unwrap(), "--models", "paper,sole"]);
    assert_eq!(v["models"][0]["foot"], "disk 0.039 m");
    assert_eq!(sizes(&v["models"][1]), (4565, 4741));
    // bad --sole: refused by name
    let o = omnicap(&[
        "compare-models",
        "--models",
        "sole",
        "--sole",
        "0.1",
        "--out",
        out,
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--sole"));
    let _ = std::fs::remove_dir_all(&d);
}

/// One line on stderr per solve, naming the model with the solve's
/// estimate (it printed `cop: solving M = 6` and then, for a solve
/// estimated over 2 s, the solve's own `solving M = 6 (...)` again).
#[test]
fn compare_models_says_once_per_solve_what_it_solves() {
    let d = std::env::temp_dir().join(format!("omnicap-cli-cmp-once-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    let o = omnicap(&[
        "compare-models",
        "--models",
        "paper,cop",
        "--grid",
        "6",
        "--directions",
        "2",
        "--tolerance",
        "0.05",
        "--scan-step",
        "0",
        "--samples",
        "50",
        "--repeats",
        "1",
        "--threads",
        "2",
        "--out",
        d.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    let solving: Vec<&str> = stderr.lines().filter(|l| l.contains("solving")).collect();
    assert_eq!(solving.len(), 2, "{stderr}");
    for (line, model) in solving.iter().zip(["paper", "cop"]) {
        assert!(
            line.starts_with(&format!("{model}: solving M = 6 ("))
                && line.ends_with(" of memory (estimated)"),
            "{stderr}"
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}
