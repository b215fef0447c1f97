#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Structural and determinism tests of the three figures.

use std::f64::consts::PI;
use std::sync::OnceLock;

use omnicap_core::conventional::Conventional;
use omnicap_core::{Config, Polar, Problem, Solve, State, UNCAPTURABLE};
use omnicap_plot::{
    BACKGROUND_RGB, BasinFigure, ConventionalFigure, Geometry, NOT_CAPTURABLE_RGB, PlotError,
    RegionFigure, SUPPORT_FOOT_RGB, Size, TOUCHDOWN_RGB, level_rgb,
};

/// The preset at M = 10, solved once.
fn solved() -> &'static (Problem, Vec<u8>) {
    static SOLVED: OnceLock<(Problem, Vec<u8>)> = OnceLock::new();
    SOLVED.get_or_init(|| {
        let mut config = Config::nao_paper();
        config.analysis.grid = 10;
        let problem = Problem::new(&config).unwrap();
        let basin = Solve::new(&problem).run().unwrap();
        (problem, basin.into_levels())
    })
}

/// Paper Fig. 4 Case 1-like state: ICP ahead and to the swing side, swing foot near it.
fn case1_state() -> State {
    State::new(0.07, 60f64.to_radians(), 0.15, 80f64.to_radians())
}

/// A realistic region figure from the solved M = 10 preset.
fn region_figure(state: &State) -> RegionFigure {
    let (problem, levels) = solved();
    RegionFigure::from_table(problem, levels, state, "Capture regions (M = 10)").unwrap()
}

fn conventional_figure(tau_s: f64) -> ConventionalFigure {
    let (problem, _) = solved();
    let conv = Conventional::new(problem.model(), tau_s).unwrap();
    let s = case1_state();
    ConventionalFigure::new(
        &conv,
        s.icp,
        s.swing,
        4,
        format!("Conventional, {} = {tau_s} s", omnicap_plot::TAU_S),
    )
}

fn basin_figure() -> BasinFigure {
    let (problem, levels) = solved();
    BasinFigure::from_table(problem, levels, [5, 5], "Basin at swing (0.155 m, 90 deg)").unwrap()
}

/// Decodes a PNG into (width, height, RGB bytes).
fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(bytes);
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

fn pixel(img: &(u32, u32, Vec<u8>), x: i32, y: i32) -> (u8, u8, u8) {
    let i = (y as usize * img.0 as usize + x as usize) * 3;
    (img.2[i], img.2[i + 1], img.2[i + 2])
}

/// True when the SVG has a `<text>` element with exactly this content.
fn has_text(svg: &str, text: &str) -> bool {
    svg.contains(&format!(">\n{text}\n</text>"))
}

fn count(haystack: &str, needle: &str) -> usize {
    haystack.matches(needle).count()
}

#[test]
fn region_figure_has_inputs_of_several_levels() {
    let fig = region_figure(&case1_state());
    let present = fig.levels_present();
    assert!(!present.is_empty(), "case 1 must have a capture region");
    assert_eq!(present[0], 1, "case 1 has a 1-step region: {present:?}");
    assert_eq!(fig.inputs.len(), 121);
}

#[test]
fn region_svg_structure() {
    let fig = region_figure(&case1_state());
    let svg = fig.to_svg(Size::default()).unwrap();
    assert!(svg.starts_with("<svg"));
    assert!(svg.trim_end().ends_with("</svg>"));
    for text in [
        "Capture regions (M = 10)",
        "x [m]",
        "y [m]",
        "admissible landing",
        "support foot",
        "swing foot",
        "ICP",
    ] {
        assert!(has_text(&svg, text), "missing {text:?}");
    }
    for level in fig.levels_present() {
        assert!(
            has_text(&svg, &format!("{level}-step")),
            "missing {level}-step"
        );
    }
    assert!(!svg.contains("255-step"));
    // one marker and one white halo per drawn input, plus legend dots and
    // the ICP centre
    let drawn = fig
        .inputs
        .iter()
        .filter(|(_, l)| *l != UNCAPTURABLE)
        .count();
    let circles = count(&svg, "<circle");
    assert!(circles > 2 * drawn, "{circles} circles for {drawn} inputs");
    assert!(circles <= 2 * drawn + 20);
    // fan fill and support foot fill
    assert!(count(&svg, "<polygon") >= 2);
    // the markers use the palette colour of level 1
    let (r, g, b) = level_rgb(1);
    assert!(svg.contains(&format!("#{r:02X}{g:02X}{b:02X}")));
}

#[test]
fn region_png_pixels() {
    let fig = region_figure(&case1_state());
    let size = Size::new(800, 600);
    let img = decode(&fig.to_png(size).unwrap());
    assert_eq!((img.0, img.1), (800, 600));
    assert_eq!(pixel(&img, 0, 0), BACKGROUND_RGB);
    assert_eq!(pixel(&img, 799, 599), BACKGROUND_RGB);
    let (ox, oy) = fig.pixel_of(size, 0.0, 0.0).unwrap();
    assert!((0..800).contains(&ox) && (0..600).contains(&oy));
    assert_eq!(pixel(&img, ox, oy), SUPPORT_FOOT_RGB);
    // a 1-step input marker is drawn in the level-1 colour at its centre
    let (u, _) = fig.inputs.iter().find(|(_, l)| *l == 1).unwrap();
    let [x, y] = u.to_xy();
    let (px, py) = fig.pixel_of(size, x, y).unwrap();
    assert_eq!(pixel(&img, px, py), level_rgb(1));
    // y grows upward: a point above the origin is drawn higher in the image
    let (_, up) = fig.pixel_of(size, 0.0, 0.1).unwrap();
    assert!(up < oy);
    // equal aspect: 0.1 m is the same number of pixels on both axes
    let (right, _) = fig.pixel_of(size, 0.1, 0.0).unwrap();
    assert!(((right - ox) - (oy - up)).abs() <= 1);
}

#[test]
fn same_input_same_bytes() {
    let fig = region_figure(&case1_state());
    let size = Size::new(640, 480);
    assert_eq!(fig.to_svg(size).unwrap(), fig.to_svg(size).unwrap());
    assert_eq!(fig.to_png(size).unwrap(), fig.to_png(size).unwrap());
    let conv = conventional_figure(0.1);
    assert_eq!(conv.to_svg(size).unwrap(), conv.to_svg(size).unwrap());
    assert_eq!(conv.to_png(size).unwrap(), conv.to_png(size).unwrap());
    let basin = basin_figure();
    assert_eq!(basin.to_svg(size).unwrap(), basin.to_svg(size).unwrap());
    assert_eq!(basin.to_png(size).unwrap(), basin.to_png(size).unwrap());
    // and a rebuilt figure with equal data renders identically
    assert_eq!(
        region_figure(&case1_state()).to_png(size).unwrap(),
        fig.to_png(size).unwrap()
    );
}

/// The PNG is the SVG rasterized: one picture, not two renderers' idea of
/// it (a PNG drawn by its own backend once differed from its SVG).
#[test]
fn png_is_the_svg_rasterized() {
    let size = Size::new(640, 480);
    let fig = region_figure(&case1_state());
    let png = fig.to_png(size).unwrap();
    assert_eq!(
        png,
        omnicap_plot::svg_to_png(&fig.to_svg(size).unwrap()).unwrap()
    );
    let conv = conventional_figure(0.32);
    assert_eq!(
        conv.to_png(size).unwrap(),
        omnicap_plot::svg_to_png(&conv.to_svg(size).unwrap()).unwrap()
    );
}

/// Circles are anti-aliased: across the support-foot outline at 45 degrees
/// the pixels pass through shades between the outline's black and the
/// background, and the text of the title is drawn (with the embedded font).
#[test]
fn png_is_antialiased_and_has_text() {
    let size = Size::new(800, 600);
    let fig = region_figure(&case1_state());
    let img = decode(&fig.to_png(size).unwrap());
    let r = fig.geometry.foot_radius_m;
    let d = r * std::f64::consts::FRAC_1_SQRT_2;
    let (cx, cy) = fig.pixel_of(size, d, d).unwrap();
    let mut shades = std::collections::BTreeSet::new();
    for k in -4..=4 {
        shades.insert(pixel(&img, cx + k, cy - k));
    }
    let partial = shades
        .iter()
        .filter(|&&c| c != (0, 0, 0) && c != BACKGROUND_RGB && c != SUPPORT_FOOT_RGB)
        .count();
    assert!(
        partial >= 1,
        "no intermediate shades across the outline: {shades:?}"
    );
    // the title row (top 5 % of the page) has dark glyph pixels
    let dark = (0..30)
        .flat_map(|y| (0..800).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let (r, g, b) = pixel(&img, x, y);
            u32::from(r) + u32::from(g) + u32::from(b) < 200
        })
        .count();
    assert!(dark > 50, "title not drawn: {dark} dark pixels");
}

#[test]
fn svg_to_png_rejects_bad_svg() {
    assert!(matches!(
        omnicap_plot::svg_to_png("<svg"),
        Err(PlotError::Svg(_))
    ));
    assert!(matches!(
        omnicap_plot::svg_to_png(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10"></svg>"#
        ),
        Err(PlotError::InvalidSize { .. })
    ));
}

/// An input under the swing-foot cross (paper Fig. 4, Case 3: a tiny
/// 2-step region next to the swing foot) is drawn above the cross, not
/// hidden by it.
#[test]
fn inputs_are_drawn_above_the_swing_cross() {
    let (problem, _) = solved();
    let swing = Polar::new(0.11, 160f64.to_radians());
    let fig = RegionFigure {
        title: "Case 3 like".into(),
        geometry: Geometry::from_model(problem.model()),
        icp: Polar::new(0.08, 198f64.to_radians()),
        swing,
        inputs: vec![(swing, 2), (Polar::new(0.1, 162f64.to_radians()), 2)],
        touchdown_icps: vec![],
        cop_choices: vec![],
        chosen: None,
    };
    let size = Size::new(800, 600);
    let img = decode(&fig.to_png(size).unwrap());
    let [x, y] = swing.to_xy();
    let (px, py) = fig.pixel_of(size, x, y).unwrap();
    assert_eq!(pixel(&img, px, py), level_rgb(2));
}

/// The ICP at touchdown is drawn above the swing cross (Fig. 5(a): they
/// nearly coincide).
#[test]
fn touchdown_icp_drawn_above_the_swing_cross() {
    let mut fig = conventional_figure(0.1);
    fig.swing = fig.touchdown_icps[0];
    let size = Size::new(800, 600);
    let img = decode(&fig.to_png(size).unwrap());
    let [x, y] = fig.swing.to_xy();
    let (px, py) = fig.pixel_of(size, x, y).unwrap();
    assert_eq!(pixel(&img, px, py), TOUCHDOWN_RGB);
}

/// Tau_s is typeset as a subscript in figure text, never `tau_s` or `τ_s`.
#[test]
fn tau_s_is_typeset_as_a_subscript() {
    let svg = conventional_figure(0.32).to_svg(Size::default()).unwrap();
    assert!(svg.contains(&format!("{} = 0.32 s", omnicap_plot::TAU_S)));
    assert!(!svg.contains("_s"));
}

/// Rings that eq. 29's convergence puts on top of an inner ring are not
/// drawn, and the legend says "no claim" for them (paper Fig. 5(c): the 3-
/// and 4-step rings at tau_s = 0.52 s); at tau_s = 0.1 s every ring is drawn.
#[test]
fn indistinct_conventional_rings_say_no_claim() {
    let long = conventional_figure(0.52);
    let svg = long.to_svg(Size::default()).unwrap();
    assert!(
        has_text(&svg, "1-step") && has_text(&svg, "2-step"),
        "{svg}"
    );
    assert!(has_text(&svg, "3-step: no claim (= 2-step)"));
    assert!(has_text(&svg, "4-step: no claim (= 3-step)"));
    let ring = |n: u32| {
        let (r, g, b) = level_rgb(n);
        format!("stroke=\"#{r:02X}{g:02X}{b:02X}\"")
    };
    // the 3- and 4-step rings are not drawn (only their legend marks)
    let drawn = |svg: &str, n: u32| {
        svg.split("<polyline")
            .skip(1)
            .filter(|el| el.split("/>").next().unwrap_or("").contains(&ring(n)))
            .count()
    };
    assert_eq!(drawn(&svg, 3), 0);
    assert_eq!(drawn(&svg, 4), 0);
    assert_eq!(drawn(&svg, 2), 1);
    let short = conventional_figure(0.1).to_svg(Size::default()).unwrap();
    assert!(!short.contains("no claim"));
    for n in 1..=4 {
        assert!(has_text(&short, &format!("{n}-step")));
        assert_eq!(drawn(&short, n), 1, "ring {n}");
    }
}

#[test]
fn region_case3_only_multi_step() {
    // ICP outside the foot on the side opposite the swing foot (paper Fig. 4,
    // Case 3): no step captures at once, but a 2-step region exists
    let (problem, levels) = solved();
    let w = problem.model().foot_radius_m();
    let candidates = omnicap_core::candidates(problem, 1);
    let grid = problem.grid();
    let state = (0..grid.state_count())
        .filter(|&i| levels[i] != omnicap_core::UNCAPTURABLE)
        .map(|i| grid.state(i))
        .filter(|x| x.icp.r > w && x.icp.theta > std::f64::consts::PI)
        .find(|x| {
            let region = problem.capture_regions(levels, x, &candidates);
            region.iter().all(|&(_, l)| l != 1)
        })
        .expect("a Case 3 state at M = 10");
    let fig = region_figure(&state);
    let svg = fig.to_svg(Size::default()).unwrap();
    assert!(svg.contains("<svg"));
    // a region is drawn (an empty one would pass "no 1-step part" trivially),
    // and none of it is a 1-step part
    let levels = fig.levels_present();
    assert!(!levels.is_empty(), "Case 3 region is empty");
    assert!(levels.iter().all(|&l| l >= 2), "{levels:?}");
}

#[test]
fn region_touchdown_markers() {
    let mut fig = region_figure(&case1_state());
    fig.touchdown_icps = vec![Polar::new(0.12, 1.0), Polar::new(0.13, 1.1)];
    let svg = fig.to_svg(Size::default()).unwrap();
    assert!(svg.contains("ICP at touchdown"));
    let size = Size::new(800, 600);
    let img = decode(&fig.to_png(size).unwrap());
    let [x, y] = Polar::new(0.12, 1.0).to_xy();
    let (px, py) = fig.pixel_of(size, x, y).unwrap();
    assert_eq!(pixel(&img, px, py), TOUCHDOWN_RGB);
}

#[test]
fn conventional_svg_and_png() {
    for tau in [0.1, 0.32, 0.52] {
        let fig = conventional_figure(tau);
        assert_eq!(fig.radii.len(), 4);
        assert_eq!(fig.radii[0], 0.04);
        let svg = fig.to_svg(Size::default()).unwrap();
        for text in [
            "1-step",
            "2-step",
            "3-step",
            "4-step",
            "x [m]",
            "y [m]",
            "ICP at touchdown",
        ] {
            assert!(svg.contains(text), "tau {tau}: missing {text:?}");
        }
        assert!(svg.contains(&format!("{tau:.2} s")));
        // 4 nested circles, the fan, the foot outline, 24 ICP dashes: polylines
        assert!(count(&svg, "<polyline") >= 4 + 1 + 1 + 24);
        let size = Size::new(900, 700);
        let img = decode(&fig.to_png(size).unwrap());
        assert_eq!((img.0, img.1), (900, 700));
        assert_eq!(pixel(&img, 0, 0), BACKGROUND_RGB);
        let [x, y] = fig.touchdown_icps[0].to_xy();
        let (px, py) = fig.pixel_of(size, x, y).unwrap();
        assert_eq!(pixel(&img, px, py), TOUCHDOWN_RGB);
        let (ox, oy) = fig.pixel_of(size, 0.0, 0.0).unwrap();
        assert_eq!(pixel(&img, ox, oy), SUPPORT_FOOT_RGB);
    }
}

#[test]
fn basin_svg_and_png() {
    let fig = basin_figure();
    assert_eq!(fig.levels.len(), 121);
    let svg = fig.to_svg(Size::default()).unwrap();
    // one polygon per cell, plus the foot
    assert!(count(&svg, "<polygon") >= 121);
    assert!(svg.contains("[m]"));
    assert!(svg.contains("swing foot"));
    let size = Size::new(800, 800);
    let img = decode(&fig.to_png(size).unwrap());
    assert_eq!((img.0, img.1), (800, 800));
    assert_eq!(pixel(&img, 0, 0), BACKGROUND_RGB);
    let (ox, oy) = fig.pixel_of(size, 0.0, 0.0).unwrap();
    assert_eq!(pixel(&img, ox, oy), SUPPORT_FOOT_RGB);
    // a cell centre shows its level's colour (pick one away from grid lines)
    let n_t = fig.theta_cp.len();
    for (k, &level) in fig.levels.iter().enumerate() {
        let (i, j) = (k / n_t, k % n_t);
        if i == 0 || i + 1 == fig.r_cp.len() || j == 0 || j + 1 == n_t {
            continue;
        }
        let [x, y] = Polar::new(fig.r_cp[i], fig.theta_cp[j]).to_xy();
        let (px, py) = fig.pixel_of(size, x, y).unwrap();
        let want = if level == UNCAPTURABLE {
            NOT_CAPTURABLE_RGB
        } else {
            level_rgb(u32::from(level))
        };
        let got = pixel(&img, px, py);
        // the swing cross or the fan outline may cover a cell centre
        if got != (0, 0, 0) {
            assert_eq!(got, want, "cell ({i}, {j}) level {level}");
        }
    }
    for level in fig.levels.iter().copied().filter(|&l| l != UNCAPTURABLE) {
        assert!(svg.contains(&format!("N = {level}")));
    }
    if fig.levels.contains(&UNCAPTURABLE) {
        assert!(svg.contains("not capturable"));
    }
}

/// Neighbouring cells of one level show no seam between them: the pixel
/// on their shared edge has their colour, not a lighter blend with the
/// background (anti-aliased polygons alone leave one).
#[test]
fn basin_cells_have_no_seams() {
    let fig = basin_figure();
    let size = Size::new(800, 800);
    let img = decode(&fig.to_png(size).unwrap());
    let n_t = fig.theta_cp.len();
    let level = |i: usize, j: usize| fig.levels[i * n_t + j];
    let mut checked = 0;
    for i in 1..fig.r_cp.len() - 1 {
        for j in 1..n_t - 2 {
            if level(i, j) != UNCAPTURABLE || level(i, j + 1) != UNCAPTURABLE {
                continue;
            }
            // the edge between theta_j and theta_j+1, halfway out the cell
            let t = 0.5 * (fig.theta_cp[j] + fig.theta_cp[j + 1]);
            let [x, y] = Polar::new(fig.r_cp[i], t).to_xy();
            let (px, py) = fig.pixel_of(size, x, y).unwrap();
            let got = pixel(&img, px, py);
            if got != (0, 0, 0) {
                assert_eq!(
                    got,
                    NOT_CAPTURABLE_RGB,
                    "seam at cells ({i}, {j}|{})",
                    j + 1
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 10, "{checked} seams checked");
}

#[test]
fn hand_built_region_figure() {
    let fig = RegionFigure {
        title: "hand".into(),
        geometry: Geometry {
            foot_radius_m: 0.04,
            sole_m: None,
            step_length_min_m: 0.09,
            step_length_max_m: 0.22,
            step_angle_min_rad: 20f64.to_radians(),
            step_angle_max_rad: 160f64.to_radians(),
        },
        icp: Polar::new(0.1, PI / 3.0),
        swing: Polar::new(0.1, PI / 2.0),
        inputs: vec![
            (Polar::new(0.15, 1.0), 1),
            (Polar::new(0.15, 1.2), 3),
            (Polar::new(0.15, 1.4), UNCAPTURABLE),
        ],
        touchdown_icps: vec![],
        cop_choices: vec![],
        chosen: None,
    };
    let svg = fig.to_svg(Size::default()).unwrap();
    assert!(has_text(&svg, "1-step"));
    assert!(has_text(&svg, "3-step"));
    assert!(!has_text(&svg, "2-step"));
    assert!(!svg.contains("255"));
    assert_eq!(fig.levels_present(), vec![1, 3]);
}

#[test]
fn bad_inputs_are_errors_not_panics() {
    let good = region_figure(&case1_state());
    let size = Size::default();

    let mut f = good.clone();
    f.icp.r = f64::NAN;
    assert!(matches!(
        f.to_svg(size),
        Err(PlotError::InvalidData { field: "icp", .. })
    ));

    let mut f = good.clone();
    f.geometry.foot_radius_m = -1.0;
    assert!(matches!(f.to_png(size), Err(PlotError::InvalidData { .. })));

    let mut f = good.clone();
    f.inputs.push((Polar::new(0.1, 1.0), 0));
    assert!(matches!(
        f.to_svg(size),
        Err(PlotError::InvalidData {
            field: "inputs",
            ..
        })
    ));

    let mut f = good.clone();
    f.inputs.push((Polar::new(f64::INFINITY, 1.0), 1));
    assert!(f.to_svg(size).is_err());

    assert!(matches!(
        good.to_svg(Size::new(10, 10)),
        Err(PlotError::InvalidSize { .. })
    ));
    assert!(good.to_png(Size::new(100_000, 600)).is_err());
    assert!(good.pixel_of(size, f64::NAN, 0.0).is_err());

    let (problem, levels) = solved();
    assert!(matches!(
        RegionFigure::from_table(problem, &levels[1..], &case1_state(), ""),
        Err(PlotError::Core(_))
    ));
    assert!(BasinFigure::from_table(problem, levels, [11, 0], "").is_err());

    let mut b = basin_figure();
    b.levels.pop();
    assert!(matches!(
        b.to_svg(size),
        Err(PlotError::InvalidData {
            field: "levels",
            ..
        })
    ));
    let mut b = basin_figure();
    b.theta_cp.reverse();
    assert!(b.to_png(size).is_err());

    let mut c = conventional_figure(0.1);
    c.radii.push(f64::NAN);
    assert!(c.to_svg(size).is_err());
    let mut c = conventional_figure(0.1);
    c.tau_s = f64::INFINITY;
    assert!(c.to_svg(size).is_err());
}

#[test]
fn empty_title_and_empty_inputs_render() {
    let mut fig = region_figure(&case1_state());
    fig.title.clear();
    fig.inputs.clear();
    let svg = fig.to_svg(Size::new(400, 300)).unwrap();
    assert!(svg.contains("<svg"));
    assert!(!svg.contains("-step"));
    let img = decode(&fig.to_png(Size::new(400, 300)).unwrap());
    assert_eq!((img.0, img.1), (400, 300));
}

/// Writes the figures to `$OMNICAP_PLOT_DUMP` for a look by eye (no-op when unset).
#[test]
fn dump_for_inspection() {
    let Some(dir) = std::env::var_os("OMNICAP_PLOT_DUMP") else {
        return;
    };
    let dir = std::path::PathBuf::from(dir);
    std::fs::create_dir_all(&dir).unwrap();
    let size = Size::default();
    let write = |name: &str, svg: String, png: Vec<u8>| {
        std::fs::write(dir.join(format!("{name}.svg")), svg).unwrap();
        std::fs::write(dir.join(format!("{name}.png")), png).unwrap();
    };
    let r = region_figure(&case1_state());
    write("region", r.to_svg(size).unwrap(), r.to_png(size).unwrap());
    let c = conventional_figure(0.1);
    write(
        "conventional",
        c.to_svg(size).unwrap(),
        c.to_png(size).unwrap(),
    );
    let b = basin_figure();
    write("basin", b.to_svg(size).unwrap(), b.to_png(size).unwrap());
    let small = Size::new(Size::MIN_WIDTH, Size::MIN_HEIGHT);
    let r3 = region_figure(&State::new(
        0.06,
        280f64.to_radians(),
        0.12,
        90f64.to_radians(),
    ));
    write(
        "region_case3_small",
        r3.to_svg(small).unwrap(),
        r3.to_png(small).unwrap(),
    );
    let c52 = conventional_figure(0.52);
    write(
        "conventional_052",
        c52.to_svg(size).unwrap(),
        c52.to_png(size).unwrap(),
    );
}

// ---------------------------------------------------------------------------
// The sole rectangle (model.md section 11).

/// The preset with the sole 0.10 x 0.08 m at M = 8, solved once.
fn solved_sole() -> &'static (Problem, Vec<u8>) {
    static SOLVED: OnceLock<(Problem, Vec<u8>)> = OnceLock::new();
    SOLVED.get_or_init(|| {
        let mut config = Config::nao_paper();
        config.analysis.grid = 8;
        config.robot.set_sole(0.10, 0.08);
        let problem = Problem::new(&config).unwrap();
        let basin = Solve::new(&problem).run().unwrap();
        (problem, basin.into_levels())
    })
}

/// The `points` of every `<polygon>` filled with `rgb`, as pixel pairs.
fn polygons_filled(svg: &str, rgb: (u8, u8, u8)) -> Vec<Vec<(i32, i32)>> {
    let fill = format!("fill=\"#{:02X}{:02X}{:02X}\"", rgb.0, rgb.1, rgb.2);
    svg.split("<polygon")
        .skip(1)
        .filter_map(|p| {
            let tag = &p[..p.find('>')?];
            if !tag.to_uppercase().contains(&fill.to_uppercase()) {
                return None;
            }
            let start = tag.find("points=\"")? + "points=\"".len();
            let end = start + tag[start..].find('"')?;
            Some(
                tag[start..end]
                    .split_whitespace()
                    .map(|xy| {
                        let (x, y) = xy.split_once(',').unwrap();
                        (x.parse().unwrap(), y.parse().unwrap())
                    })
                    .collect(),
            )
        })
        .collect()
}

#[test]
fn sole_region_figure_draws_the_rectangle_not_the_disk() {
    let (problem, levels) = solved_sole();
    let fig = RegionFigure::from_table(problem, levels, &case1_state(), "sole").unwrap();
    assert_eq!(fig.geometry.sole_m, Some([0.10, 0.08]));
    let size = Size::default();
    let svg = fig.to_svg(size).unwrap();
    let feet = polygons_filled(&svg, SUPPORT_FOOT_RGB);
    assert_eq!(feet.len(), 1, "one support foot polygon: {feet:?}");
    let corners: Vec<(i32, i32)> = [(0.05, 0.04), (-0.05, 0.04), (-0.05, -0.04), (0.05, -0.04)]
        .iter()
        .map(|&(x, y)| fig.pixel_of(size, x, y).unwrap())
        .collect();
    assert_eq!(feet[0].len(), 4, "a rectangle, not the disk's polygon");
    for (got, want) in feet[0].iter().zip(&corners) {
        assert!(
            (got.0 - want.0).abs() <= 1 && (got.1 - want.1).abs() <= 1,
            "corner {got:?} vs {want:?}"
        );
    }
    assert!(has_text(&svg, "support sole 0.10 x 0.08 m"));
    assert!(!has_text(&svg, "support foot"));
}

#[test]
fn disk_region_figure_keeps_the_disk() {
    let fig = region_figure(&case1_state());
    assert_eq!(fig.geometry.sole_m, None);
    let svg = fig.to_svg(Size::default()).unwrap();
    let feet = polygons_filled(&svg, SUPPORT_FOOT_RGB);
    assert_eq!(feet.len(), 1);
    assert!(
        feet[0].len() > 100,
        "the disk's polygon: {} points",
        feet[0].len()
    );
    assert!(has_text(&svg, "support foot"));
}

#[test]
fn sole_basin_map_draws_balanced_cells_and_the_rectangle() {
    let (problem, levels) = solved_sole();
    let fig = BasinFigure::from_table(problem, levels, [4, 4], "sole").unwrap();
    assert!(fig.levels.contains(&0), "balanced states in the slice");
    let size = Size::default();
    let svg = fig.to_svg(size).unwrap();
    assert!(has_text(&svg, "balanced (ICP in the sole)"));
    assert!(!polygons_filled(&svg, omnicap_plot::BALANCED_RGB).is_empty());
    let feet = polygons_filled(&svg, SUPPORT_FOOT_RGB);
    assert_eq!(feet.len(), 1);
    assert_eq!(feet[0].len(), 4);
    assert_eq!(feet[0][0], fig.pixel_of(size, 0.05, 0.04).unwrap());
    // a disk's map has no balanced level: 0 stays an error there
    let mut disk = fig.clone();
    disk.geometry.sole_m = None;
    assert!(matches!(
        disk.to_svg(size),
        Err(PlotError::InvalidData {
            field: "levels",
            ..
        })
    ));
}

#[test]
fn sole_geometry_is_validated() {
    let (problem, levels) = solved_sole();
    let mut fig = RegionFigure::from_table(problem, levels, &case1_state(), "").unwrap();
    fig.geometry.sole_m = Some([0.1, -0.08]);
    assert!(matches!(
        fig.to_svg(Size::default()),
        Err(PlotError::InvalidData {
            field: "geometry.sole_m",
            ..
        })
    ));
    fig.geometry.sole_m = Some([f64::NAN, 0.08]);
    assert!(fig.to_svg(Size::default()).is_err());
}

#[test]
fn comparison_of_a_sole_and_the_disk_labels_the_foot_in_general() {
    let (problem, levels) = solved_sole();
    let sole = RegionFigure::from_table(problem, levels, &case1_state(), "").unwrap();
    let disk = region_figure(&case1_state());
    let panels = |a: &RegionFigure, b: &RegionFigure| omnicap_plot::RegionComparison {
        title: "t".into(),
        panels: vec![
            omnicap_plot::RegionPanel {
                label: "a".into(),
                figure: a.clone(),
            },
            omnicap_plot::RegionPanel {
                label: "b".into(),
                figure: b.clone(),
            },
        ],
    };
    let size = Size::new(1520, 640);
    let mixed = panels(&sole, &disk).to_svg(size).unwrap();
    assert!(has_text(&mixed, "support foot"));
    assert!(!has_text(&mixed, "support sole 0.10 x 0.08 m"));
    // one rectangle and one disk polygon
    let mut n: Vec<usize> = polygons_filled(&mixed, SUPPORT_FOOT_RGB)
        .iter()
        .map(Vec::len)
        .collect();
    n.sort_unstable();
    assert_eq!(n.len(), 2);
    assert_eq!(n[0], 4);
    assert!(n[1] > 100);
    let soles = panels(&sole, &sole).to_svg(size).unwrap();
    assert!(has_text(&soles, "support sole 0.10 x 0.08 m"));
}
