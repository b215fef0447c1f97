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
