//! The README's Rust snippet (the controller in a control loop), compiled
//! and run: the code between the markers below is the README's ```rust
//! block, line for line (a test checks it), run on the preset's database
//! with `println!` caught, so that what it prints can be checked: readable
//! values (`2 steps: land at (x, y) m after t s`), not `Some([..])`.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::cell::RefCell;

thread_local! {
    static PRINTED: RefCell<String> = const { RefCell::new(String::new()) };
}

/// `println!` into [`PRINTED`] (shadows the standard one in this file).
macro_rules! println {
    ($($arg:tt)*) => {
        PRINTED.with(|p| {
            let mut p = p.borrow_mut();
            p.push_str(&format!($($arg)*));
            p.push('\n');
        })
    };
}

#[rustfmt::skip]
fn readme_snippet() -> Result<(), Box<dyn std::error::Error>> {
    // README: begin
    use omnicap_control::{Controller, ControllerOptions, Outcome, Side, Situation};
    let db = omnicap_io::Database::load("nao-paper-m20-disk.ocdb".as_ref())?;
    let ctl = Controller::new(db.problem()?, db.levels().to_vec(), ControllerOptions::default())?;
    // every cycle (takes &self, allocates nothing):
    let d = ctl.decide(&Situation {
        // world points and the CoM velocity (a world vector), from [x, y]
        com_world: [0.0, 0.0].into(), com_vel_world: [-0.26, -0.14].into(),
        support_side: Side::Right, support_world: [0.0, 0.0].into(),
        swing_world: [0.0, 0.10].into(), reference_world: [0.0, 0.10].into(),
    });
    match d.outcome {
        Outcome::Step { steps, landing } => {
            // world xy: `Some` from decide (`None` only from decide_state, which has no world frame)
            let [x, y] = landing.world.unwrap_or([f64::NAN; 2]);
            println!("{steps} steps: land at ({x:.3}, {y:.3}) m after {:.3} s", landing.step_duration_s)
        }
        Outcome::NotCapturable { best_effort } => {
            let [x, y] = best_effort.world.unwrap_or([f64::NAN; 2]);
            println!("falling; best effort: land at ({x:.3}, {y:.3}) m")
        }
        Outcome::Balanced => println!("balanced"),
        Outcome::InvalidInput { field } => println!("refused `{field}`"),
    }
    // or, across kinds: d.steps(), d.landing_world(), d.step_duration_s()
    // README: end
    Ok(())
}

/// The lines between the markers of this file, less the function's indent.
fn snippet_here() -> Vec<String> {
    let me = include_str!("readme_rust.rs");
    let begin = me.find("// README: begin\n").unwrap() + "// README: begin\n".len();
    let end = me.find("    // README: end").unwrap();
    me[begin..end]
        .lines()
        .map(|l| l.strip_prefix("    ").unwrap_or(l).to_string())
        .collect()
}

/// The README's first ```rust block.
fn snippet_in_readme() -> Vec<String> {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md"))
        .expect("README.md");
    let start = readme.find("```rust\n").expect("a ```rust block") + "```rust\n".len();
    let len = readme[start..].find("```\n").unwrap();
    readme[start..start + len]
        .lines()
        .map(str::to_string)
        .collect()
}

#[test]
fn the_readme_snippet_runs_and_prints_readable_values() {
    assert_eq!(
        snippet_here(),
        snippet_in_readme(),
        "the README's Rust block and this test's copy differ: update both"
    );
    // the README's database, in a directory of this test's own
    let dir = std::env::temp_dir().join(format!("omnicap-readme-rust-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let config = omnicap_core::Config::nao_paper();
    let problem = omnicap_core::Problem::new(&config).unwrap();
    let basin = omnicap_core::Solve::new(&problem).run().unwrap();
    omnicap_io::Database::new(config, basin)
        .unwrap()
        .save(&dir.join("nao-paper-m20-disk.ocdb"))
        .unwrap();
    // the only test of this binary: nothing else reads the working directory
    std::env::set_current_dir(&dir).unwrap();
    readme_snippet().unwrap();
    let printed = PRINTED.with(|p| p.borrow().clone());
    std::fs::remove_dir_all(&dir).ok();
    // "2 steps: land at (x, y) m after t s": numbers, no Option or array
    // debug output
    let rest = printed
        .strip_prefix("2 steps: land at (")
        .unwrap_or_else(|| panic!("{printed:?}"));
    let (xy, rest) = rest.split_once(") m after ").unwrap();
    let t = rest.strip_suffix(" s\n").unwrap();
    let nums: Vec<f64> = xy
        .split(", ")
        .chain([t])
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(nums.len(), 3, "{printed:?}");
    assert!(nums.iter().all(|v| v.is_finite()), "{printed:?}");
    assert!(nums[2] > 0.0 && nums[2] < 1.0, "step duration {printed:?}");
}
