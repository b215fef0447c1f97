//! Figures of simulations and sweeps, as SVG text and PNG bytes, with the
//! embedded DejaVu Sans of omnicap-plot (so output does not depend on the
//! machine's fonts):
//!
//! * [`feet`]: x and y of both feet over time, support exchanges marked
//!   (paper Fig. 6a);
//! * [`top_view`]: CoM and ICP paths with the nominal (reference), modified
//!   (planned) and actual footprints, numbered by step (0: the initial
//!   support foot), and the initial swing foot (Fig. 6b);
//! * [`sweep_polar`]: the largest recoverable push per direction and
//!   controller, in m/s and over sqrt(g z0); directions whose coarse scan
//!   was not monotone are marked (a ring on the result, a cross on the
//!   smallest scanned push that failed below it).
//!
//! The top view and the polar plot keep their legend in a panel right of
//! the chart, so it covers no data. The PNG is the SVG rasterized
//! ([`omnicap_plot::svg_to_png`]).

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::sim::{InitialState, SimResult};
use crate::sweep::SweepReport;
use crate::{Result, SimError};

/// Font family of all text (omnicap-plot's embedded DejaVu Sans).
const FONT: &str = omnicap_plot::FONT_FAMILY;

const BLUE: RGBColor = RGBColor(0, 114, 178);
const VERMILLION: RGBColor = RGBColor(213, 94, 0);
const GREEN: RGBColor = RGBColor(0, 158, 115);
const PURPLE: RGBColor = RGBColor(204, 121, 167);
const ORANGE: RGBColor = RGBColor(230, 159, 0);
const GRAY: RGBColor = RGBColor(150, 150, 150);
const PALETTE: [RGBColor; 6] = [BLUE, VERMILLION, GREEN, PURPLE, ORANGE, BLACK];

/// A rendered figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Rendered {
    /// SVG document.
    pub svg: String,
    /// PNG file bytes (8-bit RGB): the SVG rasterized by resvg.
    pub png: Vec<u8>,
}

fn ensure_font() -> Result<()> {
    omnicap_plot::ensure_font().map_err(|e| SimError::Plot(e.to_string()))
}

trait Fail<T> {
    fn plot(self) -> Result<T>;
}
impl<T, E: std::fmt::Display> Fail<T> for std::result::Result<T, E> {
    fn plot(self) -> Result<T> {
        self.map_err(|e| SimError::Plot(e.to_string()))
    }
}

trait Draw {
    fn size(&self) -> (u32, u32);
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>;
}

fn render<F: Draw>(f: &F) -> Result<Rendered> {
    ensure_font()?;
    let (w, h) = f.size();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        root.fill(&WHITE).plot()?;
        f.draw(&root)?;
        root.present().plot()?;
    }
    // The PNG is the SVG rasterized (anti-aliased, embedded font only).
    let png = omnicap_plot::svg_to_png(&svg).plot()?;
    Ok(Rendered { svg, png })
}

/// The series legend of every figure: upper right, on a light box.
fn legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
) -> Result<()> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font((FONT, 16))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .plot()
}

/// Width of the legend panel right of the top view and the polar plot, px.
const PANEL_W: u32 = 330;

/// How a legend row of the side panel is drawn.
#[derive(Debug, Clone)]
enum Glyph {
    /// No mark: the row continues the one above.
    Blank,
    /// A line of dashes cycling through these colours (coinciding curves).
    Stripes(Vec<RGBColor>),
    /// A line segment of this colour and width.
    Line(RGBColor, u32),
    /// A filled disk.
    Disk(RGBColor),
    /// A circle outline of this width.
    Ring(RGBColor, u32),
    /// A dashed circle outline.
    DashedRing(RGBColor),
    /// A cross.
    Cross(RGBColor),
}

/// The legend in its own panel beside the chart, so it never covers data:
/// a box with one row per entry, from the top.
fn legend_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, Glyph)],
) -> Result<()> {
    let row = 28i32;
    let (x0, mut y) = (10i32, 30i32);
    let (aw, _) = area.dim_in_pixel();
    area.draw(&Rectangle::new(
        [
            (x0 - 4, y - row / 2 - 4),
            (aw as i32 - 8, y + entries.len() as i32 * row - row / 2 + 4),
        ],
        RGBColor(160, 160, 160).stroke_width(1),
    ))
    .plot()?;
    let style = (FONT, 16)
        .into_text_style(area)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for (label, glyph) in entries {
        let cx = x0 + 16;
        match *glyph {
            Glyph::Blank => {}
            Glyph::Stripes(ref colors) => {
                for (a, b, j) in omnicap_plot::stripe_swatch(x0 + 2, x0 + 30, colors.len()) {
                    area.draw(&PathElement::new(
                        [(a, y), (b, y)],
                        colors[j].stroke_width(CURVE_W),
                    ))
                    .plot()?;
                }
            }
            Glyph::Line(c, w) => area
                .draw(&PathElement::new(
                    [(x0 + 2, y), (x0 + 30, y)],
                    c.stroke_width(w),
                ))
                .plot()?,
            Glyph::Disk(c) => area.draw(&Circle::new((cx, y), 8, c.filled())).plot()?,
            Glyph::Ring(c, w) => area
                .draw(&Circle::new((cx, y), 8, c.stroke_width(w)))
                .plot()?,
            Glyph::DashedRing(c) => {
                for dash in omnicap_plot::dashed_ring_px((cx, y), 9) {
                    area.draw(&PathElement::new(dash, c.stroke_width(2)))
                        .plot()?;
                }
            }
            Glyph::Cross(c) => area
                .draw(&Cross::new((cx, y), 6, c.stroke_width(2)))
                .plot()?,
        }
        area.draw(&Text::new(label.clone(), (x0 + 40, y), style.clone()))
            .plot()?;
        y += row;
    }
    Ok(())
}

/// A tick label for an axis spanning `span`: enough decimals, never `-0.00`.
fn tick(v: f64, span: f64) -> String {
    let d: i32 = if span >= 0.9 {
        1
    } else if span >= 0.09 {
        2
    } else if span >= 0.009 {
        3
    } else {
        4
    };
    let half = 0.5 * 10f64.powi(-d);
    let v = if v.abs() < half { 0.0 } else { v };
    format!("{v:.*}", d as usize)
}

/// A closed circle as a polyline of 180 segments (smooth at the figure sizes).
fn circle_points(c: [f64; 2], r: f64) -> Vec<(f64, f64)> {
    (0..=180)
        .map(|i| {
            let a = f64::from(i) * std::f64::consts::TAU / 180.0;
            (c[0] + r * a.cos(), c[1] + r * a.sin())
        })
        .collect()
}

/// Ranges of `[x0, x1] x [y0, y1]`, padded, widened so that a metre has the
/// same length on both axes in a plot area of `pw x ph` pixels.
fn equal_aspect(mut b: [f64; 4], pw: f64, ph: f64) -> [f64; 4] {
    let span = (b[1] - b[0]).max(b[3] - b[2]).max(1e-3);
    let pad = 0.08 * span;
    b = [b[0] - pad, b[1] + pad, b[2] - pad, b[3] + pad];
    let scale = ((b[1] - b[0]) / pw).max((b[3] - b[2]) / ph);
    let (cx, cy) = ((b[0] + b[1]) / 2.0, (b[2] + b[3]) / 2.0);
    [
        cx - scale * pw / 2.0,
        cx + scale * pw / 2.0,
        cy - scale * ph / 2.0,
        cy + scale * ph / 2.0,
    ]
}

struct Feet<'a> {
    r: &'a SimResult,
    title: String,
}

impl Draw for Feet<'_> {
    fn size(&self) -> (u32, u32) {
        (1100, 800)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let tr = &self.r.trace;
        if tr.is_empty() {
            return Err(SimError::Plot(
                "no samples recorded (record = false)".into(),
            ));
        }
        let body = root.titled(&self.title, (FONT, 26)).plot()?;
        let areas = body.split_evenly((2, 1));
        let t_end = tr.last().map_or(1.0, |s| s.t).max(1e-3);
        for (k, area) in areas.iter().enumerate() {
            let axis = if k == 0 { "x" } else { "y" };
            let vals = tr.iter().flat_map(|s| [s.left[k], s.right[k]]);
            let (lo, hi) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
            let pad = ((hi - lo) * 0.1).max(0.01);
            let mut chart = ChartBuilder::on(area)
                .margin(12)
                .x_label_area_size(45)
                .y_label_area_size(70)
                .build_cartesian_2d(0.0..t_end, (lo - pad)..(hi + pad))
                .plot()?;
            let (sx, sy) = (t_end, hi - lo + 2.0 * pad);
            let fx = move |v: &f64| tick(*v, sx);
            let fy = move |v: &f64| tick(*v, sy);
            chart
                .configure_mesh()
                .x_label_formatter(&fx)
                .y_label_formatter(&fy)
                .x_desc("time t [s]")
                .y_desc(format!("foot {axis} [m]"))
                .label_style((FONT, 16))
                .axis_desc_style((FONT, 18))
                .light_line_style(RGBColor(240, 240, 240))
                .draw()
                .plot()?;
            for (i, &te) in self.r.support_exchanges_s.iter().enumerate() {
                let s = chart
                    .draw_series(DashedLineSeries::new(
                        [(te, lo - pad), (te, hi + pad)],
                        6,
                        4,
                        GRAY.stroke_width(1),
                    ))
                    .plot()?;
                if i == 0 && k == 0 {
                    // the legend's sample dashed like the lines (6 on, 4 off)
                    s.label("support exchange").legend(|(x, y)| {
                        EmptyElement::at((x, y))
                            + PathElement::new([(0, 0), (6, 0)], GRAY.stroke_width(1))
                            + PathElement::new([(10, 0), (16, 0)], GRAY.stroke_width(1))
                    });
                }
            }
            for (name, color, pick) in [
                ("left foot", BLUE, 0usize),
                ("right foot", VERMILLION, 1usize),
            ] {
                let pts = tr.iter().map(|s| {
                    let p = if pick == 0 { s.left } else { s.right };
                    (s.t, p[k])
                });
                let s = chart
                    .draw_series(LineSeries::new(pts, color.stroke_width(2)))
                    .plot()?;
                if k == 0 {
                    s.label(name).legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2))
                    });
                }
            }
            if k == 0 {
                legend(&mut chart)?;
            }
        }
        Ok(())
    }
}

/// Foot trajectories over time (needs a result recorded with `record = true`).
pub fn feet(r: &SimResult, title: &str) -> Result<Rendered> {
    render(&Feet {
        r,
        title: title.to_string(),
    })
}

struct TopView<'a> {
    r: &'a SimResult,
    init: &'a InitialState,
    w: f64,
    title: String,
}

impl Draw for TopView<'_> {
    fn size(&self) -> (u32, u32) {
        (1000 + PANEL_W, 900)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let r = self.r;
        let tr = &r.trace;
        if tr.is_empty() {
            return Err(SimError::Plot(
                "no samples recorded (record = false)".into(),
            ));
        }
        let w = self.w;
        let mut actual = vec![self.init.support_world];
        actual.extend(r.landings.iter().copied());
        let nominal: Vec<[f64; 2]> = r.plans.iter().map(|p| p.nominal_world).collect();
        let modified: Vec<[f64; 2]> = r.plans.iter().filter_map(|p| p.landing_world).collect();
        let mut b = [
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        let mut grow = |p: [f64; 2], pad: f64| {
            b[0] = b[0].min(p[0] - pad);
            b[1] = b[1].max(p[0] + pad);
            b[2] = b[2].min(p[1] - pad);
            b[3] = b[3].max(p[1] + pad);
        };
        for s in tr {
            grow(s.com, 0.0);
            grow(s.icp, 0.0);
        }
        for p in actual.iter().chain(&nominal).chain(&modified) {
            grow(*p, w);
        }
        grow(self.init.swing_world, w);
        let labels = step_label_positions(&actual, w);
        for p in &labels {
            grow(*p, 0.5 * w);
        }
        let (width, height) = self.size();
        let (x_lab, y_lab, margin, title_h) = (50u32, 75u32, 15u32, 40u32);
        let pw = f64::from(width - PANEL_W - y_lab - 2 * margin);
        let ph = f64::from(height - x_lab - 2 * margin - title_h);
        let [x0, x1, y0, y1] = equal_aspect(b, pw, ph);
        let body = root.titled(&self.title, (FONT, 26)).plot()?;
        let (plot_area, panel) = body.split_horizontally(width - PANEL_W);
        let mut chart = ChartBuilder::on(&plot_area)
            .margin(margin)
            .x_label_area_size(x_lab)
            .y_label_area_size(y_lab)
            .build_cartesian_2d(x0..x1, y0..y1)
            .plot()?;
        let (sx, sy) = (x1 - x0, y1 - y0);
        let fx = move |v: &f64| tick(*v, sx);
        let fy = move |v: &f64| tick(*v, sy);
        chart
            .configure_mesh()
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .x_desc("x [m]")
            .y_desc("y [m]")
            .label_style((FONT, 16))
            .axis_desc_style((FONT, 18))
            .light_line_style(RGBColor(240, 240, 240))
            .draw()
            .plot()?;
        // actual footprints: gray disks
        chart
            .draw_series(
                actual
                    .iter()
                    .map(|p| Polygon::new(circle_points(*p, w), GRAY.mix(0.55).filled())),
            )
            .plot()?;
        // nominal (reference) footprints: circles
        for p in &nominal {
            chart
                .draw_series(LineSeries::new(circle_points(*p, w), BLACK.stroke_width(1)))
                .plot()?;
        }
        // modified (planned) footprints: dashed circles
        for p in &modified {
            chart
                .draw_series(DashedLineSeries::new(
                    circle_points(*p, w),
                    5,
                    4,
                    BLACK.stroke_width(2),
                ))
                .plot()?;
        }
        chart
            .draw_series(LineSeries::new(
                tr.iter().map(|s| (s.com[0], s.com[1])),
                BLUE.stroke_width(2),
            ))
            .plot()?;
        chart
            .draw_series(LineSeries::new(
                tr.iter().map(|s| (s.icp[0], s.icp[1])),
                ORANGE.stroke_width(2),
            ))
            .plot()?;
        let sw = self.init.swing_world;
        chart
            .draw_series(std::iter::once(Cross::new(
                (sw[0], sw[1]),
                8,
                BLACK.stroke_width(2),
            )))
            .plot()?;
        // step numbers: 0 on the initial support foot, k on the k-th landing
        let number = (FONT, 17)
            .into_font()
            .style(FontStyle::Bold)
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Center));
        chart
            .draw_series(
                labels
                    .iter()
                    .enumerate()
                    .map(|(k, p)| Text::new(k.to_string(), (p[0], p[1]), number.clone())),
            )
            .plot()?;
        legend_panel(
            &panel,
            &[
                (
                    "actual footprint".into(),
                    Glyph::Disk(RGBColor(195, 195, 195)),
                ),
                ("  number: step (0 = initial support)".into(), Glyph::Blank),
                (
                    "nominal (reference) footprint".into(),
                    Glyph::Ring(BLACK, 1),
                ),
                (
                    "modified (planned) footprint".into(),
                    Glyph::DashedRing(BLACK),
                ),
                ("CoM path".into(), Glyph::Line(BLUE, 2)),
                ("ICP path".into(), Glyph::Line(ORANGE, 2)),
                ("initial swing foot".into(), Glyph::Cross(BLACK)),
            ],
        )
    }
}

/// Where the step numbers of the footprints `feet` (radius `w`, m) go: the
/// centre of each disk, unless an earlier number is nearer than `w` there;
/// then beside the disk (right, left, above, below), the first free place.
fn step_label_positions(feet: &[[f64; 2]], w: f64) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = Vec::with_capacity(feet.len());
    for c in feet {
        let free = |p: [f64; 2], out: &[[f64; 2]]| {
            out.iter().all(|q| (p[0] - q[0]).hypot(p[1] - q[1]) >= w)
        };
        let d = 1.45 * w;
        let spots = [
            *c,
            [c[0] + d, c[1]],
            [c[0] - d, c[1]],
            [c[0], c[1] + d],
            [c[0], c[1] - d],
        ];
        let p = spots
            .iter()
            .copied()
            .find(|&p| free(p, &out))
            .unwrap_or([c[0] + d, c[1] + d]);
        out.push(p);
    }
    out
}

/// Top view of the CoM and ICP paths and the footprints (foot radius `w`, m).
pub fn top_view(r: &SimResult, init: &InitialState, w: f64, title: &str) -> Result<Rendered> {
    render(&TopView {
        r,
        init,
        w,
        title: title.to_string(),
    })
}

struct Polar<'a> {
    rep: &'a SweepReport,
    title: String,
}

/// Width of the sweep curves, px.
const CURVE_W: u32 = 3;
/// Length of one dash of coinciding curves, px.
const STRIPE_PX: f64 = 12.0;
/// Font size of the ring labels, px.
const RING_FONT: u32 = 14;

/// An axis-aligned pixel box `[x0, y0, x1, y1]`.
type PxBox = [f64; 4];

/// True when the segment `a -> b` (px) meets the box (Liang-Barsky clip).
fn segment_hits_box(a: (f64, f64), b: (f64, f64), bx: &PxBox) -> bool {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - bx[0]),
        (dx, bx[2] - a.0),
        (-dy, a.1 - bx[1]),
        (dy, bx[3] - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

fn boxes_overlap(a: &PxBox, b: &PxBox) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

/// One ring label to place: the ring's centre and radius on the page and
/// the label's size, px.
#[derive(Debug, Clone, Copy)]
struct RingLabel {
    centre: (f64, f64),
    radius_px: f64,
    size: (f64, f64),
}

/// Clearances a ring label may keep from the curves, px, widest first:
/// [`place_ring_labels`] takes the widest that some place allows.
const LABEL_CLEARANCES_PX: [f64; 4] = [24.0, 12.0, 6.0, 3.0];

/// Where the ring labels go (their boxes, px): centred on their ring, or
/// just outside or inside it, at an angle (a few preferred diagonals
/// first, then every 5 degrees) where the box stays inside `bounds`, meets
/// no box of `avoid` nor an earlier label, and keeps from every curve
/// segment (`curves`, polylines in px) the widest clearance of
/// [`LABEL_CLEARANCES_PX`] that any such place allows. One angle for every
/// ring when one keeps 12 px or more from the curves; otherwise each ring
/// its own place (the previous ring's angle first, so the labels line up
/// where they can). A ring with no free place anywhere takes the place
/// meeting the fewest curve segments.
fn place_ring_labels(
    labels: &[RingLabel],
    curves: &[Vec<(f64, f64)>],
    avoid: &[PxBox],
    bounds: PxBox,
) -> Vec<PxBox> {
    let preferred = [45.0, 135.0, 315.0, 225.0];
    let mut angles: Vec<f64> = preferred.to_vec();
    angles.extend(
        (0..72)
            .map(|k| f64::from(k) * 5.0)
            .filter(|a| !preferred.contains(a)),
    );
    let shifts = [0.0, 1.0, -1.0];
    let candidates: Vec<(f64, f64)> = angles
        .iter()
        .flat_map(|&deg| shifts.iter().map(move |&sh| (deg, sh)))
        .collect();
    let spot = |l: &RingLabel, (deg, shift): (f64, f64)| -> PxBox {
        let (s, c) = deg.to_radians().sin_cos();
        let r = l.radius_px + shift * (0.5 * l.size.1 + 4.0);
        let (x, y) = (l.centre.0 + r * c, l.centre.1 - r * s);
        [
            x - 0.5 * l.size.0,
            y - 0.5 * l.size.1,
            x + 0.5 * l.size.0,
            y + 0.5 * l.size.1,
        ]
    };
    let hits = |b: &PxBox, pad: f64| -> usize {
        let padded = [b[0] - pad, b[1] - pad, b[2] + pad, b[3] + pad];
        curves
            .iter()
            .flat_map(|c| c.windows(2))
            .filter(|w| segment_hits_box(w[0], w[1], &padded))
            .count()
    };
    let free = |b: &PxBox, placed: &[PxBox], pad: f64| {
        b[0] >= bounds[0]
            && b[1] >= bounds[1]
            && b[2] <= bounds[2]
            && b[3] <= bounds[3]
            && !avoid.iter().chain(placed).any(|o| boxes_overlap(b, o))
            && hits(b, pad) == 0
    };
    // one angle and shift for all rings, when it keeps a wide clearance
    for pad in LABEL_CLEARANCES_PX.into_iter().take(2) {
        for &cand in &candidates {
            let mut placed: Vec<PxBox> = Vec::with_capacity(labels.len());
            for l in labels {
                let b = spot(l, cand);
                if !free(&b, &placed, pad) {
                    break;
                }
                placed.push(b);
            }
            if placed.len() == labels.len() {
                return placed;
            }
        }
    }
    // each ring its own place, the previous ring's first
    let mut placed: Vec<PxBox> = Vec::with_capacity(labels.len());
    let mut previous: Option<(f64, f64)> = None;
    for l in labels {
        let order: Vec<(f64, f64)> = previous
            .into_iter()
            .chain(candidates.iter().copied())
            .collect();
        let chosen = LABEL_CLEARANCES_PX
            .iter()
            .find_map(|&pad| {
                order
                    .iter()
                    .find(|&&c| free(&spot(l, c), &placed, pad))
                    .copied()
            })
            .map(|c| {
                previous = Some(c);
                spot(l, c)
            })
            .unwrap_or_else(|| {
                candidates
                    .iter()
                    .map(|&c| spot(l, c))
                    .min_by_key(|b| hits(b, 0.0))
                    .unwrap_or_else(|| spot(l, (45.0, 0.0)))
            });
        placed.push(chosen);
    }
    placed
}

impl Draw for Polar<'_> {
    fn size(&self) -> (u32, u32) {
        (1000 + PANEL_W, 1000)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let rep = self.rep;
        let r_max = rep
            .controllers
            .iter()
            .flat_map(|c| &c.rows)
            .map(|r| r.max_dv_mps)
            .fold(0.1f64, f64::max);
        let ring = if r_max > 1.0 { 0.25 } else { 0.1 };
        let lim = (r_max / ring).ceil() * ring * 1.12;
        let body = root.titled(&self.title, (FONT, 26)).plot()?;
        let (plot_area, panel) = body.split_horizontally(self.size().0 - PANEL_W);
        // equal aspect: a ring is a circle on the page
        let (x_lab, y_lab, margin) = (50u32, 70u32, 15u32);
        let (aw, ah) = plot_area.dim_in_pixel();
        let pw = f64::from(aw.saturating_sub(y_lab + 2 * margin).max(1));
        let ph = f64::from(ah.saturating_sub(x_lab + 2 * margin).max(1));
        let scale = (2.0 * lim / pw).max(2.0 * lim / ph);
        let (hx, hy) = (0.5 * scale * pw, 0.5 * scale * ph);
        let mut chart = ChartBuilder::on(&plot_area)
            .margin(margin)
            .x_label_area_size(x_lab)
            .y_label_area_size(y_lab)
            .build_cartesian_2d(-hx..hx, -hy..hy)
            .plot()?;
        let span = 2.0 * hx.max(hy);
        let f = move |v: &f64| tick(*v, span);
        chart
            .configure_mesh()
            .x_label_formatter(&f)
            .y_label_formatter(&f)
            .disable_mesh()
            .x_desc("push dv_x [m/s]")
            .y_desc("push dv_y [m/s]")
            .label_style((FONT, 16))
            .axis_desc_style((FONT, 18))
            .draw()
            .plot()?;
        // data -> page, px (affine; from the chart's corners, so that it
        // does not hold the chart borrowed)
        let (c0, c1) = (
            chart.backend_coord(&(-hx, hy)),
            chart.backend_coord(&(hx, -hy)),
        );
        let (kx, ky) = (
            f64::from(c1.0 - c0.0) / (2.0 * hx),
            f64::from(c1.1 - c0.1) / (2.0 * hy),
        );
        let px = move |p: (f64, f64)| {
            (
                f64::from(c0.0) + (p.0 + hx) * kx,
                f64::from(c0.1) + (hy - p.1) * ky,
            )
        };
        let light = RGBColor(215, 215, 215);
        let mut rings: Vec<f64> = Vec::new();
        let mut k = 1;
        while f64::from(k) * ring < lim {
            let rr = f64::from(k) * ring;
            chart
                .draw_series(LineSeries::new(circle_points([0.0, 0.0], rr), light))
                .plot()?;
            rings.push(rr);
            k += 1;
        }
        let note = format!(
            "rings: dv [m/s] (in brackets dv / \u{221a}(g z\u{2080}), \u{221a}(g z\u{2080}) = {:.3} m/s)",
            rep.sqrt_g_z0_mps
        );
        let note_at = (-hx + 0.03 * lim, -hy + 0.07 * lim);
        let note_style = (FONT, 15).into_font().color(&RGBColor(90, 90, 90));
        chart
            .draw_series(std::iter::once(Text::new(
                note.clone(),
                note_at,
                note_style.clone(),
            )))
            .plot()?;
        for a in (0..360).step_by(30) {
            let (s, c) = f64::from(a).to_radians().sin_cos();
            chart
                .draw_series(LineSeries::new([(0.0, 0.0), (lim * c, lim * s)], light))
                .plot()?;
        }
        let at = |dv: f64, deg: f64| {
            let (s, co) = deg.to_radians().sin_cos();
            (dv * co, dv * s)
        };
        // Each controller's closed curve, and for each of its segments the
        // controllers equal at both ends (omnicap_plot::coinciding_groups):
        // those draw the segment as complementary dashes, a controller
        // alone draws it solid.
        let curves: Vec<Vec<(f64, f64)>> = rep
            .controllers
            .iter()
            .map(|c| {
                let mut pts: Vec<(f64, f64)> = c
                    .rows
                    .iter()
                    .map(|r| at(r.max_dv_mps, r.direction_deg))
                    .collect();
                if let Some(&p) = pts.first() {
                    pts.push(p);
                }
                pts
            })
            .collect();
        let ends: Vec<Vec<[f64; 2]>> = rep
            .controllers
            .iter()
            .map(|c| {
                c.rows
                    .iter()
                    .map(|r| [r.direction_deg, r.max_dv_mps])
                    .collect()
            })
            .collect();
        let n_seg = curves
            .iter()
            .map(|c| c.len().saturating_sub(1))
            .max()
            .unwrap_or(0);
        for seg in 0..n_seg {
            let keys: Vec<Vec<f64>> = ends
                .iter()
                .map(|e| {
                    if seg < e.len() {
                        let (a, b) = (e[seg], e[(seg + 1) % e.len()]);
                        vec![a[0], a[1], b[0], b[1]]
                    } else {
                        Vec::new()
                    }
                })
                .collect();
            let keys: Vec<Option<&[f64]>> = keys
                .iter()
                .map(|k| {
                    if k.is_empty() {
                        None
                    } else {
                        Some(k.as_slice())
                    }
                })
                .collect();
            for group in omnicap_plot::coinciding_groups(&keys) {
                let (a, b) = (curves[group[0]][seg], curves[group[0]][seg + 1]);
                let (pa, pb) = (px(a), px(b));
                let length = (pb.0 - pa.0).hypot(pb.1 - pa.1);
                for (j, &i) in group.iter().enumerate() {
                    let color = PALETTE[i % PALETTE.len()];
                    let stripes = omnicap_plot::Stripes::member(j, group.len(), STRIPE_PX);
                    chart
                        .draw_series(stripes.segment(a, b, length).into_iter().map(|[p, q]| {
                            PathElement::new(vec![p, q], color.stroke_width(CURVE_W))
                        }))
                        .plot()?;
                }
            }
        }
        // the sampled directions: a dot per controller, split into one
        // sector per controller where they are equal
        let n_dirs = ends.iter().map(Vec::len).max().unwrap_or(0);
        for d in 0..n_dirs {
            let keys: Vec<Option<&[f64]>> = ends.iter().map(|e| e.get(d).map(|p| &p[..])).collect();
            for group in omnicap_plot::coinciding_groups(&keys) {
                let Some(&p) = curves[group[0]].get(d) else {
                    continue;
                };
                for (j, &i) in group.iter().enumerate() {
                    let color = PALETTE[i % PALETTE.len()];
                    let wedge = omnicap_plot::sector_offsets(4, j, group.len());
                    chart
                        .draw_series(std::iter::once(
                            EmptyElement::at(p) + Polygon::new(wedge, color.filled()),
                        ))
                        .plot()?;
                }
            }
        }
        let mut entries: Vec<(String, Glyph)> = Vec::new();
        let mut any_non_monotone = false;
        let mut marks_px: Vec<PxBox> = Vec::new();
        for (i, c) in rep.controllers.iter().enumerate() {
            let color = PALETTE[i % PALETTE.len()];
            entries.push((
                format!("{} (mean {:.3} m/s)", c.controller, c.mean_dv_mps),
                Glyph::Line(color, CURVE_W),
            ));
            // Directions where the coarse scan found a success above the
            // first failure: a ring on the result (the top of the highest
            // recovered band) and a cross on the first failing scan push
            // below it, joined by a dotted ray.
            for r in &c.rows {
                let Some(scan) = r.scan.filter(|s| !s.monotonic) else {
                    continue;
                };
                any_non_monotone = true;
                let a = at(r.max_dv_mps, r.direction_deg);
                let gap = scan.first_failure_mps.unwrap_or(scan.largest_success_mps);
                let b = at(gap, r.direction_deg);
                chart
                    .draw_series(DashedLineSeries::new([a, b], 3, 3, color.stroke_width(1)))
                    .plot()?;
                chart
                    .draw_series(std::iter::once(Circle::new(a, 8, color.stroke_width(2))))
                    .plot()?;
                chart
                    .draw_series(std::iter::once(Cross::new(b, 6, color.stroke_width(2))))
                    .plot()?;
                for q in [px(a), px(b)] {
                    marks_px.push([q.0 - 10.0, q.1 - 10.0, q.0 + 10.0, q.1 + 10.0]);
                }
            }
        }
        // The ring labels, each on a white box, where no curve runs.
        let label_style = (FONT, RING_FONT)
            .into_font()
            .color(&RGBColor(110, 110, 110))
            .pos(Pos::new(HPos::Center, VPos::Center));
        let centre = px((0.0, 0.0));
        let mut labels = Vec::with_capacity(rings.len());
        let mut texts = Vec::with_capacity(rings.len());
        for &rr in &rings {
            let text = format!("{rr:.2} m/s ({:.3})", rr / rep.sqrt_g_z0_mps);
            let (w, h) = root.estimate_text_size(&text, &label_style).plot()?;
            labels.push(RingLabel {
                centre,
                radius_px: px((rr, 0.0)).0 - centre.0,
                size: (f64::from(w) + 4.0, f64::from(h) + 2.0),
            });
            texts.push(text);
        }
        let (nw, nh) = root.estimate_text_size(&note, &note_style).plot()?;
        let note_px = px(note_at);
        marks_px.push([
            note_px.0,
            note_px.1,
            note_px.0 + f64::from(nw),
            note_px.1 + f64::from(nh),
        ]);
        let (lo, hi) = (px((-hx, hy)), px((hx, -hy)));
        let curves_px: Vec<Vec<(f64, f64)>> = curves
            .iter()
            .map(|c| c.iter().map(|&p| px(p)).collect())
            .collect();
        let boxes = place_ring_labels(&labels, &curves_px, &marks_px, [lo.0, lo.1, hi.0, hi.1]);
        for (b, text) in boxes.iter().zip(texts) {
            let corner = |x: f64, y: f64| (x.round() as i32, y.round() as i32);
            root.draw(&Rectangle::new(
                [corner(b[0], b[1]), corner(b[2], b[3])],
                WHITE.filled(),
            ))
            .plot()?;
            root.draw(&Text::new(
                text,
                corner(0.5 * (b[0] + b[2]), 0.5 * (b[1] + b[3])),
                label_style.clone(),
            ))
            .plot()?;
        }
        if any_non_monotone {
            entries.push((
                "not monotone: largest recovered".into(),
                Glyph::Ring(BLACK, 2),
            ));
            entries.push(("  a smaller push failed (scan)".into(), Glyph::Cross(BLACK)));
        }
        // Which controllers gave equal results, in how many directions.
        let values: Vec<Vec<f64>> = rep
            .controllers
            .iter()
            .map(|c| c.rows.iter().map(|r| r.max_dv_mps).collect())
            .collect();
        let refs: Vec<&[f64]> = values.iter().map(Vec::as_slice).collect();
        let equal = omnicap_plot::coincidences(&refs);
        if !equal.is_empty() {
            entries.push(("equal results: dashes in turn".into(), Glyph::Blank));
            for c in equal.iter().take(4) {
                let names: Vec<&str> = c
                    .series
                    .iter()
                    .map(|&i| rep.controllers[i].controller.as_str())
                    .collect();
                let colors: Vec<RGBColor> = c
                    .series
                    .iter()
                    .map(|&i| PALETTE[i % PALETTE.len()])
                    .collect();
                let mut lines = omnicap_plot::join_wrapped("", &names, 32);
                lines.push(format!("in {} of {} directions", c.points.len(), n_dirs));
                for (k, line) in lines.into_iter().enumerate() {
                    let glyph = if k == 0 {
                        Glyph::Stripes(colors.clone())
                    } else {
                        Glyph::Blank
                    };
                    entries.push((line, glyph));
                }
            }
            if equal.len() > 4 {
                entries.push((format!("and {} more groups", equal.len() - 4), Glyph::Blank));
            }
        }
        legend_panel(&panel, &entries)
    }
}

/// Polar plot of a push sweep: recoverable dv per direction per controller
/// (rings labelled in m/s and, in brackets, over sqrt(g z0)).
pub fn sweep_polar(rep: &SweepReport, title: &str) -> Result<Rendered> {
    render(&Polar {
        rep,
        title: title.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_box_intersection() {
        let b = [0.0, 0.0, 10.0, 10.0];
        assert!(segment_hits_box((-5.0, 5.0), (15.0, 5.0), &b));
        assert!(segment_hits_box((5.0, 5.0), (6.0, 6.0), &b));
        assert!(!segment_hits_box((-5.0, -5.0), (-1.0, 20.0), &b));
        assert!(!segment_hits_box((11.0, 0.0), (20.0, 10.0), &b));
        assert!(segment_hits_box((-5.0, 0.0), (5.0, 10.0), &b));
        // passes the corner outside, and through it
        assert!(!segment_hits_box((-5.0, 4.0), (4.0, -5.0), &b));
        assert!(segment_hits_box((-5.0, 6.0), (6.0, -5.0), &b));
    }

    /// A closed polyline of a circle of radius `r` px about `c`.
    fn ring_px(c: (f64, f64), r: f64) -> Vec<(f64, f64)> {
        (0..=96)
            .map(|k| {
                let t = std::f64::consts::TAU * f64::from(k) / 96.0;
                (c.0 + r * t.cos(), c.1 - r * t.sin())
            })
            .collect()
    }

    /// Curves on some rings and across others: every label box is clear of
    /// every curve segment, inside the bounds and apart from the others.
    #[test]
    fn ring_labels_are_placed_off_the_curves() {
        let c = (500.0, 500.0);
        let labels: Vec<RingLabel> = [70.0, 140.0, 210.0, 280.0, 350.0]
            .iter()
            .map(|&r| RingLabel {
                centre: c,
                radius_px: r,
                size: (110.0, 16.0),
            })
            .collect();
        // one curve on ring 3, one on ring 5, one lopsided across rings 2-4
        let lopsided: Vec<(f64, f64)> = (0..=48)
            .map(|k| {
                let t = std::f64::consts::TAU * f64::from(k) / 48.0;
                let r = 210.0 + 80.0 * t.sin();
                (c.0 + r * t.cos(), c.1 - r * t.sin())
            })
            .collect();
        let curves = vec![ring_px(c, 210.0), ring_px(c, 350.0), lopsided];
        let bounds = [50.0, 50.0, 950.0, 950.0];
        let boxes = place_ring_labels(&labels, &curves, &[], bounds);
        assert_eq!(boxes.len(), labels.len());
        for (i, b) in boxes.iter().enumerate() {
            for curve in &curves {
                for w in curve.windows(2) {
                    assert!(
                        !segment_hits_box(w[0], w[1], b),
                        "label {i} at {b:?} on {w:?}"
                    );
                }
            }
            assert!(
                b[0] >= bounds[0] && b[2] <= bounds[2] && b[1] >= bounds[1] && b[3] <= bounds[3]
            );
            for o in &boxes[..i] {
                assert!(!boxes_overlap(b, o), "labels overlap: {b:?} {o:?}");
            }
        }
    }
}
