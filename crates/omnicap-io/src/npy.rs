//! NumPy export of the level table: `.npy` (format 1.0) of the table alone,
//! and `.npz` (an uncompressed zip of `.npy` files) with the axis values.
//!
//! The `.npz` holds [`NPZ_ARRAYS`]: `levels`, the `(M+1)^4` `uint8` table
//! over `(r_cp, theta_cp, r_sw, theta_sw)` (255 = not capturable), and the
//! `M+1` grid values of each axis as `float64` (metres, radians), so that
//! `levels[i, j, k, l]` is the state `(r_cp_m[i], theta_cp_rad[j],
//! r_sw_m[k], theta_sw_rad[l])`. The ICP direction axis runs over
//! `[0, 2 pi]` with both ends kept, as the paper's eq. 27 does:
//! `theta_cp = 0` and `theta_cp = 2 pi` are the same direction, so the
//! first and last `theta_cp` slices are copies of each other (at M = 20,
//! 2,137 of the 40,692 capturable grid states are such seam copies); drop
//! one of them before counting distinct states.

use omnicap_core::Grid;

use std::path::Path;

use crate::{IoError, Result};

/// `.npy` bytes of a C-ordered `uint8` array of `shape`.
///
/// # Panics
/// Never; a `data` length that does not match `shape` is the caller's bug and
/// is reported by [`write_u8`] as an error.
pub fn to_bytes_u8(shape: &[usize], data: &[u8]) -> Vec<u8> {
    let mut out = header("|u1", shape, data.len());
    out.extend_from_slice(data);
    out
}

/// `.npy` bytes of a one-dimensional little-endian `float64` array.
pub fn to_bytes_f64(data: &[f64]) -> Vec<u8> {
    let mut out = header("<f8", &[data.len()], 8 * data.len());
    for v in data {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out
}

/// The `.npy` magic, version and header of an array, ready for `payload`
/// bytes of data.
fn header(descr: &str, shape: &[usize], payload: usize) -> Vec<u8> {
    let dims: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    let shape_txt = if dims.len() == 1 {
        format!("({},)", dims[0])
    } else {
        format!("({})", dims.join(", "))
    };
    let mut header =
        format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape_txt}, }}");
    // magic(6) + version(2) + len(2) + header + '\n' must be a multiple of 64
    let unpadded = 10 + header.len() + 1;
    header.push_str(&" ".repeat(unpadded.next_multiple_of(64) - unpadded));
    header.push('\n');
    let mut out = Vec::with_capacity(10 + header.len() + payload);
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    out
}

/// Names of the arrays in the `.npz` export, in archive order.
pub const NPZ_ARRAYS: [&str; 5] = ["levels", "r_cp_m", "theta_cp_rad", "r_sw_m", "theta_sw_rad"];

/// The `.npz` bytes of a level table and its grid (see the module docs).
pub fn npz_bytes(grid: &Grid, levels: &[u8]) -> Result<Vec<u8>> {
    if levels.len() != grid.state_count() {
        return Err(IoError::Mismatch(format!(
            "level table has {} values, the grid {} states",
            levels.len(),
            grid.state_count()
        )));
    }
    let side = grid.side();
    let mut members = vec![(NPZ_ARRAYS[0], to_bytes_u8(&[side; 4], levels))];
    for (name, axis) in NPZ_ARRAYS[1..].iter().zip(grid.axes()) {
        let values: Vec<f64> = (0..side as u32).map(|i| axis.value(i)).collect();
        members.push((name, to_bytes_f64(&values)));
    }
    stored_zip(&members)
}

/// Writes [`npz_bytes`] to `path` through a temporary file and a rename.
pub fn write_npz(path: &Path, grid: &Grid, levels: &[u8]) -> Result<()> {
    crate::fsutil::write_atomic(path, &npz_bytes(grid, levels)?)
}

/// An uncompressed ("stored") zip archive of `name.npy` members, as
/// `numpy.savez` writes: local headers, data, central directory, end
/// record; fixed timestamps (1980-01-01) so the bytes are deterministic.
fn stored_zip(members: &[(&str, Vec<u8>)]) -> Result<Vec<u8>> {
    const DOS_DATE: u16 = (1 << 5) | 1; // 1980-01-01
    let too_big = || IoError::Mismatch("array too large for a zip without ZIP64".into());
    let mut out = Vec::new();
    let mut central = Vec::new();
    for (name, data) in members {
        let file_name = format!("{name}.npy");
        let crc = crc32fast::hash(data);
        let size = u32::try_from(data.len()).map_err(|_| too_big())?;
        let offset = u32::try_from(out.len()).map_err(|_| too_big())?;
        let name_len = file_name.len() as u16;
        // local file header
        out.extend_from_slice(&0x0403_4b50u32.to_le_bytes());
        out.extend_from_slice(&20u16.to_le_bytes()); // version needed
        out.extend_from_slice(&0u16.to_le_bytes()); // flags
        out.extend_from_slice(&0u16.to_le_bytes()); // method: stored
        out.extend_from_slice(&0u16.to_le_bytes()); // time
        out.extend_from_slice(&DOS_DATE.to_le_bytes());
        out.extend_from_slice(&crc.to_le_bytes());
        out.extend_from_slice(&size.to_le_bytes()); // compressed
        out.extend_from_slice(&size.to_le_bytes()); // uncompressed
        out.extend_from_slice(&name_len.to_le_bytes());
        out.extend_from_slice(&0u16.to_le_bytes()); // extra length
        out.extend_from_slice(file_name.as_bytes());
        out.extend_from_slice(data);
        // central directory entry
        central.extend_from_slice(&0x0201_4b50u32.to_le_bytes());
        central.extend_from_slice(&20u16.to_le_bytes()); // version made by
        central.extend_from_slice(&20u16.to_le_bytes()); // version needed
        central.extend_from_slice(&0u16.to_le_bytes()); // flags
        central.extend_from_slice(&0u16.to_le_bytes()); // method
        central.extend_from_slice(&0u16.to_le_bytes()); // time
        central.extend_from_slice(&DOS_DATE.to_le_bytes());
        central.extend_from_slice(&crc.to_le_bytes());
        central.extend_from_slice(&size.to_le_bytes());
        central.extend_from_slice(&size.to_le_bytes());
        central.extend_from_slice(&name_len.to_le_bytes());
        // extra and comment lengths, disk number, internal attributes (2 each),
        // external attributes (4)
        central.extend_from_slice(&[0u8; 12]);
        central.extend_from_slice(&offset.to_le_bytes());
        central.extend_from_slice(file_name.as_bytes());
    }
    let cd_offset = u32::try_from(out.len()).map_err(|_| too_big())?;
    let cd_size = u32::try_from(central.len()).map_err(|_| too_big())?;
    out.extend_from_slice(&central);
    out.extend_from_slice(&0x0605_4b50u32.to_le_bytes());
    out.extend_from_slice(&[0u8; 4]); // disk numbers
    out.extend_from_slice(&(members.len() as u16).to_le_bytes());
    out.extend_from_slice(&(members.len() as u16).to_le_bytes());
    out.extend_from_slice(&cd_size.to_le_bytes());
    out.extend_from_slice(&cd_offset.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes()); // comment length
    Ok(out)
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

    /// Reads a stored zip back (local headers only, checking the central
    /// directory count and every CRC).
    fn unzip(b: &[u8]) -> Vec<(String, Vec<u8>)> {
        let u16_at = |i: usize| u16::from_le_bytes([b[i], b[i + 1]]) as usize;
        let u32_at = |i: usize| u32::from_le_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]) as usize;
        let eocd = b.len() - 22;
        assert_eq!(u32_at(eocd), 0x0605_4b50);
        let n = u16_at(eocd + 10);
        let mut at = 0;
        let mut out = Vec::new();
        for _ in 0..n {
            assert_eq!(u32_at(at), 0x0403_4b50);
            assert_eq!(u16_at(at + 8), 0, "stored");
            let size = u32_at(at + 18);
            let name_len = u16_at(at + 26);
            let name = String::from_utf8(b[at + 30..at + 30 + name_len].to_vec()).unwrap();
            let data = b[at + 30 + name_len..at + 30 + name_len + size].to_vec();
            assert_eq!(crc32fast::hash(&data) as usize, u32_at(at + 14));
            out.push((name, data));
            at += 30 + name_len + size;
        }
        assert_eq!(u32_at(eocd + 16), at, "central directory offset");
        // the central directory: one 46-byte header plus name per member,
        // pointing at its local header, and ending at the end record
        let mut cd = at;
        for (k, (name, _)) in out.iter().enumerate() {
            assert_eq!(u32_at(cd), 0x0201_4b50, "central entry {k}");
            assert_eq!(u16_at(cd + 28), name.len());
            assert_eq!(&b[cd + 46..cd + 46 + name.len()], name.as_bytes());
            let local = u32_at(cd + 42);
            assert_eq!(u32_at(local), 0x0403_4b50);
            cd += 46 + name.len();
        }
        assert_eq!(cd, eocd);
        assert_eq!(u32_at(eocd + 12), eocd - at, "central directory size");
        out
    }

    #[test]
    fn npz_holds_the_levels_and_the_four_axes() {
        let mut c = omnicap_core::Config::nao_paper();
        c.analysis.grid = 4;
        let p = omnicap_core::Problem::new(&c).unwrap();
        let levels: Vec<u8> = (0..p.grid().state_count()).map(|i| (i % 7) as u8).collect();
        let z = npz_bytes(p.grid(), &levels).unwrap();
        let members = unzip(&z);
        let names: Vec<&str> = members.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names,
            [
                "levels.npy",
                "r_cp_m.npy",
                "theta_cp_rad.npy",
                "r_sw_m.npy",
                "theta_sw_rad.npy"
            ]
        );
        assert_eq!(members[0].1, to_bytes_u8(&[5; 4], &levels));
        for (k, axis) in p.grid().axes().iter().enumerate() {
            let values: Vec<f64> = (0..5).map(|i| axis.value(i)).collect();
            assert_eq!(members[k + 1].1, to_bytes_f64(&values));
        }
        // theta_cp runs over [0, 2 pi], both ends kept
        let th = p.grid().axes()[1];
        assert_eq!(th.value(0), 0.0);
        assert!((th.value(4) - std::f64::consts::TAU).abs() < 1e-12);
        assert!(npz_bytes(p.grid(), &levels[1..]).is_err());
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
