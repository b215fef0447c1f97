//! Quick timing of the solver without the CLI:
//! `cargo run --release -p omnicap-core --example solve_timing -- M [threads]`.
use omnicap_core::{Config, Problem, Solve, SolveEvent};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let mut config = Config::nao_paper();
    config.analysis.grid = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(20);
    // the library runs on the caller's pool: size the global one
    if let Some(threads) = args.get(2).and_then(|s| s.parse().ok()) {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build_global()?;
    }
    let problem = Problem::new(&config)?;
    let start = std::time::Instant::now();
    let show = |e| {
        if let SolveEvent::LevelFinished {
            level,
            new_states,
            seconds,
        } = e
        {
            eprintln!("level {level}: +{new_states} in {seconds:.3}s");
        }
    };
    let basin = Solve::new(&problem).observe(&show).run()?;
    println!(
        "M={} states={} capturable={} levels={:?} {:.3}s",
        config.analysis.grid,
        problem.grid().state_count(),
        basin.capturable(),
        basin.new_states_per_level(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
