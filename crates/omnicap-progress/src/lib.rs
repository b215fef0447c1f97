//! # omnicap-progress
//!
//! The terminal side of a solve's progress, in one place for the two front
//! ends that draw it: the `omnicap` CLI (`compute`, the cached preset of
//! `query`, ...) and the Python package (`omnicap.solve(progress=True)`).
//! The library crates report [`SolveEvent`]s and never draw; this crate
//! turns them into one `indicatif` bar per level on stderr:
//!
//! ```text
//!   level 3 [================>               ]    97241/194481 states (1203 pending) (2s)
//!   level 3 [================================]   194481/194481 states +812 new (4s)
//! ```

use std::sync::Mutex;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use omnicap_core::SolveEvent;

/// The bar's template: level, bar, states done of all, message, elapsed.
pub const TEMPLATE: &str = "{prefix:>9} [{bar:32}] {pos:>9}/{len} states {msg} ({elapsed})";

/// One progress bar per level of a solve, fed by [`SolveBars::on_event`]
/// (callable from the solver's worker threads).
pub struct SolveBars {
    enabled: bool,
    states: u64,
    style: ProgressStyle,
    target: fn() -> ProgressDrawTarget,
    current: Mutex<Option<ProgressBar>>,
}

impl SolveBars {
    /// Bars on stderr for a solve over `states` grid states; `enabled =
    /// false` draws nothing.
    pub fn new(enabled: bool, states: u64) -> Self {
        Self::with_target(enabled, states, ProgressDrawTarget::stderr)
    }

    /// The same, drawn where `target` says (tests draw to a hidden target).
    pub fn with_target(enabled: bool, states: u64, target: fn() -> ProgressDrawTarget) -> Self {
        let style = ProgressStyle::with_template(TEMPLATE)
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
        SolveBars {
            enabled,
            states,
            style,
            target,
            current: Mutex::new(None),
        }
    }

    /// Shows `e`: a new bar when a level starts, its position as the sweep
    /// goes, `+N new` when it ends.
    pub fn on_event(&self, e: SolveEvent) {
        if !self.enabled {
            return;
        }
        let Ok(mut slot) = self.current.lock() else {
            return;
        };
        match e {
            SolveEvent::LevelStarted { level, pending } => {
                let pb = ProgressBar::with_draw_target(Some(self.states), (self.target)());
                pb.set_style(self.style.clone());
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

    /// The bar of the level being solved, if any (for tests).
    pub fn current(&self) -> Option<ProgressBar> {
        self.current.lock().ok().and_then(|s| s.clone())
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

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
    }
}
