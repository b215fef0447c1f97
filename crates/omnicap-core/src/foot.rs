//! The support foot's shape S (model.md section 1: the paper's disk of
//! radius w, Fig. 1), centred at the foot position in the support frame.
//!
//! Every use of the support region goes through [`FootShape`]: the paper's
//! CoP (the point of S nearest the ICP, [`FootShape::nearest_cop`]), the
//! zero-step test P0 ([`FootShape::contains`], strict), the quick radii of
//! the solver and controller (inside [`FootShape::inner_radius_m`] an ICP
//! is certainly in S, beyond [`FootShape::outer_radius_m`] certainly not),
//! the dead-state screen's and E1's bounds (every CoP lies within the outer
//! radius) and E1's CoP choices ([`FootShape::boundary_distance_m`]).
//! Formulas that hold only for a disk (eq. 10's radial form, the capsule of
//! two disks, the solver's word rule) match on [`FootShape::Disk`], so that
//! a new shape makes the compiler list them.
//!
//! Depends only on `numerics`.

use crate::numerics::radius;

/// The shape of a support foot, centred at the foot position, in the
/// support frame (m): the paper's disk, or the sole rectangle of feet.md
/// F1 (model.md section 11).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum FootShape {
    /// The paper's disk `{ p : |p| <= radius_m }` (Fig. 1; the configuration's
    /// `robot.foot_radius_m`).
    Disk {
        /// w, m (> 0).
        radius_m: f64,
    },
    /// The sole rectangle `{ (x, y) : |x| <= length_m / 2, |y| <= width_m / 2 }`
    /// (feet.md F1; `[robot.sole]`), along the support frame's axes (the
    /// feet do not turn; the rectangle is symmetric under the left foot's
    /// mirror).
    Sole {
        /// L: along the foot (support frame x), m (> 0).
        length_m: f64,
        /// W: across the foot (y), m (> 0).
        width_m: f64,
    },
}

impl FootShape {
    /// The disk of radius `radius_m`.
    pub const fn disk(radius_m: f64) -> Self {
        FootShape::Disk { radius_m }
    }

    /// The sole rectangle `length_m` x `width_m`.
    pub const fn sole(length_m: f64, width_m: f64) -> Self {
        FootShape::Sole { length_m, width_m }
    }

    /// The point of S nearest `icp` (both support frame, m): the paper's
    /// CoP, held at the ICP itself when the ICP is in S. Disk: `icp` when
    /// `|icp| <= w`, else `icp s` with `s = w / |icp|`.
    #[inline]
    pub fn nearest_cop(&self, icp: [f64; 2]) -> [f64; 2] {
        match *self {
            FootShape::Disk { radius_m: w } => {
                let r = radius(icp);
                if r <= w {
                    icp
                } else {
                    let s = w / r;
                    [icp[0] * s, icp[1] * s]
                }
            }
            // F2: (clamp(x, -L/2, L/2), clamp(y, -W/2, W/2))
            FootShape::Sole { length_m, width_m } => {
                let (hx, hy) = (0.5 * length_m, 0.5 * width_m);
                [icp[0].clamp(-hx, hx), icp[1].clamp(-hy, hy)]
            }
        }
    }

    /// [`FootShape::nearest_cop`] of the ICP at distance `r_m` in direction
    /// `(cos_theta, sin_theta)`: the form the step map evaluates. Disk:
    /// `min(r_m, w) (cos_theta, sin_theta)`.
    #[inline]
    pub fn nearest_cop_along(&self, r_m: f64, cos_theta: f64, sin_theta: f64) -> [f64; 2] {
        match *self {
            FootShape::Disk { radius_m: w } => {
                let r = r_m.min(w);
                [r * cos_theta, r * sin_theta]
            }
            FootShape::Sole { .. } => self.nearest_cop([r_m * cos_theta, r_m * sin_theta]),
        }
    }

    /// Whether `icp` (support frame, m) lies strictly inside S: the test of
    /// P0 (eq. 21 is open). Disk: `|icp| < w`, with `|icp|` as
    /// [`crate::numerics::radius`] forms it.
    #[inline]
    pub fn contains(&self, icp: [f64; 2]) -> bool {
        match *self {
            FootShape::Disk { radius_m: w } => radius(icp) < w,
            // F3: |x| < L/2 and |y| < W/2
            FootShape::Sole { length_m, width_m } => {
                icp[0].abs() < 0.5 * length_m && icp[1].abs() < 0.5 * width_m
            }
        }
    }

    /// [`FootShape::contains`] of the ICP at distance `r_m` from the foot
    /// position in direction `theta_rad` (polar, as a state holds it).
    /// Disk: `r_m < w`, exact (no trigonometry).
    #[inline]
    pub fn contains_polar(&self, r_m: f64, theta_rad: f64) -> bool {
        let _ = theta_rad;
        match *self {
            FootShape::Disk { radius_m: w } => r_m < w,
            FootShape::Sole { .. } => self.contains([r_m * theta_rad.cos(), r_m * theta_rad.sin()]),
        }
    }

    /// The radius of the largest disk about the foot position inside S, m:
    /// an ICP nearer than this is in S. Disk: w.
    #[inline]
    pub fn inner_radius_m(&self) -> f64 {
        match *self {
            FootShape::Disk { radius_m } => radius_m,
            // F1: w_in = min(L, W) / 2
            FootShape::Sole { length_m, width_m } => 0.5 * length_m.min(width_m),
        }
    }

    /// The radius of the smallest disk about the foot position holding S,
    /// m: every CoP lies within it, and an ICP beyond it is outside S.
    /// Disk: w.
    #[inline]
    pub fn outer_radius_m(&self) -> f64 {
        match *self {
            FootShape::Disk { radius_m } => radius_m,
            // the corner
            FootShape::Sole { length_m, width_m } => radius([0.5 * length_m, 0.5 * width_m]),
        }
    }

    /// The distance from the foot position to where the ray at angle
    /// `direction_rad` (from +x of the support frame) leaves S, m: E1's CoP
    /// choices sit at fractions of it. Disk: w in every direction. Sole:
    /// `min(L / (2 |cos phi|), W / (2 |sin phi|))` (a zero component
    /// bounds nothing).
    #[inline]
    pub fn boundary_distance_m(&self, direction_rad: f64) -> f64 {
        match *self {
            FootShape::Disk { radius_m } => radius_m,
            FootShape::Sole { length_m, width_m } => sole_exit_scale(
                length_m,
                width_m,
                direction_rad.cos().abs(),
                direction_rad.sin().abs(),
            ),
        }
    }

    /// w of the formulas that hold for a disk only (eq. 10's radial form,
    /// the capsule of two disks, the solver's word rule): the disk's
    /// radius. A sole's paths take its own formulas (the 2-D touchdown
    /// [`crate::Model::sole_touchdown_xy`], [`FootShape::hull_contains`]);
    /// for it this is its inner radius w_in, the grid's length scale (F1).
    #[inline]
    pub(crate) fn radial_radius_m(&self) -> f64 {
        match *self {
            FootShape::Disk { radius_m } => radius_m,
            FootShape::Sole { .. } => self.inner_radius_m(),
        }
    }

    /// Whether `p` lies strictly inside the convex hull of this shape
    /// centred at the origin and a copy centred at `u` (both in one
    /// frame, m): the capsule P0 of two feet (model.md section 4 for the
    /// disk, feet.md F3 for the sole). Sole: the hull of two translated
    /// rectangles is the segment `[0, u]` plus the rectangle, whose interior
    /// is `{ p : exists t in [0, 1], |p_x - t u_x| < L/2, |p_y - t u_y| <
    /// W/2 }`; each axis bounds `t` to an open interval, and the test is
    /// that their intersection meets `[0, 1]` (at `t = 0` the test is
    /// exact: the signs of the divisions decide). Disk: within w of the
    /// segment.
    pub fn hull_contains(&self, p: [f64; 2], u: [f64; 2]) -> bool {
        self.hull_part_contains(p, u, 1.0)
    }

    /// [`FootShape::hull_contains`] for the part of the hull swept by the
    /// shape's centre over `t in [0, t_max]` of the segment `[0, u]`: the
    /// test is exact at the shape at the origin. The open hull is the union
    /// of its two halves (`t_max = 1/2`) seen from either end (an interior
    /// point has an open interval of admissible `t`), which is how the
    /// sole's capsule P0 is tested: each half in the frame of the foot it
    /// starts from ([`crate::Model::in_zero_step`]).
    pub fn hull_part_contains(&self, p: [f64; 2], u: [f64; 2], t_max: f64) -> bool {
        match *self {
            FootShape::Disk { radius_m: w } => {
                let uu = u[0] * u[0] + u[1] * u[1];
                let t = if uu > 0.0 {
                    ((p[0] * u[0] + p[1] * u[1]) / uu).clamp(0.0, t_max)
                } else {
                    0.0
                };
                radius([p[0] - t * u[0], p[1] - t * u[1]]) < w
            }
            FootShape::Sole { length_m, width_m } => {
                sweep_interval(p, u, [0.5 * length_m, 0.5 * width_m], true)
                    .is_some_and(|(lo, hi)| lo < hi && lo < t_max && hi > 0.0)
            }
        }
    }

    /// The point nearest `p` of the closed convex hull of this shape at the
    /// origin and a copy at `u` (one frame, m): `p` itself when it lies in
    /// it. The double-support CoP (feet.md F3, E2's rule). Disk: about the
    /// segment point nearest `p`, `w` towards `p`. Sole: the hull is a
    /// convex polygon whose edges lie on the two rectangles' edges and on
    /// the four segments joining their corresponding corners; the two
    /// rectangles and the four segments lie in the hull and cover its
    /// boundary, so for `p` outside it the nearest of their nearest points
    /// (a rectangle's: the clamp) is the hull's.
    pub fn hull_nearest(&self, p: [f64; 2], u: [f64; 2]) -> [f64; 2] {
        match *self {
            FootShape::Disk { radius_m: w } => {
                let uu = u[0] * u[0] + u[1] * u[1];
                let along = p[0] * u[0] + p[1] * u[1];
                let c = if along <= 0.0 || uu == 0.0 {
                    [0.0, 0.0]
                } else if along >= uu {
                    u
                } else {
                    let k = along / uu;
                    [k * u[0], k * u[1]]
                };
                let d = [p[0] - c[0], p[1] - c[1]];
                let r = radius(d);
                if r <= w {
                    p
                } else {
                    [c[0] + d[0] * (w / r), c[1] + d[1] * (w / r)]
                }
            }
            FootShape::Sole { length_m, width_m } => {
                let (hx, hy) = (0.5 * length_m, 0.5 * width_m);
                if closed_sweep_contains(p, u, hx, hy) {
                    return p;
                }
                let d2 = |q: [f64; 2]| {
                    let (dx, dy) = (p[0] - q[0], p[1] - q[1]);
                    dx * dx + dy * dy
                };
                // the two soles (their nearest points: the clamps)
                let old = [p[0].clamp(-hx, hx), p[1].clamp(-hy, hy)];
                let new = [
                    u[0] + (p[0] - u[0]).clamp(-hx, hx),
                    u[1] + (p[1] - u[1]).clamp(-hy, hy),
                ];
                let mut best = if d2(new) < d2(old) { new } else { old };
                let mut best_d2 = d2(best);
                // the four segments joining corresponding corners
                for c in [[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]] {
                    let q = nearest_on_segment(p, c, [c[0] + u[0], c[1] + u[1]]);
                    let dq = d2(q);
                    if dq < best_d2 {
                        (best, best_d2) = (q, dq);
                    }
                }
                best
            }
        }
    }

    /// The point where the ray at angle `direction_rad` leaves S, m:
    /// [`FootShape::boundary_distance_m`] times `(cos, sin)`.
    #[inline]
    pub fn boundary_point(&self, direction_rad: f64) -> [f64; 2] {
        let (c, s) = (direction_rad.cos(), direction_rad.sin());
        match *self {
            FootShape::Disk { radius_m } => [radius_m * c, radius_m * s],
            FootShape::Sole { .. } => self.boundary_point_toward([c, s]),
        }
    }

    /// The point where the ray from the foot position along `direction`
    /// (support frame; any length > 0) leaves S, m: b(phi) of feet.md F2
    /// for `direction = (cos phi, sin phi)`, the form E1's CoP choices on a
    /// sole take (the direction turned from theta_cp's by a product, no
    /// trigonometry). Disk: `w direction / |direction|`. Sole: `d
    /// direction` with `d = min(L / (2 |dx|), W / (2 |dy|))` (a zero
    /// component bounds nothing), so that the point lies on S's boundary
    /// whatever the direction's length.
    #[inline]
    pub fn boundary_point_toward(&self, direction: [f64; 2]) -> [f64; 2] {
        let [dx, dy] = direction;
        let d = match *self {
            FootShape::Disk { radius_m } => radius_m / radius(direction),
            FootShape::Sole { length_m, width_m } => {
                sole_exit_scale(length_m, width_m, dx.abs(), dy.abs())
            }
        };
        [d * dx, d * dy]
    }
}

/// The scale `t` at which the ray `t (c, s)` from the centre of the sole
/// `length_m` x `width_m` leaves it, for `c, s >= 0` (a direction's
/// absolute components): `min(L / (2 c), W / (2 s))`, a zero component
/// bounding nothing (`L / (2 * +0.0)` is `+inf`). With
/// `(c, s) = (|cos phi|, |sin phi|)` it is the exit distance along `phi`.
#[inline]
fn sole_exit_scale(length_m: f64, width_m: f64, c: f64, s: f64) -> f64 {
    (0.5 * length_m / c).min(0.5 * width_m / s)
}

/// Whether `p` lies in the closed rectangle of half extents `(hx, hy)`
/// swept along `[0, u]`: some `t in [0, 1]` with `|p - t u| <= (hx, hy)`.
fn closed_sweep_contains(p: [f64; 2], u: [f64; 2], hx: f64, hy: f64) -> bool {
    sweep_interval(p, u, [hx, hy], false).is_some_and(|(lo, hi)| lo.max(0.0) <= hi.min(1.0))
}

/// The parameters `t` with `|p - t u| <= h` on both axes (`< h` when
/// `strict`), as the interval `(lo, hi)` of the slabs' intersection
/// (unbounded where `u` is 0 on an axis that holds `p`); `None` when an
/// axis with `u = 0` excludes `p`, or `p` is NaN.
fn sweep_interval(p: [f64; 2], u: [f64; 2], h: [f64; 2], strict: bool) -> Option<(f64, f64)> {
    if p[0].is_nan() || p[1].is_nan() {
        return None;
    }
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for k in 0..2 {
        if u[k] == 0.0 {
            if p[k].abs() > h[k] || (strict && p[k].abs() == h[k]) {
                return None;
            }
            continue;
        }
        let (a, b) = ((p[k] - h[k]) / u[k], (p[k] + h[k]) / u[k]);
        let (a, b) = if u[k] > 0.0 { (a, b) } else { (b, a) };
        lo = lo.max(a);
        hi = hi.min(b);
    }
    Some((lo, hi))
}

/// The point of the segment `[a, b]` nearest `p`.
fn nearest_on_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    let d = [b[0] - a[0], b[1] - a[1]];
    let dd = d[0] * d[0] + d[1] * d[1];
    if dd == 0.0 {
        return a;
    }
    let t = (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / dd).clamp(0.0, 1.0);
    [a[0] + t * d[0], a[1] + t * d[1]]
}

#[cfg(test)]
mod tests {
    use super::*;

    const DISK: FootShape = FootShape::disk(0.04);
    /// The MuJoCo humanoid's sole, 0.10 x 0.08 m.
    const SOLE: FootShape = FootShape::sole(0.10, 0.08);

    /// The swept rectangle is closed (its rim counts), the hull halves are
    /// open, and a NaN point lies in neither (the closed test once let a
    /// NaN through on a diagonal sweep, where `f64::max` skips the NaN).
    #[test]
    fn sweeps_are_closed_or_open_and_refuse_nan() {
        let u = [0.1, 0.1];
        assert!(closed_sweep_contains([0.05, 0.04], u, 0.05, 0.04));
        assert!(closed_sweep_contains([0.1, 0.1], u, 0.05, 0.04));
        assert!(!closed_sweep_contains([0.2, 0.0], u, 0.05, 0.04));
        assert!(!closed_sweep_contains([f64::NAN, f64::NAN], u, 0.05, 0.04));
        assert!(!closed_sweep_contains(
            [f64::NAN, 0.0],
            [0.1, 0.0],
            0.05,
            0.04
        ));
        assert!(!SOLE.hull_part_contains([0.05, 0.0], [0.0, 0.1], 1.0));
        assert!(SOLE.hull_part_contains([0.0499, 0.0], [0.0, 0.1], 1.0));
        assert!(!SOLE.hull_part_contains([f64::NAN, f64::NAN], u, 1.0));
    }

    #[test]
    fn sole_nearest_cop_clamps_each_axis() {
        // inside: the ICP itself
        assert_eq!(SOLE.nearest_cop([0.01, -0.03]), [0.01, -0.03]);
        // beyond the front edge, within the width: onto the edge
        assert_eq!(SOLE.nearest_cop([0.2, 0.01]), [0.05, 0.01]);
        // beyond a corner: the corner
        assert_eq!(SOLE.nearest_cop([-0.3, 0.5]), [-0.05, 0.04]);
        assert_eq!(SOLE.nearest_cop([0.07, -0.06]), [0.05, -0.04]);
        // beside: onto the side, x kept
        assert_eq!(SOLE.nearest_cop([0.02, -0.1]), [0.02, -0.04]);
        // along a ray: the Cartesian point clamped
        assert_eq!(SOLE.nearest_cop_along(0.2, 1.0, 0.0), [0.05, 0.0]);
        assert_eq!(SOLE.nearest_cop_along(0.2, 0.0, -1.0), [0.0, -0.04]);
    }

    #[test]
    fn sole_contains_is_strict_on_each_edge() {
        assert!(SOLE.contains([0.0, 0.0]));
        assert!(SOLE.contains([0.049, 0.039]));
        assert!(SOLE.contains([-0.049, -0.039]));
        // on the edges and corners: outside
        assert!(!SOLE.contains([0.05, 0.0]));
        assert!(!SOLE.contains([-0.05, 0.0]));
        assert!(!SOLE.contains([0.0, 0.04]));
        assert!(!SOLE.contains([0.0, -0.04]));
        assert!(!SOLE.contains([0.05, 0.04]));
        assert!(SOLE.contains([0.05f64.next_down(), 0.04f64.next_down()]));
        // outside the inscribed disk but inside the sole (the fore-aft
        // support the disk throws away)
        assert!(SOLE.contains([0.045, 0.0]));
        assert!(!DISK.contains([0.045, 0.0]));
        assert!(!SOLE.contains([f64::NAN, 0.0]));
        assert!(SOLE.contains_polar(0.045, 0.0));
        assert!(!SOLE.contains_polar(0.045, std::f64::consts::FRAC_PI_2));
    }

    #[test]
    fn sole_radii_and_boundary() {
        // w_in = min(L, W) / 2, w_out = |(L/2, W/2)| = sqrt(0.0041)
        assert_eq!(SOLE.inner_radius_m(), 0.04);
        assert!((SOLE.outer_radius_m() - 0.0041f64.sqrt()).abs() < 1e-17);
        assert_eq!(FootShape::sole(0.06, 0.127).inner_radius_m(), 0.03);
        // along the axes: the half extents
        assert_eq!(SOLE.boundary_distance_m(0.0), 0.05);
        assert!((SOLE.boundary_distance_m(std::f64::consts::FRAC_PI_2) - 0.04).abs() < 1e-17);
        assert!((SOLE.boundary_distance_m(std::f64::consts::PI) - 0.05).abs() < 1e-17);
        // 45 degrees: the side y = 0.04 is met first, at 0.04 sqrt 2
        let d = SOLE.boundary_distance_m(std::f64::consts::FRAC_PI_4);
        assert!((d - 0.04 * 2f64.sqrt()).abs() < 1e-16, "{d}");
        // towards the corner: the corner
        let corner = 0.04f64.atan2(0.05);
        assert!((SOLE.boundary_distance_m(corner) - SOLE.outer_radius_m()).abs() < 1e-16);
        let [x, y] = SOLE.boundary_point(0.3);
        assert!((x - 0.05).abs() < 1e-16 && y.abs() < 0.04, "{x} {y}");
        // every boundary point is on the rim: not inside, inside just nearer
        for k in 0..64 {
            let phi = std::f64::consts::TAU * f64::from(k) / 64.0;
            let [x, y] = SOLE.boundary_point(phi);
            assert!(
                !SOLE.contains([x * (1.0 + 1e-12), y * (1.0 + 1e-12)]),
                "{phi}"
            );
            assert!(
                SOLE.contains([x * (1.0 - 1e-12), y * (1.0 - 1e-12)]),
                "{phi}"
            );
        }
    }

    /// b(phi) of feet.md F2 on the 0.10 x 0.08 sole (L/2 = 0.05, W/2 =
    /// 0.04) by hand, on each edge and at a corner: the ray along `(dx,
    /// dy)` meets x = +-0.05 at `0.05 / |dx|` and y = +-0.04 at `0.04 /
    /// |dy|`, the nearer counts; the direction's length does not matter.
    #[test]
    fn sole_boundary_point_on_each_edge_and_at_a_corner() {
        let cases = [
            // front edge x = 0.05: (1, 0.5) meets it at t = 0.05 (y = 0.025)
            ([1.0, 0.5], [0.05, 0.025]),
            ([2.0, 1.0], [0.05, 0.025]),
            ([1.0, 0.0], [0.05, 0.0]),
            // back edge x = -0.05: (-2, 1) at t = 0.025, y = 0.025
            ([-2.0, 1.0], [-0.05, 0.025]),
            // the +y side: (1, 1) at t = min(0.05, 0.04) = 0.04
            ([1.0, 1.0], [0.04, 0.04]),
            ([0.0, 1.0], [0.0, 0.04]),
            // the -y side: (-1, -2) at t = min(0.05, 0.02) = 0.02
            ([-1.0, -2.0], [-0.02, -0.04]),
            ([0.0, -3.0], [0.0, -0.04]),
            // the corners: (5, 4) at t = 0.01 on both
            ([5.0, 4.0], [0.05, 0.04]),
            ([-0.5, -0.4], [-0.05, -0.04]),
            ([0.05, -0.04], [0.05, -0.04]),
        ];
        for (dir, want) in cases {
            let got = SOLE.boundary_point_toward(dir);
            assert!(
                (got[0] - want[0]).abs() < 1e-17 && (got[1] - want[1]).abs() < 1e-17,
                "{dir:?}: {got:?} vs {want:?}"
            );
        }
        // the angle form is the same point
        let phi = 0.5f64.atan2(1.0);
        assert_eq!(
            SOLE.boundary_point(phi),
            SOLE.boundary_point_toward([phi.cos(), phi.sin()])
        );
        // the disk: w along the direction, whatever its length
        let got = DISK.boundary_point_toward([3.0, 4.0]);
        assert!(
            (got[0] - 0.024).abs() < 1e-17 && (got[1] - 0.032).abs() < 1e-17,
            "{got:?}"
        );
    }

    /// The hull of two soles: strict, the corridor between them included,
    /// the corners' cut-off triangles of a diagonal pair excluded.
    #[test]
    fn sole_hull_of_two_soles() {
        let u = [0.0, 0.1];
        // inside the first, the second and between them
        assert!(SOLE.hull_contains([0.0, 0.0], u));
        assert!(SOLE.hull_contains([0.049, 0.1], u));
        assert!(SOLE.hull_contains([-0.049, 0.05], u));
        // the sides: open
        assert!(!SOLE.hull_contains([0.05, 0.05], u));
        assert!(!SOLE.hull_contains([0.0, -0.04], u));
        assert!(!SOLE.hull_contains([0.0, 0.14], u));
        assert!(SOLE.hull_contains([0.0, 0.14f64.next_down()], u));
        // a diagonal pair: (0.1, 0.1); the hull's edge from the first's
        // corner (0.05, -0.04) to the second's (0.15, 0.06) is the line
        // y = x - 0.09: below it outside, above inside
        let d = [0.1, 0.1];
        assert!(SOLE.hull_contains([0.1, 0.0205], d));
        assert!(!SOLE.hull_contains([0.1, 0.0095], d));
        assert!(!SOLE.hull_contains([0.1, 0.2], d));
        assert!(!SOLE.hull_contains([f64::NAN, 0.0], d));
        // the disk's capsule
        assert!(DISK.hull_contains([0.03, 0.05], u));
        assert!(!DISK.hull_contains([0.045, 0.05], u));
    }

    /// The hull's nearest point: inside (closed) the point itself; beside a
    /// sole's side onto it; in the corridor's side onto the bridging edge;
    /// beyond the diagonal pair's bridging edge onto it, perpendicularly.
    #[test]
    fn sole_hull_nearest_point() {
        let u = [0.0, 0.1];
        assert_eq!(SOLE.hull_nearest([0.01, 0.07], u), [0.01, 0.07]);
        assert_eq!(SOLE.hull_nearest([0.05, 0.05], u), [0.05, 0.05]);
        let q = SOLE.hull_nearest([0.08, 0.05], u);
        assert!(
            (q[0] - 0.05).abs() < 1e-17 && (q[1] - 0.05).abs() < 1e-17,
            "{q:?}"
        );
        let q = SOLE.hull_nearest([0.0, -0.1], u);
        assert!(q[0].abs() < 1e-17 && (q[1] + 0.04).abs() < 1e-17, "{q:?}");
        let q = SOLE.hull_nearest([0.2, 0.3], u);
        assert!(
            (q[0] - 0.05).abs() < 1e-17 && (q[1] - 0.14).abs() < 1e-17,
            "{q:?}"
        );
        // the diagonal pair (0.1, 0.1): the edge y = x - 0.09 from (0.05,
        // -0.04) to (0.15, 0.06); (0.12, -0.01) lies 0.04 / sqrt 2 from it,
        // its foot (0.10, 0.01)
        let q = SOLE.hull_nearest([0.12, -0.01], [0.1, 0.1]);
        assert!(
            (q[0] - 0.1).abs() < 1e-15 && (q[1] - 0.01).abs() < 1e-15,
            "{q:?}"
        );
        // the disk: w towards the point from the segment
        let q = DISK.hull_nearest([0.1, 0.05], u);
        assert!(
            (q[0] - 0.04).abs() < 1e-17 && (q[1] - 0.05).abs() < 1e-17,
            "{q:?}"
        );
        // every nearest point lies in the closed hull, and no sampled hull
        // point is nearer
        for k in 0..40 {
            let phi = std::f64::consts::TAU * f64::from(k) / 40.0;
            let p = [0.05 + 0.2 * phi.cos(), 0.05 + 0.2 * phi.sin()];
            let d = [0.08, 0.1];
            let q = SOLE.hull_nearest(p, d);
            // in the closed hull (to rounding: the sole grown by 1e-12 m)
            assert!(
                closed_sweep_contains(q, d, 0.05 + 1e-12, 0.04 + 1e-12),
                "{p:?} {q:?}"
            );
            let dq = radius([p[0] - q[0], p[1] - q[1]]);
            // the boundaries of the sole swept along [0, d], 5 mm apart
            for i in 0..=20 {
                for j in 0..=20 {
                    let (t, f) = (f64::from(i) / 20.0, f64::from(j) / 10.0 - 1.0);
                    let (cx, cy) = (t * d[0], t * d[1]);
                    for s in [
                        [cx + 0.05 * f, cy + 0.04],
                        [cx + 0.05 * f, cy - 0.04],
                        [cx + 0.05, cy + 0.04 * f],
                        [cx - 0.05, cy + 0.04 * f],
                    ] {
                        assert!(radius([p[0] - s[0], p[1] - s[1]]) >= dq - 1e-15, "{p:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn disk_nearest_cop_is_the_icp_inside_and_the_rim_point_outside() {
        // inside and on the rim: the ICP itself
        assert_eq!(DISK.nearest_cop([0.01, -0.02]), [0.01, -0.02]);
        assert_eq!(DISK.nearest_cop([0.0, 0.0]), [0.0, 0.0]);
        assert_eq!(DISK.nearest_cop([0.04, 0.0]), [0.04, 0.0]);
        // outside: (0.3, 0.4) has |p| = 0.5, the rim point is 0.04 (0.6, 0.8)
        let [x, y] = DISK.nearest_cop([0.3, 0.4]);
        assert!(
            (x - 0.024).abs() < 1e-17 && (y - 0.032).abs() < 1e-17,
            "{x} {y}"
        );
        let [x, y] = DISK.nearest_cop([0.0, -0.1]);
        assert_eq!((x, y), (0.0, -0.04));
        // along a ray: min(r, w) times the direction
        assert_eq!(
            DISK.nearest_cop_along(0.03, 0.6, 0.8),
            [0.03 * 0.6, 0.03 * 0.8]
        );
        assert_eq!(
            DISK.nearest_cop_along(0.5, 0.6, 0.8),
            [0.04 * 0.6, 0.04 * 0.8]
        );
        assert_eq!(DISK.nearest_cop_along(0.5, -1.0, 0.0), [-0.04, 0.0]);
    }

    #[test]
    fn disk_contains_is_strict_at_the_rim() {
        assert!(DISK.contains([0.0, 0.0]));
        assert!(DISK.contains([0.039, 0.0]));
        assert!(DISK.contains([0.0, 0.04f64.next_down()]));
        // on the rim: outside (P0 is open)
        assert!(!DISK.contains([0.04, 0.0]));
        assert!(!DISK.contains([0.0, -0.04]));
        assert!(!DISK.contains([0.04f64.next_up(), 0.0]));
        // off the axes: just inside the rim point 0.04 (0.6, 0.8), and
        // just outside it
        assert!(DISK.contains([0.024 * (1.0 - 1e-12), 0.032 * (1.0 - 1e-12)]));
        assert!(!DISK.contains([0.024 * (1.0 + 1e-12), 0.032 * (1.0 + 1e-12)]));
        assert!(!DISK.contains([f64::NAN, 0.0]));
        // polar: the radius as given
        assert!(DISK.contains_polar(0.04f64.next_down(), 2.0));
        assert!(!DISK.contains_polar(0.04, 2.0));
        assert!(!DISK.contains_polar(0.05, 0.0));
        assert!(DISK.contains_polar(0.0, 5.0));
    }

    #[test]
    fn disk_radii_and_boundary_are_its_radius() {
        assert_eq!(DISK.inner_radius_m(), 0.04);
        assert_eq!(DISK.outer_radius_m(), 0.04);
        for phi in [0.0, 1.0, 2.5, -3.0] {
            assert_eq!(DISK.boundary_distance_m(phi), 0.04);
            let [x, y] = DISK.boundary_point(phi);
            assert!((x.hypot(y) - 0.04).abs() < 1e-17, "{phi}");
            assert!((y.atan2(x) - phi).abs() < 1e-12, "{phi}");
        }
        assert_eq!(DISK.boundary_point(0.0), [0.04, 0.0]);
    }
}
