//! The state and input grids and the surrounding set B(p) (model.md section 5,
//! paper eqs. 26-27 and Algorithm 1 line 17).

use std::f64::consts::{PI, TAU};

use crate::model::{Model, Polar, State};
use crate::numerics::{ATAN2_APPROX_MARGIN_RAD, atan2_approx, reduce_angle, wrap_angle};

/// A value within this many cells of a grid line lies *on* it (model.md section 5).
pub const ON_GRID_TOLERANCE: f64 = 1e-6;

/// One axis of eq. 27: `M+1` points `min + (max - min) * i / M`, `i = 0..=M`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    min: f64,
    max: f64,
    m: u32,
    h: f64,
}

/// The grid indices one axis contributes to a surrounding set: `lo` alone,
/// or `lo` and `lo + 1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct AxisSpan {
    /// First index.
    pub lo: u16,
    /// True when `lo + 1` belongs to the set too.
    pub two: bool,
}

impl AxisSpan {
    /// Number of indices, 1 or 2.
    #[inline]
    pub fn len(self) -> usize {
        1 + self.two as usize
    }
    /// Never empty.
    pub fn is_empty(self) -> bool {
        false
    }
    /// The indices.
    #[inline]
    pub fn indices(self) -> impl Iterator<Item = u32> {
        (self.lo as u32)..(self.lo as u32 + 1 + self.two as u32)
    }
}

impl Axis {
    /// An axis over `[min, max]` with `m` intervals.
    pub fn new(min: f64, max: f64, m: u32) -> Self {
        Axis {
            min,
            max,
            m,
            h: (max - min) / m as f64,
        }
    }
    /// Lower end.
    pub fn min(&self) -> f64 {
        self.min
    }
    /// Upper end.
    pub fn max(&self) -> f64 {
        self.max
    }
    /// Grid spacing `(max - min) / M`.
    pub fn spacing(&self) -> f64 {
        self.h
    }
    /// Grid value at index `i` (eq. 27).
    #[inline]
    pub fn value(&self, i: u32) -> f64 {
        self.min + (self.max - self.min) * i as f64 / self.m as f64
    }
    /// `q = (v - min) / h`, the fractional index of `v`.
    #[inline]
    pub fn fractional_index(&self, v: f64) -> f64 {
        (v - self.min) / self.h
    }
    /// The indices surrounding `v` (model.md section 5): one index when `v`
    /// lies within [`ON_GRID_TOLERANCE`] cells of a grid line, two otherwise;
    /// `None` outside `[min, max]` (up to the same tolerance) or for NaN.
    #[inline]
    pub fn span(&self, v: f64) -> Option<AxisSpan> {
        span_of_q(self.fractional_index(v), self.m)
    }
    /// Index of the nearest grid point, clamped to the axis (eq. 28 per axis).
    /// NaN gives `None`.
    #[inline]
    pub fn nearest(&self, v: f64) -> Option<u32> {
        let q = self.fractional_index(v);
        if q.is_nan() {
            return None;
        }
        Some(q.round().clamp(0.0, self.m as f64) as u32)
    }
}

#[inline]
fn span_of_q(q: f64, m: u32) -> Option<AxisSpan> {
    let mf = m as f64;
    // NaN fails both comparisons.
    if !(q >= -ON_GRID_TOLERANCE && q <= mf + ON_GRID_TOLERANCE) {
        return None;
    }
    // q >= -1e-6 here, so truncation of q + 0.5 is round() and truncation
    // of q is floor() wherever the two-index branch can be taken.
    let k = (q + 0.5) as u32;
    if (q - k as f64).abs() <= ON_GRID_TOLERANCE {
        Some(AxisSpan {
            lo: k.min(m) as u16,
            two: false,
        })
    } else {
        Some(AxisSpan {
            lo: q as u16,
            two: true,
        })
    }
}

/// A surrounding set B(p): the product of one span per axis, 1 to 16 grid states.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Cell {
    /// Spans for `(r_cp, theta_cp, r_sw, theta_sw)`.
    pub spans: [AxisSpan; 4],
}

/// The numbers [`Grid::icp_spans_xy_cells`]'s quick tests take, copied out
/// of the grid so that a loop over a row keeps them in registers.
#[derive(Debug, Clone, Copy)]
pub(crate) struct QuickSpans {
    r_min: f64,
    r_max: f64,
    inv_spacing_r: f64,
    mf: f64,
    /// The tolerance of the theta_cp test in cells (the grid lines' and
    /// the fast `atan2`'s).
    theta_tolerance: f64,
}

impl QuickSpans {
    /// `(quick, lo_r, lo_theta)`: `quick` is true exactly where
    /// [`Grid::icp_spans_xy_cells`] returns two-index spans from its quick
    /// tests alone (the radius `r` inside the r_cp axis, clear of the grid
    /// lines on both axes; `qt` the angle in theta_cp cells), and those
    /// spans then start at `lo_r` and `lo_theta`. Elsewhere the indices mean
    /// nothing and the caller asks [`Grid::icp_spans_xy_cells`].
    #[inline(always)]
    pub(crate) fn two_spans(self, r: f64, qt: f64) -> (bool, u32, u32) {
        use crate::numerics::clamped_floor;
        let inside = (r >= self.r_min) & (r <= self.r_max);
        // as in icp_spans_xy_cells: where the tests pass, q >= 0 and q + 0.5
        // is far below the clamp, so the floors are its casts' truncations
        let qr = (r - self.r_min) * self.inv_spacing_r;
        let (_, kr) = clamped_floor(qr + 0.5);
        let (lo_r, _) = clamped_floor(qr);
        let quick_r = ((qr - kr).abs() > ON_GRID_TOLERANCE + 1e-9) & (qr < self.mf);
        let (_, kt) = clamped_floor(qt + 0.5);
        let (lo_t, _) = clamped_floor(qt);
        let quick_t = ((qt - kt).abs() > self.theta_tolerance) & (qt < self.mf);
        (inside & quick_r & quick_t, lo_r, lo_t)
    }
}

/// The 4-D state grid and the 2-D input grid (model.md section 5).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    m: u32,
    axes: [Axis; 4],
    /// [`ATAN2_APPROX_MARGIN_RAD`] in theta_cp cells.
    theta_margin_cells: f64,
    /// `1 / h` of the r_cp and theta_cp axes.
    inv_spacing: [f64; 2],
    /// The sole whose grid states with the ICP inside are balanced
    /// (feet.md F3, level 0); `None` for the disk, whose grid starts at
    /// r_cp = w and so holds no balanced state.
    sole: Option<crate::FootShape>,
}

impl Grid {
    /// The grid of eq. 26 for a model and resolution `m` (validated by the caller).
    pub(crate) fn new(model: &Model, m: u32) -> Self {
        let theta_cp = Axis::new(0.0, TAU, m);
        // r_cp from the foot's inner radius: nearer, the ICP is in the foot
        let w_in = model.foot.inner_radius_m();
        let r_cp = Axis::new(w_in, model.r_cp_max, m);
        let sole = match model.foot {
            crate::FootShape::Sole { .. } => Some(model.foot),
            _ => None,
        };
        Grid {
            m,
            sole,
            inv_spacing: [1.0 / r_cp.spacing(), 1.0 / theta_cp.spacing()],
            theta_margin_cells: ATAN2_APPROX_MARGIN_RAD / theta_cp.spacing(),
            axes: [
                Axis::new(w_in, model.r_cp_max, m),
                Axis::new(0.0, TAU, m),
                Axis::new(model.r_f_min, model.r_f_max, m),
                Axis::new(model.theta_f_min, model.theta_f_max, m),
            ],
        }
    }

    /// Whether grid state `idx` is balanced: its ICP strictly inside the
    /// support sole (feet.md F3), level 0 in the table. Never for the disk.
    #[inline]
    pub fn is_balanced(&self, idx: usize) -> bool {
        match self.sole {
            Some(foot) => {
                let [a, b, _, _] = self.state_coords(idx);
                self.icp_is_balanced(a, b, &foot)
            }
            None => false,
        }
    }

    /// Whether the grid has balanced states at all (a sole's grid).
    #[inline]
    pub fn has_balanced_states(&self) -> bool {
        self.sole.is_some()
    }

    /// The ICP of grid indices `(a, b)` inside `foot`: `(r cos, r sin)`
    /// as [`crate::Polar::to_xy`] forms it.
    #[inline]
    fn icp_is_balanced(&self, a: u32, b: u32, foot: &crate::FootShape) -> bool {
        let icp = crate::Polar::new(self.axes[0].value(a), self.axes[1].value(b));
        foot.contains(icp.to_xy())
    }

    /// M, intervals per axis.
    pub fn m(&self) -> u32 {
        self.m
    }
    /// Points per axis, M + 1.
    #[inline]
    pub fn side(&self) -> usize {
        self.m as usize + 1
    }
    /// The axes `(r_cp, theta_cp, r_sw, theta_sw)`.
    pub fn axes(&self) -> &[Axis; 4] {
        &self.axes
    }
    /// Number of grid states, (M+1)^4.
    pub fn state_count(&self) -> usize {
        self.side().pow(4)
    }
    /// Number of grid inputs, (M+1)^2 (the `r_f x theta_f` box).
    pub fn input_count(&self) -> usize {
        self.side().pow(2)
    }

    /// Linear index of a grid state, C order over `(r_cp, theta_cp, r_sw, theta_sw)`.
    #[inline]
    pub fn state_index(&self, i: [u32; 4]) -> usize {
        let s = self.side();
        ((i[0] as usize * s + i[1] as usize) * s + i[2] as usize) * s + i[3] as usize
    }
    /// Inverse of [`Grid::state_index`].
    #[inline]
    pub fn state_coords(&self, index: usize) -> [u32; 4] {
        let s = self.side();
        [
            (index / (s * s * s)) as u32,
            (index / (s * s) % s) as u32,
            (index / s % s) as u32,
            (index % s) as u32,
        ]
    }
    /// The grid state at an index.
    pub fn state(&self, index: usize) -> State {
        let i = self.state_coords(index);
        State::new(
            self.axes[0].value(i[0]),
            self.axes[1].value(i[1]),
            self.axes[2].value(i[2]),
            self.axes[3].value(i[3]),
        )
    }
    /// Linear index of a grid input `(i_r, i_theta)`.
    #[inline]
    pub fn input_index(&self, i_r: u32, i_theta: u32) -> usize {
        i_r as usize * self.side() + i_theta as usize
    }
    /// The grid input at an index, a landing point in the support frame.
    #[inline]
    pub fn input(&self, j: usize) -> Polar {
        let s = self.side();
        Polar::new(
            self.axes[2].value((j / s) as u32),
            self.axes[3].value((j % s) as u32),
        )
    }

    /// Spans of the swing coordinates after a step to `u` (eqs. 16-17):
    /// `(r_u, pi - theta_u)`. `None` when they leave the swing box.
    #[inline]
    pub fn swing_after(&self, u: Polar) -> Option<[AxisSpan; 2]> {
        Some([self.axes[2].span(u.r)?, self.axes[3].span(PI - u.theta)?])
    }

    /// Spans of an ICP position in the support frame: `None` when
    /// `r > r_cp,max`, `r < w`, or non-finite. `theta` is periodic.
    #[inline]
    pub fn icp_spans(&self, icp: Polar) -> Option<[AxisSpan; 2]> {
        let r_axis = &self.axes[0];
        if !(icp.r >= r_axis.min && icp.r <= r_axis.max && icp.theta.is_finite()) {
            return None;
        }
        let theta = reduce_angle(icp.theta);
        Some([r_axis.span(icp.r)?, self.axes[1].span(theta)?])
    }

    /// Spans of the ICP after a reset, given in Cartesian form `(alpha, beta)`
    /// with radius `r` already inside `[w, r_cp,max]`: the same result as
    /// [`Grid::icp_spans`] of `(r, atan2(beta, alpha))` mapped to `[0, 2 pi)`
    /// (model.md section 3), computed with [`atan2_approx`] wherever its
    /// error margin proves the cell, and with libm's `atan2` elsewhere.
    #[inline]
    pub fn icp_spans_xy(&self, icp: [f64; 2], r: f64) -> Option<[AxisSpan; 2]> {
        let qt = wrap_angle(atan2_approx(icp[1], icp[0])) * self.inv_spacing[1];
        self.icp_spans_xy_cells(icp, r, qt)
    }

    /// 1 / the theta_cp spacing, rad^-1: the factor that turns an angle
    /// into theta_cp cells ([`crate::compact::keep_inside_region_radius`]).
    #[inline]
    pub fn inv_theta_spacing(&self) -> f64 {
        self.inv_spacing[1]
    }

    /// [`Grid::icp_spans_xy`] with the approximate angle in theta_cp cells
    /// given, `qt = wrap_angle(atan2_approx(beta, alpha)) *
    /// inv_theta_spacing()` (what the solver's rows compute for many ICPs
    /// at once, bit for bit): the same result.
    #[inline]
    pub fn icp_spans_xy_cells(&self, icp: [f64; 2], r: f64, qt: f64) -> Option<[AxisSpan; 2]> {
        let [ax_r, ax_t] = [&self.axes[0], &self.axes[1]];
        if !(r >= ax_r.min && r <= ax_r.max) {
            return None;
        }
        let mf = self.m as f64;
        // r_cp: a product with the reciprocal is within 1e-12 cells of the
        // quotient; outside that band around the tolerance it decides alike.
        let qr = (r - ax_r.min) * self.inv_spacing[0];
        let kr = (qr + 0.5) as u32 as f64;
        let a = if (qr - kr).abs() > ON_GRID_TOLERANCE + 1e-9 && qr < mf {
            AxisSpan {
                lo: qr as u16,
                two: true,
            }
        } else {
            ax_r.span(r)?
        };
        let kt = (qt + 0.5) as u32 as f64;
        if (qt - kt).abs() > ON_GRID_TOLERANCE + self.theta_margin_cells && qt < mf {
            let b = AxisSpan {
                lo: qt as u16,
                two: true,
            };
            return Some([a, b]);
        }
        let theta = wrap_angle(icp[1].atan2(icp[0]));
        Some([a, ax_t.span(theta)?])
    }

    /// The branch-free part of [`Grid::icp_spans_xy_cells`], for rows of
    /// ICPs at once ([`QuickSpans::two_spans`]).
    #[inline]
    pub(crate) fn quick_spans(&self) -> QuickSpans {
        QuickSpans {
            r_min: self.axes[0].min,
            r_max: self.axes[0].max,
            inv_spacing_r: self.inv_spacing[0],
            mf: self.m as f64,
            theta_tolerance: ON_GRID_TOLERANCE + self.theta_margin_cells,
        }
    }

    /// The surrounding set B(p) of any point (model.md section 5), `None`
    /// outside the domain.
    pub fn surrounding(&self, p: &State) -> Option<Cell> {
        let [a, b] = self.icp_spans(p.icp)?;
        let c = self.axes[2].span(p.swing.r)?;
        let d = self.axes[3].span(p.swing.theta)?;
        Some(Cell {
            spans: [a, b, c, d],
        })
    }

    /// The grid state nearest to `p` (eq. 28): per-axis nearest, clamped to the
    /// domain, `theta_cp` periodic. `None` for non-finite input.
    pub fn nearest_state(&self, p: &State) -> Option<[u32; 4]> {
        if !p.is_finite() {
            return None;
        }
        let theta = reduce_angle(p.icp.theta);
        let mut i1 = self.axes[1].nearest(theta)?;
        // periodic: a value nearer to 2 pi than to the last interior line rounds
        // to index M, which eq. 27 keeps as its own state.
        if i1 > self.m {
            i1 = self.m;
        }
        // The swing direction is an angle too: take the branch nearest the
        // middle of the landing fan before clamping, so that a foot just
        // across the -y side goes to theta_f,min, not theta_f,max.
        let fan = &self.axes[3];
        let mid = 0.5 * (fan.min + fan.max);
        let mut t_sw = p.swing.theta;
        if t_sw > mid + PI {
            t_sw -= TAU;
        } else if t_sw < mid - PI {
            t_sw += TAU;
        }
        Some([
            self.axes[0].nearest(p.icp.r)?,
            i1,
            self.axes[2].nearest(p.swing.r)?,
            fan.nearest(t_sw)?,
        ])
    }

    /// Calls `f` with the stored level of each grid state of a cell until `f`
    /// returns false. Cells come from this grid and tables are checked
    /// against it ([`crate::Problem::check_table`]), so every index is in
    /// the table: debug builds assert it; release builds read an index past
    /// the table as 255 (not capturable) rather than panic.
    #[inline]
    fn scan_levels(&self, cell: &Cell, table: &[u8], mut f: impl FnMut(u8) -> bool) {
        let [a, b, c, d] = cell.spans;
        for i0 in a.indices() {
            for i1 in b.indices() {
                for i2 in c.indices() {
                    for i3 in d.indices() {
                        let idx = self.state_index([i0, i1, i2, i3]);
                        debug_assert!(
                            idx < table.len(),
                            "state {idx} past a table of {} (table does not fit the grid)",
                            table.len()
                        );
                        if !f(table.get(idx).copied().unwrap_or(u8::MAX)) {
                            return;
                        }
                    }
                }
            }
        }
    }

    /// Maximum stored level over the grid states of a cell; `255` as soon as
    /// any is not capturable.
    #[inline]
    pub fn max_level(&self, cell: &Cell, table: &[u8]) -> u8 {
        let mut max = 0u8;
        self.scan_levels(cell, table, |l| {
            max = max.max(l);
            max != u8::MAX
        });
        max
    }

    /// The first stored level above `limit` among the grid states of a cell
    /// (`None`: all of them are in P_limit).
    #[inline]
    pub fn first_level_above(&self, cell: &Cell, table: &[u8], limit: u8) -> Option<u8> {
        let mut found = None;
        self.scan_levels(cell, table, |l| {
            if l > limit {
                found = Some(l);
            }
            found.is_none()
        });
        found
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;

    fn grid() -> Grid {
        crate::Problem::new(&Config::nao_paper())
            .unwrap()
            .grid()
            .clone()
    }

    #[test]
    fn axis_values_eq27() {
        let g = grid();
        let r = g.axes()[0];
        assert_eq!(r.value(0), 0.04);
        assert!((r.value(20) - 0.2).abs() < 1e-15);
        assert!((r.value(10) - 0.12).abs() < 1e-15);
        let th = g.axes()[1];
        assert_eq!(th.value(20), TAU);
        assert!((g.inv_theta_spacing() - 20.0 / TAU).abs() < 1e-14);
        assert_eq!(g.state_count(), 194_481);
        assert_eq!(g.input_count(), 441);
    }

    #[test]
    fn span_on_grid_line_is_single() {
        let r = grid().axes()[0];
        // 0.12 m is line 10 (h = 0.008)
        assert_eq!(r.span(0.12), Some(AxisSpan { lo: 10, two: false }));
        // within 1e-6 cells of line 10: still single
        assert_eq!(
            r.span(0.12 + 0.5e-6 * 0.008),
            Some(AxisSpan { lo: 10, two: false })
        );
        // inside a cell: two
        assert_eq!(r.span(0.123), Some(AxisSpan { lo: 10, two: true }));
        // ends
        assert_eq!(r.span(0.04), Some(AxisSpan { lo: 0, two: false }));
        assert_eq!(r.span(0.2), Some(AxisSpan { lo: 20, two: false }));
    }

    #[test]
    fn icp_spans_outside_and_nan() {
        let g = grid();
        assert_eq!(g.icp_spans(Polar::new(0.2000001, 1.0)), None);
        assert_eq!(g.icp_spans(Polar::new(0.039, 1.0)), None);
        assert_eq!(g.icp_spans(Polar::new(f64::NAN, 1.0)), None);
        assert_eq!(g.icp_spans(Polar::new(0.1, f64::NAN)), None);
        assert_eq!(g.icp_spans(Polar::new(0.1, f64::INFINITY)), None);
        assert!(g.axes()[2].span(f64::NAN).is_none());
        assert!(g.axes()[3].span(-0.5).is_none());
    }

    #[test]
    fn theta_seam_near_two_pi() {
        let g = grid();
        let h = TAU / 20.0;
        // just below 2 pi, inside the last cell: indices 19 and 20
        let s = g.icp_spans(Polar::new(0.1, TAU - 0.3 * h)).unwrap();
        assert_eq!(s[1], AxisSpan { lo: 19, two: true });
        // within tolerance of 2 pi: index 20 alone (its own grid state)
        let s = g.icp_spans(Polar::new(0.1, TAU - 1e-9)).unwrap();
        assert_eq!(s[1], AxisSpan { lo: 20, two: false });
        // exactly 2 pi reduces to 0 first
        let s = g.icp_spans(Polar::new(0.1, TAU)).unwrap();
        assert_eq!(s[1], AxisSpan { lo: 0, two: false });
        // negative and > 2 pi angles are reduced
        let s = g.icp_spans(Polar::new(0.1, -0.5 * h)).unwrap();
        assert_eq!(s[1], AxisSpan { lo: 19, two: true });
        let s = g.icp_spans(Polar::new(0.1, TAU + 2.5 * h)).unwrap();
        assert_eq!(s[1], AxisSpan { lo: 2, two: true });
    }

    #[test]
    fn swing_after_symmetric_range_is_on_grid() {
        let g = grid();
        for j in 0..g.input_count() {
            let u = g.input(j);
            let s = g.swing_after(u).unwrap();
            assert!(!s[0].two && !s[1].two, "input {j} gives {s:?}");
            // theta index mirrors: k -> M - k
            assert_eq!(s[1].lo as usize, 20 - j % 21);
            assert_eq!(s[0].lo as usize, j / 21);
        }
    }

    /// quick_two_spans is true exactly where icp_spans_xy_cells needs
    /// neither the exact r_cp span nor libm's atan2, with its spans: radii
    /// and angles on, near (within and beyond the tolerances) and between
    /// grid lines, and outside the r_cp axis.
    #[test]
    fn quick_two_spans_are_the_quick_branches_of_icp_spans_xy_cells() {
        let g = grid();
        let (ax_r, ax_t) = (g.axes[0], g.axes[1]);
        let m = g.m;
        let offsets = [0.0, 3e-7, 1.2e-6, 5e-6, 0.3, 0.5, 0.999_999];
        let mut seen = [0usize; 4];
        for i in 0..=m + 1 {
            for &dr in offsets.iter().chain(&[-1e-12, -2e-6]) {
                let qr_want = f64::from(i) + dr - 0.5 * f64::from(u32::from(i > m));
                let r = ax_r.min + qr_want * ax_r.spacing();
                for k in 0..=m {
                    for &dt in offsets.iter().chain(&[-1e-5, -2e-4, 2e-4]) {
                        let theta = (f64::from(k) + dt) * ax_t.spacing();
                        let icp = [r * theta.cos(), r * theta.sin()];
                        let qt = wrap_angle(atan2_approx(icp[1], icp[0])) * g.inv_spacing[1];
                        let (quick, lo_r, lo_t) = g.quick_spans().two_spans(r, qt);
                        let spans = g.icp_spans_xy_cells(icp, r, qt);
                        // the quick branches' own conditions, written out
                        let qr = (r - ax_r.min) * g.inv_spacing[0];
                        let clear_r = r >= ax_r.min
                            && r <= ax_r.max
                            && (qr - qr.round()).abs() > ON_GRID_TOLERANCE + 1e-9
                            && qr < f64::from(m);
                        let clear_t = (qt - qt.round()).abs()
                            > ON_GRID_TOLERANCE + g.theta_margin_cells
                            && qt < f64::from(m);
                        assert_eq!(quick, clear_r && clear_t, "r {r} theta {theta}");
                        if quick {
                            let two = |lo: u32| AxisSpan {
                                lo: lo as u16,
                                two: true,
                            };
                            assert_eq!(lo_r, qr.floor() as u32);
                            assert_eq!(spans, Some([two(lo_r), two(lo_t)]), "r {r} theta {theta}");
                        }
                        seen[usize::from(clear_r) * 2 + usize::from(clear_t)] += 1;
                    }
                }
            }
        }
        assert!(seen.iter().all(|&n| n > 100), "{seen:?}");
    }

    #[test]
    fn icp_spans_xy_matches_exact_path() {
        let g = grid();
        let mut n = 0;
        for i in 0..100_000u32 {
            let t = i as f64 * 0.000_062_83;
            let r = 0.04 + (i % 101) as f64 * 0.0016;
            let icp = [r * t.cos(), r * t.sin()];
            let rr = crate::numerics::radius(icp);
            let exact = g.icp_spans(Polar::new(rr, wrap_angle(icp[1].atan2(icp[0]))));
            assert_eq!(g.icp_spans_xy(icp, rr), exact, "at {icp:?}");
            n += exact.is_some() as u32;
        }
        assert!(n > 90_000);
    }

    #[test]
    fn icp_spans_xy_matches_exact_path_near_grid_lines() {
        let g = grid();
        let h = TAU / 20.0;
        let margin = ATAN2_APPROX_MARGIN_RAD / h;
        for k in 0..=20 {
            for d in [0.0, 0.5e-6, 1e-6, 2e-6, margin, 1.5 * margin, 0.3] {
                for sign in [-1.0, 1.0] {
                    let t = (k as f64 + sign * d) * h;
                    for r in [0.04, 0.1, 0.123_456, 0.2] {
                        let icp = [r * t.cos(), r * t.sin()];
                        let rr = crate::numerics::radius(icp);
                        let exact = g.icp_spans(Polar::new(rr, wrap_angle(icp[1].atan2(icp[0]))));
                        assert_eq!(g.icp_spans_xy(icp, rr), exact, "k {k} d {d} r {r}");
                    }
                }
            }
        }
    }

    #[test]
    fn state_index_round_trip() {
        let g = grid();
        for idx in [0, 1, 21, 9260, 194_480, 12345] {
            assert_eq!(g.state_index(g.state_coords(idx)), idx);
        }
    }

    #[test]
    fn nearest_state_clamps_and_wraps() {
        let g = grid();
        let p = State::new(0.5, TAU - 1e-3, 0.0, 10.0);
        assert_eq!(g.nearest_state(&p), Some([20, 20, 0, 20]));
        let p = State::new(0.121, 0.01, 0.15, 1.0);
        let n = g.nearest_state(&p).unwrap();
        assert_eq!(n[0], 10);
        assert_eq!(n[1], 0);
        assert_eq!(g.nearest_state(&State::new(f64::NAN, 0.0, 0.1, 1.0)), None);
        // a swing foot just across to -y (354 deg) is nearest to theta_f,min
        let p = State::new(0.1, 1.0, 0.1, (354.0f64).to_radians());
        assert_eq!(g.nearest_state(&p).unwrap()[3], 0);
        let p = State::new(0.1, 1.0, 0.1, (186.0f64).to_radians());
        assert_eq!(g.nearest_state(&p).unwrap()[3], 20);
    }

    #[test]
    #[cfg(debug_assertions)]
    #[should_panic(expected = "table does not fit the grid")]
    fn short_table_is_caught_in_debug_builds() {
        let g = grid();
        let cell = g.surrounding(&State::new(0.2, 1.0, 0.22, 1.0)).unwrap();
        g.max_level(&cell, &[1u8; 100]);
    }
}
