//! The checked robot model and the step map f (model.md sections 1-4,
//! paper eqs. 7-17).

use std::f64::consts::PI;

use crate::config::{Config, ZeroStep};
use crate::foot::FootShape;
use crate::numerics::{exp, radius, wrap_angle};

/// A point in polar coordinates of a support frame: `r` in metres, `theta`
/// in radians measured from +x, counter-clockwise (model.md section 1).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Polar {
    /// Distance from the support foot centre, m.
    pub r: f64,
    /// Direction from +x, rad.
    pub theta: f64,
}

impl Polar {
    /// A polar point.
    pub const fn new(r: f64, theta: f64) -> Self {
        Polar { r, theta }
    }

    /// From Cartesian `(x, y)`; `theta` in `[0, 2 pi)`.
    pub fn from_xy(x: f64, y: f64) -> Self {
        Polar {
            r: x.hypot(y),
            theta: wrap_angle(y.atan2(x)),
        }
    }

    /// Cartesian `(x, y) = (r cos theta, r sin theta)`, evaluated this one
    /// way everywhere.
    #[inline]
    pub fn to_xy(self) -> [f64; 2] {
        [self.r * self.theta.cos(), self.r * self.theta.sin()]
    }
}

/// Distance of two points given in polar coordinates (eq. 8).
///
/// `sqrt(r1^2 + r2^2 - 2 r1 r2 cos(theta1 - theta2))`, with the radicand
/// clamped at zero so that coincident points give exactly 0, never NaN.
#[inline]
pub fn polar_distance(a: Polar, b: Polar) -> f64 {
    (a.r * a.r + b.r * b.r - 2.0 * a.r * b.r * (a.theta - b.theta).cos())
        .max(0.0)
        .sqrt()
}

/// State x = (d_cp, d_sw): ICP and swing foot relative to the support foot,
/// in the (mirrored) support frame (eq. 5).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    /// ICP in the support frame, `(r_cp, theta_cp)`.
    pub icp: Polar,
    /// Swing foot in the support frame, `(r_sw, theta_sw)`.
    pub swing: Polar,
}

impl State {
    /// `(r_cp, theta_cp, r_sw, theta_sw)`.
    pub const fn new(r_cp: f64, theta_cp: f64, r_sw: f64, theta_sw: f64) -> Self {
        State {
            icp: Polar::new(r_cp, theta_cp),
            swing: Polar::new(r_sw, theta_sw),
        }
    }

    /// True when all four coordinates are finite.
    pub fn is_finite(&self) -> bool {
        self.icp.r.is_finite()
            && self.icp.theta.is_finite()
            && self.swing.r.is_finite()
            && self.swing.theta.is_finite()
    }
}

/// The ICP at touchdown in the *old* support frame, as the step map forms
/// it (eqs. 10-11): distance `r_hat` from the old support foot along the
/// direction `(cos theta_cp, sin theta_cp)`. The capsule zero-step test is
/// evaluated here, where the old foot's boundary `r_hat = w` is exact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TouchdownIcp {
    /// r_hat, m.
    pub r_m: f64,
    /// cos theta_cp.
    pub cos_theta: f64,
    /// sin theta_cp.
    pub sin_theta: f64,
}

impl TouchdownIcp {
    /// From the polar form `(r_hat, theta_hat)`.
    #[inline]
    pub fn from_polar(p: Polar) -> Self {
        TouchdownIcp {
            r_m: p.r,
            cos_theta: p.theta.cos(),
            sin_theta: p.theta.sin(),
        }
    }

    /// From coordinates `(a, b)` in the frame of the start ICP's direction
    /// `(cos theta_cp, sin theta_cp)`: the point `a (c, s) + b (-s, c)`
    /// (extended model E1, where a CoP off the ICP ray turns the ICP).
    /// With `b = 0` and `a >= 0` (the paper's CoP) the point is stored as
    /// `(a, cos_theta, sin_theta)` exactly.
    #[inline]
    pub fn from_rotated(a: f64, b: f64, cos_theta: f64, sin_theta: f64) -> Self {
        if b == 0.0 && a >= 0.0 {
            return TouchdownIcp {
                r_m: a,
                cos_theta,
                sin_theta,
            };
        }
        let r_m = a.hypot(b);
        if r_m > 0.0 {
            TouchdownIcp {
                r_m,
                cos_theta: (a * cos_theta - b * sin_theta) / r_m,
                sin_theta: (a * sin_theta + b * cos_theta) / r_m,
            }
        } else {
            TouchdownIcp {
                r_m: 0.0,
                cos_theta,
                sin_theta,
            }
        }
    }

    /// From Cartesian `(x, y)` in the old support frame (a sole's 2-D
    /// touchdown, feet.md F2): `r = |(x, y)|` and the direction `(x, y) /
    /// r` (`(1, 0)` at the origin).
    #[inline]
    pub fn from_xy(xy: [f64; 2]) -> Self {
        let r_m = radius(xy);
        if r_m > 0.0 {
            TouchdownIcp {
                r_m,
                cos_theta: xy[0] / r_m,
                sin_theta: xy[1] / r_m,
            }
        } else {
            TouchdownIcp {
                r_m: 0.0,
                cos_theta: 1.0,
                sin_theta: 0.0,
            }
        }
    }

    /// Cartesian `(r_hat cos, r_hat sin)`, old support frame, m.
    #[inline]
    pub fn xy(&self) -> [f64; 2] {
        [self.r_m * self.cos_theta, self.r_m * self.sin_theta]
    }

    /// The polar form `(r_hat, theta_hat)`, theta in `[0, 2 pi)`.
    pub fn polar(&self) -> Polar {
        Polar::new(self.r_m, wrap_angle(self.sin_theta.atan2(self.cos_theta)))
    }
}

/// One CoP choice of the extended model (E1) in the frame of the ICP's
/// direction at the start of the step: the CoP is held at
/// `along (cos theta_cp, sin theta_cp) + across (-sin theta_cp, cos theta_cp)`,
/// i.e. at `w (i / R) (cos(theta_cp + phi_j), sin(theta_cp + phi_j))` with
/// `phi_j = 2 pi j / K`. That is the disk's; a sole's choice (i, j) sits at
/// `(i / R) b(theta_cp + phi_j)` and depends on theta_cp
/// ([`Model::sole_cop_xy`]), so `along_m` and `across_m` are not its.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CopChoice {
    /// Ring i, 1..=R (R is the paper's radius w).
    pub ring: u32,
    /// Direction j, 0..K; 0 points along the ICP.
    pub direction: u32,
    /// w (i / R) cos(2 pi j / K), m.
    pub along_m: f64,
    /// w (i / R) sin(2 pi j / K), m.
    pub across_m: f64,
}

/// The result of one step of the exact step map f (eqs. 7-17, with the
/// extended model's CoP choice and double support).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// Step duration tau (eq. 7), s: lift-off to touchdown.
    pub duration_s: f64,
    /// The CoP held during the step, old support frame, Cartesian, m (the
    /// point of the disk nearest the ICP for the paper's choice).
    pub cop_xy: [f64; 2],
    /// ICP at touchdown in the *old* support frame, `(r_hat, theta_hat)` (eqs. 10-11).
    pub icp_at_touchdown: Polar,
    /// The ICP at touchdown in the *new* mirrored support frame, Cartesian:
    /// where P0 is tested.
    pub icp_touchdown_next_xy: [f64; 2],
    /// With double support (T_ds > 0): the CoP held during it, the capsule
    /// point nearest the touchdown ICP, old support frame, m. `None` when
    /// T_ds = 0 or the touchdown ICP is in P0 (the robot is captured and
    /// stays in double support).
    pub double_support_cop_xy: Option<[f64; 2]>,
    /// ICP after the reset (at lift-off of the next step), Cartesian
    /// `(alpha, beta)` in the new mirrored support frame (eqs. 14-15); equal
    /// to `icp_touchdown_next_xy` without a double-support phase.
    pub icp_next_xy: [f64; 2],
    /// The state after the reset (eqs. 14-17), at the next lift-off.
    pub next: State,
    touchdown: TouchdownIcp,
}

impl Step {
    /// The ICP at touchdown in the form [`Model::in_zero_step`] takes.
    #[inline]
    pub fn touchdown(&self) -> TouchdownIcp {
        self.touchdown
    }
}

/// `(a, b)` of the touchdown ICP in the start ICP's frame for an E1 CoP
/// choice `c`: `a = (r_cp - along) e + along`, `b = across - across e`
/// (`xi_td = e xi_0 - (e - 1) c`).
#[inline(always)]
pub(crate) fn cop_touchdown_ab(r_cp: f64, c: CopChoice, growth: f64) -> (f64, f64) {
    (
        (r_cp - c.along_m) * growth + c.along_m,
        c.across_m - c.across_m * growth,
    )
}

/// The checked robot model. Build it with [`crate::Problem::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// S: the support foot's shape (the disk of radius w).
    pub(crate) foot: FootShape,
    /// z0: CoM height, m.
    pub(crate) z0: f64,
    /// g: gravity, m/s^2.
    pub(crate) g: f64,
    /// omega0 = sqrt(g / z0), 1/s.
    pub(crate) omega0: f64,
    /// v_max: swing foot speed, m/s.
    pub(crate) v_max: f64,
    /// 1 / v_max, s/m: eq. 7 is evaluated as a product with it.
    pub(crate) inv_v_max: f64,
    /// dt_min: minimum step duration, s.
    pub(crate) dt_min: f64,
    /// r_cp,max, m.
    pub(crate) r_cp_max: f64,
    /// r_f,min, m.
    pub(crate) r_f_min: f64,
    /// r_f,max, m.
    pub(crate) r_f_max: f64,
    /// theta_f,min, rad.
    pub(crate) theta_f_min: f64,
    /// theta_f,max, rad.
    pub(crate) theta_f_max: f64,
    /// Zero-step set.
    pub(crate) zero_step: ZeroStep,
    /// CoP choices (E1), the paper's first.
    pub(crate) cop: Vec<CopChoice>,
    /// R, K of the CoP choices.
    pub(crate) cop_rings: u32,
    pub(crate) cop_directions: u32,
    /// T_ds: double-support time (E2), s.
    pub(crate) t_ds: f64,
    /// exp(omega0 T_ds).
    pub(crate) ds_growth: f64,
    /// Per CoP choice (input order): `(i / R, cos phi_j, sin phi_j)` with
    /// `phi_j = 2 pi j / K`, from which a sole's choices are placed for
    /// each theta_cp ([`Model::sole_cop_xy`]).
    pub(crate) cop_turns: Vec<[f64; 3]>,
}

/// The CoP choices of E1 in input order: the paper's (i = R, j = 0) first,
/// then i descending from R, j ascending; choice (i, j) at `(i / R)
/// b(phi_j)`, b the point where the ray at phi_j leaves the foot
/// ([`FootShape::boundary_distance_m`]; the disk's is w in every direction,
/// so the choices do not depend on theta_cp).
/// `(i / R, cos phi_j, sin phi_j)` of each CoP choice of [`cop_choices`],
/// in the same order (`(1, 1, 0)` for the paper's).
fn cop_turns(rings: u32, directions: u32) -> Vec<[f64; 3]> {
    let mut out = Vec::with_capacity(rings as usize * directions as usize);
    for i in (1..=rings).rev() {
        for j in 0..directions {
            let phi = std::f64::consts::TAU * f64::from(j) / f64::from(directions);
            let fraction = f64::from(i) / f64::from(rings);
            out.push(if j == 0 {
                [fraction, 1.0, 0.0]
            } else {
                [fraction, phi.cos(), phi.sin()]
            });
        }
    }
    out
}

fn cop_choices(foot: &FootShape, rings: u32, directions: u32) -> Vec<CopChoice> {
    let mut out = Vec::with_capacity(rings as usize * directions as usize);
    for i in (1..=rings).rev() {
        for j in 0..directions {
            let phi = std::f64::consts::TAU * f64::from(j) / f64::from(directions);
            let rho = foot.boundary_distance_m(phi) * (f64::from(i) / f64::from(rings));
            let (along_m, across_m) = if j == 0 {
                (rho, 0.0)
            } else {
                (rho * phi.cos(), rho * phi.sin())
            };
            out.push(CopChoice {
                ring: i,
                direction: j,
                along_m,
                across_m,
            });
        }
    }
    out
}

impl Model {
    pub(crate) fn new_unchecked(c: &Config) -> Self {
        let r = &c.robot;
        let foot = r.foot_shape();
        Model {
            foot,
            z0: r.com_height_m,
            g: r.gravity_mps2,
            omega0: (r.gravity_mps2 / r.com_height_m).sqrt(),
            v_max: r.swing_speed_mps,
            inv_v_max: 1.0 / r.swing_speed_mps,
            dt_min: r.min_step_duration_s,
            r_cp_max: c.analysis.icp_max_m,
            r_f_min: r.step_length_min_m,
            r_f_max: r.step_length_max_m,
            theta_f_min: r.theta_f_min_deg.to_radians(),
            theta_f_max: r.theta_f_max_deg.to_radians(),
            zero_step: c.analysis.zero_step,
            cop: cop_choices(&foot, c.analysis.cop.rings, c.analysis.cop.directions),
            cop_rings: c.analysis.cop.rings,
            cop_directions: c.analysis.cop.directions,
            t_ds: r.double_support_s,
            ds_growth: exp((r.gravity_mps2 / r.com_height_m).sqrt() * r.double_support_s),
            cop_turns: cop_turns(c.analysis.cop.rings, c.analysis.cop.directions),
        }
    }

    /// The CoP choices of the extended model (E1), in input order: the
    /// paper's first. One element for the paper's model.
    pub fn cop_choices(&self) -> &[CopChoice] {
        &self.cop
    }
    /// `(R, K)`: CoP rings and directions.
    pub fn cop_grid(&self) -> (u32, u32) {
        (self.cop_rings, self.cop_directions)
    }
    /// T_ds: double-support time after each touchdown (E2), s.
    pub fn double_support_s(&self) -> f64 {
        self.t_ds
    }
    /// exp(omega0 T_ds): ICP growth over the double support.
    pub fn double_support_growth(&self) -> f64 {
        self.ds_growth
    }

    /// The ICP at touchdown (old support frame) after `growth = exp(omega0
    /// tau)` with CoP choice `cop` held, as `(a, b)` in the frame of the start
    /// ICP's direction (the point `a (cos, sin) + b (-sin, cos)`):
    ///
    /// - the paper's choice (`cop = 0`, or out of range): eq. 10, `a = r_hat
    ///   = (r_cp - w) e + w`, or `r_cp` when `r_cp <= w` (the CoP on the
    ///   ICP), and `b = 0`;
    /// - choice c = `along (cos, sin) + across (-sin, cos)` (E1):
    ///   `xi_td = e xi_0 - (e - 1) c`, i.e. `a = (r_cp - along) e + along`,
    ///   `b = across - across e`.
    #[inline]
    pub fn touchdown_ab(&self, r_cp: f64, growth: f64, cop: usize) -> (f64, f64) {
        match self.cop.get(cop) {
            Some(c) if cop > 0 => cop_touchdown_ab(r_cp, *c, growth),
            _ => (self.icp_radius_at_touchdown(r_cp, growth), 0.0),
        }
    }

    /// The reset (eqs. 14-15) of the touchdown ICP `(a, b)` (see
    /// [`Model::touchdown_ab`]) for a start ICP direction `(cos_theta,
    /// sin_theta)` and landing `u_xy`: `(a c - b s - u_x, u_y - (a s + b c))`,
    /// bit for bit [`Model::reset_icp`] when `b = 0`. The one formula the
    /// block kernels and the scalar step map share.
    #[inline(always)]
    pub fn reset_icp_ab(
        a: f64,
        b: f64,
        cos_theta: f64,
        sin_theta: f64,
        u_xy: [f64; 2],
    ) -> [f64; 2] {
        let tx = a * cos_theta - b * sin_theta;
        let ty = a * sin_theta + b * cos_theta;
        [tx - u_xy[0], u_xy[1] - ty]
    }

    /// The CoP of choice `cop` held during a step that starts with the ICP
    /// at distance `r_cp` in direction `(cos_theta, sin_theta)`, support
    /// frame, m. The paper's choice is the point of the disk nearest the
    /// ICP (the ICP itself when `r_cp <= w`). A sole's: [`Model::sole_cop_xy`]
    /// of the ICP `(r_cp cos, r_cp sin)`.
    pub fn cop_point(&self, r_cp: f64, cos_theta: f64, sin_theta: f64, cop: usize) -> [f64; 2] {
        if self.has_sole() {
            return self.sole_cop_xy(
                [r_cp * cos_theta, r_cp * sin_theta],
                cos_theta,
                sin_theta,
                cop,
            );
        }
        match self.cop.get(cop) {
            Some(c) if cop > 0 => [
                c.along_m * cos_theta - c.across_m * sin_theta,
                c.along_m * sin_theta + c.across_m * cos_theta,
            ],
            _ => self.foot.nearest_cop_along(r_cp, cos_theta, sin_theta),
        }
    }

    /// The double-support phase of E2 in the old support frame, for a
    /// touchdown ICP outside the capsule (the hull of the old foot's disk at
    /// the origin and the new one at `u_xy`): the CoP is held at q, the
    /// capsule point nearest the touchdown ICP `t`, for T_ds, so the lift-off
    /// ICP is `q + (t - q) exp(omega0 T_ds)`. With p the segment point
    /// nearest `t` and `d = t - p`, `q = p + w d / |d|`, so the lift-off ICP
    /// is `p + d (w + (|d| - w) e_ds) / |d|` (eq. 10 about the segment).
    /// Returns `(q, lift-off ICP)`.
    ///
    /// A sole (feet.md F3): q is the point of the hull of both soles
    /// nearest the touchdown ICP ([`FootShape::hull_nearest`]), and the
    /// lift-off ICP `q + (t - q) e_ds` per axis (the ICP itself, exactly,
    /// when it lies in the closed hull).
    #[inline]
    pub fn double_support(&self, td: TouchdownIcp, u_xy: [f64; 2]) -> ([f64; 2], [f64; 2]) {
        let t = td.xy();
        if self.has_sole() {
            let q = self.foot.hull_nearest(t, u_xy);
            return (q, Self::held_cop_icp(q, t, self.ds_growth));
        }
        let [ux, uy] = u_xy;
        let uu = ux * ux + uy * uy;
        let along = t[0] * ux + t[1] * uy;
        let p = if along <= 0.0 || uu == 0.0 {
            [0.0, 0.0]
        } else if along >= uu {
            u_xy
        } else {
            let k = along / uu;
            [k * ux, k * uy]
        };
        let d = [t[0] - p[0], t[1] - p[1]];
        let dist = radius(d);
        // the capsule is the hull of two disks (a sole's hull is not)
        let w = self.foot.radial_radius_m();
        if dist > 0.0 {
            let q = [p[0] + w * d[0] / dist, p[1] + w * d[1] / dist];
            let k = (w + (dist - w) * self.ds_growth) / dist;
            (q, [p[0] + d[0] * k, p[1] + d[1] * k])
        } else {
            (p, t)
        }
    }

    /// The touchdown ICP of a sole (feet.md F2), old support frame,
    /// Cartesian, m: with `c` the sole point nearest the start ICP
    /// `icp_xy` ([`FootShape::nearest_cop`]) and `growth = exp(omega0
    /// tau)`, `c + (icp - c) growth`, evaluated in this order per axis
    /// (an ICP in the closed sole has `c = icp` and stays put exactly).
    /// For a disk it is the same point as eq. 10 up to rounding; the disk's
    /// paths keep eq. 10.
    #[inline(always)]
    pub fn sole_touchdown_xy(&self, icp_xy: [f64; 2], growth: f64) -> [f64; 2] {
        Self::held_cop_icp(self.foot.nearest_cop(icp_xy), icp_xy, growth)
    }

    /// The ICP after holding the CoP `cop` (any frame, m) for a phase of
    /// ICP growth `growth` from `icp`: `cop + (icp - cop) growth`, per
    /// axis in this order of operations (eq. 4; `icp` itself when it is
    /// the CoP). The one form of a sole's touchdown (every CoP choice, the
    /// solver's rows and the controller's blocks) and of its lift-off
    /// after double support.
    #[inline(always)]
    pub fn held_cop_icp(cop: [f64; 2], icp: [f64; 2], growth: f64) -> [f64; 2] {
        [
            cop[0] + (icp[0] - cop[0]) * growth,
            cop[1] + (icp[1] - cop[1]) * growth,
        ]
    }

    /// The CoP of choice `cop` on a sole (feet.md F2), support frame, m,
    /// for the start ICP `icp_xy` in direction `(cos_theta, sin_theta)`:
    /// the paper's choice (`cop = 0`, or out of range) is the sole point
    /// nearest the ICP ([`FootShape::nearest_cop`]); choice (i, j) is `(i
    /// / R) b(theta_cp + 2 pi j / K)`, b the point where the ray from the
    /// sole's centre leaves it ([`FootShape::boundary_point_toward`] of the
    /// direction turned by `phi_j`: `(c cos phi_j - s sin phi_j, s cos
    /// phi_j + c sin phi_j)`, for `j = 0` the ICP's own). Unlike the disk's,
    /// the choices turn with theta_cp and change their distance with it.
    /// For a disk this is the disk's choice point too (up to rounding; the
    /// disk's paths keep [`Model::cop_point`]'s own form).
    #[inline]
    pub fn sole_cop_xy(
        &self,
        icp_xy: [f64; 2],
        cos_theta: f64,
        sin_theta: f64,
        cop: usize,
    ) -> [f64; 2] {
        match self.cop_turns.get(cop).filter(|_| cop > 0) {
            Some(&[fraction, cp, sp]) => {
                let dir = [
                    cos_theta * cp - sin_theta * sp,
                    sin_theta * cp + cos_theta * sp,
                ];
                let b = self.foot.boundary_point_toward(dir);
                [fraction * b[0], fraction * b[1]]
            }
            None => self.foot.nearest_cop(icp_xy),
        }
    }

    /// Whether the paths of this model take a sole's 2-D touchdown
    /// ([`Model::sole_touchdown_xy`]) rather than eq. 10's radial form.
    #[inline]
    pub fn has_sole(&self) -> bool {
        matches!(self.foot, FootShape::Sole { .. })
    }

    /// S: the support foot's shape, through which every use of the
    /// support region goes (P0, the paper's CoP, the quick radii).
    pub fn foot(&self) -> &FootShape {
        &self.foot
    }
    /// w: the disk foot's radius (the configuration's
    /// `robot.foot_radius_m`; a sole's inner radius w_in), m. The support region's math goes through
    /// [`Model::foot`].
    pub fn foot_radius_m(&self) -> f64 {
        self.foot.radial_radius_m()
    }
    /// z0: CoM height, m.
    pub fn com_height_m(&self) -> f64 {
        self.z0
    }
    /// g, m/s^2.
    pub fn gravity_mps2(&self) -> f64 {
        self.g
    }
    /// omega0 = sqrt(g / z0), 1/s.
    pub fn omega0(&self) -> f64 {
        self.omega0
    }
    /// v_max, m/s.
    pub fn swing_speed_mps(&self) -> f64 {
        self.v_max
    }
    /// 1 / v_max, s/m, as used by [`Model::step_duration_xy`].
    pub fn inv_swing_speed_spm(&self) -> f64 {
        self.inv_v_max
    }
    /// dt_min, s.
    pub fn min_step_duration_s(&self) -> f64 {
        self.dt_min
    }
    /// r_cp,max, m.
    pub fn icp_max_m(&self) -> f64 {
        self.r_cp_max
    }
    /// `(r_f,min, r_f,max)`, m.
    pub fn step_length_range_m(&self) -> (f64, f64) {
        (self.r_f_min, self.r_f_max)
    }
    /// `(theta_f,min, theta_f,max)`, rad.
    pub fn step_angle_range_rad(&self) -> (f64, f64) {
        (self.theta_f_min, self.theta_f_max)
    }
    /// The zero-step set in use.
    pub fn zero_step(&self) -> ZeroStep {
        self.zero_step
    }

    /// True when a landing position (support frame) lies in the admissible
    /// fan of eq. 19: `r_f,min <= r <= r_f,max`, `theta_f,min <= theta <= theta_f,max`.
    pub fn is_admissible(&self, u: Polar) -> bool {
        u.r >= self.r_f_min
            && u.r <= self.r_f_max
            && u.theta >= self.theta_f_min
            && u.theta <= self.theta_f_max
    }

    /// The instantaneous capture point (eq. 2), `com + vel / omega0`, m: the
    /// one place it is formed. `com` may be given relative to any point
    /// (the result is then relative to the same point); pass it relative to
    /// the support foot to keep the ICP's offset from the foot exact to
    /// rounding far from the origin.
    #[inline]
    pub fn icp_xy(&self, com: [f64; 2], vel: [f64; 2]) -> [f64; 2] {
        [com[0] + vel[0] / self.omega0, com[1] + vel[1] / self.omega0]
    }

    /// The point of the admissible landing fan (eq. 19: `r_f,min <= r <=
    /// r_f,max`, `theta_f,min <= theta <= theta_f,max`) nearest to the
    /// support-frame point `p = (x, y)`; the one home of "nearest admissible
    /// landing", angles in `[0, 2 pi)` as [`wrap_angle`] gives them.
    ///
    /// Inside the fan's angular range the nearest point lies on the same ray
    /// (the radius clamped to the fan); outside it, on one of the two radial
    /// edges (the projection onto the edge's ray, clamped). Ties go to the
    /// `theta_f,min` edge. The result satisfies [`Model::is_admissible`].
    pub fn nearest_admissible(&self, p: [f64; 2]) -> Polar {
        let (r0, r1) = self.step_length_range_m();
        let (t0, t1) = self.step_angle_range_rad();
        let r = p[0].hypot(p[1]);
        let theta = wrap_angle(p[1].atan2(p[0]));
        if r > 0.0 && theta >= t0 && theta <= t1 {
            return Polar::new(r.clamp(r0, r1), theta);
        }
        let on_edge = |t: f64| {
            let s = (p[0] * t.cos() + p[1] * t.sin()).clamp(r0, r1);
            let q = Polar::new(s, t);
            let [qx, qy] = q.to_xy();
            ((qx - p[0]).hypot(qy - p[1]), q)
        };
        let (d0, q0) = on_edge(t0);
        let (d1, q1) = on_edge(t1);
        if d1 < d0 { q1 } else { q0 }
    }

    /// Step duration tau = dist(d_sw, u) / v_max + dt_min (eqs. 7, 8), s.
    ///
    /// The distance of eq. 8 is evaluated in Cartesian form, `|p_sw - p_u|`
    /// with `p = (r cos theta, r sin theta)`: equal in exact arithmetic,
    /// better conditioned for nearby points, and cheap when the Cartesian
    /// points are at hand (see [`Model::step_duration_xy`]).
    #[inline]
    pub fn step_duration_s(&self, swing: Polar, u: Polar) -> f64 {
        self.step_duration_xy(swing.to_xy(), u.to_xy())
    }

    /// [`Model::step_duration_s`] from Cartesian support-frame points. The
    /// division by v_max is a product with its reciprocal (this one way
    /// everywhere, so that all paths agree to the bit).
    #[inline]
    pub fn step_duration_xy(&self, swing_xy: [f64; 2], u_xy: [f64; 2]) -> f64 {
        radius([swing_xy[0] - u_xy[0], swing_xy[1] - u_xy[1]]) * self.inv_v_max + self.dt_min
    }

    /// ICP growth factor over a single-support phase of `tau` seconds,
    /// `exp(omega0 tau)` (eq. 4).
    #[inline]
    pub fn growth(&self, duration_s: f64) -> f64 {
        exp(self.omega0 * duration_s)
    }

    /// ICP distance at touchdown (eq. 10 with the CoP at the point of the
    /// support disk nearest the ICP): `(r_cp - w) e^{omega0 tau} + w` when
    /// `r_cp > w`; otherwise the CoP sits on the ICP and it stays put.
    #[inline]
    pub fn icp_radius_at_touchdown(&self, r_cp: f64, growth: f64) -> f64 {
        // the radial form: the disk's nearest CoP lies on the ICP's ray
        let w = self.foot.radial_radius_m();
        if r_cp > w {
            (r_cp - w) * growth + w
        } else {
            r_cp
        }
    }

    /// Translate-and-mirror reset (eqs. 14-15) in Cartesian form: given the
    /// ICP at touchdown `r_hat` along `(cos theta_cp, sin theta_cp)` and the
    /// landing point `u_xy = (r_u cos theta_u, r_u sin theta_u)`, returns
    /// `(alpha, beta)`, the ICP in the new mirrored support frame.
    #[inline]
    pub fn reset_icp(r_hat: f64, cos_theta: f64, sin_theta: f64, u_xy: [f64; 2]) -> [f64; 2] {
        let alpha = r_hat * cos_theta - u_xy[0];
        let beta = u_xy[1] - r_hat * sin_theta;
        [alpha, beta]
    }

    /// Zero-step test P0 (model.md section 4) on the exact image.
    ///
    /// `icp_next` is `(alpha, beta)` in the new support frame, `touchdown`
    /// the same ICP in the old support frame (before the translate and
    /// mirror), `u_xy` the landing point in the old frame.
    ///
    /// * Disk: `|icp_next| < w`.
    /// * Capsule: the disk, or the ICP within `w` of the segment from the
    ///   old support foot (the old frame's origin) to `u`, evaluated in the
    ///   old frame: with `p = r_hat (cos, sin)`, `t = p.u / |u|^2`; for
    ///   `t <= 0` the nearest point is the old foot's centre and the distance
    ///   is `r_hat` itself (exact: an ICP on the old foot's boundary,
    ///   `r_cp = w`, is outside the open set); for `0 < t < 1` it is the
    ///   perpendicular distance `|p x u| / |u|`; for `t >= 1` the new foot's
    ///   centre, which is the disk test. The disk is a subset, bit for bit.
    #[inline]
    pub fn in_zero_step(
        &self,
        icp_next: [f64; 2],
        touchdown: TouchdownIcp,
        u_xy: [f64; 2],
    ) -> bool {
        self.in_zero_step_with(icp_next, || touchdown, u_xy)
    }

    /// [`Model::in_zero_step`] with the touchdown ICP formed only where the
    /// capsule test needs it.
    #[inline]
    pub fn in_zero_step_with(
        &self,
        icp_next: [f64; 2],
        touchdown: impl FnOnce() -> TouchdownIcp,
        u_xy: [f64; 2],
    ) -> bool {
        let in_new_foot = self.foot.contains(icp_next);
        if let (FootShape::Sole { .. }, ZeroStep::Capsule) = (self.foot, self.zero_step) {
            // feet.md F3: the hull of both soles, its half at the new sole
            // in the new frame (where the old sole sits at (-ux, uy)) and
            // its half at the old sole in the old frame, each exact at its
            // own sole
            return in_new_foot
                || self
                    .foot
                    .hull_part_contains(icp_next, [-u_xy[0], u_xy[1]], 0.5)
                || self.foot.hull_part_contains(touchdown().xy(), u_xy, 0.5);
        }
        match self.zero_step {
            ZeroStep::Disk => in_new_foot,
            ZeroStep::Capsule => in_new_foot || self.in_capsule_old_frame(touchdown(), u_xy),
        }
    }

    /// The capsule part of [`Model::in_zero_step`] in the old support frame.
    #[inline]
    fn in_capsule_old_frame(&self, td: TouchdownIcp, u_xy: [f64; 2]) -> bool {
        // the capsule of two disks (a sole's hull: Model::in_zero_step_with)
        let [ux, uy] = u_xy;
        let uu = ux * ux + uy * uy;
        let along = td.r_m * (td.cos_theta * ux + td.sin_theta * uy);
        // the capsule of two disks
        let w = self.foot.radial_radius_m();
        if along <= 0.0 {
            td.r_m < w
        } else if along >= uu {
            // nearest point: the new foot's centre, the disk test
            false
        } else {
            let cross = td.r_m * (td.cos_theta * uy - td.sin_theta * ux);
            cross * cross < w * w * uu
        }
    }

    /// The exact step map f(x, u) (eqs. 7-17), model.md section 3, with the
    /// paper's CoP (choice 0).
    pub fn step(&self, x: &State, u: Polar) -> Step {
        self.step_with(x, u, 0)
    }

    /// The step map with CoP choice `cop` (E1, index into
    /// [`Model::cop_choices`]; out of range means the paper's) and, when
    /// T_ds > 0, the double support after touchdown (E2).
    pub fn step_with(&self, x: &State, u: Polar, cop: usize) -> Step {
        if self.has_sole() {
            return self.step_sole(x, u, cop);
        }
        let duration_s = self.step_duration_s(x.swing, u);
        let (c, s) = (x.icp.theta.cos(), x.icp.theta.sin());
        let (a, b) = self.touchdown_ab(x.icp.r, self.growth(duration_s), cop);
        let touchdown = TouchdownIcp::from_rotated(a, b, c, s);
        let u_xy = u.to_xy();
        let icp_touchdown_next_xy = Self::reset_icp_ab(a, b, c, s, u_xy);
        let (double_support_cop_xy, icp_next_xy) =
            self.after_touchdown(icp_touchdown_next_xy, touchdown, u_xy);
        let next = State {
            icp: Polar::new(
                radius(icp_next_xy),
                wrap_angle(icp_next_xy[1].atan2(icp_next_xy[0])),
            ),
            swing: Polar::new(u.r, PI - u.theta),
        };
        let icp_at_touchdown = if cop == 0 || cop >= self.cop.len() {
            Polar::new(touchdown.r_m, x.icp.theta)
        } else {
            touchdown.polar()
        };
        Step {
            duration_s,
            cop_xy: self.cop_point(x.icp.r, c, s, cop),
            icp_at_touchdown,
            icp_touchdown_next_xy,
            double_support_cop_xy,
            icp_next_xy,
            next,
            touchdown,
        }
    }

    /// E2 after a touchdown: the double support follows a touchdown outside
    /// P0 only. Returns the double-support CoP (`None` without one) and the
    /// ICP at lift-off in the next support frame: the touchdown ICP
    /// `icp_touchdown_next_xy` itself without double support, else the
    /// lift-off of [`Model::double_support`] reset to the landing `u_xy`.
    #[inline]
    fn after_touchdown(
        &self,
        icp_touchdown_next_xy: [f64; 2],
        touchdown: TouchdownIcp,
        u_xy: [f64; 2],
    ) -> (Option<[f64; 2]>, [f64; 2]) {
        if self.t_ds > 0.0 && !self.in_zero_step(icp_touchdown_next_xy, touchdown, u_xy) {
            let (q, lo) = self.double_support(touchdown, u_xy);
            (Some(q), [lo[0] - u_xy[0], u_xy[1] - lo[1]])
        } else {
            (None, icp_touchdown_next_xy)
        }
    }

    /// [`Model::step_with`] for a sole (feet.md F2-F3): the CoP of choice
    /// `cop` ([`Model::sole_cop_xy`]; the paper's is the sole point nearest
    /// the ICP), the 2-D touchdown `c + (icp - c) e` ([`Model::held_cop_icp`]),
    /// with double support (T_ds > 0) after a touchdown outside P0 the CoP
    /// held at the hull point nearest the touchdown ICP
    /// ([`Model::double_support`]), and the reset of model.md section 3.3.
    fn step_sole(&self, x: &State, u: Polar, cop: usize) -> Step {
        let duration_s = self.step_duration_s(x.swing, u);
        let (c, s) = (x.icp.theta.cos(), x.icp.theta.sin());
        let icp_xy = [x.icp.r * c, x.icp.r * s];
        let cop_xy = self.sole_cop_xy(icp_xy, c, s, cop);
        let td = Self::held_cop_icp(cop_xy, icp_xy, self.growth(duration_s));
        let u_xy = u.to_xy();
        let icp_touchdown_next_xy = [td[0] - u_xy[0], u_xy[1] - td[1]];
        let touchdown = TouchdownIcp::from_xy(td);
        let (double_support_cop_xy, icp_next_xy) =
            self.after_touchdown(icp_touchdown_next_xy, touchdown, u_xy);
        Step {
            duration_s,
            cop_xy,
            icp_at_touchdown: touchdown.polar(),
            icp_touchdown_next_xy,
            double_support_cop_xy,
            icp_next_xy,
            next: State {
                icp: Polar::new(
                    radius(icp_next_xy),
                    wrap_angle(icp_next_xy[1].atan2(icp_next_xy[0])),
                ),
                swing: Polar::new(u.r, PI - u.theta),
            },
            touchdown,
        }
    }

    /// True when the step with landing `u` (paper's CoP) ends in P0.
    pub fn captures(&self, x: &State, u: Polar) -> bool {
        self.captures_with(x, u, 0)
    }

    /// True when the step with landing `u` and CoP choice `cop` ends in P0
    /// (tested at touchdown).
    pub fn captures_with(&self, x: &State, u: Polar, cop: usize) -> bool {
        let s = self.step_with(x, u, cop);
        self.in_zero_step(s.icp_touchdown_next_xy, s.touchdown(), u.to_xy())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
    use std::f64::consts::TAU;

    fn model() -> Model {
        crate::Problem::new(&Config::nao_paper())
            .unwrap()
            .model()
            .clone()
    }

    fn close(a: f64, b: f64, tol: f64) {
        assert!((a - b).abs() <= tol, "{a} vs {b}");
    }

    #[test]
    fn polar_distance_eq8_by_hand() {
        // (0.1, 0) and (0.1, pi/2): sqrt(0.01 + 0.01) = 0.141421356...
        close(
            polar_distance(Polar::new(0.1, 0.0), Polar::new(0.1, PI / 2.0)),
            0.02f64.sqrt(),
            1e-15,
        );
        // coincident points: exactly zero, not NaN
        let p = Polar::new(0.13, 1.234);
        assert_eq!(polar_distance(p, p), 0.0);
        // opposite points: r1 + r2
        close(
            polar_distance(Polar::new(0.1, 0.3), Polar::new(0.05, 0.3 + PI)),
            0.15,
            1e-15,
        );
    }

    #[test]
    fn step_duration_eq7_by_hand() {
        let m = model();
        // swing (0.1, 90 deg) to (0.2, 90 deg): dist 0.1 m at 1 m/s + 0.1 s = 0.2 s
        close(
            m.step_duration_s(Polar::new(0.1, PI / 2.0), Polar::new(0.2, PI / 2.0)),
            0.2,
            1e-15,
        );
        // zero stride: dt_min
        let p = Polar::new(0.15, 1.0);
        assert_eq!(m.step_duration_s(p, p), 0.1);
    }

    #[test]
    fn icp_at_touchdown_eq10_by_hand() {
        let m = model();
        let omega0 = (9.81f64 / 0.3).sqrt(); // 5.71839...
        let tau = 0.2;
        // r_cp = 0.05: (0.05 - 0.04) e^{omega0 * 0.2} + 0.04 = 0.01 * 3.13829... + 0.04
        let expected = 0.01 * (omega0 * tau).exp() + 0.04;
        close(expected, 0.071_382_9, 1e-6);
        close(
            m.icp_radius_at_touchdown(0.05, m.growth(tau)),
            expected,
            1e-16,
        );
        // ICP inside the foot (r_cp <= w) stays put: CoP on the ICP
        assert_eq!(m.icp_radius_at_touchdown(0.03, m.growth(tau)), 0.03);
        assert_eq!(m.icp_radius_at_touchdown(0.04, m.growth(tau)), 0.04);
    }

    #[test]
    fn reset_translate_and_mirror_eqs14_17_by_hand() {
        let m = model();
        // ICP at touchdown (0.2, 0) in the old frame, landing u = (0.1, pi/2),
        // i.e. (0, 0.1). Relative: (0.2, -0.1); mirrored y: (0.2, 0.1).
        // zero-length step from the same swing position: tau = dt_min.
        let u = Polar::new(0.1, PI / 2.0);
        let g = m.growth(0.1);
        // choose r_cp so that r_hat = 0.2 exactly in real arithmetic
        let r_cp = (0.2 - 0.04) / g + 0.04;
        let x = State::new(r_cp, 0.0, 0.1, PI / 2.0);
        let s = m.step(&x, u);
        close(s.duration_s, 0.1, 1e-15);
        close(s.icp_at_touchdown.r, 0.2, 1e-15);
        close(s.icp_next_xy[0], 0.2, 1e-15);
        close(s.icp_next_xy[1], 0.1, 1e-15);
        close(s.next.icp.r, 0.05f64.sqrt(), 1e-15); // hypot(0.2, 0.1)
        close(s.next.icp.theta, (0.1f64).atan2(0.2), 1e-15);
        // swing after reset: (r_u, pi - theta_u) (eqs. 16-17)
        assert_eq!(s.next.swing.r, 0.1);
        close(s.next.swing.theta, PI / 2.0, 1e-15);
        // beta < 0 maps theta to [pi, 2 pi) as eq. 15's second branch
        let x2 = State::new(r_cp, PI / 2.0, 0.1, 0.0);
        let u2 = Polar::new(0.1, 0.0); // landing (0.1, 0); ICP (0, 0.2) -> rel (-0.1, 0.2) -> mirrored (-0.1, -0.2)
        let s2 = m.step(&x2, u2);
        close(s2.icp_next_xy[0], -0.1, 1e-12);
        close(s2.icp_next_xy[1], -0.2, 1e-12);
        close(s2.next.icp.theta, TAU + (-0.2f64).atan2(-0.1), 1e-12);
        assert!(s2.next.icp.theta > PI && s2.next.icp.theta < TAU);
        close(s2.next.swing.theta, PI, 1e-15);
    }

    #[test]
    fn icp_inside_foot_does_not_move() {
        let m = model();
        // r_cp = 0.03 <= w: r_hat = r_cp for any tau
        let x = State::new(0.03, 0.0, 0.2, 2.0);
        let s = m.step(&x, Polar::new(0.09, PI / 2.0));
        assert_eq!(s.icp_at_touchdown.r, 0.03);
        close(s.icp_next_xy[0], 0.03 - 0.09 * (PI / 2.0).cos(), 1e-15);
        close(s.icp_next_xy[1], 0.09, 1e-15);
    }

    fn e2_model(t_ds: f64) -> Model {
        let mut c = Config::nao_paper();
        c.analysis.zero_step = ZeroStep::Capsule;
        c.robot.double_support_s = t_ds;
        crate::Problem::new(&c).unwrap().model().clone()
    }

    /// E2 by hand: old foot at the origin, new foot at u = (0, 0.1), the
    /// touchdown ICP t = (0.06, 0.05) beside the segment: p = (0, 0.05),
    /// q = p + w (1, 0) = (0.04, 0.05), lift-off q + (t - q) e^{omega0 T_ds}.
    #[test]
    fn double_support_by_hand() {
        let m = e2_model(0.05);
        assert_eq!(m.double_support_s(), 0.05);
        assert_eq!(model().double_support_s(), 0.0);
        let e = (5.718_391_382_198_319f64 * 0.05).exp(); // 1.331013...
        close(m.double_support_growth(), e, 1e-15);
        let td = TouchdownIcp::from_polar(Polar::from_xy(0.06, 0.05));
        let (q, lo) = m.double_support(td, [0.0, 0.1]);
        close(q[0], 0.04, 1e-15);
        close(q[1], 0.05, 1e-15);
        close(lo[0], 0.04 + 0.02 * e, 1e-15);
        close(lo[1], 0.05, 1e-15);
        close(lo[0], 0.066_620_3, 1e-6);
        // beyond the old foot (t . u <= 0): radial from its centre
        let td = TouchdownIcp::from_polar(Polar::new(0.05, -PI / 2.0));
        let (q, lo) = m.double_support(td, [0.0, 0.1]);
        close(q[1], -0.04, 1e-15);
        close(lo[1], -(0.04 + 0.01 * e), 1e-15);
        // beyond the new foot: radial from the new foot's centre
        let td = TouchdownIcp::from_polar(Polar::from_xy(0.0, 0.2));
        let (q, lo) = m.double_support(td, [0.0, 0.1]);
        close(q[1], 0.14, 1e-15);
        close(lo[1], 0.14 + 0.06 * e, 1e-15);
    }

    /// A step of the E2 model: P0 is tested at touchdown; outside it the
    /// state is formed from the lift-off ICP; inside it there is no double
    /// support phase (the robot is captured), even when T_ds is long.
    #[test]
    fn e2_step_tests_p0_at_touchdown_and_resets_the_lift_off_icp() {
        let m = e2_model(0.3);
        // ICP between the feet: captured at touchdown
        let u = Polar::new(0.1, PI / 2.0);
        let x = State::new(0.041, PI / 2.0 - 0.2, 0.1, PI / 2.0);
        let s = m.step_with(&x, u, 0);
        assert!(m.captures_with(&x, u, 0));
        assert_eq!(s.double_support_cop_xy, None);
        assert_eq!(s.icp_next_xy, s.icp_touchdown_next_xy);
        // ICP running sideways: outside the capsule, double support follows
        let x = State::new(0.06, 0.0, 0.1, PI / 2.0);
        let s = m.step_with(&x, u, 0);
        assert!(!m.captures_with(&x, u, 0));
        let q = s.double_support_cop_xy.unwrap();
        let (_, lo) = m.double_support(s.touchdown(), u.to_xy());
        let u_xy = u.to_xy();
        assert_eq!(s.icp_next_xy, [lo[0] - u_xy[0], u_xy[1] - lo[1]]);
        assert!(radius(s.icp_next_xy) > radius(s.icp_touchdown_next_xy));
        assert!((radius([q[0], q[1] - 0.05]) - 0.04).abs() < 0.04);
        // a landing off the y axis: the lift-off ICP is reset to the new
        // frame as (x - u_x, u_y - y)
        let u2 = Polar::new(0.12, 1.2);
        let s = m.step_with(&x, u2, 0);
        let (_, lo) = m.double_support(s.touchdown(), u2.to_xy());
        let [ux, uy] = u2.to_xy();
        assert!(s.double_support_cop_xy.is_some());
        assert_eq!(s.icp_next_xy, [lo[0] - ux, uy - lo[1]]);
        close(s.icp_next_xy[0], lo[0] - 0.12 * 1.2f64.cos(), 1e-15);
        // without double support the two coincide and there is no phase
        let paper = model();
        let s = paper.step_with(&x, u, 0);
        assert_eq!(s.icp_next_xy, s.icp_touchdown_next_xy);
        assert_eq!(s.double_support_cop_xy, None);
    }

    /// `a (c, s) + b (-s, c)` by hand; the paper's `(a, 0)` with `a >= 0` is
    /// stored exactly (bit for bit the direction given), a negative `a`
    /// turns the direction around.
    #[test]
    fn touchdown_from_rotated_by_hand() {
        // a = 0.03, b = 0.04 along +y: 0.03 (0, 1) + 0.04 (-1, 0) = (-0.04, 0.03)
        let t = TouchdownIcp::from_rotated(0.03, 0.04, 0.0, 1.0);
        close(t.r_m, 0.05, 1e-17);
        close(t.cos_theta, -0.8, 1e-15);
        close(t.sin_theta, 0.6, 1e-15);
        let [x, y] = t.xy();
        close(x, -0.04, 1e-17);
        close(y, 0.03, 1e-17);
        // and turned the other way along +x: 0.03 (1, 0) - 0.04 (0, 1)
        let t = TouchdownIcp::from_rotated(0.03, -0.04, 1.0, 0.0);
        close(t.cos_theta, 0.6, 1e-15);
        close(t.sin_theta, -0.8, 1e-15);
        // b = 0, a >= 0: the given direction, exactly, for every angle
        for i in 0..200 {
            let th = 0.031 * f64::from(i);
            let (c, s) = (th.cos(), th.sin());
            let a = 0.041 + 0.0007 * f64::from(i);
            let t = TouchdownIcp::from_rotated(a, 0.0, c, s);
            assert_eq!((t.r_m, t.cos_theta, t.sin_theta), (a, c, s));
        }
        // b = 0, a < 0: the opposite direction
        let t = TouchdownIcp::from_rotated(-0.03, 0.0, 0.6, 0.8);
        close(t.r_m, 0.03, 1e-17);
        close(t.cos_theta, -0.6, 1e-15);
        close(t.sin_theta, -0.8, 1e-15);
    }

    /// E1 by hand: the touchdown ICP is `e xi_0 - (e - 1) c`; the paper's
    /// choice is eq. 10 exactly, the others turn the ICP.
    #[test]
    fn cop_choice_touchdown_by_hand() {
        let mut c = Config::nao_paper();
        c.analysis.cop = crate::config::CopConfig {
            rings: 2,
            directions: 4,
        };
        let m = crate::Problem::new(&c).unwrap().model().clone();
        let ch = m.cop_choices();
        assert_eq!(ch.len(), 8);
        assert_eq!((m.cop_grid(), model().cop_grid()), ((2, 4), (1, 1)));
        // order: the paper's (2, 0), then (2, 1..3), then (1, 0..3)
        let ij: Vec<_> = ch.iter().map(|c| (c.ring, c.direction)).collect();
        assert_eq!(
            ij,
            [
                (2, 0),
                (2, 1),
                (2, 2),
                (2, 3),
                (1, 0),
                (1, 1),
                (1, 2),
                (1, 3)
            ]
        );
        assert_eq!((ch[0].along_m, ch[0].across_m), (0.04, 0.0));
        close(ch[1].along_m, 0.0, 1e-17);
        close(ch[1].across_m, 0.04, 1e-17);
        assert_eq!((ch[4].along_m, ch[4].across_m), (0.02, 0.0));
        // ICP at (0.05, 0) (theta 0), growth e = 2: CoP (0, 0.04) turns it
        // to 2 (0.05, 0) - (0, 0.04) = (0.1, -0.04)
        let ab = |r, e, q| {
            let (a, b) = m.touchdown_ab(r, e, q);
            [a, b]
        };
        let near = |v: [f64; 2], w: [f64; 2]| {
            close(v[0], w[0], 1e-16);
            close(v[1], w[1], 1e-16);
        };
        near(ab(0.05, 2.0, 1), [0.1, -0.04]);
        // the paper's: (0.05 - 0.04) 2 + 0.04 = 0.06 along theta, exactly eq. 10
        near(ab(0.05, 2.0, 0), [0.06, 0.0]);
        assert_eq!(
            ab(0.05, 2.0, 0),
            [m.icp_radius_at_touchdown(0.05, 2.0), 0.0]
        );
        // ring 1 toward the ICP: (0.05 - 0.02) 2 + 0.02 = 0.08
        near(ab(0.05, 2.0, 4), [0.08, 0.0]);
        // a CoP behind the ICP inside the foot: 2 (0.01, 0) - (-0.02, 0)
        close(m.touchdown_ab(0.01, 2.0, 6).0, 0.04, 1e-17);
        // the CoP points, turned with theta_cp = 90 deg
        let p = m.cop_point(0.05, 0.0, 1.0, 1);
        close(p[0], -0.04, 1e-17);
        close(p[1], 0.0, 1e-17);
        // ICP direction (0.6, 0.8): choice 1 (90 deg further) at 0.04 (-0.8, 0.6)
        let p = m.cop_point(0.05, 0.6, 0.8, 1);
        close(p[0], -0.032, 1e-16);
        close(p[1], 0.024, 1e-16);
        // choice 6 (ring 1, 180 deg): 0.02 (-0.6, -0.8)
        let p = m.cop_point(0.05, 0.6, 0.8, 6);
        close(p[0], -0.012, 1e-16);
        close(p[1], -0.016, 1e-16);
        // the paper's CoP is the rim point toward the ICP, or the ICP inside
        assert_eq!(m.cop_point(0.05, 1.0, 0.0, 0), [0.04, 0.0]);
        assert_eq!(m.cop_point(0.03, 1.0, 0.0, 0), [0.03, 0.0]);
        let p = m.cop_point(0.05, 0.6, 0.8, 0);
        close(p[0], 0.024, 1e-16);
        close(p[1], 0.032, 1e-16);
        // and step_with turns the touchdown ICP accordingly
        let x = State::new(0.05, 0.0, 0.1, PI / 2.0);
        let s = m.step_with(&x, Polar::new(0.1, PI / 2.0), 1);
        let e = m.growth(s.duration_s);
        close(
            s.icp_at_touchdown.r,
            (0.05 * e).hypot(0.04 * (e - 1.0)),
            1e-15,
        );
        assert_eq!(s.cop_xy[1], 0.04);
        // turned clockwise from theta_cp = 0 by atan(0.04 (e - 1) / (0.05 e))
        close(
            s.icp_at_touchdown.theta,
            TAU - (0.04 * (e - 1.0)).atan2(0.05 * e),
            1e-12,
        );
        // the paper's choice keeps theta_cp itself, bit for bit
        for i in 0..60 {
            let th = 0.1 + 0.1037 * f64::from(i);
            let x = State::new(0.05, th, 0.1, PI / 2.0);
            let s = m.step_with(&x, Polar::new(0.1, PI / 2.0), 0);
            assert_eq!(s.icp_at_touchdown.theta, th);
            // out of range means the paper's too
            assert_eq!(m.step_with(&x, Polar::new(0.1, PI / 2.0), 99), s);
        }
    }

    fn sole_model(rings: u32, directions: u32, t_ds: f64) -> Model {
        let mut c = Config::nao_paper();
        c.robot.set_sole(0.10, 0.08);
        c.analysis.cop = crate::config::CopConfig { rings, directions };
        if t_ds > 0.0 {
            c.analysis.zero_step = ZeroStep::Capsule;
            c.robot.double_support_s = t_ds;
        }
        crate::Problem::new(&c).unwrap().model().clone()
    }

    fn near2(a: [f64; 2], b: [f64; 2], tol: f64) {
        assert!(
            (a[0] - b[0]).abs() <= tol && (a[1] - b[1]).abs() <= tol,
            "{a:?} vs {b:?}"
        );
    }

    /// The sole's touchdown ICP (feet.md F2) by hand, 0.10 x 0.08 sole,
    /// growth e = 2: beside the +x side (ICP (0.08, 0.01): CoP (0.05,
    /// 0.01), touchdown (0.05 + 0.03 * 2, 0.01)); beyond the corner (ICP
    /// (0.07, -0.06): CoP (0.05, -0.04), touchdown (0.09, -0.08)); inside
    /// (the ICP stays put, exactly).
    #[test]
    fn sole_touchdown_by_hand() {
        let m = sole_model(1, 1, 0.0);
        near2(m.sole_touchdown_xy([0.08, 0.01], 2.0), [0.11, 0.01], 1e-15);
        near2(
            m.sole_touchdown_xy([0.07, -0.06], 2.0),
            [0.09, -0.08],
            1e-15,
        );
        assert_eq!(m.sole_touchdown_xy([0.01, -0.02], 2.0), [0.01, -0.02]);
        // the step map's reset to a landing off the y axis (model.md 3.3):
        // (x_td - u_x, u_y - y_td), with the touchdown (0.05 + 0.01 e, 0)
        let x = State::new(0.06, 0.0, 0.1, PI / 2.0);
        let u = Polar::new(0.14, PI / 3.0);
        let [ux, uy] = u.to_xy();
        let st = m.step_with(&x, u, 0);
        let e = m.growth(st.duration_s);
        near2(st.icp_touchdown_next_xy, [0.05 + 0.01 * e - ux, uy], 1e-15);
        near2(st.icp_next_xy, st.icp_touchdown_next_xy, 0.0);
    }

    /// E1 on the 0.10 x 0.08 sole by hand (feet.md F2), R = 2, K = 4: the
    /// paper's choice is the sole point nearest the ICP, the others `(i /
    /// R) b(theta_cp + j 90 deg)`. Along +x (ICP (0.06, 0)) the four
    /// directions meet the edges' midpoints; at theta_cp = 45 deg (ICP
    /// 0.1 (cos, sin)) the nearest point is the corner (0.05, 0.04) but the
    /// rays at 45, 135, 225, 315 deg leave through the long sides at
    /// (+-0.04, +-0.04), so ring 1 toward the ICP is (0.02, 0.02), not half
    /// the corner.
    #[test]
    fn sole_cop_choices_by_hand() {
        let m = sole_model(2, 4, 0.0);
        assert_eq!(m.cop_choices().len(), 8);
        let along_x = [
            [0.05, 0.0],
            [0.0, 0.04],
            [-0.05, 0.0],
            [0.0, -0.04],
            [0.025, 0.0],
            [0.0, 0.02],
            [-0.025, 0.0],
            [0.0, -0.02],
        ];
        for (q, want) in along_x.iter().enumerate() {
            near2(m.cop_point(0.06, 1.0, 0.0, q), *want, 1e-17);
        }
        let (c, s) = (
            std::f64::consts::FRAC_PI_4.cos(),
            std::f64::consts::FRAC_PI_4.sin(),
        );
        let diagonal = [
            [0.05, 0.04],
            [-0.04, 0.04],
            [-0.04, -0.04],
            [0.04, -0.04],
            [0.02, 0.02],
            [-0.02, 0.02],
            [-0.02, -0.02],
            [0.02, -0.02],
        ];
        for (q, want) in diagonal.iter().enumerate() {
            near2(m.cop_point(0.1, c, s, q), *want, 1e-16);
        }
        // the paper's choice with the ICP inside the sole: the ICP itself
        assert_eq!(m.cop_point(0.03, 0.6, 0.8, 0), [0.03 * 0.6, 0.03 * 0.8]);
        // the touchdown ICP c + (icp - c) e in 2-D: from (0.06, 0) with the
        // CoP at (0, 0.04), (0.06 e, 0.04 - 0.04 e)
        let x = State::new(0.06, 0.0, 0.1, PI / 2.0);
        let u = Polar::new(0.1, PI / 2.0);
        let st = m.step_with(&x, u, 1);
        let e = m.growth(st.duration_s);
        assert_eq!(st.cop_xy, m.cop_point(0.06, 1.0, 0.0, 1));
        near2(st.touchdown().xy(), [0.06 * e, 0.04 - 0.04 * e], 1e-15);
        // reset to the new sole at (0, 0.1): (x - 0, 0.1 - y)
        near2(st.icp_next_xy, [0.06 * e, 0.1 - 0.04 + 0.04 * e], 1e-15);
        // the paper's choice: the nearest point (0.05, 0), x only grows
        let st = m.step_with(&x, u, 0);
        near2(st.touchdown().xy(), [0.05 + 0.01 * e, 0.0], 1e-15);
        // the disk reads as before: R = 2, K = 4 at w = 0.04 do not turn
        // with theta_cp
        let mut d = Config::nao_paper();
        d.analysis.cop = crate::config::CopConfig {
            rings: 2,
            directions: 4,
        };
        let disk = crate::Problem::new(&d).unwrap().model().clone();
        near2(disk.cop_point(0.1, c, s, 4), [0.02 * c, 0.02 * s], 1e-17);
    }

    /// E2 with the sole by hand (feet.md F3): the CoP held at the point of
    /// the soles' hull nearest the touchdown ICP t, lift-off `q + (t - q)
    /// e_ds`. New sole at u = (0, 0.2): the hull is x in [-0.05, 0.05], y
    /// in [-0.04, 0.24]. Inside it: no motion; beside the old sole's side,
    /// in the bridge between the soles, beyond the new sole's corner; and a
    /// diagonal pair u = (0.1, 0.1), whose bridging edge y = x - 0.09 runs
    /// from (0.05, -0.04) to (0.15, 0.06).
    #[test]
    fn sole_double_support_by_hand() {
        let m = sole_model(1, 1, 0.05);
        let e = m.double_support_growth();
        close(e, (5.718_391_382_198_319f64 * 0.05).exp(), 1e-15);
        let u = [0.0, 0.2];
        let ds = |t: [f64; 2], u: [f64; 2]| {
            m.double_support(TouchdownIcp::from_polar(Polar::from_xy(t[0], t[1])), u)
        };
        // inside the hull, between the soles: q = t, no motion
        let (q, lo) = ds([0.01, 0.1], u);
        near2(q, [0.01, 0.1], 1e-15);
        assert_eq!(q, lo);
        // beside the old sole's +x side
        let (q, lo) = ds([0.08, 0.0], u);
        near2(q, [0.05, 0.0], 1e-15);
        near2(lo, [0.05 + 0.03 * e, 0.0], 1e-15);
        // beside the bridge (no sole under it)
        let (q, lo) = ds([-0.09, 0.1], u);
        near2(q, [-0.05, 0.1], 1e-15);
        near2(lo, [-0.05 - 0.04 * e, 0.1], 1e-15);
        // beyond the new sole's corner (0.05, 0.24)
        let (q, lo) = ds([0.08, 0.27], u);
        near2(q, [0.05, 0.24], 1e-15);
        near2(lo, [0.05 + 0.03 * e, 0.24 + 0.03 * e], 1e-15);
        // the diagonal pair: (0.12, -0.01) onto the bridging edge at (0.10, 0.01)
        let (q, lo) = ds([0.12, -0.01], [0.1, 0.1]);
        near2(q, [0.1, 0.01], 1e-15);
        near2(lo, [0.1 + 0.02 * e, 0.01 - 0.02 * e], 1e-15);
        // a step: the touchdown outside P0 is followed by the double
        // support, whose CoP is the hull point; the state is the lift-off's
        let x = State::new(0.06, 0.0, 0.2, PI / 2.0);
        let st = m.step_with(&x, Polar::new(0.2, PI / 2.0), 0);
        let t = st.touchdown().xy();
        let q = st.double_support_cop_xy.unwrap();
        near2(q, [0.05, t[1]], 1e-15);
        let lo = [q[0] + (t[0] - q[0]) * e, q[1] + (t[1] - q[1]) * e];
        near2(st.icp_next_xy, [lo[0], 0.2 - lo[1]], 1e-15);
        // a touchdown in the hull: captured, no double support
        let x = State::new(0.041, PI / 2.0 - 0.1, 0.2, PI / 2.0);
        let st = m.step_with(&x, Polar::new(0.2, PI / 2.0), 0);
        assert!(m.captures_with(&x, Polar::new(0.2, PI / 2.0), 0));
        assert_eq!(st.double_support_cop_xy, None);
    }

    #[test]
    fn zero_step_disk_and_capsule() {
        let mut c = Config::nao_paper();
        let disk = crate::Problem::new(&c).unwrap().model().clone();
        c.analysis.zero_step = ZeroStep::Capsule;
        let capsule = crate::Problem::new(&c).unwrap().model().clone();
        let u_xy = [0.0, 0.1]; // previous support at (0, 0.1) in the new frame
        // the same ICP in the old frame: (alpha + u_x, u_y - beta)
        let td = |icp: [f64; 2]| {
            TouchdownIcp::from_polar(Polar::from_xy(icp[0] + u_xy[0], u_xy[1] - icp[1]))
        };
        // on the new foot centre: both
        assert!(disk.in_zero_step([0.0, 0.0], td([0.0, 0.0]), u_xy));
        assert!(capsule.in_zero_step([0.0, 0.0], td([0.0, 0.0]), u_xy));
        // midway between the feet: capsule only
        assert!(!disk.in_zero_step([0.0, 0.05], td([0.0, 0.05]), u_xy));
        assert!(capsule.in_zero_step([0.0, 0.05], td([0.0, 0.05]), u_xy));
        // 0.039 to the side of the segment: capsule only; 0.041: neither
        assert!(capsule.in_zero_step([0.039, 0.07], td([0.039, 0.07]), u_xy));
        assert!(!capsule.in_zero_step([0.041, 0.07], td([0.041, 0.07]), u_xy));
        // beyond the old foot: distance to its centre counts
        assert!(capsule.in_zero_step([0.0, 0.139], td([0.0, 0.139]), u_xy));
        assert!(!capsule.in_zero_step([0.0, 0.141], td([0.0, 0.141]), u_xy));
        // boundary is open: exactly w is outside
        assert!(!disk.in_zero_step([0.04, 0.0], td([0.04, 0.0]), u_xy));
    }
}
