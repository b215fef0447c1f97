//! Branch-free selection kernels over the slots of a block of candidates:
//! **internal**, public only for the controller crate, like
//! [`crate::kernel`]. Not part of the stable API.
//!
//! A slot is a pair (landing `i` of a block, CoP choice `q`), packed as
//! [`pack_slot`]; its reset ICP sits at index `q * len + i` of the block's
//! arrays. The kernels keep slots by data-dependent tests without a branch
//! per slot: a mask of 64 comparisons (a loop the compiler turns into
//! vector compares), then eight lanes at a time, the lanes to keep looked
//! up in a table, all eight written and the count advanced by the number
//! kept. Each runs on the widest vector instructions of the CPU, with the
//! same result on every instruction set (tests compare them).

use crate::numerics::{atan2_approx, wrap_angle};

/// The slot of landing `i` of a block and CoP choice `q`: `q << 16 | i`
/// (both below 2^16).
#[inline(always)]
pub fn pack_slot(i: usize, q: usize) -> u32 {
    ((q as u32) << 16) | i as u32
}

/// `(i, q)` of a slot ([`pack_slot`]).
#[inline(always)]
pub fn unpack_slot(v: u32) -> (usize, usize) {
    ((v & 0xffff) as usize, (v >> 16) as usize)
}

/// The region of an angle `q` given in theta_cp cells (`q >= 0`, grid line
/// `b` at `q = b`), for lookups that must hold wherever within
/// `margin_cells` of `q` the exact angle lies (`margin_cells < 0.25`):
/// `2 b` within the margin of line `b`, `2 b + 1` strictly between lines
/// `b` and `b + 1` beyond the margin of both, for `b = floor(q)` (and `2 b +
/// 2` within the margin of line `b + 1`). Both distances to the lines are
/// exact in floating point (Sterbenz), so the region is that of the nearest
/// line and the distance to it. NaN and negative `q` give region 0; the
/// caller tests `q >= 0`. Saturates at `2^30` cells. The floor is taken
/// with floating-point operations only
/// ([`crate::numerics::clamped_floor`]), so the function vectorises.
#[inline(always)]
pub fn theta_region(q: f64, margin_cells: f64) -> u32 {
    let (b, floor) = crate::numerics::clamped_floor(q);
    let below = q - floor;
    let above = floor + 1.0 - q;
    (b << 1) + u32::from(below > margin_cells) + u32::from(above <= margin_cells)
}

/// For each mask of eight lanes, the lanes set, in increasing order (the
/// rest 0): the table of [`indices_below`]'s branch-free compaction.
const LANES_OF_MASK: [[u8; 8]; 256] = {
    let mut table = [[0u8; 8]; 256];
    let mut mask = 0;
    while mask < 256 {
        let (mut lane, mut set) = (0, 0);
        while lane < 8 {
            if (mask >> lane) & 1 == 1 {
                table[mask][set] = lane as u8;
                set += 1;
            }
            lane += 1;
        }
        mask += 1;
    }
    table
};

/// The number of lanes set in each mask of eight lanes.
const COUNT_OF_MASK: [u8; 256] = {
    let mut table = [0u8; 256];
    let mut mask = 0;
    while mask < 256 {
        table[mask] = (mask as u32).count_ones() as u8;
        mask += 1;
    }
    table
};

/// Writes `tag | i` for every `i` with `x[i] < limit[i]` (NaN never is),
/// in increasing order, to the front of `out`, and returns how many; the
/// shortest of the three slices sets the length, and what `out` holds
/// past the count is unspecified. `tag` must not share bits with the
/// indices. Eight lanes at a time without branches: a mask of their
/// comparisons picks the lanes to keep from a table, all eight are
/// written, and the count advances by the number kept.
pub fn indices_below(x: &[f64], limit: &[f64], tag: u32, out: &mut [u32]) -> usize {
    crate::simd::run(IndicesBelow { x, limit, tag, out })
}

/// [`indices_below`] as a [`crate::simd::Kernel`].
struct IndicesBelow<'a> {
    x: &'a [f64],
    limit: &'a [f64],
    tag: u32,
    out: &'a mut [u32],
}

impl crate::simd::Kernel for IndicesBelow<'_> {
    type Output = usize;
    #[inline(always)]
    fn run(self) -> usize {
        indices_below_body(self.x, self.limit, self.tag, self.out)
    }
}

/// The loop of [`indices_below`]: masks of 64 comparisons (a loop the
/// compiler turns into vector compares), each compacted eight lanes at a
/// time; the last partial 64 masked in place and compacted only over the
/// groups it has.
#[inline(always)]
fn indices_below_body(x: &[f64], limit: &[f64], tag: u32, out: &mut [u32]) -> usize {
    const WIDE: usize = 64;
    let len = x.len().min(limit.len()).min(out.len());
    let (x, limit) = (&x[..len], &limit[..len]);
    let mut n = 0;
    let mut start = 0;
    let mut xs = x.chunks_exact(WIDE);
    let mut ls = limit.chunks_exact(WIDE);
    for (xw, lw) in (&mut xs).zip(&mut ls) {
        if let (Ok(xw), Ok(lw)) = (<&[f64; WIDE]>::try_from(xw), <&[f64; WIDE]>::try_from(lw)) {
            n = compact_groups(mask_below(xw, lw), 8, n, out, |j| tag | (start + j) as u32);
        }
        start += WIDE;
    }
    let (xr, lr) = (xs.remainder(), ls.remainder());
    if !xr.is_empty() {
        let mut mask = 0u64;
        for (j, (&x, &l)) in xr.iter().zip(lr).enumerate() {
            mask |= u64::from(x < l) << (j & (WIDE - 1));
        }
        n = compact_groups(mask, xr.len().div_ceil(8), n, out, |j| {
            tag | (start + j) as u32
        });
    }
    n
}

/// Bit `j` set where `x[j] < limit[j]`.
#[inline(always)]
fn mask_below(x: &[f64; 64], limit: &[f64; 64]) -> u64 {
    let mut mask = 0u64;
    for (j, (&x, &l)) in x.iter().zip(limit).enumerate() {
        mask |= u64::from(x < l) << j;
    }
    mask
}

/// Writes, from `n` on, `value(8 g + lane)` for each bit `8 g + lane`
/// set in `mask` (in its first `groups` bytes), in increasing order, and
/// returns the new count: eight lanes at a time, all eight written where
/// they fit in `out`.
#[inline(always)]
fn compact_groups(
    mask: u64,
    groups: usize,
    mut n: usize,
    out: &mut [u32],
    value: impl Fn(usize) -> u32,
) -> usize {
    for group in 0..groups.min(8) {
        let bits = ((mask >> (8 * group)) & 0xff) as usize;
        let (lanes, count) = (&LANES_OF_MASK[bits], usize::from(COUNT_OF_MASK[bits]));
        match out.get_mut(n..n + 8) {
            Some(dst) => {
                for (d, &lane) in dst.iter_mut().zip(lanes) {
                    *d = value(8 * group + usize::from(lane));
                }
            }
            None => {
                for (d, &lane) in out.iter_mut().skip(n).zip(&lanes[..count]) {
                    *d = value(8 * group + usize::from(lane));
                }
            }
        }
        n += count;
    }
    n
}

/// The reset ICPs of a block of slots: at index `q * len + i` of each
/// array for slot (i, q) ([`pack_slot`]), in the new support frame.
#[derive(Debug, Clone, Copy)]
pub struct SlotIcps<'a> {
    /// Landings in the block.
    pub len: usize,
    /// x of the ICP, m.
    pub alpha: &'a [f64],
    /// y of the ICP, m.
    pub beta: &'a [f64],
    /// alpha^2 + beta^2, m^2.
    pub r2: &'a [f64],
}

/// A table of squared radii per landing and [`theta_region`] of the
/// ICP's angle: `table[landing * regions + region]`, the region capped at
/// `regions - 1`; `inv_spacing` turns an angle into theta_cp cells, and
/// `margin_cells` is the region's margin.
#[derive(Debug, Clone, Copy)]
pub struct RegionTable<'a> {
    /// The radii, m^2.
    pub table: &'a [f64],
    /// Regions per landing, at least 1.
    pub regions: usize,
    /// 1 / the theta_cp spacing, rad^-1.
    pub inv_spacing: f64,
    /// The region margin, theta_cp cells (below 0.25).
    pub margin_cells: f64,
}

/// Keeps, in order at the front of `slots`, the slots (i, q) whose ICP
/// lies strictly inside its table radius, and returns how many:
/// `r2[p] < table[(first_landing + i) * regions + min(region, regions -
/// 1)]` for `p = q * len + i` and the [`theta_region`] of `wrap_angle(
/// atan2_approx(beta[p], alpha[p])) * inv_spacing`, the radius infinite
/// where that is no angle (NaN). An index past an array reads its last
/// entry; with an empty array every slot is kept.
pub fn keep_inside_region_radius(
    slots: &mut [u32],
    icps: SlotIcps<'_>,
    table: RegionTable<'_>,
    first_landing: usize,
) -> usize {
    crate::simd::run(KeepInside {
        slots,
        icps,
        table,
        first_landing,
    })
}

/// [`keep_inside_region_radius`] as a [`crate::simd::Kernel`].
struct KeepInside<'a> {
    slots: &'a mut [u32],
    icps: SlotIcps<'a>,
    table: RegionTable<'a>,
    first_landing: usize,
}

impl crate::simd::Kernel for KeepInside<'_> {
    type Output = usize;
    #[inline(always)]
    fn run(self) -> usize {
        let SlotIcps {
            len,
            alpha,
            beta,
            r2,
        } = self.icps;
        keep_inside_body(
            self.slots,
            (len, alpha, beta, r2),
            self.table.table,
            (self.table.regions, self.first_landing),
            (self.table.inv_spacing, self.table.margin_cells),
        )
    }
}

/// The loop of [`keep_inside_region_radius`], 64 slots at a time: their
/// radii and thresholds into local arrays (gathers, one vectorised loop),
/// the mask of the comparisons, the compaction. The slices are arguments,
/// not fields, so that the compiler knows that they do not alias.
#[inline(always)]
fn keep_inside_body(
    slots: &mut [u32],
    (len, alpha, beta, r2): (usize, &[f64], &[f64], &[f64]),
    table: &[f64],
    (regions, first_landing): (usize, usize),
    (inv_spacing, margin_cells): (f64, f64),
) -> usize {
    const WIDE: usize = 64;
    let n = slots.len();
    let points = alpha.len().min(beta.len()).min(r2.len());
    let (Some(last), Some(t_last)) = (points.checked_sub(1), table.len().checked_sub(1)) else {
        return n;
    };
    let top = regions.max(1) - 1;
    let mut kept = 0;
    let mut start = 0;
    while start < n {
        let width = (n - start).min(WIDE);
        let mut chunk = [0u32; WIDE];
        chunk[..width].copy_from_slice(&slots[start..start + width]);
        let (mut radius2, mut limit) = ([0.0; WIDE], [0.0; WIDE]);
        for ((&v, d), l) in chunk.iter().zip(&mut radius2).zip(&mut limit) {
            let (i, q) = unpack_slot(v);
            let p = (q * len + i).min(last);
            let theta = wrap_angle(atan2_approx(beta[p], alpha[p])) * inv_spacing;
            let region = (theta_region(theta, margin_cells) as usize).min(top);
            let at = ((first_landing + i) * regions + region).min(t_last);
            *l = if theta >= 0.0 {
                table[at]
            } else {
                f64::INFINITY
            };
            *d = r2[p];
        }
        let lanes = if width == WIDE {
            u64::MAX
        } else {
            (1u64 << width) - 1
        };
        let mask = mask_below(&radius2, &limit) & lanes;
        kept = compact_groups(mask, width.div_ceil(8), kept, slots, |j| {
            chunk[j & (WIDE - 1)]
        });
        start += width;
    }
    kept
}

/// The least value of `v` below infinity (NaN is never the least;
/// infinity when there is none) and the lowest index that holds it (0
/// when none does), the minimum taken over eight independent lanes
/// instead of one chain of comparisons, on the widest vector instructions
/// of the CPU.
pub fn least_finite(v: &[f64]) -> (f64, usize) {
    crate::simd::run(LeastFinite(v))
}

/// [`least_finite`] as a [`crate::simd::Kernel`].
struct LeastFinite<'a>(&'a [f64]);

impl crate::simd::Kernel for LeastFinite<'_> {
    type Output = (f64, usize);
    #[inline(always)]
    fn run(self) -> (f64, usize) {
        least_finite_body(self.0)
    }
}

/// How many entries of `v` equal `value` (none if it is NaN), counted
/// without branches on the widest vector instructions of the CPU.
pub fn count_equal(v: &[f64], value: f64) -> usize {
    crate::simd::run(CountEqual(v, value))
}

/// [`count_equal`] as a [`crate::simd::Kernel`].
struct CountEqual<'a>(&'a [f64], f64);

impl crate::simd::Kernel for CountEqual<'_> {
    type Output = usize;
    #[inline(always)]
    fn run(self) -> usize {
        let CountEqual(v, value) = self;
        // 64-bit lane counts, so that the loop vectorises to compares and adds
        v.iter().map(|&x| u64::from(x == value)).sum::<u64>() as usize
    }
}

/// The loop of [`least_finite`].
#[inline(always)]
fn least_finite_body(v: &[f64]) -> (f64, usize) {
    const LANES: usize = 8;
    let mut lanes = [f64::INFINITY; LANES];
    let mut at = [0usize; LANES];
    let mut chunks = v.chunks_exact(LANES);
    for (c, chunk) in (&mut chunks).enumerate() {
        for (lane, ((m, a), &x)) in lanes.iter_mut().zip(&mut at).zip(chunk).enumerate() {
            let lower = x < *m;
            *m = if lower { x } else { *m };
            *a = if lower { c * LANES + lane } else { *a };
        }
    }
    // each lane holds its earliest least; the remainder comes after them
    let (mut least, mut first) = (f64::INFINITY, 0);
    for (&m, &a) in lanes.iter().zip(&at) {
        if m < least || (m == least && m < f64::INFINITY && a < first) {
            (least, first) = (m, a);
        }
    }
    let tail = v.len() - chunks.remainder().len();
    for (i, &x) in chunks.remainder().iter().enumerate() {
        if x < least {
            (least, first) = (x, tail + i);
        }
    }
    (least, first)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pseudo-random numbers below `below` from a seed (a linear
    /// congruential generator: the tests need many ties).
    fn small_numbers(seed: u64, below: u64) -> impl FnMut() -> u64 {
        let mut state = seed;
        move || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1);
            (state >> 33) % below
        }
    }

    /// [`indices_below`] keeps what a filter keeps, on every instruction
    /// set, for every length around the eight-lane groups, with NaN, ties
    /// and a tag; an output shorter than the input cuts the length.
    #[test]
    fn indices_below_is_the_filter() {
        use crate::simd::{Isa, run_on};
        let mut next = small_numbers(7, 5);
        let mut kept_some = false;
        for len in 0..70 {
            let x: Vec<f64> = (0..len)
                .map(|_| match next() {
                    0 => f64::NAN,
                    v => v as f64,
                })
                .collect();
            let limit: Vec<f64> = (0..len).map(|_| next() as f64).collect();
            let tag = 3 << 16;
            let expect: Vec<u32> = (0..len)
                .filter(|&i| x[i] < limit[i])
                .map(|i| tag | i as u32)
                .collect();
            kept_some |= !expect.is_empty() && expect.len() < len;
            for isa in [Isa::Baseline, Isa::Avx2, Isa::Avx512] {
                let mut out = vec![u32::MAX; len];
                let n = run_on(
                    isa,
                    IndicesBelow {
                        x: &x,
                        limit: &limit,
                        tag,
                        out: &mut out,
                    },
                );
                assert_eq!(&out[..n], &expect[..], "{isa:?} len {len}");
            }
            let mut short = vec![0; len / 2];
            let n = indices_below(&x, &limit, tag, &mut short);
            let cut: Vec<u32> = expect
                .iter()
                .copied()
                .filter(|&v| ((v & 0xffff) as usize) < len / 2)
                .collect();
            assert_eq!(&short[..n], &cut[..], "len {len}");
        }
        assert!(kept_some);
    }

    /// The regions of angles in cells by hand: on a line and within the
    /// margin of it, strictly between two lines, within the margin of the
    /// next line; NaN and negative angles give region 0.
    #[test]
    fn theta_region_by_hand() {
        let m = 1e-3;
        assert_eq!(theta_region(0.0, m), 0);
        assert_eq!(theta_region(3.0, m), 6);
        assert_eq!(theta_region(3.0005, m), 6);
        assert_eq!(theta_region(3.001, m), 6);
        assert_eq!(theta_region(3.0011, m), 7);
        assert_eq!(theta_region(3.5, m), 7);
        assert_eq!(theta_region(3.9989, m), 7);
        assert_eq!(theta_region(3.999, m), 8);
        assert_eq!(theta_region(3.9995, m), 8);
        assert_eq!(theta_region(0.9995, m), 2);
        assert_eq!(theta_region(0.5, m), 1);
        // exactly at the margin (a power of two: no rounding) counts as
        // near the line
        assert_eq!(theta_region(3.125, 0.125), 6);
        assert_eq!(theta_region(3.875, 0.125), 8);
        assert_eq!(theta_region(3.5, 0.125), 7);
        assert_eq!(theta_region(f64::NAN, m), 0);
        assert_eq!(theta_region(-2.5, m), 0);
        assert_eq!(theta_region(f64::INFINITY, m), (1 << 31) - 2);
        assert_eq!(theta_region(7.5e9, m), (1 << 31) - 2);
        for k in 0..100 {
            assert_eq!(theta_region(f64::from(k) + 0.25, m), 2 * k + 1);
            assert_eq!(theta_region(f64::from(k).next_down().max(0.0), m), 2 * k);
        }
        assert_eq!(theta_region(-0.5, m), 0);
    }

    /// [`keep_inside_region_radius`] keeps what the scalar expression
    /// keeps, in order, on every instruction set: angles on, near and
    /// between the lines, quadrants, axes, signed zeros and NaN; several
    /// CoP choices; landings whose rows run past the table (its last
    /// entry); lengths around the 64-slot chunks.
    #[test]
    fn keep_inside_region_radius_is_the_scalar_filter() {
        use crate::simd::{Isa, run_on};
        // fewer regions per row than the 41 of 20 cells: angles past line
        // 17 read the row's last entry
        let (cells, regions) = (20u32, 35usize);
        let inv = f64::from(cells) / std::f64::consts::TAU;
        let margin = 1e-3;
        let mut pts: Vec<(f64, f64)> = (0..397)
            .map(|i| {
                let t = f64::from(i) * 0.0331;
                let r = 0.01 + f64::from(i % 7) * 0.03;
                (r * t.cos(), r * t.sin())
            })
            .collect();
        for line in 0..=cells {
            for off in [0.0, 5e-4, -5e-4, 2e-3, -2e-3] {
                let t = (f64::from(line) + off) / inv;
                pts.push((0.1 * t.cos(), 0.1 * t.sin()));
            }
        }
        for v in [0.0, -0.0, 1.0, -1.0, f64::NAN, 1e-300] {
            for w in [0.0, -0.0, 2.0, -2.0] {
                pts.push((v, w));
                pts.push((w, v));
            }
        }
        let (alpha, beta): (Vec<f64>, Vec<f64>) = pts.into_iter().unzip();
        let len = alpha.len() / 3;
        let r2: Vec<f64> = (0..alpha.len())
            .map(|p| ((p * 37) % 17) as f64 * 0.2)
            .collect();
        // landings past len / 2 read the last entry
        let mut table: Vec<f64> = (0..len / 2 * regions)
            .map(|i| ((i * 11) % 19) as f64 * 0.2)
            .collect();
        if let Some(last) = table.last_mut() {
            *last = 1.5;
        }
        let (first_landing, mut kept_some) = (2, [0usize; 2]);
        for n in [0, 1, 63, 64, 65, 200, 3 * len] {
            let slots: Vec<u32> = (0..n).map(|p| super::pack_slot(p % len, p / len)).collect();
            let expect: Vec<u32> = slots
                .iter()
                .copied()
                .filter(|&v| {
                    let (i, q) = super::unpack_slot(v);
                    let p = q * len + i;
                    let theta = wrap_angle(atan2_approx(beta[p], alpha[p])) * inv;
                    let region = (theta_region(theta, margin) as usize).min(regions - 1);
                    let at = ((first_landing + i) * regions + region).min(table.len() - 1);
                    let limit = if theta >= 0.0 {
                        table[at]
                    } else {
                        f64::INFINITY
                    };
                    r2[p] < limit
                })
                .collect();
            kept_some[0] += expect.len();
            kept_some[1] += n - expect.len();
            let icps = SlotIcps {
                len,
                alpha: &alpha,
                beta: &beta,
                r2: &r2,
            };
            let t = RegionTable {
                table: &table,
                regions,
                inv_spacing: inv,
                margin_cells: margin,
            };
            for isa in [Isa::Baseline, Isa::Avx2, Isa::Avx512] {
                let mut got = slots.clone();
                let k = run_on(
                    isa,
                    KeepInside {
                        slots: &mut got,
                        icps,
                        table: t,
                        first_landing,
                    },
                );
                assert_eq!(&got[..k], &expect[..], "{isa:?} n {n}");
            }
            let mut got = slots.clone();
            let empty = RegionTable { table: &[], ..t };
            assert_eq!(keep_inside_region_radius(&mut got, icps, empty, 0), n);
        }
        assert!(kept_some.iter().all(|&k| k > 100), "{kept_some:?}");
    }

    /// `count_equal` counts what a filter counts, on every instruction set.
    #[test]
    fn count_equal_is_the_filter() {
        use crate::simd::{Isa, run_on};
        let mut next = small_numbers(5, 4);
        for len in [0, 1, 7, 8, 9, 31, 64, 65, 512] {
            for _ in 0..20 {
                let v: Vec<f64> = (0..len)
                    .map(|_| match next() {
                        0 => f64::NAN,
                        k => k as f64,
                    })
                    .collect();
                for value in [1.0, 2.0, 3.0, f64::NAN] {
                    let want = v.iter().filter(|&&x| x == value).count();
                    assert_eq!(count_equal(&v, value), want);
                    for isa in [Isa::Baseline, Isa::Avx2, Isa::Avx512] {
                        assert_eq!(run_on(isa, CountEqual(&v, value)), want, "{isa:?}");
                    }
                }
            }
        }
    }

    /// `least_finite` finds what one chain of comparisons finds, on every
    /// instruction set: the least value below infinity (NaN and infinity
    /// never chosen) and the lowest index holding it.
    #[test]
    fn least_finite_is_the_scan() {
        use crate::simd::{Isa, run_on};
        let mut next = small_numbers(3, 6);
        for len in 0..40 {
            for _ in 0..50 {
                let v: Vec<f64> = (0..len)
                    .map(|_| match next() {
                        0 => f64::NAN,
                        1 => f64::INFINITY,
                        2 => 0.5,
                        k => k as f64,
                    })
                    .collect();
                let least = v
                    .iter()
                    .fold(f64::INFINITY, |m, &x| if x < m { x } else { m });
                let first = match least < f64::INFINITY {
                    true => v.iter().position(|&x| x == least).unwrap_or(usize::MAX),
                    false => 0,
                };
                for isa in [Isa::Baseline, Isa::Avx2, Isa::Avx512] {
                    assert_eq!(
                        run_on(isa, LeastFinite(&v)),
                        (least, first),
                        "{isa:?} {v:?}"
                    );
                }
            }
        }
    }
}
