//! Writing files so that a failure never leaves a half-written file under
//! the target name, nor a temporary file behind.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::{IoError, Result};

/// Removes the temporary file on drop unless the write was committed.
struct TempGuard {
    path: PathBuf,
    armed: bool,
}

impl Drop for TempGuard {
    fn drop(&mut self) {
        if self.armed
            && let Err(e) = std::fs::remove_file(&self.path)
        {
            tracing::debug!(path = %self.path.display(), error = %e, "could not remove a temporary file");
        }
    }
}

fn write_error(path: &Path, source: std::io::Error) -> IoError {
    IoError::File {
        action: "writing",
        path: path.to_path_buf(),
        source,
    }
}

/// The temporary file next to `path`: `.<name>.<pid>.tmp-omnicap` in the
/// same directory (so the final rename stays on one file system).
fn temp_path(path: &Path) -> Result<PathBuf> {
    let name = path.file_name().ok_or_else(|| {
        write_error(
            path,
            std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "the path does not name a file",
            ),
        )
    })?;
    let mut tmp = std::ffi::OsString::from(".");
    tmp.push(name);
    tmp.push(format!(".{}.tmp-omnicap", std::process::id()));
    Ok(path.with_file_name(tmp))
}

/// Writes `bytes` to `path` through a temporary file in the same directory
/// and a rename: readers see the old file or the complete new one, never a
/// truncated one, and the temporary file is removed whenever a step fails
/// (write error, full disk, `path` being a directory).
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_with(path, &mut |f| f.write_all(bytes))
}

/// [`write_atomic`] with the content written by `fill`.
pub(crate) fn write_atomic_with(
    path: &Path,
    fill: &mut dyn FnMut(&mut std::fs::File) -> std::io::Result<()>,
) -> Result<()> {
    if path.is_dir() {
        return Err(write_error(
            path,
            std::io::Error::new(std::io::ErrorKind::IsADirectory, "it is a directory"),
        ));
    }
    let tmp = temp_path(path)?;
    let mut f = std::fs::File::create(&tmp).map_err(|e| write_error(path, e))?;
    let mut guard = TempGuard {
        path: tmp,
        armed: true,
    };
    fill(&mut f).map_err(|e| write_error(path, e))?;
    f.sync_all().map_err(|e| write_error(path, e))?;
    drop(f);
    std::fs::rename(&guard.path, path).map_err(|e| write_error(path, e))?;
    guard.armed = false;
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn dir(tag: &str) -> PathBuf {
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
        assert!(matches!(e, IoError::File { .. }), "{e:?}");
        assert_eq!(entries(&d), ["out"]);
        assert!(entries(&target).is_empty());
        std::fs::remove_dir_all(&d).unwrap();
    }
}
