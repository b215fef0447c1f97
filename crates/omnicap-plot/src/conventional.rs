//! The conventional N-step capture regions for one constant step time
//! (paper Fig. 5, model.md section 8).

use omnicap_core::Polar;
use omnicap_core::conventional::Conventional;
use plotters::prelude::*;

use crate::error::{PlotError, Result};
use crate::geometry::{Geometry, draw_swing_and_icp, include_swing_icp, swing_icp_legend, xy};
use crate::render::{
    Chart, EMPTY_BBOX, Figure, LegendEntry, Mark, Metrics, Scene, circle, dots, finite, include,
};
use crate::style::{Size, TOUCHDOWN_RGB, level_rgb, rgb};

/// Data of a conventional-analysis figure (paper Fig. 5), support frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ConventionalFigure {
    /// Title at the top of the figure (may be empty).
    pub title: String,
    /// Support foot and admissible fan.
    pub geometry: Geometry,
    /// The current ICP, drawn as a dashed circle of radius w.
    pub icp: Polar,
    /// The swing foot, drawn as a black cross.
    pub swing: Polar,
    /// The constant step duration `tau_s`, s (shown above the legend).
    pub tau_s: f64,
    /// ICP location(s) at touchdown after `tau_s`: orange points, each the
    /// centre of the nested regions.
    pub touchdown_icps: Vec<Polar>,
    /// `[r_0, r_1, ..., r_{K-1}]` (eq. 29), m: the N-step region is the disk
    /// of radius `r_{N-1}` about a touchdown ICP, for `N = 1..=K`.
    pub radii: Vec<f64>,
}

impl ConventionalFigure {
    /// The regions `N = 1..=steps` of the ICP `icp` under `conventional`.
    pub fn new(
        conventional: &Conventional,
        icp: Polar,
        swing: Polar,
        steps: u32,
        title: impl Into<String>,
    ) -> Self {
        let radii = if steps == 0 {
            Vec::new()
        } else {
            conventional.radii(steps - 1)
        };
        ConventionalFigure {
            title: title.into(),
            geometry: Geometry::from_model(conventional.model()),
            icp,
            swing,
            tau_s: conventional.tau_s(),
            touchdown_icps: vec![conventional.icp_at_touchdown(icp)],
            radii,
        }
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

    fn centres(&self) -> Result<Vec<(f64, f64)>> {
        self.touchdown_icps
            .iter()
            .map(|&p| xy("touchdown_icps", p))
            .collect()
    }
}

impl Figure for ConventionalFigure {
    fn scene(&self) -> Result<Scene> {
        self.geometry.validate()?;
        let icp = xy("icp", self.icp)?;
        let swing = xy("swing", self.swing)?;
        finite("tau_s", &[self.tau_s])?;
        finite("radii", &self.radii)?;
        if let Some(r) = self.radii.iter().find(|&&r| r < 0.0) {
            return Err(PlotError::data("radii", format!("must be >= 0, got {r}")));
        }
        let centres = self.centres()?;
        let w = self.geometry.foot_radius_m;
        let mut bbox = EMPTY_BBOX;
        self.geometry.include_in(&mut bbox);
        include_swing_icp(&mut bbox, w, swing, icp);
        let r_max = self.radii.iter().copied().fold(0.0, f64::max);
        for &(x, y) in &centres {
            include(&mut bbox, x - r_max, y - r_max);
            include(&mut bbox, x + r_max, y + r_max);
        }
        let mut legend = self.geometry.legend(false);
        legend.extend(swing_icp_legend());
        legend.push(LegendEntry::new(
            "ICP at touchdown",
            Mark::Dot(rgb(TOUCHDOWN_RGB)),
        ));
        for n in 1..=self.radii.len() as u32 {
            legend.push(LegendEntry::new(
                format!("{n}-step"),
                Mark::Ring(rgb(level_rgb(n))),
            ));
        }
        Ok(Scene {
            title: self.title.clone(),
            bbox,
            x_desc: "x [m]".into(),
            y_desc: "y [m]".into(),
            legend_title: Some(format!("\u{3c4}_s = {:.2} s", self.tau_s)),
            legend,
        })
    }

    fn draw_data<DB: DrawingBackend>(&self, chart: &mut Chart<'_, DB>, m: &Metrics) -> Result<()> {
        let centres = self.centres()?;
        self.geometry.draw(chart, m, false)?;
        for &c in &centres {
            for (k, &r) in self.radii.iter().enumerate().rev() {
                let color = rgb(level_rgb(k as u32 + 1));
                circle(chart, c, r, color.stroke_width(2 * m.stroke))?;
            }
        }
        dots(chart, &centres, rgb(TOUCHDOWN_RGB), m)?;
        draw_swing_and_icp(
            chart,
            m,
            self.geometry.foot_radius_m,
            xy("swing", self.swing)?,
            xy("icp", self.icp)?,
        )
    }
}
