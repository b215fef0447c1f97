//! Shared fixtures: the solved nao-paper preset, built once per test binary.

#![allow(dead_code, missing_docs, clippy::unwrap_used, clippy::expect_used)]

use std::sync::{Mutex, OnceLock};

use omnicap_control::{Controller, ControllerOptions, Lookup};
use omnicap_core::{Config, Problem, Solve};
use omnicap_sim::OmnicapStepper;

type Solved = Vec<(u32, Problem, Vec<u8>)>;

pub fn solved(m: u32) -> (Problem, Vec<u8>) {
    static CACHE: OnceLock<Mutex<Solved>> = OnceLock::new();
    let mut guard = CACHE.get_or_init(Default::default).lock().unwrap();
    if let Some((_, p, l)) = guard.iter().find(|(mm, _, _)| *mm == m) {
        return (p.clone(), l.clone());
    }
    let mut c = Config::nao_paper();
    c.analysis.grid = m;
    let p = Problem::new(&c).unwrap();
    let basin = Solve::new(&p).run().unwrap();
    guard.push((m, p.clone(), basin.levels().to_vec()));
    (p, basin.into_levels())
}

pub fn omnicap(m: u32, lookup: Lookup) -> OmnicapStepper {
    let (p, l) = solved(m);
    OmnicapStepper::new(Controller::new(p, l, ControllerOptions { lookup, refine: 1 }).unwrap())
}

pub fn model() -> omnicap_core::Model {
    omnicap_core::Problem::new(&Config::nao_paper())
        .unwrap()
        .model()
        .clone()
}

/// Runs `f` inside a pool of `threads` workers: the library runs on the
/// caller's pool and never builds one.
pub fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}
