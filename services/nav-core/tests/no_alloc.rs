//! No allocation after construction: a counting global allocator (per thread,
//! so parallel tests do not disturb each other) wraps the system allocator,
//! and the whole alignment and navigation run through the push API must
//! allocate nothing.
use nav_core::{Ins, InsConfig, Phase};
use nav_sim::profile::ProfileBuilder;
use nav_sim::{simulate, SimConfig};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCS: Cell<u64> = const { Cell::new(0) };
}

// SAFETY: every call is forwarded unchanged to the system allocator, which
// upholds the GlobalAlloc contract; the counter is a const-initialised
// thread-local Cell, which neither allocates nor re-enters the allocator.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        // SAFETY: same layout contract as our caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: ptr was allocated by System with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        // SAFETY: ptr was allocated by System with this layout.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> u64 {
    ALLOCS.with(|c| c.get())
}

#[test]
fn alignment_and_navigation_allocate_nothing() {
    let prof = ProfileBuilder::new(0.3)
        .stand(120.0)
        .accelerate(10.0, 10.0)
        .turn(10.0, 90.0)
        .build();
    let rec = simulate(&prof, &SimConfig::paper(2));
    let mut cfg = InsConfig::new(rec.config.start);
    cfg.static_s = 120.0;
    cfg.coarse_s = 30.0;
    let mut ins = Ins::new(cfg).unwrap();
    // The counter itself must work.
    let a0 = allocations();
    drop(std::hint::black_box(vec![1u8; 16]));
    assert_eq!(
        allocations(),
        a0 + 1,
        "the counting allocator is not counting"
    );

    let before = allocations();
    for inc in &rec.imu {
        ins.push_imu(inc).unwrap();
        std::hint::black_box(ins.state());
    }
    let n = allocations() - before;
    assert_eq!(ins.phase(), Phase::Navigating);
    assert_eq!(n, 0, "{n} allocations in {} IMU epochs", rec.imu.len());
}
