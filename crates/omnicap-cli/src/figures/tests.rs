//! Tests of `omnicap figures` and its parts.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use omnicap_control::{Controller, ControllerOptions, Lookup};
use omnicap_core::conventional::Conventional;
use omnicap_core::{Polar, Problem};
use omnicap_plot::{ConventionalFigure, Size, TAU_S};
use omnicap_sim::{CheckOptions, OmnicapStepper, Scenario, prediction_check, simulate};
use omnicap_study::{PAPER_TAU_S, Population, Reference};
use serde_json::Value;

use super::args::{FiguresArgs, StudyArgs, parse_polar_deg, parse_size, parse_state};
use super::commands::{Drawing, figures};
use crate::query::DbArgs;
use crate::robot::RobotArgs;

/// `report.json` and `report.md` as the CLI wrote them before the report
/// was typed (`omnicap figures --db DB --out DIR --size 640x480 --json` at
/// commit 9742ce8, DB from `omnicap compute [--grid M]`), for M = 20, 6, 4.
fn old_report(m: u32) -> (&'static str, &'static str) {
    match m {
        20 => (
            include_str!("testdata/report_m20.json"),
            include_str!("testdata/report_m20.md"),
        ),
        6 => (
            include_str!("testdata/report_m6.json"),
            include_str!("testdata/report_m6.md"),
        ),
        4 => (
            include_str!("testdata/report_m4.json"),
            include_str!("testdata/report_m4.md"),
        ),
        _ => panic!("no old report for M = {m}"),
    }
}

/// The text with the value of every `"seconds": ...` line (run times)
/// blanked.
fn json_without_seconds(text: &str) -> String {
    text.lines()
        .map(|l| {
            if l.trim_start().starts_with("\"seconds\": ") {
                "\"seconds\": T"
            } else {
                l
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The markdown with the comparison's run time blanked.
fn md_without_seconds(md: &str) -> String {
    let key = "reached within N steps. (";
    let i = md.find(key).unwrap() + key.len();
    let j = i + md[i..].find(" s)").unwrap();
    format!("{}T{}", &md[..i], &md[j..])
}

/// The typed report writes the files the old `json!` report wrote for the
/// same run: `report.json` byte for byte (same keys, values and order),
/// `report.md` too but for one fix: a Fig. 5 row without a claim said
/// `null` (the JSON value printed as is) and now says `none`.
fn assert_same_report_as_before(m: u32, out: &Path) {
    let (old_json, old_md) = old_report(m);
    let json = std::fs::read_to_string(out.join("report.json")).unwrap();
    let v: Value = serde_json::from_str(&json).unwrap();
    assert!(v["seconds"].as_f64().unwrap() > 0.0, "M = {m}");
    assert!(
        v["comparison"]["seconds"].as_f64().unwrap() > 0.0,
        "M = {m}"
    );
    let (new, old) = (json_without_seconds(&json), json_without_seconds(old_json));
    assert_eq!(new.lines().count(), old.lines().count(), "M = {m}");
    for (k, (a, b)) in new.lines().zip(old.lines()).enumerate() {
        assert_eq!(a, b, "M = {m}: report.json line {}", k + 1);
    }
    assert_eq!(new, old, "M = {m}");
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let old_md = old_md.replace(") | null | ", ") | none | ");
    assert_eq!(
        md_without_seconds(&md),
        md_without_seconds(&old_md),
        "M = {m}"
    );
}

#[test]
fn parsers_accept_and_reject() {
    let x = parse_state("0.06, -90, 0.15, 90").unwrap();
    assert!((x.icp.theta - 1.5 * std::f64::consts::PI).abs() < 1e-12);
    assert!((x.swing.theta - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    assert!(parse_state("0.06,10,0.15").is_err());
    assert!(parse_state("0.06,10,0.15,nan").is_err());
    assert!(parse_state("-0.06,10,0.15,90").is_err());
    let p = parse_polar_deg("0.1,180").unwrap();
    assert!((p.theta - std::f64::consts::PI).abs() < 1e-12);
    assert!(parse_polar_deg("-0.1,0").is_err());
    assert!(parse_polar_deg("0.1").is_err());
    assert_eq!(parse_size("640x480").unwrap(), Size::new(640, 480));
    assert!(parse_size("10x10").is_err());
    assert!(parse_size("640").is_err());
}

fn has_text(svg: &str, text: &str) -> bool {
    svg.contains(&format!(">\n{text}\n</text>"))
}

/// `omnicap figures` on the preset (M = 20, the grid the case criteria
/// were written for), from a database file.
#[test]
fn figures_writes_figures_and_reports() {
    let dir = std::env::temp_dir().join(format!("omnicap-figures-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let config = omnicap_core::Config::nao_paper();
    let (basin, _) = crate::solve::solve_with_progress(&config, true).unwrap();
    let db_path = dir.join("db.ocdb");
    omnicap_io::Database::new(config, basin)
        .unwrap()
        .save(&db_path)
        .unwrap();
    let out = dir.join("figs");
    let args = FiguresArgs {
        db: DbArgs {
            db: Some(db_path.clone()),
            robot: RobotArgs::default(),
        },
        out: out.clone(),
        size: Size::new(640, 480),
        study: StudyArgs {
            tau_s: PAPER_TAU_S.to_vec(),
            population: Population::Basin,
            reference: Reference::Icp,
            refine: 1,
            threads: None,
        },
        json: true,
    };
    let mut printed = Vec::new();
    figures(&mut printed, &args).unwrap();
    // `--json` prints the report it writes, into the command's output
    let report_file = std::fs::read_to_string(out.join("report.json")).unwrap();
    assert_eq!(
        serde_json::from_slice::<Value>(&printed).unwrap(),
        serde_json::from_str::<Value>(&report_file).unwrap()
    );
    let stems = [
        "fig4a_case1",
        "fig4b_case2",
        "fig4c_case3",
        "fig5a_tau0.10",
        "fig5b_tau0.32",
        "fig5c_tau0.52",
        "basin_case1_swing",
    ];
    for stem in stems {
        let png = std::fs::read(out.join(format!("{stem}.png"))).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{stem}");
        let svg = std::fs::read_to_string(out.join(format!("{stem}.svg"))).unwrap();
        assert!(svg.starts_with("<svg"), "{stem}");
        assert!(has_text(&svg, "support foot"), "{stem}");
        assert!(has_text(&svg, "x [m]") || svg.contains("[m]"), "{stem}");
    }
    let case1 = std::fs::read_to_string(out.join("fig4a_case1.svg")).unwrap();
    for text in [
        "1-step",
        "2-step",
        "swing foot",
        "ICP",
        "admissible landing",
    ] {
        assert!(has_text(&case1, text), "Case 1 legend lacks {text:?}");
    }
    let case3 = std::fs::read_to_string(out.join("fig4c_case3.svg")).unwrap();
    assert!(has_text(&case3, "2-step") && !has_text(&case3, "1-step"));
    let fig5 = std::fs::read_to_string(out.join("fig5a_tau0.10.svg")).unwrap();
    assert!(has_text(&fig5, "ICP at touchdown") && has_text(&fig5, "4-step"));
    // tau_s typeset with a subscript in the title and the legend
    assert!(fig5.contains(&format!("{TAU_S} = 0.1 s (Case 1 ICP)")));
    assert!(!fig5.contains("_s") && !fig5.contains("tau"));
    let basin = std::fs::read_to_string(out.join("basin_case1_swing.svg")).unwrap();
    assert!(has_text(&basin, "N = 1") && has_text(&basin, "not capturable"));

    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("| method | claimed N | claims made | hold | fail |"));
    assert!(md.contains("| **omnicap exact** | all | 40692 |"));
    for m in [
        "| omnicap exact | 1 |",
        "| omnicap nearest-grid | 2 |",
        "| conventional tau_s = 0.1 s | 1 |",
        "| Case 3 | fig4c_case3 |",
        "| fig5a_tau0.10 | 0.1 | 0.1642 | 0.2343 | 0.2739 | 0.2962 |",
    ] {
        assert!(md.contains(m), "report.md lacks {m:?}");
    }
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["fig4"].as_array().unwrap().len(), 3);
    assert_eq!(report["fig5"].as_array().unwrap().len(), 3);
    let methods = report["comparison"]["methods"].as_array().unwrap();
    assert_eq!(methods.len(), 5);
    for m in methods {
        let t = &m["total"];
        assert_eq!(
            t["made"].as_u64().unwrap(),
            t["held"].as_u64().unwrap() + t["failed"].as_u64().unwrap()
        );
    }
    assert_eq!(report["files"].as_array().unwrap().len(), 14);
    assert_same_report_as_before(20, &out);
    // the off-grid evidence beside nearest-grid's grid-start figure is
    // computed: the prediction check and the Fig. 6 push, rerun here
    let (problem, levels) = {
        let db = omnicap_io::Database::load(&db_path).unwrap();
        (db.problem().unwrap(), db.into_parts().1.into_levels())
    };
    for (key, lookup) in [
        ("exact", Lookup::Exact),
        ("nearest_grid", Lookup::NearestGrid),
    ] {
        let stepper = OmnicapStepper::new(
            Controller::new(
                problem.clone(),
                levels.clone(),
                ControllerOptions { lookup, refine: 1 },
            )
            .unwrap(),
        );
        let check = prediction_check(&stepper, &CheckOptions::default()).unwrap();
        let got = &report["off_grid"][key];
        assert_eq!(got["prediction_check"]["agree"], check.total.agree, "{key}");
        assert_eq!(got["prediction_check"]["fell"], check.total.fell, "{key}");
        let s = Scenario::fig6();
        let run = simulate(&stepper, &s.initial, &s.impulses, &s.sim).unwrap();
        assert_eq!(got["fig6_push"]["steps"], run.steps, "{key}");
        assert_eq!(got["fig6_push"]["captured"], run.captured, "{key}");
    }
    let ng = &report["off_grid"]["nearest_grid"];
    let ex = &report["off_grid"]["exact"];
    // the paper's Fig. 6 push: nearest-grid falls, exact recovers
    assert_eq!(ng["fig6_push"]["failure"], "fell");
    assert_eq!(ex["fig6_push"]["captured"], true);
    assert!(md.contains(&format!(
        "nearest-grid lookup falls after {} steps while exact lookup recovers in {} steps",
        ng["fig6_push"]["steps"], ex["fig6_push"]["steps"]
    )));
    assert!(md.contains("there it holds 98.7 % of its claims"));
    assert!(md.contains(&format!(
        "| omnicap nearest-grid | {:.1} % |",
        100.0 * ng["prediction_check"]["agreement"].as_f64().unwrap()
    )));
    // the same inputs give the same bytes
    let again = dir.join("again");
    figures(
        &mut Vec::new(),
        &FiguresArgs {
            out: again.clone(),
            ..args
        },
    )
    .unwrap();
    for stem in stems {
        for ext in ["png", "svg"] {
            let name = format!("{stem}.{ext}");
            assert_eq!(
                std::fs::read(out.join(&name)).unwrap(),
                std::fs::read(again.join(&name)).unwrap(),
                "{name}"
            );
        }
    }
    // an unknown extension is an error, not a panic
    let fig = ConventionalFigure::new(
        &Conventional::new(db_problem(&db_path).model(), 0.1).unwrap(),
        Polar::new(0.06, 1.0),
        Polar::new(0.1, 1.5),
        2,
        "t",
    );
    assert!(
        Drawing::Conventional(fig)
            .write(&dir.join("x.jpg"), Size::default())
            .is_err()
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// `omnicap figures` on small grids draws what the basin has and lists
/// the rest with the reason, instead of aborting.
#[test]
fn figures_on_small_grids_skip_what_they_cannot_draw() {
    let dir = std::env::temp_dir().join(format!("omnicap-figures-small-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (m, drawn, missing) in [
        (
            6,
            &[
                "fig4a_case1",
                "fig4b_case2",
                "fig5a_tau0.10",
                "fig5b_tau0.32",
                "fig5c_tau0.52",
                "basin_case1_swing",
            ][..],
            &["fig4c_case3"][..],
        ),
        (
            4,
            &[][..],
            &[
                "fig4a_case1",
                "fig4b_case2",
                "fig4c_case3",
                "fig5a_tau0.10",
                "fig5b_tau0.32",
                "fig5c_tau0.52",
                "basin_case1_swing",
            ][..],
        ),
    ] {
        let mut config = omnicap_core::Config::nao_paper();
        config.analysis.grid = m;
        let (basin, _) = crate::solve::solve_with_progress(&config, true).unwrap();
        let db_path = dir.join(format!("m{m}.ocdb"));
        omnicap_io::Database::new(config, basin)
            .unwrap()
            .save(&db_path)
            .unwrap();
        let out = dir.join(format!("figs{m}"));
        let mut printed = Vec::new();
        figures(
            &mut printed,
            &FiguresArgs {
                db: DbArgs {
                    db: Some(db_path),
                    robot: RobotArgs::default(),
                },
                out: out.clone(),
                size: Size::new(640, 480),
                study: StudyArgs {
                    tau_s: PAPER_TAU_S.to_vec(),
                    population: Population::Basin,
                    reference: Reference::Icp,
                    refine: 1,
                    threads: None,
                },
                json: true,
            },
        )
        .unwrap();
        let printed: Value = serde_json::from_slice(&printed).unwrap();
        assert_eq!(printed["skipped"].as_array().unwrap().len(), missing.len());
        for stem in drawn {
            assert!(out.join(format!("{stem}.png")).is_file(), "M = {m}: {stem}");
        }
        for stem in missing {
            assert!(!out.join(format!("{stem}.png")).exists(), "M = {m}: {stem}");
        }
        let report: Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap())
                .unwrap();
        let skipped: Vec<&str> = report["skipped"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["figure"].as_str().unwrap())
            .collect();
        assert_eq!(skipped, missing, "M = {m}");
        for s in report["skipped"].as_array().unwrap() {
            assert!(s["reason"].as_str().unwrap().contains("Case"), "{s}");
        }
        assert_eq!(report["files"].as_array().unwrap().len(), 2 * drawn.len());
        assert_eq!(report["comparison"]["methods"].as_array().unwrap().len(), 5);
        let md = std::fs::read_to_string(out.join("report.md")).unwrap();
        assert!(md.contains("## Skipped"), "M = {m}");
        assert_same_report_as_before(m, &out);
        for stem in missing {
            assert!(md.contains(&format!("- `{stem}`: ")), "M = {m}: {stem}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

fn db_problem(path: &Path) -> Problem {
    omnicap_io::Database::load(path).unwrap().problem().unwrap()
}

/// `omnicap plot ...` as the command line gives it; what it prints.
fn run_plot(args: &[&str]) -> anyhow::Result<String> {
    use clap::Parser;
    #[derive(Parser)]
    struct Plot {
        #[command(subcommand)]
        what: super::PlotCommand,
    }
    let mut argv = vec!["plot"];
    argv.extend(args);
    let p = Plot::try_parse_from(argv).map_err(|e| anyhow::anyhow!("{e}"))?;
    let mut printed = Vec::new();
    super::plot(&mut printed, &p.what)?;
    Ok(String::from_utf8(printed)?)
}

fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let be = |i: usize| u32::from_be_bytes(bytes[i..i + 4].try_into().unwrap());
    (be(16), be(20))
}

/// `plot region --compare`: one panel per model beside the database's, a
/// wide default size, the same bytes for the same input; E1's regions
/// hold the paper's.
#[test]
fn plot_region_compare_draws_a_panel_per_model() {
    let dir = std::env::temp_dir().join(format!("omnicap-plot-compare-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut config = omnicap_core::Config::nao_paper();
    config.analysis.grid = 6;
    let (basin, _) = crate::solve::solve_with_progress(&config, true).unwrap();
    let db = dir.join("m6.ocdb");
    omnicap_io::Database::new(config, basin)
        .unwrap()
        .save(&db)
        .unwrap();
    let png = dir.join("cmp.png");
    let svg = dir.join("cmp.svg");
    let common = [
        "region",
        "--db",
        db.to_str().unwrap(),
        "--state",
        "0.07,60,0.15,80",
        "--compare",
        "cop:2x4,cop:2x4+ds",
        "--json",
    ];
    for out in [&png, &svg] {
        let mut args = common.to_vec();
        args.extend(["--out", out.to_str().unwrap()]);
        let printed: Value = serde_json::from_str(&run_plot(&args).unwrap()).unwrap();
        assert_eq!(printed["figure"], "region-comparison");
        assert_eq!(printed["panels"].as_array().unwrap().len(), 3);
    }
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(png_size(&bytes), (560 * 3 + 400, 640));
    let text = std::fs::read_to_string(&svg).unwrap();
    for label in [
        "paper",
        "E1 (R = 2, K = 4)",
        "E1 + E2 (R = 2, K = 4, 0.05 s)",
        "chosen CoP",
        "CoP choices",
    ] {
        assert!(has_text(&text, label), "missing {label:?}");
    }
    // again: the same bytes (the compared models come from the cache now)
    let again = dir.join("again.png");
    let mut args = common.to_vec();
    args.extend(["--out", again.to_str().unwrap()]);
    run_plot(&args).unwrap();
    assert_eq!(std::fs::read(&again).unwrap(), bytes);
    // an explicit size wins; a bad model is refused naming it
    let mut args = common.to_vec();
    args.extend(["--out", png.to_str().unwrap(), "--size", "1500x500"]);
    run_plot(&args).unwrap();
    assert_eq!(png_size(&std::fs::read(&png).unwrap()), (1500, 500));
    let e = run_plot(&[
        "region",
        "--db",
        db.to_str().unwrap(),
        "--state",
        "0.07,60,0.15,80",
        "--compare",
        "ankle",
        "--out",
        png.to_str().unwrap(),
    ])
    .unwrap_err()
    .to_string();
    assert!(e.contains("\"ankle\"") && e.contains("cop[:RxK]"), "{e}");
    let e = run_plot(&[
        "region",
        "--db",
        db.to_str().unwrap(),
        "--state",
        "0.07,60,0.15,80",
        "--compare",
        "cop:0x4",
        "--out",
        png.to_str().unwrap(),
    ])
    .unwrap_err();
    assert!(
        omnicap_core::error::display_chain(e.as_ref()).contains("analysis.cop.rings"),
        "{e:#}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// `plot basin-growth`: one curve per model with its |P_1| and |P_inf| in
/// the legend, the numbers of an independent solve (E1 and E2 on the sole
/// too, model.md section 11.1); robot flags the models set are refused.
#[test]
fn plot_basin_growth_draws_each_model() {
    let dir = std::env::temp_dir().join(format!("omnicap-plot-growth-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("growth.svg");
    let printed = run_plot(&[
        "basin-growth",
        "--grid",
        "5",
        "--models",
        "paper,capsule,cop:2x2,ds,cop:2x2+ds,cop:2x2+sole,ds+sole,cop:2x2+ds+sole",
        "--out",
        svg.to_str().unwrap(),
        "--json",
    ])
    .unwrap();
    let printed: Value = serde_json::from_str(&printed).unwrap();
    assert_eq!(printed["models"].as_array().unwrap().len(), 8);
    let text = std::fs::read_to_string(&svg).unwrap();
    for (spec, label) in [
        ("paper", "paper"),
        ("capsule", "capsule P0"),
        ("cop:2x2", "E1 (R = 2, K = 2)"),
        ("ds", "E2 (0.05 s double support)"),
        ("cop:2x2+ds", "E1 + E2 (R = 2, K = 2, 0.05 s)"),
        ("cop:2x2+sole", "E1 (R = 2, K = 2), sole 0.10 x 0.08 m"),
        ("ds+sole", "E2 (0.05 s double support), sole 0.10 x 0.08 m"),
        (
            "cop:2x2+ds+sole",
            "E1 + E2 (R = 2, K = 2, 0.05 s), sole 0.10 x 0.08 m",
        ),
    ] {
        let mut c = omnicap_core::Config::nao_paper();
        c.analysis.grid = 5;
        let c = spec
            .parse::<super::extended::ModelSpec>()
            .unwrap()
            .apply(&c)
            .unwrap();
        let p = Problem::new(&c).unwrap();
        let b = omnicap_core::Solve::new(&p).run().unwrap();
        let sizes = b.basin_sizes();
        let row = format!(
            "{label}: |P\u{2081}| = {}, |P\u{221e}| = {} (N = {})",
            sizes.first().copied().unwrap_or(0),
            b.capturable(),
            sizes.len()
        );
        assert!(has_text(&text, &row), "missing {row:?}");
    }
    let e = run_plot(&[
        "basin-growth",
        "--grid",
        "5",
        "--cop-rings",
        "2",
        "--out",
        svg.to_str().unwrap(),
    ])
    .unwrap_err()
    .to_string();
    assert!(e.contains("--cop-rings") && e.contains("--models"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

/// With `[robot.sole]` `figures` is refused by name before it writes
/// anything: Fig. 5 and the comparison are eq. 29's, a disk's only.
#[test]
fn figures_refuses_a_sole_before_writing() {
    let dir = std::env::temp_dir().join(format!("omnicap-figures-sole-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let cfg = dir.with_extension("toml");
    let mut config = omnicap_core::Config::nao_paper();
    config.analysis.grid = 6;
    config.robot.set_sole(0.10, 0.08);
    std::fs::write(&cfg, omnicap_io::render_config(&config)).unwrap();
    let args = FiguresArgs {
        db: DbArgs {
            db: None,
            robot: RobotArgs {
                config: Some(cfg.clone()),
                ..RobotArgs::default()
            },
        },
        out: dir.clone(),
        size: Size::new(640, 480),
        study: StudyArgs {
            tau_s: PAPER_TAU_S.to_vec(),
            population: Population::Basin,
            reference: Reference::Icp,
            refine: 1,
            threads: None,
        },
        json: true,
    };
    let e = figures(&mut Vec::new(), &args).unwrap_err().to_string();
    assert!(
        e.contains("[robot.sole]") && e.contains("plot region"),
        "{e}"
    );
    assert!(!dir.exists(), "nothing written");
    let _ = std::fs::remove_file(&cfg);
}
