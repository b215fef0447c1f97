//! The capture-basin database file.
//!
//! All integers little-endian. Layout of format versions 1 and 2:
//!
//! ```text
//! file header, 32 bytes
//!   0..8    magic  "OMNICAP\x1a"
//!   8..12   format version (u32) = 1 or 2
//!   12..16  number of sections (u32)
//!   16..28  reserved, must be zero
//!   28..32  CRC-32 of bytes 0..28
//! then each section: a 24-byte header and its payload
//!   0..4    tag: "CONF" | "GRID" | "LEVL" | "STAT"
//!   4..12   payload length (u64)
//!   12..16  CRC-32 of the payload
//!   16..24  reserved, must be zero
//! sections
//!   CONF    the configuration as TOML text (UTF-8)
//!   GRID    M (u32), reserved u32 = 0, then min and max (f64) of the four
//!           axes r_cp, theta_cp, r_sw, theta_sw: 72 bytes
//!   LEVL    the (M+1)^4 level table, u8, C order over
//!           (r_cp, theta_cp, r_sw, theta_sw); 255 = not capturable
//!   STAT    number of levels L (u32), then |P_N \ P_{N-1}| (u64) for N = 1..=L
//! ```
//! Version 2 adds the extended model's keys (`[analysis.cop]`,
//! `robot.double_support_s`) to the configuration; the layout is the same.
//! A writer uses the oldest version that holds its configuration: version 1
//! for the paper's model (byte for byte what earlier builds wrote, and
//! readable by them), version 2 otherwise, which earlier builds refuse as
//! newer than they read instead of misreading it. A version 1 file whose
//! configuration has extension keys is corrupt.
//!
//! Version 3 adds `[robot.sole]` (feet.md F1) to the configuration and
//! level 0 to `LEVL`, held by exactly the balanced grid states (the ICP
//! inside the support sole, F3); `STAT` still counts N = 1..=L, the
//! balanced count being the table's. Only configurations with a sole are
//! written as version 3 (a disk file keeps version 1 or 2, byte for
//! byte); a version 1 or 2 file holding a sole is corrupt.
//!
//! The file ends right after the last section. A reader checks, in this
//! order: magic ([`IoError::NotOurs`]), version ([`IoError::TooOld`],
//! [`IoError::TooNew`]), lengths ([`IoError::Truncated`]), checksums
//! ([`IoError::Checksum`]), structure ([`IoError::Corrupt`]) and agreement
//! of the parts ([`IoError::Mismatch`]).

use std::io::Read;
use std::path::Path;

use omnicap_core::config::MAX_GRID;
use omnicap_core::{Basin, Config, CoreError, MAX_LEVEL, Problem};

use crate::config::{parse_config, render_config};
use crate::{IoError, Result};

/// First eight bytes of every omnicap database.
pub const MAGIC: [u8; 8] = *b"OMNICAP\x1a";
/// Newest format version this build writes and reads (for configurations
/// of the extended model; the paper's model is written as
/// [`PAPER_FORMAT_VERSION`]).
pub const FORMAT_VERSION: u32 = SOLE_FORMAT_VERSION;
/// The format version of files holding the paper's model.
pub const PAPER_FORMAT_VERSION: u32 = 1;
/// The format version of files holding the extended model (E1, E2) with
/// the disk foot.
pub const EXTENDED_FORMAT_VERSION: u32 = 2;
/// The format version of files holding a sole (`[robot.sole]`, level 0 in
/// the table).
pub const SOLE_FORMAT_VERSION: u32 = 3;
/// Oldest format version this build reads.
pub const MIN_FORMAT_VERSION: u32 = 1;

const FILE_HEADER: usize = 32;
const SECTION_HEADER: usize = 24;
const GRID_PAYLOAD: usize = 72;
const SECTIONS: usize = 4;

/// Largest `CONF` section (the configuration's TOML text) written or read,
/// bytes: room for a name of many thousand characters; the largest text
/// file a configuration is read from, [`crate::MAX_TEXT_FILE_BYTES`].
pub const MAX_CONF_BYTES: usize = crate::fsutil::MAX_TEXT_FILE_BYTES as usize;

/// Largest size a valid database can have, bytes: the file header, four
/// section headers, the largest `CONF`, the `GRID` payload, the level table
/// at the largest grid (`(MAX_GRID + 1)^4` bytes) and `STAT` with every
/// level. [`Database::load`] reads no more than this.
pub const MAX_FILE_BYTES: u64 = (FILE_HEADER
    + SECTIONS * SECTION_HEADER
    + MAX_CONF_BYTES
    + GRID_PAYLOAD
    + (MAX_GRID as usize + 1).pow(4)
    + 4
    + 8 * MAX_LEVEL as usize) as u64;

/// The format version a database of `config` is written with: the oldest
/// that holds it ([`PAPER_FORMAT_VERSION`] for the paper's model,
/// [`EXTENDED_FORMAT_VERSION`] for E1/E2 with the disk foot,
/// [`SOLE_FORMAT_VERSION`] for a sole).
pub fn format_version_for(config: &Config) -> u32 {
    if config.robot.sole.is_some() {
        SOLE_FORMAT_VERSION
    } else if config.is_paper_model() {
        PAPER_FORMAT_VERSION
    } else {
        EXTENDED_FORMAT_VERSION
    }
}

/// A solved analysis: the configuration and its level table.
///
/// The fields are private so that every `Database` holds a configuration
/// that [`Problem::new`] accepts and a [`Basin`] (itself checked: level
/// values, per-level counts) whose table has one entry per state of that
/// configuration's grid. [`Database::new`] and the loaders check this.
#[derive(Debug, Clone, PartialEq)]
pub struct Database {
    config: Config,
    basin: Basin,
}

impl Database {
    /// A database from a solved basin. Fails with
    /// [`IoError::ConfigInvalid`] when the configuration does not validate
    /// and [`IoError::Mismatch`] when the table does not fit its grid.
    pub fn new(config: Config, basin: Basin) -> Result<Self> {
        let problem = Problem::new(&config).map_err(|source| IoError::ConfigInvalid {
            origin: "<database>".into(),
            source,
        })?;
        problem
            .check_table(basin.levels())
            .map_err(|e| IoError::Mismatch(e.to_string()))?;
        Ok(Database { config, basin })
    }

    /// The configuration the table was computed for.
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// The level table and per-level counts.
    pub fn basin(&self) -> &Basin {
        &self.basin
    }

    /// The level table N(x) in state order (shorthand for
    /// `self.basin().levels()`).
    pub fn levels(&self) -> &[u8] {
        self.basin.levels()
    }

    /// The configuration and the basin, giving up the database.
    pub fn into_parts(self) -> (Config, Basin) {
        (self.config, self.basin)
    }

    /// The validated problem of this database.
    pub fn problem(&self) -> Result<Problem> {
        Problem::new(&self.config).map_err(|source| IoError::ConfigInvalid {
            origin: "<database>".into(),
            source,
        })
    }

    /// Checks the level table against a fresh solve of the stored
    /// configuration (checksums prove the bytes intact, this proves them
    /// right). Returns the number of grid states compared.
    pub fn verify(&self) -> Result<usize> {
        let problem = self.problem()?;
        let fresh = omnicap_core::Solve::new(&problem)
            .run()
            .map_err(|e| IoError::Mismatch(format!("re-solving failed: {e}")))?;
        let differing = fresh
            .levels()
            .iter()
            .zip(self.basin.levels())
            .filter(|(a, b)| a != b)
            .count();
        if differing > 0 {
            return Err(IoError::Mismatch(format!(
                "{differing} of {} stored levels differ from a fresh solve of the stored configuration",
                fresh.levels().len()
            )));
        }
        Ok(fresh.levels().len())
    }

    /// Serialises to the format described in the module docs.
    pub fn to_bytes(&self) -> Vec<u8> {
        let conf = render_config(&self.config).into_bytes();
        let grid = grid_payload(&self.config);
        let counts = self.basin.new_states_per_level();
        let mut stat = Vec::with_capacity(4 + 8 * counts.len());
        stat.extend_from_slice(&(counts.len() as u32).to_le_bytes());
        for c in counts {
            stat.extend_from_slice(&c.to_le_bytes());
        }
        let sections: [(&[u8; 4], &[u8]); 4] = [
            (b"CONF", &conf),
            (b"GRID", &grid),
            (b"LEVL", self.basin.levels()),
            (b"STAT", &stat),
        ];
        let total: usize = FILE_HEADER
            + sections
                .iter()
                .map(|(_, p)| SECTION_HEADER + p.len())
                .sum::<usize>();
        let mut out = Vec::with_capacity(total);
        out.extend_from_slice(&MAGIC);
        out.extend_from_slice(&format_version_for(&self.config).to_le_bytes());
        out.extend_from_slice(&(sections.len() as u32).to_le_bytes());
        out.extend_from_slice(&[0u8; 12]);
        let crc = crc32fast::hash(&out[..28]);
        out.extend_from_slice(&crc.to_le_bytes());
        for (tag, payload) in sections {
            out.extend_from_slice(tag);
            out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
            out.extend_from_slice(&crc32fast::hash(payload).to_le_bytes());
            out.extend_from_slice(&[0u8; 8]);
            out.extend_from_slice(payload);
        }
        out
    }

    /// Parses and checks a database (see the module docs for the checks).
    pub fn from_bytes(bytes: &[u8]) -> Result<Self> {
        let len = bytes.len() as u64;
        check_magic(bytes)?;
        if len > MAX_FILE_BYTES {
            return Err(IoError::TooLarge {
                what: "the database".into(),
                len,
                max: MAX_FILE_BYTES,
            });
        }
        let truncated = |what: &str, offset: usize, needed: usize| IoError::Truncated {
            what: what.to_string(),
            offset: offset as u64,
            needed: needed as u64,
            len,
        };
        if bytes.len() < 12 {
            return Err(truncated("file header", 0, FILE_HEADER));
        }
        let version = u32_at(bytes, 8);
        if version < MIN_FORMAT_VERSION {
            return Err(IoError::TooOld {
                found: version,
                min: MIN_FORMAT_VERSION,
                max: FORMAT_VERSION,
            });
        }
        if version > FORMAT_VERSION {
            return Err(IoError::TooNew {
                found: version,
                max: FORMAT_VERSION,
            });
        }
        if bytes.len() < FILE_HEADER {
            return Err(truncated("file header", 0, FILE_HEADER));
        }
        check_crc("file header", &bytes[..28], u32_at(bytes, 28))?;
        if bytes[16..28].iter().any(|&b| b != 0) {
            return Err(IoError::Corrupt(
                "reserved bytes of the file header are not zero".into(),
            ));
        }
        let count = u32_at(bytes, 12) as usize;
        let mut conf = None;
        let mut grid = None;
        let mut levl = None;
        let mut stat = None;
        let mut at = FILE_HEADER;
        for i in 0..count {
            if bytes.len() - at < SECTION_HEADER {
                return Err(truncated(
                    &format!("header of section {i}"),
                    at,
                    SECTION_HEADER,
                ));
            }
            let tag: [u8; 4] = [bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]];
            let tag_txt = String::from_utf8_lossy(&tag).into_owned();
            let plen = u64_at(bytes, at + 4);
            let crc = u32_at(bytes, at + 12);
            if bytes[at + 16..at + 24].iter().any(|&b| b != 0) {
                return Err(IoError::Corrupt(format!(
                    "reserved bytes of section {tag_txt:?} are not zero"
                )));
            }
            let start = at + SECTION_HEADER;
            let available = (bytes.len() - start) as u64;
            if plen > available {
                return Err(IoError::Truncated {
                    what: format!("section {tag_txt:?}"),
                    offset: start as u64,
                    needed: plen,
                    len,
                });
            }
            let payload = &bytes[start..start + plen as usize];
            check_crc(&format!("section {tag_txt:?}"), payload, crc)?;
            let slot = match &tag {
                b"CONF" => &mut conf,
                b"GRID" => &mut grid,
                b"LEVL" => &mut levl,
                b"STAT" => &mut stat,
                _ => return Err(IoError::Corrupt(format!("unknown section {tag_txt:?}"))),
            };
            if slot.replace(payload).is_some() {
                return Err(IoError::Corrupt(format!(
                    "section {tag_txt:?} appears twice"
                )));
            }
            at = start + plen as usize;
        }
        if at != bytes.len() {
            return Err(IoError::Corrupt(format!(
                "{} bytes after the last section",
                bytes.len() - at
            )));
        }
        let missing = |t: &str| IoError::Corrupt(format!("section {t:?} is missing"));
        let conf = conf.ok_or_else(|| missing("CONF"))?;
        let grid = grid.ok_or_else(|| missing("GRID"))?;
        let levl = levl.ok_or_else(|| missing("LEVL"))?;
        let stat = stat.ok_or_else(|| missing("STAT"))?;

        if conf.len() > MAX_CONF_BYTES {
            return Err(IoError::TooLarge {
                what: "section \"CONF\"".into(),
                len: conf.len() as u64,
                max: MAX_CONF_BYTES as u64,
            });
        }
        let text = std::str::from_utf8(conf)
            .map_err(|_| IoError::Corrupt("configuration is not UTF-8".into()))?;
        let config = parse_config(text, "<database>")?;
        let needed = format_version_for(&config);
        if version < needed {
            let what = if needed == SOLE_FORMAT_VERSION {
                "a sole ([robot.sole])"
            } else {
                "an extended-model configuration (CoP choices or double support)"
            };
            return Err(IoError::Corrupt(format!(
                "a format version {version} file holds {what}, which needs version {needed}"
            )));
        }
        if grid != grid_payload(&config).as_slice() {
            return Err(IoError::Mismatch(
                "the stored grid differs from the grid of the stored configuration".into(),
            ));
        }
        let problem = Problem::new(&config).map_err(|source| IoError::ConfigInvalid {
            origin: "<database>".into(),
            source,
        })?;
        if stat.len() < 4 {
            return Err(IoError::Corrupt("section \"STAT\" is too short".into()));
        }
        let n = u32_at(stat, 0) as usize;
        if stat.len() != 4 + 8 * n {
            return Err(IoError::Corrupt(format!(
                "section \"STAT\" has {} bytes for {n} levels",
                stat.len()
            )));
        }
        let counts: Vec<u64> = (0..n).map(|i| u64_at(stat, 4 + 8 * i)).collect();
        // the basin's constructor checks the table's size, its level values
        // and the counts against it
        let basin =
            Basin::with_counts(problem.grid(), levl.to_vec(), counts).map_err(|e| match e {
                CoreError::InvalidLevel { .. } | CoreError::BalancedLevel { .. } => {
                    IoError::Corrupt(e.to_string())
                }
                _ => IoError::Mismatch(e.to_string()),
            })?;
        Ok(Database { config, basin })
    }

    /// Writes the database to `path` through a temporary file and a rename
    /// ([`crate::write_atomic`]): a crash never leaves half a database
    /// under that name, the temporary file is removed when writing fails,
    /// and a `path` that exists and is not a regular file (a device such as
    /// `/dev/null`, a FIFO, a directory, a symbolic link) is refused with
    /// [`IoError::NotRegular`] and left as it is.
    pub fn save(&self, path: &Path) -> Result<()> {
        let bytes = self.to_bytes();
        let conf_len = render_config(&self.config).len();
        if conf_len > MAX_CONF_BYTES {
            return Err(IoError::TooLarge {
                what: "the configuration text (section \"CONF\")".into(),
                len: conf_len as u64,
                max: MAX_CONF_BYTES as u64,
            });
        }
        crate::fsutil::write_atomic(path, &bytes)?;
        tracing::debug!(path = %path.display(), "database written");
        Ok(())
    }

    /// Reads and checks a database file. Refuses what is not a regular
    /// file (a FIFO or device would block or never end), checks the magic
    /// from the first bytes before reading on, and reads at most
    /// [`MAX_FILE_BYTES`].
    pub fn load(path: &Path) -> Result<Self> {
        let read_err = |source| IoError::File {
            action: "reading",
            path: path.to_path_buf(),
            source,
        };
        let meta = std::fs::metadata(path).map_err(read_err)?;
        if !meta.is_file() {
            return Err(IoError::NotRegular {
                path: path.to_path_buf(),
                kind: crate::fsutil::file_kind(&meta.file_type()),
            });
        }
        if meta.len() > MAX_FILE_BYTES {
            return Err(IoError::TooLarge {
                what: path.display().to_string(),
                len: meta.len(),
                max: MAX_FILE_BYTES,
            });
        }
        let file = std::fs::File::open(path).map_err(read_err)?;
        let mut head = Vec::with_capacity(MAGIC.len());
        let mut reader = file.take(MAGIC.len() as u64);
        reader.read_to_end(&mut head).map_err(read_err)?;
        check_magic(&head)?;
        // The length can change after the metadata was read: never read
        // more than one byte past the limit.
        let mut rest = reader
            .into_inner()
            .take(MAX_FILE_BYTES + 1 - MAGIC.len() as u64);
        let mut bytes = head;
        bytes.reserve(
            usize::try_from(meta.len())
                .unwrap_or(0)
                .saturating_sub(MAGIC.len()),
        );
        rest.read_to_end(&mut bytes).map_err(read_err)?;
        if bytes.len() as u64 > MAX_FILE_BYTES {
            return Err(IoError::TooLarge {
                what: path.display().to_string(),
                len: bytes.len() as u64,
                max: MAX_FILE_BYTES,
            });
        }
        Self::from_bytes(&bytes)
    }
}

/// The first bytes must be [`MAGIC`].
fn check_magic(bytes: &[u8]) -> Result<()> {
    if bytes.len() < MAGIC.len() || bytes[..MAGIC.len()] != MAGIC {
        return Err(IoError::NotOurs {
            found: bytes[..bytes.len().min(MAGIC.len())].to_vec(),
        });
    }
    Ok(())
}

fn grid_payload(config: &Config) -> Vec<u8> {
    let mut out = Vec::with_capacity(GRID_PAYLOAD);
    out.extend_from_slice(&config.analysis.grid.to_le_bytes());
    out.extend_from_slice(&0u32.to_le_bytes());
    if let Ok(problem) = Problem::new(config) {
        for axis in problem.grid().axes() {
            out.extend_from_slice(&axis.min().to_le_bytes());
            out.extend_from_slice(&axis.max().to_le_bytes());
        }
    }
    out
}

fn check_crc(what: &str, data: &[u8], expected: u32) -> Result<()> {
    let found = crc32fast::hash(data);
    if found == expected {
        Ok(())
    } else {
        Err(IoError::Checksum {
            section: what.to_string(),
            found,
            expected,
        })
    }
}

fn u32_at(b: &[u8], at: usize) -> u32 {
    let mut a = [0u8; 4];
    a.copy_from_slice(&b[at..at + 4]);
    u32::from_le_bytes(a)
}

fn u64_at(b: &[u8], at: usize) -> u64 {
    let mut a = [0u8; 8];
    a.copy_from_slice(&b[at..at + 8]);
    u64::from_le_bytes(a)
}

#[cfg(test)]
mod tests {
    use super::*;
    use omnicap_core::Solve;

    fn small() -> Database {
        let mut c = Config::nao_paper();
        c.analysis.grid = 6;
        let p = Problem::new(&c).unwrap();
        let basin = Solve::new(&p).run().unwrap();
        Database::new(c, basin).unwrap()
    }

    fn with_header_crc(mut b: Vec<u8>) -> Vec<u8> {
        let crc = crc32fast::hash(&b[..28]);
        b[28..32].copy_from_slice(&crc.to_le_bytes());
        b
    }

    #[test]
    fn round_trip() {
        let db = small();
        let bytes = db.to_bytes();
        assert_eq!(Database::from_bytes(&bytes).unwrap(), db);
        // deterministic bytes
        assert_eq!(small().to_bytes(), bytes);
        let dir = std::env::temp_dir().join(format!("omnicap-db-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.ocdb");
        db.save(&path).unwrap();
        assert_eq!(Database::load(&path).unwrap(), db);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn wrong_magic_is_not_ours() {
        let mut b = small().to_bytes();
        b[0] = b'X';
        assert!(matches!(
            Database::from_bytes(&b),
            Err(IoError::NotOurs { .. })
        ));
        assert!(matches!(
            Database::from_bytes(b"PK\x03\x04"),
            Err(IoError::NotOurs { .. })
        ));
        assert!(matches!(
            Database::from_bytes(b""),
            Err(IoError::NotOurs { .. })
        ));
    }

    fn extended() -> Database {
        let mut c = Config::nao_paper();
        c.analysis.grid = 5;
        c.analysis.zero_step = omnicap_core::ZeroStep::Capsule;
        c.analysis.cop = omnicap_core::config::CopConfig {
            rings: 2,
            directions: 3,
        };
        c.robot.double_support_s = 0.05;
        let p = Problem::new(&c).unwrap();
        let basin = Solve::new(&p).run().unwrap();
        Database::new(c, basin).unwrap()
    }

    /// The paper's model keeps format version 1 (what earlier builds wrote
    /// and read); the extended model is written as version 2, round-trips,
    /// and a version 1 header on it is refused as corrupt.
    #[test]
    fn format_version_follows_the_model() {
        let paper = small().to_bytes();
        assert_eq!(u32_at(&paper, 8), 1);
        let db = extended();
        let bytes = db.to_bytes();
        assert_eq!(u32_at(&bytes, 8), 2);
        assert_eq!(Database::from_bytes(&bytes).unwrap(), db);
        let mut old = bytes.clone();
        old[8..12].copy_from_slice(&1u32.to_le_bytes());
        let old = with_header_crc(old);
        match Database::from_bytes(&old) {
            Err(IoError::Corrupt(m)) => assert!(m.contains("version 2"), "{m}"),
            other => panic!("{other:?}"),
        }
        // a paper-model file marked version 2 still reads (a newer writer
        // may use version 2 for everything)
        let mut two = paper.clone();
        two[8..12].copy_from_slice(&2u32.to_le_bytes());
        assert_eq!(
            Database::from_bytes(&with_header_crc(two)).unwrap(),
            small()
        );
    }

    fn sole_db(zero_step: omnicap_core::ZeroStep) -> Database {
        let mut c = Config::nao_paper();
        c.analysis.grid = 6;
        c.analysis.zero_step = zero_step;
        c.robot.set_sole(0.127, 0.078);
        let p = Problem::new(&c).unwrap();
        let basin = Solve::new(&p).run().unwrap();
        Database::new(c, basin).unwrap()
    }

    /// A sole is written as version 3 (disk files keep 1 and 2), its level
    /// table with the balanced level 0, and round-trips through bytes and
    /// a file; a version 1 or 2 header on it is refused as corrupt, naming
    /// the sole; a level 0 off the balanced states, or a balanced state
    /// with a level, is corrupt.
    #[test]
    fn sole_files_are_version_3_and_round_trip() {
        for zero_step in [
            omnicap_core::ZeroStep::Disk,
            omnicap_core::ZeroStep::Capsule,
        ] {
            let db = sole_db(zero_step);
            assert!(db.basin().balanced() > 0);
            let bytes = db.to_bytes();
            assert_eq!(u32_at(&bytes, 8), SOLE_FORMAT_VERSION);
            assert_eq!(Database::from_bytes(&bytes).unwrap(), db);
            let dir = tempfile::tempdir().unwrap();
            let path = dir.path().join("sole.ocdb");
            db.save(&path).unwrap();
            assert_eq!(Database::load(&path).unwrap(), db);
            for v in [1u32, 2] {
                let mut old = bytes.clone();
                old[8..12].copy_from_slice(&v.to_le_bytes());
                match Database::from_bytes(&with_header_crc(old)) {
                    Err(IoError::Corrupt(m)) => {
                        assert!(m.contains("robot.sole") && m.contains("version 3"), "{m}")
                    }
                    other => panic!("version {v}: {other:?}"),
                }
            }
        }
        let db = sole_db(omnicap_core::ZeroStep::Disk);
        let levels = db.levels();
        let balanced = levels.iter().position(|&l| l == 0).unwrap();
        let level_one = levels.iter().position(|&l| l == 1).unwrap();
        for (idx, value) in [(balanced, 1u8), (level_one, 0)] {
            let mut l = levels.to_vec();
            l[idx] = value;
            let (c, _) = db.clone().into_parts();
            let p = Problem::new(&c).unwrap();
            assert!(Basin::from_levels(p.grid(), l.clone()).is_err());
            // the same table in a file: the LEVL payload replaced, its
            // checksum renewed
            let mut bad = db.to_bytes();
            let tag = bad.windows(4).position(|w| w == b"LEVL").unwrap();
            let at = tag + SECTION_HEADER;
            bad[at..at + l.len()].copy_from_slice(&l);
            let crc = crc32fast::hash(&bad[at..at + l.len()]);
            bad[tag + 12..tag + 16].copy_from_slice(&crc.to_le_bytes());
            match Database::from_bytes(&bad) {
                Err(IoError::Corrupt(m)) => assert!(m.contains("balanced"), "{m}"),
                other => panic!("{other:?}"),
            }
        }
    }

    /// A sole with E1's CoP choices and E2's double support (model.md
    /// section 11.1) is written as version 3 too, and round-trips through
    /// bytes and a file with its `[analysis.cop]`, `double_support_s` and
    /// `[robot.sole]`; the loaded configuration solves to the stored table.
    #[test]
    fn sole_with_cop_choices_and_double_support_round_trips_as_version_3() {
        for (rings, directions, t_ds) in [(2, 4, 0.0), (1, 1, 0.05), (2, 4, 0.05)] {
            let mut c = Config::nao_paper();
            c.analysis.grid = 6;
            c.analysis.cop = omnicap_core::config::CopConfig { rings, directions };
            if t_ds > 0.0 {
                c.analysis.zero_step = omnicap_core::ZeroStep::Capsule;
                c.robot.double_support_s = t_ds;
            }
            c.robot.set_sole(0.10, 0.08);
            let p = Problem::new(&c).unwrap();
            let db = Database::new(c.clone(), Solve::new(&p).run().unwrap()).unwrap();
            assert!(db.basin().balanced() > 0);
            let bytes = db.to_bytes();
            assert_eq!(u32_at(&bytes, 8), SOLE_FORMAT_VERSION);
            let back = Database::from_bytes(&bytes).unwrap();
            assert_eq!(back, db);
            assert_eq!(back.config().analysis.cop.rings, rings);
            assert_eq!(back.config().robot.double_support_s, t_ds);
            assert_eq!(back.config().robot.sole, c.robot.sole);
            let dir = tempfile::tempdir().unwrap();
            let path = dir.path().join("sole-ext.ocdb");
            db.save(&path).unwrap();
            let loaded = Database::load(&path).unwrap();
            assert_eq!(loaded, db);
            assert_eq!(loaded.to_bytes(), bytes);
            let again = Problem::new(loaded.config()).unwrap();
            assert_eq!(Solve::new(&again).run().unwrap().levels(), db.levels());
        }
    }

    /// A file written by the build before the extended model (committed
    /// fixture, M = 4, disk) still loads, as the paper's model.
    #[test]
    fn files_of_the_previous_build_load_as_paper_model() {
        let bytes = include_bytes!("../tests/data/v1-m4.ocdb");
        let db = Database::from_bytes(bytes).unwrap();
        assert!(db.config().is_paper_model());
        let mut c = Config::nao_paper();
        c.analysis.grid = 4;
        assert_eq!(db.config().robot, c.robot);
        assert_eq!(db.config().analysis, c.analysis);
        let p = Problem::new(db.config()).unwrap();
        assert_eq!(db.levels(), Solve::new(&p).run().unwrap().levels());
        // and this build writes the same bytes for it
        assert_eq!(db.to_bytes(), bytes.to_vec());
    }

    #[test]
    fn future_and_old_versions() {
        let mut b = small().to_bytes();
        b[8..12].copy_from_slice(&4u32.to_le_bytes());
        let b = with_header_crc(b);
        assert!(matches!(
            Database::from_bytes(&b),
            Err(IoError::TooNew { found: 4, max: 3 })
        ));
        let mut b = small().to_bytes();
        b[8..12].copy_from_slice(&0u32.to_le_bytes());
        let b = with_header_crc(b);
        assert!(matches!(
            Database::from_bytes(&b),
            Err(IoError::TooOld { found: 0, .. })
        ));
    }

    #[test]
    fn every_truncation_is_reported() {
        let b = small().to_bytes();
        for cut in [9, 20, 31, 40, 60, 500, b.len() - 1] {
            match Database::from_bytes(&b[..cut]) {
                Err(IoError::Truncated { .. }) => {}
                other => panic!("cut at {cut}: {other:?}"),
            }
        }
    }

    #[test]
    fn every_bit_flip_is_caught() {
        let b = small().to_bytes();
        // flip one bit in every byte of the file (past the magic and version)
        for at in 12..b.len() {
            let mut c = b.clone();
            c[at] ^= 0x10;
            let r = Database::from_bytes(&c);
            assert!(r.is_err(), "flip at {at} went unnoticed");
        }
        // a flip in the level table is a checksum error naming LEVL
        let levl_at = b.len() - (4 + 8 * small().basin().new_states_per_level().len()) - 24 - 100;
        let mut c = b.clone();
        c[levl_at] ^= 1;
        match Database::from_bytes(&c) {
            Err(IoError::Checksum { section, .. }) => assert!(section.contains("LEVL")),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn reserved_bytes_and_trailing_garbage() {
        let mut b = small().to_bytes();
        b[20] = 1;
        let b = with_header_crc(b);
        assert!(matches!(Database::from_bytes(&b), Err(IoError::Corrupt(_))));
        let mut b = small().to_bytes();
        b.push(0);
        assert!(matches!(Database::from_bytes(&b), Err(IoError::Corrupt(_))));
    }

    #[test]
    fn mismatched_table_is_rejected() {
        let db = small();
        // a valid basin of another grid (M = 5) with the M = 6 configuration
        let mut c5 = db.config().clone();
        c5.analysis.grid = 5;
        let p5 = Problem::new(&c5).unwrap();
        let basin5 = Solve::new(&p5).run().unwrap();
        match Database::new(db.config().clone(), basin5) {
            Err(IoError::Mismatch(m)) => assert!(m.contains("1296 entries"), "{m}"),
            other => panic!("{other:?}"),
        }
        // a configuration that does not validate
        let mut bad = db.config().clone();
        bad.robot.foot_radius_m = -1.0;
        assert!(matches!(
            Database::new(bad, db.basin().clone()),
            Err(IoError::ConfigInvalid { .. })
        ));
        let (config, basin) = db.clone().into_parts();
        assert_eq!(Database::new(config, basin).unwrap(), db);
    }

    /// The file `bytes` with byte `at` of section `tag`'s payload replaced
    /// by `value` (and that section's checksum updated), so that only the
    /// structure checks can catch it.
    fn patch_section(mut bytes: Vec<u8>, tag: &[u8; 4], at: usize, value: &[u8]) -> Vec<u8> {
        let mut pos = FILE_HEADER;
        loop {
            let plen = u64_at(&bytes, pos + 4) as usize;
            let start = pos + SECTION_HEADER;
            if &bytes[pos..pos + 4] == tag {
                bytes[start + at..start + at + value.len()].copy_from_slice(value);
                let crc = crc32fast::hash(&bytes[start..start + plen]);
                bytes[pos + 12..pos + 16].copy_from_slice(&crc.to_le_bytes());
                return bytes;
            }
            pos = start + plen;
        }
    }

    #[test]
    fn loader_checks_levels_and_counts_through_the_basin() {
        let db = small();
        // level 0 and the gap between MAX_LEVEL and UNCAPTURABLE are corrupt
        for bad in [0u8, MAX_LEVEL + 1] {
            let b = patch_section(db.to_bytes(), b"LEVL", 17, &[bad]);
            match Database::from_bytes(&b) {
                Err(IoError::Corrupt(m)) => {
                    assert!(
                        m.contains(&format!("entry 17 holds the invalid level {bad}")),
                        "{m}"
                    )
                }
                other => panic!("level {bad}: {other:?}"),
            }
        }
        // a well-formed table whose stored counts disagree
        let count1 = db.basin().new_states_per_level()[0];
        let b = patch_section(db.to_bytes(), b"STAT", 4, &(count1 + 1).to_le_bytes());
        match Database::from_bytes(&b) {
            Err(IoError::Mismatch(m)) => assert!(m.contains("at level 1"), "{m}"),
            other => panic!("{other:?}"),
        }
        // moving a state from level 2 to 1 in the table alone disagrees too
        let i = db.levels().iter().position(|&l| l == 2).unwrap();
        let b = patch_section(db.to_bytes(), b"LEVL", i, &[1]);
        assert!(matches!(
            Database::from_bytes(&b),
            Err(IoError::Mismatch(_))
        ));
    }

    #[test]
    fn verify_detects_a_wrong_but_well_formed_table() {
        let db = small();
        assert_eq!(db.verify().unwrap(), 7usize.pow(4));
        let mut levels = db.levels().to_vec();
        let i = levels.iter().position(|&l| l == 2).unwrap();
        levels[i] = 1;
        let grid = db.problem().unwrap();
        let basin = Basin::from_levels(grid.grid(), levels).unwrap();
        let wrong = Database::new(db.config().clone(), basin).unwrap();
        // well formed: it round-trips through the file format
        let reread = Database::from_bytes(&wrong.to_bytes()).unwrap();
        assert!(matches!(reread.verify(), Err(IoError::Mismatch(_))));
    }

    #[test]
    fn save_onto_a_directory_fails_and_leaves_no_temporary_file() {
        let dir = std::env::temp_dir().join(format!("omnicap-db-dir-{}", std::process::id()));
        let target = dir.join("out.ocdb");
        std::fs::create_dir_all(&target).unwrap();
        let e = small().save(&target).unwrap_err();
        assert!(e.to_string().contains("out.ocdb"), "{e}");
        let left: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(left, ["out.ocdb"], "temporary file left behind");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// The path Python's `Database.save` takes: a FIFO, a
    /// symbolic link and a character device of our own at the target are
    /// refused and kept (as root, `save("/dev/null")` used to turn the
    /// machine's /dev/null into a regular file; the test never touches it).
    #[cfg(unix)]
    #[test]
    fn save_replaces_only_regular_files() {
        use std::os::unix::fs::FileTypeExt;
        let dir = std::env::temp_dir().join(format!("omnicap-db-special-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let fifo = dir.join("f.ocdb");
        let dev = dir.join("null");
        let link = dir.join("l.ocdb");
        let run = |cmd: &str, args: &[&std::ffi::OsStr]| {
            std::process::Command::new(cmd)
                .args(args)
                .status()
                .is_ok_and(|s| s.success())
        };
        assert!(run("mkfifo", &[fifo.as_os_str()]));
        let have_dev = run(
            "mknod",
            &[dev.as_os_str(), "c".as_ref(), "1".as_ref(), "3".as_ref()],
        );
        std::os::unix::fs::symlink(&fifo, &link).unwrap();
        let db = small();
        for (path, kind) in [
            (&fifo, "a FIFO"),
            (&link, "a symbolic link"),
            (&dev, "a character device"),
        ] {
            if path == &dev && !have_dev {
                continue;
            }
            match db.save(path) {
                Err(IoError::NotRegular { kind: k, path: p }) => {
                    assert_eq!((k, &p), (kind, path));
                }
                other => panic!("{}: {other:?}", path.display()),
            }
        }
        let t = |p: &Path| std::fs::symlink_metadata(p).unwrap().file_type();
        assert!(t(&fifo).is_fifo() && t(&link).is_symlink());
        assert!(!have_dev || t(&dev).is_char_device());
        // a regular file is replaced, and reads back
        let file = dir.join("ok.ocdb");
        std::fs::write(&file, b"old").unwrap();
        db.save(&file).unwrap();
        assert_eq!(Database::load(&file).unwrap(), db);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn non_regular_files_are_refused_without_reading() {
        // /dev/zero never ends: the old loader read it until memory ran out
        match Database::load(Path::new("/dev/zero")) {
            Err(IoError::NotRegular { kind, .. }) => assert_eq!(kind, "a character device"),
            other => panic!("{other:?}"),
        }
        let dir = std::env::temp_dir().join(format!("omnicap-db-fifo-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fifo = dir.join("f.ocdb");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|s| s.success()) {
            // opening a FIFO for reading would block forever without a writer
            match Database::load(&fifo) {
                Err(IoError::NotRegular { kind, .. }) => assert_eq!(kind, "a FIFO"),
                other => panic!("{other:?}"),
            }
        }
        match Database::load(&dir) {
            Err(IoError::NotRegular { kind, .. }) => assert_eq!(kind, "a directory"),
            other => panic!("{other:?}"),
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn foreign_files_are_rejected_from_the_magic_and_large_ones_by_size() {
        let dir = std::env::temp_dir().join(format!("omnicap-db-big-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("big.ocdb");
        // a sparse file just over the limit, with a valid magic
        let f = std::fs::File::create(&path).unwrap();
        f.set_len(MAX_FILE_BYTES + 1).unwrap();
        drop(f);
        {
            use std::io::{Seek, Write};
            let mut f = std::fs::OpenOptions::new().write(true).open(&path).unwrap();
            f.seek(std::io::SeekFrom::Start(0)).unwrap();
            f.write_all(&MAGIC).unwrap();
        }
        assert!(matches!(
            Database::load(&path),
            Err(IoError::TooLarge { .. })
        ));
        std::fs::write(&path, b"PK\x03\x04 not ours").unwrap();
        assert!(matches!(
            Database::load(&path),
            Err(IoError::NotOurs { .. })
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_limit_admits_the_largest_valid_table() {
        let side = MAX_GRID as u64 + 1;
        assert!(MAX_FILE_BYTES > side.pow(4) + MAX_CONF_BYTES as u64);
        assert!(MAX_FILE_BYTES < side.pow(4) + 2 * MAX_CONF_BYTES as u64);
    }

    #[test]
    fn oversized_configuration_text_is_refused_on_save() {
        let mut db = small();
        db.config.name = Some("x".repeat(MAX_CONF_BYTES));
        let dir = std::env::temp_dir().join(format!("omnicap-db-conf-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("c.ocdb");
        assert!(matches!(db.save(&path), Err(IoError::TooLarge { .. })));
        assert!(!path.exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn preset_file_is_small() {
        let c = Config::nao_paper();
        let p = Problem::new(&c).unwrap();
        let basin = Solve::new(&p).run().unwrap();
        let bytes = Database::new(c, basin).unwrap().to_bytes();
        assert!(bytes.len() < 1_000_000, "{} bytes", bytes.len());
    }
}
