use contact2d::paper;
use contact2d::prelude::*;
fn main() {
    let which = std::env::args().nth(1).unwrap_or_default();
    let t = std::time::Instant::now();
    for _ in 0..20 {
        match which.as_str() {
            "rods" => {
                let mut s = paper::rod_impact(KimKwak::trapezoidal())
                    .unwrap()
                    .build()
                    .unwrap();
                s.run_until(242.0 * 0.621e-6, |_| {}).unwrap();
            }
            "plate" => {
                for mu in [0.0, 0.1, 0.4] {
                    let mut s = paper::oblique_plate(mu).unwrap().build().unwrap();
                    s.run_until(0.2, |_| {}).unwrap();
                }
            }
            _ => {
                let mut s = paper::round_plate().unwrap().build().unwrap();
                s.run_until(3e-3, |_| {}).unwrap();
            }
        }
    }
    eprintln!("{:.3} ms per run", t.elapsed().as_secs_f64() * 1e3 / 20.0);
}
