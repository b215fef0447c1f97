//! Progress of the long steps on stderr, so that no step runs for more
//! than a few seconds in silence.
//!
//! On a terminal a step shows an indicatif bar (with the time left); into
//! a pipe or a file, where indicatif draws nothing, it prints a line when
//! it starts and then at most one line every [`PLAIN_EVERY_S`] seconds
//! with what is done and about how long is left. `--json` hides both, as
//! it hides the solver's bars. [`note`] prints one line saying what is
//! happening (the same on a terminal and in a pipe).

use std::io::{IsTerminal as _, Write};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Seconds between two progress lines where stderr is not a terminal.
pub const PLAIN_EVERY_S: f64 = 10.0;

/// Prints one line about what is happening on stderr, unless `quiet`.
pub fn note(quiet: bool, line: &str) {
    if !quiet {
        eprintln!("{line}");
    }
}

/// The progress of one step: `total` units of work, shown as
/// `label [bar] done/total unit`.
pub struct Progress {
    bar: ProgressBar,
    plain: Option<Plain>,
}

/// The line form, for a stderr that is not a terminal.
struct Plain {
    label: String,
    unit: String,
    total: u64,
    start: Instant,
    every: Duration,
    /// When the last line was printed.
    last: Mutex<Instant>,
    out: Mutex<Box<dyn Write + Send>>,
}

impl Progress {
    /// A bar on a terminal, lines otherwise, nothing when `quiet`.
    pub fn new(quiet: bool, total: u64, label: &str, unit: &str) -> Self {
        if quiet {
            Self::hidden()
        } else if std::io::stderr().is_terminal() {
            let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
            bar.set_style(
                ProgressStyle::with_template(&format!(
                    "{{prefix}} [{{bar:32}}] {{pos}}/{{len}} {unit} {{msg}} ({{elapsed}}, about {{eta}} left)"
                ))
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
            );
            bar.set_prefix(label.to_string());
            Self { bar, plain: None }
        } else {
            Self::lines(
                total,
                label,
                unit,
                Duration::from_secs_f64(PLAIN_EVERY_S),
                Box::new(std::io::stderr()),
            )
        }
    }

    /// Shows nothing.
    pub fn hidden() -> Self {
        Self {
            bar: ProgressBar::hidden(),
            plain: None,
        }
    }

    /// The line form into `out`, a line at most every `every`; prints the
    /// first line (`label: 0/total unit`) now.
    fn lines(
        total: u64,
        label: &str,
        unit: &str,
        every: Duration,
        mut out: Box<dyn Write + Send>,
    ) -> Self {
        let bar = ProgressBar::hidden();
        bar.set_length(total);
        // a failed write to stderr leaves nothing to report it to
        let _ = writeln!(out, "{label}: 0/{total} {unit}");
        let now = Instant::now();
        Self {
            bar,
            plain: Some(Plain {
                label: label.to_string(),
                unit: unit.to_string(),
                total,
                start: now,
                every,
                last: Mutex::new(now),
                out: Mutex::new(out),
            }),
        }
    }

    /// `done` units are done (any thread).
    pub fn set_position(&self, done: u64) {
        self.bar.set_position(done);
        if let Some(p) = &self.plain {
            p.report(done);
        }
    }

    /// One more unit is done.
    pub fn inc(&self) {
        self.bar.inc(1);
        if let Some(p) = &self.plain {
            p.report(self.bar.position());
        }
    }

    /// What the bar is at now (shown beside it on a terminal).
    pub fn set_message(&self, msg: String) {
        self.bar.set_message(msg);
    }

    /// One line on stderr above the bar (or between the lines).
    pub fn note(&self, line: &str) {
        match &self.plain {
            Some(p) => {
                if let Ok(mut out) = p.out.lock() {
                    let _ = writeln!(out, "{line}");
                }
            }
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
    /// A line `label: done/total unit, T s, about L s left` when the last
    /// one is `every` old.
    fn report(&self, done: u64) {
        let now = Instant::now();
        let Ok(mut last) = self.last.lock() else {
            return;
        };
        if now.duration_since(*last) < self.every || done == 0 {
            return;
        }
        *last = now;
        drop(last);
        let elapsed = now.duration_since(self.start).as_secs_f64();
        let left = elapsed * (self.total.saturating_sub(done)) as f64 / done as f64;
        if let Ok(mut out) = self.out.lock() {
            let _ = writeln!(
                out,
                "{}: {done}/{} {}, {elapsed:.0} s, about {left:.0} s left",
                self.label, self.total, self.unit
            );
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use std::sync::Arc;

    /// A writer into a shared buffer.
    #[derive(Clone, Default)]
    struct Shared(Arc<Mutex<Vec<u8>>>);
    impl Write for Shared {
        fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
            self.0.lock().unwrap().extend_from_slice(b);
            Ok(b.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }
    impl Shared {
        fn text(&self) -> String {
            String::from_utf8(self.0.lock().unwrap().clone()).unwrap()
        }
    }

    /// Into a pipe a step says what it is when it starts, then how far it
    /// is and about how long is left, at most once per period.
    #[test]
    fn lines_say_what_and_how_long() {
        let buf = Shared::default();
        let p = Progress::lines(
            8,
            "push sweep",
            "directions",
            Duration::ZERO,
            Box::new(buf.clone()),
        );
        p.set_position(2);
        p.note("a note");
        p.inc();
        p.finish();
        let text = buf.text();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "push sweep: 0/8 directions");
        assert!(
            lines[1].starts_with("push sweep: 2/8 directions, ") && lines[1].ends_with(" s left"),
            "{text}"
        );
        assert_eq!(lines[2], "a note");
        assert!(
            lines[3].starts_with("push sweep: 3/8 directions, "),
            "{text}"
        );
        assert_eq!(lines.len(), 4, "{text}");
        // a long period: only the first line
        let buf = Shared::default();
        let p = Progress::lines(
            8,
            "x",
            "u",
            Duration::from_secs(3600),
            Box::new(buf.clone()),
        );
        p.set_position(7);
        assert_eq!(buf.text(), "x: 0/8 u\n");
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
