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
    use contact2d::paper::plate::*;
    let mesh = Mesh::rectangle([0.0, 0.0], [WIDTH, HEIGHT], 16 * r, 8 * r).unwrap();
    let material =
        Material::plane_stress(YOUNGS_MODULUS, POISSONS_RATIO, DENSITY, THICKNESS).unwrap();
    let plain = DynamicContactProblem::builder()
        .body(Body::new(mesh, material))
        .time_step(TIME_STEP / r as f64)
        .build()
        .unwrap();
    eprintln!(
        "nnz(L): contact-ordered {} plain AMD {}",
        sim.integrator().effective_factor_nnz(),
        plain.integrator().effective_factor_nnz()
    );
    sim.run_until(0.02, |_| {}).unwrap();
    let cp = sim.checkpoint();
    let t = std::time::Instant::now();
    let mut piv = 0;
    for _ in 0..50 {
        sim.restore(&cp);
        sim.step().unwrap();
        piv += sim.last_step().lcp_pivots;
    }
    eprintln!(
        "{:.3} ms/step, pivots {}",
        t.elapsed().as_secs_f64() * 1e3 / 50.0,
        piv
    );
}
