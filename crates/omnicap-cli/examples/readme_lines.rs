//! Prints the `omnicap` command lines of a Markdown file's shell blocks,
//! one a line, as the README test reads them (`src/readme_lines.rs`, the
//! one extractor): what `scripts/run-readme.sh` runs.
//!
//! ```sh
//! cargo run -q -p omnicap-cli --example readme_lines -- README.md
//! ```

use std::process::ExitCode;

// the extractor's line numbers and arguments are the README test's
#[allow(dead_code)]
#[path = "../src/readme_lines.rs"]
mod readme_lines;

fn main() -> ExitCode {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: readme_lines FILE.md");
        return ExitCode::from(2);
    };
    match std::fs::read_to_string(&path) {
        Ok(text) => {
            for c in readme_lines::command_lines(&text) {
                println!("{}", c.text);
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("readme_lines: {path}: {e}");
            ExitCode::FAILURE
        }
    }
}
