//! Closed-form dynamics: the LIPM of eq. 1 with a fixed CoP, the ICP of
//! eq. 4, the CoP of a disk foot and of two feet in double support, and the
//! cubic swing-foot trajectory.
//!
//! With the CoP `p` fixed, eq. 1 (`x'' = omega0^2 (x - p)`) has the solution
//! `x(t) = p + A e^{omega0 t} + B e^{-omega0 t}` with
//! `A = (x0 - p + v0 / omega0) / 2 = (icp0 - p) / 2` and
//! `B = (x0 - p - v0 / omega0) / 2`, so the ICP `x + x' / omega0 = p + 2 A e^{omega0 t}`
//! follows eq. 4 exactly. [`Lipm::advance`] evaluates this per axis.

use omnicap_core::{FootShape, Model};

/// CoM position and velocity in world xy.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Lipm {
    /// CoM position, m.
    pub com: [f64; 2],
    /// CoM velocity, m/s.
    pub vel: [f64; 2],
}

impl Lipm {
    /// The ICP `com + vel / omega0` (eq. 2) in world xy, m, formed by the
    /// model's one ICP function [`Model::icp_xy`].
    #[inline]
    pub fn icp(&self, model: &Model) -> [f64; 2] {
        model.icp_xy(self.com, self.vel)
    }

    /// The state after `dt` seconds with the CoP fixed at `cop`, in closed form.
    #[inline]
    #[allow(clippy::needless_range_loop)]
    pub fn advance(&self, cop: [f64; 2], omega0: f64, dt: f64) -> Lipm {
        let e = (omega0 * dt).exp();
        let ei = 1.0 / e;
        let mut out = Lipm::default();
        for k in 0..2 {
            let d = self.com[k] - cop[k];
            let s = self.vel[k] / omega0;
            let a = 0.5 * (d + s);
            let b = 0.5 * (d - s);
            out.com[k] = cop[k] + a * e + b * ei;
            out.vel[k] = omega0 * (a * e - b * ei);
        }
        out
    }
}

/// The ICP after `dt` seconds with the CoP fixed at `cop` (eq. 4).
#[inline]
pub fn icp_after(icp: [f64; 2], cop: [f64; 2], omega0: f64, dt: f64) -> [f64; 2] {
    omnicap_core::Model::held_cop_icp(cop, icp, (omega0 * dt).exp())
}

/// The CoP of a disk foot of radius `w` centred at `centre`: the point of the
/// disk nearest the ICP (the ICP itself when it lies inside the disk).
///
/// With this CoP the ICP moves radially away from the foot centre (eq. 4), so
/// the nearest point stays the same along the way: a CoP held fixed over a
/// control period is exactly the continuous policy.
#[inline]
pub fn cop_in_disk(icp: [f64; 2], centre: [f64; 2], w: f64) -> [f64; 2] {
    let d = [icp[0] - centre[0], icp[1] - centre[1]];
    let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
    if r <= w {
        icp
    } else {
        let s = w / r;
        [centre[0] + d[0] * s, centre[1] + d[1] * s]
    }
}

/// The CoP of a support foot of shape `foot` centred at `centre` (world
/// xy, the feet do not turn): the point of the foot nearest the ICP
/// ([`FootShape::nearest_cop`]; the ICP itself when it lies inside). For
/// the disk, bit for bit [`cop_in_disk`].
#[inline]
pub fn cop_in_foot(icp: [f64; 2], centre: [f64; 2], foot: &FootShape) -> [f64; 2] {
    let d = [icp[0] - centre[0], icp[1] - centre[1]];
    let c = foot.nearest_cop(d);
    if c == d {
        icp
    } else {
        [centre[0] + c[0], centre[1] + c[1]]
    }
}

/// The CoP in double support (model.md section 10, E2): the point of the capsule
/// (the convex hull of the two disk feet `foot` centred at `a` and `b`,
/// world xy) nearest the ICP; the ICP itself when it lies inside.
///
/// With `p` the point of the segment `ab` nearest the ICP and `d = icp - p`,
/// the CoP is `p + w d / |d|` for `|d| > w`: the foot's nearest point
/// about `p` ([`cop_in_foot`]), which is the hull's for the disk. Held fixed, it keeps the ICP on
/// the ray from `p` through it (eq. 4), whose nearest capsule point is the
/// same: as for one disk, a CoP held over a control period is exactly the
/// continuous policy. The same point as [`omnicap_core::Model::double_support`]
/// computes in the old support frame (the capsule is symmetric, so no
/// mirror is needed here).
#[inline]
pub fn cop_in_capsule(icp: [f64; 2], a: [f64; 2], b: [f64; 2], foot: &FootShape) -> [f64; 2] {
    if let FootShape::Sole { .. } = foot {
        // the hull of two soles (feet.md F3): its nearest point
        let d = [icp[0] - a[0], icp[1] - a[1]];
        let q = foot.hull_nearest(d, [b[0] - a[0], b[1] - a[1]]);
        return if q == d {
            icp
        } else {
            [a[0] + q[0], a[1] + q[1]]
        };
    }
    let u = [b[0] - a[0], b[1] - a[1]];
    let t = [icp[0] - a[0], icp[1] - a[1]];
    let uu = u[0] * u[0] + u[1] * u[1];
    let along = t[0] * u[0] + t[1] * u[1];
    let p = if along <= 0.0 || uu == 0.0 {
        a
    } else if along >= uu {
        b
    } else {
        let k = along / uu;
        [a[0] + k * u[0], a[1] + k * u[1]]
    };
    cop_in_foot(icp, p, foot)
}

/// A cubic (Hermite) swing-foot trajectory in world xy from `from` with
/// velocity `from_vel` at `t0` to `to` at rest at `t0 + duration`. A step that
/// starts at rest is the third-order polynomial `from + (to - from)(3 s^2 - 2 s^3)`,
/// `s = (t - t0) / duration`, with zero start and end velocity.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SwingCubic {
    /// Start time, s.
    pub t0: f64,
    /// Duration, s (> 0).
    pub duration: f64,
    /// Start position, m.
    pub from: [f64; 2],
    /// Start velocity, m/s.
    pub from_vel: [f64; 2],
    /// Target (landing) position, m.
    pub to: [f64; 2],
}

impl SwingCubic {
    /// End time `t0 + duration`, s.
    pub fn t_end(&self) -> f64 {
        self.t0 + self.duration
    }

    fn s(&self, t: f64) -> f64 {
        ((t - self.t0) / self.duration).clamp(0.0, 1.0)
    }

    /// Position at `t` (clamped to the segment), m.
    pub fn position(&self, t: f64) -> [f64; 2] {
        let s = self.s(t);
        let (s2, s3) = (s * s, s * s * s);
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let mut p = [0.0; 2];
        for (k, pk) in p.iter_mut().enumerate() {
            *pk = h00 * self.from[k] + h10 * self.duration * self.from_vel[k] + h01 * self.to[k];
        }
        p
    }

    /// Velocity at `t` (zero outside the segment), m/s.
    pub fn velocity(&self, t: f64) -> [f64; 2] {
        if t >= self.t_end() {
            return [0.0, 0.0];
        }
        let s = self.s(t);
        let s2 = s * s;
        let d00 = 6.0 * s2 - 6.0 * s;
        let d10 = 3.0 * s2 - 4.0 * s + 1.0;
        let d01 = -6.0 * s2 + 6.0 * s;
        let mut v = [0.0; 2];
        for (k, vk) in v.iter_mut().enumerate() {
            *vk = (d00 * self.from[k] + d01 * self.to[k]) / self.duration + d10 * self.from_vel[k];
        }
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_endpoints_and_velocities() {
        let c = SwingCubic {
            t0: 1.0,
            duration: 0.2,
            from: [0.0, 0.1],
            from_vel: [0.0, 0.0],
            to: [0.1, 0.3],
        };
        assert_eq!(c.position(1.0), [0.0, 0.1]);
        let e = c.position(1.2);
        assert!((e[0] - 0.1).abs() < 1e-15 && (e[1] - 0.3).abs() < 1e-15);
        assert_eq!(c.velocity(1.0), [0.0, 0.0]);
        assert_eq!(c.velocity(1.2), [0.0, 0.0]);
        // midpoint: half way, peak speed 1.5 * distance / duration
        let m = c.position(1.1);
        assert!((m[0] - 0.05).abs() < 1e-15);
        let v = c.velocity(1.1);
        assert!((v[0] - 1.5 * 0.1 / 0.2).abs() < 1e-12);
    }

    /// The capsule CoP is the model's double-support CoP (old support
    /// frame, mirrored for a left foot), and the ICP itself inside: for
    /// the disk's capsule and for the hull of two soles (E2 with a sole,
    /// model.md section 11.5).
    #[test]
    fn capsule_cop_is_the_models() {
        use omnicap_core::Config;
        let mut c = Config::nao_paper();
        c.analysis.zero_step = omnicap_core::ZeroStep::Capsule;
        c.robot.double_support_s = 0.05;
        capsule_cop_is_the_models_for(&c);
        c.robot.set_sole(0.10, 0.08);
        capsule_cop_is_the_models_for(&c);
    }

    fn capsule_cop_is_the_models_for(c: &omnicap_core::Config) {
        use omnicap_control::{Side, SupportFrame};
        use omnicap_core::{Polar, Problem, TouchdownIcp};
        let p = Problem::new(c).unwrap_or_else(|e| panic!("{e}"));
        let m = p.model();
        for side in [Side::Right, Side::Left] {
            let old = SupportFrame {
                origin_world: [0.3, -0.2],
                side,
            };
            let u = [-0.03, 0.12];
            let landing = old.world_from_support(u);
            for icp_old in [[0.1, 0.2], [-0.08, 0.05], [0.04, 0.3], [0.0, -0.1]] {
                let td = TouchdownIcp::from_polar(Polar::from_xy(icp_old[0], icp_old[1]));
                let (q, _) = m.double_support(td, u);
                let got = cop_in_capsule(
                    old.world_from_support(icp_old),
                    old.origin_world,
                    landing,
                    m.foot(),
                );
                let want = old.world_from_support(q);
                assert!(
                    (got[0] - want[0]).abs() < 1e-15 && (got[1] - want[1]).abs() < 1e-15,
                    "{side:?} {icp_old:?}: {got:?} {want:?}"
                );
            }
            // inside the capsule (between the feet): the ICP itself
            let mid = old.world_from_support([-0.015, 0.07]);
            assert_eq!(
                cop_in_capsule(mid, old.origin_world, landing, m.foot()),
                mid
            );
        }
    }

    #[test]
    fn cop_nearest_point() {
        assert_eq!(cop_in_disk([0.01, 0.0], [0.0, 0.0], 0.04), [0.01, 0.0]);
        let c = cop_in_disk([0.0, -0.1], [0.0, 0.0], 0.04);
        assert!((c[1] + 0.04).abs() < 1e-15 && c[0] == 0.0);
    }
}
