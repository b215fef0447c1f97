//! How the basin grows with each extension of the model: |P_N| over N, one
//! curve per model (paper, capsule P0, E1, E2, E1 + E2) at one grid.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{DrawResult, PlotError, Result};
use crate::overlap::Stripes;
use crate::render::{Chart, LegendEntry, Mark, Metrics, Scene, draw_legend, svg_to_png};
use crate::style::{FONT_FAMILY, SERIES_PALETTE, Size, ensure_font, rgb};

/// Most legend rows naming models with equal |P_N| (the groups at most
/// points first); a last row counts the others.
const MAX_EQUAL_ROWS: usize = 3;

/// Characters of a legend row naming equal models before it wraps (the
/// legend fits the default 960 px width).
const EQUAL_ROW_CHARS: usize = 60;

/// One model's basin: |P_N| for N = 1, 2, ... up to the level where it
/// converged (what `Basin::basin_sizes` returns).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GrowthSeries {
    /// Legend label, e.g. `"paper"` or `"E1 + E2"`.
    pub label: String,
    /// |P_N| for N = 1..=len (non-decreasing), grid states.
    pub basin_sizes: Vec<u64>,
}

impl GrowthSeries {
    /// |P_inf|: the last entry (0 for an empty basin).
    pub fn capturable(&self) -> u64 {
        self.basin_sizes.last().copied().unwrap_or(0)
    }
}

/// |P_N| over N for several models at one grid: a line and markers per
/// model up to its convergence, then a dashed line at |P_inf| to the
/// largest N any model needs (P_N = P_inf from there on). The legend gives
/// each model's |P_1| and |P_inf|. The |P_N| axis always starts at 0, so
/// that the heights of the curves compare as the sizes do.
///
/// Where models have equal |P_N| ([`crate::same_value`]) their lines are
/// drawn as complementary dashes ([`crate::Stripes`]) and their markers as
/// a disk split into one sector per model, so no model hides under
/// another; the legend lists which models coincide at which N.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BasinGrowthFigure {
    /// Title at the top of the figure (may be empty).
    pub title: String,
    /// One curve per model, drawn in [`SERIES_PALETTE`] order (at most 8).
    pub series: Vec<GrowthSeries>,
}

impl BasinGrowthFigure {
    /// Renders the figure as an SVG document.
    pub fn to_svg(&self, size: Size) -> Result<String> {
        size.validate()?;
        ensure_font()?;
        let scene = self.scene()?;
        let mut out = String::new();
        {
            let root =
                SVGBackend::with_string(&mut out, (size.width, size.height)).into_drawing_area();
            let m = Metrics::new(size);
            root.fill(&rgb(crate::style::BACKGROUND_RGB)).drawing()?;
            let (mut chart, legend_area) = self.layout(&scene, &root, &m)?;
            self.draw(&mut chart, &m)?;
            draw_legend(&scene, &legend_area, &m)?;
            root.present().drawing()?;
        }
        Ok(out)
    }

    /// Renders the figure as PNG bytes (its SVG rasterized; deterministic).
    pub fn to_png(&self, size: Size) -> Result<Vec<u8>> {
        svg_to_png(&self.to_svg(size)?)
    }

    /// The pixel where the point `(N, |P_N|)` is drawn.
    pub fn pixel_of(&self, size: Size, n: f64, states: f64) -> Result<(i32, i32)> {
        size.validate()?;
        ensure_font()?;
        crate::render::finite("point", &[n, states])?;
        let scene = self.scene()?;
        let mut sink = String::new();
        let root =
            SVGBackend::with_string(&mut sink, (size.width, size.height)).into_drawing_area();
        let (chart, _) = self.layout(&scene, &root, &Metrics::new(size))?;
        Ok(chart.backend_coord(&(n, states)))
    }

    /// The largest N of any series (at least 1).
    pub fn n_max(&self) -> usize {
        self.series
            .iter()
            .map(|s| s.basin_sizes.len())
            .max()
            .unwrap_or(0)
            .max(1)
    }

    fn check(&self) -> Result<()> {
        if self.series.is_empty() || self.series.len() > SERIES_PALETTE.len() {
            return Err(PlotError::data(
                "series",
                format!(
                    "must hold 1..={} models, got {}",
                    SERIES_PALETTE.len(),
                    self.series.len()
                ),
            ));
        }
        for s in &self.series {
            if s.basin_sizes.windows(2).any(|w| w[1] < w[0]) {
                return Err(PlotError::data(
                    "series.basin_sizes",
                    format!("of {:?} must not decrease with N", s.label),
                ));
            }
        }
        Ok(())
    }

    fn scene(&self) -> Result<Scene> {
        self.check()?;
        let mut legend: Vec<LegendEntry> = self
            .series
            .iter()
            .zip(SERIES_PALETTE)
            .map(|(s, c)| {
                let p1 = s.basin_sizes.first().copied().unwrap_or(0);
                LegendEntry::new(
                    format!(
                        "{}: |P\u{2081}| = {p1}, |P\u{221e}| = {} (N = {})",
                        s.label,
                        s.capturable(),
                        s.basin_sizes.len()
                    ),
                    Mark::Dot(rgb(c)),
                )
            })
            .collect();
        let n_max = self.n_max();
        if self
            .series
            .iter()
            .any(|s| !s.basin_sizes.is_empty() && s.basin_sizes.len() < n_max)
        {
            legend.push(LegendEntry::new(
                "dashed: converged, |P\u{2099}| = |P\u{221e}|",
                Mark::Dashes(BLACK),
            ));
        }
        let equal = self.coincidences();
        for c in equal.iter().take(MAX_EQUAL_ROWS) {
            let names: Vec<&str> = c
                .series
                .iter()
                .map(|&i| self.series[i].label.as_str())
                .collect();
            let colors = c.series.iter().map(|&i| rgb(SERIES_PALETTE[i])).collect();
            let head = format!(
                "equal |P\u{2099}| at N = {}:",
                crate::overlap::ranges(&c.points, 1)
            );
            let mut mark = Mark::Stripes(colors);
            for line in crate::overlap::join_wrapped(&head, &names, EQUAL_ROW_CHARS) {
                legend.push(LegendEntry::new(
                    line,
                    std::mem::replace(&mut mark, Mark::Blank),
                ));
            }
        }
        if equal.len() > MAX_EQUAL_ROWS {
            legend.push(LegendEntry::new(
                format!(
                    "and {} more groups of models with equal |P\u{2099}|",
                    equal.len() - MAX_EQUAL_ROWS
                ),
                Mark::Blank,
            ));
        }
        let y_max = self
            .series
            .iter()
            .map(GrowthSeries::capturable)
            .max()
            .unwrap_or(0);
        Ok(Scene {
            title: self.title.clone(),
            bbox: [1.0, n_max as f64, 0.0, y_max.max(1) as f64],
            x_desc: "N [steps]".into(),
            y_desc: "|P\u{2099}| [grid states]".into(),
            legend_title: Some("model".into()),
            legend,
        })
    }

    /// Each series' |P_N| for N = 1..=[`Self::n_max`]: its sizes, then
    /// |P_inf| after its convergence (none for an empty basin).
    fn extended(&self) -> Vec<Vec<f64>> {
        let n_max = self.n_max();
        self.series
            .iter()
            .map(|s| {
                let mut v: Vec<f64> = s.basin_sizes.iter().map(|&x| x as f64).collect();
                if let Some(&last) = v.last() {
                    v.resize(n_max, last);
                }
                v
            })
            .collect()
    }

    /// Which models have equal |P_N| at which N (index N - 1), over the
    /// drawn range (after convergence too: P_N = P_inf there).
    fn coincidences(&self) -> Vec<crate::overlap::Coincidence> {
        let ext = self.extended();
        let refs: Vec<&[f64]> = ext.iter().map(Vec::as_slice).collect();
        crate::overlap::coincidences(&refs)
    }

    fn layout<'a, DB: DrawingBackend + 'a>(
        &self,
        scene: &Scene,
        root: &DrawingArea<DB, Shift>,
        m: &Metrics,
    ) -> Result<(Chart<'a, DB>, DrawingArea<DB, Shift>)> {
        let body = if scene.title.is_empty() {
            root.clone()
        } else {
            root.titled(&scene.title, (FONT_FAMILY, m.title_font))
                .drawing()?
        };
        let (aw, ah) = body.dim_in_pixel();
        let text = (FONT_FAMILY, m.font).into_text_style(root);
        let mut widest = 0u32;
        for label in scene.legend.iter().map(|e| e.label.as_str()) {
            widest = widest.max(root.estimate_text_size(label, &text).drawing()?.0);
        }
        // The legend under the chart, aligned with the plot's left edge.
        let y_label_area = 5 * m.font;
        let rows = scene.legend.len() as u32 + u32::from(scene.legend_title.is_some());
        let legend_h = rows * (m.font * 8 / 5) + 2 * m.margin;
        let legend_w = widest + 3 * m.font + 2 * m.margin;
        if ah < legend_h + 8 * m.font || aw < y_label_area + legend_w.max(8 * m.font) {
            return Err(PlotError::InvalidSize {
                width: root.dim_in_pixel().0,
                height: root.dim_in_pixel().1,
                reason: "too small for the plot and its legend".into(),
            });
        }
        let (plot_area, below) = body.split_vertically(ah - legend_h);
        let (_, right) = below.split_horizontally(y_label_area + m.margin);
        let (legend_area, _) = right.split_horizontally(legend_w);
        let [x0, x1, _, y1] = scene.bbox;
        let (y_lo, y_hi) = y_range(y1);
        let chart = ChartBuilder::on(&plot_area)
            .margin(m.margin)
            .x_label_area_size(3 * m.font)
            .y_label_area_size(y_label_area)
            .build_cartesian_2d((x0 - 0.4)..(x1 + 0.4), y_lo..y_hi)
            .drawing()?;
        Ok((chart, legend_area))
    }

    fn draw<DB: DrawingBackend>(&self, chart: &mut Chart<'_, DB>, m: &Metrics) -> Result<()> {
        let n_max = self.n_max();
        let int_label = |v: &f64| {
            if (v - v.round()).abs() < 1e-9 && *v >= 0.0 {
                format!("{}", v.round() as u64)
            } else {
                String::new()
            }
        };
        chart
            .configure_mesh()
            .x_desc("N [steps]")
            .y_desc("|P\u{2099}| [grid states]")
            .label_style((FONT_FAMILY, m.font))
            .axis_desc_style((FONT_FAMILY, m.font))
            .x_labels(n_max.clamp(2, 12))
            .y_labels(8)
            .x_label_formatter(&int_label)
            .y_label_formatter(&int_label)
            .bold_line_style(RGBColor(225, 225, 225))
            .light_line_style(RGBColor(243, 243, 243))
            .axis_style(BLACK.stroke_width(1))
            .draw()
            .drawing()?;
        // One segment N -> N + 1 at a time: the series equal at both ends
        // share it, each drawing its turn of the dashes (a series alone
        // draws it solid); after a series' convergence its segments are
        // dashed (gaps between the dashes).
        let ext = self.extended();
        let dash_px = f64::from(3 * m.font / 2);
        let width = 2 * m.stroke;
        for k in 0..n_max.saturating_sub(1) {
            let keys: Vec<Option<&[f64]>> = ext.iter().map(|v| v.get(k..=k + 1)).collect();
            for group in crate::overlap::coinciding_groups(&keys) {
                let converged = group
                    .iter()
                    .all(|&i| k + 1 >= self.series[i].basin_sizes.len());
                let gap = if converged { dash_px } else { 0.0 };
                let (x0, x1) = ((k + 1) as f64, (k + 2) as f64);
                let (y0, y1) = (ext[group[0]][k], ext[group[0]][k + 1]);
                let (a, b) = (
                    chart.backend_coord(&(x0, y0)),
                    chart.backend_coord(&(x1, y1)),
                );
                let length = f64::from(b.0 - a.0).hypot(f64::from(b.1 - a.1));
                for (j, &i) in group.iter().enumerate() {
                    let stripes = Stripes {
                        members: group.len(),
                        member: j,
                        dash_px,
                        gap_px: gap,
                    };
                    let color = rgb(SERIES_PALETTE[i]);
                    let pieces = stripes.segment((x0, y0), (x1, y1), length);
                    chart
                        .draw_series(
                            pieces.into_iter().map(|[p, q]| {
                                PathElement::new(vec![p, q], color.stroke_width(width))
                            }),
                        )
                        .drawing()?;
                }
            }
        }
        // the markers on top of every line, each on a white halo; equal
        // ones split into a sector per series
        let r = 2 * m.marker;
        let halo = r + m.stroke as i32 + 1;
        for k in 0..n_max {
            let keys: Vec<Option<&[f64]>> = self
                .series
                .iter()
                .zip(&ext)
                .map(|(s, v)| {
                    if k < s.basin_sizes.len() {
                        v.get(k..=k)
                    } else {
                        None
                    }
                })
                .collect();
            for group in crate::overlap::coinciding_groups(&keys) {
                let p = ((k + 1) as f64, ext[group[0]][k]);
                chart
                    .draw_series(std::iter::once(Circle::new(p, halo, WHITE.filled())))
                    .drawing()?;
                let n = group.len();
                for (j, &i) in group.iter().enumerate() {
                    let color = rgb(SERIES_PALETTE[i]);
                    if n == 1 {
                        chart
                            .draw_series(std::iter::once(Circle::new(p, r, color.filled())))
                            .drawing()?;
                    } else {
                        let wedge = crate::overlap::sector_offsets(r, j, n);
                        chart
                            .draw_series(std::iter::once(
                                EmptyElement::at(p) + Polygon::new(wedge, color.filled()),
                            ))
                            .drawing()?;
                    }
                }
            }
        }
        Ok(())
    }
}

/// The |P_N| axis range for data up to `y1`: from 0 (so that the heights
/// of the curves compare as the basin sizes do) to 8 % above the largest.
fn y_range(y1: f64) -> (f64, f64) {
    (0.0, y1.max(1.0) * 1.08)
}
