//! The N-step capture regions of one state (paper Fig. 4).

use std::collections::BTreeMap;

use omnicap_core::{Polar, Problem, State, UNCAPTURABLE};
use plotters::prelude::*;

use crate::error::{PlotError, Result};
use crate::geometry::{Geometry, draw_icp, include_swing_icp, swing_icp_legend, xy};
use crate::render::{
    Chart, EMPTY_BBOX, Figure, LegendEntry, Mark, Metrics, Scene, cross, dots, halos, include,
};
use crate::style::{CHOSEN_COP_RGB, COP_CHOICE_RGB, Size, TOUCHDOWN_RGB, level_rgb, rgb};

/// A Cartesian point in data units (m).
type Xy = (f64, f64);

/// The step a controller chose for the drawn state (model.md section 7, E3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChosenStep {
    /// The chosen landing u, support frame, drawn as a black ring.
    pub landing: Polar,
    /// The CoP held during the step, support frame xy, m, drawn as a
    /// crimson dot in the support foot.
    pub cop_xy: [f64; 2],
}

/// Data of a capture-region figure (paper Fig. 4), all in the support frame.
#[derive(Debug, Clone, PartialEq)]
pub struct RegionFigure {
    /// Title at the top of the figure (may be empty).
    pub title: String,
    /// Support foot and admissible fan.
    pub geometry: Geometry,
    /// The ICP `(r_cp, theta_cp)`, drawn as a dashed circle of radius w (a
    /// sole: the dashed sole rectangle centred on it, the landings that put
    /// the ICP inside the new sole).
    pub icp: Polar,
    /// The swing foot `(r_sw, theta_sw)`, drawn as a black cross above the
    /// other marks.
    pub swing: Polar,
    /// Landing points and their level L(x, u): `1..=254` are drawn as
    /// markers coloured by N; [`UNCAPTURABLE`] (255) is not drawn; 0 is
    /// rejected.
    pub inputs: Vec<(Polar, u8)>,
    /// Optional ICP-at-touchdown points, drawn as orange markers.
    pub touchdown_icps: Vec<Polar>,
    /// The CoP choices of the extended model (E1) at this state, support
    /// frame xy, m: small white dots with a dark rim in the support foot
    /// (drawn when there are more than the paper's one).
    pub cop_choices: Vec<[f64; 2]>,
    /// The chosen step (landing and CoP), if any.
    pub chosen: Option<ChosenStep>,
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
            cop_choices: Vec::new(),
            chosen: None,
        })
    }

    /// Sets [`RegionFigure::cop_choices`] to every CoP choice of the
    /// problem's model at the figure's ICP (E1: `c(i, j) = w (i / R)
    /// (cos, sin)(theta_cp + 2 pi j / K)`; the paper's choice is the point
    /// of the foot nearest the ICP). Returns the figure.
    pub fn with_cop_choices(mut self, problem: &Problem) -> Self {
        let model = problem.model();
        let (c, s) = (self.icp.theta.cos(), self.icp.theta.sin());
        self.cop_choices = (0..model.cop_choices().len())
            .map(|q| model.cop_point(self.icp.r, c, s, q))
            .collect();
        self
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
        let mut bbox = EMPTY_BBOX;
        self.geometry.include_in(&mut bbox);
        include_swing_icp(&mut bbox, &self.geometry, swing, icp);
        for pts in by_level.values() {
            for &(x, y) in pts {
                include(&mut bbox, x, y);
            }
        }
        for &p in &self.touchdown_icps {
            let (x, y) = xy("touchdown_icps", p)?;
            include(&mut bbox, x, y);
        }
        let chosen = self.checked_chosen()?;
        if let Some((u, _)) = chosen {
            include(&mut bbox, u.0, u.1);
        }
        let mut legend = self.geometry.legend(true);
        legend.extend(swing_icp_legend(&self.geometry));
        legend.extend(self.cop_legend()?);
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
        // The ICP circle first, the inputs on top, each with a white halo;
        // the swing cross above them (its hollow centre keeps an input at
        // the swing foot itself visible: paper Fig. 4, Case 3), then the
        // touchdown ICPs and the chosen step.
        draw_icp(chart, m, &self.geometry, xy("icp", self.icp)?)?;
        let all: Vec<(f64, f64)> = by_level.values().flatten().copied().collect();
        halos(chart, &all, m)?;
        for (&level, pts) in &by_level {
            dots(chart, pts, rgb(level_rgb(u32::from(level))), m)?;
        }
        cross(chart, xy("swing", self.swing)?, m)?;
        let td: Vec<(f64, f64)> = self
            .touchdown_icps
            .iter()
            .map(|&p| xy("touchdown_icps", p))
            .collect::<Result<_>>()?;
        halos(chart, &td, m)?;
        dots(chart, &td, rgb(TOUCHDOWN_RGB), m)?;
        self.draw_cop(chart, m)
    }
}

impl RegionFigure {
    /// The chosen landing and CoP as Cartesian points, checked finite.
    fn checked_chosen(&self) -> Result<Option<(Xy, Xy)>> {
        let Some(c) = &self.chosen else {
            return Ok(None);
        };
        let u = xy("chosen.landing", c.landing)?;
        crate::render::finite("chosen.cop_xy", &c.cop_xy)?;
        Ok(Some((u, (c.cop_xy[0], c.cop_xy[1]))))
    }

    /// Legend rows of the CoP choices, the chosen CoP and landing.
    pub(crate) fn cop_legend(&self) -> Result<Vec<LegendEntry>> {
        let mut legend = Vec::new();
        for p in &self.cop_choices {
            crate::render::finite("cop_choices", p)?;
        }
        if self.cop_choices.len() > 1 {
            legend.push(LegendEntry::new(
                "CoP choices",
                Mark::OpenDot(rgb(COP_CHOICE_RGB)),
            ));
        }
        if self.checked_chosen()?.is_some() {
            legend.push(LegendEntry::new(
                "chosen CoP",
                Mark::Dot(rgb(CHOSEN_COP_RGB)),
            ));
            legend.push(LegendEntry::new("chosen landing", Mark::Ring(BLACK)));
        }
        Ok(legend)
    }

    /// Draws the CoP choices (when more than the paper's one), the chosen
    /// landing ring and the chosen CoP, on top of everything else.
    pub(crate) fn draw_cop<DB: DrawingBackend>(
        &self,
        chart: &mut Chart<'_, DB>,
        m: &Metrics,
    ) -> Result<()> {
        if self.cop_choices.len() > 1 {
            // white dots with a dark rim: seen on the grey foot
            let r = (m.marker * 2 / 3).max(2);
            let pts = || self.cop_choices.iter().map(|p| (p[0], p[1]));
            chart
                .draw_series(pts().map(|p| Circle::new(p, r, WHITE.filled())))
                .map_err(|e| PlotError::Drawing(e.to_string()))?;
            chart
                .draw_series(pts().map(|p| Circle::new(p, r, rgb(COP_CHOICE_RGB).stroke_width(1))))
                .map_err(|e| PlotError::Drawing(e.to_string()))?;
        }
        let Some((u, cop)) = self.checked_chosen()? else {
            return Ok(());
        };
        let ring = m.marker * 2 + 2;
        chart
            .draw_series(std::iter::once(Circle::new(
                u,
                ring,
                BLACK.stroke_width(m.stroke.max(2)),
            )))
            .map_err(|e| PlotError::Drawing(e.to_string()))?;
        halos(chart, &[cop], m)?;
        chart
            .draw_series(std::iter::once(Circle::new(
                cop,
                m.marker + 1,
                rgb(CHOSEN_COP_RGB).filled(),
            )))
            .map_err(|e| PlotError::Drawing(e.to_string()))?;
        Ok(())
    }
}
