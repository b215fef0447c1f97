//! The example scenario files of `scenarios/` parse, and `fig6.toml` is the built-in.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use omnicap_sim::Scenario;

#[test]
fn example_files_parse() {
    let fig6 = Scenario::from_toml(include_str!("../../../scenarios/fig6.toml")).unwrap();
    assert_eq!(fig6, Scenario::fig6());
    for text in [
        include_str!("../../../scenarios/push-during-step.toml"),
        include_str!("../../../scenarios/side-push-270.toml"),
        include_str!("../../../scenarios/forward-push-left.toml"),
    ] {
        let s = Scenario::from_toml(text).unwrap();
        assert!(!s.impulses.is_empty());
    }
    assert!(Scenario::builtin("fig6-mirrored").is_some());
    assert!(Scenario::builtin("nope").is_none());
}
