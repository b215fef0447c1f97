//! Kernel plumbing: **internal**, public (and `#[doc(hidden)]`, as are the
//! `Problem` methods it adds) only so that the controller crate can share
//! the solver's hot loops. Not part of the stable API: the types here may
//! change with any release. Other crates use the public
//! [`Problem::input_level`], [`Problem::input_levels_cop`] and
//! [`Problem::capture_regions`].
//!
//! Per-state parts of the step map ([`StateParts`]), the one reset-ICP row
//! kernel behind the solver's rows and [`Problem::reset_icps`], and the
//! per-candidate step map ([`Problem::candidate_successor`],
//! [`Problem::candidate_level`]); the fast `atan2` the grid uses is
//! [`atan2_approx`].

use crate::candidates::Candidate;
use crate::foot::FootShape;
use crate::model::{State, TouchdownIcp};
use crate::problem::{Problem, Successor};

pub use crate::numerics::{ATAN2_APPROX_MARGIN_RAD, atan2_approx};

/// The reset-ICP row of a sole (feet.md F2), the one kernel behind both
/// [`Problem::reset_icps`] and the solver's sole rows: with the CoP `cop`
/// held at the sole point nearest the start ICP `icp` (support frame),
/// the touchdown ICP `(x, y) = cop + (icp - cop) growth[i]`, written to
/// `r_hat` and `across`, and its reset `alpha = x - ux`, `beta = uy - y`,
/// `r2 = alpha^2 + beta^2`. Branch-free; the shortest input sets the length.
#[inline(always)]
pub(crate) fn reset_row_sole(
    cop: [f64; 2],
    icp: [f64; 2],
    growth: impl Iterator<Item = f64>,
    ux: &[f64],
    uy: &[f64],
    out: ResetSlices<'_>,
) {
    let ResetSlices {
        r_hat,
        across,
        alpha,
        beta,
        r2,
    } = out;
    let lanes = growth
        .zip(ux.iter().zip(uy))
        .zip(r_hat.iter_mut().zip(across.iter_mut()))
        .zip(alpha.iter_mut().zip(beta.iter_mut().zip(r2.iter_mut())));
    for (((g, (&ux, &uy)), (tx, ty)), (a, (b, rr))) in lanes {
        let [x, y] = crate::Model::held_cop_icp(cop, icp, g);
        let (al, be) = (x - ux, uy - y);
        [*tx, *ty, *a, *b, *rr] = [x, y, al, be, al * al + be * be];
    }
}

/// The reset-ICP row (eqs. 10-15), the one kernel behind both
/// [`Problem::reset_icps`] and the solver's rows: for landing points
/// `(ux[i], uy[i])` with ICP growth `growth[i] = exp(omega0 tau_i)`,
/// `r_hat = gain * growth + base` (see [`touchdown_gain_base`]), written too,
/// `alpha = r_hat c - ux`, `beta = uy - r_hat s`, `r2 = alpha^2 + beta^2`.
/// A branch-free loop the compiler vectorises; the shortest input sets the
/// length.
#[inline(always)]
pub(crate) fn reset_row(
    (gain, base): (f64, f64),
    (c, s): (f64, f64),
    growth: impl Iterator<Item = f64>,
    ux: &[f64],
    uy: &[f64],
    out: ResetSlices<'_>,
) {
    let ResetSlices {
        r_hat,
        across,
        alpha,
        beta,
        r2,
    } = out;
    across.fill(0.0);
    let it = growth.zip(ux.iter().zip(uy)).zip(
        r_hat
            .iter_mut()
            .zip(alpha.iter_mut().zip(beta.iter_mut()).zip(r2.iter_mut())),
    );
    for ((g, (&ux, &uy)), (r_hat, ((alpha, beta), r2))) in it {
        [*r_hat, *alpha, *beta, *r2] = reset_lane((gain, base), (c, s), g, [ux, uy]);
    }
}

/// One lane of [`reset_row`]: `[r_hat, alpha, beta, r2]` for growth `g` and
/// landing `u`.
#[inline(always)]
pub(crate) fn reset_lane(
    (gain, base): (f64, f64),
    (c, s): (f64, f64),
    g: f64,
    [ux, uy]: [f64; 2],
) -> [f64; 4] {
    let rh = gain * g + base;
    let a = rh * c - ux;
    let b = uy - rh * s;
    [rh, a, b, a * a + b * b]
}

/// [`reset_row`] for an E1 CoP choice `cop` (not the paper's): the
/// touchdown ICP `(a, b) = ((r_cp - along) g + along, across - across g)`
/// in the start ICP's frame ([`crate::Model::touchdown_ab`]), written to
/// `r_hat` and `across`, and its reset [`crate::Model::reset_icp_ab`].
#[inline(always)]
pub(crate) fn reset_row_cop(
    r_cp: f64,
    cop: crate::model::CopChoice,
    (c, s): (f64, f64),
    growth: impl Iterator<Item = f64>,
    ux: &[f64],
    uy: &[f64],
    out: ResetSlices<'_>,
) {
    let ResetSlices {
        r_hat,
        across,
        alpha,
        beta,
        r2,
    } = out;
    let it = growth.zip(ux.iter().zip(uy)).zip(
        r_hat
            .iter_mut()
            .zip(across.iter_mut())
            .zip(alpha.iter_mut().zip(beta.iter_mut()).zip(r2.iter_mut())),
    );
    for ((g, (&ux, &uy)), ((r_hat, across), ((alpha, beta), r2))) in it {
        let (a, b) = crate::model::cop_touchdown_ab(r_cp, cop, g);
        let [al, be] = crate::Model::reset_icp_ab(a, b, c, s, [ux, uy]);
        *r_hat = a;
        *across = b;
        *alpha = al;
        *beta = be;
        *r2 = al * al + be * be;
    }
}

/// [`crate::Model::icp_radius_at_touchdown`] as `gain * growth + base`:
/// `(r_cp - w, w)` outside the disk foot of radius w, and `(0, r_cp)`
/// inside, where `0 * growth + r_cp = r_cp` exactly (growth is finite).
/// The radial form of eq. 10, which holds for the disk only (its nearest
/// CoP lies on the ICP's ray).
#[inline]
pub(crate) fn touchdown_gain_base(r_cp: f64, foot: &FootShape) -> (f64, f64) {
    let w = foot.radial_radius_m();
    if r_cp > w { (r_cp - w, w) } else { (0.0, r_cp) }
}

/// Output buffers of [`Problem::reset_icps`].
#[derive(Debug)]
pub struct ResetSlices<'a> {
    /// a: the touchdown ICP's component along the start ICP's direction,
    /// m; for the paper's CoP, r_hat, its distance from the old support foot.
    pub r_hat: &'a mut [f64],
    /// b: the touchdown ICP's component across the start ICP's direction,
    /// m (0 for the paper's CoP).
    pub across: &'a mut [f64],
    /// alpha: x of the ICP in the new support frame, m.
    pub alpha: &'a mut [f64],
    /// beta: y of the ICP in the new support frame, m.
    pub beta: &'a mut [f64],
    /// alpha^2 + beta^2, m^2.
    pub r2: &'a mut [f64],
}

/// [`crate::Model::reset_icp`] of a touchdown ICP.
#[inline]
fn reset_icp(td: TouchdownIcp, u_xy: [f64; 2]) -> [f64; 2] {
    crate::Model::reset_icp(td.r_m, td.cos_theta, td.sin_theta, u_xy)
}

/// Per-state parts of the step map that all candidates share.
#[derive(Debug, Clone, Copy)]
pub struct StateParts {
    r_cp: f64,
    cos_theta: f64,
    sin_theta: f64,
    swing_xy: [f64; 2],
}

impl StateParts {
    /// Precomputes the parts of a state.
    #[inline]
    pub fn new(x: &State) -> Self {
        StateParts {
            r_cp: x.icp.r,
            cos_theta: x.icp.theta.cos(),
            sin_theta: x.icp.theta.sin(),
            swing_xy: x.swing.to_xy(),
        }
    }

    /// The ICP at touchdown at distance `r_hat` in this state's ICP direction.
    #[inline]
    pub fn touchdown(&self, r_hat: f64) -> TouchdownIcp {
        TouchdownIcp {
            r_m: r_hat,
            cos_theta: self.cos_theta,
            sin_theta: self.sin_theta,
        }
    }

    /// The ICP at touchdown `(a, b)` in this state's ICP frame (what
    /// [`ResetSlices`] `r_hat` and `across` hold).
    #[inline]
    pub fn touchdown_ab(&self, a: f64, b: f64) -> TouchdownIcp {
        TouchdownIcp::from_rotated(a, b, self.cos_theta, self.sin_theta)
    }

    /// `(cos theta_cp, sin theta_cp)` of the state's ICP.
    #[inline]
    pub fn icp_direction(&self) -> (f64, f64) {
        (self.cos_theta, self.sin_theta)
    }

    /// r_cp of the state, m.
    #[inline]
    pub fn icp_radius_m(&self) -> f64 {
        self.r_cp
    }
}

impl Problem {
    /// [`Problem::successor`] for a precomputed state and candidate: the same
    /// numbers, without recomputing what does not change.
    #[doc(hidden)]
    #[inline]
    pub fn candidate_successor(&self, x: &StateParts, c: &Candidate) -> Successor {
        if self.model().has_sole() {
            let td = self.candidate_touchdown_xy(x, self.candidate_duration_s(x, c));
            let icp = [td[0] - c.input_xy[0], c.input_xy[1] - td[1]];
            return self.classify_reset(icp, TouchdownIcp::from_xy(td), c.input_xy, c.swing_next);
        }
        let tau = self.candidate_duration_s(x, c);
        let touchdown = self.candidate_touchdown(x, tau);
        self.classify_reset(
            reset_icp(touchdown, c.input_xy),
            touchdown,
            c.input_xy,
            c.swing_next,
        )
    }

    /// [`Problem::candidate_successor`] with CoP choice `cop` (E1; 0 is the
    /// paper's): bit for bit what the block kernel
    /// [`Problem::reset_icps_cop_rows`] (its row `cop`) and the solver's
    /// rows give.
    #[doc(hidden)]
    #[inline]
    pub fn candidate_successor_cop(&self, x: &StateParts, c: &Candidate, cop: usize) -> Successor {
        let model = self.model();
        if model.has_sole() {
            let td = self.candidate_touchdown_xy_cop(x, self.candidate_duration_s(x, c), cop);
            let icp = [td[0] - c.input_xy[0], c.input_xy[1] - td[1]];
            return self.classify_reset(icp, TouchdownIcp::from_xy(td), c.input_xy, c.swing_next);
        }
        let tau = self.candidate_duration_s(x, c);
        let (a, b) = model.touchdown_ab(x.r_cp, model.growth(tau), cop);
        let icp = crate::Model::reset_icp_ab(a, b, x.cos_theta, x.sin_theta, c.input_xy);
        self.classify_reset(icp, x.touchdown_ab(a, b), c.input_xy, c.swing_next)
    }

    /// L(x, u, cop) of one candidate and CoP choice.
    #[doc(hidden)]
    #[inline]
    pub fn candidate_level_cop(
        &self,
        table: &[u8],
        x: &StateParts,
        c: &Candidate,
        cop: usize,
    ) -> u8 {
        self.successor_level(&self.candidate_successor_cop(x, c, cop), table)
    }

    /// min over the CoP choices of L(x, u, cop) for one candidate landing,
    /// with the first choice that attains it: the landing's level in the
    /// extended model (the paper's CoP wins ties).
    #[doc(hidden)]
    pub fn candidate_best_cop(&self, table: &[u8], x: &StateParts, c: &Candidate) -> (u8, usize) {
        let mut best = (crate::UNCAPTURABLE, 0);
        for q in 0..self.model().cop_choices().len() {
            let l = self.candidate_level_cop(table, x, c, q);
            if l < best.0 {
                best = (l, q);
                if l == 1 {
                    break;
                }
            }
        }
        best
    }

    /// The ICP at touchdown (old support frame, eqs. 10-11) after a step of
    /// `tau` seconds from `x`.
    #[doc(hidden)]
    #[inline]
    pub fn candidate_touchdown(&self, x: &StateParts, tau: f64) -> TouchdownIcp {
        let model = self.model();
        x.touchdown(model.icp_radius_at_touchdown(x.r_cp, model.growth(tau)))
    }

    /// The touchdown ICP that a row of [`Problem::reset_icps`] holds in
    /// `r_hat` and `across`: `(a, b)` in the state's ICP frame
    /// ([`StateParts::touchdown_ab`]), or for a sole its Cartesian `(x,
    /// y)` in the old support frame ([`TouchdownIcp::from_xy`]).
    #[doc(hidden)]
    #[inline]
    pub fn touchdown_of(&self, x: &StateParts, a: f64, b: f64) -> TouchdownIcp {
        if self.model().has_sole() {
            TouchdownIcp::from_xy([a, b])
        } else {
            x.touchdown_ab(a, b)
        }
    }

    /// The touchdown ICP of a sole after `tau` seconds from `x`, old
    /// support frame, Cartesian (feet.md F2, [`crate::Model::sole_touchdown_xy`]
    /// of the ICP `(r_cp cos, r_cp sin)`): what the solver's sole rows
    /// hold, bit for bit.
    #[doc(hidden)]
    #[inline]
    pub fn candidate_touchdown_xy(&self, x: &StateParts, tau: f64) -> [f64; 2] {
        self.candidate_touchdown_xy_cop(x, tau, 0)
    }

    /// [`Problem::candidate_touchdown_xy`] with CoP choice `cop` held (E1
    /// on a sole, [`crate::Model::sole_cop_xy`]; 0 is the paper's): what
    /// the solver's sole rows and [`Problem::reset_icps_cop_rows`] hold,
    /// bit for bit.
    #[doc(hidden)]
    #[inline]
    pub fn candidate_touchdown_xy_cop(&self, x: &StateParts, tau: f64, cop: usize) -> [f64; 2] {
        let model = self.model();
        let icp = [x.r_cp * x.cos_theta, x.r_cp * x.sin_theta];
        let held = model.sole_cop_xy(icp, x.cos_theta, x.sin_theta, cop);
        crate::Model::held_cop_icp(held, icp, model.growth(tau))
    }

    /// [`Problem::candidate_reset_icp`] with CoP choice `cop` (E1; 0 is
    /// the paper's): the reset ICP of that pair, bit for bit the row
    /// [`Problem::reset_icps_cop_rows`] writes.
    #[doc(hidden)]
    #[inline]
    pub fn candidate_reset_icp_cop(
        &self,
        x: &StateParts,
        c: &Candidate,
        tau: f64,
        cop: usize,
    ) -> [f64; 2] {
        let model = self.model();
        if model.has_sole() {
            let td = self.candidate_touchdown_xy_cop(x, tau, cop);
            return [td[0] - c.input_xy[0], c.input_xy[1] - td[1]];
        }
        let (a, b) = model.touchdown_ab(x.r_cp, model.growth(tau), cop);
        crate::Model::reset_icp_ab(a, b, x.cos_theta, x.sin_theta, c.input_xy)
    }

    /// Step duration tau (eq. 7) from the state's swing foot to `c`, s.
    #[doc(hidden)]
    #[inline]
    pub fn candidate_duration_s(&self, x: &StateParts, c: &Candidate) -> f64 {
        self.model().step_duration_xy(x.swing_xy, c.input_xy)
    }

    /// The ICP after the step to `c` taking `tau` seconds (from
    /// [`Problem::candidate_duration_s`]), `(alpha, beta)` in the new support
    /// frame (eqs. 10-15).
    #[doc(hidden)]
    #[inline]
    pub fn candidate_reset_icp(&self, x: &StateParts, c: &Candidate, tau: f64) -> [f64; 2] {
        if self.model().has_sole() {
            let td = self.candidate_touchdown_xy(x, tau);
            return [td[0] - c.input_xy[0], c.input_xy[1] - td[1]];
        }
        reset_icp(self.candidate_touchdown(x, tau), c.input_xy)
    }

    /// For landing points `(ux[i], uy[i])`, the reset ICP `(alpha[i],
    /// beta[i])` after the step from `x` and its squared radius `r2[i]`: bit
    /// for bit [`Problem::candidate_reset_icp`] with the duration of
    /// [`Problem::candidate_duration_s`], in a branch-free loop over slices
    /// that the compiler vectorises. The shortest slice sets the length.
    #[doc(hidden)]
    #[inline]
    pub fn reset_icps(&self, x: &StateParts, ux: &[f64], uy: &[f64], out: ResetSlices<'_>) {
        crate::simd::run(ResetIcps {
            problem: self,
            x,
            ux,
            uy,
            out,
        });
    }

    /// The ICP growth `exp(omega0 tau)` of the step from `x` to each landing
    /// `(ux[i], uy[i])` (eq. 7, 4), as [`Problem::reset_icps`] forms it.
    #[doc(hidden)]
    #[inline]
    pub fn step_growths(&self, x: &StateParts, ux: &[f64], uy: &[f64], out: &mut [f64]) {
        crate::simd::run(StepGrowths {
            problem: self,
            x,
            ux,
            uy,
            out,
        });
    }

    /// [`Problem::reset_icps`] for every CoP choice q (E1; 0 is the
    /// paper's) at once, from the growths of [`Problem::step_growths`], so
    /// that the choices share one evaluation of `exp`: row q of the
    /// outputs, `q * len..(q + 1) * len` for `len` landings (the shortest
    /// of `growth`, `ux` and `uy`), receives choice q's touchdown ICP `(a,
    /// b)` in the state's ICP frame in `r_hat` and `across` (for a sole its
    /// Cartesian `(x, y)`, [`Problem::touchdown_of`]); rows past the
    /// outputs' length are not written. Bit for bit
    /// [`Problem::candidate_successor_cop`]'s numbers.
    #[doc(hidden)]
    #[inline]
    pub fn reset_icps_cop_rows(
        &self,
        x: &StateParts,
        growth: &[f64],
        ux: &[f64],
        uy: &[f64],
        out: ResetSlices<'_>,
    ) {
        crate::simd::run(ResetIcpsCopRows {
            problem: self,
            x,
            growth,
            ux,
            uy,
            out,
        });
    }

    /// L(x, u) of one candidate.
    #[doc(hidden)]
    #[inline]
    pub fn candidate_level(&self, table: &[u8], x: &StateParts, c: &Candidate) -> u8 {
        self.successor_level(&self.candidate_successor(x, c), table)
    }
}

/// theta_cp of each point `(alpha[i], beta[i])` in units of `1 /
/// inv_spacing` rad, written over `alpha[i]`: `wrap_angle(atan2_approx(beta,
/// alpha)) * inv_spacing`, in a branch-free loop for kernels that inline it
/// (the grid's theta_cp cell coordinate when `inv_spacing` is its
/// reciprocal spacing). The shorter slice sets the length.
#[inline(always)]
pub(crate) fn theta_cells_body(alpha: &mut [f64], beta: &[f64], inv_spacing: f64) {
    for (a, &b) in alpha.iter_mut().zip(beta) {
        *a = theta_cells_lane(*a, b, inv_spacing);
    }
}

/// One lane of [`theta_cells_body`]: the angle of `(alpha, beta)` in units
/// of `1 / inv_spacing` rad.
#[inline(always)]
pub(crate) fn theta_cells_lane(alpha: f64, beta: f64, inv_spacing: f64) -> f64 {
    crate::numerics::wrap_angle(atan2_approx(beta, alpha)) * inv_spacing
}

/// The ICP growth of the step from `x` to landing `(ux, uy)` (eqs. 7, 4):
/// `exp(omega0 (|swing - u| / v + dt))`, the one formula of
/// [`Problem::reset_icps`] and [`Problem::step_growths`].
#[inline(always)]
fn growth_of(problem: &Problem, x: &StateParts) -> impl Fn(f64, f64) -> f64 {
    let model = problem.model();
    let (inv_v, dt, omega0) = (
        model.inv_swing_speed_spm(),
        model.min_step_duration_s(),
        model.omega0(),
    );
    let [sx, sy] = x.swing_xy;
    #[inline(always)]
    move |ux, uy| {
        let t = crate::numerics::radius([sx - ux, sy - uy]) * inv_v + dt;
        crate::numerics::exp(omega0 * t)
    }
}

/// [`Problem::reset_icps`] as a [`crate::simd::Kernel`].
struct ResetIcps<'a> {
    problem: &'a Problem,
    x: &'a StateParts,
    ux: &'a [f64],
    uy: &'a [f64],
    out: ResetSlices<'a>,
}

impl crate::simd::Kernel for ResetIcps<'_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        let growth = growth_of(self.problem, self.x);
        let growths = self.ux.iter().zip(self.uy).map(|(&ux, &uy)| growth(ux, uy));
        if let sole @ FootShape::Sole { .. } = *self.problem.model().foot() {
            // feet.md F2: the touchdown ICP (x, y) in r_hat and across
            let x = self.x;
            let icp = [x.r_cp * x.cos_theta, x.r_cp * x.sin_theta];
            reset_row_sole(
                sole.nearest_cop(icp),
                icp,
                growths,
                self.ux,
                self.uy,
                self.out,
            );
            return;
        }
        reset_row(
            touchdown_gain_base(self.x.r_cp, self.problem.model().foot()),
            (self.x.cos_theta, self.x.sin_theta),
            growths,
            self.ux,
            self.uy,
            self.out,
        );
    }
}

/// [`Problem::step_growths`] as a [`crate::simd::Kernel`].
struct StepGrowths<'a> {
    problem: &'a Problem,
    x: &'a StateParts,
    ux: &'a [f64],
    uy: &'a [f64],
    out: &'a mut [f64],
}

impl crate::simd::Kernel for StepGrowths<'_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        let growth = growth_of(self.problem, self.x);
        for ((g, &ux), &uy) in self.out.iter_mut().zip(self.ux).zip(self.uy) {
            *g = growth(ux, uy);
        }
    }
}

/// One CoP choice's row of [`Problem::reset_icps_cop_rows`].
#[inline(always)]
fn reset_row_of_choice(
    problem: &Problem,
    x: &StateParts,
    cop: usize,
    growth: &[f64],
    [ux, uy]: [&[f64]; 2],
    out: ResetSlices<'_>,
) {
    let model = problem.model();
    if model.has_sole() {
        // feet.md F2: choice cop's CoP, the touchdown ICP (x, y) in r_hat
        // and across
        let icp = [x.r_cp * x.cos_theta, x.r_cp * x.sin_theta];
        reset_row_sole(
            model.sole_cop_xy(icp, x.cos_theta, x.sin_theta, cop),
            icp,
            growth.iter().copied(),
            ux,
            uy,
            out,
        );
        return;
    }
    match model.cop_choices().get(cop).filter(|_| cop > 0) {
        Some(&choice) => reset_row_cop(
            x.r_cp,
            choice,
            (x.cos_theta, x.sin_theta),
            growth.iter().copied(),
            ux,
            uy,
            out,
        ),
        None => reset_row(
            touchdown_gain_base(x.r_cp, model.foot()),
            (x.cos_theta, x.sin_theta),
            growth.iter().copied(),
            ux,
            uy,
            out,
        ),
    }
}

/// [`Problem::reset_icps_cop_rows`] as a [`crate::simd::Kernel`].
struct ResetIcpsCopRows<'a> {
    problem: &'a Problem,
    x: &'a StateParts,
    growth: &'a [f64],
    ux: &'a [f64],
    uy: &'a [f64],
    out: ResetSlices<'a>,
}

impl crate::simd::Kernel for ResetIcpsCopRows<'_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        let len = self.growth.len().min(self.ux.len()).min(self.uy.len());
        let ResetSlices {
            r_hat,
            across,
            alpha,
            beta,
            r2,
        } = self.out;
        if len == 0 {
            return;
        }
        let rows = r_hat
            .chunks_exact_mut(len)
            .zip(across.chunks_exact_mut(len))
            .zip(alpha.chunks_exact_mut(len))
            .zip(beta.chunks_exact_mut(len).zip(r2.chunks_exact_mut(len)));
        let choices = self.problem.model().cop_choices().len();
        for (q, (((r_hat, across), alpha), (beta, r2))) in rows.take(choices).enumerate() {
            let out = ResetSlices {
                r_hat,
                across,
                alpha,
                beta,
                r2,
            };
            reset_row_of_choice(
                self.problem,
                self.x,
                q,
                self.growth,
                [self.ux, self.uy],
                out,
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Config;
    use crate::candidates::candidates;

    #[test]
    fn block_resets_equal_single_resets() {
        // the preset's swing speed (1 m/s) and another, where multiplying by
        // 1 / v and dividing by it differ
        let mut slower = Config::nao_paper();
        slower.robot.swing_speed_mps = 0.8;
        for config in [Config::nao_paper(), slower] {
            block_resets_equal_single_resets_for(&config);
        }
    }

    fn block_resets_equal_single_resets_for(config: &Config) {
        let p = Problem::new(config).unwrap();
        let cands = candidates(&p, 2);
        let ux: Vec<f64> = cands.iter().map(|c| c.input_xy[0]).collect();
        let uy: Vec<f64> = cands.iter().map(|c| c.input_xy[1]).collect();
        let n = cands.len();
        let (mut a, mut b, mut r2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut rh = vec![0.0; n];
        let mut across = vec![1.0; n];
        for i in 0..200u32 {
            let f = i as f64;
            let x = State::new(
                0.02 + (f * 0.37) % 0.2,
                f * 0.71,
                0.09 + (f * 0.13) % 0.13,
                0.3 + (f * 0.29) % 2.5,
            );
            let parts = StateParts::new(&x);
            let out = ResetSlices {
                r_hat: &mut rh,
                across: &mut across,
                alpha: &mut a,
                beta: &mut b,
                r2: &mut r2,
            };
            p.reset_icps(&parts, &ux, &uy, out);
            for (k, c) in cands.iter().enumerate() {
                let tau = p.candidate_duration_s(&parts, c);
                let icp = p.candidate_reset_icp(&parts, c, tau);
                assert_eq!((a[k], b[k]), (icp[0], icp[1]));
                assert_eq!(rh[k], p.candidate_touchdown(&parts, tau).r_m);
                assert_eq!(r2[k], icp[0] * icp[0] + icp[1] * icp[1]);
                assert_eq!(across[k], 0.0);
            }
        }
    }

    /// The E1 block kernel gives, per CoP choice, bit for bit the scalar
    /// step map's reset ([`crate::Model::step_with`]) and successor.
    #[test]
    fn cop_block_resets_equal_the_scalar_step_map() {
        let mut config = Config::nao_paper();
        config.analysis.grid = 6;
        config.analysis.zero_step = crate::ZeroStep::Capsule;
        config.analysis.cop = crate::config::CopConfig {
            rings: 2,
            directions: 4,
        };
        let p = Problem::new(&config).unwrap();
        let cands = candidates(&p, 1);
        let ux: Vec<f64> = cands.iter().map(|c| c.input_xy[0]).collect();
        let uy: Vec<f64> = cands.iter().map(|c| c.input_xy[1]).collect();
        let n = cands.len();
        let choices = p.model().cop_choices().len();
        assert_eq!(choices, 8);
        let mut bufs = [
            vec![0.0; n * choices],
            vec![0.0; n * choices],
            vec![0.0; n * choices],
            vec![0.0; n * choices],
            vec![0.0; n * choices],
        ];
        let mut growth = vec![0.0; n];
        for i in 0..60u32 {
            let f = f64::from(i);
            let x = State::new(
                0.005 + (f * 0.37) % 0.2,
                f * 0.71,
                0.09 + (f * 0.13) % 0.13,
                0.3 + (f * 0.29) % 2.5,
            );
            let parts = StateParts::new(&x);
            p.step_growths(&parts, &ux, &uy, &mut growth);
            let [rh, across, a, b, r2] = &mut bufs;
            p.reset_icps_cop_rows(
                &parts,
                &growth,
                &ux,
                &uy,
                ResetSlices {
                    r_hat: rh,
                    across,
                    alpha: a,
                    beta: b,
                    r2,
                },
            );
            for q in 0..choices {
                for (k, c) in cands.iter().enumerate() {
                    // row q, landing k
                    let j = q * n + k;
                    let s = p.model().step_with(&x, c.input, q);
                    assert_eq!(
                        [bufs[2][j], bufs[3][j]],
                        s.icp_touchdown_next_xy,
                        "q {q} k {k}"
                    );
                    assert_eq!(s.touchdown(), parts.touchdown_ab(bufs[0][j], bufs[1][j]));
                    assert_eq!(
                        p.candidate_successor_cop(&parts, c, q),
                        p.classify_reset(
                            s.icp_touchdown_next_xy,
                            s.touchdown(),
                            c.input_xy,
                            c.swing_next
                        )
                    );
                }
            }
        }
    }

    /// The row kernels give the baseline's bits on every instruction set
    /// this CPU has (crate::simd), the paper's CoP and E1's choices.
    #[test]
    fn row_kernels_give_the_same_bits_on_every_instruction_set() {
        use crate::simd::{Isa, run_on};
        let mut config = Config::nao_paper();
        config.analysis.cop = crate::config::CopConfig {
            rings: 2,
            directions: 4,
        };
        let p = Problem::new(&config).unwrap();
        let cands = candidates(&p, 2);
        let ux: Vec<f64> = cands.iter().map(|c| c.input_xy[0]).collect();
        let uy: Vec<f64> = cands.iter().map(|c| c.input_xy[1]).collect();
        let n = cands.len();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        // every output of every kernel on one instruction set
        let outputs = |isa: Isa, x: &StateParts| {
            let mut growth = vec![0.0; n];
            run_on(
                isa,
                StepGrowths {
                    problem: &p,
                    x,
                    ux: &ux,
                    uy: &uy,
                    out: &mut growth,
                },
            );
            let mut all = bits(&growth);
            let mut b = [
                vec![0.0; n],
                vec![0.0; n],
                vec![0.0; n],
                vec![0.0; n],
                vec![0.0; n],
            ];
            let [r_hat, across, alpha, beta, r2] = &mut b;
            run_on(
                isa,
                ResetIcps {
                    problem: &p,
                    x,
                    ux: &ux,
                    uy: &uy,
                    out: ResetSlices {
                        r_hat,
                        across,
                        alpha,
                        beta,
                        r2,
                    },
                },
            );
            b.iter().for_each(|v| all.extend(bits(v)));
            // every CoP choice at once (their rows are the scalar step map's:
            // cop_block_resets_equal_the_scalar_step_map)
            let choices = p.model().cop_choices().len();
            assert_eq!(choices, 8);
            let mut rows = [
                vec![0.0; n * choices],
                vec![0.0; n * choices],
                vec![0.0; n * choices],
                vec![0.0; n * choices],
                vec![0.0; n * choices],
            ];
            let [r_hat, across, alpha, beta, r2] = &mut rows;
            run_on(
                isa,
                ResetIcpsCopRows {
                    problem: &p,
                    x,
                    growth: &growth,
                    ux: &ux,
                    uy: &uy,
                    out: ResetSlices {
                        r_hat,
                        across,
                        alpha,
                        beta,
                        r2,
                    },
                },
            );
            rows.iter().for_each(|v| all.extend(bits(v)));
            // the public call (the widest instruction set) gives the same
            let mut public = rows.clone();
            public.iter_mut().for_each(|v| v.fill(0.0));
            let [r_hat, across, alpha, beta, r2] = &mut public;
            p.reset_icps_cop_rows(
                x,
                &growth,
                &ux,
                &uy,
                ResetSlices {
                    r_hat,
                    across,
                    alpha,
                    beta,
                    r2,
                },
            );
            for (a, b) in public.iter().zip(&rows) {
                assert_eq!(bits(a), bits(b), "{isa:?}");
            }
            all
        };
        for i in 0..50u32 {
            let f = f64::from(i);
            let x = State::new(
                0.03 + (f * 0.37) % 0.2,
                f * 0.71,
                0.09 + (f * 0.13) % 0.13,
                0.3 + (f * 0.29) % 2.5,
            );
            let parts = StateParts::new(&x);
            let base = outputs(Isa::Baseline, &parts);
            for isa in [Isa::Avx2, Isa::Avx512] {
                assert!(outputs(isa, &parts) == base, "{isa:?} state {i}");
            }
        }
    }
}
