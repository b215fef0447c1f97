//! Controller settings and their one validation.

use std::str::FromStr;

use crate::ControlError;

/// How the state is looked up (model.md section 7.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Lookup {
    /// L(x, u) at the true state x (default).
    #[default]
    Exact,
    /// The paper's eq. 28: the nearest grid state's region.
    NearestGrid,
}

impl Lookup {
    /// Name as on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Lookup::Exact => "exact",
            Lookup::NearestGrid => "nearest-grid",
        }
    }
}

/// The name as on the command line, [`Lookup::as_str`] (what
/// [`Lookup::from_str`] reads back).
impl std::fmt::Display for Lookup {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Lookup {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "exact" => Ok(Lookup::Exact),
            "nearest-grid" => Ok(Lookup::NearestGrid),
            other => Err(format!(
                "expected \"exact\" or \"nearest-grid\", got {other:?}"
            )),
        }
    }
}

/// Controller settings.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerOptions {
    /// State lookup mode.
    pub lookup: Lookup,
    /// Candidate landing positions: the input grid refined this many times
    /// per axis (1 = U_grid itself), `1..=16`.
    pub refine: u32,
}

/// Allowed candidate refinements, [`ControllerOptions::refine`].
pub const REFINE_RANGE: std::ops::RangeInclusive<u32> = 1..=16;

impl ControllerOptions {
    /// Checks every option (the one place they are range-checked; the
    /// controller and the command line both call it). Errors name the
    /// option.
    pub fn validate(&self) -> Result<(), ControlError> {
        if !REFINE_RANGE.contains(&self.refine) {
            return Err(ControlError::InvalidOption {
                field: "refine",
                reason: format!(
                    "must lie in {}..={}, got {}",
                    REFINE_RANGE.start(),
                    REFINE_RANGE.end(),
                    self.refine
                ),
            });
        }
        Ok(())
    }
}

impl Default for ControllerOptions {
    fn default() -> Self {
        ControllerOptions {
            lookup: Lookup::Exact,
            refine: 1,
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::Controller;
    use omnicap_core::{Config, Problem, Solve};

    fn solved(m: u32) -> (Problem, Vec<u8>) {
        let mut c = Config::nao_paper();
        c.analysis.grid = m;
        let p = Problem::new(&c).unwrap();
        let levels = Solve::new(&p).run().unwrap().into_levels();
        (p, levels)
    }

    #[test]
    fn refine_out_of_range_names_the_option() {
        let (p, levels) = solved(4);
        for refine in [0, 17] {
            let e = Controller::new(
                p.clone(),
                levels.clone(),
                ControllerOptions {
                    lookup: Lookup::Exact,
                    refine,
                },
            )
            .unwrap_err();
            assert!(e.to_string().contains("refine"), "{e}");
        }
    }
}
