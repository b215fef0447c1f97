//! Conventional capturability analysis (paper Sec. VI-B, Koolen et al.; model.md section 8).
//!
//! The conventional method keeps the step duration constant, `tau_s`, and
//! (as the paper imposes for a fair comparison) keeps the CoP at the point of
//! the support disk nearest the ICP. Then:
//!
//! * the ICP at the next touchdown lies along `theta_cp` at
//!   `r_ic = (r_cp - w) e^{omega0 tau_s} + w` (eq. 10 with `tau = tau_s`);
//!   an ICP inside the support disk (`r_cp <= w`) stays where it is;
//! * the largest ICP distance from which `N` steps suffice obeys eq. 29,
//!
//!   ```text
//!   r_0 = w,   r_N = (l_max - w + r_{N-1}) e^{-omega0 tau_s} + w,
//!   ```
//!
//!   with the step length limit `l_max = r_f,max`;
//! * the N-step capture region is the set of landing points within
//!   `r_{N-1}` of the ICP at touchdown (the paper's Fig. 5): after landing
//!   there the ICP lies at most `r_{N-1}` from the new support foot, which
//!   `N - 1` further steps capture.
//!
//! Eq. 29 is the affine map `r -> e r + (l_max - w) e + w` with
//! `e = e^{-omega0 tau_s} < 1`, so `r_N` increases from `r_0 = w` to its
//! fixed point
//!
//! ```text
//! r_inf = ((l_max - w) e + w) / (1 - e),
//! ```
//!
//! and in closed form `r_N = r_inf - (r_inf - w) e^N`.
//!
//! ```
//! use omnicap_core::{Config, Problem, conventional::Conventional};
//! let problem = Problem::new(&Config::nao_paper()).unwrap();
//! let c = Conventional::new(problem.model(), 0.1).unwrap();
//! assert!((c.radius(1) - 0.1642).abs() < 1e-4);
//! ```

use crate::error::{CoreError, Result};
use crate::model::{Model, Polar, polar_distance};

/// How many radii r_1..r_K a [`Conventional::summary`] reports: K in
/// `1..=1000`.
pub const SUMMARY_STEPS: std::ops::RangeInclusive<u32> = 1..=1000;

/// The conventional (constant step time) capture regions of one model and
/// one step duration `tau_s` (model.md section 8).
#[derive(Debug, Clone, PartialEq)]
pub struct Conventional {
    model: Model,
    tau_s: f64,
    /// `e = exp(-omega0 tau_s)`, in `(0, 1)` or exactly 0 for huge `tau_s`.
    decay: f64,
    /// `exp(omega0 tau_s)`, possibly infinite for huge `tau_s`.
    growth: f64,
    /// `l_max = r_f,max`.
    l_max: f64,
    /// Fixed point of eq. 29.
    r_inf: f64,
}

/// The conventional analysis' radii and constants (eq. 29).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RadiiSummary {
    /// The configuration's name.
    pub config: Option<String>,
    /// The constant step duration tau_s (s).
    pub tau_s: f64,
    /// omega0 = sqrt(g / z0) (1/s).
    pub omega0: f64,
    /// Foot radius w (m): the foot's inner radius, r_0
    /// ([`crate::FootShape::inner_radius_m`]).
    pub foot_radius_m: f64,
    /// Largest step length l_max = r_f,max (m).
    pub l_max_m: f64,
    /// exp(-omega0 tau_s).
    pub decay: f64,
    /// r_0 = w (m).
    pub r_0: f64,
    /// r_1..r_steps (m).
    pub radii: Vec<f64>,
    /// The fixed point r_inf (m).
    pub r_inf: f64,
}

impl Conventional {
    /// The conventional analysis of `model` with constant step duration
    /// `tau_s` seconds.
    ///
    /// # Errors
    ///
    /// [`CoreError::InvalidConfig`] with field `tau_s` when `tau_s` is not
    /// finite, not positive, or so small that `exp(-omega0 tau_s)` rounds
    /// to 1 (eq. 29 would then have no finite limit); with field
    /// `robot.sole` for a sole (model.md section 11: eq. 29's nested radii
    /// are a disk's, the ICP running radially away from the rim; with a
    /// rectangle the CoP's range is the rectangle and no radius bounds the
    /// capture regions).
    pub fn new(model: &Model, tau_s: f64) -> Result<Self> {
        if model.has_sole() {
            return Err(CoreError::invalid(
                "robot.sole",
                "the conventional analysis (eq. 29's radii r_N) holds for a disk foot; with a sole \
                 its CoP range is the rectangle and no radius r_N bounds the regions: give \
                 robot.foot_radius_m (the simulator's conventional stepper takes soles)",
            ));
        }
        if !tau_s.is_finite() || tau_s <= 0.0 {
            return Err(CoreError::invalid(
                "tau_s",
                format!(
                    "must be finite and > 0, got {}",
                    crate::error::compact_f64(tau_s)
                ),
            ));
        }
        let decay = crate::numerics::exp(-model.omega0() * tau_s);
        if decay >= 1.0 {
            return Err(CoreError::invalid(
                "tau_s",
                format!(
                    "is too small for a finite capture limit, got {}",
                    crate::error::compact_f64(tau_s)
                ),
            ));
        }
        // r_0: the largest ICP distance the foot surely holds
        let w = model.foot().inner_radius_m();
        let l_max = model.step_length_range_m().1;
        let r_inf = ((l_max - w) * decay + w) / (1.0 - decay);
        Ok(Conventional {
            model: model.clone(),
            tau_s,
            decay,
            growth: model.growth(tau_s),
            l_max,
            r_inf,
        })
    }

    /// The model this analysis uses.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The constant step duration `tau_s`, s.
    pub fn tau_s(&self) -> f64 {
        self.tau_s
    }

    /// `e = exp(-omega0 tau_s)`, the ICP decay factor of eq. 29.
    pub fn decay(&self) -> f64 {
        self.decay
    }

    /// `l_max = r_f,max`, the step length of eq. 29, m.
    pub fn step_length_max_m(&self) -> f64 {
        self.l_max
    }

    /// `r_N` of eq. 29, m: the largest ICP distance from the support foot
    /// that `N` steps capture. `r_0 = w`.
    ///
    /// Evaluated in the closed form `r_inf - (r_inf - w) e^N`, which equals
    /// the recursion of eq. 29 up to rounding and is nondecreasing in `N`.
    pub fn radius(&self, n: u32) -> f64 {
        let w = self.model.foot().inner_radius_m();
        if n == 0 {
            return w;
        }
        let e_n = self.decay.powf(f64::from(n));
        self.r_inf - (self.r_inf - w) * e_n
    }

    /// `[r_0, r_1, ..., r_{n_max}]` (`n_max + 1` values; `radii(n)[k] == radius(k)`).
    pub fn radii(&self, n_max: u32) -> Vec<f64> {
        (0..=n_max).map(|n| self.radius(n)).collect()
    }

    /// The radii r_1..r_steps with the analysis' constants, as a serialisable
    /// summary (what `omnicap conventional --json` and the Python package's
    /// `conventional_radii` report). `steps` is clamped to
    /// [`SUMMARY_STEPS`] (callers that take it from a user refuse values
    /// outside it first).
    pub fn summary(&self, config_name: Option<&str>, steps: u32) -> RadiiSummary {
        let steps = steps.clamp(*SUMMARY_STEPS.start(), *SUMMARY_STEPS.end());
        RadiiSummary {
            config: config_name.map(str::to_owned),
            tau_s: self.tau_s,
            omega0: self.model.omega0(),
            foot_radius_m: self.model.foot().inner_radius_m(),
            l_max_m: self.l_max,
            decay: self.decay,
            r_0: self.radius(0),
            radii: (1..=steps).map(|n| self.radius(n)).collect(),
            r_inf: self.r_inf,
        }
    }

    /// `r_inf = lim r_N = ((l_max - w) e + w) / (1 - e)`, m: the fixed point
    /// of eq. 29. No ICP farther than this from the support foot is
    /// capturable in any number of steps.
    pub fn r_inf(&self) -> f64 {
        self.r_inf
    }

    /// ICP at the next touchdown, support frame (eq. 10 with `tau = tau_s`):
    /// `((r_cp - w) e^{omega0 tau_s} + w, theta_cp)` when `r_cp > w`,
    /// otherwise `icp` itself (the CoP sits on the ICP).
    pub fn icp_at_touchdown(&self, icp: Polar) -> Polar {
        Polar::new(
            self.model.icp_radius_at_touchdown(icp.r, self.growth),
            icp.theta,
        )
    }

    /// True when the landing point `u` lies in the `n`-step capture region
    /// of the ICP `icp` (the raw disk test, ignoring the admissible fan):
    /// `|u - icp_td| <= r_{n-1}`. Always false for `n = 0`.
    pub fn in_region(&self, icp: Polar, u: Polar, n: u32) -> bool {
        if n == 0 {
            return false;
        }
        polar_distance(u, self.icp_at_touchdown(icp)) <= self.radius(n - 1)
    }

    /// [`Conventional::in_region`] clipped to the admissible landing fan
    /// ([`Model::is_admissible`], eq. 19).
    pub fn in_region_admissible(&self, icp: Polar, u: Polar, n: u32) -> bool {
        self.model.is_admissible(u) && self.in_region(icp, u, n)
    }

    /// The level of landing point `u` for the ICP `icp`: the smallest
    /// `N >= 1` with `|u - icp_td| <= r_{N-1}`, or `None` when no `N`
    /// qualifies (`u` at or beyond `r_inf` from the ICP at touchdown, or a
    /// non-finite input). Ignores the admissible fan; see
    /// [`Conventional::region_level_admissible`].
    pub fn region_level(&self, icp: Polar, u: Polar) -> Option<u32> {
        if !(icp.r.is_finite() && icp.theta.is_finite() && u.r.is_finite() && u.theta.is_finite()) {
            return None;
        }
        let d = polar_distance(u, self.icp_at_touchdown(icp));
        self.level_of_distance(d)
    }

    /// [`Conventional::region_level`] for admissible landing points only
    /// (`None` outside the fan of eq. 19).
    pub fn region_level_admissible(&self, icp: Polar, u: Polar) -> Option<u32> {
        if self.model.is_admissible(u) {
            self.region_level(icp, u)
        } else {
            None
        }
    }

    /// Smallest `N >= 1` with `d <= r_{N-1}`.
    fn level_of_distance(&self, d: f64) -> Option<u32> {
        let w = self.model.foot().inner_radius_m();
        if d.is_nan() {
            return None;
        }
        if d <= w {
            return Some(1);
        }
        if d >= self.r_inf {
            return None;
        }
        // Estimate k with r_k >= d from the closed form, then settle it
        // against `radius` itself so that the answer agrees with `in_region`.
        let ratio = (self.r_inf - d) / (self.r_inf - w);
        let estimate = (ratio.ln() / self.decay.ln()).ceil();
        let mut k: u32 = if estimate.is_finite() && estimate >= 1.0 {
            if estimate >= f64::from(u32::MAX - 1) {
                u32::MAX - 1
            } else {
                estimate as u32
            }
        } else {
            1
        };
        while k > 1 && self.radius(k - 1) >= d {
            k -= 1;
        }
        // Bounded: radius(k) reaches r_inf > d once e^k underflows.
        let mut guard = 0u32;
        while self.radius(k) < d {
            k = k.checked_add(1)?;
            guard += 1;
            if guard > 100_000 {
                return None;
            }
        }
        k.checked_add(1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
    use std::f64::consts::PI;

    fn model() -> Model {
        crate::Problem::new(&Config::nao_paper())
            .unwrap()
            .model()
            .clone()
    }

    fn close(a: f64, b: f64, tol: f64) {
        assert!((a - b).abs() <= tol, "{a} vs {b}");
    }

    /// A sole is refused, naming robot.sole (eq. 29's radii are a disk's).
    #[test]
    fn sole_is_refused_by_name() {
        let mut c = crate::Config::nao_paper();
        c.robot.set_sole(0.10, 0.08);
        let p = crate::Problem::new(&c).unwrap();
        let e = Conventional::new(p.model(), 0.32).unwrap_err();
        let text = e.to_string();
        assert!(
            matches!(
                e,
                CoreError::InvalidConfig {
                    field: "robot.sole",
                    ..
                }
            ),
            "{text}"
        );
        assert!(text.contains("disk"), "{text}");
    }

    #[test]
    fn rejects_bad_tau() {
        let m = model();
        for tau in [0.0, -0.1, f64::NAN, f64::INFINITY, 1e-300] {
            match Conventional::new(&m, tau) {
                Err(CoreError::InvalidConfig { field, .. }) => assert_eq!(field, "tau_s"),
                other => panic!("tau {tau}: expected InvalidConfig, got {other:?}"),
            }
        }
        assert!(Conventional::new(&m, 0.1).is_ok());
    }

    #[test]
    fn spec_reference_values_at_tau_0_1() {
        // model.md section 8: r_1..r_4 = 0.1642, 0.2343, 0.2739, 0.2962 m.
        let c = Conventional::new(&model(), 0.1).unwrap();
        let r = c.radii(4);
        assert_eq!(r.len(), 5);
        assert_eq!(r[0], 0.04);
        for (got, want) in r[1..].iter().zip([0.1642, 0.2343, 0.2739, 0.2962]) {
            close(*got, want, 1e-4);
        }
    }

    #[test]
    fn summary_reports_the_radii_and_constants() {
        let c = Conventional::new(&model(), 0.1).unwrap();
        let s = c.summary(Some("nao-paper"), 4);
        assert_eq!(s.config.as_deref(), Some("nao-paper"));
        assert_eq!(s.radii, c.radii(4)[1..].to_vec());
        assert_eq!(s.r_0, 0.04);
        assert_eq!(s.l_max_m, 0.22);
        assert_eq!(s.r_inf, c.r_inf());
        assert_eq!(s.decay, c.decay());
        close(s.omega0, (9.81f64 / 0.3).sqrt(), 1e-15);
        close(s.radii[0], 0.1642, 1e-4);
        // steps are clamped to 1..=1000
        assert_eq!(c.summary(None, 0).radii.len(), 1);
        assert_eq!(c.summary(None, 5000).radii.len(), 1000);
    }

    #[test]
    fn eq29_worked_by_hand() {
        let c = Conventional::new(&model(), 0.1).unwrap();
        let omega0 = (9.81f64 / 0.3).sqrt(); // 5.718391...
        let e = (-omega0 * 0.1).exp(); // 0.564486...
        close(c.decay(), e, 1e-16);
        close(e, 0.564_486, 1e-6);
        // r_1 = (0.22 - 0.04 + 0.04) e + 0.04 = 0.22 e + 0.04
        close(c.radius(1), 0.22 * e + 0.04, 1e-15);
        // r_2 = (0.18 + r_1) e + 0.04
        close(c.radius(2), (0.18 + 0.22 * e + 0.04) * e + 0.04, 1e-15);
        // the literal recursion agrees with the closed form for many steps
        let mut r = 0.04;
        for n in 1..=200 {
            r = (0.22 - 0.04 + r) * e + 0.04;
            close(c.radius(n), r, 1e-14);
        }
        // r_inf = (0.18 e + 0.04) / (1 - e) = 0.325151... m
        close(c.r_inf(), (0.18 * e + 0.04) / (1.0 - e), 1e-16);
        close(c.r_inf(), 0.325_151, 1e-6);
        // the fixed point really is fixed
        close((0.18 + c.r_inf()) * e + 0.04, c.r_inf(), 1e-15);
    }

    #[test]
    fn radii_increase_to_r_inf() {
        for tau in [0.1, 0.32, 0.52, 2.0] {
            let c = Conventional::new(&model(), tau).unwrap();
            let r = c.radii(60);
            for k in 1..r.len() {
                assert!(r[k] >= r[k - 1], "tau {tau}: r_{k} < r_{}", k - 1);
                assert!(r[k] <= c.r_inf());
            }
            if tau <= 0.52 {
                for k in 1..=10 {
                    assert!(r[k] > r[k - 1], "tau {tau}: r_{k} <= r_{}", k - 1);
                }
            }
            close(r[60], c.r_inf(), 1e-9);
            close(c.radius(u32::MAX), c.r_inf(), 1e-15);
        }
    }

    #[test]
    fn icp_at_touchdown_by_hand() {
        let c = Conventional::new(&model(), 0.32).unwrap();
        let omega0 = (9.81f64 / 0.3).sqrt();
        let td = c.icp_at_touchdown(Polar::new(0.06, 1.0));
        close(td.r, 0.02 * (omega0 * 0.32).exp() + 0.04, 1e-15);
        assert_eq!(td.theta, 1.0);
        // inside the foot: stays
        let p = Polar::new(0.03, 4.0);
        assert_eq!(c.icp_at_touchdown(p), p);
    }

    #[test]
    fn region_level_matches_disk_tests() {
        let c = Conventional::new(&model(), 0.1).unwrap();
        // ICP at (0.05, 90 deg): touchdown r = 0.01 / e + 0.04
        let icp = Polar::new(0.05, PI / 2.0);
        let td = c.icp_at_touchdown(icp);
        // landing on the ICP at touchdown: 1 step
        assert_eq!(c.region_level(icp, td), Some(1));
        // distance just beyond r_0 = w: 2 steps; just beyond r_1: 3 steps
        let r = c.radii(3);
        let at = |d: f64| Polar::from_xy(0.0, td.r + d);
        assert_eq!(c.region_level(icp, at(r[0] * 0.999)), Some(1));
        assert_eq!(c.region_level(icp, at(r[0] * 1.001)), Some(2));
        assert_eq!(c.region_level(icp, at(r[1] * 1.001)), Some(3));
        assert_eq!(c.region_level(icp, at(r[2] * 1.001)), Some(4));
        assert_eq!(c.region_level(icp, at(c.r_inf() * 1.001)), None);
        assert_eq!(c.region_level(icp, Polar::new(f64::NAN, 0.0)), None);
        assert_eq!(c.region_level(Polar::new(0.1, f64::NAN), td), None);
        assert_eq!(c.region_level(icp, Polar::new(f64::INFINITY, 0.0)), None);
        // consistency with in_region on a sweep of distances
        for i in 0..400 {
            let d = c.r_inf() * f64::from(i) / 400.0;
            let u = at(d);
            let n = c.region_level(icp, u).unwrap();
            assert!(c.in_region(icp, u, n));
            assert!(n == 1 || !c.in_region(icp, u, n - 1), "d {d} n {n}");
        }
        assert!(!c.in_region(icp, td, 0));
    }

    #[test]
    fn fan_clipped_region() {
        let m = model();
        let c = Conventional::new(&m, 0.1).unwrap();
        let icp = Polar::new(0.05, PI / 2.0);
        let inside = Polar::new(0.15, PI / 2.0);
        let behind = Polar::new(0.15, -PI / 2.0 + 2.0 * PI);
        assert!(m.is_admissible(inside));
        assert!(!m.is_admissible(behind));
        assert!(c.region_level(icp, behind).is_some());
        assert_eq!(c.region_level_admissible(icp, behind), None);
        assert_eq!(
            c.region_level_admissible(icp, inside),
            c.region_level(icp, inside)
        );
        assert!(!c.in_region_admissible(icp, behind, 10));
        assert!(c.in_region_admissible(icp, inside, 10));
    }
}
