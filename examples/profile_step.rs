use contact2d::paper;
fn main() {
    let r: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(8);
    for _ in 0..3 {
        let mut sim = paper::oblique_plate_refined(0.4, r).unwrap().build().unwrap();
        sim.run_until(0.07, |_| {}).unwrap();
    }
}
