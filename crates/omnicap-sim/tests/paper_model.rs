//! The paper's model (all extended-model options at their defaults) gives
//! the same simulations, bit for bit, as before the extended model's
//! simulator (E4) existed: the `RunReport` JSON of every scenario and a
//! small push sweep are compared with files recorded before that change
//! (`tests/testdata/`; floats print as their shortest round-trip form, so
//! equal text is equal bits). `OMNICAP_BLESS=1` rewrites the files.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{model, omnicap};
use omnicap_control::Lookup;
use omnicap_sim::{
    ConventionalStepper, InitialState, OneStepStepper, RunReport, Scenario, StepController,
    SweepOptions, push_sweep, simulate,
};

fn check(name: &str, got: &str) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/testdata")
        .join(name);
    if std::env::var_os("OMNICAP_BLESS").is_some() {
        std::fs::write(&path, got).unwrap();
        return;
    }
    let want = std::fs::read_to_string(&path).unwrap();
    assert!(
        want == got,
        "{name} differs from the recorded paper-model run:\n{got}"
    );
}

fn scenarios() -> Vec<Scenario> {
    let mut out = vec![
        Scenario::fig6(),
        Scenario::builtin("fig6-mirrored").unwrap(),
    ];
    for text in [
        include_str!("../../../scenarios/push-during-step.toml"),
        include_str!("../../../scenarios/side-push-270.toml"),
        include_str!("../../../scenarios/forward-push-left.toml"),
    ] {
        out.push(Scenario::from_toml(text).unwrap());
    }
    out
}

#[test]
fn paper_model_runs_are_unchanged() {
    let m = model();
    let exact = omnicap(20, Lookup::Exact);
    let grid = omnicap(20, Lookup::NearestGrid);
    let conv = ConventionalStepper::new(m.clone(), 0.32).unwrap();
    let one = OneStepStepper::new(m);
    let ctls: [&dyn StepController; 4] = [&exact, &grid, &conv, &one];
    let mut all = Vec::new();
    for s in scenarios() {
        for c in ctls {
            let r = simulate(c, &s.initial, &s.impulses, &s.sim).unwrap();
            let warnings = s.initial.check(c.model()).unwrap();
            let report = RunReport::new(&s, 20, &r, &warnings);
            all.push(serde_json::to_value(&report).unwrap());
        }
    }
    check(
        "paper_runs_m20.json",
        &serde_json::to_string_pretty(&all).unwrap(),
    );
}

#[test]
fn paper_model_sweep_is_unchanged() {
    let m = model();
    let exact = omnicap(12, Lookup::Exact);
    let conv = ConventionalStepper::new(m.clone(), 0.32).unwrap();
    let one = OneStepStepper::new(m);
    let ctls: [&dyn StepController; 3] = [&exact, &conv, &one];
    let opts = SweepOptions {
        directions: 8,
        tolerance_mps: 0.01,
        scan_step_mps: 0.1,
        ..SweepOptions::default()
    };
    let rep = push_sweep(&InitialState::fig6(), &ctls, &opts, &|_, _| {}).unwrap();
    check(
        "paper_sweep_m12.json",
        &serde_json::to_string_pretty(&rep).unwrap(),
    );
}
