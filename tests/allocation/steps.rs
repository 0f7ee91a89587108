//! A time step allocates nothing: a counting global allocator watches the
//! steps of the three paper examples after a short warm-up (the first
//! steps size the LCP solver's workspaces and the impulse system).

use contact2d::paper;
use contact2d::prelude::*;

use crate::allocations;

/// Allocations made by `steps` steps of `simulation` (in this thread,
/// where the steps run).
fn allocations_over(simulation: &mut Simulation, steps: usize) -> usize {
    let (count, result) = allocations(|| {
        for _ in 0..steps {
            simulation.step()?;
        }
        Ok::<(), Error>(())
    });
    result.unwrap();
    count
}

#[test]
fn steps_do_not_allocate() {
    // First, the counter itself counts.
    let (count, probe) = allocations(|| std::hint::black_box(vec![1u8; 16]));
    drop(probe);
    assert_eq!(count, 1);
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
