#![allow(clippy::unwrap_used, clippy::expect_used)]
//! What a reader must be able to see: the swing-foot cross above the
//! regions, a basin-growth axis from 0 whose heights compare as the sizes
//! do, and coinciding curves that stay visible, the legend saying they
//! coincide.

use omnicap_core::Polar;
use omnicap_plot::{
    BasinGrowthFigure, Geometry, GrowthSeries, RegionFigure, SERIES_PALETTE, Size, level_rgb,
};

fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(bytes);
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

fn pixel(img: &(u32, u32, Vec<u8>), x: i32, y: i32) -> (u8, u8, u8) {
    let i = (y as usize * img.0 as usize + x as usize) * 3;
    (img.2[i], img.2[i + 1], img.2[i + 2])
}

fn has_text(svg: &str, text: &str) -> bool {
    svg.contains(&format!(">\n{text}\n</text>"))
}

fn hex((r, g, b): (u8, u8, u8)) -> String {
    format!("#{r:02X}{g:02X}{b:02X}")
}

/// The colour of `palette` nearest `p` when it is within `tol` per channel.
fn nearest(p: (u8, u8, u8), palette: &[(u8, u8, u8)], tol: i32) -> Option<usize> {
    palette.iter().position(|&c| {
        (i32::from(c.0) - i32::from(p.0)).abs() <= tol
            && (i32::from(c.1) - i32::from(p.1)).abs() <= tol
            && (i32::from(c.2) - i32::from(p.2)).abs() <= tol
    })
}

/// The paper's robot (Table I) by hand: no solve needed.
fn geometry() -> Geometry {
    Geometry {
        foot_radius_m: 0.04,
        step_length_min_m: 0.09,
        step_length_max_m: 0.22,
        step_angle_min_rad: (-20f64).to_radians(),
        step_angle_max_rad: 200f64.to_radians(),
        sole_m: None,
    }
}

/// Paper Fig. 4(a) at M = 20: landing markers packed around the swing foot.
/// The cross is drawn above them, black on its arms, and the marker at the
/// swing foot itself still shows in its hollow centre.
#[test]
fn swing_cross_is_drawn_above_the_landing_markers() {
    let swing = Polar::new(0.09, 69f64.to_radians());
    let [sx, sy] = swing.to_xy();
    let mut inputs = Vec::new();
    for i in -5..=5 {
        for j in -5..=5 {
            let (x, y) = (sx + 0.004 * f64::from(i), sy + 0.004 * f64::from(j));
            inputs.push((Polar::new(x.hypot(y), y.atan2(x)), 2));
        }
    }
    let fig = RegionFigure {
        title: "Case 1 like".into(),
        geometry: geometry(),
        icp: Polar::new(0.064, 72f64.to_radians()),
        swing,
        inputs,
        touchdown_icps: vec![],
        cop_choices: vec![],
        chosen: None,
    };
    let size = Size::new(800, 600);
    let img = decode(&fig.to_png(size).unwrap());
    let (px, py) = fig.pixel_of(size, sx, sy).unwrap();
    for (dx, dy) in [(1, 1), (1, -1), (-1, 1), (-1, -1)] {
        let black = (3..16)
            .map(|d| pixel(&img, px + dx * d, py + dy * d))
            .filter(|p| p.0 < 40 && p.1 < 40 && p.2 < 40)
            .count();
        assert!(
            black >= 3,
            "arm ({dx}, {dy}) of the cross is hidden: {black} black pixels"
        );
    }
    assert_eq!(
        pixel(&img, px, py),
        level_rgb(2),
        "the marker at the swing foot shows"
    );
    // in the SVG, the cross's black arms come after the last landing marker
    let svg = fig.to_svg(size).unwrap();
    let legend = svg.find(">\nadmissible landing\n</text>").unwrap();
    let data = &svg[..legend];
    let last_marker = data
        .rfind(&format!("fill=\"{}\"", hex(level_rgb(2))))
        .unwrap();
    let last_black_line = data.rfind("stroke=\"#000000\"").unwrap();
    assert!(
        last_black_line > last_marker,
        "the cross is drawn before (under) the markers"
    );
}

fn series(label: &str, sizes: &[u64]) -> GrowthSeries {
    GrowthSeries {
        label: label.into(),
        basin_sizes: sizes.to_vec(),
    }
}

/// The |P_N| axis starts at 0 even when every |P_1| is above half of
/// |P_inf| (the M = 20 preset's numbers): heights are proportional to the
/// sizes, not to their excess over a hidden baseline.
#[test]
fn growth_axis_starts_at_zero() {
    let fig = BasinGrowthFigure {
        title: "M = 20".into(),
        series: vec![
            series("paper", &[26933, 39800, 40500, 40692]),
            series("E1", &[37543, 42200, 42869]),
        ],
    };
    let size = Size::default();
    let (_, y0) = fig.pixel_of(size, 1.0, 0.0).unwrap();
    assert!(
        y0 > 0 && y0 < size.height as i32,
        "0 at y = {y0}: off the chart"
    );
    let (_, y_small) = fig.pixel_of(size, 1.0, 26933.0).unwrap();
    let (_, y_big) = fig.pixel_of(size, 1.0, 42869.0).unwrap();
    let ratio = f64::from(y0 - y_small) / f64::from(y0 - y_big);
    assert!(
        (ratio - 26933.0 / 42869.0).abs() < 0.01,
        "heights not proportional to the sizes: {ratio}"
    );
    let svg = fig.to_svg(size).unwrap();
    assert!(has_text(&svg, "0"), "no 0 tick on the |P_N| axis");
    // the converged part is dashed, and the legend says so
    assert!(has_text(
        &svg,
        "dashed: converged, |P\u{2099}| = |P\u{221e}|"
    ));
}

/// Two models with the same |P_N| at every N: both stay visible. Along
/// the middle of their shared line both colours appear (complementary
/// dashes, not one line over the other), their shared markers are split
/// between their colours, and the legend names them as equal.
#[test]
fn coinciding_growth_curves_stay_visible() {
    let fig = BasinGrowthFigure {
        title: String::new(),
        series: vec![
            series("a", &[50, 80, 90]),
            series("b", &[50, 80, 90]),
            series("c", &[20, 60, 95]),
        ],
    };
    let size = Size::default();
    let img = decode(&fig.to_png(size).unwrap());
    let palette = [SERIES_PALETTE[0], SERIES_PALETTE[1]];
    let (ax, ay) = fig.pixel_of(size, 1.0, 50.0).unwrap();
    let (bx, by) = fig.pixel_of(size, 2.0, 80.0).unwrap();
    let mut seen = [0usize; 2];
    for k in 0..=200 {
        let t = 0.2 + 0.6 * f64::from(k) / 200.0;
        let x = (f64::from(ax) + t * f64::from(bx - ax)).round() as i32;
        let y = (f64::from(ay) + t * f64::from(by - ay)).round() as i32;
        if let Some(i) = nearest(pixel(&img, x, y), &palette, 60) {
            seen[i] += 1;
        }
    }
    assert!(
        seen[0] >= 10 && seen[1] >= 10,
        "along the shared line: {seen:?} pixels of a and b"
    );
    // the shared marker at N = 1: a on the right half, b on the left
    let right = nearest(pixel(&img, ax + 3, ay), &palette, 60);
    let left = nearest(pixel(&img, ax - 3, ay), &palette, 60);
    assert_eq!((right, left), (Some(0), Some(1)));
    let svg = fig.to_svg(size).unwrap();
    assert!(
        has_text(&svg, "equal |P\u{2099}| at N = 1\u{2013}3: a = b"),
        "the legend does not say that a and b coincide"
    );
    // c coincides with nothing: no such row for it
    assert!(!svg.contains("= c"));
}

/// Many models, many of them equal at some N (a coarse grid): the legend
/// names the groups at most points and counts the others, and the figure
/// still fits its default size.
#[test]
fn many_coinciding_growth_curves_fit_the_legend() {
    let fig = BasinGrowthFigure {
        title: "M = 5".into(),
        series: (0..8u64)
            .map(|i| series(&format!("model {i}"), &[10 + i % 2, 20 + i % 3, 30 + i % 4]))
            .collect(),
    };
    let svg = fig.to_svg(Size::default()).unwrap();
    let rows = svg.matches(">\nequal |P\u{2099}| at N = ").count();
    assert_eq!(rows, 3, "{rows} rows of equal models");
    assert!(svg.contains("more groups of models with equal |P\u{2099}|"));
}
