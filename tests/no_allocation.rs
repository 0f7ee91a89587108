//! A time step allocates nothing: a counting global allocator watches the
//! steps of the three paper examples after a short warm-up (the first
//! steps size the LCP solver's workspaces and the impulse system).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use contact2d::paper;
use contact2d::prelude::*;

struct Counting;

static COUNTING: AtomicBool = AtomicBool::new(false);
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.load(Ordering::Relaxed) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.load(Ordering::Relaxed) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made by `steps` steps of `simulation` (run in this thread;
/// the test harness runs the tests of this file one after another).
fn allocations_over(simulation: &mut Simulation, steps: usize) -> usize {
    ALLOCATIONS.store(0, Ordering::SeqCst);
    COUNTING.store(true, Ordering::SeqCst);
    let mut result = Ok(());
    for _ in 0..steps {
        if let Err(e) = simulation.step() {
            result = Err(e);
            break;
        }
    }
    COUNTING.store(false, Ordering::SeqCst);
    result.unwrap();
    ALLOCATIONS.load(Ordering::SeqCst)
}

#[test]
fn steps_do_not_allocate() {
    // One test function, so that no other test allocates concurrently.
    // First, the counter itself counts.
    ALLOCATIONS.store(0, Ordering::SeqCst);
    COUNTING.store(true, Ordering::SeqCst);
    let probe = std::hint::black_box(vec![1u8; 16]);
    COUNTING.store(false, Ordering::SeqCst);
    drop(probe);
    assert_eq!(ALLOCATIONS.load(Ordering::SeqCst), 1);
    let cases: Vec<(&str, Simulation, usize, usize)> = vec![
        (
            "oblique plate, mu = 0.4",
            paper::oblique_plate(0.4).unwrap().build().unwrap(),
            3,
            30,
        ),
        (
            "round plate",
            paper::round_plate().unwrap().build().unwrap(),
            60,
            200,
        ),
        (
            "rods",
            paper::rod_impact(KimKwak::trapezoidal())
                .unwrap()
                .build()
                .unwrap(),
            10,
            50,
        ),
    ];
    for (name, mut simulation, warm_up, steps) in cases {
        for _ in 0..warm_up {
            simulation.step().unwrap();
        }
        let count = allocations_over(&mut simulation, steps);
        assert_eq!(count, 0, "{name}: {count} allocations in {steps} steps");
    }
}
