//! Cost of `Controller::decide` on random situations inside the domain:
//! `cargo run --release -p omnicap-control --example decide_cost -- [samples] [exact|nearest-grid]`.
//! Under `valgrind --tool=callgrind --toggle-collect='*decide_batch*'` it
//! gives instruction counts that do not depend on machine load.
use omnicap_control::{Controller, ControllerOptions, Lookup, Side, Situation};
use omnicap_core::{Config, Problem, Solve};

fn lcg(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

#[inline(never)]
fn decide_batch(ctl: &Controller, situations: &[Situation]) -> u64 {
    situations
        .iter()
        .map(|s| ctl.decide(s).input_level() as u64)
        .sum()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(20_000);
    let lookup: Lookup = args.get(2).map_or(Ok(Lookup::Exact), |s| s.parse())?;
    let r_top: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(0.2);
    let problem = Problem::new(&Config::nao_paper())?;
    let basin = Solve::new(&problem).run()?;
    let ctl = Controller::new(
        problem,
        basin.into_levels(),
        ControllerOptions { lookup, refine: 1 },
    )?;
    let mut rng = 42u64;
    let omega0 = (9.81f64 / 0.3).sqrt();
    let situations: Vec<Situation> = (0..n)
        .map(|_| {
            let r = 0.04 + (r_top - 0.04) * lcg(&mut rng);
            let t = std::f64::consts::TAU * lcg(&mut rng);
            let rs = 0.09 + 0.13 * lcg(&mut rng);
            let ts = 0.35 + 2.44 * lcg(&mut rng);
            Situation {
                com_world: [0.0, 0.0].into(),
                com_vel_world: [r * t.cos() * omega0, r * t.sin() * omega0].into(),
                support_side: Side::Right,
                support_world: [0.0, 0.0].into(),
                swing_world: [rs * ts.cos(), rs * ts.sin()].into(),
                reference_world: [0.0, 0.1 + 0.1 * lcg(&mut rng)].into(),
            }
        })
        .collect();
    let start = std::time::Instant::now();
    let sum = decide_batch(&ctl, &situations);
    let us = start.elapsed().as_secs_f64() * 1e6 / n as f64;
    let mut times: Vec<f64> = situations
        .iter()
        .map(|s| {
            let t = std::time::Instant::now();
            std::hint::black_box(ctl.decide(std::hint::black_box(s)));
            t.elapsed().as_secs_f64() * 1e6
        })
        .collect();
    times.sort_by(f64::total_cmp);
    println!(
        "p50 {:.2} us, p90 {:.2} us, p99 {:.2} us, max {:.2} us",
        times[n / 2],
        times[n * 9 / 10],
        times[n * 99 / 100],
        times[n - 1]
    );
    let mut by_steps: std::collections::BTreeMap<Option<u8>, Vec<f64>> = Default::default();
    for s in &situations {
        let t = std::time::Instant::now();
        let d = std::hint::black_box(ctl.decide(std::hint::black_box(s)));
        by_steps
            .entry(d.steps())
            .or_default()
            .push(t.elapsed().as_secs_f64() * 1e6);
    }
    for (k, mut v) in by_steps {
        v.sort_by(f64::total_cmp);
        let m = v.len();
        println!(
            "  steps {k:?}: {m} cases, p50 {:.2} us, p99 {:.2} us",
            v[m / 2],
            v[m * 99 / 100]
        );
    }
    let capturable = situations
        .iter()
        .filter(|s| ctl.decide(s).steps().is_some())
        .count();
    println!(
        "{n} decisions ({}, r_cp < {r_top}), mean {us:.2} us, {:.0}% capturable, checksum {sum}",
        lookup.as_str(),
        100.0 * capturable as f64 / n as f64
    );
    Ok(())
}
