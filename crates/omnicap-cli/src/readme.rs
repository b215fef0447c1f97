//! The README's command lines are runnable: every `omnicap ...` (or
//! `cargo run --release -- ...`) line of its shell blocks parses with the
//! CLI's own argument parser, so a copy-paste never meets "unexpected
//! argument" (optional flags belong in comments or prose, not in `[...]`).
//! `scripts/run-readme.sh` runs the same lines on a small grid (from
//! `examples/readme_lines.rs`: one extractor, `readme_lines.rs`, for
//! both); `tests/readme_rust.rs` runs the Rust snippet.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use clap::CommandFactory as _;

use crate::readme_lines::{command_lines, shell_lines};

/// The `omnicap` arguments of a one-line Markdown shell block, if it runs
/// the CLI.
fn omnicap_args(line: &str) -> Option<Vec<String>> {
    let md = format!("```sh\n{line}\n```\n");
    command_lines(&md).pop().map(|c| c.args)
}

fn check(path: &str) -> usize {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../");
    let text = std::fs::read_to_string(format!("{root}{path}")).expect(path);
    let mut checked = 0;
    let mut failures = Vec::new();
    for c in command_lines(&text) {
        let mut argv = vec!["omnicap".to_string()];
        argv.extend(c.args);
        if let Err(e) = crate::harden(crate::Cli::command()).try_get_matches_from(&argv) {
            failures.push(format!("{path}:{}: `{}`\n{e}", c.line_no, c.text));
        }
        checked += 1;
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    checked
}

#[test]
fn readme_command_lines_parse() {
    let n = check("README.md");
    assert!(n >= 20, "only {n} omnicap lines found in README.md");
}

#[test]
fn docs_command_lines_parse() {
    for doc in ["docs/model.md", "docs/mujoco/README.md", "ARCHITECTURE.md"] {
        check(doc);
    }
}

#[test]
fn the_extractor_sees_what_a_shell_sees() {
    let md = "text\n```sh\nomnicap query --a 1 \\\n  --b '2 3' # c\n# only a comment\nomnicap x > f\n```\nomnicap not-code\n";
    let lines = shell_lines(md);
    assert_eq!(lines.len(), 2, "{lines:?}");
    assert_eq!(lines[0].0, 3, "1-based line of the command");
    assert_eq!(
        omnicap_args(&lines[0].1).unwrap(),
        ["query", "--a", "1", "--b", "2 3"]
    );
    assert_eq!(omnicap_args(&lines[1].1).unwrap(), ["x"]);
    assert_eq!(
        omnicap_args("cargo run --release -- compute --json").unwrap(),
        ["compute", "--json"]
    );
    assert!(omnicap_args("cargo build --release -p omnicap-capi").is_none());
    // what scripts/run-readme.sh runs: the line, redirections and all, a
    // `cargo run` as `omnicap`
    let texts: Vec<String> = command_lines(md).into_iter().map(|c| c.text).collect();
    assert_eq!(texts, ["omnicap query --a 1 --b '2 3'", "omnicap x > f"]);
    let run =
        command_lines("```bash\ncargo run --release -- compute \\\n   --json > a.json\n```\n");
    assert_eq!(run[0].text, "omnicap compute --json > a.json");
    assert_eq!(run[0].args, ["compute", "--json"]);
    // a bracketed optional flag is an argument clap must reject
    let argv = ["omnicap", "info", "x.ocdb", "[--verify]"];
    assert!(
        crate::harden(crate::Cli::command())
            .try_get_matches_from(argv)
            .is_err()
    );
}
