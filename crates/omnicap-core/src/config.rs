//! Settings as documented data (model.md section 2).
//!
//! [`Config`] is what users write in TOML; [`crate::Problem::new`] checks it
//! once and yields the [`Model`](crate::Model) and [`Grid`](crate::Grid)
//! that the solver and controller use. Field names carry their units.

use serde::{Deserialize, Serialize};

use crate::error::{CoreError, Result, compact_f64 as num};

/// Largest grid resolution accepted: the level table is `(M+1)^4` bytes and
/// the solver packs cell indices into 16 bits.
pub const MAX_GRID: u32 = 127;

/// Smallest spacing of the landing grid's lines accepted, in metres
/// (distances) and radians (directions).
pub const MIN_GRID_SPACING: f64 = 1e-9;

/// Largest exponent `omega0 tau` of the ICP growth `exp(omega0 tau)` that
/// a configuration may reach (`exp` is finite up to 709).
pub const MAX_GROWTH_EXPONENT: f64 = 700.0;

/// Exponent `omega0 tau` of the longest step above which
/// [`crate::Problem::warnings`] warns that steps last "forever".
pub const SLOW_STEP_GROWTH_EXPONENT: f64 = 30.0;

/// Zero-step set P0 (model.md section 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, Hash)]
#[serde(rename_all = "lowercase")]
pub enum ZeroStep {
    /// The paper's eq. 21: the ICP after the step lies strictly inside the new
    /// support disk, `r_cp' < w`.
    #[default]
    Disk,
    /// What the authors' public code does: the ICP after the step lies within
    /// `w` of the segment joining the new and the previous support foot (the
    /// double-support hull of two disks).
    Capsule,
}

impl ZeroStep {
    /// Lower-case name as used in TOML and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            ZeroStep::Disk => "disk",
            ZeroStep::Capsule => "capsule",
        }
    }
}

impl std::str::FromStr for ZeroStep {
    type Err = CoreError;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "disk" => Ok(ZeroStep::Disk),
            "capsule" => Ok(ZeroStep::Capsule),
            other => Err(CoreError::invalid(
                "analysis.zero_step",
                format!("expected \"disk\" or \"capsule\", got {other:?}"),
            )),
        }
    }
}

/// Physical parameters of the robot (paper Table I).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotConfig {
    /// w: radius of the disk that approximates each foot, in metres. Give
    /// it or [`RobotConfig::sole`], not both (absent from a file: 0, not
    /// given).
    #[serde(default)]
    pub foot_radius_m: f64,
    /// z0: constant height of the centre of mass, in metres.
    pub com_height_m: f64,
    /// g: gravitational acceleration, in m/s^2.
    pub gravity_mps2: f64,
    /// v_max: swing foot speed, in m/s (eq. 7).
    pub swing_speed_mps: f64,
    /// dt_min: minimum step duration (lift-off, acceleration, landing), in s (eq. 7).
    pub min_step_duration_s: f64,
    /// r_f,min: smallest landing distance from the support foot, in metres.
    pub step_length_min_m: f64,
    /// r_f,max: largest landing distance from the support foot, in metres.
    pub step_length_max_m: f64,
    /// theta_f,min: smallest landing direction, degrees from +x (counter-clockwise).
    pub theta_f_min_deg: f64,
    /// theta_f,max: largest landing direction, degrees from +x (counter-clockwise).
    pub theta_f_max_deg: f64,
    /// T_ds: time both feet stay down after each touchdown, with the CoP
    /// held at the point of the double-support hull nearest the ICP, in s
    /// (extended model E2; default 0, the paper: the old support foot lifts
    /// at touchdown). Needs `analysis.zero_step = "capsule"` when > 0.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub double_support_s: f64,
    /// `[robot.sole]`: each foot the rectangle `length_m` x `width_m`
    /// (feet.md F1) instead of the disk of `foot_radius_m`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sole: Option<SoleConfig>,
}

/// The sole rectangle of each foot (feet.md F1), centred at the foot
/// position, along the support frame's axes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SoleConfig {
    /// L: along the foot (x of the support frame), in metres.
    pub length_m: f64,
    /// W: across the foot (y), in metres.
    pub width_m: f64,
}

impl RobotConfig {
    /// The support foot's shape: the sole when `[robot.sole]` is set, else
    /// the disk of `foot_radius_m`.
    pub fn foot_shape(&self) -> crate::FootShape {
        match self.sole {
            Some(s) => crate::FootShape::sole(s.length_m, s.width_m),
            None => crate::FootShape::disk(self.foot_radius_m),
        }
    }

    /// Gives each foot the sole rectangle `length_m` x `width_m` (feet.md
    /// F1): `[robot.sole]` set and `foot_radius_m` 0, not given (a
    /// configuration holds one or the other). Checked with the rest by
    /// [`crate::Problem::new`] (and every reader of a configuration).
    pub fn set_sole(&mut self, length_m: f64, width_m: f64) {
        self.foot_radius_m = 0.0;
        self.sole = Some(SoleConfig { length_m, width_m });
    }
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0 && v.is_sign_positive()
}

/// Where the CoP may be held during a step (extended model E1): `rings`
/// radii `w i / R` (i = 1..R) times `directions` angles `theta_cp + 2 pi j
/// / K` (j = 0..K-1) in the support disk. The default, one ring and one
/// direction, is the paper's CoP: the point of the disk nearest the ICP.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Hash)]
#[serde(deny_unknown_fields)]
pub struct CopConfig {
    /// R: CoP rings, >= 1.
    pub rings: u32,
    /// K: CoP directions per ring, >= 1.
    pub directions: u32,
}

impl Default for CopConfig {
    fn default() -> Self {
        CopConfig {
            rings: 1,
            directions: 1,
        }
    }
}

impl CopConfig {
    /// True for the paper's single CoP choice (R = K = 1).
    pub fn is_paper(&self) -> bool {
        *self == CopConfig::default()
    }
    /// Number of CoP choices R K.
    pub fn choices(&self) -> usize {
        self.rings as usize * self.directions as usize
    }
}

/// Largest number of CoP choices R K accepted (the analysis has R K times
/// the paper's inputs).
pub const MAX_COP_CHOICES: u32 = 256;

/// Largest double-support time accepted, s.
pub const MAX_DOUBLE_SUPPORT_S: f64 = 10.0;

/// Settings of the capturability analysis (domain and discretisation).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnalysisConfig {
    /// r_cp,max: largest ICP distance from the support foot in the state domain, in metres (eq. 26).
    pub icp_max_m: f64,
    /// M: grid resolution, intervals per axis (eq. 27). States: (M+1)^4.
    pub grid: u32,
    /// Zero-step set P0: `"disk"` (eq. 21, default) or `"capsule"`.
    #[serde(default)]
    pub zero_step: ZeroStep,
    /// CoP choices during a step (extended model E1); default: the paper's.
    #[serde(default, skip_serializing_if = "CopConfig::is_paper")]
    pub cop: CopConfig,
}

/// A whole omnicap configuration: robot and analysis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Optional human-readable name (for reports).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Physical robot parameters.
    pub robot: RobotConfig,
    /// Domain and grid of the analysis.
    pub analysis: AnalysisConfig,
}

/// Names of the presets built into omnicap.
pub const PRESET_NAMES: &[&str] = &["nao-paper"];

impl Config {
    /// The paper's Table I (a NAO-sized humanoid).
    pub fn nao_paper() -> Self {
        Config {
            name: Some("nao-paper".into()),
            robot: RobotConfig {
                foot_radius_m: 0.04,
                com_height_m: 0.3,
                gravity_mps2: 9.81,
                swing_speed_mps: 1.0,
                min_step_duration_s: 0.1,
                step_length_min_m: 0.09,
                step_length_max_m: 0.22,
                theta_f_min_deg: 20.0,
                theta_f_max_deg: 160.0,
                double_support_s: 0.0,
                sole: None,
            },
            analysis: AnalysisConfig {
                icp_max_m: 0.2,
                grid: 20,
                zero_step: ZeroStep::Disk,
                cop: CopConfig::default(),
            },
        }
    }

    /// True when the configuration uses the paper's model: one CoP choice
    /// and no double support (model.md section 10's defaults). Files of such
    /// configurations keep database format version 1.
    pub fn is_paper_model(&self) -> bool {
        self.analysis.cop.is_paper() && self.robot.double_support_s == 0.0
    }

    /// A built-in preset by name.
    pub fn preset(name: &str) -> Result<Self> {
        match name {
            "nao-paper" => Ok(Self::nao_paper()),
            other => Err(CoreError::UnknownPreset {
                name: other.to_string(),
                known: PRESET_NAMES.join(", "),
            }),
        }
    }

    /// Checks every field once (model.md section 2); errors name the
    /// offending field. The one entry point is [`crate::Problem::new`],
    /// which calls this and builds the model and grid.
    pub(crate) fn check(&self) -> Result<()> {
        let r = &self.robot;
        let a = &self.analysis;
        // The integers' ranges first: the checks below divide by M and
        // count M + 1 grid lines (which wraps at u32::MAX).
        if a.grid < 2 || a.grid > MAX_GRID {
            return Err(CoreError::invalid(
                "analysis.grid",
                format!("must lie in 2..={MAX_GRID}, got {}", a.grid),
            ));
        }
        for (field, v) in [
            ("analysis.cop.rings", a.cop.rings),
            ("analysis.cop.directions", a.cop.directions),
        ] {
            if v < 1 {
                return Err(CoreError::invalid(field, format!("must be >= 1, got {v}")));
            }
            if v > MAX_COP_CHOICES {
                return Err(CoreError::invalid(
                    field,
                    format!("must lie in 1..={MAX_COP_CHOICES} (CoP choices), got {v}"),
                ));
            }
        }
        if a.cop.rings as u64 * a.cop.directions as u64 > MAX_COP_CHOICES as u64 {
            return Err(CoreError::invalid(
                "analysis.cop.directions",
                format!(
                    "rings x directions = {} x {} exceeds {MAX_COP_CHOICES} CoP choices",
                    a.cop.rings, a.cop.directions
                ),
            ));
        }
        match r.sole {
            None if r.foot_radius_m == 0.0 => {
                return Err(CoreError::invalid(
                    "robot.foot_radius_m",
                    "give robot.foot_radius_m (a disk foot) or [robot.sole] (length_m, width_m), got neither",
                ));
            }
            None => positive("robot.foot_radius_m", r.foot_radius_m)?,
            Some(_) if r.foot_radius_m != 0.0 => {
                return Err(CoreError::invalid(
                    "robot.sole",
                    format!(
                        "give robot.foot_radius_m or [robot.sole], not both (robot.foot_radius_m = {})",
                        num(r.foot_radius_m)
                    ),
                ));
            }
            Some(s) => {
                positive("robot.sole.length_m", s.length_m)?;
                positive("robot.sole.width_m", s.width_m)?;
            }
        }
        positive("robot.com_height_m", r.com_height_m)?;
        positive("robot.gravity_mps2", r.gravity_mps2)?;
        positive("robot.swing_speed_mps", r.swing_speed_mps)?;
        finite("robot.min_step_duration_s", r.min_step_duration_s)?;
        if r.min_step_duration_s < 0.0 {
            return Err(CoreError::invalid(
                "robot.min_step_duration_s",
                format!("must be >= 0, got {}", num(r.min_step_duration_s)),
            ));
        }
        positive("robot.step_length_min_m", r.step_length_min_m)?;
        positive("robot.step_length_max_m", r.step_length_max_m)?;
        if r.step_length_min_m >= r.step_length_max_m {
            return Err(CoreError::invalid(
                "robot.step_length_min_m",
                format!(
                    "must be < robot.step_length_max_m ({}), got {}",
                    num(r.step_length_max_m),
                    num(r.step_length_min_m)
                ),
            ));
        }
        finite("robot.theta_f_min_deg", r.theta_f_min_deg)?;
        finite("robot.theta_f_max_deg", r.theta_f_max_deg)?;
        for (field, v) in [
            ("robot.theta_f_min_deg", r.theta_f_min_deg),
            ("robot.theta_f_max_deg", r.theta_f_max_deg),
        ] {
            if !(v > 0.0 && v < 180.0) {
                return Err(CoreError::invalid(
                    field,
                    format!("must lie in (0, 180) degrees, got {}", num(v)),
                ));
            }
        }
        if r.theta_f_min_deg >= r.theta_f_max_deg {
            return Err(CoreError::invalid(
                "robot.theta_f_min_deg",
                format!(
                    "must be < robot.theta_f_max_deg ({}), got {}",
                    num(r.theta_f_max_deg),
                    num(r.theta_f_min_deg)
                ),
            ));
        }
        // (every field is finite here) The fan must be resolvable in radians, the unit the model uses:
        // distinct degree values may round to the same (or nearly the same)
        // radian value, which would make a zero-width fan.
        let fan_width_rad = r.theta_f_max_deg.to_radians() - r.theta_f_min_deg.to_radians();
        let cells = f64::from(a.grid);
        if fan_width_rad / cells < MIN_GRID_SPACING {
            return Err(CoreError::invalid(
                "robot.theta_f_max_deg",
                format!(
                    "{} degrees is only {fan_width_rad:.3e} rad above robot.theta_f_min_deg ({}) in \
                     radians: the grid's {} landing directions would be less than {MIN_GRID_SPACING:e} rad apart",
                    num(r.theta_f_max_deg),
                    num(r.theta_f_min_deg),
                    a.grid + 1
                ),
            ));
        }
        if (r.step_length_max_m - r.step_length_min_m) / cells < MIN_GRID_SPACING {
            return Err(CoreError::invalid(
                "robot.step_length_max_m",
                format!(
                    "{} m is too close to robot.step_length_min_m ({} m): the grid's landing \
                     distances would be less than {MIN_GRID_SPACING:e} m apart",
                    num(r.step_length_max_m),
                    num(r.step_length_min_m)
                ),
            ));
        }
        // The longest step (between opposite ends of the fan) must not grow
        // the ICP beyond what f64 holds: past exp(MAX_GROWTH_EXPONENT) the
        // step map is meaningless (every step lasts "forever").
        let omega0 = (r.gravity_mps2 / r.com_height_m).sqrt();
        let longest_step_s = 2.0 * r.step_length_max_m / r.swing_speed_mps + r.min_step_duration_s;
        if omega0 * longest_step_s > MAX_GROWTH_EXPONENT {
            return Err(CoreError::invalid(
                "robot.swing_speed_mps",
                format!(
                    "{} m/s is too slow: the longest step takes {longest_step_s:.3e} s and would grow the ICP by e^{:.3e} (at most e^{MAX_GROWTH_EXPONENT} is representable)",
                    num(r.swing_speed_mps),
                    omega0 * longest_step_s
                ),
            ));
        }
        finite("analysis.icp_max_m", a.icp_max_m)?;
        // the r_cp axis runs over [w_in, r_cp,max]
        let w_in = r.foot_shape().inner_radius_m();
        if a.icp_max_m <= w_in {
            let bound = match r.sole {
                None => "robot.foot_radius_m",
                Some(_) => "the sole's half width min(length_m, width_m) / 2",
            };
            return Err(CoreError::invalid(
                "analysis.icp_max_m",
                format!(
                    "must be > {bound} ({}), got {}",
                    num(w_in),
                    num(a.icp_max_m)
                ),
            ));
        }
        let t_ds = r.double_support_s;
        finite("robot.double_support_s", t_ds)?;
        if !(0.0..=MAX_DOUBLE_SUPPORT_S).contains(&t_ds) {
            return Err(CoreError::invalid(
                "robot.double_support_s",
                format!(
                    "must lie in [0, {MAX_DOUBLE_SUPPORT_S}] s, got {}",
                    num(t_ds)
                ),
            ));
        }
        if t_ds > 0.0 && a.zero_step == ZeroStep::Disk {
            return Err(CoreError::invalid(
                "robot.double_support_s",
                format!(
                    "{} s of double support needs analysis.zero_step = \"capsule\" (with \
                     both feet down the robot can stay in double support), got \"disk\"",
                    num(t_ds)
                ),
            ));
        }
        Ok(())
    }
}

fn finite(field: &'static str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(CoreError::invalid(
            field,
            format!("must be finite, got {}", num(v)),
        ))
    }
}

fn positive(field: &'static str, v: f64) -> Result<()> {
    finite(field, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(CoreError::invalid(
            field,
            format!("must be > 0, got {}", num(v)),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field_of(err: CoreError) -> String {
        match err {
            CoreError::InvalidConfig { field, .. } => field.to_string(),
            other => panic!("expected InvalidConfig, got {other:?}"),
        }
    }

    #[test]
    fn preset_validates() {
        let p = crate::Problem::new(&Config::nao_paper()).unwrap();
        assert!((p.model().omega0() - (9.81f64 / 0.3).sqrt()).abs() < 1e-15);
        assert_eq!(p.grid().m(), 20);
    }

    #[test]
    fn each_rule_names_its_field() {
        type Edit = fn(&mut Config);
        let cases: &[(Edit, &str)] = &[
            (|c| c.robot.foot_radius_m = 0.0, "robot.foot_radius_m"),
            (|c| c.robot.foot_radius_m = f64::NAN, "robot.foot_radius_m"),
            (|c| c.robot.com_height_m = -1.0, "robot.com_height_m"),
            (
                |c| c.robot.gravity_mps2 = f64::INFINITY,
                "robot.gravity_mps2",
            ),
            (|c| c.robot.swing_speed_mps = 0.0, "robot.swing_speed_mps"),
            (
                |c| c.robot.min_step_duration_s = -0.1,
                "robot.min_step_duration_s",
            ),
            (
                |c| c.robot.step_length_min_m = 0.3,
                "robot.step_length_min_m",
            ),
            (|c| c.robot.theta_f_min_deg = 0.0, "robot.theta_f_min_deg"),
            (|c| c.robot.theta_f_max_deg = 180.0, "robot.theta_f_max_deg"),
            (|c| c.robot.theta_f_min_deg = 170.0, "robot.theta_f_min_deg"),
            (|c| c.analysis.icp_max_m = 0.04, "analysis.icp_max_m"),
            (|c| c.analysis.grid = 1, "analysis.grid"),
            (|c| c.analysis.grid = 1000, "analysis.grid"),
            // distinct in degrees, equal in radians
            (
                |c| {
                    c.robot.theta_f_min_deg = 90.0;
                    c.robot.theta_f_max_deg = 90.0f64.next_up();
                },
                "robot.theta_f_max_deg",
            ),
            // every step lasts "forever"
            (|c| c.robot.swing_speed_mps = 1e-4, "robot.swing_speed_mps"),
            (
                |c| c.robot.step_length_max_m = c.robot.step_length_min_m.next_up(),
                "robot.step_length_max_m",
            ),
            (|c| c.analysis.cop.rings = 0, "analysis.cop.rings"),
            (|c| c.analysis.cop.directions = 0, "analysis.cop.directions"),
            (
                |c| {
                    c.analysis.cop = CopConfig {
                        rings: 17,
                        directions: 16,
                    }
                },
                "analysis.cop.directions",
            ),
            (
                |c| c.robot.double_support_s = -0.01,
                "robot.double_support_s",
            ),
            (
                |c| {
                    c.analysis.zero_step = ZeroStep::Capsule;
                    c.robot.double_support_s = f64::NAN;
                },
                "robot.double_support_s",
            ),
            (
                |c| {
                    c.analysis.zero_step = ZeroStep::Capsule;
                    c.robot.double_support_s = 11.0;
                },
                "robot.double_support_s",
            ),
            // E2 with the disk P0 names both fields
            (
                |c| c.robot.double_support_s = 0.05,
                "robot.double_support_s",
            ),
        ];
        for (edit, field) in cases {
            let mut c = Config::nao_paper();
            edit(&mut c);
            assert_eq!(field_of(c.check().unwrap_err()), *field);
        }
    }

    /// The grid's range is checked first, so an
    /// out-of-range M is blamed on `analysis.grid` (2^31 used to blame
    /// `robot.step_length_max_m`; at 2^32 - 1, `M + 1` wrapped to 0), and
    /// a CoP count that alone exceeds the cap names its own field.
    #[test]
    fn range_errors_name_their_own_field() {
        for m in [0, 1, 128, 1 << 31, u32::MAX - 1, u32::MAX] {
            let mut c = Config::nao_paper();
            c.analysis.grid = m;
            let e = c.check().unwrap_err();
            let text = e.to_string();
            assert_eq!(field_of(e), "analysis.grid", "M = {m}: {text}");
            assert!(text.contains(&m.to_string()), "{text}");
        }
        // with other fields bad as well, the grid's range still comes first
        let mut c = Config::nao_paper();
        c.analysis.grid = u32::MAX;
        c.robot.theta_f_max_deg = c.robot.theta_f_min_deg.next_up();
        assert_eq!(field_of(c.check().unwrap_err()), "analysis.grid");
        for (rings, directions, field) in [
            (257, 1, "analysis.cop.rings"),
            (u32::MAX, 1, "analysis.cop.rings"),
            (1, 257, "analysis.cop.directions"),
            (16, 17, "analysis.cop.directions"),
        ] {
            let mut c = Config::nao_paper();
            c.analysis.cop = CopConfig { rings, directions };
            let e = c.check().unwrap_err();
            let text = e.to_string();
            assert_eq!(field_of(e), field, "{rings} x {directions}: {text}");
            assert!(text.contains("256"), "{text}");
        }
    }

    /// Extreme values print compactly (1e300 used to
    /// print as a 301-digit decimal, 5e-324 as 324 digits).
    #[test]
    fn extreme_values_print_compactly() {
        type Edit = fn(&mut Config);
        let cases: &[(Edit, &str)] = &[
            (|c| c.robot.double_support_s = 1e300, "1e300"),
            (|c| c.robot.foot_radius_m = -5e-324, "-5e-324"),
            (|c| c.analysis.icp_max_m = 1e-300, "1e-300"),
            (|c| c.robot.step_length_min_m = 1e300, "1e300"),
        ];
        for (edit, want) in cases {
            let mut c = Config::nao_paper();
            edit(&mut c);
            let e = c.check().unwrap_err().to_string();
            assert!(e.contains(want) && e.len() < 200, "{e}");
        }
        assert_eq!(crate::error::compact_f64(0.0).to_string(), "0");
        assert_eq!(crate::error::compact_f64(0.25).to_string(), "0.25");
        assert_eq!(crate::error::compact_f64(-1.5e-7).to_string(), "-1.5e-7");
        assert_eq!(crate::error::compact_f64(123456.0).to_string(), "123456");
        assert_eq!(
            crate::error::compact_f64(f64::NEG_INFINITY).to_string(),
            "-inf"
        );
        assert_eq!(crate::error::compact_f64(f64::NAN).to_string(), "NaN");
        // the ends of the plain range
        for (v, text) in [
            (1e-4, "0.0001"),
            (9.9e-5, "9.9e-5"),
            (999_999_999_999_999.0, "999999999999999"),
            (1e15, "1e15"),
            (-1e15, "-1e15"),
        ] {
            assert_eq!(crate::error::compact_f64(v).to_string(), text);
            assert_eq!(text.parse::<f64>().unwrap(), v);
        }
    }

    /// Distinct degree values that are the same radian value.
    #[test]
    fn degrees_that_round_to_one_radian_value_are_refused() {
        let mut a = 60.0f64;
        while a.next_up().to_radians() != a.to_radians() {
            a = a.next_up();
        }
        let mut c = Config::nao_paper();
        c.robot.theta_f_min_deg = a;
        c.robot.theta_f_max_deg = a.next_up();
        assert_eq!(field_of(c.check().unwrap_err()), "robot.theta_f_max_deg");
    }

    #[test]
    fn double_support_with_disk_names_both_fields() {
        let mut c = Config::nao_paper();
        c.robot.double_support_s = 0.05;
        let e = c.check().unwrap_err().to_string();
        assert!(
            e.contains("robot.double_support_s") && e.contains("analysis.zero_step"),
            "{e}"
        );
        c.analysis.zero_step = ZeroStep::Capsule;
        assert!(c.check().is_ok());
        assert!(!c.is_paper_model());
        assert!(Config::nao_paper().is_paper_model());
    }

    fn with_sole(length_m: f64, width_m: f64) -> Config {
        let mut c = Config::nao_paper();
        c.robot.set_sole(length_m, width_m);
        c
    }

    /// `[robot.sole]` or `robot.foot_radius_m`: one of them; the errors
    /// name both, and each sole field its own.
    #[test]
    fn sole_or_foot_radius_one_of_them() {
        let c = with_sole(0.10, 0.08);
        c.check().unwrap();
        assert_eq!(c.robot.foot_shape(), crate::FootShape::sole(0.10, 0.08));
        assert_eq!(
            Config::nao_paper().robot.foot_shape(),
            crate::FootShape::disk(0.04)
        );
        // both
        let mut both = with_sole(0.10, 0.08);
        both.robot.foot_radius_m = 0.04;
        let e = both.check().unwrap_err();
        let text = e.to_string();
        assert_eq!(field_of(e), "robot.sole");
        assert!(text.contains("robot.foot_radius_m"), "{text}");
        // neither
        let mut neither = Config::nao_paper();
        neither.robot.foot_radius_m = 0.0;
        let e = neither.check().unwrap_err();
        let text = e.to_string();
        assert_eq!(field_of(e), "robot.foot_radius_m");
        assert!(text.contains("robot.sole"), "{text}");
        // the sole's own fields
        for (c, field) in [
            (with_sole(0.0, 0.08), "robot.sole.length_m"),
            (with_sole(-0.1, 0.08), "robot.sole.length_m"),
            (with_sole(f64::NAN, 0.08), "robot.sole.length_m"),
            (with_sole(0.10, 0.0), "robot.sole.width_m"),
            (with_sole(0.10, f64::INFINITY), "robot.sole.width_m"),
        ] {
            assert_eq!(field_of(c.check().unwrap_err()), field);
        }
        // the r_cp axis starts at w_in = min(L, W) / 2
        let mut narrow = with_sole(0.5, 0.38);
        narrow.analysis.icp_max_m = 0.19;
        let e = narrow.check().unwrap_err();
        let text = e.to_string();
        assert_eq!(field_of(e), "analysis.icp_max_m");
        assert!(text.contains("0.19") && text.contains("sole"), "{text}");
        narrow.analysis.icp_max_m = 0.2;
        narrow.check().unwrap();
        // the problem takes a sole with E1's choices and E2's double
        // support too (model.md section 11.1); E2 still asks for the
        // capsule P0, naming both fields
        crate::Problem::new(&c).unwrap();
        let mut cop = c.clone();
        cop.analysis.cop = CopConfig {
            rings: 2,
            directions: 8,
        };
        assert_eq!(
            crate::Problem::new(&cop)
                .unwrap()
                .model()
                .cop_choices()
                .len(),
            16
        );
        let mut ds = c.clone();
        ds.robot.double_support_s = 0.05;
        let text = ds.check().unwrap_err().to_string();
        assert!(
            text.contains("robot.double_support_s") && text.contains("zero_step"),
            "{text}"
        );
        ds.analysis.zero_step = ZeroStep::Capsule;
        ds.check().unwrap();
        assert_eq!(
            crate::Problem::new(&ds).unwrap().model().double_support_s(),
            0.05
        );
    }

    #[test]
    fn zero_dt_min_is_allowed() {
        let mut c = Config::nao_paper();
        c.robot.min_step_duration_s = 0.0;
        assert!(c.check().is_ok());
    }

    #[test]
    fn unknown_preset_lists_known() {
        let e = Config::preset("asimo").unwrap_err();
        assert!(e.to_string().contains("nao-paper"));
    }
}
