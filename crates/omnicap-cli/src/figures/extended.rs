//! The models the extended-model figures compare (model.md section 10, E5): the
//! paper's, the capsule P0, E1 (CoP choices), E2 (double support) and
//! E1 + E2, and the sole rectangle of model.md section 11 (`sole[:LxW]`),
//! each derived from one base configuration (its robot, domain and grid).

use std::fmt;
use std::str::FromStr;

use anyhow::Result;
use omnicap_core::{Config, Problem, ZeroStep};

/// E1's CoP grid when `cop` is given without one (model.md section 10, E5: R = 2, K = 8).
pub const DEFAULT_COP: (u32, u32) = (2, 8);
/// E2's double-support time when `ds` is given without one (E5: 0.05 s).
pub const DEFAULT_DOUBLE_SUPPORT_S: f64 = 0.05;
/// The sole of `sole` when the base configuration has none: the MuJoCo
/// humanoid's, m (feet.md F5's first row).
pub const DEFAULT_SOLE_M: [f64; 2] = [0.10, 0.08];
/// The models of `plot basin-growth` by default.
pub const DEFAULT_GROWTH_MODELS: &str = "paper,capsule,cop,ds,cop+ds";

/// One model: `paper`, `capsule`, or `+`-joined parts `cop[:RxK]`,
/// `ds[:SECONDS]`, `capsule` and `sole[:LxW]` (e.g. `cop:3x12+ds:0.1`,
/// `sole:0.127x0.078+capsule`). `ds` implies the capsule P0 (E2 needs it);
/// without `ds` or `capsule` the P0 is the paper's disk. Without `sole`
/// the foot is the paper's disk: the base's, or, for a base with
/// `[robot.sole]`, that sole's inscribed disk (w = min(L, W) / 2, the
/// grid's length scale); `sole` alone is the base's sole, else
/// [`DEFAULT_SOLE_M`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelSpec {
    /// E1: CoP rings R and directions K (`None`: the paper's CoP).
    pub cop: Option<(u32, u32)>,
    /// E2: T_ds, s (`None`: no double support).
    pub double_support_s: Option<f64>,
    /// The capsule P0 without E2 (E2 implies it and keeps this false, so
    /// that each model has one spelling).
    pub capsule: bool,
    /// The sole rectangle `[L, W]`, m (`None`: the disk; `Some(None)`:
    /// `sole` without a size, the base's sole or [`DEFAULT_SOLE_M`], which
    /// [`ModelSpec::resolve`] fills in).
    pub sole: Option<Option<[f64; 2]>>,
}

impl ModelSpec {
    /// The paper's model.
    pub const PAPER: ModelSpec = ModelSpec {
        cop: None,
        double_support_s: None,
        capsule: false,
        sole: None,
    };

    /// The model a configuration uses.
    pub fn of(config: &Config) -> Self {
        let cop = config.analysis.cop;
        let t = config.robot.double_support_s;
        ModelSpec {
            cop: (!cop.is_paper()).then_some((cop.rings, cop.directions)),
            double_support_s: (t != 0.0).then_some(t),
            // E2 implies the capsule: one spelling per model
            capsule: config.analysis.zero_step == ZeroStep::Capsule && t == 0.0,
            sole: config.robot.sole.map(|s| Some([s.length_m, s.width_m])),
        }
    }

    /// This model with `sole` given a size: the base's sole, else
    /// [`DEFAULT_SOLE_M`] (so that equal models compare equal).
    pub fn resolve(&self, base: &Config) -> Self {
        let mut spec = *self;
        if spec.sole == Some(None) {
            let sole = base.robot.sole.map(|s| [s.length_m, s.width_m]);
            spec.sole = Some(Some(sole.unwrap_or(DEFAULT_SOLE_M)));
        }
        spec
    }

    /// `base` with this model's P0, CoP choices and double support (robot,
    /// domain and grid kept), validated.
    pub fn apply(&self, base: &Config) -> Result<Config> {
        let mut c = base.clone();
        c.analysis.zero_step = if self.capsule || self.double_support_s.is_some() {
            ZeroStep::Capsule
        } else {
            ZeroStep::Disk
        };
        let (r, k) = self.cop.unwrap_or((1, 1));
        c.analysis.cop.rings = r;
        c.analysis.cop.directions = k;
        c.robot.double_support_s = self.double_support_s.unwrap_or(0.0);
        match self.resolve(base).sole {
            Some(Some([length_m, width_m])) => {
                c.robot.set_sole(length_m, width_m);
            }
            _ => {
                if let Some(s) = c.robot.sole.take() {
                    c.robot.foot_radius_m = 0.5 * s.length_m.min(s.width_m);
                }
            }
        }
        Problem::new(&c).map_err(|e| {
            anyhow::anyhow!("model {self}: {}", omnicap_core::error::display_chain(&e))
        })?;
        Ok(c)
    }

    /// The label of figures and reports, e.g. `paper`, `capsule P0`,
    /// `E1 (R = 2, K = 8)`, `E2 (0.05 s double support)`, `E1 + E2 (...)`,
    /// `sole 0.10 x 0.08 m`, `capsule P0, sole 0.10 x 0.08 m`.
    pub fn label(&self) -> String {
        let model = self.disk_label();
        match self.sole {
            None => model,
            Some(sole) => {
                let sole = match sole {
                    Some([l, w]) => format!("sole {} x {} m", metres(l), metres(w)),
                    None => "sole".into(),
                };
                if model == "paper" {
                    sole
                } else {
                    format!("{model}, {sole}")
                }
            }
        }
    }

    /// [`ModelSpec::label`] without the sole.
    fn disk_label(&self) -> String {
        let capsule = self.capsule || self.double_support_s.is_some();
        match (self.cop, self.double_support_s) {
            (None, None) if capsule => "capsule P0".into(),
            (None, None) => "paper".into(),
            (Some((r, k)), None) => format!(
                "E1 (R = {r}, K = {k}){}",
                if capsule { ", capsule P0" } else { "" }
            ),
            (None, Some(t)) => format!("E2 ({t} s double support)"),
            (Some((r, k)), Some(t)) => format!("E1 + E2 (R = {r}, K = {k}, {t} s)"),
        }
    }
}

/// A length with two decimals (`0.10`), or all it needs (`0.127`).
pub fn metres(v: f64) -> String {
    let two = format!("{v:.2}");
    if two.parse::<f64>() == Ok(v) {
        two
    } else {
        format!("{v}")
    }
}

/// The command-line form, which [`FromStr`] reads back.
impl fmt::Display for ModelSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut parts = Vec::new();
        if let Some((r, k)) = self.cop {
            parts.push(format!("cop:{r}x{k}"));
        }
        if let Some(t) = self.double_support_s {
            parts.push(format!("ds:{t}"));
        } else if self.capsule {
            parts.push("capsule".into());
        }
        match self.sole {
            Some(Some([l, w])) => parts.push(format!("sole:{l}x{w}")),
            Some(None) => parts.push("sole".into()),
            None => {}
        }
        if parts.is_empty() {
            parts.push("paper".into());
        }
        f.write_str(&parts.join("+"))
    }
}

impl FromStr for ModelSpec {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let s = s.trim();
        if s == "paper" {
            return Ok(ModelSpec::PAPER);
        }
        let mut spec = ModelSpec::PAPER;
        let bad = |part: &str, why: &str| {
            format!(
                "model {s:?}: {part:?} {why} (models: paper, capsule, cop[:RxK], ds[:SECONDS], sole[:LxW], joined by +, e.g. cop:2x8+ds:0.05)"
            )
        };
        for part in s.split('+').map(str::trim) {
            let (name, value) = match part.split_once(':') {
                Some((n, v)) => (n.trim(), Some(v.trim())),
                None => (part, None),
            };
            match (name, value) {
                ("cop", v) if spec.cop.is_none() => {
                    spec.cop = Some(match v {
                        None => DEFAULT_COP,
                        Some(v) => {
                            let (r, k) = v
                                .split_once(['x', 'X'])
                                .ok_or_else(|| bad(part, "needs RxK, e.g. cop:2x8"))?;
                            let n = |t: &str| {
                                t.trim()
                                    .parse::<u32>()
                                    .map_err(|e| bad(part, &format!("has a bad count {t:?}: {e}")))
                            };
                            (n(r)?, n(k)?)
                        }
                    });
                }
                ("ds", v) if spec.double_support_s.is_none() => {
                    let t = match v {
                        None => DEFAULT_DOUBLE_SUPPORT_S,
                        Some(v) => v
                            .parse::<f64>()
                            .map_err(|e| bad(part, &format!("has a bad time: {e}")))?,
                    };
                    if !(t.is_finite() && t > 0.0) {
                        return Err(bad(part, "needs a time > 0 s"));
                    }
                    spec.double_support_s = Some(t);
                }
                ("capsule", None) if !spec.capsule => spec.capsule = true,
                ("sole", v) if spec.sole.is_none() => {
                    spec.sole = Some(match v {
                        None => None,
                        Some(v) => {
                            let (l, w) = v
                                .split_once(['x', 'X'])
                                .ok_or_else(|| bad(part, "needs LxW in m, e.g. sole:0.10x0.08"))?;
                            let n = |t: &str| {
                                let x = t.trim().parse::<f64>().map_err(|e| {
                                    bad(part, &format!("has a bad length {t:?}: {e}"))
                                })?;
                                if x.is_finite() && x > 0.0 {
                                    Ok(x)
                                } else {
                                    Err(bad(part, "needs lengths > 0 m"))
                                }
                            };
                            Some([n(l)?, n(w)?])
                        }
                    });
                }
                ("cop" | "ds" | "capsule" | "sole", _) => return Err(bad(part, "is given twice")),
                _ => return Err(bad(part, "is not a model part")),
            }
        }
        if spec.double_support_s.is_some() {
            spec.capsule = false;
        }
        Ok(spec)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_parse_print_and_apply() {
        let paper: ModelSpec = "paper".parse().unwrap();
        assert_eq!(paper, ModelSpec::PAPER);
        let cop: ModelSpec = "cop".parse().unwrap();
        assert_eq!(cop.cop, Some(DEFAULT_COP));
        assert_eq!(cop.to_string(), "cop:2x8");
        let both: ModelSpec = "cop:3x4+ds:0.1".parse().unwrap();
        assert_eq!((both.cop, both.double_support_s), (Some((3, 4)), Some(0.1)));
        assert_eq!(both.to_string().parse::<ModelSpec>().unwrap(), both);
        assert_eq!(
            "ds".parse::<ModelSpec>().unwrap().double_support_s,
            Some(0.05)
        );
        let caps: ModelSpec = "capsule".parse().unwrap();
        assert_eq!(caps.label(), "capsule P0");
        for bad in [
            "", "cop:2", "cop:2x", "ds:-1", "ds:0", "cop+cop", "ankle", "paper+ds", "ds:nan",
        ] {
            assert!(bad.parse::<ModelSpec>().is_err(), "{bad:?}");
        }
        let mut base = Config::nao_paper();
        base.analysis.grid = 6;
        let c = both.apply(&base).unwrap();
        assert_eq!(c.analysis.zero_step, ZeroStep::Capsule);
        assert_eq!((c.analysis.cop.rings, c.analysis.cop.directions), (3, 4));
        assert_eq!(c.robot.double_support_s, 0.1);
        assert_eq!(c.analysis.grid, 6);
        assert_eq!(ModelSpec::of(&c), both);
        // the paper's model of an extended base is the base's robot, paper options
        let p = ModelSpec::PAPER.apply(&c).unwrap();
        assert!(p.is_paper_model() && p.analysis.zero_step == ZeroStep::Disk);
        assert_eq!(ModelSpec::of(&p), ModelSpec::PAPER);
        // the core's validation names the field
        // the sole: its own size, the base's, the default; the disk rows of a
        // sole base take its inscribed disk
        let sole: ModelSpec = "sole:0.127x0.078".parse().unwrap();
        assert_eq!(sole.sole, Some(Some([0.127, 0.078])));
        assert_eq!(sole.to_string(), "sole:0.127x0.078");
        assert_eq!(sole.label(), "sole 0.127 x 0.078 m");
        let c = sole.apply(&base).unwrap();
        assert_eq!(c.robot.foot_radius_m, 0.0);
        assert_eq!(
            c.robot.sole.map(|s| (s.length_m, s.width_m)),
            Some((0.127, 0.078))
        );
        assert_eq!(ModelSpec::of(&c), sole);
        let plain: ModelSpec = "sole".parse().unwrap();
        assert_eq!(plain.to_string().parse::<ModelSpec>().unwrap(), plain);
        assert_eq!(plain.resolve(&base).sole, Some(Some(DEFAULT_SOLE_M)));
        assert_eq!(plain.resolve(&base).label(), "sole 0.10 x 0.08 m");
        assert_eq!(plain.resolve(&c), sole);
        let p = ModelSpec::PAPER.apply(&c).unwrap();
        assert_eq!((p.robot.sole, p.robot.foot_radius_m), (None, 0.039));
        let caps_sole: ModelSpec = "capsule+sole:0.1x0.08".parse().unwrap();
        assert_eq!(caps_sole.label(), "capsule P0, sole 0.10 x 0.08 m");
        assert_eq!(
            caps_sole.apply(&base).unwrap().analysis.zero_step,
            ZeroStep::Capsule
        );
        for bad in [
            "sole:0.1",
            "sole:0x0.08",
            "sole:-1x1",
            "sole+sole",
            "sole:nanx1",
        ] {
            assert!(bad.parse::<ModelSpec>().is_err(), "{bad:?}");
        }
        // E1 and E2 with a sole (model.md section 11.1): the choices on the
        // rectangle, the double support in the soles' hull
        let cop_sole: ModelSpec = "cop+sole".parse().unwrap();
        let c = cop_sole.apply(&base).unwrap();
        assert_eq!(
            (c.analysis.cop.rings, c.analysis.cop.directions),
            DEFAULT_COP
        );
        assert_eq!(c.robot.sole.map(|s| s.length_m), Some(DEFAULT_SOLE_M[0]));
        assert_eq!(cop_sole.label(), "E1 (R = 2, K = 8), sole");
        assert_eq!(ModelSpec::of(&c), cop_sole.resolve(&base));
        let c = "ds+sole"
            .parse::<ModelSpec>()
            .unwrap()
            .apply(&base)
            .unwrap();
        assert_eq!(c.analysis.zero_step, ZeroStep::Capsule);
        assert_eq!(c.robot.double_support_s, DEFAULT_DOUBLE_SUPPORT_S);
        assert!(c.robot.sole.is_some());
        let e = "cop:0x8"
            .parse::<ModelSpec>()
            .unwrap()
            .apply(&base)
            .unwrap_err();
        assert!(e.to_string().contains("analysis.cop.rings"), "{e}");
    }
}
