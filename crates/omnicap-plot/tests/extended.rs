#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The extended-model figures: the region comparison (paper | E1 | E1 + E2
//! for one state, with the chosen CoP) and the basin-growth curves.

use std::sync::OnceLock;

use omnicap_core::{Config, Polar, Problem, Solve, State, UNCAPTURABLE, ZeroStep};
use omnicap_plot::{
    BACKGROUND_RGB, BasinGrowthFigure, CHOSEN_COP_RGB, ChosenStep, GrowthSeries, PlotError,
    RegionComparison, RegionFigure, RegionPanel, SERIES_PALETTE, SUPPORT_FOOT_RGB, Size, level_rgb,
};

const M: u32 = 8;

fn config(cop: (u32, u32), t_ds: f64) -> Config {
    let mut c = Config::nao_paper();
    c.analysis.grid = M;
    c.analysis.cop.rings = cop.0;
    c.analysis.cop.directions = cop.1;
    if t_ds > 0.0 {
        c.analysis.zero_step = ZeroStep::Capsule;
        c.robot.double_support_s = t_ds;
    }
    c
}

/// A solved model: problem, level table, |P_N|.
type Solved = (Problem, Vec<u8>, Vec<u64>);

/// Paper, E1 (R = 2, K = 4) and E1 + E2 (0.05 s) at M = 8, solved once.
fn solved() -> &'static [Solved; 3] {
    static SOLVED: OnceLock<[Solved; 3]> = OnceLock::new();
    SOLVED.get_or_init(|| {
        [
            config((1, 1), 0.0),
            config((2, 4), 0.0),
            config((2, 4), 0.05),
        ]
        .map(|c| {
            let p = Problem::new(&c).unwrap();
            let b = Solve::new(&p).run().unwrap();
            let sizes = b.basin_sizes();
            (p, b.into_levels(), sizes)
        })
    })
}

fn state() -> State {
    State::new(0.07, 60f64.to_radians(), 0.15, 80f64.to_radians())
}

/// The least-level landing and the first CoP choice that attains it (the
/// rule of model.md section 7 without the reference tie-break).
fn best(problem: &Problem, levels: &[u8], x: &State, fig: &RegionFigure) -> ChosenStep {
    let (u, level) = fig.inputs.iter().copied().min_by_key(|&(_, l)| l).unwrap();
    assert_ne!(level, UNCAPTURABLE);
    let q = (0..problem.model().cop_choices().len())
        .find(|&q| problem.input_level_cop(levels, x, u, q) == level)
        .unwrap();
    ChosenStep {
        landing: u,
        cop_xy: fig.cop_choices[q],
    }
}

fn comparison() -> RegionComparison {
    let x = state();
    let labels = [
        "paper",
        "E1 (R = 2, K = 4)",
        "E1 + E2 (R = 2, K = 4, 0.05 s)",
    ];
    let panels = solved()
        .iter()
        .zip(labels)
        .map(|((p, levels, _), label)| {
            let mut figure = RegionFigure::from_table(p, levels, &x, "")
                .unwrap()
                .with_cop_choices(p);
            figure.chosen = Some(best(p, levels, &x, &figure));
            RegionPanel {
                label: label.into(),
                figure,
            }
        })
        .collect();
    RegionComparison {
        title: "Capture regions by model (M = 8)".into(),
        panels,
    }
}

fn growth() -> BasinGrowthFigure {
    let labels = ["paper", "E1", "E1 + E2"];
    BasinGrowthFigure {
        title: "Basin growth (M = 8)".into(),
        series: solved()
            .iter()
            .zip(labels)
            .map(|((_, _, sizes), label)| GrowthSeries {
                label: label.into(),
                basin_sizes: sizes.clone(),
            })
            .collect(),
    }
}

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

#[test]
fn cop_choices_follow_the_icp_direction() {
    let (p, levels, _) = &solved()[1];
    let x = state();
    let fig = RegionFigure::from_table(p, levels, &x, "")
        .unwrap()
        .with_cop_choices(p);
    assert_eq!(fig.cop_choices.len(), 8);
    let w = p.model().foot_radius_m();
    // the paper's choice first: the foot's point nearest the ICP
    let [cx, cy] = fig.cop_choices[0];
    assert!((cx.hypot(cy) - w).abs() < 1e-12);
    assert!((cy.atan2(cx) - x.icp.theta).abs() < 1e-12);
    // all inside the disk
    assert!(
        fig.cop_choices
            .iter()
            .all(|c| c[0].hypot(c[1]) <= w + 1e-12)
    );
    // the paper's model has one choice
    let (pp, pl, _) = &solved()[0];
    let f0 = RegionFigure::from_table(pp, pl, &x, "")
        .unwrap()
        .with_cop_choices(pp);
    assert_eq!(f0.cop_choices, vec![[cx, cy]]);
}

#[test]
fn comparison_svg_has_panels_legend_and_levels_of_all_models() {
    let fig = comparison();
    let svg = fig.to_svg(Size::new(1800, 640)).unwrap();
    for text in [
        "Capture regions by model (M = 8)",
        "paper",
        "E1 (R = 2, K = 4)",
        "E1 + E2 (R = 2, K = 4, 0.05 s)",
        "x [m]",
        "y [m]",
        "support foot",
        "swing foot",
        "ICP",
        "CoP choices",
        "chosen CoP",
        "chosen landing",
    ] {
        assert!(has_text(&svg, text), "missing {text:?}");
    }
    // one legend row per level of any panel, each once
    let levels = fig.levels_present();
    assert!(levels.contains(&1), "{levels:?}");
    for l in &levels {
        assert_eq!(svg.matches(&format!(">\n{l}-step\n</text>")).count(), 1);
    }
    // E1 only adds inputs: every landing's level is at most the paper's
    let (paper, e1) = (&fig.panels[0].figure, &fig.panels[1].figure);
    for ((u0, l0), (u1, l1)) in paper.inputs.iter().zip(&e1.inputs) {
        assert_eq!(u0, u1);
        assert!(l1 <= l0, "{u0:?}: E1 {l1} > paper {l0}");
    }
    assert!(
        e1.inputs.iter().filter(|(_, l)| *l == 1).count()
            > paper.inputs.iter().filter(|(_, l)| *l == 1).count(),
        "E1 enlarges the 1-step region of this state"
    );
}

#[test]
fn comparison_panels_share_their_axes() {
    let fig = comparison();
    let size = Size::new(1800, 640);
    let o: Vec<(i32, i32)> = (0..3)
        .map(|k| fig.pixel_of(size, k, 0.0, 0.0).unwrap())
        .collect();
    let e: Vec<(i32, i32)> = (0..3)
        .map(|k| fig.pixel_of(size, k, 0.1, 0.1).unwrap())
        .collect();
    for k in 1..3 {
        // same vertical placement, same scale, panels left to right
        assert_eq!(o[k].1, o[0].1);
        assert!((e[k].0 - o[k].0 - (e[0].0 - o[0].0)).abs() <= 1);
        assert_eq!(e[k].1 - o[k].1, e[0].1 - o[0].1);
        assert!(o[k].0 > o[k - 1].0 + 300);
    }
    // equal aspect within a panel
    assert!(((e[0].0 - o[0].0) - (o[0].1 - e[0].1)).abs() <= 1);
    assert!(fig.pixel_of(size, 3, 0.0, 0.0).is_err());
}

#[test]
fn comparison_png_draws_chosen_cop_foot_and_regions() {
    let fig = comparison();
    let size = Size::new(1800, 640);
    let png = fig.to_png(size).unwrap();
    assert_eq!(
        png,
        omnicap_plot::svg_to_png(&fig.to_svg(size).unwrap()).unwrap()
    );
    assert_eq!(png, comparison().to_png(size).unwrap(), "deterministic");
    let img = decode(&png);
    assert_eq!((img.0, img.1), (1800, 640));
    assert_eq!(pixel(&img, 0, 0), BACKGROUND_RGB);
    for (k, panel) in fig.panels.iter().enumerate() {
        let chosen = panel.figure.chosen.unwrap();
        let (cx, cy) = fig
            .pixel_of(size, k, chosen.cop_xy[0], chosen.cop_xy[1])
            .unwrap();
        assert_eq!(pixel(&img, cx, cy), CHOSEN_COP_RGB, "panel {k}");
        // the foot's grey away from the CoP marks (opposite the ICP)
        let w = panel.figure.geometry.foot_radius_m;
        let t = panel.figure.icp.theta + std::f64::consts::PI;
        let [fx, fy] = Polar::new(0.25 * w, t + 0.4).to_xy();
        let (px, py) = fig.pixel_of(size, k, fx, fy).unwrap();
        assert_eq!(pixel(&img, px, py), SUPPORT_FOOT_RGB, "panel {k}");
        // a 1-step landing away from the chosen one shows the level colour
        if let Some((u, _)) = panel
            .figure
            .inputs
            .iter()
            .find(|(u, l)| *l == 1 && (u.r - chosen.landing.r).abs() > 0.03)
        {
            let [x, y] = u.to_xy();
            let (px, py) = fig.pixel_of(size, k, x, y).unwrap();
            assert_eq!(pixel(&img, px, py), level_rgb(1), "panel {k}");
        }
    }
}

#[test]
fn comparison_rejects_bad_data() {
    let fig = comparison();
    let size = Size::new(1800, 640);
    let empty = RegionComparison {
        title: String::new(),
        panels: vec![],
    };
    assert!(matches!(
        empty.to_svg(size),
        Err(PlotError::InvalidData {
            field: "panels",
            ..
        })
    ));
    let mut many = fig.clone();
    while many.panels.len() <= omnicap_plot::MAX_PANELS {
        many.panels.push(fig.panels[0].clone());
    }
    assert!(many.to_png(size).is_err());
    let mut bad = fig.clone();
    bad.panels[1].figure.chosen = Some(ChosenStep {
        landing: Polar::new(0.1, 1.0),
        cop_xy: [f64::NAN, 0.0],
    });
    assert!(matches!(
        bad.to_svg(size),
        Err(PlotError::InvalidData {
            field: "chosen.cop_xy",
            ..
        })
    ));
    let mut bad = fig.clone();
    bad.panels[2].figure.cop_choices.push([f64::INFINITY, 0.0]);
    assert!(bad.to_svg(size).is_err());
    // too narrow for three panels
    assert!(matches!(
        fig.to_svg(Size::new(400, 300)),
        Err(PlotError::InvalidSize { .. })
    ));
}

#[test]
fn growth_svg_and_png() {
    let fig = growth();
    let svg = fig.to_svg(Size::default()).unwrap();
    for text in [
        "Basin growth (M = 8)",
        "N [steps]",
        "|P\u{2099}| [grid states]",
        "model",
    ] {
        assert!(has_text(&svg, text), "missing {text:?}");
    }
    for s in &fig.series {
        let label = format!(
            "{}: |P\u{2081}| = {}, |P\u{221e}| = {} (N = {})",
            s.label,
            s.basin_sizes[0],
            s.capturable(),
            s.basin_sizes.len()
        );
        assert!(has_text(&svg, &label), "missing {label:?}");
    }
    // the extensions only grow the basin, level by level
    let [p, e1, e12] = [0, 1, 2].map(|k| &fig.series[k].basin_sizes);
    for n in 0..p.len() {
        let at = |s: &Vec<u64>| s.get(n).or(s.last()).copied().unwrap();
        assert!(at(e1) >= at(p), "N = {}", n + 1);
    }
    assert!(e1.last() > p.last(), "E1 enlarges P_inf at M = 8");
    assert!(!e12.is_empty());
    let size = Size::new(900, 600);
    let png = fig.to_png(size).unwrap();
    assert_eq!(png, growth().to_png(size).unwrap(), "deterministic");
    let img = decode(&png);
    assert_eq!(pixel(&img, 0, 0), BACKGROUND_RGB);
    // the last-drawn series' marker at N = 1 has its colour
    let last = fig.series.len() - 1;
    let (px, py) = fig
        .pixel_of(size, 1.0, fig.series[last].basin_sizes[0] as f64)
        .unwrap();
    assert_eq!(pixel(&img, px, py), SERIES_PALETTE[last]);
    // larger |P_N| is drawn higher
    let (_, lo) = fig.pixel_of(size, 1.0, 0.0).unwrap();
    assert!(py < lo);
}

#[test]
fn growth_rejects_bad_data() {
    let size = Size::default();
    let none = BasinGrowthFigure {
        title: String::new(),
        series: vec![],
    };
    assert!(none.to_svg(size).is_err());
    let falling = BasinGrowthFigure {
        title: String::new(),
        series: vec![GrowthSeries {
            label: "x".into(),
            basin_sizes: vec![5, 3],
        }],
    };
    assert!(matches!(
        falling.to_png(size),
        Err(PlotError::InvalidData {
            field: "series.basin_sizes",
            ..
        })
    ));
    // an empty basin draws (no markers), with N = 0 in the legend
    let empty = BasinGrowthFigure {
        title: "empty".into(),
        series: vec![GrowthSeries {
            label: "coarse".into(),
            basin_sizes: vec![],
        }],
    };
    let svg = empty.to_svg(size).unwrap();
    assert!(svg.contains("(N = 0)"));
}

/// Writes the figures to `$OMNICAP_PLOT_DUMP` for a look by eye (no-op when unset).
#[test]
fn dump_for_inspection() {
    let Some(dir) = std::env::var_os("OMNICAP_PLOT_DUMP") else {
        return;
    };
    let dir = std::path::PathBuf::from(dir);
    std::fs::create_dir_all(&dir).unwrap();
    let c = comparison();
    std::fs::write(
        dir.join("compare.png"),
        c.to_png(Size::new(1800, 640)).unwrap(),
    )
    .unwrap();
    let g = growth();
    std::fs::write(dir.join("growth.png"), g.to_png(Size::default()).unwrap()).unwrap();
}
