use contact2d::paper;
use contact2d::prelude::*;
fn main() {
    let r: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(8);
    let mut sim = paper::oblique_plate_refined(0.4, r)
        .unwrap()
        .build()
        .unwrap();
    sim.run_until(0.01, |_| {}).unwrap();
    let n0 = sim.step_count();
    let t = std::time::Instant::now();
    let (mut piv, mut solves, mut impulse_steps) = (0, 0, 0);
    sim.run_until(0.07, |s| {
        piv += s.last_step().lcp_pivots;
        solves += s.last_step().lcp_solves;
        impulse_steps += usize::from(s.last_step().lcp_solves > 1);
    })
    .unwrap();
    let steps = sim.step_count() - n0;
    eprintln!("r={r}: {:.3} ms/step over {steps} contact steps, pivots {piv}, lcp solves {solves}, impulse steps {impulse_steps}", t.elapsed().as_secs_f64() * 1e3 / steps as f64);
    use contact2d::paper::plate::*;
    let mesh = Mesh::rectangle([0.0, 0.0], [WIDTH, HEIGHT], 16 * r, 8 * r).unwrap();
    let material =
        Material::plane_stress(YOUNGS_MODULUS, POISSONS_RATIO, DENSITY, THICKNESS).unwrap();
    let mut plain = DynamicContactProblem::builder()
        .body(Body::new(mesh, material).with_initial_velocity(INITIAL_VELOCITY))
        .time_step(TIME_STEP / r as f64)
        .build()
        .unwrap();
    let t = std::time::Instant::now();
    plain.run_until(0.06, |_| {}).unwrap();
    eprintln!(
        "      plain {:.3} ms/step",
        t.elapsed().as_secs_f64() * 1e3 / plain.step_count() as f64
    );
}
