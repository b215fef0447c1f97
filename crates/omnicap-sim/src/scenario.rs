//! Scenarios: an initial posture, the footstep planner's nominal footholds,
//! impulses and simulation settings, from TOML files or built in (`fig6`).
//!
//! Units are in the field names: `_m` metres, `_mps` metres per second,
//! `_s` seconds, `_n` newtons, `_kg` kilograms; points are `[x, y]` in world
//! coordinates. Unknown keys are rejected. Example (the built-in `fig6`):
//!
//! ```toml
//! name = "fig6"
//! description = "Paper Fig. 6: push to the side opposite the swing foot"
//!
//! [initial]
//! support = "right"              # "right" or "left"
//! support_foot_m = [0.0, 0.0]
//! swing_foot_m = [0.0, 0.10]     # lifted, at rest
//! com_m = [0.0, 0.0]             # default: above the support foot
//! com_velocity_mps = [0.0, 0.0]  # default: at rest
//!
//! [nominal]                      # reference footholds (default: initial feet)
//! left_m = [0.0, 0.10]
//! right_m = [0.0, 0.0]
//!
//! [[impulse]]                    # force for a duration on a mass ...
//! time_s = 0.0
//! force_n = [-650.0, -350.0]
//! duration_s = 0.001
//! mass_kg = 2.498
//! # ... or directly: delta_velocity_mps = [-0.26, -0.14]
//!
//! [sim]                          # all optional, see SimOptions
//! control_period_s = 0.001
//! duration_s = 5.0
//! max_steps = 10
//! settle_s = 0.3
//! fall_icp_m = 0.5
//! replan_tolerance_m = 1e-6
//! ```

use omnicap_control::Side;
use serde::{Deserialize, Deserializer};

use crate::sim::{Impulse, InitialState, SimOptions};
use crate::{Result, SimError};

/// A point `[x, y]`: exactly two numbers (TOML arrays with more elements
/// are rejected rather than cut to two).
fn xy<'de, D: Deserializer<'de>>(d: D) -> std::result::Result<[f64; 2], D::Error> {
    let v = Vec::<f64>::deserialize(d)?;
    match v.as_slice() {
        [x, y] => Ok([*x, *y]),
        _ => Err(serde::de::Error::invalid_length(
            v.len(),
            &"a point [x, y] of exactly two numbers",
        )),
    }
}

/// An optional point `[x, y]` (see [`xy`]).
fn opt_xy<'de, D: Deserializer<'de>>(d: D) -> std::result::Result<Option<[f64; 2]>, D::Error> {
    #[derive(Deserialize)]
    struct P(#[serde(deserialize_with = "xy")] [f64; 2]);
    Ok(Option::<P>::deserialize(d)?.map(|p| p.0))
}

/// The file form of a scenario.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Name for reports.
    #[serde(default)]
    pub name: Option<String>,
    /// Free text.
    #[serde(default)]
    pub description: Option<String>,
    /// The posture at t = 0.
    pub initial: InitialFile,
    /// Reference footholds.
    #[serde(default)]
    pub nominal: NominalFile,
    /// Impulses.
    #[serde(default)]
    pub impulse: Vec<ImpulseFile>,
    /// Simulation settings.
    #[serde(default)]
    pub sim: SimOptions,
}

/// `[initial]`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialFile {
    /// `"right"` or `"left"`.
    pub support: Side,
    /// Support foot centre, m.
    #[serde(deserialize_with = "xy")]
    pub support_foot_m: [f64; 2],
    /// Swing foot position (lifted, at rest), m.
    #[serde(deserialize_with = "xy")]
    pub swing_foot_m: [f64; 2],
    /// CoM position, m (default: the support foot centre).
    #[serde(default, deserialize_with = "opt_xy")]
    pub com_m: Option<[f64; 2]>,
    /// CoM velocity, m/s (default: at rest).
    #[serde(default, deserialize_with = "opt_xy")]
    pub com_velocity_mps: Option<[f64; 2]>,
}

/// `[nominal]`.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NominalFile {
    /// Left foot reference foothold, m (default: its initial position).
    #[serde(default, deserialize_with = "opt_xy")]
    pub left_m: Option<[f64; 2]>,
    /// Right foot reference foothold, m (default: its initial position).
    #[serde(default, deserialize_with = "opt_xy")]
    pub right_m: Option<[f64; 2]>,
}

/// `[[impulse]]`: either `delta_velocity_mps`, or `force_n`, `duration_s` and `mass_kg`.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImpulseFile {
    /// When, s.
    pub time_s: f64,
    /// CoM velocity change, m/s.
    #[serde(default, deserialize_with = "opt_xy")]
    pub delta_velocity_mps: Option<[f64; 2]>,
    /// Force, N.
    #[serde(default, deserialize_with = "opt_xy")]
    pub force_n: Option<[f64; 2]>,
    /// How long the force acts, s.
    #[serde(default)]
    pub duration_s: Option<f64>,
    /// Robot mass, kg.
    #[serde(default)]
    pub mass_kg: Option<f64>,
}

/// A checked scenario.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Scenario {
    /// Name.
    pub name: String,
    /// Free text.
    pub description: String,
    /// Posture at t = 0 and nominal footholds.
    pub initial: InitialState,
    /// Impulses, sorted by time.
    pub impulses: Vec<Impulse>,
    /// Simulation settings.
    pub sim: SimOptions,
}

/// Names of the built-in scenarios.
pub const BUILTIN_SCENARIOS: &[&str] = &["fig6", "fig6-mirrored"];

/// Mass of the paper's robot, kg (Sec. VI-C).
pub const FIG6_MASS_KG: f64 = 2.498;

impl Scenario {
    /// The paper's Fig. 6 (model.md section 9).
    pub fn fig6() -> Self {
        Scenario {
            name: "fig6".into(),
            description: "Paper Fig. 6: standing on the right foot, pushed by (-650, -350) N for 1 ms (2.498 kg)".into(),
            initial: InitialState::fig6(),
            impulses: vec![Impulse::from_force(0.0, [-650.0, -350.0], 1e-3, FIG6_MASS_KG)],
            sim: SimOptions::default(),
        }
    }

    /// A built-in scenario by name.
    pub fn builtin(name: &str) -> Option<Self> {
        match name {
            "fig6" => Some(Self::fig6()),
            "fig6-mirrored" => {
                let mut s = Self::fig6().mirrored();
                s.name = "fig6-mirrored".into();
                Some(s)
            }
            _ => None,
        }
    }

    /// The mirror image in the x axis (left and right swapped).
    pub fn mirrored(&self) -> Self {
        Scenario {
            name: format!("{}-mirrored", self.name),
            description: format!("{} (mirrored)", self.description),
            initial: self.initial.mirrored(),
            impulses: self.impulses.iter().map(Impulse::mirrored).collect(),
            sim: self.sim,
        }
    }

    /// Parses and checks a scenario file's text.
    pub fn from_toml(text: &str) -> Result<Self> {
        let file: ScenarioFile =
            toml::from_str(text).map_err(|e| SimError::Parse(e.to_string()))?;
        Self::from_file(file)
    }

    /// Checks a parsed scenario file.
    pub fn from_file(f: ScenarioFile) -> Result<Self> {
        let i = &f.initial;
        let (left, right) = match i.support {
            Side::Right => (i.swing_foot_m, i.support_foot_m),
            Side::Left => (i.support_foot_m, i.swing_foot_m),
        };
        let initial = InitialState {
            com_world: i.com_m.unwrap_or(i.support_foot_m),
            com_vel_world: i.com_velocity_mps.unwrap_or([0.0, 0.0]),
            support_side: i.support,
            support_world: i.support_foot_m,
            swing_world: i.swing_foot_m,
            nominal_left: f.nominal.left_m.unwrap_or(left),
            nominal_right: f.nominal.right_m.unwrap_or(right),
        };
        let mut impulses = Vec::with_capacity(f.impulse.len());
        for (k, imp) in f.impulse.iter().enumerate() {
            let field = |name: &str| format!("impulse[{k}].{name}");
            if !(imp.time_s.is_finite() && imp.time_s >= 0.0) {
                return Err(SimError::invalid(
                    field("time_s"),
                    format!("must be finite and >= 0, got {}", imp.time_s),
                ));
            }
            if imp.time_s >= f.sim.duration_s {
                return Err(SimError::invalid(
                    field("time_s"),
                    format!(
                        "{} s is not before the end of the run (sim.duration_s = {} s): the impulse would never act",
                        imp.time_s, f.sim.duration_s
                    ),
                ));
            }
            let dv = match (
                imp.delta_velocity_mps,
                imp.force_n,
                imp.duration_s,
                imp.mass_kg,
            ) {
                (Some(dv), None, None, None) => dv,
                (None, Some(force), Some(d), Some(m)) => {
                    if !(d.is_finite() && d > 0.0) {
                        return Err(SimError::invalid(
                            field("duration_s"),
                            format!("must be finite and > 0, got {d}"),
                        ));
                    }
                    if !(m.is_finite() && m > 0.0) {
                        return Err(SimError::invalid(
                            field("mass_kg"),
                            format!("must be finite and > 0, got {m}"),
                        ));
                    }
                    Impulse::from_force(imp.time_s, force, d, m).delta_velocity_mps
                }
                _ => {
                    return Err(SimError::invalid(
                        field("delta_velocity_mps"),
                        "give either delta_velocity_mps, or all of force_n, duration_s and mass_kg",
                    ));
                }
            };
            if !dv.iter().all(|v| v.is_finite()) {
                return Err(SimError::invalid(
                    field("delta_velocity_mps"),
                    "must be finite",
                ));
            }
            impulses.push(Impulse {
                time_s: imp.time_s,
                delta_velocity_mps: dv,
            });
        }
        impulses.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        f.sim.validate()?;
        let s = Scenario {
            name: f.name.unwrap_or_else(|| "scenario".into()),
            description: f.description.unwrap_or_default(),
            initial,
            impulses,
            sim: f.sim,
        };
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn fig6_impulse() {
        let s = Scenario::fig6();
        let dv = s.impulses[0].delta_velocity_mps;
        assert!(
            (dv[0] + 0.260_208).abs() < 1e-5 && (dv[1] + 0.140_112).abs() < 1e-5,
            "{dv:?}"
        );
    }

    #[test]
    fn doc_example_parses_to_fig6() {
        let text = "
name = \"fig6\"
description = \"Paper Fig. 6: standing on the right foot, pushed by (-650, -350) N for 1 ms (2.498 kg)\"
[initial]
support = \"right\"
support_foot_m = [0.0, 0.0]
swing_foot_m = [0.0, 0.10]
[nominal]
left_m = [0.0, 0.10]
[[impulse]]
time_s = 0.0
force_n = [-650.0, -350.0]
duration_s = 0.001
mass_kg = 2.498
";
        assert_eq!(Scenario::from_toml(text).unwrap(), Scenario::fig6());
    }

    const HEAD: &str = "[initial]\nsupport = \"right\"\n";

    #[test]
    fn points_with_extra_elements_are_rejected() {
        for (key, section) in [
            ("support_foot_m", "initial"),
            ("swing_foot_m", "initial"),
            ("com_m", "initial"),
            ("com_velocity_mps", "initial"),
        ] {
            let mut text = String::from(HEAD);
            for k in ["support_foot_m", "swing_foot_m"] {
                if k != key {
                    text.push_str(&format!("{k} = [0.0, 0.1]\n"));
                }
            }
            text.push_str(&format!("{key} = [0, 0, 5]\n"));
            let e = Scenario::from_toml(&text).unwrap_err().to_string();
            assert!(
                e.contains(key) && e.contains("two numbers"),
                "{section}.{key}: {e}"
            );
        }
        let base = "[initial]\nsupport = \"right\"\nsupport_foot_m = [0.0, 0.0]\nswing_foot_m = [0.0, 0.1]\n";
        for extra in [
            "[nominal]\nleft_m = [0.0, 0.1, 0.0]\n",
            "[[impulse]]\ntime_s = 0.0\ndelta_velocity_mps = [1.0]\n",
            "[[impulse]]\ntime_s = 0.0\nforce_n = [1.0, 2.0, 3.0]\nduration_s = 0.1\nmass_kg = 1.0\n",
        ] {
            let e = Scenario::from_toml(&format!("{base}{extra}"))
                .unwrap_err()
                .to_string();
            assert!(e.contains("two numbers"), "{extra}: {e}");
        }
        let ok = format!("{base}[nominal]\nleft_m = [0.0, 0.1]\n");
        assert!(Scenario::from_toml(&ok).is_ok());
    }

    #[test]
    fn impulses_after_the_end_are_rejected() {
        let text = "[initial]\nsupport = \"right\"\nsupport_foot_m = [0.0, 0.0]\nswing_foot_m = [0.0, 0.1]\n[[impulse]]\ntime_s = 9.0\ndelta_velocity_mps = [0.1, 0.0]\n[sim]\nduration_s = 2.0\n";
        let e = Scenario::from_toml(text).unwrap_err().to_string();
        assert!(
            e.contains("impulse[0].time_s") && e.contains("never act"),
            "{e}"
        );
    }

    #[test]
    fn errors_name_the_field() {
        let bad = "[initial]\nsupport = \"right\"\nsupport_foot_m = [0.0, 0.0]\nswing_foot_m = [0.0, 0.1]\nfoo = 1\n";
        let e = Scenario::from_toml(bad).unwrap_err().to_string();
        assert!(e.contains("foo"), "{e}");
        let bad = "[initial]\nsupport = \"right\"\nsupport_foot_m = [0.0, 0.0]\nswing_foot_m = [0.0, 0.1]\n[[impulse]]\ntime_s = 0.0\nforce_n = [1.0, 0.0]\n";
        let e = Scenario::from_toml(bad).unwrap_err().to_string();
        assert!(e.contains("impulse[0]"), "{e}");
        let bad = "[initial]\nsupport = \"right\"\nsupport_foot_m = [0.0, 0.0]\nswing_foot_m = [0.0, 0.1]\n[sim]\ncontrol_period_s = -1.0\n";
        let e = Scenario::from_toml(bad).unwrap_err().to_string();
        assert!(e.contains("control_period_s"), "{e}");
    }
}
