//! The typed report of `omnicap figures`: what `report.json` holds and
//! what [`FiguresReport::to_markdown`] writes to `report.md`.
//!
//! Every number in the markdown is read from a typed field, so a renamed or
//! missing field is a compile error, never a silently printed `-`. The
//! serialised keys are those of the `report.json` the CLI wrote before the
//! report was typed (the Rust names add the unit where a key lacks it and
//! `#[serde(rename)]` keeps the key).
//!
//! Frames and units: every point is in the support frame of the state it
//! belongs to (model.md section 1), radii in m, angles in degrees (the
//! state itself stores radians), times in s.

use std::collections::BTreeMap;

use omnicap_control::Lookup;
use omnicap_core::{Polar, State};
use serde::{Deserialize, Serialize};

use crate::compare::Comparison;

/// Counts per level (or claimed step number) N: `N -> count`, finite N
/// only, ascending. Serialised as a JSON object with the N as string keys.
pub type LevelCounts = BTreeMap<u32, u32>;

/// A support-frame point in polar and Cartesian form:
/// `(x_m, y_m) = r_m (cos theta, sin theta)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PolarPoint {
    /// Distance from the support foot centre, m.
    pub r_m: f64,
    /// Direction from +x, deg.
    pub theta_deg: f64,
    /// x, m.
    pub x_m: f64,
    /// y, m.
    pub y_m: f64,
}

impl From<Polar> for PolarPoint {
    fn from(p: Polar) -> Self {
        let [x_m, y_m] = p.to_xy();
        PolarPoint {
            r_m: p.r,
            theta_deg: p.theta.to_degrees(),
            x_m,
            y_m,
        }
    }
}

/// A state `x = (r_cp, theta_cp, r_sw, theta_sw)` in the support frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StatePoint {
    /// ICP radius, m.
    pub r_cp_m: f64,
    /// ICP direction, deg.
    pub theta_cp_deg: f64,
    /// Swing foot radius, m.
    pub r_sw_m: f64,
    /// Swing foot direction, deg.
    pub theta_sw_deg: f64,
}

impl From<&State> for StatePoint {
    fn from(x: &State) -> Self {
        StatePoint {
            r_cp_m: x.icp.r,
            theta_cp_deg: x.icp.theta.to_degrees(),
            r_sw_m: x.swing.r,
            theta_sw_deg: x.swing.theta.to_degrees(),
        }
    }
}

/// One Fig. 4 case: a state found in the basin and its capture regions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fig4Row {
    /// `Case 1`, `Case 2` or `Case 3`.
    pub case: String,
    /// File stem of the figure, e.g. `fig4a_case1`.
    pub figure: String,
    /// What the case shows.
    pub description: String,
    /// Grid indices `(i_r_cp, i_theta_cp, i_r_sw, i_theta_sw)`.
    pub grid_index: [u32; 4],
    /// The state.
    pub state: StatePoint,
    /// Its stored level N(x).
    pub state_level: u8,
    /// The grid inputs U_grid by their level L(x, u).
    pub region_sizes: LevelCounts,
    /// Grid inputs with a finite level.
    pub region_total: u32,
    /// All grid inputs, |U_grid|.
    pub region_inputs: usize,
}

/// One Fig. 5 figure: the conventional regions (eq. 29) at Case 1's ICP.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fig5Row {
    /// File stem of the figure, e.g. `fig5a_tau0.10`.
    pub figure: String,
    /// The constant step time tau_s, s.
    pub tau_s: f64,
    /// The radii r_1..r_4, m.
    #[serde(rename = "radii")]
    pub radii_m: Vec<f64>,
    /// r_inf, m.
    #[serde(rename = "r_inf")]
    pub r_inf_m: f64,
    /// The current ICP.
    pub icp: PolarPoint,
    /// The ICP at touchdown after tau_s (eq. 10 with tau = tau_s).
    pub icp_at_touchdown: PolarPoint,
    /// The claimed N, `None` when the method claims none.
    pub claimed_steps: Option<u32>,
    /// The grid inputs within r_{N-1} of the ICP at touchdown, by N.
    pub region_sizes: LevelCounts,
    /// Their sum.
    pub region_total: u32,
}

/// The basin map: the stored level over `(r_cp, theta_cp)` at one swing
/// grid point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BasinMap {
    /// File stem of the figure.
    pub figure: String,
    /// Swing grid indices `(i_r_sw, i_theta_sw)`.
    pub swing_index: [u32; 2],
    /// The swing foot at that grid point.
    pub swing: PolarPoint,
    /// ICP grid points per level N.
    pub states_per_level: LevelCounts,
    /// ICP grid points that are not capturable.
    pub not_capturable: u32,
}

/// The comparison of [`crate::compare()`] with its run time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimedComparison {
    /// The comparison (its fields are serialised at this level).
    #[serde(flatten)]
    pub comparison: Comparison,
    /// Wall-clock time of the comparison, s.
    #[serde(rename = "seconds")]
    pub elapsed_s: f64,
}

/// Why a simulated run failed (the simulator's failure, by name).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PushFailure {
    /// The ICP left the fall radius.
    Fell,
    /// The step limit was reached.
    TooManySteps,
    /// A landing outside the admissible fan was asked for.
    LeftFan,
    /// The time ran out before capture.
    NotCapturedInTime,
}

/// The outcome of the paper's Fig. 6 push.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct PushOutcome {
    /// The ICP came to rest in a support foot.
    pub captured: bool,
    /// Why not, when not.
    pub failure: Option<PushFailure>,
    /// Steps taken.
    pub steps: usize,
}

impl PushOutcome {
    /// The outcome in words: "recovers in 2 steps", "falls after 7 steps".
    pub fn words(&self) -> String {
        let steps = self.steps;
        let plural = if steps == 1 { "" } else { "s" };
        if self.captured {
            return format!("recovers in {steps} step{plural}");
        }
        let how = match self.failure {
            Some(PushFailure::Fell) => "falls",
            Some(PushFailure::TooManySteps) => "is still stepping (step limit)",
            Some(PushFailure::LeftFan) => "asks for a step outside the fan",
            Some(PushFailure::NotCapturedInTime) | None => "is not captured in time",
        };
        format!("{how} after {steps} step{plural}")
    }
}

/// The prediction check (`omnicap predict-check`) in short: random
/// capturable states, undisturbed runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PredictionSummary {
    /// States sampled.
    pub samples: usize,
    /// Random seed.
    pub seed: u64,
    /// Captured in exactly the predicted number of steps.
    pub agree: usize,
    /// `agree / samples`.
    pub agreement: f64,
    /// Fell.
    pub fell: usize,
    /// `fell / samples`.
    pub fell_fraction: f64,
    /// Not captured for any reason (fell, step limit, other).
    pub not_captured: usize,
}

/// Off-grid evidence of one lookup mode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OffGridLookup {
    /// The controller's name.
    pub controller: String,
    /// The prediction check.
    pub prediction_check: PredictionSummary,
    /// The paper's Fig. 6 push.
    pub fig6_push: PushOutcome,
}

/// What the grid-start comparison cannot show: both lookups from states
/// off the grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OffGrid {
    /// Exact lookup.
    pub exact: OffGridLookup,
    /// Nearest-grid lookup (eq. 28).
    pub nearest_grid: OffGridLookup,
}

/// A figure this basin cannot show, and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Skipped {
    /// File stem of the figure.
    pub figure: String,
    /// The Fig. 4 case the figure shows (Fig. 4 figures only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub case: Option<String>,
    /// Why it is not drawn.
    pub reason: String,
}

/// Everything `omnicap figures` reports.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FiguresReport {
    /// Configuration name (`None` for an unnamed configuration, written
    /// `robot` in the markdown).
    pub config: Option<String>,
    /// Grid resolution M.
    pub grid: u32,
    /// The zero-step set P0.
    pub zero_step: String,
    /// Capturable grid states.
    pub capturable_states: u64,
    /// Capturable grid states with level <= N, N = 1, 2, ...
    pub basin_sizes: Vec<u64>,
    /// The Fig. 4 cases found (up to three).
    pub fig4: Vec<Fig4Row>,
    /// The Fig. 5 figures (none when Case 1 is missing).
    pub fig5: Vec<Fig5Row>,
    /// The basin map (none when Case 1 is missing).
    pub basin: Option<BasinMap>,
    /// The comparison of claims.
    pub comparison: TimedComparison,
    /// Off-grid evidence.
    pub off_grid: OffGrid,
    /// Files written, in order.
    pub files: Vec<String>,
    /// Figures not drawn.
    pub skipped: Vec<Skipped>,
    /// Wall-clock time of the whole run until the report was built, s.
    #[serde(rename = "seconds")]
    pub elapsed_s: f64,
}

/// `1-step: 39, 2-step: 92`, or `none`.
fn sizes_text(sizes: &LevelCounts) -> String {
    if sizes.is_empty() {
        return "none".into();
    }
    sizes
        .iter()
        .map(|(n, c)| format!("{n}-step: {c}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// `12.3 %` for a fraction 0.123.
fn percent(fraction: f64) -> String {
    format!("{:.1} %", 100.0 * fraction)
}

impl FiguresReport {
    /// The report as Markdown (`report.md`).
    pub fn to_markdown(&self) -> String {
        let c = &self.comparison.comparison;
        let mut s = String::new();
        s.push_str("# omnicap: the paper's case studies\n\n");
        s.push_str(&format!(
            "Configuration `{}`, M = {}, zero-step set `{}`; {} capturable grid states. \
             Regenerate with `omnicap figures --out DIR`.\n\n",
            self.config.as_deref().unwrap_or("robot"),
            self.grid,
            self.zero_step,
            self.capturable_states
        ));
        s.push_str("## Fig. 4: capture regions of three states\n\n");
        s.push_str(
            "The states are searched in the solved basin (crate `omnicap-study`, module `cases`): \
             Case 1 and Case 2 share the ICP (on the swing-foot side, 0 < theta_cp < 180 deg); Case 1's \
             swing foot is the swing grid point nearest the ICP, Case 2's the farthest with a non-empty \
             region; the ICP maximises |U(Case 1)| - |U(Case 2)| among those whose Case 1 region has a \
             1-step part and two or more levels. Case 3 is the state with the ICP outside the support foot \
             on the opposite side (180 < theta_cp < 360 deg) whose region has only 2-step inputs, with \
             the largest r_cp (ties: the most lateral ICP, the larger region, the lower grid index). Region sizes count the grid inputs U_grid by their level L(x, u).\n\n",
        );
        s.push_str("| case | figure | r_cp [m] | theta_cp [deg] | r_sw [m] | theta_sw [deg] | N(x) | region sizes | total |\n|---|---|---:|---:|---:|---:|---:|---|---:|\n");
        for case in &self.fig4 {
            let st = &case.state;
            s.push_str(&format!(
                "| {} | {} | {:.3} | {:.0} | {:.4} | {:.0} | {} | {} | {} |\n",
                case.case,
                case.figure,
                st.r_cp_m,
                st.theta_cp_deg,
                st.r_sw_m,
                st.theta_sw_deg,
                case.state_level,
                sizes_text(&case.region_sizes),
                case.region_total
            ));
        }
        s.push_str("\n## Fig. 5: conventional capture regions (eq. 29) at Case 1's ICP\n\n");
        s.push_str("Region sizes count the grid inputs (all admissible) within r_{N-1} of the ICP at touchdown.\n\n");
        s.push_str("| figure | tau_s [s] | r_1 | r_2 | r_3 | r_4 | r_inf [m] | ICP at touchdown (r [m], theta [deg]) | claimed N | region sizes | total |\n|---|---:|---:|---:|---:|---:|---:|---|---:|---|---:|\n");
        for row in &self.fig5 {
            let radii: Vec<String> = row.radii_m.iter().map(|r| format!("{r:.4}")).collect();
            s.push_str(&format!(
                "| {} | {} | {} | {:.4} | ({:.4}, {:.0}) | {} | {} | {} |\n",
                row.figure,
                row.tau_s,
                radii.join(" | "),
                row.r_inf_m,
                row.icp_at_touchdown.r_m,
                row.icp_at_touchdown.theta_deg,
                row.claimed_steps
                    .map_or_else(|| "none".to_string(), |n| n.to_string()),
                sizes_text(&row.region_sizes),
                row.region_total
            ));
        }
        if self.fig5.is_empty() {
            s.push_str("(not drawn: see *Skipped* below)\n");
        }
        match &self.basin {
            None => s.push_str("\n## Basin map\n\n(not drawn: see *Skipped* below)\n"),
            Some(b) => s.push_str(&format!(
                "\n## Basin map\n\n`{}`: the stored level N over (r_cp, theta_cp) with the swing foot at Case 1's \
                 grid point ({:.4} m, {:.0} deg): {}; not capturable: {}.\n",
                b.figure,
                b.swing.r_m,
                b.swing.theta_deg,
                sizes_text(&b.states_per_level).replace("-step", " steps"),
                b.not_capturable
            )),
        }
        s.push_str(&format!(
            "\n## Do the claims \"N steps suffice\" hold?\n\n\
             Start states: {} grid states ({}). Each method's claim at a start state is checked by \
             rolling the steps it implies forward with the exact step map (eqs. 7-17) from the exact \
             state, P0 tested on the exact image, never through the grid. omnicap: the controller \
             decides at every step at the current exact state (reference landing: the current {}); \
             `nearest-grid` is the paper's eq. 28. Conventional: the claim is the smallest N with an \
             admissible landing within r_(N-1) of the ICP at touchdown after tau_s; every step lands on \
             the admissible point nearest that predicted ICP and takes the true duration of eq. 7. A claim \
             holds when P0 is reached within N steps. ({:.2} s)\n\n",
            c.states,
            c.population.as_str(),
            c.reference.as_str(),
            self.comparison.elapsed_s
        ));
        s.push_str(&c.markdown_table(6));
        s.push_str(
            "\n*held early*: P0 reached in fewer steps than claimed. *failed: out of fan*: a step \
             outside the admissible landing fan (eq. 19). *no claim*: start states at which the \
             method claims no finite N. A claim that is neither held nor out of fan ran out of steps.\n",
        );
        let (ex, ng) = (&self.off_grid.exact, &self.off_grid.nearest_grid);
        let ng_held = c
            .methods
            .iter()
            .find(|m| m.lookup == Some(Lookup::NearestGrid))
            .and_then(|m| m.total.held_fraction());
        if let Some(held) = ng_held {
            let (pe, pn) = (&ex.prediction_check, &ng.prediction_check);
            s.push_str(&format!(
                "\n### Grid-point starts favour nearest-grid lookup\n\n\
                 Every start state above is a grid state, where nearest-grid lookup (eq. 28) is exact on \
                 the first step: there it holds {:.1} % of its claims. Off the grid, from the \
                 prediction check (`omnicap predict-check`: {} random capturable states, seed {}, \
                 undisturbed runs in the simulator):\n\n\
                 | lookup | prediction agrees | falls | not captured, any reason (states) |\n|---|---:|---:|---:|\n\
                 | omnicap exact | {} | {} | {} |\n\
                 | omnicap nearest-grid | {} | {} | {} |\n\n\
                 On the paper's own Fig. 6 push (`omnicap simulate`), nearest-grid lookup {} while exact \
                 lookup {}.\n",
                100.0 * held,
                pn.samples,
                pn.seed,
                percent(pe.agreement),
                percent(pe.fell_fraction),
                pe.not_captured,
                percent(pn.agreement),
                percent(pn.fell_fraction),
                pn.not_captured,
                ng.fig6_push.words(),
                ex.fig6_push.words(),
            ));
        }
        if !self.skipped.is_empty() {
            s.push_str(&format!(
                "\n## Skipped\n\nOn this basin (M = {}) no grid state meets some of the case criteria, \
                 so these figures are not drawn (a finer grid, e.g. the preset's M = 20, has them):\n\n",
                self.grid
            ));
            for k in &self.skipped {
                s.push_str(&format!("- `{}`: {}\n", k.figure, k.reason));
            }
        }
        s.push_str("\n## Files\n\n");
        for name in &self.files {
            s.push_str(&format!("- `{name}`\n"));
        }
        s
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;
    use crate::compare::{ClaimCounts, MethodKind, MethodReport, PerN, Population, Reference};

    fn polar(r_m: f64, theta_deg: f64) -> PolarPoint {
        PolarPoint::from(Polar::new(r_m, theta_deg.to_radians()))
    }

    fn lookup(
        agree: usize,
        agreement: f64,
        fell: usize,
        fell_fraction: f64,
        not_captured: usize,
        fig6_push: PushOutcome,
    ) -> OffGridLookup {
        OffGridLookup {
            controller: "omnicap".into(),
            prediction_check: PredictionSummary {
                samples: 2000,
                seed: 1,
                agree,
                agreement,
                fell,
                fell_fraction,
                not_captured,
            },
            fig6_push,
        }
    }

    /// A report built by hand, every section filled.
    fn sample_report() -> FiguresReport {
        let counts = ClaimCounts {
            made: 10,
            held: 9,
            failed: 1,
            held_early: 2,
            failed_out_of_fan: 0,
            failed_no_landing: 1,
        };
        FiguresReport {
            config: Some("robot-x".into()),
            grid: 6,
            zero_step: "disk".into(),
            capturable_states: 123,
            basin_sizes: vec![100, 123],
            fig4: vec![Fig4Row {
                case: "Case 1".into(),
                figure: "fig4a_case1".into(),
                description: "d".into(),
                grid_index: [1, 2, 3, 4],
                state: StatePoint {
                    r_cp_m: 0.0644,
                    theta_cp_deg: 72.4,
                    r_sw_m: 0.09,
                    theta_sw_deg: 69.0,
                },
                state_level: 1,
                region_sizes: [(1, 3), (2, 4), (10, 1)].into_iter().collect(),
                region_total: 8,
                region_inputs: 50,
            }],
            fig5: vec![Fig5Row {
                figure: "fig5c_tau0.52".into(),
                tau_s: 0.52,
                radii_m: vec![0.05121, 0.0518, 0.05190, 0.0519],
                r_inf_m: 0.05194,
                icp: polar(0.064, 72.0),
                icp_at_touchdown: PolarPoint {
                    r_m: 0.50951,
                    theta_deg: 72.2,
                    x_m: 0.0,
                    y_m: 0.0,
                },
                claimed_steps: None,
                region_sizes: LevelCounts::new(),
                region_total: 0,
            }],
            basin: Some(BasinMap {
                figure: "basin_case1_swing".into(),
                swing_index: [0, 7],
                swing: polar(0.09, 69.0),
                states_per_level: [(1, 58), (2, 29)].into_iter().collect(),
                not_capturable: 349,
            }),
            comparison: TimedComparison {
                comparison: Comparison {
                    grid: 6,
                    zero_step: "disk".into(),
                    population: Population::Basin,
                    reference: Reference::Icp,
                    refine: 1,
                    states: 123,
                    methods: vec![MethodReport {
                        method: "omnicap nearest-grid".into(),
                        kind: MethodKind::Omnicap,
                        lookup: Some(Lookup::NearestGrid),
                        tau_s: None,
                        no_claim: 0,
                        total: counts,
                        per_n: vec![PerN { n: 1, counts }],
                    }],
                },
                elapsed_s: 2.061,
            },
            off_grid: OffGrid {
                exact: lookup(
                    1000,
                    0.5,
                    500,
                    0.25,
                    700,
                    PushOutcome {
                        captured: true,
                        failure: None,
                        steps: 2,
                    },
                ),
                nearest_grid: lookup(
                    1500,
                    0.75,
                    250,
                    0.125,
                    300,
                    PushOutcome {
                        captured: false,
                        failure: Some(PushFailure::Fell),
                        steps: 1,
                    },
                ),
            },
            files: vec!["fig4a_case1.png".into(), "fig4a_case1.svg".into()],
            skipped: vec![
                Skipped {
                    figure: "fig4c_case3".into(),
                    case: Some("Case 3".into()),
                    reason: "not found".into(),
                },
                Skipped {
                    figure: "fig5x".into(),
                    case: None,
                    reason: "no Case 1".into(),
                },
            ],
            elapsed_s: 5.0,
        }
    }

    /// Every number of the markdown comes from a typed field: the whole text
    /// of a hand-built report, with no `-` or `null` standing in for a value.
    #[test]
    fn markdown_of_a_hand_built_report() {
        let md = sample_report().to_markdown();
        let expected = "# omnicap: the paper's case studies\n\n\
Configuration `robot-x`, M = 6, zero-step set `disk`; 123 capturable grid states. Regenerate with `omnicap figures --out DIR`.\n\n\
## Fig. 4: capture regions of three states\n\n\
The states are searched in the solved basin (crate `omnicap-study`, module `cases`): Case 1 and Case 2 share the ICP (on the swing-foot side, 0 < theta_cp < 180 deg); Case 1's swing foot is the swing grid point nearest the ICP, Case 2's the farthest with a non-empty region; the ICP maximises |U(Case 1)| - |U(Case 2)| among those whose Case 1 region has a 1-step part and two or more levels. Case 3 is the state with the ICP outside the support foot on the opposite side (180 < theta_cp < 360 deg) whose region has only 2-step inputs, with the largest r_cp (ties: the most lateral ICP, the larger region, the lower grid index). Region sizes count the grid inputs U_grid by their level L(x, u).\n\n\
| case | figure | r_cp [m] | theta_cp [deg] | r_sw [m] | theta_sw [deg] | N(x) | region sizes | total |\n\
|---|---|---:|---:|---:|---:|---:|---|---:|\n\
| Case 1 | fig4a_case1 | 0.064 | 72 | 0.0900 | 69 | 1 | 1-step: 3, 2-step: 4, 10-step: 1 | 8 |\n\
\n## Fig. 5: conventional capture regions (eq. 29) at Case 1's ICP\n\n\
Region sizes count the grid inputs (all admissible) within r_{N-1} of the ICP at touchdown.\n\n\
| figure | tau_s [s] | r_1 | r_2 | r_3 | r_4 | r_inf [m] | ICP at touchdown (r [m], theta [deg]) | claimed N | region sizes | total |\n\
|---|---:|---:|---:|---:|---:|---:|---|---:|---|---:|\n\
| fig5c_tau0.52 | 0.52 | 0.0512 | 0.0518 | 0.0519 | 0.0519 | 0.0519 | (0.5095, 72) | none | none | 0 |\n\
\n## Basin map\n\n\
`basin_case1_swing`: the stored level N over (r_cp, theta_cp) with the swing foot at Case 1's grid point (0.0900 m, 69 deg): 1 steps: 58, 2 steps: 29; not capturable: 349.\n\
\n## Do the claims \"N steps suffice\" hold?\n\n\
Start states: 123 grid states (basin). Each method's claim at a start state is checked by rolling the steps it implies forward with the exact step map (eqs. 7-17) from the exact state, P0 tested on the exact image, never through the grid. omnicap: the controller decides at every step at the current exact state (reference landing: the current icp); `nearest-grid` is the paper's eq. 28. Conventional: the claim is the smallest N with an admissible landing within r_(N-1) of the ICP at touchdown after tau_s; every step lands on the admissible point nearest that predicted ICP and takes the true duration of eq. 7. A claim holds when P0 is reached within N steps. (2.06 s)\n\n\
| method | claimed N | claims made | hold | fail | hold % | held early | failed: out of fan | no claim |\n\
|---|---:|---:|---:|---:|---:|---:|---:|---:|\n\
| omnicap nearest-grid | 1 | 10 | 9 | 1 | 90.0 | 2 | 0 |  |\n\
| **omnicap nearest-grid** | all | 10 | 9 | 1 | 90.0 | 2 | 0 | 0 |\n\
\n*held early*: P0 reached in fewer steps than claimed. *failed: out of fan*: a step outside the admissible landing fan (eq. 19). *no claim*: start states at which the method claims no finite N. A claim that is neither held nor out of fan ran out of steps.\n\
\n### Grid-point starts favour nearest-grid lookup\n\n\
Every start state above is a grid state, where nearest-grid lookup (eq. 28) is exact on the first step: there it holds 90.0 % of its claims. Off the grid, from the prediction check (`omnicap predict-check`: 2000 random capturable states, seed 1, undisturbed runs in the simulator):\n\n\
| lookup | prediction agrees | falls | not captured, any reason (states) |\n\
|---|---:|---:|---:|\n\
| omnicap exact | 50.0 % | 25.0 % | 700 |\n\
| omnicap nearest-grid | 75.0 % | 12.5 % | 300 |\n\n\
On the paper's own Fig. 6 push (`omnicap simulate`), nearest-grid lookup falls after 1 step while exact lookup recovers in 2 steps.\n\
\n## Skipped\n\n\
On this basin (M = 6) no grid state meets some of the case criteria, so these figures are not drawn (a finer grid, e.g. the preset's M = 20, has them):\n\n\
- `fig4c_case3`: not found\n\
- `fig5x`: no Case 1\n\
\n## Files\n\n\
- `fig4a_case1.png`\n\
- `fig4a_case1.svg`\n";
        assert_eq!(md, expected);
    }

    /// What Case 1 gates (Fig. 5, the basin map) and what the comparison
    /// gates (the off-grid paragraph) are said to be missing, not printed
    /// with placeholders.
    #[test]
    fn markdown_of_a_report_without_case_1() {
        let mut r = sample_report();
        r.fig5.clear();
        r.basin = None;
        r.comparison.comparison.methods.clear();
        r.skipped.clear();
        r.config = None;
        let md = r.to_markdown();
        assert!(md.contains("Configuration `robot`, M = 6,"));
        assert!(md.contains(
            "|---|---:|---:|---:|---:|---:|---:|---|---:|---|---:|\n(not drawn: see *Skipped* below)\n"
        ));
        assert!(md.contains("\n## Basin map\n\n(not drawn: see *Skipped* below)\n"));
        assert!(!md.contains("Grid-point starts"));
        assert!(!md.contains("## Skipped"));
        assert!(md.ends_with("\n## Files\n\n- `fig4a_case1.png`\n- `fig4a_case1.svg`\n"));
    }

    /// The keys of `report.json` are those the CLI wrote before the report
    /// was typed (the CLI test compares whole files of real runs).
    #[test]
    fn json_keys_are_the_report_json_keys() {
        let v = serde_json::to_value(sample_report()).unwrap();
        let keys = |v: &serde_json::Value| -> Vec<String> {
            v.as_object().unwrap().keys().cloned().collect()
        };
        assert_eq!(
            keys(&v),
            [
                "basin",
                "basin_sizes",
                "capturable_states",
                "comparison",
                "config",
                "fig4",
                "fig5",
                "files",
                "grid",
                "off_grid",
                "seconds",
                "skipped",
                "zero_step"
            ]
        );
        assert_eq!(
            keys(&v["fig4"][0]),
            [
                "case",
                "description",
                "figure",
                "grid_index",
                "region_inputs",
                "region_sizes",
                "region_total",
                "state",
                "state_level"
            ]
        );
        assert_eq!(
            keys(&v["fig5"][0]),
            [
                "claimed_steps",
                "figure",
                "icp",
                "icp_at_touchdown",
                "r_inf",
                "radii",
                "region_sizes",
                "region_total",
                "tau_s"
            ]
        );
        assert_eq!(v["fig5"][0]["claimed_steps"], serde_json::Value::Null);
        assert_eq!(v["fig4"][0]["region_sizes"]["10"], 1);
        assert_eq!(
            keys(&v["fig4"][0]["state"]),
            ["r_cp_m", "r_sw_m", "theta_cp_deg", "theta_sw_deg"]
        );
        assert_eq!(
            keys(&v["basin"]["swing"]),
            ["r_m", "theta_deg", "x_m", "y_m"]
        );
        assert_eq!(v["comparison"]["seconds"], 2.061);
        assert_eq!(v["comparison"]["states"], 123);
        assert_eq!(
            v["off_grid"]["nearest_grid"]["fig6_push"]["failure"],
            "fell"
        );
        assert_eq!(
            keys(&v["off_grid"]["exact"]["prediction_check"]),
            [
                "agree",
                "agreement",
                "fell",
                "fell_fraction",
                "not_captured",
                "samples",
                "seed"
            ]
        );
        // only Fig. 4 skips name their case
        assert_eq!(keys(&v["skipped"][0]), ["case", "figure", "reason"]);
        assert_eq!(keys(&v["skipped"][1]), ["figure", "reason"]);
        // and the report reads back
        let back: FiguresReport = serde_json::from_value(v).unwrap();
        assert_eq!(back, sample_report());
    }
}
