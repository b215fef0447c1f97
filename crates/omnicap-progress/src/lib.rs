//! # omnicap-progress
//!
//! The terminal side of progress, in one place for the two front ends that
//! draw it: the `omnicap` CLI and the Python package. The library crates
//! report [`SolveEvent`]s and never draw; this crate turns them into one
//! `indicatif` bar per level on stderr ([`SolveBars`]: the CLI's `compute`,
//! the cached preset of `query`, ..., and `omnicap.solve(progress=True)`):
//!
//! ```text
//!   level 3 [================>               ]    97241/194481 states (1203 pending) (2s)
//!   level 3 [================================]   194481/194481 states +812 new (4s)
//! ```
//!
//! and draws the CLI's other long steps (sweeps, benchmarks, comparisons:
//! [`Progress`], [`note`], [`about`]). Into a pipe or a file, where
//! indicatif draws nothing, both print lines instead once the work has run
//! [`PLAIN_FIRST_S`]: a step its count and the time left every
//! [`PLAIN_EVERY_S`], a solve a line per level (and the same periodic line
//! within a long level):
//!
//! ```text
//! level 7: 120000/194481 states, 10 s, about 6 s left
//! level 7: +812 new states in 16.2 s
//! ```

mod lines;
mod steps;

pub use lines::{PLAIN_EVERY_S, PLAIN_FIRST_S, about};
pub use steps::{Progress, note};

use std::io::IsTerminal as _;
use std::io::Write;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use omnicap_core::SolveEvent;

use crate::lines::Lines;

/// The bar's template: level, bar, states done of all, message, elapsed.
pub const TEMPLATE: &str = "{prefix:>9} [{bar:32}] {pos:>9}/{len} states {msg} ({elapsed})";

/// One progress bar per level of a solve, fed by [`SolveBars::on_event`]
/// (callable from the solver's worker threads); into a stderr that is not
/// a terminal, lines instead (see the crate's documentation).
pub struct SolveBars {
    states: u64,
    draw: Draw,
}

/// How [`SolveBars`] shows a solve.
enum Draw {
    /// Nothing.
    Off,
    /// A bar per level, drawn where `target` says.
    Bars {
        style: ProgressStyle,
        target: fn() -> ProgressDrawTarget,
        current: Mutex<Option<ProgressBar>>,
    },
    /// Lines, for a long solve: the level being swept and when it began.
    Lines {
        lines: Lines,
        level: Mutex<Option<(u8, Instant)>>,
    },
}

impl SolveBars {
    /// Bars on stderr for a solve over `states` grid states (lines where
    /// stderr is not a terminal); `enabled = false` shows nothing.
    pub fn new(enabled: bool, states: u64) -> Self {
        if enabled && !std::io::stderr().is_terminal() {
            Self::lines(
                states,
                [PLAIN_FIRST_S, PLAIN_EVERY_S].map(Duration::from_secs_f64),
                Box::new(std::io::stderr()),
            )
        } else {
            Self::with_target(enabled, states, ProgressDrawTarget::stderr)
        }
    }

    /// Bars drawn where `target` says (tests draw to a hidden target).
    pub fn with_target(enabled: bool, states: u64, target: fn() -> ProgressDrawTarget) -> Self {
        if !enabled {
            return SolveBars {
                states,
                draw: Draw::Off,
            };
        }
        let style = ProgressStyle::with_template(TEMPLATE)
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
        SolveBars {
            states,
            draw: Draw::Bars {
                style,
                target,
                current: Mutex::new(None),
            },
        }
    }

    /// The line form into `out`: nothing in the solve's first `first`,
    /// then a line per finished level and, within a level, one at most
    /// every `every`.
    fn lines(states: u64, first_every: [Duration; 2], out: Box<dyn Write + Send>) -> Self {
        SolveBars {
            states,
            draw: Draw::Lines {
                lines: Lines::new(first_every, out),
                level: Mutex::new(None),
            },
        }
    }

    /// Shows `e`: a new bar when a level starts, its position as the sweep
    /// goes, `+N new` when it ends.
    pub fn on_event(&self, e: SolveEvent) {
        match &self.draw {
            Draw::Off => {}
            Draw::Bars {
                style,
                target,
                current,
            } => {
                let Ok(mut slot) = current.lock() else {
                    return;
                };
                match e {
                    SolveEvent::LevelStarted { level, pending } => {
                        let pb = ProgressBar::with_draw_target(Some(self.states), target());
                        pb.set_style(style.clone());
                        pb.set_prefix(format!("level {level}"));
                        pb.set_message(format!("({pending} pending)"));
                        *slot = Some(pb);
                    }
                    SolveEvent::Progress { done, .. } => {
                        if let Some(pb) = slot.as_ref() {
                            pb.set_position(done as u64);
                        }
                    }
                    SolveEvent::LevelFinished { new_states, .. } => {
                        if let Some(pb) = slot.take() {
                            pb.finish_with_message(format!("+{new_states} new"));
                        }
                    }
                }
            }
            Draw::Lines { lines, level } => Self::line(lines, level, e),
        }
    }

    /// The line form of [`SolveBars::on_event`].
    fn line(lines: &Lines, level: &Mutex<Option<(u8, Instant)>>, e: SolveEvent) {
        let Ok(mut slot) = level.lock() else {
            return;
        };
        match e {
            SolveEvent::LevelStarted { level, .. } => *slot = Some((level, Instant::now())),
            SolveEvent::Progress { level, done, total } => {
                if done == 0 || total == 0 {
                    return;
                }
                let Some((_, started)) = slot.filter(|(l, _)| *l == level) else {
                    return;
                };
                if lines.due().is_some() {
                    lines.write(&lines::progress_line(
                        &format!("level {level}"),
                        done as u64,
                        total as u64,
                        "states",
                        started.elapsed().as_secs_f64(),
                        done as f64 / total as f64,
                    ));
                }
            }
            SolveEvent::LevelFinished {
                level,
                new_states,
                seconds,
            } => {
                *slot = None;
                if lines.long() {
                    lines.write(&format!(
                        "level {level}: +{new_states} new states in {seconds:.1} s"
                    ));
                }
            }
        }
    }

    /// The bar of the level being solved, if any (for tests).
    pub fn current(&self) -> Option<ProgressBar> {
        match &self.draw {
            Draw::Bars { current, .. } => current.lock().ok().and_then(|s| s.clone()),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::lines::Shared;

    /// A level's bar follows its sweep and closes with the new states;
    /// disabled bars never exist.
    #[test]
    fn a_bar_per_level_follows_the_events() {
        let bars = SolveBars::with_target(true, 625, ProgressDrawTarget::hidden);
        assert!(bars.current().is_none());
        bars.on_event(SolveEvent::LevelStarted {
            level: 2,
            pending: 300,
        });
        let pb = bars.current().unwrap();
        assert_eq!(pb.length(), Some(625));
        assert_eq!(pb.prefix(), "level 2");
        assert_eq!(pb.message(), "(300 pending)");
        bars.on_event(SolveEvent::Progress {
            level: 2,
            done: 120,
            total: 625,
        });
        assert_eq!(pb.position(), 120);
        bars.on_event(SolveEvent::LevelFinished {
            level: 2,
            new_states: 17,
            seconds: 0.1,
        });
        assert!(bars.current().is_none() && pb.is_finished());
        assert_eq!(pb.message(), "+17 new");

        let off = SolveBars::with_target(false, 625, ProgressDrawTarget::hidden);
        off.on_event(SolveEvent::LevelStarted {
            level: 1,
            pending: 1,
        });
        assert!(off.current().is_none());

        let off = SolveBars::new(false, 625);
        off.on_event(SolveEvent::LevelStarted {
            level: 1,
            pending: 1,
        });
        assert!(off.current().is_none() && matches!(off.draw, Draw::Off));
    }

    /// The events of a level: started, `progress` at `done`, finished.
    fn level(bars: &SolveBars, level: u8, progress: &[usize]) {
        bars.on_event(SolveEvent::LevelStarted {
            level,
            pending: 500,
        });
        for &done in progress {
            bars.on_event(SolveEvent::Progress {
                level,
                done,
                total: 625,
            });
        }
        bars.on_event(SolveEvent::LevelFinished {
            level,
            new_states: 10 * usize::from(level),
            seconds: 0.25,
        });
    }

    /// Into a pipe (where a bar draws nothing) a long solve prints a line
    /// per level, and within a level the states done and the time left;
    /// a short one prints nothing.
    #[test]
    fn into_a_pipe_a_long_solve_prints_a_line_per_level() {
        let buf = Shared::default();
        let bars = SolveBars::lines(625, [Duration::ZERO; 2], Box::new(buf.clone()));
        assert!(bars.current().is_none());
        level(&bars, 1, &[0, 300]);
        level(&bars, 2, &[]);
        let text = buf.text();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3, "{text}");
        assert!(
            lines[0].starts_with("level 1: 300/625 states, 0 s, ") && lines[0].ends_with(" left"),
            "{text}"
        );
        assert_eq!(lines[1], "level 1: +10 new states in 0.2 s");
        assert_eq!(lines[2], "level 2: +20 new states in 0.2 s");

        // a solve shorter than `first` prints nothing; one periodic line
        // per `every` (level 1's at 100 states, not at 200), and after a
        // level's line the periodic one waits its period (none in level 2)
        let hour = Duration::from_secs(3600);
        for (first, every, want) in [(hour, hour, 0), (Duration::ZERO, hour, 3)] {
            let buf = Shared::default();
            let bars = SolveBars::lines(625, [first, every], Box::new(buf.clone()));
            level(&bars, 1, &[100, 200]);
            level(&bars, 2, &[100, 200, 625]);
            assert_eq!(buf.text().lines().count(), want, "{}", buf.text());
        }
    }
}
