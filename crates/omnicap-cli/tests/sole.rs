//! A sole configuration through the command line: `compute`,
//! `info` and `export` count the balanced states separately (F5's
//! reference at M = 10), the file is format 3, and `conventional` refuses
//! the sole by name.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use std::process::Command;

fn omnicap(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_omnicap"))
        .args(args)
        .env_remove("RUST_LOG")
        .output()
        .expect("the binary runs")
}

const SOLE_TOML: &str = r#"
[robot]
com_height_m = 0.3
gravity_mps2 = 9.81
swing_speed_mps = 1.0
min_step_duration_s = 0.1
step_length_min_m = 0.09
step_length_max_m = 0.22
theta_f_min_deg = 20.0
theta_f_max_deg = 160.0

[robot.sole]
length_m = 0.10
width_m = 0.08

[analysis]
icp_max_m = 0.2
grid = 10
"#;

fn json(o: &std::process::Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// A test folder removed at the end.
struct Dir(std::path::PathBuf);

impl Dir {
    fn path(&self) -> &std::path::Path {
        &self.0
    }
}

impl Drop for Dir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[test]
fn sole_compute_info_export_count_the_balanced_states() {
    let dir = std::env::temp_dir().join(format!("omnicap-cli-sole-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let d = Dir(dir);
    let cfg = d.path().join("sole.toml");
    std::fs::write(&cfg, SOLE_TOML).unwrap();
    let db = d.path().join("sole.ocdb");
    let (cfg, db) = (cfg.to_str().unwrap(), db.to_str().unwrap());
    let v = json(&omnicap(&[
        "compute", "--config", cfg, "--out", db, "--json",
    ]));
    assert_eq!(v["balanced"], 1815);
    assert_eq!(v["basin_sizes"], serde_json::json!([4084, 4292]));
    let v = json(&omnicap(&["info", db, "--json"]));
    assert_eq!(v["balanced"], 1815);
    assert_eq!(v["format_version"], 3);
    assert_eq!(v["capturable"], 4292);
    let o = omnicap(&["info", db]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("balanced (N = 0") && text.contains("1815"),
        "{text}"
    );
    let npy = d.path().join("l.npy");
    let v = json(&omnicap(&[
        "export",
        db,
        "--npy",
        npy.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(
        (v["balanced"].clone(), v["balanced_level"].clone()),
        (1815.into(), 0.into())
    );
    // the disk's output keeps its keys
    let disk = d.path().join("disk.ocdb");
    let v = json(&omnicap(&[
        "compute",
        "--grid",
        "6",
        "--out",
        disk.to_str().unwrap(),
        "--json",
    ]));
    assert!(v.get("balanced").is_none(), "{v}");
    let o = omnicap(&["conventional", "--config", cfg, "--tau-s", "0.32"]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("robot.sole"), "{e}");
}
