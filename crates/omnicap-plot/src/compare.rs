//! Capture regions of one state under several models side by side (paper
//! Fig. 4 beside the extended model's E1 / E2 regions for the same state).

use std::collections::BTreeSet;

use omnicap_core::UNCAPTURABLE;
use plotters::prelude::*;

use crate::error::{PlotError, Result};
use crate::geometry::swing_icp_legend;
use crate::region::RegionFigure;
use crate::render::{
    Chart, EMPTY_BBOX, Figure, LegendEntry, Mark, Metrics, PanelFigure, PanelScene, Scene,
};
use crate::style::{Size, TOUCHDOWN_RGB, level_rgb, rgb};

/// Largest number of panels of a [`RegionComparison`].
pub const MAX_PANELS: usize = 6;

/// One panel of a [`RegionComparison`]: a model's capture regions.
#[derive(Debug, Clone, PartialEq)]
pub struct RegionPanel {
    /// Subtitle above the panel, e.g. `"paper"` or `"E1: CoP R = 2, K = 8"`.
    pub label: String,
    /// The regions, drawn as [`RegionFigure`] draws them (its title is not
    /// drawn).
    pub figure: RegionFigure,
}

/// The capture regions of one state under 1..=[`MAX_PANELS`] models, side by
/// side: the same axes (metres, equal aspect, one data box for all
/// panels), the same level colours and one legend listing every level
/// present in any panel. Each panel draws its chosen CoP and the CoP
/// choices of its model when set.
#[derive(Debug, Clone, PartialEq)]
pub struct RegionComparison {
    /// Title at the top of the figure (may be empty).
    pub title: String,
    /// The panels, left to right.
    pub panels: Vec<RegionPanel>,
}

impl RegionComparison {
    /// Renders the figure as an SVG document.
    pub fn to_svg(&self, size: Size) -> Result<String> {
        crate::render::svg_panels(self, size)
    }

    /// Renders the figure as PNG bytes (RGB, 8 bit; deterministic).
    pub fn to_png(&self, size: Size) -> Result<Vec<u8>> {
        crate::render::png_panels(self, size)
    }

    /// The pixel where the support-frame point `(x, y)` (m) is drawn in
    /// panel `panel` (0 is the leftmost).
    pub fn pixel_of(&self, size: Size, panel: usize, x: f64, y: f64) -> Result<(i32, i32)> {
        crate::render::pixel_of_panel(self, size, panel, x, y)
    }

    /// The levels present in any panel, ascending.
    pub fn levels_present(&self) -> Vec<u8> {
        let set: BTreeSet<u8> = self
            .panels
            .iter()
            .flat_map(|p| p.figure.levels_present())
            .collect();
        set.into_iter().collect()
    }
}

impl PanelFigure for RegionComparison {
    fn panel_scene(&self) -> Result<PanelScene> {
        if self.panels.is_empty() || self.panels.len() > MAX_PANELS {
            return Err(PlotError::data(
                "panels",
                format!(
                    "must hold 1..={MAX_PANELS} panels, got {}",
                    self.panels.len()
                ),
            ));
        }
        let mut bbox = EMPTY_BBOX;
        let mut scenes: Vec<Scene> = Vec::with_capacity(self.panels.len());
        for p in &self.panels {
            let s = p.figure.scene()?;
            bbox[0] = bbox[0].min(s.bbox[0]);
            bbox[1] = bbox[1].max(s.bbox[1]);
            bbox[2] = bbox[2].min(s.bbox[2]);
            bbox[3] = bbox[3].max(s.bbox[3]);
            scenes.push(s);
        }
        let first = &self.panels[0].figure;
        let mut legend = first.geometry.legend(true);
        legend.extend(swing_icp_legend(&first.geometry));
        // panels of different feet (a disk beside a sole): the panel titles
        // name each model's foot, the legend the foot in general
        if self
            .panels
            .iter()
            .any(|p| p.figure.geometry.sole_m != first.geometry.sole_m)
        {
            for entry in &mut legend {
                if entry.label == first.geometry.foot_label() {
                    entry.label = "support foot".into();
                }
            }
        }
        if self
            .panels
            .iter()
            .any(|p| !p.figure.touchdown_icps.is_empty())
        {
            legend.push(LegendEntry::new(
                "ICP at touchdown",
                Mark::Dot(rgb(TOUCHDOWN_RGB)),
            ));
        }
        // The CoP rows of every panel, each label once, in panel order.
        for p in &self.panels {
            for entry in p.figure.cop_legend()? {
                if !legend.iter().any(|e| e.label == entry.label) {
                    legend.push(entry);
                }
            }
        }
        for level in self.levels_present() {
            if level != UNCAPTURABLE {
                legend.push(LegendEntry::new(
                    format!("{level}-step"),
                    Mark::Dot(rgb(level_rgb(u32::from(level)))),
                ));
            }
        }
        let scene = Scene {
            title: self.title.clone(),
            bbox,
            x_desc: "x [m]".into(),
            y_desc: "y [m]".into(),
            legend_title: None,
            legend,
        };
        Ok(PanelScene {
            scene,
            subtitles: self.panels.iter().map(|p| p.label.clone()).collect(),
        })
    }

    fn draw_panel<DB: DrawingBackend>(
        &self,
        k: usize,
        chart: &mut Chart<'_, DB>,
        m: &Metrics,
    ) -> Result<()> {
        match self.panels.get(k) {
            Some(p) => p.figure.draw_data(chart, m),
            None => Err(PlotError::data("panels", format!("no panel {k}"))),
        }
    }
}
