//! The command bodies: `omnicap conventional`, `plot region|conventional|basin`,
//! `compare` and `figures` (which draws the figures and hands the results
//! to [`super::report`]).

use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;
use std::time::Instant;

use anyhow::{Result, bail};
use omnicap_control::{Controller, ControllerOptions, Outcome};
use omnicap_core::conventional::Conventional;
use omnicap_core::{FootShape, Polar, Problem, State, UNCAPTURABLE};
use omnicap_plot::{
    BasinFigure, BasinGrowthFigure, ChosenStep, ConventionalFigure, GrowthSeries, RegionComparison,
    RegionFigure, RegionPanel, Size, TAU_S,
};
use omnicap_study::{
    Comparison, FiguresReport, PAPER_TAU_S, PolarPoint, Reference, Skipped, StatePoint,
    TimedComparison, basin_counts, conventional_plan, conventional_region_sizes, swing_index,
};
use serde_json::{Value, json};

use super::args::{
    CompareArgs, ConventionalArgs, FiguresArgs, PlotBasinArgs, PlotBasinGrowthArgs, PlotCommand,
    PlotConventionalArgs, PlotRegionArgs, StudyArgs,
};
use super::extended::ModelSpec;
use super::report;

// ---------------------------------------------------------------------------
// helpers

fn polar_json(p: Polar) -> Value {
    json!(PolarPoint::from(p))
}

fn state_json(x: &State) -> Value {
    json!(StatePoint::from(x))
}

fn counts_json(m: &BTreeMap<u32, u32>) -> Value {
    let map: serde_json::Map<String, Value> =
        m.iter().map(|(n, c)| (n.to_string(), json!(c))).collect();
    Value::Object(map)
}

pub(super) enum Drawing {
    Region(RegionFigure),
    Conventional(ConventionalFigure),
    Basin(BasinFigure),
    Comparison(RegionComparison),
    Growth(BasinGrowthFigure),
}

impl Drawing {
    fn svg(&self, size: Size) -> Result<String> {
        Ok(match self {
            Drawing::Region(f) => f.to_svg(size)?,
            Drawing::Conventional(f) => f.to_svg(size)?,
            Drawing::Basin(f) => f.to_svg(size)?,
            Drawing::Comparison(f) => f.to_svg(size)?,
            Drawing::Growth(f) => f.to_svg(size)?,
        })
    }
    fn png(&self, size: Size) -> Result<Vec<u8>> {
        Ok(match self {
            Drawing::Region(f) => f.to_png(size)?,
            Drawing::Conventional(f) => f.to_png(size)?,
            Drawing::Basin(f) => f.to_png(size)?,
            Drawing::Comparison(f) => f.to_png(size)?,
            Drawing::Growth(f) => f.to_png(size)?,
        })
    }

    /// Writes the figure in the format the extension of `path` names.
    pub(super) fn write(&self, path: &Path, size: Size) -> Result<()> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let bytes = match ext.as_deref() {
            Some("svg") => self.svg(size)?.into_bytes(),
            Some("png") => self.png(size)?,
            _ => bail!(
                "{}: the output file must end in .png or .svg",
                path.display()
            ),
        };
        Ok(omnicap_io::write_atomic(path, &bytes)?)
    }

    /// Writes `<stem>.png` and `<stem>.svg` into `dir`; returns the file names.
    fn write_both(&self, dir: &Path, stem: &str, size: Size) -> Result<Vec<String>> {
        let mut names = Vec::new();
        for ext in ["png", "svg"] {
            let name = format!("{stem}.{ext}");
            self.write(&dir.join(&name), size)?;
            names.push(name);
        }
        Ok(names)
    }
}

fn region_figure(
    problem: &Problem,
    levels: &[u8],
    x: &State,
    refine: u32,
    title: String,
) -> Result<RegionFigure> {
    // the controller's one range check, for every --refine (1 included)
    omnicap_control::ControllerOptions {
        refine,
        ..Default::default()
    }
    .validate()?;
    let mut fig = RegionFigure::from_table(problem, levels, x, title)?;
    if refine > 1 {
        let cands = omnicap_core::candidates(problem, refine);
        fig.inputs = problem.capture_regions(levels, x, &cands);
    }
    Ok(fig)
}

fn region_counts(fig: &RegionFigure) -> BTreeMap<u32, u32> {
    let mut m = BTreeMap::new();
    for &(_, l) in &fig.inputs {
        if l != UNCAPTURABLE && l != 0 {
            *m.entry(u32::from(l)).or_insert(0) += 1;
        }
    }
    m
}

fn state_label(x: &State) -> String {
    format!(
        "ICP ({:.3} m, {:.0}\u{b0}), swing foot ({:.4} m, {:.0}\u{b0})",
        x.icp.r,
        x.icp.theta.to_degrees(),
        x.swing.r,
        x.swing.theta.to_degrees()
    )
}

fn run_compare(
    problem: &Problem,
    levels: &[u8],
    study: &StudyArgs,
    quiet: bool,
) -> Result<(Comparison, f64)> {
    let options = study.options();
    let total = omnicap_study::population_states(problem, levels, options.population).len() as u64;
    let pb = omnicap_progress::Progress::new(quiet, total, "compare", "states");
    let start = Instant::now();
    let c = omnicap_study::compare(problem, levels, &options, &|done, _| pb.set_position(done))?;
    pb.finish();
    Ok((c, start.elapsed().as_secs_f64()))
}

// ---------------------------------------------------------------------------
// commands

/// `omnicap conventional`.
pub fn conventional(w: &mut dyn Write, args: &ConventionalArgs) -> Result<()> {
    let config = args.robot.config()?;
    let problem = Problem::new(&config)?;
    let model = problem.model();
    let conv = Conventional::new(model, args.tau_s)?;
    let summary = conv.summary(config.name.as_deref(), args.steps);
    let mut report = serde_json::to_value(&summary)?;
    let icp_part = args.icp.map(|icp| {
        let x = State {
            icp,
            swing: Polar::new(f64::NAN, f64::NAN),
        };
        let plan = conventional_plan(&conv, &x);
        let sizes = conventional_region_sizes(&problem, &conv, icp);
        (plan, sizes, icp)
    });
    if let Some((plan, sizes, icp)) = &icp_part {
        report["icp"] = polar_json(*icp);
        report["icp_at_touchdown"] = polar_json(plan.icp_at_touchdown);
        report["nearest_admissible_landing"] = polar_json(plan.landing);
        report["landing_distance_m"] = json!(plan.distance_m);
        report["claimed_steps"] = json!(plan.claim);
        report["region_sizes"] = counts_json(sizes);
        report["region_inputs"] = json!(problem.grid().input_count());
    }
    if args.json {
        return crate::print_json(w, &report);
    }
    outln!(
        w,
        "conventional analysis (eq. 29), tau_s = {} s, l_max = {} m, w = {} m",
        args.tau_s,
        conv.step_length_max_m(),
        summary.foot_radius_m
    );
    for (k, r) in summary.radii.iter().enumerate() {
        outln!(w, "  r_{} = {r:.4} m", k + 1);
    }
    outln!(w, "  r_inf = {:.4} m", conv.r_inf());
    if let Some((plan, sizes, icp)) = icp_part {
        let [x, y] = plan.icp_at_touchdown.to_xy();
        outln!(
            w,
            "ICP ({:.4} m, {:.1} deg) -> at touchdown ({:.4} m, {:.1} deg) = ({x:.4}, {y:.4}) m",
            icp.r,
            icp.theta.to_degrees(),
            plan.icp_at_touchdown.r,
            plan.icp_at_touchdown.theta.to_degrees()
        );
        let [lx, ly] = plan.landing.to_xy();
        match plan.claim {
            Some(n) => outln!(
                w,
                "claims {n} step(s) suffice: nearest admissible landing ({lx:.4}, {ly:.4}) m, {:.4} m from it",
                plan.distance_m
            ),
            None => outln!(
                w,
                "no claim: the nearest admissible landing ({lx:.4}, {ly:.4}) m is {:.4} m >= r_inf away",
                plan.distance_m
            ),
        }
        let txt: Vec<String> = sizes
            .iter()
            .map(|(n, c)| format!("{n}-step: {c}"))
            .collect();
        outln!(
            w,
            "regions over the {} grid inputs: {}",
            problem.grid().input_count(),
            if txt.is_empty() {
                "none".into()
            } else {
                txt.join(", ")
            }
        );
    }
    Ok(())
}

/// `omnicap plot ...`.
pub fn plot(w: &mut dyn Write, cmd: &PlotCommand) -> Result<()> {
    match cmd {
        PlotCommand::Region(a) => plot_region(w, a),
        PlotCommand::Conventional(a) => plot_conventional(w, a),
        PlotCommand::Basin(a) => plot_basin(w, a),
        PlotCommand::BasinGrowth(a) => plot_basin_growth(w, a),
    }
}

/// The step the controller decides at the support-frame state `x` (exact
/// lookup, the figure's candidate refinement; `reference` breaks ties):
/// `None` unless it is a capturing step.
fn chosen_step(
    problem: &Problem,
    levels: &[u8],
    x: &State,
    refine: u32,
    reference: Reference,
) -> Result<Option<(ChosenStep, Value)>> {
    let ctl = Controller::new(
        problem.clone(),
        levels.to_vec(),
        ControllerOptions {
            refine,
            ..Default::default()
        },
    )?;
    let reference_xy = match reference {
        Reference::Icp => x.icp.to_xy(),
        Reference::Swing => x.swing.to_xy(),
    };
    let d = ctl.decide_state(x, reference_xy, None);
    let Outcome::Step { steps, landing } = d.outcome else {
        return Ok(None);
    };
    let json = json!({
        "steps": steps,
        "landing_support_polar": [landing.support.r, landing.support.theta],
        "cop_support": landing.cop_support,
        "cop_choice": landing.cop_choice,
        "double_support_s": landing.double_support_s,
        "step_duration_s": landing.step_duration_s,
    });
    Ok(Some((
        ChosenStep {
            landing: landing.support,
            cop_xy: landing.cop_support,
        },
        json,
    )))
}

/// One model's region figure at `x`, with its CoP choices and chosen step,
/// and the JSON of what was drawn.
fn region_panel(
    problem: &Problem,
    levels: &[u8],
    x: &State,
    a: &PlotRegionArgs,
    title: String,
) -> Result<(RegionFigure, Value)> {
    let mut fig = region_figure(problem, levels, x, a.refine, title)?.with_cop_choices(problem);
    let chosen = chosen_step(problem, levels, x, a.refine, a.reference)?;
    fig.chosen = chosen.as_ref().map(|(c, _)| *c);
    let counts = region_counts(&fig);
    let config = problem.config();
    let json = json!({
        "model": ModelSpec::of(config).to_string(),
        "label": ModelSpec::of(config).label(),
        "config": crate::robot::slug(config),
        "candidates": fig.inputs.len(),
        "region_sizes": counts_json(&counts),
        "state_level": counts.keys().next().copied(),
        "chosen": chosen.map(|(_, j)| j),
    });
    Ok((fig, json))
}

fn plot_region(w: &mut dyn Write, a: &PlotRegionArgs) -> Result<()> {
    let db = a.db.database(a.out.json)?;
    let problem = db.problem()?;
    let x = match (a.state, a.world.any()) {
        (Some(_), true) => bail!("give either --state or a world-frame situation, not both"),
        (Some(x), false) => x,
        (None, true) => a.world.state(problem.model())?,
        (None, false) => bail!(
            "give the state: --state R_CP,THETA_CP_DEG,R_SW,THETA_SW_DEG, or --com, --com-vel, --support, --support-pos and --swing"
        ),
    };
    let compare: Vec<ModelSpec> = a.compare.iter().map(|s| s.resolve(db.config())).collect();
    super::args::check_distinct("--compare", &compare, Some(ModelSpec::of(db.config())))?;
    let panels_n = 1 + a.compare.len();
    if panels_n > omnicap_plot::MAX_PANELS {
        bail!(
            "--compare: at most {} models beside the database's, got {}",
            omnicap_plot::MAX_PANELS - 1,
            a.compare.len()
        );
    }
    let title = a
        .title
        .clone()
        .unwrap_or_else(|| format!("Capture regions: {}", state_label(&x)));
    let (fig, first) = region_panel(&problem, db.levels(), &x, a, title.clone())?;
    let size = a.out.size_for_panels(panels_n);
    let mut panels_json = vec![first.clone()];
    if a.compare.is_empty() {
        Drawing::Region(fig.clone()).write(&a.out.out, size)?;
    } else {
        let mut panels = vec![RegionPanel {
            label: ModelSpec::of(db.config()).label(),
            figure: fig.clone(),
        }];
        for spec in &compare {
            let config = spec.apply(db.config())?;
            let other = crate::solve::cached_database_noted(&config, a.out.json)?;
            let p = other.problem()?;
            let (f, j) = region_panel(&p, other.levels(), &x, a, String::new())?;
            panels.push(RegionPanel {
                label: spec.label(),
                figure: f,
            });
            panels_json.push(j);
        }
        Drawing::Comparison(RegionComparison { title, panels }).write(&a.out.out, size)?;
    }
    let counts = region_counts(&fig);
    let level = counts.keys().next().copied();
    if a.out.json {
        return crate::print_json(
            w,
            &json!({
                "out": a.out.out,
                "figure": if a.compare.is_empty() { "region" } else { "region-comparison" },
                "state": state_json(&x),
                "grid": problem.grid().m(),
                "refine": a.refine,
                "size": size.to_string(),
                "candidates": fig.inputs.len(),
                "region_sizes": counts_json(&counts),
                "state_level": level,
                "chosen": first["chosen"],
                "panels": panels_json,
            }),
        );
    }
    outln!(w, "wrote {}: {}", a.out.out.display(), state_label(&x));
    for p in &panels_json {
        let txt: Vec<String> = p["region_sizes"]
            .as_object()
            .map(|m| m.iter().map(|(n, c)| format!("{n}-step: {c}")).collect())
            .unwrap_or_default();
        outln!(
            w,
            "  {}: regions over {} candidates: {}{}",
            p["label"].as_str().unwrap_or("?"),
            p["candidates"],
            if txt.is_empty() {
                "none (not capturable)".into()
            } else {
                txt.join(", ")
            },
            match p["chosen"].as_object() {
                Some(c) => format!(
                    "; chosen: N = {}, CoP choice {} at ({:.4}, {:.4}) m",
                    c["steps"],
                    c["cop_choice"],
                    c["cop_support"][0].as_f64().unwrap_or(f64::NAN),
                    c["cop_support"][1].as_f64().unwrap_or(f64::NAN)
                ),
                None => String::new(),
            }
        );
    }
    Ok(())
}

/// `omnicap plot basin-growth`: each model solved (cached) at the base
/// robot's grid, |P_N| over N.
fn plot_basin_growth(w: &mut dyn Write, a: &PlotBasinGrowthArgs) -> Result<()> {
    let set: Vec<&str> = [
        ("--zero-step", a.robot.zero_step.is_some()),
        ("--cop-rings", a.robot.cop_rings.is_some()),
        ("--cop-directions", a.robot.cop_directions.is_some()),
        ("--double-support", a.robot.double_support.is_some()),
    ]
    .into_iter()
    .filter_map(|(f, on)| on.then_some(f))
    .collect();
    if !set.is_empty() {
        bail!(
            "plot basin-growth: {} cannot be given: --models sets P0, the CoP choices and the double support of each curve",
            set.join(", ")
        );
    }
    let base = a.robot.config()?;
    let models: Vec<ModelSpec> = a.models.iter().map(|s| s.resolve(&base)).collect();
    super::args::check_distinct("--models", &models, None)?;
    if a.models.is_empty() || a.models.len() > omnicap_plot::SERIES_PALETTE.len() {
        bail!(
            "--models: 1..={} models, got {}",
            omnicap_plot::SERIES_PALETTE.len(),
            a.models.len()
        );
    }
    let mut series = Vec::new();
    let mut rows = Vec::new();
    for spec in &models {
        let config = spec.apply(&base)?;
        let start = Instant::now();
        let db = crate::solve::cached_database_noted(&config, a.out.json)?;
        let basin = db.basin();
        series.push(GrowthSeries {
            label: spec.label(),
            basin_sizes: basin.basin_sizes(),
        });
        rows.push(json!({
            "model": spec.to_string(),
            "label": spec.label(),
            "config": crate::robot::slug(&config),
            "basin_sizes": basin.basin_sizes(),
            "capturable_states": basin.capturable(),
            "converged_n": basin.converged_at(),
            "seconds": start.elapsed().as_secs_f64(),
        }));
    }
    let m = base.analysis.grid;
    let title = a.title.clone().unwrap_or_else(|| {
        format!(
            "Basin growth per extension: {}, M = {m} ({} grid states)",
            base.name.as_deref().unwrap_or("robot"),
            (u64::from(m) + 1).pow(4)
        )
    });
    let fig = BasinGrowthFigure { title, series };
    let size = a.out.size();
    Drawing::Growth(fig).write(&a.out.out, size)?;
    if a.out.json {
        return crate::print_json(
            w,
            &json!({
                "out": a.out.out,
                "figure": "basin-growth",
                "grid": m,
                "states": (u64::from(m) + 1).pow(4),
                "size": size.to_string(),
                "models": rows,
            }),
        );
    }
    outln!(w, "wrote {}: M = {m}", a.out.out.display());
    for r in &rows {
        let sizes = r["basin_sizes"].as_array().map_or(0, Vec::len);
        outln!(
            w,
            "  {:<32} |P_1| = {:>7}, |P_inf| = {:>7}, converged at N = {sizes}",
            r["label"].as_str().unwrap_or("?"),
            r["basin_sizes"][0].as_u64().unwrap_or(0),
            r["capturable_states"]
        );
    }
    Ok(())
}

fn plot_conventional(w: &mut dyn Write, a: &PlotConventionalArgs) -> Result<()> {
    let config = a.robot.config()?;
    let problem = Problem::new(&config)?;
    let conv = Conventional::new(problem.model(), a.tau_s)?;
    let steps = a.steps.clamp(1, 10);
    let title = a
        .title
        .clone()
        .unwrap_or_else(|| format!("Conventional capture regions, {TAU_S} = {} s", a.tau_s));
    let fig = ConventionalFigure::new(&conv, a.icp, a.swing, steps, title);
    Drawing::Conventional(fig.clone()).write(&a.out.out, a.out.size())?;
    let x = State {
        icp: a.icp,
        swing: a.swing,
    };
    let plan = conventional_plan(&conv, &x);
    let sizes = conventional_region_sizes(&problem, &conv, a.icp);
    if a.out.json {
        return crate::print_json(
            w,
            &json!({
                "out": a.out.out,
                "figure": "conventional",
                "tau_s": a.tau_s,
                "radii_drawn": fig.radii,
                "r_inf": conv.r_inf(),
                "icp": polar_json(a.icp),
                "swing": polar_json(a.swing),
                "icp_at_touchdown": polar_json(plan.icp_at_touchdown),
                "claimed_steps": plan.claim,
                "region_sizes": counts_json(&sizes),
                "region_inputs": problem.grid().input_count(),
            }),
        );
    }
    outln!(
        w,
        "wrote {}: tau_s = {} s, ICP at touchdown ({:.4} m, {:.1} deg), {} nested regions",
        a.out.out.display(),
        a.tau_s,
        plan.icp_at_touchdown.r,
        plan.icp_at_touchdown.theta.to_degrees(),
        steps
    );
    Ok(())
}

fn plot_basin(w: &mut dyn Write, a: &PlotBasinArgs) -> Result<()> {
    let db = a.db.database(a.out.json)?;
    let problem = db.problem()?;
    let idx = swing_index(&problem, a.swing)?;
    let axes = problem.grid().axes();
    let swing = Polar::new(axes[2].value(idx[0]), axes[3].value(idx[1]));
    let title = a.title.clone().unwrap_or_else(|| {
        format!(
            "Level N over the ICP, swing foot at ({:.4} m, {:.0}\u{b0})",
            swing.r,
            swing.theta.to_degrees()
        )
    });
    let fig = BasinFigure::from_table(&problem, db.levels(), idx, title)?;
    Drawing::Basin(fig.clone()).write(&a.out.out, a.out.size())?;
    let (counts, dead) = basin_counts(&fig.levels);
    if a.out.json {
        return crate::print_json(
            w,
            &json!({
                "out": a.out.out,
                "figure": "basin",
                "grid": problem.grid().m(),
                "swing_index": idx,
                "swing": polar_json(swing),
                "icp_points": fig.levels.len(),
                "states_per_level": counts_json(&counts),
                "not_capturable": dead,
            }),
        );
    }
    let txt: Vec<String> = counts
        .iter()
        .map(|(n, c)| format!("N = {n}: {c}"))
        .collect();
    outln!(
        w,
        "wrote {}: swing grid point {idx:?}; {} ICP points: {}, not capturable: {dead}",
        a.out.out.display(),
        fig.levels.len(),
        txt.join(", ")
    );
    Ok(())
}

/// `omnicap compare`.
pub fn compare(w: &mut dyn Write, a: &CompareArgs) -> Result<()> {
    let db = a.db.database(a.json)?;
    let problem = db.problem()?;
    let (c, seconds) = run_compare(&problem, db.levels(), &a.study, a.json)?;
    if a.json {
        let mut v = serde_json::to_value(&c)?;
        v["seconds"] = json!(seconds);
        return crate::print_json(w, &v);
    }
    outln!(
        w,
        "M = {}, zero step {}, {} start states ({}), reference {}; {seconds:.2} s",
        c.grid,
        c.zero_step,
        c.states,
        c.population.as_str(),
        c.reference.as_str()
    );
    out!(w, "{}", c.markdown_table(6));
    Ok(())
}

/// `omnicap figures`.
pub fn figures(w: &mut dyn Write, a: &FiguresArgs) -> Result<()> {
    let start = Instant::now();
    let db = a.db.database(a.json)?;
    let problem = db.problem()?;
    // Fig. 5 and the report's comparison are the conventional analysis's
    // (eq. 29), which holds for a disk foot (model.md section 11): refused
    // before any file is written
    if let FootShape::Sole { length_m, width_m } = *problem.model().foot() {
        anyhow::bail!(
            "figures: the configuration has [robot.sole] ({length_m} x {width_m} m), and Fig. 5 and the report compare with the conventional analysis (eq. 29), which holds for a disk foot only; draw the sole's figures with `omnicap plot region` and `omnicap plot basin`, compare it with the disk with `omnicap compare-models --models paper,sole`"
        );
    }
    let levels = db.levels();
    let dir = &a.out;
    crate::create_out_dir("--out", dir)?;
    let size = a.size;
    let mut files: Vec<String> = Vec::new();

    // What cannot be drawn on this basin (a small grid), and why.
    let mut skipped: Vec<Skipped> = Vec::new();

    // Fig. 4
    let cases = omnicap_study::fig4_search(&problem, levels)?;
    let mut fig4 = Vec::new();
    for ((found, letter), name) in cases
        .iter()
        .zip(['a', 'b', 'c'])
        .zip(["Case 1", "Case 2", "Case 3"])
    {
        let stem = format!("fig4{letter}_{}", name.to_lowercase().replace(' ', ""));
        let case = match found {
            Ok(case) => case,
            Err(e) => {
                skipped.push(Skipped {
                    figure: stem,
                    case: Some(name.into()),
                    reason: e.to_string(),
                });
                continue;
            }
        };
        let title = format!(
            "Fig. 4({letter}) {}: {}",
            case.name,
            state_label(&case.state)
        );
        let fig = RegionFigure::from_table(&problem, levels, &case.state, title)?;
        files.extend(Drawing::Region(fig).write_both(dir, &stem, size)?);
        fig4.push(report::fig4_row(&problem, case, stem));
    }

    // Fig. 5 and the basin map are drawn at Case 1's state.
    let mut fig5 = Vec::new();
    let mut basin = None;
    match &cases[0] {
        Err(e) => {
            let reason = format!("drawn at Fig. 4 Case 1's state, which this basin lacks ({e})");
            for (tau, letter) in PAPER_TAU_S.iter().zip(['a', 'b', 'c']) {
                skipped.push(Skipped {
                    figure: format!("fig5{letter}_tau{tau:.2}"),
                    case: None,
                    reason: reason.clone(),
                });
            }
            skipped.push(Skipped {
                figure: "basin_case1_swing".into(),
                case: None,
                reason,
            });
        }
        Ok(case1) => {
            for (tau, letter) in PAPER_TAU_S.iter().zip(['a', 'b', 'c']) {
                let conv = Conventional::new(problem.model(), *tau)?;
                let title = format!(
                    "Fig. 5({letter}) conventional regions, {TAU_S} = {tau} s (Case 1 ICP)"
                );
                let fig =
                    ConventionalFigure::new(&conv, case1.state.icp, case1.state.swing, 4, title);
                let stem = format!("fig5{letter}_tau{tau:.2}");
                files.extend(Drawing::Conventional(fig).write_both(dir, &stem, size)?);
                fig5.push(report::fig5_row(&problem, &conv, &case1.state, stem));
            }

            // Basin map at Case 1's swing foot
            let stem = "basin_case1_swing";
            let idx = [case1.index[2], case1.index[3]];
            let title = format!(
                "Level N over the ICP, swing foot at ({:.4} m, {:.0}\u{b0})",
                case1.state.swing.r,
                case1.state.swing.theta.to_degrees()
            );
            let bfig = BasinFigure::from_table(&problem, levels, idx, title)?;
            basin = Some(report::basin_map(&bfig, stem, idx, case1.state.swing));
            files.extend(Drawing::Basin(bfig).write_both(dir, stem, size)?);
        }
    }
    for s in skipped.iter().filter(|_| a.json) {
        tracing::warn!(
            figure = s.figure.as_str(),
            reason = s.reason.as_str(),
            "figure skipped"
        );
    }

    // The comparison
    let (comparison, compare_s) = run_compare(&problem, levels, &a.study, a.json)?;
    let off_grid = report::off_grid_evidence(&problem, levels, &a.study)?;

    let report = FiguresReport {
        config: db.config().name.clone(),
        grid: problem.grid().m(),
        zero_step: problem.model().zero_step().as_str().into(),
        capturable_states: db.basin().capturable(),
        basin_sizes: db.basin().basin_sizes(),
        fig4,
        fig5,
        basin,
        comparison: TimedComparison {
            comparison,
            elapsed_s: compare_s,
        },
        off_grid,
        files,
        skipped,
        elapsed_s: start.elapsed().as_secs_f64(),
    };
    let json = report::write(dir, &report)?;
    if a.json {
        return crate::print_json(w, &json);
    }
    outln!(
        w,
        "wrote {} figures, report.md and report.json to {} in {:.2} s",
        report.files.len(),
        dir.display(),
        start.elapsed().as_secs_f64()
    );
    if !report.skipped.is_empty() {
        outln!(
            w,
            "skipped {} of the 7 figures, which this basin cannot show (M = {}; the paper's cases need a finer grid):",
            report.skipped.len(),
            report.grid
        );
        for s in &report.skipped {
            outln!(w, "  {}: {}", s.figure, s.reason);
        }
    }
    Ok(())
}
