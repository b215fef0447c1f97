//! The paper's case studies on the command line: `omnicap conventional`,
//! `omnicap plot region|conventional|basin|basin-growth`, `omnicap figures`
//! and `omnicap compare`.
//!
//! * [`args`]: the clap arguments and their value parsers;
//! * [`commands`]: the command bodies (figures drawn, results printed);
//! * [`extended`]: the models the extended-model figures compare (paper,
//!   capsule P0, E1, E2, E1 + E2, the sole) and their command-line form;
//! * [`report`]: the typed report of `omnicap figures`
//!   ([`omnicap_study::FiguresReport`]) built from the results and written
//!   as `report.json` and `report.md`.

mod args;
mod commands;
pub mod extended;
mod report;
#[cfg(test)]
mod tests;

pub use args::{CompareArgs, ConventionalArgs, FiguresArgs, PlotCommand};
pub use commands::{compare, conventional, figures, plot};
