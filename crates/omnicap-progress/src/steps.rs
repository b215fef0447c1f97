//! Progress of a front end's long steps on stderr (the CLI's sweeps,
//! benchmarks, comparisons), so that no step runs for more than a few
//! seconds in silence.
//!
//! On a terminal a step shows an indicatif bar (with the time left); into
//! a pipe or a file, where indicatif draws nothing, a step that lasts more
//! than [`PLAIN_FIRST_S`] seconds prints a line then and one every
//! [`PLAIN_EVERY_S`] seconds after, with what is done and about how long
//! is left (shorter steps print nothing; [`crate::lines`]). `--json` hides
//! both, as it hides the solver's bars. [`note`] prints one line saying
//! what is happening (the same on a terminal and in a pipe).

use std::io::{IsTerminal as _, Write};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::lines::{Lines, PLAIN_EVERY_S, PLAIN_FIRST_S, progress_line};

/// Prints one line about what is happening on stderr, unless `quiet`.
pub fn note(quiet: bool, line: &str) {
    if !quiet {
        eprintln!("{line}");
    }
}

/// The progress of one step: `total` units of work, shown as
/// `label [bar] done/total unit`. Units may weigh differently
/// ([`Progress::weighted`]); the time left counts their weights.
pub struct Progress {
    bar: ProgressBar,
    plain: Option<Plain>,
    /// Cumulative weights `cum[k]`: the work of the first k units (the
    /// last is the whole); `None`: every unit weighs the same.
    cum: Option<Vec<f64>>,
    total: u64,
    /// Units done.
    done: AtomicU64,
}

/// The weighted bar's length: its position is the done fraction of it.
const BAR_SCALE: f64 = 10_000.0;

/// The line form, for a stderr that is not a terminal.
struct Plain {
    label: String,
    unit: String,
    lines: Lines,
}

impl Progress {
    /// A bar on a terminal, lines otherwise, nothing when `quiet`.
    pub fn new(quiet: bool, total: u64, label: &str, unit: &str) -> Self {
        Self::build(quiet, total, None, label, unit)
    }

    /// [`Progress::new`] for units of unequal work: unit k weighs
    /// `weights[k]` (estimated seconds, say); the bar and the time left
    /// follow the weights, the count the units (on a terminal the count is
    /// in the message: `run 3/20 at M = 30`).
    pub fn weighted(quiet: bool, weights: &[f64], label: &str, unit: &str) -> Self {
        let mut cum = vec![0.0];
        for w in weights {
            let w = if w.is_finite() && *w > 0.0 { *w } else { 0.0 };
            cum.push(cum[cum.len() - 1] + w);
        }
        let cum = (cum[cum.len() - 1] > 0.0).then_some(cum);
        Self::build(quiet, weights.len() as u64, cum, label, unit)
    }

    fn build(quiet: bool, total: u64, cum: Option<Vec<f64>>, label: &str, unit: &str) -> Self {
        let mut p = if quiet {
            Self::hidden()
        } else if std::io::stderr().is_terminal() {
            let (len, template) = if cum.is_some() {
                (
                    BAR_SCALE as u64,
                    "{prefix} [{bar:32}] {msg} ({elapsed}, about {eta} left)".to_string(),
                )
            } else {
                (
                    total,
                    format!(
                        "{{prefix}} [{{bar:32}}] {{pos}}/{{len}} {unit}{{msg}} ({{elapsed}}, about {{eta}} left)"
                    ),
                )
            };
            let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
            bar.set_style(
                ProgressStyle::with_template(&template)
                    .unwrap_or_else(|_| ProgressStyle::default_bar())
                    .progress_chars("=> "),
            );
            bar.set_prefix(label.to_string());
            Self {
                bar,
                plain: None,
                cum: None,
                total,
                done: AtomicU64::new(0),
            }
        } else {
            Self::lines(
                total,
                label,
                unit,
                [PLAIN_FIRST_S, PLAIN_EVERY_S].map(Duration::from_secs_f64),
                Box::new(std::io::stderr()),
            )
        };
        p.total = total;
        p.cum = cum;
        p
    }

    /// Shows nothing.
    pub fn hidden() -> Self {
        Self {
            bar: ProgressBar::hidden(),
            plain: None,
            cum: None,
            total: 0,
            done: AtomicU64::new(0),
        }
    }

    /// The line form into `out`: the first line `first` into the step,
    /// then one at most every `every`.
    fn lines(
        total: u64,
        label: &str,
        unit: &str,
        first_every: [Duration; 2],
        out: Box<dyn Write + Send>,
    ) -> Self {
        Self {
            bar: ProgressBar::hidden(),
            plain: Some(Plain {
                label: label.to_string(),
                unit: unit.to_string(),
                lines: Lines::new(first_every, out),
            }),
            cum: None,
            total,
            done: AtomicU64::new(0),
        }
    }

    /// The fraction of the work that `done` units are.
    fn fraction(&self, done: u64) -> f64 {
        match &self.cum {
            Some(cum) => {
                let k = (done as usize).min(cum.len() - 1);
                cum[k] / cum[cum.len() - 1]
            }
            None => done as f64 / self.total.max(1) as f64,
        }
    }

    /// `done` units are done (any thread).
    pub fn set_position(&self, done: u64) {
        self.done.store(done, Ordering::Relaxed);
        if self.cum.is_some() {
            self.bar
                .set_position((BAR_SCALE * self.fraction(done)).round() as u64);
        } else {
            self.bar.set_position(done);
        }
        if let Some(p) = &self.plain {
            p.report(done, self.total, self.fraction(done));
        }
    }

    /// One more unit is done.
    pub fn inc(&self) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        self.set_position(done);
    }

    /// What the bar is at now, shown after its count on a terminal
    /// (`, M = 20`), or instead of it for a weighted one.
    pub fn set_message(&self, msg: String) {
        self.bar.set_message(msg);
    }

    /// One line on stderr above the bar (or between the lines).
    pub fn note(&self, line: &str) {
        match &self.plain {
            Some(p) => p.lines.write(line),
            None if !self.bar.is_hidden() => self.bar.println(line),
            None => {}
        }
    }

    /// Runs `f` (which prints on stdout) with the bar cleared meanwhile.
    pub fn suspend<R>(&self, f: impl FnOnce() -> R) -> R {
        self.bar.suspend(f)
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl Plain {
    /// A line `label: done/total unit, T s, about L left` when one is due
    /// (`fraction`: the part of the work done, for the time left).
    fn report(&self, done: u64, total: u64, fraction: f64) {
        if done == 0 || fraction <= 0.0 {
            return;
        }
        let Some(elapsed) = self.lines.due() else {
            return;
        };
        self.lines.write(&progress_line(
            &self.label,
            done,
            total,
            &self.unit,
            elapsed,
            fraction,
        ));
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::lines::Shared;

    /// Into a pipe a step says how far it is and about how long is left,
    /// once it has run `first`, then at most once per `every`.
    #[test]
    fn lines_say_what_and_how_long() {
        let buf = Shared::default();
        let p = Progress::lines(
            8,
            "push sweep",
            "directions",
            [Duration::ZERO; 2],
            Box::new(buf.clone()),
        );
        p.set_position(2);
        p.note("a note");
        p.inc();
        p.finish();
        let text = buf.text();
        let lines: Vec<&str> = text.lines().collect();
        assert!(
            lines[0].starts_with("push sweep: 2/8 directions, ") && lines[0].ends_with(" left"),
            "{text}"
        );
        assert_eq!(lines[1], "a note");
        assert!(
            lines[2].starts_with("push sweep: 3/8 directions, "),
            "{text}"
        );
        assert_eq!(lines.len(), 3, "{text}");
        // a short step prints nothing; after the first line, one per period
        let hour = Duration::from_secs(3600);
        for (first, every, want) in [(hour, hour, 0), (Duration::ZERO, hour, 1)] {
            let buf = Shared::default();
            let p = Progress::lines(8, "x", "u", [first, every], Box::new(buf.clone()));
            for done in 1..=8 {
                p.set_position(done);
            }
            assert_eq!(buf.text().lines().count(), want, "{}", buf.text());
        }
    }

    /// Weighted units: the time left follows the weights (a run at
    /// M = 40 weighs more than one at M = 10).
    #[test]
    fn the_time_left_follows_the_weights() {
        let buf = Shared::default();
        let mut p = Progress::lines(
            4,
            "bench",
            "runs",
            [Duration::ZERO; 2],
            Box::new(buf.clone()),
        );
        p.cum = Progress::weighted(true, &[1.0, 1.0, 1.0, 297.0], "", "").cum;
        assert_eq!(p.fraction(3), 0.01);
        assert_eq!(p.fraction(4), 1.0);
        std::thread::sleep(Duration::from_millis(30));
        p.inc();
        p.inc();
        p.inc();
        let text = buf.text();
        let last = text.lines().last().unwrap();
        // 1 % of the work in >= 30 ms: at least 99 x 30 ms = 3 s left (by
        // the count, 3 of 4 runs, it would be a third of the time spent)
        let left: f64 = last
            .strip_prefix("bench: 3/4 runs, ")
            .and_then(|r| r.split_once(" s, about "))
            .and_then(|(_, r)| r.strip_suffix(" s left").or(r.strip_suffix(" min left")))
            .unwrap_or_else(|| panic!("{text}"))
            .parse()
            .unwrap();
        assert!(left >= 3.0, "{text}");
        // weights that are all zero or not finite: units count alike
        let q = Progress::weighted(true, &[0.0, f64::NAN], "", "");
        assert!(q.cum.is_none());
    }

    /// `--json` (quiet): nothing at all.
    #[test]
    fn quiet_shows_nothing() {
        let p = Progress::new(true, 5, "x", "u");
        assert!(p.bar.is_hidden() && p.plain.is_none());
        p.set_position(3);
        p.note("not shown");
    }
}
