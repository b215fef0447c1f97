//! NumPy `.npy` (format 1.0) export of the level table.

use std::path::Path;

use crate::{IoError, Result};

/// `.npy` bytes of a C-ordered `uint8` array of `shape`.
///
/// # Panics
/// Never; a `data` length that does not match `shape` is the caller's bug and
/// is reported by [`write_u8`] as an error.
pub fn to_bytes_u8(shape: &[usize], data: &[u8]) -> Vec<u8> {
    let dims: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    let shape_txt = if dims.len() == 1 {
        format!("({},)", dims[0])
    } else {
        format!("({})", dims.join(", "))
    };
    let mut header = format!("{{'descr': '|u1', 'fortran_order': False, 'shape': {shape_txt}, }}");
    // magic(6) + version(2) + len(2) + header + '\n' must be a multiple of 64
    let unpadded = 10 + header.len() + 1;
    header.push_str(&" ".repeat(unpadded.next_multiple_of(64) - unpadded));
    header.push('\n');
    let mut out = Vec::with_capacity(10 + header.len() + data.len());
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    out.extend_from_slice(data);
    out
}

/// Writes a `uint8` array to `path` as `.npy`, through a temporary file and
/// a rename (a failed export leaves the previous file intact and no
/// temporary file behind).
pub fn write_u8(path: &Path, shape: &[usize], data: &[u8]) -> Result<()> {
    let expected: usize = shape.iter().product();
    if expected != data.len() {
        return Err(IoError::Mismatch(format!(
            "array of shape {shape:?} needs {expected} values, got {}",
            data.len()
        )));
    }
    crate::fsutil::write_atomic(path, &to_bytes_u8(shape, data))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_is_aligned_and_parsable() {
        let bytes = to_bytes_u8(&[3, 3, 3, 3], &[7u8; 81]);
        assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
        let hlen = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        assert_eq!((10 + hlen) % 64, 0);
        let header = std::str::from_utf8(&bytes[10..10 + hlen]).unwrap();
        assert!(header.contains("'shape': (3, 3, 3, 3)"));
        assert!(header.contains("'descr': '|u1'"));
        assert!(header.ends_with('\n'));
        assert_eq!(bytes.len(), 10 + hlen + 81);
        assert!(bytes[10 + hlen..].iter().all(|&b| b == 7));
    }

    #[test]
    fn a_failed_export_keeps_the_previous_file_and_no_temporary() {
        let dir = std::env::temp_dir().join(format!("omnicap-npy-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let good = dir.join("levels.npy");
        write_u8(&good, &[2], &[1, 2]).unwrap();
        // the target is a directory: refused, nothing left behind
        let sub = dir.join("sub.npy");
        std::fs::create_dir(&sub).unwrap();
        assert!(write_u8(&sub, &[2], &[1, 2]).is_err());
        let mut left: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        left.sort();
        assert_eq!(left, ["levels.npy", "sub.npy"]);
        assert!(std::fs::read_dir(&sub).unwrap().next().is_none());
        assert_eq!(std::fs::read(&good).unwrap(), to_bytes_u8(&[2], &[1, 2]));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
