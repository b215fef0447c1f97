//! The N-step capture regions of one state (paper Fig. 4).

use std::collections::BTreeMap;

use omnicap_core::{Polar, Problem, State, UNCAPTURABLE};
use plotters::prelude::*;

use crate::error::{PlotError, Result};
use crate::geometry::{Geometry, draw_swing_and_icp, include_swing_icp, swing_icp_legend, xy};
use crate::render::{
    Chart, EMPTY_BBOX, Figure, LegendEntry, Mark, Metrics, Scene, dots, halos, include,
};
use crate::style::{Size, TOUCHDOWN_RGB, level_rgb, rgb};

/// Data of a capture-region figure (paper Fig. 4), all in the support frame.
#[derive(Debug, Clone, PartialEq)]
pub struct RegionFigure {
    /// Title at the top of the figure (may be empty).
    pub title: String,
    /// Support foot and admissible fan.
    pub geometry: Geometry,
    /// The ICP `(r_cp, theta_cp)`, drawn as a dashed circle of radius w.
    pub icp: Polar,
    /// The swing foot `(r_sw, theta_sw)`, drawn as a black cross.
    pub swing: Polar,
    /// Landing points and their level L(x, u): `1..=254` are drawn as
    /// markers coloured by N; [`UNCAPTURABLE`] (255) is not drawn; 0 is
    /// rejected.
    pub inputs: Vec<(Polar, u8)>,
    /// Optional ICP-at-touchdown points, drawn as orange markers.
    pub touchdown_icps: Vec<Polar>,
}

impl RegionFigure {
    /// The capture regions of `state` for every grid input, from a solved
    /// level table (model.md section 6: `U_N(x) = {u : L(x, u) = N}`).
    ///
    /// # Errors
    ///
    /// [`PlotError::Core`] when `table` does not fit the grid;
    /// [`PlotError::InvalidData`] when the state is not finite.
    pub fn from_table(
        problem: &Problem,
        table: &[u8],
        state: &State,
        title: impl Into<String>,
    ) -> Result<Self> {
        problem.check_table(table)?;
        if !state.is_finite() {
            return Err(PlotError::data(
                "state",
                format!("must be finite, got {state:?}"),
            ));
        }
        let grid = problem.grid();
        let inputs = (0..grid.input_count())
            .map(|j| {
                let u = grid.input(j);
                (u, problem.input_level(table, state, u))
            })
            .collect();
        Ok(RegionFigure {
            title: title.into(),
            geometry: Geometry::from_model(problem.model()),
            icp: state.icp,
            swing: state.swing,
            inputs,
            touchdown_icps: Vec::new(),
        })
    }

    /// The levels present among the drawn inputs, ascending.
    pub fn levels_present(&self) -> Vec<u8> {
        let mut v: Vec<u8> = self
            .inputs
            .iter()
            .map(|&(_, l)| l)
            .filter(|&l| l != 0 && l != UNCAPTURABLE)
            .collect();
        v.sort_unstable();
        v.dedup();
        v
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

    fn checked_inputs(&self) -> Result<BTreeMap<u8, Vec<(f64, f64)>>> {
        let mut by_level: BTreeMap<u8, Vec<(f64, f64)>> = BTreeMap::new();
        for &(u, level) in &self.inputs {
            let p = xy("inputs", u)?;
            if level == 0 {
                return Err(PlotError::data(
                    "inputs",
                    "level 0 is not an input level (levels are 1..=254, 255 = not capturable)",
                ));
            }
            if level != UNCAPTURABLE {
                by_level.entry(level).or_default().push(p);
            }
        }
        Ok(by_level)
    }
}

impl Figure for RegionFigure {
    fn scene(&self) -> Result<Scene> {
        self.geometry.validate()?;
        let icp = xy("icp", self.icp)?;
        let swing = xy("swing", self.swing)?;
        let by_level = self.checked_inputs()?;
        let w = self.geometry.foot_radius_m;
        let mut bbox = EMPTY_BBOX;
        self.geometry.include_in(&mut bbox);
        include_swing_icp(&mut bbox, w, swing, icp);
        for pts in by_level.values() {
            for &(x, y) in pts {
                include(&mut bbox, x, y);
            }
        }
        for &p in &self.touchdown_icps {
            let (x, y) = xy("touchdown_icps", p)?;
            include(&mut bbox, x, y);
        }
        let mut legend = self.geometry.legend(true);
        legend.extend(swing_icp_legend());
        if !self.touchdown_icps.is_empty() {
            legend.push(LegendEntry::new(
                "ICP at touchdown",
                Mark::Dot(rgb(TOUCHDOWN_RGB)),
            ));
        }
        for &level in by_level.keys() {
            legend.push(LegendEntry::new(
                format!("{level}-step"),
                Mark::Dot(rgb(level_rgb(u32::from(level)))),
            ));
        }
        Ok(Scene {
            title: self.title.clone(),
            bbox,
            x_desc: "x [m]".into(),
            y_desc: "y [m]".into(),
            legend_title: None,
            legend,
        })
    }

    fn draw_data<DB: DrawingBackend>(&self, chart: &mut Chart<'_, DB>, m: &Metrics) -> Result<()> {
        let by_level = self.checked_inputs()?;
        self.geometry.draw(chart, m, true)?;
        // The swing cross and the ICP circle first: the inputs go on top, each
        // with a white halo, so that a small region next to the swing foot
        // (paper Fig. 4, Case 3) is not hidden under the cross.
        draw_swing_and_icp(
            chart,
            m,
            self.geometry.foot_radius_m,
            xy("swing", self.swing)?,
            xy("icp", self.icp)?,
        )?;
        let all: Vec<(f64, f64)> = by_level.values().flatten().copied().collect();
        halos(chart, &all, m)?;
        for (&level, pts) in &by_level {
            dots(chart, pts, rgb(level_rgb(u32::from(level))), m)?;
        }
        let td: Vec<(f64, f64)> = self
            .touchdown_icps
            .iter()
            .map(|&p| xy("touchdown_icps", p))
            .collect::<Result<_>>()?;
        halos(chart, &td, m)?;
        dots(chart, &td, rgb(TOUCHDOWN_RGB), m)
    }
}
