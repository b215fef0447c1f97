//! The controller call allocates nothing (DEVELOPERS.md style 6).

#![allow(clippy::unwrap_used, clippy::expect_used)]
#![allow(unsafe_code)] // a counting global allocator

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use common::{controller, random_situation};
use omnicap_control::{Lookup, Side};
use rand::SeedableRng;

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn decide_allocates_nothing() {
    for (lookup, refine) in [
        (Lookup::Exact, 1),
        (Lookup::NearestGrid, 1),
        (Lookup::Exact, 3),
    ] {
        let ctl = controller(10, lookup, refine);
        check_no_alloc(&ctl, lookup);
    }
    // the extended model (E1 + E2): 8 CoP choices, double support
    let mut c = omnicap_core::Config::nao_paper();
    c.analysis.grid = 8;
    c.analysis.zero_step = omnicap_core::ZeroStep::Capsule;
    c.analysis.cop = omnicap_core::config::CopConfig {
        rings: 2,
        directions: 4,
    };
    c.robot.double_support_s = 0.05;
    check_config(&c);
    // the sole (feet.md): the paper's model, and E1 + E2 on it
    let mut sole = omnicap_core::Config::nao_paper();
    sole.analysis.grid = 8;
    sole.robot.set_sole(0.10, 0.08);
    check_config(&sole);
    c.robot.set_sole(0.10, 0.08);
    check_config(&c);
}

fn check_config(c: &omnicap_core::Config) {
    let p = omnicap_core::Problem::new(c).unwrap();
    let levels = omnicap_core::Solve::new(&p).run().unwrap().into_levels();
    for lookup in [Lookup::Exact, Lookup::NearestGrid] {
        let options = omnicap_control::ControllerOptions { lookup, refine: 1 };
        let ctl = omnicap_control::Controller::new(p.clone(), levels.clone(), options).unwrap();
        check_no_alloc(&ctl, lookup);
    }
}

fn check_no_alloc(ctl: &omnicap_control::Controller, lookup: Lookup) {
    {
        let mut rng = rand::rngs::SmallRng::seed_from_u64(3);
        let mut situations: Vec<_> = (0..500)
            .map(|i| random_situation(&mut rng, if i % 2 == 0 { Side::Right } else { Side::Left }))
            .collect();
        let mut bad = situations[0];
        bad.com_vel_world[0] = f64::NAN;
        situations.push(bad);
        let mut region = vec![0u8; ctl.candidates().len()];
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        let mut checksum = 0u64;
        for s in &situations {
            let d = ctl.decide(s);
            let e = ctl.decide_with_region(s, &mut region);
            checksum += d.steps().unwrap_or(9) as u64 + e.input_level() as u64;
        }
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        assert_eq!(
            after - before,
            0,
            "{lookup:?}: {} allocations",
            after - before
        );
        assert!(checksum > 0);
    }
}
