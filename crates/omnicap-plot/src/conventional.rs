//! The conventional N-step capture regions for one constant step time
//! (paper Fig. 5, model.md section 8).

use omnicap_core::Polar;
use omnicap_core::conventional::Conventional;
use plotters::prelude::*;

use crate::error::{PlotError, Result};
use crate::geometry::{Geometry, draw_icp, include_swing_icp, swing_icp_legend, xy};
use crate::render::{
    Chart, EMPTY_BBOX, Figure, LegendEntry, Mark, Metrics, Scene, circle, cross, dots, finite,
    halos, include,
};
use crate::style::{Size, TAU_S, TOUCHDOWN_RGB, level_rgb, rgb};

/// Smallest gap between neighbouring rings, as a fraction of the larger side
/// of the data's bounding box, for the outer ring to be drawn.
const RING_GAP: f64 = 0.005;

/// Data of a conventional-analysis figure (paper Fig. 5), support frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ConventionalFigure {
    /// Title at the top of the figure (may be empty).
    pub title: String,
    /// Support foot and admissible fan.
    pub geometry: Geometry,
    /// The current ICP, drawn as a dashed circle of radius w (a sole: the
    /// dashed sole rectangle centred on it).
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

    /// Which of the rings `N = 1..=K` can be told apart from the ring inside
    /// them: ring N (radius `r_{N-1}`) is drawn when
    /// `r_{N-1} - r_{N-2} >= RING_GAP * max(bbox width, height)`, which is
    /// about 3 px in the default size. Eq. 29 converges geometrically to
    /// `r_inf`, so at long step times the outer rings coincide with an inner
    /// one: the figure does not draw them and its legend says "no claim"
    /// for them instead of listing rings nobody can see.
    fn distinct_rings(&self, bbox: &[f64; 4]) -> Vec<bool> {
        let span = (bbox[1] - bbox[0]).max(bbox[3] - bbox[2]);
        let mut out = Vec::with_capacity(self.radii.len());
        for (k, &r) in self.radii.iter().enumerate() {
            let shown = k == 0 || r - self.radii[k - 1] >= RING_GAP * span;
            out.push(shown);
        }
        out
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
        let mut bbox = EMPTY_BBOX;
        self.geometry.include_in(&mut bbox);
        include_swing_icp(&mut bbox, &self.geometry, swing, icp);
        let r_max = self.radii.iter().copied().fold(0.0, f64::max);
        for &(x, y) in &centres {
            include(&mut bbox, x - r_max, y - r_max);
            include(&mut bbox, x + r_max, y + r_max);
        }
        let mut legend = self.geometry.legend(false);
        legend.extend(swing_icp_legend(&self.geometry));
        legend.push(LegendEntry::new(
            "ICP at touchdown",
            Mark::Dot(rgb(TOUCHDOWN_RGB)),
        ));
        let distinct = self.distinct_rings(&bbox);
        for (k, &shown) in distinct.iter().enumerate() {
            let n = k as u32 + 1;
            let label = if shown {
                format!("{n}-step")
            } else {
                format!("{n}-step: no claim (= {}-step)", n - 1)
            };
            legend.push(LegendEntry::new(label, Mark::Ring(rgb(level_rgb(n)))));
        }
        Ok(Scene {
            title: self.title.clone(),
            bbox,
            x_desc: "x [m]".into(),
            y_desc: "y [m]".into(),
            legend_title: Some(format!("{TAU_S} = {:.2} s", self.tau_s)),
            legend,
        })
    }

    fn draw_data<DB: DrawingBackend>(&self, chart: &mut Chart<'_, DB>, m: &Metrics) -> Result<()> {
        let centres = self.centres()?;
        let distinct = self.distinct_rings(&self.scene()?.bbox);
        self.geometry.draw(chart, m, false)?;
        for &c in &centres {
            for (k, &r) in self.radii.iter().enumerate().rev() {
                if !distinct[k] {
                    continue;
                }
                let color = rgb(level_rgb(k as u32 + 1));
                circle(chart, c, r, color.stroke_width(2 * m.stroke))?;
            }
        }
        draw_icp(chart, m, &self.geometry, xy("icp", self.icp)?)?;
        // the swing cross above the rings, the touchdown ICP above the
        // cross (they are often close: Fig. 5(a))
        cross(chart, xy("swing", self.swing)?, m)?;
        halos(chart, &centres, m)?;
        dots(chart, &centres, rgb(TOUCHDOWN_RGB), m)
    }
}
