//! The sole solve against the disk solve in one run (the target: a
//! sole solve at M = 20 within 3x the disk's), medians of `runs` solves
//! each, interleaved:
//! `cargo run --release -p omnicap-core --example sole_timing -- [M] [runs] [length_m width_m]
//! [rings directions double_support_s]` (the last three set E1 and E2 on
//! both, the capsule P0 with double support).
use omnicap_core::{Config, Problem, Solve};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let arg = |i: usize| args.get(i).and_then(|s| s.parse::<f64>().ok());
    let m = arg(1).map_or(20, |v| v as u32);
    let runs = arg(2).map_or(5, |v| v as usize);
    let (length_m, width_m) = (arg(3).unwrap_or(0.10), arg(4).unwrap_or(0.08));
    let mut disk = Config::nao_paper();
    disk.analysis.grid = m;
    disk.analysis.cop.rings = arg(5).map_or(1, |v| v as u32);
    disk.analysis.cop.directions = arg(6).map_or(1, |v| v as u32);
    disk.robot.double_support_s = arg(7).unwrap_or(0.0);
    if disk.robot.double_support_s > 0.0 {
        disk.analysis.zero_step = omnicap_core::ZeroStep::Capsule;
    }
    let mut sole = disk.clone();
    sole.robot.set_sole(length_m, width_m);
    let problems = [Problem::new(&disk)?, Problem::new(&sole)?];
    let mut seconds = [Vec::new(), Vec::new()];
    for _ in 0..runs {
        for (p, s) in problems.iter().zip(&mut seconds) {
            let start = std::time::Instant::now();
            let basin = Solve::new(p).run()?;
            s.push(start.elapsed().as_secs_f64());
            std::hint::black_box(basin.capturable());
        }
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (d, s) = (median(&mut seconds[0]), median(&mut seconds[1]));
    let sizes = Solve::new(&problems[1]).run()?;
    println!(
        "M={m} runs={runs} cop {:?} T_ds {} disk {d:.3} s, sole {length_m} x {width_m} {s:.3} s (median), ratio {:.2}; sole balanced={} |P_N|={:?}",
        problems[0].model().cop_grid(),
        problems[0].model().double_support_s(),
        s / d,
        sizes.balanced(),
        sizes.basin_sizes()
    );
    Ok(())
}
