//! The README's command lines are runnable: every `omnicap ...` (or
//! `cargo run --release -- ...`) line of its shell blocks parses with the
//! CLI's own argument parser, so a copy-paste never meets "unexpected
//! argument" (optional flags belong in comments or prose, not in `[...]`).
//! `scripts/run-readme.sh` runs the same lines (extracted by the same
//! rules) on a small grid; `tests/readme_rust.rs` runs the Rust snippet.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use clap::CommandFactory as _;

/// The shell blocks of a Markdown text, each as its logical lines: a line
/// ending in `\` is joined with the next, and a `#` that starts a word
/// begins a comment.
fn shell_lines(markdown: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut in_sh = false;
    let mut pending: Option<(usize, String)> = None;
    for (i, line) in markdown.lines().enumerate() {
        let trimmed = line.trim_start();
        if trimmed.starts_with("```") {
            in_sh = !in_sh && (trimmed == "```sh" || trimmed == "```bash");
            continue;
        }
        if !in_sh {
            continue;
        }
        let code = strip_comment(line);
        let (start, mut text) = pending.take().unwrap_or((i + 1, String::new()));
        let continued = code.trim_end().ends_with('\\');
        text.push_str(code.trim_end().trim_end_matches('\\'));
        text.push(' ');
        if continued {
            pending = Some((start, text));
        } else if !text.trim().is_empty() {
            out.push((start, text.trim().to_string()));
        }
    }
    out
}

/// `line` up to a `#` that starts a word outside quotes.
fn strip_comment(line: &str) -> &str {
    let mut quote = None;
    let mut prev_space = true;
    for (i, c) in line.char_indices() {
        match (quote, c) {
            (None, '\'' | '"') => quote = Some(c),
            (Some(q), c) if c == q => quote = None,
            (None, '#') if prev_space => return &line[..i],
            _ => {}
        }
        prev_space = c.is_whitespace();
    }
    line
}

/// Shell words of one line: whitespace-separated, with '...' and "..."
/// quoting (enough for the README's lines; variables are left as written).
fn words(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut word = String::new();
    let mut in_word = false;
    let mut quote = None;
    for c in line.chars() {
        match (quote, c) {
            (None, '\'' | '"') => {
                quote = Some(c);
                in_word = true;
            }
            (Some(q), c) if c == q => quote = None,
            (None, c) if c.is_whitespace() => {
                if in_word {
                    out.push(std::mem::take(&mut word));
                    in_word = false;
                }
            }
            (_, c) => {
                word.push(c);
                in_word = true;
            }
        }
    }
    if in_word {
        out.push(word);
    }
    out
}

/// The `omnicap` arguments of a command line, if it runs the CLI; output
/// redirections and pipes end the command.
fn omnicap_args(line: &str) -> Option<Vec<String>> {
    let w = words(line);
    let rest = if w.first().map(String::as_str) == Some("omnicap") {
        &w[1..]
    } else if w.len() >= 3 && w[..3] == ["cargo", "run", "--release"] {
        let sep = w.iter().position(|a| a == "--")?;
        &w[sep + 1..]
    } else {
        return None;
    };
    let args = rest
        .iter()
        .take_while(|a| !matches!(a.as_str(), ">" | "|" | "&&" | "2>" | ";"))
        .cloned()
        .collect();
    Some(args)
}

fn check(path: &str) -> usize {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../");
    let text = std::fs::read_to_string(format!("{root}{path}")).expect(path);
    let mut checked = 0;
    let mut failures = Vec::new();
    for (line_no, line) in shell_lines(&text) {
        let Some(args) = omnicap_args(&line) else {
            continue;
        };
        let mut argv = vec!["omnicap".to_string()];
        argv.extend(args);
        if let Err(e) = crate::harden(crate::Cli::command()).try_get_matches_from(&argv) {
            failures.push(format!("{path}:{line_no}: `{line}`\n{e}"));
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
    // a bracketed optional flag is an argument clap must reject
    let argv = ["omnicap", "info", "x.ocdb", "[--verify]"];
    assert!(
        crate::harden(crate::Cli::command())
            .try_get_matches_from(argv)
            .is_err()
    );
}
