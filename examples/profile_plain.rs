use contact2d::prelude::*;
fn main() {
    let r: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(8);
    use contact2d::paper::plate::*;
    let mesh = Mesh::rectangle([0.0, 0.0], [WIDTH, HEIGHT], 16 * r, 8 * r).unwrap();
    let material =
        Material::plane_stress(YOUNGS_MODULUS, POISSONS_RATIO, DENSITY, THICKNESS).unwrap();
    let mut plain = DynamicContactProblem::builder()
        .body(Body::new(mesh, material).with_initial_velocity(INITIAL_VELOCITY))
        .time_step(TIME_STEP / r as f64)
        .build()
        .unwrap();
    eprintln!("nnz(L) {}", plain.integrator().effective_factor_nnz());
    let t = std::time::Instant::now();
    for _ in 0..300 {
        plain.step().unwrap();
    }
    eprintln!(
        "plain {:.3} ms/step",
        t.elapsed().as_secs_f64() * 1e3 / 300.0
    );
}
