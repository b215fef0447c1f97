//! The solver's memory estimate (`omnicap_core::budget`) against the heap
//! the solver really allocates, measured with a counting allocator: within
//! a factor of 2 either way at small grids, so that `--max-memory` refusals
//! are honest.
#![allow(unsafe_code, clippy::unwrap_used, missing_docs)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use omnicap_core::{Config, Problem, Solve, SolveOptions};

struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards every call to the system allocator unchanged and only
// counts the bytes.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: same contract as the caller's.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let now = LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOC: Counting = Counting;

/// Peak heap growth of `f` over the heap in use before it, bytes.
fn peak_during(f: impl FnOnce()) -> usize {
    let base = LIVE.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    f();
    PEAK.load(Ordering::Relaxed) - base
}

/// One test only in this binary, so that no other test allocates meanwhile.
#[test]
fn memory_estimate_is_within_a_factor_of_two_of_the_measured_peak() {
    // the solver runs on the caller's pool: two workers, built before measuring
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    pool.install(measure_each_grid);
}

fn measure_each_grid() {
    for (grid, zero_step) in [(12, "disk"), (16, "disk"), (16, "capsule")] {
        let mut c = Config::nao_paper();
        c.analysis.grid = grid;
        c.analysis.zero_step = zero_step.parse().unwrap();
        let p = Problem::new(&c).unwrap();
        let options = SolveOptions::default();
        let est = omnicap_core::budget::estimate(&p, &options);
        let measured = peak_during(|| {
            let b = Solve::new(&p).options(&options).run().unwrap();
            std::hint::black_box(b);
        });
        let ratio = est.peak_bytes as f64 / measured as f64;
        eprintln!(
            "M = {grid} {zero_step}: estimated {} B, measured {measured} B, ratio {ratio:.2}",
            est.peak_bytes
        );
        assert!(
            (0.5..=2.0).contains(&ratio),
            "M = {grid} {zero_step}: estimate {} B vs measured {measured} B",
            est.peak_bytes
        );
    }
}
