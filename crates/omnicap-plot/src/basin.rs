//! A polar heat map of the stored level N over `(r_cp, theta_cp)` for one
//! fixed swing-foot grid point.

use std::collections::BTreeSet;

use omnicap_core::{Polar, Problem, UNCAPTURABLE};
use plotters::prelude::*;

use crate::error::{PlotError, Result};
use crate::geometry::{Geometry, xy};
use crate::render::{
    Chart, EMPTY_BBOX, Figure, LegendEntry, Mark, Metrics, Scene, arc, cross, finite, include,
    sector,
};
use crate::style::{BALANCED_RGB, NOT_CAPTURABLE_RGB, Size, level_rgb, rgb};

/// Data of a basin map: levels N(x) on the `(r_cp, theta_cp)` grid at one
/// swing-foot grid point.
///
/// Each grid point is drawn as the annular sector reaching halfway to its
/// neighbours (clipped to the axis ends), so the cells tile the annulus
/// `[r_cp,0, r_cp,M] x [theta_cp,0, theta_cp,M]` without overlap.
#[derive(Debug, Clone, PartialEq)]
pub struct BasinFigure {
    /// Title at the top of the figure (may be empty).
    pub title: String,
    /// Support foot and admissible fan (the fan is outlined for reference).
    pub geometry: Geometry,
    /// r_cp axis values, m, strictly increasing, `>= 0`.
    pub r_cp: Vec<f64>,
    /// theta_cp axis values, rad, strictly increasing.
    pub theta_cp: Vec<f64>,
    /// Levels, `levels[i_r * theta_cp.len() + i_theta]`: `1..=254` a level,
    /// [`UNCAPTURABLE`] (255) not capturable (light grey); 0, a balanced
    /// state (the ICP inside the support sole, model.md section 11), only
    /// with a sole ([`Geometry::sole_m`]), drawn in [`crate::BALANCED_RGB`].
    pub levels: Vec<u8>,
    /// The fixed swing foot, drawn as a black cross.
    pub swing: Polar,
}

impl BasinFigure {
    /// The slice of a solved level table at the swing-foot grid point
    /// `swing_index = [i_r_sw, i_theta_sw]`.
    ///
    /// # Errors
    ///
    /// [`PlotError::Core`] when `table` does not fit the grid;
    /// [`PlotError::InvalidData`] when an index exceeds M.
    pub fn from_table(
        problem: &Problem,
        table: &[u8],
        swing_index: [u32; 2],
        title: impl Into<String>,
    ) -> Result<Self> {
        problem.check_table(table)?;
        let grid = problem.grid();
        let m = grid.m();
        if swing_index[0] > m || swing_index[1] > m {
            return Err(PlotError::data(
                "swing_index",
                format!("must be at most M = {m}, got {swing_index:?}"),
            ));
        }
        let axes = grid.axes();
        let values = |k: usize| (0..=m).map(|i| axes[k].value(i)).collect::<Vec<f64>>();
        let mut levels = Vec::with_capacity(grid.side() * grid.side());
        for i_r in 0..=m {
            for i_t in 0..=m {
                let idx = grid.state_index([i_r, i_t, swing_index[0], swing_index[1]]);
                levels.push(table[idx]);
            }
        }
        Ok(BasinFigure {
            title: title.into(),
            geometry: Geometry::from_model(problem.model()),
            r_cp: values(0),
            theta_cp: values(1),
            levels,
            swing: Polar::new(axes[2].value(swing_index[0]), axes[3].value(swing_index[1])),
        })
    }

    /// Renders the figure as an SVG document.
    pub fn to_svg(&self, size: Size) -> Result<String> {
        crate::render::svg(self, size)
    }

    /// Renders the figure as PNG bytes (RGB, 8 bit; deterministic).
    pub fn to_png(&self, size: Size) -> Result<Vec<u8>> {
        crate::render::png(self, size)
    }

    /// The pixel where the support-frame point `(x, y)` (m) is drawn.
    pub fn pixel_of(&self, size: Size, x: f64, y: f64) -> Result<(i32, i32)> {
        crate::render::pixel_of(self, size, x, y)
    }

    fn check(&self) -> Result<()> {
        self.geometry.validate()?;
        xy("swing", self.swing)?;
        for (field, axis) in [("r_cp", &self.r_cp), ("theta_cp", &self.theta_cp)] {
            finite(field, axis)?;
            if axis.len() < 2 {
                return Err(PlotError::data(field, "needs at least 2 values"));
            }
            if axis.windows(2).any(|p| p[1] <= p[0]) {
                return Err(PlotError::data(field, "must be strictly increasing"));
            }
        }
        if self.r_cp[0] < 0.0 {
            return Err(PlotError::data("r_cp", "must be >= 0"));
        }
        let expected = self.r_cp.len() * self.theta_cp.len();
        if self.levels.len() != expected {
            return Err(PlotError::data(
                "levels",
                format!(
                    "has {} entries, r_cp x theta_cp needs {expected}",
                    self.levels.len()
                ),
            ));
        }
        if self.geometry.sole_m.is_none() && self.levels.contains(&0) {
            return Err(PlotError::data(
                "levels",
                "level 0 (balanced) is a state level of a sole only; with the disk levels are 1..=254, 255 = not capturable",
            ));
        }
        Ok(())
    }

    /// Cell edges of an axis: halfway between neighbours, the ends kept.
    fn edges(axis: &[f64]) -> Vec<(f64, f64)> {
        let n = axis.len();
        (0..n)
            .map(|i| {
                let lo = if i == 0 {
                    axis[0]
                } else {
                    0.5 * (axis[i - 1] + axis[i])
                };
                let hi = if i + 1 == n {
                    axis[n - 1]
                } else {
                    0.5 * (axis[i] + axis[i + 1])
                };
                (lo, hi)
            })
            .collect()
    }

    fn color_of(level: u8) -> RGBColor {
        if level == 0 {
            rgb(BALANCED_RGB)
        } else if level == UNCAPTURABLE {
            rgb(NOT_CAPTURABLE_RGB)
        } else {
            rgb(level_rgb(u32::from(level)))
        }
    }
}

impl Figure for BasinFigure {
    fn scene(&self) -> Result<Scene> {
        self.check()?;
        let mut bbox = EMPTY_BBOX;
        self.geometry.include_in(&mut bbox);
        let r_max = self.r_cp[self.r_cp.len() - 1];
        let (t0, t1) = (self.theta_cp[0], self.theta_cp[self.theta_cp.len() - 1]);
        for (x, y) in sector(self.r_cp[0], r_max, t0, t1, 2f64.to_radians()) {
            include(&mut bbox, x, y);
        }
        let (sx, sy) = xy("swing", self.swing)?;
        include(&mut bbox, sx, sy);
        let present: BTreeSet<u8> = self.levels.iter().copied().collect();
        let mut legend = Vec::new();
        if present.contains(&0) {
            legend.push(LegendEntry::new(
                "balanced (ICP in the sole)",
                Mark::Patch(rgb(BALANCED_RGB)),
            ));
        }
        for &level in &present {
            if level != 0 && level != UNCAPTURABLE {
                legend.push(LegendEntry::new(
                    format!("N = {level}"),
                    Mark::Patch(Self::color_of(level)),
                ));
            }
        }
        if present.contains(&UNCAPTURABLE) {
            legend.push(LegendEntry::new(
                "not capturable",
                Mark::Patch(rgb(NOT_CAPTURABLE_RGB)),
            ));
        }
        legend.extend(self.geometry.legend(false));
        legend.push(LegendEntry::new("swing foot", Mark::Cross(BLACK)));
        Ok(Scene {
            title: self.title.clone(),
            bbox,
            x_desc: "ICP x = r_cp cos \u{3b8}_cp [m]".into(),
            y_desc: "ICP y = r_cp sin \u{3b8}_cp [m]".into(),
            legend_title: Some("level".into()),
            legend,
        })
    }

    fn draw_data<DB: DrawingBackend>(&self, chart: &mut Chart<'_, DB>, m: &Metrics) -> Result<()> {
        self.check()?;
        let r_edges = Self::edges(&self.r_cp);
        let t_edges = Self::edges(&self.theta_cp);
        let n_t = self.theta_cp.len();
        let step = 2f64.to_radians();
        let cells = r_edges.iter().enumerate().flat_map(|(i, &(r0, r1))| {
            t_edges.iter().enumerate().map(move |(j, &(t0, t1))| {
                Polygon::new(
                    sector(r0, r1, t0, t1, step),
                    Self::color_of(self.levels[i * n_t + j]).filled(),
                )
            })
        });
        chart
            .draw_series(cells)
            .map_err(|e| PlotError::Drawing(e.to_string()))?;
        // Each cell outlined in its own colour: anti-aliased neighbours of one
        // colour would otherwise leave faint light seams between them.
        let seams = r_edges.iter().enumerate().flat_map(|(i, &(r0, r1))| {
            t_edges.iter().enumerate().map(move |(j, &(t0, t1))| {
                let mut pts = sector(r0, r1, t0, t1, step);
                if let Some(&first) = pts.first() {
                    pts.push(first);
                }
                PathElement::new(
                    pts,
                    Self::color_of(self.levels[i * n_t + j]).stroke_width(1),
                )
            })
        });
        chart
            .draw_series(seams)
            .map_err(|e| PlotError::Drawing(e.to_string()))?;
        // Outline of the domain, the fan for reference, the foot, the swing foot.
        let (r_lo, r_hi) = (self.r_cp[0], self.r_cp[self.r_cp.len() - 1]);
        let (t_lo, t_hi) = (self.theta_cp[0], self.theta_cp[n_t - 1]);
        let edge = RGBColor(90, 90, 90).stroke_width(m.stroke);
        let mut paths = vec![
            arc((0.0, 0.0), r_hi, t_lo, t_hi, step),
            arc((0.0, 0.0), r_lo, t_lo, t_hi, step),
        ];
        if t_hi - t_lo < std::f64::consts::TAU - 1e-9 {
            for t in [t_lo, t_hi] {
                paths.push(vec![
                    (r_lo * t.cos(), r_lo * t.sin()),
                    (r_hi * t.cos(), r_hi * t.sin()),
                ]);
            }
        }
        chart
            .draw_series(paths.into_iter().map(|p| PathElement::new(p, edge)))
            .map_err(|e| PlotError::Drawing(e.to_string()))?;
        self.geometry.draw(chart, m, false)?;
        cross(chart, xy("swing", self.swing)?, m)
    }
}
