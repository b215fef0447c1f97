//! Shared rendering machinery: the page layout (title, equal-aspect chart,
//! legend panel), SVG and PNG output, and drawing helpers in data units.

use std::f64::consts::TAU;
use std::sync::{Arc, OnceLock};

use resvg::{tiny_skia, usvg};

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::{DrawResult, PlotError, Result};
use crate::style::{EMBEDDED_FONT_NAME, FONT_BYTES, FONT_FAMILY, Size, ensure_font, rgb};

/// The chart type all figures draw on: metres on both axes.
pub(crate) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Pixel sizes derived from the image size.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Metrics {
    pub font: u32,
    pub title_font: u32,
    pub marker: i32,
    pub margin: u32,
    pub stroke: u32,
}

impl Metrics {
    pub fn new(size: Size) -> Self {
        let side = f64::from(size.width.min(size.height));
        let font = (side * 0.027).round().clamp(10.0, 48.0) as u32;
        Metrics {
            font,
            title_font: (f64::from(font) * 1.3).round() as u32,
            marker: (side / 220.0).round().clamp(2.0, 12.0) as i32,
            margin: (side * 0.02).round().clamp(6.0, 40.0) as u32,
            stroke: (side / 400.0).round().clamp(1.0, 6.0) as u32,
        }
    }
}

/// How a legend entry is drawn.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Mark {
    /// A filled marker.
    Dot(RGBColor),
    /// A circle outline.
    Ring(RGBColor),
    /// A dashed circle outline.
    DashedRing(RGBColor),
    /// A dashed square outline (a sole about the ICP).
    DashedBox(RGBColor),
    /// A cross.
    Cross(RGBColor),
    /// A filled square with an outline.
    Patch(RGBColor),
    /// A small white disk with a thin outline of this colour.
    OpenDot(RGBColor),
    /// A dashed line.
    Dashes(RGBColor),
    /// A line of dashes cycling through these colours (coinciding curves).
    Stripes(Vec<RGBColor>),
    /// No mark (a row of text only).
    Blank,
}

/// One legend row.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LegendEntry {
    pub label: String,
    pub mark: Mark,
}

impl LegendEntry {
    pub fn new(label: impl Into<String>, mark: Mark) -> Self {
        LegendEntry {
            label: label.into(),
            mark,
        }
    }
}

/// What the layout needs to know of a figure.
#[derive(Debug, Clone)]
pub(crate) struct Scene {
    pub title: String,
    /// Data bounding box `[x_min, x_max, y_min, y_max]`, m, before padding.
    pub bbox: [f64; 4],
    pub x_desc: String,
    pub y_desc: String,
    pub legend_title: Option<String>,
    pub legend: Vec<LegendEntry>,
}

/// A figure the renderer can draw.
pub(crate) trait Figure {
    /// Validates the data and describes the page.
    fn scene(&self) -> Result<Scene>;
    /// Draws the data on the chart (after the mesh).
    fn draw_data<DB: DrawingBackend>(&self, chart: &mut Chart<'_, DB>, m: &Metrics) -> Result<()>;
}

/// What the layout of a figure of several panels needs to know: one title,
/// one legend, one data box (the same axes in every panel) and a subtitle
/// per panel.
#[derive(Debug, Clone)]
pub(crate) struct PanelScene {
    pub scene: Scene,
    pub subtitles: Vec<String>,
}

/// A figure of several equal-aspect panels side by side, sharing axes,
/// colour scale and legend.
pub(crate) trait PanelFigure {
    /// Validates the data and describes the page.
    fn panel_scene(&self) -> Result<PanelScene>;
    /// Draws the data of panel `k` on its chart (after the mesh).
    fn draw_panel<DB: DrawingBackend>(
        &self,
        k: usize,
        chart: &mut Chart<'_, DB>,
        m: &Metrics,
    ) -> Result<()>;
}

/// Renders a panel figure to an SVG document.
pub(crate) fn svg_panels<F: PanelFigure>(figure: &F, size: Size) -> Result<String> {
    size.validate()?;
    ensure_font()?;
    let scene = figure.panel_scene()?;
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (size.width, size.height)).into_drawing_area();
        let m = Metrics::new(size);
        root.fill(&rgb(crate::style::BACKGROUND_RGB)).drawing()?;
        let (charts, legend_area) = layout_panels(&scene, &root, &m)?;
        for (k, mut chart) in charts.into_iter().enumerate() {
            draw_mesh(&mut chart, &scene.scene, &m)?;
            figure.draw_panel(k, &mut chart, &m)?;
        }
        draw_legend(&scene.scene, &legend_area, &m)?;
        root.present().drawing()?;
    }
    Ok(out)
}

/// Renders a panel figure to PNG bytes (its SVG rasterized).
pub(crate) fn png_panels<F: PanelFigure>(figure: &F, size: Size) -> Result<Vec<u8>> {
    svg_to_png(&svg_panels(figure, size)?)
}

/// The pixel where the data point `(x, y)` (m) lands in panel `k`.
pub(crate) fn pixel_of_panel<F: PanelFigure>(
    figure: &F,
    size: Size,
    k: usize,
    x: f64,
    y: f64,
) -> Result<(i32, i32)> {
    size.validate()?;
    ensure_font()?;
    finite("point", &[x, y])?;
    let scene = figure.panel_scene()?;
    let mut sink = String::new();
    let root = SVGBackend::with_string(&mut sink, (size.width, size.height)).into_drawing_area();
    let m = Metrics::new(size);
    let (charts, _) = layout_panels(&scene, &root, &m)?;
    let n = charts.len();
    let chart = charts
        .into_iter()
        .nth(k)
        .ok_or_else(|| PlotError::data("panel", format!("index {k} is out of range (0..{n})")))?;
    Ok(chart.backend_coord(&(x, y)))
}

/// The charts of the panels, left to right, and the legend's area.
type PanelCharts<'a, DB> = (Vec<Chart<'a, DB>>, DrawingArea<DB, Shift>);

/// Title, one equal-aspect chart per panel (the same data ranges in each)
/// and the legend panel on the right.
fn layout_panels<'a, DB: DrawingBackend + 'a>(
    ps: &PanelScene,
    root: &DrawingArea<DB, Shift>,
    m: &Metrics,
) -> Result<PanelCharts<'a, DB>> {
    let n = ps.subtitles.len();
    if n == 0 {
        return Err(PlotError::data("panels", "needs at least one panel"));
    }
    let scene = &ps.scene;
    let body = if scene.title.is_empty() {
        root.clone()
    } else {
        root.titled(&scene.title, (FONT_FAMILY, m.title_font))
            .drawing()?
    };
    let (aw, _) = body.dim_in_pixel();
    let legend_w = legend_width(scene, root, m, aw)?;
    let (plot_area, legend_area) = body.split_horizontally(aw.saturating_sub(legend_w));
    let columns = plot_area.split_evenly((1, n));
    let x_label_area = 3 * m.font;
    let y_label_area = 4 * m.font + m.font / 2;
    let mut areas = Vec::with_capacity(n);
    let (mut pw, mut ph) = (f64::INFINITY, f64::INFINITY);
    for (column, subtitle) in columns.iter().zip(&ps.subtitles) {
        let area = column.titled(subtitle, (FONT_FAMILY, m.font)).drawing()?;
        let (w, h) = area.dim_in_pixel();
        pw = pw.min(f64::from(w) - f64::from(2 * m.margin + y_label_area));
        ph = ph.min(f64::from(h) - f64::from(2 * m.margin + x_label_area));
        areas.push(area);
    }
    if pw < 40.0 || ph < 40.0 {
        return Err(PlotError::InvalidSize {
            width: root.dim_in_pixel().0,
            height: root.dim_in_pixel().1,
            reason: format!("too small for {n} panels and their legend"),
        });
    }
    let [x0, x1, y0, y1] = equal_aspect(scene.bbox, pw, ph)?;
    let charts = areas
        .iter()
        .map(|area| {
            ChartBuilder::on(area)
                .margin(m.margin)
                .x_label_area_size(x_label_area)
                .y_label_area_size(y_label_area)
                .build_cartesian_2d(x0..x1, y0..y1)
                .drawing()
        })
        .collect::<Result<Vec<_>>>()?;
    Ok((charts, legend_area))
}

/// Width of the legend panel: the widest label plus its mark, at most 45 %
/// of `available` pixels.
fn legend_width<DB: DrawingBackend>(
    scene: &Scene,
    root: &DrawingArea<DB, Shift>,
    m: &Metrics,
    available: u32,
) -> Result<u32> {
    let text = (FONT_FAMILY, m.font).into_text_style(root);
    let mut widest = 0u32;
    for label in scene
        .legend
        .iter()
        .map(|e| e.label.as_str())
        .chain(scene.legend_title.as_deref())
    {
        let (tw, _) = root.estimate_text_size(label, &text).drawing()?;
        widest = widest.max(tw);
    }
    Ok((widest + 3 * m.font + 2 * m.margin).min(available * 9 / 20))
}

/// Renders to an SVG document.
pub(crate) fn svg<F: Figure>(figure: &F, size: Size) -> Result<String> {
    size.validate()?;
    ensure_font()?;
    let scene = figure.scene()?;
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (size.width, size.height)).into_drawing_area();
        draw_page(figure, &scene, &root, size)?;
        root.present().drawing()?;
    }
    tracing::debug!(
        width = size.width,
        height = size.height,
        bytes = out.len(),
        "rendered SVG"
    );
    Ok(out)
}

/// Renders to PNG bytes: the SVG of [`svg`] rasterized by [`svg_to_png`],
/// so the PNG is the same (anti-aliased) picture as the SVG.
pub(crate) fn png<F: Figure>(figure: &F, size: Size) -> Result<Vec<u8>> {
    let svg = svg(figure, size)?;
    svg_to_png(&svg)
}

/// The font database of the rasterizer: only the embedded DejaVu Sans,
/// which also stands for the generic families, so no system font is ever
/// consulted and the pixels do not depend on the machine.
fn font_database() -> Arc<usvg::fontdb::Database> {
    static DB: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_font_data(FONT_BYTES.to_vec());
        db.set_sans_serif_family(EMBEDDED_FONT_NAME);
        db.set_serif_family(EMBEDDED_FONT_NAME);
        db.set_monospace_family(EMBEDDED_FONT_NAME);
        db.set_cursive_family(EMBEDDED_FONT_NAME);
        db.set_fantasy_family(EMBEDDED_FONT_NAME);
        Arc::new(db)
    })
    .clone()
}

/// Rasterizes an SVG document with resvg (anti-aliased) on a white page and
/// encodes it as an 8-bit RGB PNG without metadata chunks. Text uses only
/// the embedded font: the same SVG gives the same bytes on every machine.
///
/// The image has the SVG's own size (`width` / `height` attributes, px).
pub fn svg_to_png(svg: &str) -> Result<Vec<u8>> {
    let options = usvg::Options {
        fontdb: font_database(),
        font_family: EMBEDDED_FONT_NAME.to_owned(),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &options).map_err(|e| PlotError::Svg(e.to_string()))?;
    let size = tree.size().to_int_size();
    let (w, h) = (size.width(), size.height());
    Size::new(w, h).validate()?;
    let mut pixmap = tiny_skia::Pixmap::new(w, h).ok_or_else(|| PlotError::InvalidSize {
        width: w,
        height: h,
        reason: "no pixel buffer of this size".into(),
    })?;
    let (br, bg, bb) = crate::style::BACKGROUND_RGB;
    pixmap.fill(tiny_skia::Color::from_rgba8(br, bg, bb, 255));
    resvg::render(
        &tree,
        tiny_skia::Transform::identity(),
        &mut pixmap.as_mut(),
    );
    // The page is opaque, so premultiplied RGBA is plain RGBA: drop alpha.
    let rgb: Vec<u8> = pixmap
        .data()
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    let out = encode_png_rgb(w, h, &rgb)?;
    tracing::debug!(width = w, height = h, bytes = out.len(), "rasterized SVG");
    Ok(out)
}

/// The pixel (SVG user units and PNG pixels alike) where the data point
/// `(x, y)` (m) lands in a figure of this size.
pub(crate) fn pixel_of<F: Figure>(figure: &F, size: Size, x: f64, y: f64) -> Result<(i32, i32)> {
    size.validate()?;
    ensure_font()?;
    if !(x.is_finite() && y.is_finite()) {
        return Err(PlotError::data(
            "point",
            format!("must be finite, got ({x}, {y})"),
        ));
    }
    let scene = figure.scene()?;
    let mut sink = String::new();
    let root = SVGBackend::with_string(&mut sink, (size.width, size.height)).into_drawing_area();
    let m = Metrics::new(size);
    let (chart, _legend) = layout(&scene, &root, &m)?;
    Ok(chart.backend_coord(&(x, y)))
}

/// Builds the title, the equal-aspect chart and the legend panel.
fn layout<'a, DB: DrawingBackend + 'a>(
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
    let legend_w = legend_width(scene, root, m, aw)?;
    let (plot_area, legend_area) = body.split_horizontally(aw.saturating_sub(legend_w));

    let x_label_area = 3 * m.font;
    let y_label_area = 4 * m.font + m.font / 2;
    let (pw, _) = plot_area.dim_in_pixel();
    let pw = f64::from(pw) - f64::from(2 * m.margin + y_label_area);
    let ph = f64::from(ah) - f64::from(2 * m.margin + x_label_area);
    if pw < 40.0 || ph < 40.0 {
        return Err(PlotError::InvalidSize {
            width: root.dim_in_pixel().0,
            height: root.dim_in_pixel().1,
            reason: "too small for the plot and its legend".into(),
        });
    }
    let [x0, x1, y0, y1] = equal_aspect(scene.bbox, pw, ph)?;
    let chart = ChartBuilder::on(&plot_area)
        .margin(m.margin)
        .x_label_area_size(x_label_area)
        .y_label_area_size(y_label_area)
        .build_cartesian_2d(x0..x1, y0..y1)
        .drawing()?;
    Ok((chart, legend_area))
}

/// Pads the bounding box by 6 % and widens one side so that one metre has
/// the same length in pixels on both axes.
fn equal_aspect(bbox: [f64; 4], pw: f64, ph: f64) -> Result<[f64; 4]> {
    let [x0, x1, y0, y1] = bbox;
    if !bbox.iter().all(|v| v.is_finite()) || x1 < x0 || y1 < y0 {
        return Err(PlotError::data(
            "bbox",
            format!("no finite extent: {bbox:?}"),
        ));
    }
    let span = (x1 - x0).max(y1 - y0).max(1e-6);
    let pad = 0.06 * span;
    let (dx, dy) = ((x1 - x0) + 2.0 * pad, (y1 - y0) + 2.0 * pad);
    let scale = (dx / pw).max(dy / ph);
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let (hx, hy) = (scale * pw / 2.0, scale * ph / 2.0);
    Ok([cx - hx, cx + hx, cy - hy, cy + hy])
}

/// Decimal places for tick labels of an axis spanning `span` metres.
fn decimals(span: f64) -> usize {
    if span >= 0.5 {
        2
    } else if span >= 0.05 {
        3
    } else {
        4
    }
}

/// A tick label with `d` decimals; values that round to zero print as
/// `0.00...`, never `-0.00...`.
fn tick_label(v: f64, d: usize) -> String {
    let half_ulp = 0.5 * 10f64.powi(-(d as i32));
    let v = if v.abs() < half_ulp { 0.0 } else { v };
    format!("{v:.d$}")
}

fn draw_page<DB: DrawingBackend, F: Figure>(
    figure: &F,
    scene: &Scene,
    root: &DrawingArea<DB, Shift>,
    size: Size,
) -> Result<()> {
    let m = Metrics::new(size);
    root.fill(&rgb(crate::style::BACKGROUND_RGB)).drawing()?;
    let (mut chart, legend_area) = layout(scene, root, &m)?;
    draw_mesh(&mut chart, scene, &m)?;
    figure.draw_data(&mut chart, &m)?;
    draw_legend(scene, &legend_area, &m)
}

/// The grid, axes, tick labels (decimals fitted to the range) and axis
/// descriptions of a chart in metres.
fn draw_mesh<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    scene: &Scene,
    m: &Metrics,
) -> Result<()> {
    let (xr, yr) = (chart.x_range(), chart.y_range());
    let (dx, dy) = (decimals(xr.end - xr.start), decimals(yr.end - yr.start));
    let fx = move |v: &f64| tick_label(*v, dx);
    let fy = move |v: &f64| tick_label(*v, dy);
    chart
        .configure_mesh()
        .x_desc(scene.x_desc.as_str())
        .y_desc(scene.y_desc.as_str())
        .label_style((FONT_FAMILY, m.font))
        .axis_desc_style((FONT_FAMILY, m.font))
        .x_labels(7)
        .y_labels(7)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .bold_line_style(RGBColor(225, 225, 225))
        .light_line_style(RGBColor(243, 243, 243))
        .axis_style(BLACK.stroke_width(1))
        .draw()
        .drawing()?;
    Ok(())
}

pub(crate) fn draw_legend<DB: DrawingBackend>(
    scene: &Scene,
    area: &DrawingArea<DB, Shift>,
    m: &Metrics,
) -> Result<()> {
    let font = m.font as i32;
    let row = font * 8 / 5;
    let x0 = m.margin as i32 / 2;
    let mark_w = 2 * font;
    let mut y = m.margin as i32 + font / 2;
    let style = (FONT_FAMILY, m.font)
        .into_text_style(area)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let rows = scene.legend.len() as i32 + i32::from(scene.legend_title.is_some());
    if rows == 0 {
        return Ok(());
    }
    let (aw, _) = area.dim_in_pixel();
    let box_right = aw as i32 - m.margin as i32 / 2;
    area.draw(&Rectangle::new(
        [
            (x0 - font / 3, y - row / 2 - font / 4),
            (box_right, y + rows * row - row / 2 + font / 4),
        ],
        RGBColor(160, 160, 160).stroke_width(1),
    ))
    .drawing()?;
    if let Some(t) = &scene.legend_title {
        area.draw(&Text::new(t.clone(), (x0, y), style.clone()))
            .drawing()?;
        y += row;
    }
    for entry in &scene.legend {
        let cx = x0 + mark_w / 2;
        let half = font / 2;
        match &entry.mark {
            Mark::Dot(c) => area
                .draw(&Circle::new(
                    (cx, y),
                    m.marker.max(half * 2 / 3),
                    c.filled(),
                ))
                .drawing()?,
            Mark::Ring(c) => area
                .draw(&Circle::new((cx, y), half, c.stroke_width(2 * m.stroke)))
                .drawing()?,
            Mark::DashedRing(c) => {
                for dash in dashed_ring_px((cx, y), half) {
                    area.draw(&PathElement::new(dash, c.stroke_width(m.stroke)))
                        .drawing()?;
                }
                area.draw(&Circle::new((cx, y), icp_dot_px(m), c.filled()))
                    .drawing()?;
            }
            Mark::DashedBox(c) => {
                // two dashes per side, the corners drawn
                let q = half / 2;
                let (l, r, t, b) = (cx - half, cx + half, y - half, y + half);
                let dashes = [
                    [(l, t), (l + q, t)],
                    [(r - q, t), (r, t)],
                    [(r, t), (r, t + q)],
                    [(r, b - q), (r, b)],
                    [(r, b), (r - q, b)],
                    [(l + q, b), (l, b)],
                    [(l, b), (l, b - q)],
                    [(l, t + q), (l, t)],
                ];
                for d in dashes {
                    area.draw(&PathElement::new(d.to_vec(), c.stroke_width(m.stroke)))
                        .drawing()?;
                }
            }
            Mark::OpenDot(c) => {
                let r = m.marker.max(half / 2);
                area.draw(&Circle::new((cx, y), r, WHITE.filled()))
                    .drawing()?;
                area.draw(&Circle::new((cx, y), r, c.stroke_width(1)))
                    .drawing()?;
            }
            Mark::Cross(c) => {
                let (gap, reach) = cross_offsets(m);
                let scale = f64::from(half) / f64::from(reach);
                let gap = (f64::from(gap) * scale).round() as i32;
                for arm in cross_arms(gap, half) {
                    area.draw(
                        &(EmptyElement::at((cx, y))
                            + PathElement::new(arm, c.stroke_width(2 * m.stroke))),
                    )
                    .drawing()?;
                }
            }
            Mark::Dashes(c) => {
                let dash = (mark_w / 5).max(2);
                let mut x = cx - mark_w / 2;
                while x < cx + mark_w / 2 {
                    let end = (x + dash).min(cx + mark_w / 2);
                    area.draw(&PathElement::new(
                        [(x, y), (end, y)],
                        c.stroke_width(m.stroke),
                    ))
                    .drawing()?;
                    x += 2 * dash;
                }
            }
            Mark::Blank => {}
            Mark::Stripes(colors) => {
                let (x0, x1) = (cx - mark_w / 2, cx + mark_w / 2);
                for (a, b, j) in crate::overlap::stripe_swatch(x0, x1, colors.len()) {
                    area.draw(&PathElement::new(
                        [(a, y), (b, y)],
                        colors[j].stroke_width(2 * m.stroke),
                    ))
                    .drawing()?;
                }
            }
            Mark::Patch(c) => {
                let rect = [(cx - half, y - half), (cx + half, y + half)];
                area.draw(&Rectangle::new(rect, c.filled())).drawing()?;
                area.draw(&Rectangle::new(rect, BLACK.stroke_width(1)))
                    .drawing()?;
            }
        }
        area.draw(&Text::new(
            entry.label.clone(),
            (x0 + mark_w + font / 2, y),
            style.clone(),
        ))
        .drawing()?;
        y += row;
    }
    Ok(())
}

/// The legend's dashed circle (a planned footprint, the ICP's disk) of
/// radius `r_px` about `center` (px): six dashes, each a twelfth of the
/// circle from angle 0 on (every other twelfth), as four points. The one
/// dashed-ring sample of every legend (omnicap-plot's legend panel,
/// omnicap-sim's top view).
pub fn dashed_ring_px(center: (i32, i32), r_px: i32) -> Vec<[(i32, i32); 4]> {
    let n = 12;
    let r = f64::from(r_px);
    (0..n)
        .step_by(2)
        .map(|k| {
            [0, 1, 2, 3].map(|s| {
                let t = TAU * (f64::from(k) + f64::from(s) / 3.0) / f64::from(n);
                (
                    center.0 + (r * t.cos()).round() as i32,
                    center.1 + (r * t.sin()).round() as i32,
                )
            })
        })
        .collect()
}

// ---------------------------------------------------------------------------
// Drawing helpers in data units (metres).

/// Points of an arc of radius `r` about `c` from `t0` to `t1` (rad),
/// about one point per `step` radians, both ends included.
pub(crate) fn arc(c: (f64, f64), r: f64, t0: f64, t1: f64, step: f64) -> Vec<(f64, f64)> {
    let n = (((t1 - t0).abs() / step).ceil() as usize).clamp(1, 4096);
    (0..=n)
        .map(|k| {
            let t = t0 + (t1 - t0) * k as f64 / n as f64;
            (c.0 + r * t.cos(), c.1 + r * t.sin())
        })
        .collect()
}

/// Closed outline of the annular sector `r0..r1 x t0..t1` about the origin.
pub(crate) fn sector(r0: f64, r1: f64, t0: f64, t1: f64, step: f64) -> Vec<(f64, f64)> {
    let mut pts = arc((0.0, 0.0), r1, t0, t1, step);
    let mut inner = arc((0.0, 0.0), r0, t1, t0, step);
    pts.append(&mut inner);
    pts
}

/// Draws a closed polyline.
pub(crate) fn outline<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    mut pts: Vec<(f64, f64)>,
    style: ShapeStyle,
) -> Result<()> {
    if let Some(&first) = pts.first() {
        pts.push(first);
    }
    chart
        .draw_series(std::iter::once(PathElement::new(pts, style)))
        .drawing()?;
    Ok(())
}

/// Fills a polygon.
pub(crate) fn fill<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    pts: Vec<(f64, f64)>,
    color: RGBColor,
) -> Result<()> {
    chart
        .draw_series(std::iter::once(Polygon::new(pts, color.filled())))
        .drawing()?;
    Ok(())
}

/// A circle of radius `r` (m) drawn as a polyline of 360 segments: smooth
/// for the wide rings of Fig. 5, yet long enough chords that plotters'
/// whole-pixel vertices do not make the outline fuzzy.
pub(crate) fn circle<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    c: (f64, f64),
    r: f64,
    style: ShapeStyle,
) -> Result<()> {
    let mut pts = arc(c, r, 0.0, TAU, TAU / 360.0);
    pts.pop();
    outline(chart, pts, style)
}

/// A dashed circle of radius `r` (m): 24 dashes and gaps.
pub(crate) fn dashed_circle<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    c: (f64, f64),
    r: f64,
    style: ShapeStyle,
) -> Result<()> {
    let n = 48;
    let dashes = (0..n).step_by(2).map(|k| {
        let t0 = TAU * f64::from(k) / f64::from(n);
        let t1 = TAU * f64::from(k + 1) / f64::from(n);
        PathElement::new(arc(c, r, t0, t1, TAU / 360.0), style)
    });
    chart.draw_series(dashes).drawing()?;
    Ok(())
}

/// A dashed closed polygon: each side cut into dashes and gaps of about
/// 1/24 of the perimeter each (as [`dashed_circle`]'s), a dash at every
/// corner.
pub(crate) fn dashed_polygon<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    pts: Vec<(f64, f64)>,
    style: ShapeStyle,
) -> Result<()> {
    let n = pts.len();
    let sides: Vec<((f64, f64), (f64, f64))> = (0..n).map(|k| (pts[k], pts[(k + 1) % n])).collect();
    let perimeter: f64 = sides
        .iter()
        .map(|&(a, b)| (b.0 - a.0).hypot(b.1 - a.1))
        .sum();
    let mut dashes = Vec::new();
    for &(a, b) in &sides {
        let len = (b.0 - a.0).hypot(b.1 - a.1);
        // an odd number of pieces: dash, gap, ..., dash
        let pieces = 2 * ((len / perimeter * 24.0 / 2.0).round() as usize).max(1) + 1;
        let at = |t: f64| (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
        for k in (0..pieces).step_by(2) {
            let t0 = k as f64 / pieces as f64;
            let t1 = (k + 1) as f64 / pieces as f64;
            dashes.push(PathElement::new(vec![at(t0), at(t1)], style));
        }
    }
    chart.draw_series(dashes).drawing()?;
    Ok(())
}

/// Filled disk of radius `r` (m) with a black outline.
pub(crate) fn disk<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    c: (f64, f64),
    r: f64,
    color: RGBColor,
    m: &Metrics,
) -> Result<()> {
    let mut pts = arc(c, r, 0.0, TAU, TAU / 180.0);
    pts.pop();
    fill(chart, pts, color)?;
    circle(chart, c, r, BLACK.stroke_width(m.stroke))
}

/// Filled markers of `m.marker` pixels at the given points.
pub(crate) fn dots<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    pts: &[(f64, f64)],
    color: RGBColor,
    m: &Metrics,
) -> Result<()> {
    let r = m.marker;
    chart
        .draw_series(pts.iter().map(|&p| Circle::new(p, r, color.filled())))
        .drawing()?;
    Ok(())
}

/// White disks one stroke wider than the markers of [`dots`], drawn under
/// them so that markers stand out over lines and crosses.
pub(crate) fn halos<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    pts: &[(f64, f64)],
    m: &Metrics,
) -> Result<()> {
    let r = m.marker + m.stroke as i32 + 1;
    chart
        .draw_series(pts.iter().map(|&p| Circle::new(p, r, WHITE.filled())))
        .drawing()?;
    Ok(())
}

/// Radius of the dot at the ICP (in the figures and the legend), px.
pub(crate) fn icp_dot_px(m: &Metrics) -> i32 {
    (m.marker * 2 / 3).max(2)
}

/// Where the arms of the swing-foot cross start and end, as x and y
/// offsets from its centre, px: they start outside a marker at the centre
/// (its radius and halo), so the cross can be drawn above the landing
/// markers without hiding the one at the swing foot itself (paper Fig. 4,
/// Case 3: a small region next to the swing foot).
pub(crate) fn cross_offsets(m: &Metrics) -> (i32, i32) {
    let gap = m.marker + 1;
    (gap, gap + m.marker * 2 + 2)
}

/// The four diagonal arms of a cross with a hollow centre, from `gap` to
/// `reach` px (x and y offsets) from its centre.
fn cross_arms(gap: i32, reach: i32) -> [Vec<(i32, i32)>; 4] {
    [(1, 1), (1, -1), (-1, 1), (-1, -1)]
        .map(|(sx, sy)| vec![(sx * gap, sy * gap), (sx * reach, sy * reach)])
}

/// The swing-foot cross: four black arms about a hollow centre (see
/// [`cross_offsets`]), each on a white rim so that it shows over the
/// markers, lines and fills under it. Drawn last, above the data.
pub(crate) fn cross<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    p: (f64, f64),
    m: &Metrics,
) -> Result<()> {
    let (gap, reach) = cross_offsets(m);
    let width = 2 * m.stroke;
    for (color, w, g, r) in [
        (WHITE, width + 2, gap - 1, reach + 1),
        (BLACK, width, gap, reach),
    ] {
        chart
            .draw_series(
                cross_arms(g, r)
                    .into_iter()
                    .map(|arm| EmptyElement::at(p) + PathElement::new(arm, color.stroke_width(w))),
            )
            .drawing()?;
    }
    Ok(())
}

/// Grows `bbox` to contain `(x, y)`.
pub(crate) fn include(bbox: &mut [f64; 4], x: f64, y: f64) {
    bbox[0] = bbox[0].min(x);
    bbox[1] = bbox[1].max(x);
    bbox[2] = bbox[2].min(y);
    bbox[3] = bbox[3].max(y);
}

/// An empty bounding box for [`include`].
pub(crate) const EMPTY_BBOX: [f64; 4] = [
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::INFINITY,
    f64::NEG_INFINITY,
];

/// Checks that every value is finite.
pub(crate) fn finite(field: &'static str, values: &[f64]) -> Result<()> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(PlotError::data(
            field,
            format!("must be finite, got {values:?}"),
        ))
    }
}

/// Encodes 8-bit RGB pixels (row-major, `3 * width * height` bytes) as a PNG
/// file without metadata chunks, so equal pixels give equal bytes.
pub fn encode_png_rgb(width: u32, height: u32, pixels: &[u8]) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    {
        let mut encoder = ::png::Encoder::new(&mut out, width, height);
        encoder.set_color(::png::ColorType::Rgb);
        encoder.set_depth(::png::BitDepth::Eight);
        encoder.set_compression(::png::Compression::Default);
        let mut writer = encoder
            .write_header()
            .map_err(|e| PlotError::Png(e.to_string()))?;
        writer
            .write_image_data(pixels)
            .map_err(|e| PlotError::Png(e.to_string()))?;
        writer.finish().map_err(|e| PlotError::Png(e.to_string()))?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Six dashes, every other twelfth of the circle from angle 0 (y down:
    /// the first turns clockwise on the page), each on the circle.
    #[test]
    fn the_dashed_ring_is_every_other_twelfth() {
        let dashes = dashed_ring_px((100, 50), 9);
        assert_eq!(dashes.len(), 6);
        assert_eq!(dashes[0][0], (109, 50));
        assert_eq!(dashes[3][0], (91, 50));
        // the first dash ends a twelfth on, at 30 degrees (9 sin 30 deg
        // is just under 4.5 in floating point)
        assert_eq!(dashes[0][3], (108, 54));
        for p in dashes.iter().flatten() {
            let r = f64::from(p.0 - 100).hypot(f64::from(p.1 - 50));
            assert!((r - 9.0).abs() <= 0.75, "{p:?} at {r}");
        }
    }
}
