//! Tests that count allocations: a time step, an LCP solve and the
//! frictional LCP's reassembly allocate nothing once their workspaces have
//! grown.
//!
//! The counting global allocator is installed for this binary only, so the
//! other tests run on the system allocator as they are. It counts per
//! thread, so that tests running in parallel do not see each other's
//! allocations (nor the test harness's); everything the crate computes runs
//! in the calling thread (faer with `Par::Seq` throughout, no threads of
//! its own), so a per-thread count sees every allocation of a step or a
//! solve.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

#[path = "../lcp/support.rs"]
mod support;

mod solvers;
mod statics;
mod steps;
#[path = "../support/two_blocks.rs"]
mod two_blocks;

struct Counting;

thread_local! {
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = COUNT.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = COUNT.try_with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations (and reallocations) made by this thread while running `f`,
/// and what `f` returned.
fn allocations<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let before = COUNT.with(Cell::get);
    let r = f();
    (COUNT.with(Cell::get) - before, r)
}
