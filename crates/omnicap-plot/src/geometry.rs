//! The robot geometry every figure draws: support foot and admissible fan.
//!
//! The support foot is the paper's disk of radius w (Fig. 1), or the sole
//! rectangle `|x| <= L / 2, |y| <= W / 2` of model.md section 11 when the
//! configuration has `[robot.sole]` ([`Geometry::sole_m`]).

use omnicap_core::{FootShape, Model, Polar};
use plotters::prelude::*;

use crate::error::{PlotError, Result};
use crate::render::{
    Chart, LegendEntry, Mark, Metrics, arc, dashed_circle, dashed_polygon, disk, fill, finite,
    icp_dot_px, include, outline, sector,
};
use crate::style::{FAN_FILL_RGB, SUPPORT_FOOT_RGB, rgb};

/// Support foot and admissible landing fan (eq. 19), support frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    /// w: foot disk radius, m (for a sole, the radius of the disk holding
    /// it, `|(L, W)| / 2`; the sole is drawn from [`Geometry::sole_m`]).
    pub foot_radius_m: f64,
    /// The sole rectangle `[L, W]` (length along x, width along y of the
    /// support frame, m) of model.md section 11, centred at the foot
    /// position; `None` for the paper's disk.
    pub sole_m: Option<[f64; 2]>,
    /// r_f,min, m.
    pub step_length_min_m: f64,
    /// r_f,max, m.
    pub step_length_max_m: f64,
    /// theta_f,min, rad.
    pub step_angle_min_rad: f64,
    /// theta_f,max, rad.
    pub step_angle_max_rad: f64,
}

impl Geometry {
    /// The geometry of a checked model.
    pub fn from_model(model: &Model) -> Self {
        let (r0, r1) = model.step_length_range_m();
        let (t0, t1) = model.step_angle_range_rad();
        Geometry {
            // the drawn foot: the disk holding the model's foot shape
            foot_radius_m: model.foot().outer_radius_m(),
            sole_m: match *model.foot() {
                FootShape::Sole { length_m, width_m } => Some([length_m, width_m]),
                _ => None,
            },
            step_length_min_m: r0,
            step_length_max_m: r1,
            step_angle_min_rad: t0,
            step_angle_max_rad: t1,
        }
    }

    /// Checks the fields: finite, `w > 0`, `0 <= r_f,min < r_f,max`,
    /// `theta_f,min < theta_f,max` within one turn.
    pub fn validate(&self) -> Result<()> {
        finite(
            "geometry",
            &[
                self.foot_radius_m,
                self.step_length_min_m,
                self.step_length_max_m,
                self.step_angle_min_rad,
                self.step_angle_max_rad,
            ],
        )?;
        if self.foot_radius_m <= 0.0 {
            return Err(PlotError::data(
                "geometry.foot_radius_m",
                format!("must be > 0, got {}", self.foot_radius_m),
            ));
        }
        if let Some(sole) = self.sole_m {
            finite("geometry.sole_m", &sole)?;
            if !(sole[0] > 0.0 && sole[1] > 0.0) {
                return Err(PlotError::data(
                    "geometry.sole_m",
                    format!("length and width must be > 0, got {sole:?}"),
                ));
            }
        }
        if !(self.step_length_min_m >= 0.0 && self.step_length_min_m < self.step_length_max_m) {
            return Err(PlotError::data(
                "geometry.step_length_min_m",
                format!(
                    "must lie in [0, step_length_max_m = {}), got {}",
                    self.step_length_max_m, self.step_length_min_m
                ),
            ));
        }
        let span = self.step_angle_max_rad - self.step_angle_min_rad;
        if !(span > 0.0 && span <= std::f64::consts::TAU) {
            return Err(PlotError::data(
                "geometry.step_angle_min_rad",
                format!(
                    "must be below step_angle_max_rad ({}) by at most one turn, got {}",
                    self.step_angle_max_rad, self.step_angle_min_rad
                ),
            ));
        }
        Ok(())
    }

    /// Outline of the admissible fan.
    pub(crate) fn fan(&self) -> Vec<(f64, f64)> {
        sector(
            self.step_length_min_m,
            self.step_length_max_m,
            self.step_angle_min_rad,
            self.step_angle_max_rad,
            1f64.to_radians(),
        )
    }

    /// Grows `bbox` by the fan and the support foot.
    pub(crate) fn include_in(&self, bbox: &mut [f64; 4]) {
        for (x, y) in self.fan() {
            include(bbox, x, y);
        }
        if let Some(sole) = self.sole_m {
            for (x, y) in sole_corners((0.0, 0.0), sole) {
                include(bbox, x, y);
            }
            return;
        }
        for (x, y) in arc(
            (0.0, 0.0),
            self.foot_radius_m,
            0.0,
            std::f64::consts::TAU,
            0.1,
        ) {
            include(bbox, x, y);
        }
    }

    /// Draws the fan (light fill, black outline) and the support foot.
    pub(crate) fn draw<DB: DrawingBackend>(
        &self,
        chart: &mut Chart<'_, DB>,
        m: &Metrics,
        fill_fan: bool,
    ) -> Result<()> {
        if fill_fan {
            fill(chart, self.fan(), rgb(FAN_FILL_RGB))?;
        }
        outline(chart, self.fan(), BLACK.stroke_width(m.stroke))?;
        self.draw_foot(chart, m)
    }

    /// Draws the support foot at the origin: the sole rectangle, or the
    /// disk.
    pub(crate) fn draw_foot<DB: DrawingBackend>(
        &self,
        chart: &mut Chart<'_, DB>,
        m: &Metrics,
    ) -> Result<()> {
        if let Some(sole) = self.sole_m {
            let corners = sole_corners((0.0, 0.0), sole);
            fill(chart, corners.clone(), rgb(SUPPORT_FOOT_RGB))?;
            return outline(chart, corners, BLACK.stroke_width(m.stroke));
        }
        disk(
            chart,
            (0.0, 0.0),
            self.foot_radius_m,
            rgb(SUPPORT_FOOT_RGB),
            m,
        )
    }

    /// Legend rows of the fan and the support foot.
    pub(crate) fn legend(&self, fill_fan: bool) -> Vec<LegendEntry> {
        let fan = if fill_fan {
            rgb(FAN_FILL_RGB)
        } else {
            RGBColor(255, 255, 255)
        };
        vec![
            LegendEntry::new("admissible landing", Mark::Patch(fan)),
            LegendEntry::new(self.foot_label(), Mark::Patch(rgb(SUPPORT_FOOT_RGB))),
        ]
    }

    /// The support foot's legend label: "support foot" for the disk,
    /// "support sole 0.10 x 0.08 m" for a sole.
    pub(crate) fn foot_label(&self) -> String {
        match self.sole_m {
            Some([l, w]) => format!("support sole {l:.2} x {w:.2} m"),
            None => "support foot".into(),
        }
    }
}

/// The corners of the sole `[L, W]` centred at `c`, counter-clockwise from
/// `(c_x + L / 2, c_y + W / 2)`.
pub(crate) fn sole_corners(c: (f64, f64), sole: [f64; 2]) -> Vec<(f64, f64)> {
    let (hx, hy) = (0.5 * sole[0], 0.5 * sole[1]);
    vec![
        (c.0 + hx, c.1 + hy),
        (c.0 - hx, c.1 + hy),
        (c.0 - hx, c.1 - hy),
        (c.0 + hx, c.1 - hy),
    ]
}

/// Validates a point and returns it in Cartesian form.
pub(crate) fn xy(field: &'static str, p: Polar) -> Result<(f64, f64)> {
    finite(field, &[p.r, p.theta])?;
    let [x, y] = p.to_xy();
    Ok((x, y))
}

/// The ICP: a dot in the dashed outline of a foot centred there (the
/// landings that put the ICP in the new foot, P0): the circle of radius w,
/// or the sole rectangle. The swing-foot cross ([`crate::render::cross`])
/// is drawn after the data, on top.
pub(crate) fn draw_icp<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    m: &Metrics,
    geometry: &Geometry,
    icp: (f64, f64),
) -> Result<()> {
    match geometry.sole_m {
        Some(sole) => dashed_polygon(chart, sole_corners(icp, sole), BLACK.stroke_width(m.stroke))?,
        None => dashed_circle(
            chart,
            icp,
            geometry.foot_radius_m,
            BLACK.stroke_width(m.stroke),
        )?,
    }
    chart
        .draw_series(std::iter::once(Circle::new(
            icp,
            icp_dot_px(m),
            BLACK.filled(),
        )))
        .map_err(|e| PlotError::Drawing(e.to_string()))?;
    Ok(())
}

/// Legend rows of the swing foot and the ICP.
pub(crate) fn swing_icp_legend(geometry: &Geometry) -> Vec<LegendEntry> {
    let icp = match geometry.sole_m {
        Some(_) => Mark::DashedBox(BLACK),
        None => Mark::DashedRing(BLACK),
    };
    vec![
        LegendEntry::new("swing foot", Mark::Cross(BLACK)),
        LegendEntry::new("ICP", icp),
    ]
}

/// Grows `bbox` by the swing point and the foot outline about the ICP.
pub(crate) fn include_swing_icp(
    bbox: &mut [f64; 4],
    geometry: &Geometry,
    swing: (f64, f64),
    icp: (f64, f64),
) {
    include(bbox, swing.0, swing.1);
    let (hx, hy) = match geometry.sole_m {
        Some(sole) => (0.5 * sole[0], 0.5 * sole[1]),
        None => (geometry.foot_radius_m, geometry.foot_radius_m),
    };
    include(bbox, icp.0 - hx, icp.1 - hy);
    include(bbox, icp.0 + hx, icp.1 + hy);
}
