//! Running the solver from the CLI: progress bars and the cached preset.

use std::time::Instant;

use anyhow::Result;
use omnicap_core::{Basin, Config, Problem, Solve, SolveEvent, SolveOptions};
use omnicap_io::Database;

/// The memory limit of a solve.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct BudgetArgs {
    /// Refuse to solve when the estimated peak memory exceeds this many
    /// bytes (suffixes K, M, G, T; powers of 1024). Default: half of the
    /// available memory (MemAvailable in /proc/meminfo), else 4G.
    #[arg(long, value_name = "BYTES", value_parser = parse_bytes)]
    pub max_memory: Option<u64>,
}

/// `123`, `512M`, `4G`, `1.5G` as bytes.
fn parse_bytes(s: &str) -> Result<u64, String> {
    let t = s.trim();
    let (num, mult) = match t.char_indices().last() {
        Some((i, c)) if c.is_ascii_alphabetic() => {
            let mult: u64 = match c.to_ascii_uppercase() {
                'K' => 1 << 10,
                'M' => 1 << 20,
                'G' => 1 << 30,
                'T' => 1 << 40,
                _ => return Err(format!("{s:?}: unknown suffix {c:?} (use K, M, G or T)")),
            };
            (&t[..i], mult)
        }
        _ => (t, 1),
    };
    let v: f64 = num.parse().map_err(|e| format!("{s:?}: {e}"))?;
    if !(v.is_finite() && v > 0.0) {
        return Err(format!("{s:?}: must be a positive size"));
    }
    let bytes = v * mult as f64;
    if bytes < 1.0 {
        return Err(format!("{s:?}: must be at least 1 byte"));
    }
    Ok(bytes.min(u64::MAX as f64) as u64)
}

/// Solves estimated to take at least this long say so first (with the
/// estimate), unless quiet.
pub const NOTE_SOLVE_S: f64 = 2.0;

/// Solves estimated to take longer than this warn, also under `--json`.
pub const WARN_SOLVE_S: f64 = 30.0;

/// Estimates the solve and refuses it above the memory limit
/// (`omnicap_core::budget::plan`: the fixed tables first, then the sampled
/// cache; the cache budget is lowered to fit the limit where that
/// suffices, and later levels then recompute: slower, same table).
pub fn plan_solve(
    problem: &Problem,
    budget: &BudgetArgs,
) -> Result<(SolveOptions, omnicap_core::budget::SolveEstimate)> {
    let limit = match budget.max_memory {
        Some(bytes) => omnicap_io::MemoryLimit {
            bytes,
            origin: "--max-memory",
        },
        None => omnicap_io::default_memory_limit(),
    };
    let (options, est) = omnicap_core::budget::plan(problem, limit.bytes).map_err(|e| {
        anyhow::anyhow!(
            "{e} ({}); use a smaller --grid or raise --max-memory",
            limit.origin
        )
    })?;
    tracing::info!(
        peak_bytes = est.peak_bytes,
        seconds = est.seconds,
        codes = est.codes,
        cache_fits = est.cache_fits,
        "solve estimate"
    );
    Ok((options, est))
}

/// What a solve of `problem` is and about how long it takes:
/// `M = 20 (194481 states x 441 inputs): about 3 s and 12.0 MiB`.
pub fn estimate_text(problem: &Problem, est: &omnicap_core::budget::SolveEstimate) -> String {
    let grid = problem.grid();
    let choices = problem.model().cop_choices().len();
    format!(
        "M = {} ({} states x {} inputs{}): {} and {} of memory (estimated)",
        grid.m(),
        grid.state_count(),
        grid.input_count(),
        if choices > 1 {
            format!(" x {choices} CoP choices")
        } else {
            String::new()
        },
        omnicap_progress::about(est.seconds),
        omnicap_core::budget::bytes_text(est.peak_bytes)
    )
}

/// How a solve says, before it starts, what it is.
#[derive(Debug, Clone, Copy)]
enum Announce<'a> {
    /// Not at all (the caller reports the solves itself).
    Never,
    /// Only a long solve: a line from [`NOTE_SOLVE_S`], a warning above
    /// [`WARN_SOLVE_S`].
    Long,
    /// Always, the line or warning starting with this name
    /// (`cop: solving M = 20 (...)`).
    Named(&'a str),
}

/// What a solve says before it starts.
#[derive(Debug, PartialEq)]
enum Notice {
    /// A line on stderr, unless quiet.
    Line(String),
    /// A warning, also under `--json`.
    Warning(String),
}

/// The one notice of a solve (none for [`Announce::Never`], or a short
/// solve announced only when [`Announce::Long`]).
fn solve_notice(
    problem: &Problem,
    est: &omnicap_core::budget::SolveEstimate,
    announce: Announce<'_>,
) -> Option<Notice> {
    let name = match announce {
        Announce::Never => return None,
        Announce::Long => String::new(),
        Announce::Named(n) => format!("{n}: "),
    };
    let text = estimate_text(problem, est);
    if est.seconds > WARN_SOLVE_S {
        Some(Notice::Warning(format!("{name}long solve: {text}")))
    } else if est.seconds >= NOTE_SOLVE_S || matches!(announce, Announce::Named(_)) {
        Some(Notice::Line(format!("{name}solving {text}")))
    } else {
        None
    }
}

/// Solves `config`, showing one progress bar per level on stderr unless
/// `quiet`, with the default memory limit. Returns the basin and the
/// solver's wall time in seconds. Runs on the current rayon pool (see
/// [`crate::in_pool`]).
pub fn solve_with_progress(config: &Config, quiet: bool) -> Result<(Basin, f64)> {
    solve_with_budget(config, &BudgetArgs::default(), quiet)
}

/// [`solve_with_progress`] after checking the estimated memory against
/// `budget`.
pub fn solve_with_budget(
    config: &Config,
    budget: &BudgetArgs,
    quiet: bool,
) -> Result<(Basin, f64)> {
    solve_planned(config, budget, quiet, Announce::Long)
}

/// [`solve_with_progress`] of one of several named solves: its one line
/// says which and what it is, whatever its length (`compare-models`:
/// `cop: solving M = 20 (194481 states x 441 inputs x 16 CoP choices):
/// ...`).
pub fn solve_named(config: &Config, name: &str, quiet: bool) -> Result<(Basin, f64)> {
    solve_planned(config, &BudgetArgs::default(), quiet, Announce::Named(name))
}

/// [`solve_with_progress`] with neither bars nor the long-solve line and
/// warning (for callers that report the solves themselves: `bench solve`).
pub fn solve_silently(config: &Config) -> Result<(Basin, f64)> {
    solve_planned(config, &BudgetArgs::default(), true, Announce::Never)
}

fn solve_planned(
    config: &Config,
    budget: &BudgetArgs,
    quiet: bool,
    announce: Announce<'_>,
) -> Result<(Basin, f64)> {
    let problem = Problem::new(config)?;
    let (options, est) = plan_solve(&problem, budget)?;
    match solve_notice(&problem, &est, announce) {
        Some(Notice::Warning(w)) => tracing::warn!("{w}"),
        Some(Notice::Line(line)) => omnicap_progress::note(quiet, &line),
        None => {}
    }
    let bars = omnicap_progress::SolveBars::new(!quiet, problem.grid().state_count() as u64);
    let on_event = |e: SolveEvent| bars.on_event(e);
    let start = Instant::now();
    let basin = Solve::new(&problem)
        .options(&options)
        .observe(&on_event)
        .run()?;
    Ok((basin, start.elapsed().as_secs_f64()))
}

/// The database for `config`: loaded from the cache when present and
/// intact, computed (and cached) otherwise: `omnicap_io::cache`, shared
/// with the Python package (`$OMNICAP_CACHE_DIR`, else
/// `$XDG_CACHE_HOME/omnicap`, else `~/.cache/omnicap`; one file per
/// configuration text, version and format). On a miss (no file, or one
/// that is unusable) it says first, unless `quiet`, that the database is
/// solved now: the first `query` on a configuration solves it before it
/// answers.
pub fn cached_database_noted(config: &Config, quiet: bool) -> Result<Database> {
    let (db, _) = omnicap_io::cache::load_or_solve(config, || -> Result<Database> {
        omnicap_progress::note(quiet, &cache_miss_text(config));
        let (basin, _) = solve_with_progress(config, quiet)?;
        Ok(Database::new(config.clone(), basin)?)
    })?;
    Ok(db)
}

/// The line [`cached_database_noted`] prints on a cache miss.
fn cache_miss_text(config: &Config) -> String {
    let name = crate::robot::slug(config);
    match omnicap_io::cache::path_for(config) {
        Some(p) => format!(
            "{name}: not cached yet; solving it once (saved as {} for the next runs)",
            p.display()
        ),
        None => format!(
            "{name}: solving it (no cache directory: set OMNICAP_CACHE_DIR to keep it between runs)"
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sizes parse to at least one byte (a limit of one byte used to print
    /// as "0.0 MiB"; sizes print by `omnicap_core::budget::bytes_text`).
    #[test]
    fn sizes_parse_to_at_least_one_byte() {
        assert_eq!(parse_bytes("1"), Ok(1));
        assert_eq!(parse_bytes("1K"), Ok(1024));
        assert!(parse_bytes("0.5").unwrap_err().contains("at least 1 byte"));
    }

    /// One notice per solve: a named solve (`compare-models`) says which
    /// with its estimate, short or long, in one line (it printed its own
    /// `cop: solving M = 22` and then the solve's `solving M = 22 (...)`);
    /// an unnamed one only when long; above [`WARN_SOLVE_S`] a warning.
    #[test]
    fn a_solve_says_once_what_it_is() {
        let problem = Problem::new(&Config::nao_paper()).unwrap();
        let (_, mut est) = omnicap_core::budget::plan(&problem, u64::MAX).unwrap();
        let text = |s: f64| {
            let mut e = est.clone();
            e.seconds = s;
            estimate_text(&problem, &e)
        };
        for (seconds, announce, want) in [
            (
                0.5,
                Announce::Named("cop"),
                Some(Notice::Line(format!("cop: solving {}", text(0.5)))),
            ),
            (
                5.0,
                Announce::Named("cop"),
                Some(Notice::Line(format!("cop: solving {}", text(5.0)))),
            ),
            (
                60.0,
                Announce::Named("cop"),
                Some(Notice::Warning(format!("cop: long solve: {}", text(60.0)))),
            ),
            (0.5, Announce::Long, None),
            (
                5.0,
                Announce::Long,
                Some(Notice::Line(format!("solving {}", text(5.0)))),
            ),
            (
                60.0,
                Announce::Long,
                Some(Notice::Warning(format!("long solve: {}", text(60.0)))),
            ),
            (60.0, Announce::Never, None),
        ] {
            est.seconds = seconds;
            assert_eq!(
                solve_notice(&problem, &est, announce),
                want,
                "{seconds} s, {announce:?}"
            );
        }
    }
}
