//! `omnicap_controller_decide` allocates nothing, on answers and on every
//! error path (a counting global allocator).

#![allow(clippy::unwrap_used, clippy::expect_used)]
#![allow(unsafe_code)] // a counting global allocator and the C API

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::ptr;
use std::sync::atomic::{AtomicUsize, Ordering};

use common::{controller, random_situation, sized_out};
use omnicap::*;
use rand::SeedableRng;

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator, only counting.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn decide_allocates_nothing() {
    for options in [
        None,
        Some(omnicap_controller_options {
            lookup: omnicap_lookup::OMNICAP_LOOKUP_NEAREST_GRID,
            refine: 1,
        }),
        Some(omnicap_controller_options {
            lookup: omnicap_lookup::OMNICAP_LOOKUP_EXACT,
            refine: 3,
        }),
    ] {
        let ctl = controller(10, options);
        let mut rng = rand::rngs::SmallRng::seed_from_u64(5);
        let mut situations: Vec<_> = (0..500).map(|_| random_situation(&mut rng)).collect();
        let mut bad = situations[0];
        bad.com_vel[1] = f64::NAN;
        situations.push(bad);
        let bad_side: [u8; size_of::<omnicap_situation>()] = {
            let mut bytes = [0u8; size_of::<omnicap_situation>()];
            let side = std::mem::offset_of!(omnicap_situation, support_side);
            bytes[side..side + 4].copy_from_slice(&9u32.to_ne_bytes());
            bytes
        };
        let mut out = sized_out();
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        let mut checksum = 0i64;
        let mut errors = 0;
        for s in &situations {
            // SAFETY: live controller, valid situation, writable out.
            let status = unsafe { omnicap_controller_decide(ctl, s, out.as_mut_ptr()) };
            // SAFETY: written on every path with a non-NULL out.
            checksum += i64::from(unsafe { out.assume_init_ref() }.steps);
            errors += usize::from(status != omnicap_status::OMNICAP_OK);
        }
        // SAFETY: the error paths: NULL arguments, an unknown side (the
        // byte buffer is aligned enough for read_unaligned), an unset struct_size.
        unsafe {
            let mut unsized_out = [0u8; 256];
            for status in [
                omnicap_controller_decide(ctl, &situations[0], unsized_out.as_mut_ptr().cast()),
                omnicap_controller_decide(ptr::null(), &situations[0], out.as_mut_ptr()),
                omnicap_controller_decide(ctl, ptr::null(), out.as_mut_ptr()),
                omnicap_controller_decide(ctl, &situations[0], ptr::null_mut()),
                omnicap_controller_decide(ctl, bad_side.as_ptr().cast(), out.as_mut_ptr()),
            ] {
                errors += usize::from(status != omnicap_status::OMNICAP_OK);
            }
            let _ = omnicap_last_error_message();
        }
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        assert_eq!(
            after - before,
            0,
            "{options:?}: {} allocations",
            after - before
        );
        assert_eq!(errors, 6);
        assert!(checksum != 0);
        // SAFETY: created above, freed once.
        unsafe { omnicap_controller_free(ctl) };
    }
}
