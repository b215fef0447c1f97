//! The `omnicap` command lines of a Markdown text, extracted once for the
//! two that read them: the README test (`readme.rs`: every line parses with
//! the CLI's argument parser) and `scripts/run-readme.sh` (every README
//! line is run on a small grid), which reads them from
//! `cargo run -p omnicap-cli --example readme_lines -- README.md`
//! (`examples/readme_lines.rs` includes this file). Only `std`, so that the
//! example builds in a second.

/// The shell blocks (```` ```sh ````, ```` ```bash ````) of a Markdown
/// text, each as its logical lines with the 1-based line number where each
/// starts: a line ending in `\` is joined with the next, a `#` that starts
/// a word begins a comment, and runs of blanks are folded to one space.
pub fn shell_lines(markdown: &str) -> Vec<(usize, String)> {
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
            out.push((start, text.split_whitespace().collect::<Vec<_>>().join(" ")));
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

/// One logical line that runs the CLI.
pub struct CommandLine {
    /// The 1-based line of the Markdown text where it starts.
    pub line_no: usize,
    /// The line as a shell runs it with `omnicap` on PATH: as written for
    /// `omnicap ...`, `omnicap` and what follows the first ` -- ` for
    /// `cargo run --release ... -- ...`, redirections and all.
    pub text: String,
    /// The `omnicap` arguments: its words after `omnicap`, up to an output
    /// redirection, a pipe or a command separator.
    pub args: Vec<String>,
}

/// The command lines of `markdown`'s shell blocks that run the CLI, in
/// order.
pub fn command_lines(markdown: &str) -> Vec<CommandLine> {
    shell_lines(markdown)
        .into_iter()
        .filter_map(|(line_no, line)| {
            let text = command_text(&line)?;
            let args = words(&text)
                .into_iter()
                .skip(1)
                .take_while(|a| !matches!(a.as_str(), ">" | "|" | "&&" | "2>" | ";"))
                .collect();
            Some(CommandLine {
                line_no,
                text,
                args,
            })
        })
        .collect()
}

/// [`CommandLine::text`] of `line`, if it runs the CLI.
fn command_text(line: &str) -> Option<String> {
    let w = words(line);
    if w.first().map(String::as_str) == Some("omnicap") {
        Some(line.to_string())
    } else if w.len() >= 3 && w[..3] == ["cargo", "run", "--release"] {
        let (_, rest) = line.split_once(" -- ")?;
        Some(format!("omnicap {rest}"))
    } else {
        None
    }
}
