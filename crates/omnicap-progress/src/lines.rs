//! The line form of progress, for a stderr that is not a terminal (a pipe,
//! a file, a notebook), where indicatif draws nothing: what a long step
//! ([`crate::Progress`]) and a long solve ([`crate::SolveBars`]) print
//! instead of their bars, and when.

use std::io::Write;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Seconds into a step before its first progress line where stderr is not
/// a terminal.
pub const PLAIN_FIRST_S: f64 = 2.0;

/// Seconds between two progress lines where stderr is not a terminal.
pub const PLAIN_EVERY_S: f64 = 10.0;

/// A duration for a person: `under a second`, `about 40 s`, `about 6 min`
/// (estimates are rough; their digits would promise more).
pub fn about(seconds: f64) -> String {
    if !seconds.is_finite() {
        "an unknown time".into()
    } else if seconds < 1.0 {
        "under a second".into()
    } else if seconds < 120.0 {
        format!("about {seconds:.0} s")
    } else {
        format!("about {:.0} min", seconds / 60.0)
    }
}

/// `label: done/total unit, T s, about L left`, the time left `L` from
/// the `elapsed` seconds and the `fraction` of the work they did.
pub(crate) fn progress_line(
    label: &str,
    done: u64,
    total: u64,
    unit: &str,
    elapsed: f64,
    fraction: f64,
) -> String {
    let left = elapsed * (1.0 - fraction).max(0.0) / fraction;
    format!(
        "{label}: {done}/{total} {unit}, {elapsed:.0} s, {} left",
        about(left)
    )
}

/// Progress lines into `out`: none in the first `first` of the work, then
/// one at most every `every` (callable from any thread).
pub(crate) struct Lines {
    start: Instant,
    first: Duration,
    every: Duration,
    /// Time into the work when the next periodic line is due.
    next: Mutex<Duration>,
    out: Mutex<Box<dyn Write + Send>>,
}

impl Lines {
    /// Lines from now on, `[first, every]`.
    pub(crate) fn new([first, every]: [Duration; 2], out: Box<dyn Write + Send>) -> Self {
        Lines {
            start: Instant::now(),
            first,
            every,
            next: Mutex::new(first),
            out: Mutex::new(out),
        }
    }

    /// The seconds into the work if a periodic line is due now (the next
    /// is then due `every` later), else `None`.
    pub(crate) fn due(&self) -> Option<f64> {
        let into = self.start.elapsed();
        let mut next = self.next.lock().ok()?;
        if into < *next {
            return None;
        }
        *next = into + self.every;
        Some(into.as_secs_f64())
    }

    /// True once the work has run `first`: long work, whose milestones
    /// (a solve's levels) each get a line. The next periodic line is then
    /// due `every` after now.
    pub(crate) fn long(&self) -> bool {
        let into = self.start.elapsed();
        if into < self.first {
            return false;
        }
        if let Ok(mut next) = self.next.lock() {
            *next = into + self.every;
        }
        true
    }

    /// Writes `line` (and a newline).
    pub(crate) fn write(&self, line: &str) {
        if let Ok(mut out) = self.out.lock() {
            // a failed write to stderr leaves nothing to report it to
            let _ = writeln!(out, "{line}");
        }
    }
}

/// A writer into a shared buffer, for the tests.
#[cfg(test)]
#[derive(Clone, Default)]
pub(crate) struct Shared(std::sync::Arc<Mutex<Vec<u8>>>);

#[cfg(test)]
#[allow(clippy::unwrap_used)]
impl Write for Shared {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        self.0.lock().unwrap().extend_from_slice(b);
        Ok(b.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
impl Shared {
    pub(crate) fn text(&self) -> String {
        String::from_utf8(self.0.lock().unwrap().clone()).unwrap()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_as_estimates() {
        assert_eq!(about(0.2), "under a second");
        assert_eq!(about(3.4), "about 3 s");
        assert_eq!(about(400.0), "about 7 min");
        assert_eq!(about(f64::NAN), "an unknown time");
    }
}
