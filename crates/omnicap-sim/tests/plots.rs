//! The simulation figures: legends beside the data, numbered footprints,
//! marked non-monotone sweep directions, PNG = the SVG rasterized.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{model, omnicap};
use omnicap_control::Lookup;
use omnicap_sim::{
    InitialState, OneStepStepper, Scenario, StepController, SweepOptions, plot, push_sweep,
    simulate,
};

/// The `x` attribute of the `<text>` element whose content is `text`.
fn text_x(svg: &str, text: &str) -> Option<f64> {
    let at = svg.find(&format!(">\n{text}\n</text>"))?;
    let open = svg[..at].rfind("<text x=\"")? + "<text x=\"".len();
    let end = open + svg[open..].find('"')?;
    svg[open..end].parse().ok()
}

/// The largest x of the SVG's polygons and polylines (`points="x,y ..."`):
/// the right edge of the drawn data (and, in the polar plot, of the rings).
fn data_x_max(svg: &str) -> f64 {
    let mut max = f64::NEG_INFINITY;
    for chunk in svg.split("points=\"").skip(1) {
        let end = chunk.find('"').unwrap();
        for p in chunk[..end].split_whitespace() {
            let x: f64 = p.split(',').next().unwrap().parse().unwrap();
            max = max.max(x);
        }
    }
    max
}

/// Fig. 6 top view at the nearest-grid lookup (seven steps): the legend sits
/// right of every data element, and every footprint carries its step number.
#[test]
fn top_view_legend_beside_the_data_and_numbered_footprints() {
    let ctl = omnicap(20, Lookup::NearestGrid);
    let mut s = Scenario::fig6();
    s.sim.record = true;
    let r = simulate(&ctl, &s.initial, &s.impulses, &s.sim).unwrap();
    assert!(r.landings.len() >= 3, "{} landings", r.landings.len());
    let top = plot::top_view(&r, &s.initial, 0.04, "top").unwrap();
    let data_right = data_x_max(&top.svg);
    for label in [
        "actual footprint",
        "modified (planned) footprint",
        "CoM path",
        "ICP path",
        "initial swing foot",
    ] {
        let x = text_x(&top.svg, label).unwrap_or_else(|| panic!("no legend row {label:?}"));
        assert!(
            x > data_right,
            "{label:?} at x = {x} over data up to {data_right}"
        );
    }
    for k in 0..=r.landings.len() {
        assert!(
            top.svg.contains(&format!(">\n{k}\n</text>")),
            "footprint {k} not numbered"
        );
    }
    assert_eq!(top.png, omnicap_plot::svg_to_png(&top.svg).unwrap());
}

/// The polar sweep plot: legend beside the rings (not over their labels),
/// and a direction whose scan was not monotone is marked, with its own
/// legend rows; without one, no such rows.
#[test]
fn sweep_polar_marks_non_monotone_directions() {
    let exact = omnicap(12, Lookup::Exact);
    let one = OneStepStepper::new(model());
    let ctls: [&dyn StepController; 2] = [&exact, &one];
    let opts = SweepOptions {
        directions: 6,
        tolerance_mps: 0.02,
        scan_step_mps: 0.1,
        ..SweepOptions::default()
    };
    let mut rep = push_sweep(&InitialState::fig6(), &ctls, &opts, &|_, _| {}).unwrap();
    for c in &mut rep.controllers {
        for r in &mut c.rows {
            if let Some(scan) = &mut r.scan {
                scan.monotonic = true;
            }
        }
    }
    let plain = plot::sweep_polar(&rep, "test").unwrap();
    assert!(!plain.svg.contains("non-monotone"));
    let ring_label_right = data_x_max(&plain.svg);
    let x = text_x(
        &plain.svg,
        &format!(
            "{} (mean {:.3} m/s)",
            rep.controllers[0].controller, rep.controllers[0].mean_dv_mps
        ),
    )
    .unwrap();
    assert!(
        x > ring_label_right,
        "legend at {x}, rings up to {ring_label_right}"
    );

    let row = &mut rep.controllers[0].rows[1];
    let scan = row.scan.as_mut().unwrap();
    scan.monotonic = false;
    scan.first_failure_mps = Some(row.max_dv_mps - 0.1);
    let marked = plot::sweep_polar(&rep, "test").unwrap();
    assert!(text_x(&marked.svg, "not monotone: largest recovered").is_some());
    assert!(text_x(&marked.svg, "  a smaller push failed (scan)").is_some());
    // one more ring (the marker) and a cross than without the mark
    assert!(marked.svg.matches("<circle").count() > plain.svg.matches("<circle").count());
}

/// A sweep report by hand: one controller per radius list, directions
/// evenly spaced from 0 deg.
fn report(curves: &[(&str, Vec<f64>)]) -> omnicap_sim::SweepReport {
    use omnicap_sim::sweep::{ControllerSweep, SweepRow};
    let controllers = curves
        .iter()
        .map(|(name, radii)| {
            let n = radii.len();
            let rows: Vec<SweepRow> = radii
                .iter()
                .enumerate()
                .map(|(k, &r)| SweepRow {
                    direction_deg: 360.0 * k as f64 / n as f64,
                    max_dv_mps: r,
                    max_dv_dimensionless: r / 1.716,
                    saturated: false,
                    steps_at_max: 1,
                    scan: None,
                })
                .collect();
            ControllerSweep {
                controller: (*name).into(),
                mean_dv_mps: radii.iter().sum::<f64>() / n as f64,
                min_dv_mps: radii.iter().copied().fold(f64::INFINITY, f64::min),
                rows,
            }
        })
        .collect();
    omnicap_sim::SweepReport {
        options: SweepOptions::default(),
        sqrt_g_z0_mps: 1.716,
        controllers,
        non_monotonic: 0,
        simulations: 0,
    }
}

/// Each `<polyline>` of this stroke colour, as its list of points.
fn polylines(svg: &str, stroke: &str) -> Vec<Vec<(f64, f64)>> {
    svg.split("<polyline")
        .skip(1)
        .filter(|el| el.contains(&format!("stroke=\"{stroke}\"")))
        .map(|el| {
            let at = el.find("points=\"").unwrap() + "points=\"".len();
            let end = at + el[at..].find('"').unwrap();
            el[at..end]
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect()
        })
        .collect()
}

/// The box of the `<text>` whose content is `text`, from its anchor,
/// baseline shift and font size (width estimated at 0.55 em a character).
fn text_box(svg: &str, text: &str) -> Option<[f64; 4]> {
    let at = svg.find(&format!(">\n{text}\n</text>"))?;
    let open = svg[..at].rfind("<text ")?;
    let el = &svg[open..at];
    let attr = |name: &str| -> Option<&str> {
        let a = el.find(&format!(" {name}=\""))? + name.len() + 3;
        Some(&el[a..a + el[a..].find('"')?])
    };
    let x: f64 = attr("x")?.parse().ok()?;
    let y: f64 = attr("y")?.parse().ok()?;
    let size: f64 = attr("font-size")?.parse().ok()?;
    let w = 0.55 * size * text.chars().count() as f64;
    let h = size;
    let x0 = match attr("text-anchor") {
        Some("middle") => x - w / 2.0,
        Some("end") => x - w,
        _ => x,
    };
    let y0 = match attr("dy") {
        Some("0.76em") => y,
        Some("0.5ex") => y - h / 2.0,
        _ => y - h,
    };
    Some([x0, y0, x0 + w, y0 + h])
}

/// True when the segment a -> b passes through the box (sampled every px).
fn crosses(a: (f64, f64), b: (f64, f64), bx: &[f64; 4]) -> bool {
    let n = ((b.0 - a.0).hypot(b.1 - a.1).ceil() as usize).max(1);
    (0..=n).any(|k| {
        let t = k as f64 / n as f64;
        let (x, y) = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
        x > bx[0] && x < bx[2] && y > bx[1] && y < bx[3]
    })
}

/// Curves on the rings 0.3 and 0.5 m/s in every direction: no ring label
/// sits on a curve (before, every label sat at 75 degrees, on the ring,
/// where these curves run).
#[test]
fn sweep_ring_labels_avoid_the_curves() {
    let rep = report(&[
        ("round", vec![0.5; 24]),
        ("inner", vec![0.3; 24]),
        (
            "lopsided",
            (0..24)
                .map(|k| 0.4 + 0.15 * (f64::from(k) * 15f64.to_radians()).sin())
                .collect(),
        ),
    ]);
    let fig = plot::sweep_polar(&rep, "rings").unwrap();
    let colors = ["#0072B2", "#D55E00", "#009E73"];
    let curves: Vec<Vec<(f64, f64)>> = colors
        .iter()
        .flat_map(|c| polylines(&fig.svg, c))
        .filter(|p| p.iter().all(|q| q.0 < 1000.0)) // not the legend's sample
        .collect();
    assert!(!curves.is_empty());
    let mut labels = 0;
    for k in 1..=5 {
        let rr = 0.1 * f64::from(k);
        let text = format!("{rr:.2} m/s ({:.3})", rr / rep.sqrt_g_z0_mps);
        let bx = text_box(&fig.svg, &text).unwrap_or_else(|| panic!("no label {text:?}"));
        labels += 1;
        for c in &curves {
            for w in c.windows(2) {
                assert!(
                    !crosses(w[0], w[1], &bx),
                    "{text:?} at {bx:?} on a curve {w:?}"
                );
            }
        }
    }
    assert_eq!(labels, 5);
}

/// Two controllers with the same results (the conventional stepper and the
/// one-step heuristic, or five models at a coarse grid): both are drawn,
/// in complementary dashes (no piece of one equals a piece of the other),
/// and the legend says that they coincide and where; a third, different,
/// is drawn solid and named in no such row.
#[test]
fn sweep_coinciding_curves_get_distinct_dashes() {
    let same: Vec<f64> = (0..12)
        .map(|k| 0.4 + 0.1 * (f64::from(k) * 30f64.to_radians()).sin())
        .collect();
    let other: Vec<f64> = same.iter().map(|r| r - 0.05).collect();
    let rep = report(&[
        ("conventional", same.clone()),
        ("one-step", same),
        ("exact", other),
    ]);
    let fig = plot::sweep_polar(&rep, "equal").unwrap();
    let data = |c: &str| -> Vec<Vec<(f64, f64)>> {
        polylines(&fig.svg, c)
            .into_iter()
            .filter(|p| p.iter().all(|q| q.0 < 1000.0))
            .collect()
    };
    let (a, b) = (data("#0072B2"), data("#D55E00"));
    assert!(
        a.len() >= 12 && b.len() >= 12,
        "{} and {} pieces",
        a.len(),
        b.len()
    );
    for p in &a {
        assert!(
            !b.contains(p),
            "the same dash {p:?} in both: one hides the other"
        );
    }
    assert!(text_x(&fig.svg, "equal results: dashes in turn").is_some());
    assert!(text_x(&fig.svg, "conventional = one-step").is_some());
    assert!(text_x(&fig.svg, "in 12 of 12 directions").is_some());
    assert!(!fig.svg.contains("= exact"));
    assert!(!fig.svg.contains("exact ="));
}
