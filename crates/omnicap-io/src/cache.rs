//! The database cache shared by the CLI, the Python package and its MuJoCo
//! module: one directory, one file name per configuration, one rule.
//!
//! - Directory ([`dir`]): `$OMNICAP_CACHE_DIR`, else
//!   `$XDG_CACHE_HOME/omnicap`, else `$HOME/.cache/omnicap` (an empty
//!   variable counts as unset, as the XDG base-directory rules say).
//! - File ([`path_for`]): `<slug>-<hash>.ocdb`, the slug naming the robot,
//!   grid and model ([`slug`]) and the hash (64-bit FNV-1a) taken over the
//!   whole configuration text ([`crate::render_config`]), this build's
//!   version and the database format version the configuration is written
//!   in, so that a newer solver never reuses an older table.
//! - Use ([`load_or_solve`]): a file that loads intact and holds exactly the
//!   configuration asked for is used; anything else (missing, unreadable,
//!   corrupt, another configuration under a colliding name) is solved again
//!   and the cache is written through [`crate::write_atomic`] (readers in
//!   other processes see the old file or the whole new one). A cache that
//!   cannot be read or written costs a solve, never an error; why is logged
//!   with `tracing` (this crate never prints).

use std::ffi::OsString;
use std::path::{Path, PathBuf};

use omnicap_core::Config;

use crate::{Database, Result};

/// The environment variable naming the cache directory.
pub const CACHE_DIR_VAR: &str = "OMNICAP_CACHE_DIR";

/// The cache directory from the process environment (see the module docs);
/// `None` when none of the variables is set.
pub fn dir() -> Option<PathBuf> {
    dir_from(|name| std::env::var_os(name))
}

/// The cache directory from the environment that `var` reads (see the
/// module docs); [`dir`] reads the process's.
pub fn dir_from(var: impl Fn(&str) -> Option<OsString>) -> Option<PathBuf> {
    let set = |name: &str| var(name).filter(|v| !v.is_empty()).map(PathBuf::from);
    set(CACHE_DIR_VAR)
        .or_else(|| set("XDG_CACHE_HOME").map(|d| d.join("omnicap")))
        .or_else(|| set("HOME").map(|h| h.join(".cache").join("omnicap")))
}

/// A short name for file names and reports: `<name>-m<M>-<zero_step>`, and
/// for the extended model `-cop<R>x<K>` and `-ds<T_ds in ms>` after it
/// (characters other than ASCII letters, digits and `-` of the name become
/// `_`; no name is `robot`).
pub fn slug(config: &Config) -> String {
    let name = config.name.as_deref().unwrap_or("robot");
    let clean: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    let mut out = format!(
        "{clean}-m{}-{}",
        config.analysis.grid,
        config.analysis.zero_step.as_str()
    );
    let cop = config.analysis.cop;
    if !cop.is_paper() {
        out.push_str(&format!("-cop{}x{}", cop.rings, cop.directions));
    }
    let t_ds = config.robot.double_support_s;
    if t_ds != 0.0 {
        out.push_str(&format!("-ds{}", t_ds * 1e3));
    }
    out
}

/// The cache file's name for `config` (see the module docs), without the
/// directory.
pub fn file_name(config: &Config) -> String {
    let text = format!(
        "{}\nomnicap {} format {}",
        crate::render_config(config),
        env!("CARGO_PKG_VERSION"),
        crate::format_version_for(config)
    );
    // FNV-1a, 64 bits: stable across builds and platforms (std's hasher is not)
    let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
    });
    format!("{}-{hash:016x}.ocdb", slug(config))
}

/// Where the database of `config` is cached: [`file_name`] in [`dir`];
/// `None` when there is no cache directory.
pub fn path_for(config: &Config) -> Option<PathBuf> {
    dir().map(|d| d.join(file_name(config)))
}

/// The cached database of `config` at `path`, when that file loads intact
/// and holds exactly `config`; `None` otherwise (a missing file silently,
/// anything else with a `tracing` warning naming the file).
pub fn load_at(path: &Path, config: &Config) -> Option<Database> {
    if !path.exists() {
        return None;
    }
    match Database::load(path) {
        Ok(db) if db.config() == config => {
            tracing::debug!(path = %path.display(), "cached database used");
            Some(db)
        }
        Ok(_) => {
            tracing::warn!(path = %path.display(), "cached database is for another configuration; recomputing");
            None
        }
        Err(e) => {
            tracing::warn!(path = %path.display(), error = %e, "cached database unusable; recomputing");
            None
        }
    }
}

/// Writes `db` to `path`, creating the directory (through
/// [`crate::write_atomic`]).
pub fn save_at(path: &Path, db: &Database) -> Result<()> {
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|source| crate::IoError::File {
            action: "creating the cache directory for",
            path: path.to_path_buf(),
            source,
        })?;
    }
    db.save(path)
}

/// Where a database came from in [`load_or_solve`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CacheOutcome {
    /// Loaded from this cache file.
    Loaded(PathBuf),
    /// Solved, and written to this cache file.
    Saved(PathBuf),
    /// Solved; there is no cache directory or the file could not be
    /// written (logged).
    NotCached,
}

/// The database of `config`: the cached one (the module docs' rule), else
/// what `solve` returns, which is then cached. Errors are `solve`'s only: a
/// cache that cannot be read or written is logged and costs a solve.
pub fn load_or_solve<E>(
    config: &Config,
    solve: impl FnOnce() -> std::result::Result<Database, E>,
) -> std::result::Result<(Database, CacheOutcome), E> {
    load_or_solve_at(path_for(config).as_deref(), config, solve)
}

/// [`load_or_solve`] with the cache file `path` (`None`: no cache).
pub fn load_or_solve_at<E>(
    path: Option<&Path>,
    config: &Config,
    solve: impl FnOnce() -> std::result::Result<Database, E>,
) -> std::result::Result<(Database, CacheOutcome), E> {
    if let Some(db) = path.and_then(|p| load_at(p, config)) {
        return Ok((
            db,
            CacheOutcome::Loaded(path.map(Path::to_path_buf).unwrap_or_default()),
        ));
    }
    let db = solve()?;
    let outcome = match path {
        None => CacheOutcome::NotCached,
        Some(p) => match save_at(p, &db) {
            Ok(()) => CacheOutcome::Saved(p.to_path_buf()),
            Err(e) => {
                tracing::warn!(path = %p.display(), error = %e, "could not cache the database");
                CacheOutcome::NotCached
            }
        },
    };
    Ok((db, outcome))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    fn env<'a>(vars: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<OsString> + 'a {
        move |name| {
            vars.iter()
                .find(|(k, _)| *k == name)
                .map(|(_, v)| OsString::from(v))
        }
    }

    /// One variable, then XDG, then HOME; empty counts as unset.
    #[test]
    fn the_directory_follows_one_variable_then_xdg_then_home() {
        let all = [
            ("OMNICAP_CACHE_DIR", "/a"),
            ("XDG_CACHE_HOME", "/x"),
            ("HOME", "/h"),
        ];
        assert_eq!(dir_from(env(&all)), Some(PathBuf::from("/a")));
        let xdg = [
            ("OMNICAP_CACHE_DIR", ""),
            ("XDG_CACHE_HOME", "/x"),
            ("HOME", "/h"),
        ];
        assert_eq!(dir_from(env(&xdg)), Some(PathBuf::from("/x/omnicap")));
        let home = [("XDG_CACHE_HOME", ""), ("HOME", "/h")];
        assert_eq!(
            dir_from(env(&home)),
            Some(PathBuf::from("/h/.cache/omnicap"))
        );
        assert_eq!(dir_from(env(&[])), None);
        // the MuJoCo module's old variable is not read
        assert_eq!(dir_from(env(&[("OMNICAP_CACHE", "/old")])), None);
    }

    /// The key: the whole configuration text, so any change of a value
    /// gives another file; the name is the slug and 16 hex digits.
    #[test]
    fn the_file_name_keys_on_the_whole_configuration() {
        let a = Config::nao_paper();
        let name = file_name(&a);
        assert!(
            name.starts_with("nao-paper-m20-disk-") && name.ends_with(".ocdb"),
            "{name}"
        );
        assert_eq!(name.len(), "nao-paper-m20-disk-".len() + 16 + 5);
        assert_eq!(file_name(&a.clone()), name);
        let mut b = a.clone();
        b.robot.swing_speed_mps += 1e-9;
        assert_ne!(file_name(&b), name);
    }

    fn small() -> Config {
        let mut c = Config::nao_paper();
        c.analysis.grid = 4;
        c
    }

    fn solved(c: &Config) -> Database {
        let p = omnicap_core::Problem::new(c).unwrap();
        let basin = omnicap_core::Solve::new(&p).run().unwrap();
        Database::new(c.clone(), basin).unwrap()
    }

    /// Solve once, then load; a file holding another configuration, or a
    /// corrupt one, is solved again and replaced; an unwritable cache only
    /// costs the solve.
    #[test]
    fn load_or_solve_solves_once_and_replaces_bad_files() {
        let d = std::env::temp_dir().join(format!("omnicap-io-cache-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        let c = small();
        let path = d.join("sub").join(file_name(&c));
        let solves = std::cell::Cell::new(0);
        let run = |p: Option<&Path>| {
            load_or_solve_at::<()>(p, &c, || {
                solves.set(solves.get() + 1);
                Ok(solved(&c))
            })
            .unwrap()
        };
        let (db, o) = run(Some(&path));
        assert_eq!(o, CacheOutcome::Saved(path.clone()));
        let (again, o) = run(Some(&path));
        assert_eq!(o, CacheOutcome::Loaded(path.clone()));
        assert_eq!(again.levels(), db.levels());
        // another configuration under this name
        let mut other = c.clone();
        other.analysis.grid = 5;
        solved(&other).save(&path).unwrap();
        assert_eq!(run(Some(&path)).1, CacheOutcome::Saved(path.clone()));
        // a corrupt file
        std::fs::write(&path, b"not a database").unwrap();
        assert_eq!(run(Some(&path)).1, CacheOutcome::Saved(path.clone()));
        assert_eq!(run(Some(&path)).1, CacheOutcome::Loaded(path.clone()));
        // a directory where the file would go: solved, not cached
        let blocked = d.join("blocked");
        std::fs::create_dir_all(blocked.join("x.ocdb")).unwrap();
        assert_eq!(
            run(Some(&blocked.join("x.ocdb"))).1,
            CacheOutcome::NotCached
        );
        assert_eq!(run(None).1, CacheOutcome::NotCached);
        assert_eq!(solves.get(), 5);
        let _ = std::fs::remove_dir_all(&d);
    }
}
