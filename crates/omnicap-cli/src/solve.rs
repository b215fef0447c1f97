//! Running the solver from the CLI: progress bars and the cached preset.

use std::path::PathBuf;
use std::sync::Mutex;
use std::time::Instant;

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use omnicap_core::{Basin, Config, Problem, SolveEvent, SolveOptions, solve};
use omnicap_io::Database;

/// Solves `config`, showing one progress bar per level on stderr unless
/// `quiet`. Returns the basin and the solver's wall time in seconds.
pub fn solve_with_progress(
    config: &Config,
    threads: Option<usize>,
    quiet: bool,
) -> Result<(Basin, f64)> {
    let problem = Problem::new(config)?;
    let bar: Mutex<Option<ProgressBar>> = Mutex::new(None);
    let style = ProgressStyle::with_template(
        "{prefix:>9} [{bar:32}] {pos:>9}/{len} states {msg} ({elapsed})",
    )
    .unwrap_or_else(|_| ProgressStyle::default_bar())
    .progress_chars("=> ");
    let on_event = |e: SolveEvent| {
        if quiet {
            return;
        }
        let Ok(mut slot) = bar.lock() else { return };
        match e {
            SolveEvent::LevelStarted { level, pending } => {
                let pb = ProgressBar::with_draw_target(
                    Some(problem.grid().state_count() as u64),
                    ProgressDrawTarget::stderr(),
                );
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
    };
    let options = SolveOptions {
        threads,
        ..SolveOptions::default()
    };
    let start = Instant::now();
    let basin = solve(&problem, &options, &on_event, None)?;
    Ok((basin, start.elapsed().as_secs_f64()))
}

/// Where the database of a configuration is cached between runs:
/// `$OMNICAP_CACHE_DIR`, else `$XDG_CACHE_HOME/omnicap`, else `~/.cache/omnicap`.
pub fn cache_path(config: &Config) -> Option<PathBuf> {
    let dir = std::env::var_os("OMNICAP_CACHE_DIR")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("XDG_CACHE_HOME").map(|d| PathBuf::from(d).join("omnicap")))
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache/omnicap")))?;
    // The file name carries a hash of the whole configuration text and of
    // this build's version, so a newer solver never reuses an older table.
    let text = format!(
        "{}\nomnicap {} format {}",
        omnicap_io::render_config(config),
        env!("CARGO_PKG_VERSION"),
        omnicap_io::FORMAT_VERSION
    );
    let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x100_0000_01b3)
    });
    Some(dir.join(format!("{}-{hash:016x}.ocdb", crate::robot::slug(config))))
}

/// The database for `config`: loaded from the cache when present and
/// intact, computed (and cached) otherwise.
pub fn cached_database(config: &Config, quiet: bool) -> Result<Database> {
    let path = cache_path(config);
    if let Some(p) = path.as_ref().filter(|p| p.exists()) {
        {
            match Database::load(p) {
                Ok(db) if &db.config == config => return Ok(db),
                Ok(_) => {
                    tracing::warn!(path = %p.display(), "cached database is for another configuration; recomputing")
                }
                Err(e) => {
                    tracing::warn!(path = %p.display(), error = %e, "cached database unusable; recomputing")
                }
            }
        }
    }
    let (basin, _) = solve_with_progress(config, None, quiet)?;
    let db = Database::new(config.clone(), basin)?;
    if let Some(p) = &path {
        let saved = p
            .parent()
            .map(std::fs::create_dir_all)
            .transpose()
            .context("creating the cache directory")
            .and_then(|_| db.save(p).map_err(Into::into));
        if let Err(e) = saved {
            tracing::warn!(error = %e, "could not cache the database");
        }
    }
    Ok(db)
}
