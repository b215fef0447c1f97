//! `omnicap query` on refused input (a position beyond
//! 1e6 m) reports `"invalid-input"` and no region sizes (`"regions":
//! null`), as for a balanced state; it used to print `{1: 9, 2: 1, 3: 1}`.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;
use common::*;

fn query(db: &str, reference: &str) -> serde_json::Value {
    let o = omnicap(&[
        "query",
        "--db",
        db,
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
        reference,
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn an_invalid_decision_reports_no_regions() {
    let d = std::env::temp_dir().join(format!(
        "omnicap-cli-invalid-regions-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let db = d.join("m10.ocdb");
    let o = omnicap(&["compute", "--grid", "10", "--out", db.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let db = db.to_str().unwrap();

    // the same situation with a valid reference evaluates its region
    let valid = query(db, "0,0.1");
    assert_eq!(valid["outcome"], "step", "{valid}");
    assert!(
        valid["regions"].as_object().is_some_and(|r| !r.is_empty()),
        "{valid}"
    );
    for reference in ["2e6,0.1", "0,1000000.5"] {
        let invalid = query(db, reference);
        assert_eq!(invalid["outcome"], "invalid-input", "{invalid}");
        assert!(invalid["regions"].is_null(), "{reference}: {invalid}");
        assert!(invalid["landing"].is_null(), "{invalid}");
    }
    let _ = std::fs::remove_dir_all(&d);
}
