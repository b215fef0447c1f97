//! # omnicap-io
//!
//! Everything omnicap reads and writes: robot configurations in TOML
//! ([`config`]), the versioned binary capture-basin database ([`db`]) and the
//! NumPy export of the level table ([`npy`]), the default memory limit
//! of a solve, read from `/proc/meminfo` ([`memory`]), and the one database
//! cache of the CLI, the Python package and its MuJoCo module ([`cache`]:
//! `$OMNICAP_CACHE_DIR`, one file per configuration). Every file is
//! written through [`write_atomic`], which replaces only regular files, and
//! user-named text files are read through [`read_text_file`], which reads
//! only regular files of bounded size.

pub mod cache;
pub mod config;
pub mod db;
mod fsutil;
pub mod memory;
pub mod npy;

pub use config::{load_config, parse_config, render_config};
pub use db::{
    Database, EXTENDED_FORMAT_VERSION, FORMAT_VERSION, MAGIC, PAPER_FORMAT_VERSION,
    SOLE_FORMAT_VERSION, format_version_for,
};
pub use fsutil::{MAX_TEXT_FILE_BYTES, check_write_target, read_text_file, write_atomic};
pub use memory::{MemoryLimit, default_memory_limit};

use std::path::PathBuf;

/// The one error type of `omnicap-io`.
///
/// Messages never repeat their `source` (it is in the error chain:
/// print with `{:#}` in `anyhow`, or walk [`std::error::Error::source`]).
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// Reading or writing a file failed.
    #[error("{action} {path}")]
    File {
        /// `"reading"` or `"writing"`.
        action: &'static str,
        /// The file.
        path: PathBuf,
        /// What the OS said.
        source: std::io::Error,
    },
    /// The path names something that is not a regular file (a directory, a
    /// FIFO, a device; for writes also a symbolic link): omnicap reads and
    /// replaces only regular files.
    #[error("{path} is not a regular file (it is {kind})")]
    NotRegular {
        /// The path.
        path: PathBuf,
        /// What it is instead ("a directory", "a FIFO", ...).
        kind: &'static str,
    },
    /// The input is larger than any valid file of its kind can be.
    #[error("{what} is {len} bytes, more than a valid one can have ({max} bytes)")]
    TooLarge {
        /// The file or section.
        what: String,
        /// Its length, bytes (at least; reading stops past the limit).
        len: u64,
        /// The largest valid length, bytes.
        max: u64,
    },
    /// A TOML configuration does not parse (unknown key, wrong type, syntax).
    #[error("{origin}: {message}")]
    ConfigSyntax {
        /// File name or `<preset>` / `<database>`.
        origin: String,
        /// The parser's message, naming the key and position.
        message: String,
    },
    /// A configuration parses but a value is out of range.
    #[error("{origin}")]
    ConfigInvalid {
        /// File name or `<database>`.
        origin: String,
        /// The failed check, naming the field.
        source: omnicap_core::CoreError,
    },
    /// The file is not an omnicap database (wrong magic).
    #[error("not an omnicap database (magic bytes {found:02x?})")]
    NotOurs {
        /// The first bytes found.
        found: Vec<u8>,
    },
    /// The database was written in a format this reader no longer reads.
    #[error("database format version {found} is too old (this reader reads {min}..={max})")]
    TooOld {
        /// Version in the file.
        found: u32,
        /// Oldest readable version.
        min: u32,
        /// Newest readable version.
        max: u32,
    },
    /// The database was written by a newer omnicap.
    #[error(
        "database format version {found} is newer than this reader (reads up to {max}); upgrade omnicap"
    )]
    TooNew {
        /// Version in the file.
        found: u32,
        /// Newest readable version.
        max: u32,
    },
    /// The file ends before its structure says it should.
    #[error("database truncated: {what} needs {needed} bytes at offset {offset}, file has {len}")]
    Truncated {
        /// The part that is cut off.
        what: String,
        /// Offset of that part.
        offset: u64,
        /// Bytes it needs.
        needed: u64,
        /// File length.
        len: u64,
    },
    /// A checksum does not match: the bytes were altered.
    #[error("database corrupt: checksum of {section} is {found:08x}, expected {expected:08x}")]
    Checksum {
        /// Header or section tag.
        section: String,
        /// CRC-32 computed.
        found: u32,
        /// CRC-32 stored.
        expected: u32,
    },
    /// The structure is wrong although checksums match (reserved bytes set,
    /// sections missing or repeated, values out of range, trailing bytes).
    #[error("database corrupt: {0}")]
    Corrupt(String),
    /// The parts of the database disagree (grid vs configuration, table size).
    #[error("database inconsistent: {0}")]
    Mismatch(String),
}

/// Result with [`IoError`].
pub type Result<T, E = IoError> = std::result::Result<T, E>;
