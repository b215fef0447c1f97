//! The files omnicap is pointed at: writes that replace only regular files
//! and never leave a half-written file under the target name nor a
//! temporary file behind, and reads of text files that refuse what could
//! block or never end.
//!
//! # Write semantics
//! [`write_atomic`] writes to a temporary file in the target's directory and
//! renames it over the target, so readers see the old file or the complete
//! new one. The target must be absent or a regular file: a directory, a
//! FIFO, a socket, a block or character device and a symbolic link are
//! refused with [`IoError::NotRegular`] naming the path, and left as they
//! are (a rename would replace them: as root, writing to `/dev/null`
//! turned it into a regular file for the whole machine). Character devices
//! are refused too, `/dev/stdout` among them: the outputs are binary files,
//! and writing "in place" to a device is what `/dev/mem` would not survive;
//! write to a file and copy it where it should go. A symbolic link is
//! refused rather than followed: write to the file it names.
//!
//! The temporary file is created by the `tempfile` crate
//! (`.<name>.XXXXXX.tmp-omnicap`, a random part, `O_CREAT | O_EXCL`,
//! so it never opens an existing file or follows a planted link), with the
//! mode a new file gets (`0666` less the umask), and removed when any step
//! fails. The target is checked again right before the rename; what
//! replaces it between that check and the rename is replaced in turn (the
//! rename has no "only a regular file" form).

use std::io::{Read, Write};
use std::path::Path;

use crate::{IoError, Result};

/// Largest text file (configuration, scenario) [`read_text_file`] reads,
/// bytes: 1 MiB, the largest configuration a database stores (its `CONF`
/// section's bound is defined from this one).
pub const MAX_TEXT_FILE_BYTES: u64 = 1 << 20;

fn write_error(path: &Path, source: std::io::Error) -> IoError {
    IoError::File {
        action: "writing",
        path: path.to_path_buf(),
        source,
    }
}

fn read_error(path: &Path, source: std::io::Error) -> IoError {
    IoError::File {
        action: "reading",
        path: path.to_path_buf(),
        source,
    }
}

/// What a file that is not a regular file is, in words.
pub(crate) fn file_kind(t: &std::fs::FileType) -> &'static str {
    if t.is_symlink() {
        return "a symbolic link";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() {
        "a directory"
    } else {
        "not a regular file"
    }
}

fn not_regular(path: &Path, meta: &std::fs::Metadata) -> IoError {
    IoError::NotRegular {
        path: path.to_path_buf(),
        kind: file_kind(&meta.file_type()),
    }
}

/// The directory `path` is in (`.` for a bare file name).
fn dir_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Checks that `path` may be written by [`write_atomic`]: it names a file
/// (not `..` or `/`) in a directory that exists, and nothing is there or
/// a regular file is (see the module docs). Callers that work for a while before writing check first,
/// so that a bad target is refused before the work.
pub fn check_write_target(path: &Path) -> Result<()> {
    if path.file_name().is_none() {
        return Err(write_error(
            path,
            std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "the path does not name a file",
            ),
        ));
    }
    let dir = dir_of(path);
    // a missing directory is found now, not after the caller's work
    std::fs::metadata(dir).map_err(|e| write_error(path, e))?;
    match std::fs::symlink_metadata(path) {
        Ok(meta) if meta.is_file() => Ok(()),
        Ok(meta) => Err(not_regular(path, &meta)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(write_error(path, e)),
    }
}

/// Writes `bytes` to `path` through a temporary file in the same directory
/// and a rename (see the module docs): readers see the old file or the
/// complete new one, never a truncated one; the temporary file is removed
/// whenever a step fails; a target that is not a regular file is refused.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_with(path, &mut |f| f.write_all(bytes))
}

/// [`write_atomic`] with the content written by `fill`.
pub(crate) fn write_atomic_with(
    path: &Path,
    fill: &mut dyn FnMut(&mut std::fs::File) -> std::io::Result<()>,
) -> Result<()> {
    check_write_target(path)?;
    let dir = dir_of(path);
    // `.<name>.` as the prefix, unless that would make the name too long
    let mut prefix = std::ffi::OsString::from(".");
    if let Some(name) = path.file_name().filter(|n| n.len() <= 200) {
        prefix.push(name);
        prefix.push(".");
    }
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp-omnicap");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        // what `File::create` gives: 0666 less the umask (tempfile's own
        // default, 0600, would make every database private)
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut tmp = builder.tempfile_in(dir).map_err(|e| write_error(path, e))?;
    fill(tmp.as_file_mut()).map_err(|e| write_error(path, e))?;
    tmp.as_file().sync_all().map_err(|e| write_error(path, e))?;
    // the target may have changed while the content was written
    check_write_target(path)?;
    tmp.persist(path).map_err(|e| write_error(path, e.error))?;
    Ok(())
}

/// Reads a text file that a user named (a configuration, a scenario):
/// refuses what is not a regular file ([`IoError::NotRegular`]: a FIFO
/// would block, a device such as `/dev/zero` never end) and a file over
/// `max_bytes` ([`IoError::TooLarge`]) without reading it, and never reads
/// more than `max_bytes + 1` bytes (a file growing meanwhile). Symbolic
/// links are followed. Errors name the file.
pub fn read_text_file(path: &Path, max_bytes: u64) -> Result<String> {
    let meta = std::fs::metadata(path).map_err(|e| read_error(path, e))?;
    if !meta.is_file() {
        return Err(not_regular(path, &meta));
    }
    let too_large = |len: u64| IoError::TooLarge {
        what: path.display().to_string(),
        len,
        max: max_bytes,
    };
    if meta.len() > max_bytes {
        return Err(too_large(meta.len()));
    }
    let file = std::fs::File::open(path).map_err(|e| read_error(path, e))?;
    // the path may name something else by now: check what was opened
    let meta = file.metadata().map_err(|e| read_error(path, e))?;
    if !meta.is_file() {
        return Err(not_regular(path, &meta));
    }
    let mut bytes = Vec::with_capacity(usize::try_from(meta.len().min(max_bytes)).unwrap_or(0));
    file.take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| read_error(path, e))?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_large(bytes.len() as u64));
    }
    String::from_utf8(bytes).map_err(|e| {
        read_error(
            path,
            std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!(
                    "not UTF-8 text (invalid byte at offset {})",
                    e.utf8_error().valid_up_to()
                ),
            ),
        )
    })
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn dir(tag: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("omnicap-fs-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn entries(d: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_failed_write_keeps_the_old_file_and_leaves_no_temporary() {
        let d = dir("fail");
        let path = d.join("a.npy");
        write_atomic(&path, b"good").unwrap();
        let e = write_atomic_with(&path, &mut |f| {
            f.write_all(b"hal")?;
            Err(std::io::Error::other("disk full"))
        })
        .unwrap_err();
        assert!(e.to_string().contains("a.npy"), "{e}");
        assert_eq!(std::fs::read(&path).unwrap(), b"good");
        assert_eq!(entries(&d), ["a.npy"]);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_directory_as_target_is_refused_and_leaves_no_temporary() {
        let d = dir("isdir");
        let target = d.join("out");
        std::fs::create_dir(&target).unwrap();
        let e = write_atomic(&target, b"x").unwrap_err();
        assert!(
            matches!(
                e,
                IoError::NotRegular {
                    kind: "a directory",
                    ..
                }
            ),
            "{e:?}"
        );
        assert_eq!(entries(&d), ["out"]);
        assert!(entries(&target).is_empty());
        std::fs::remove_dir_all(&d).unwrap();
    }
    /// Whether the process may create device nodes (root in most
    /// containers); tests that need one skip without.
    #[cfg(unix)]
    fn mknod_char(path: &Path) -> bool {
        std::process::Command::new("mknod")
            .arg(path)
            .args(["c", "1", "3"])
            .status()
            .is_ok_and(|s| s.success())
    }

    /// A FIFO, a device or a symbolic link at the target
    /// is refused with an error naming it, and left as it was (the rename
    /// used to replace it: as root, `save("/dev/null")` turned the
    /// machine's /dev/null into a regular file).
    #[cfg(unix)]
    #[test]
    fn a_target_that_is_not_a_regular_file_is_refused_and_left_alone() {
        use std::os::unix::fs::FileTypeExt;
        let d = dir("special");
        let fifo = d.join("fifo");
        assert!(
            std::process::Command::new("mkfifo")
                .arg(&fifo)
                .status()
                .unwrap()
                .success()
        );
        let e = write_atomic(&fifo, b"x").unwrap_err();
        assert!(
            matches!(e, IoError::NotRegular { kind: "a FIFO", .. })
                && e.to_string().contains("fifo"),
            "{e:?}"
        );
        assert!(
            std::fs::symlink_metadata(&fifo)
                .unwrap()
                .file_type()
                .is_fifo()
        );

        // a symbolic link: refused, the link and the file it names untouched
        let victim = d.join("victim");
        std::fs::write(&victim, b"keep").unwrap();
        let link = d.join("link.ocdb");
        std::os::unix::fs::symlink(&victim, &link).unwrap();
        let e = write_atomic(&link, b"new").unwrap_err();
        assert!(
            matches!(
                e,
                IoError::NotRegular {
                    kind: "a symbolic link",
                    ..
                }
            ) && e.to_string().contains("link.ocdb"),
            "{e:?}"
        );
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read(&victim).unwrap(), b"keep");

        // a character device of our own (never the machine's /dev/null:
        // the tests run as root, and a regression would replace it)
        let dev = d.join("null");
        if mknod_char(&dev) {
            let e = write_atomic(&dev, b"x").unwrap_err();
            assert!(
                matches!(
                    e,
                    IoError::NotRegular {
                        kind: "a character device",
                        ..
                    }
                ),
                "{e:?}"
            );
            assert!(
                std::fs::symlink_metadata(&dev)
                    .unwrap()
                    .file_type()
                    .is_char_device()
            );
        } else {
            eprintln!("skipping the device case: mknod is not permitted here");
        }
        let mut left = entries(&d);
        left.retain(|n| n != "null");
        assert_eq!(left, ["fifo", "link.ocdb", "victim"]);
        std::fs::remove_dir_all(&d).unwrap();
    }

    /// The temporary file's name is not predictable and it
    /// is created exclusively, so a link planted at the name the writer
    /// used to use (`.<name>.<pid>.tmp-omnicap`) redirects nothing.
    #[cfg(unix)]
    #[test]
    fn a_link_planted_at_the_old_temporary_name_redirects_nothing() {
        let d = dir("plant");
        let victim = d.join("victim");
        std::fs::write(&victim, b"keep").unwrap();
        let target = d.join("a.npy");
        let planted = d.join(format!(".a.npy.{}.tmp-omnicap", std::process::id()));
        std::os::unix::fs::symlink(&victim, &planted).unwrap();
        write_atomic(&target, b"data").unwrap();
        assert_eq!(std::fs::read(&victim).unwrap(), b"keep");
        assert_eq!(std::fs::read(&target).unwrap(), b"data");
        assert!(
            !std::fs::symlink_metadata(&target)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert!(
            std::fs::symlink_metadata(&planted)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        std::fs::remove_dir_all(&d).unwrap();
    }

    /// Replacing a regular file works, and the new file gets the mode any
    /// new file gets (the temporary file's private 0600 is not kept).
    #[cfg(unix)]
    #[test]
    fn a_regular_file_is_replaced_with_the_usual_mode() {
        use std::os::unix::fs::PermissionsExt;
        let d = dir("mode");
        let plain = d.join("plain");
        std::fs::File::create(&plain).unwrap();
        let target = d.join("t.ocdb");
        write_atomic(&target, b"one").unwrap();
        write_atomic(&target, b"two").unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"two");
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&target), mode(&plain));
        assert_eq!(entries(&d), ["plain", "t.ocdb"]);
        std::fs::remove_dir_all(&d).unwrap();
    }

    /// `check_write_target` finds a missing directory and a path that names
    /// no file before any work, naming the path.
    #[test]
    fn a_target_in_a_missing_directory_is_refused_up_front() {
        let d = dir("nodir");
        let path = d.join("missing").join("x.ocdb");
        let e = check_write_target(&path).unwrap_err();
        assert!(
            matches!(&e, IoError::File { source, .. } if source.kind() == std::io::ErrorKind::NotFound)
                && e.to_string().contains("x.ocdb"),
            "{e:?}"
        );
        assert!(check_write_target(Path::new("/")).is_err());
        assert!(check_write_target(&d.join("new.ocdb")).is_ok());
        std::fs::remove_dir_all(&d).unwrap();
    }

    /// `read_text_file` names the file and the offset of bytes that are
    /// not UTF-8, and reads a file of exactly the cap.
    #[test]
    fn text_files_must_be_utf8_and_may_fill_the_cap() {
        let d = dir("text");
        let p = d.join("s.toml");
        std::fs::write(&p, b"ab\xffc").unwrap();
        let e = read_text_file(&p, 10).unwrap_err().to_string();
        let chain = format!(
            "{e}: {}",
            std::error::Error::source(&read_text_file(&p, 10).unwrap_err()).unwrap()
        );
        assert!(
            e.contains("s.toml") && chain.contains("offset 2"),
            "{chain}"
        );
        std::fs::write(&p, b"0123456789").unwrap();
        assert_eq!(read_text_file(&p, 10).unwrap(), "0123456789");
        assert!(matches!(
            read_text_file(&p, 9).unwrap_err(),
            IoError::TooLarge {
                len: 10,
                max: 9,
                ..
            }
        ));
        std::fs::remove_dir_all(&d).unwrap();
    }

    /// What appears at the target while the content is written is checked
    /// again before the rename: a FIFO made there meanwhile is refused and
    /// kept, and the temporary file removed.
    #[cfg(unix)]
    #[test]
    fn the_target_is_checked_again_before_the_rename() {
        use std::os::unix::fs::FileTypeExt;
        let d = dir("race");
        let target = d.join("t.npy");
        let e = write_atomic_with(&target, &mut |f| {
            f.write_all(b"data")?;
            let made = std::process::Command::new("mkfifo").arg(&target).status()?;
            assert!(made.success());
            Ok(())
        })
        .unwrap_err();
        assert!(
            matches!(e, IoError::NotRegular { kind: "a FIFO", .. }),
            "{e:?}"
        );
        assert!(
            std::fs::symlink_metadata(&target)
                .unwrap()
                .file_type()
                .is_fifo()
        );
        assert_eq!(entries(&d), ["t.npy"]);
        std::fs::remove_dir_all(&d).unwrap();
    }

    /// A file name near the system's limit (255 bytes) still gets a
    /// temporary file: the name goes into its prefix only when short.
    #[test]
    fn a_long_file_name_is_written() {
        let d = dir("long");
        let target = d.join(format!("{}.npy", "n".repeat(240)));
        write_atomic(&target, b"data").unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"data");
        assert_eq!(entries(&d).len(), 1);
        std::fs::remove_dir_all(&d).unwrap();
    }
}
