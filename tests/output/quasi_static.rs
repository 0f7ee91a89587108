//! The quasi-static driver's output: the same files as the dynamics
//! (history.csv, pairs.csv, probes.csv, the VTK series) through the
//! recorder, with the pseudo-time as the time column and the energy
//! columns closing the static balance `elastic = load work + friction work`.

use contact2d::output::{Probe, Recorder, VtkOutput};
use contact2d::prelude::*;
use contact2d::problem::QuasiStatic;

use crate::csv_rows;

/// A block on a floor pushed down by a ramped pressure on its top and, if
/// `push > 0`, sideways by a ramped traction on its left (below the
/// friction limit); with `mu = 0` its bottom left node is fixed, which
/// holds it sideways.
fn block(mu: f64, push: f64) -> QuasiStatic {
    let mesh = Mesh::rectangle([0.0, 0.0], [0.1, 0.05], 8, 4).unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    let rubber = Isotropic {
        youngs_modulus: 1e7,
        poissons_ratio: 0.3,
        density: 2000.0,
    };
    let mut body = Body::new(mesh, Material::plane_stress(rubber, 0.01).unwrap())
        .with_load(Load::traction(Edge::Top, [0.0, -2e4]).ramped(0.0, 1.0));
    if push > 0.0 {
        body = body.with_load(Load::traction(Edge::Left, [push, 0.0]).ramped(0.0, 1.0));
    }
    let pairs: Vec<usize> = if mu == 0.0 {
        body = body.with_fixed_nodes([bottom[0]]);
        bottom[1..].to_vec()
    } else {
        bottom
    };
    let mut builder = DynamicContactProblem::builder();
    let id = builder.add_body(body);
    let simulation = builder
        .rigid_obstacle(Obstacle::floor(0.0).unwrap(), id, pairs, mu)
        .with_time_step(1e-3)
        .build()
        .unwrap();
    QuasiStatic::new(simulation).unwrap()
}

#[test]
fn quasi_static_increments_are_recorded_with_their_pseudo_times() {
    for (name, mu, push) in [("frictionless", 0.0, 0.0), ("frictional", 0.3, 3e3)] {
        let dir = std::env::temp_dir().join(format!(
            "contact2d-quasi-static-{name}-{}",
            std::process::id()
        ));
        let mut steps = block(mu, push);
        let probes = vec![Probe::new("corner", 0, 0)];
        let mut recorder = Recorder::new(&dir, steps.simulation(), probes)
            .unwrap()
            .with_vtk(VtkOutput::named("block").with_step_interval(2))
            .unwrap();
        // The starting state, then the increments.
        recorder.record_quasi_static(&steps);
        let times = [0.0, 0.25, 0.5, 0.75, 1.0];
        let mut load_work = vec![];
        let mut friction_work = vec![];
        let mut elastic = vec![];
        steps
            .run(&times, |s| {
                recorder.record_quasi_static(s);
                load_work.push(s.solution().load_work);
                friction_work.push(s.solution().friction_work);
                elastic.push(s.solution().elastic_energy);
            })
            .unwrap();
        assert_eq!(steps.increments(), times.len());
        recorder.finish().unwrap();

        let (header, rows) = csv_rows(&std::fs::read(dir.join("history.csv")).unwrap());
        let col = |n: &str| header.iter().position(|h| h == n).unwrap();
        let value = |row: &Vec<String>, n: &str| row[col(n)].parse::<f64>().unwrap();
        assert_eq!(rows.len(), 1 + times.len(), "{name}");
        // The time column: the simulation's time (0) for the start, then
        // the pseudo-times, exactly.
        assert_eq!(value(&rows[0], "t"), 0.0);
        for (k, &t) in times.iter().enumerate() {
            let row = &rows[k + 1];
            assert_eq!(value(row, "t").to_bits(), t.to_bits(), "{name} row {k}");
            // The energy columns are the driver's balance.
            assert_eq!(value(row, "elastic_energy"), elastic[k]);
            assert_eq!(value(row, "external_work"), load_work[k]);
            assert_eq!(value(row, "contact_work"), friction_work[k]);
            assert_eq!(value(row, "kinetic_energy"), 0.0);
            let scale = load_work[k].abs().max(elastic[k]);
            let balance = elastic[k] - load_work[k] - friction_work[k];
            assert!(
                balance.abs() <= 1e-9 * scale,
                "{name} t = {t}: elastic {} load work {} friction work {}",
                elastic[k],
                load_work[k],
                friction_work[k]
            );
            assert!(
                value(row, "energy_residual").abs() <= 1e-9 * scale,
                "{name} t = {t}: residual {}",
                value(row, "energy_residual")
            );
        }
        assert!(load_work[times.len() - 1] > 0.0);
        if mu > 0.0 {
            // Pairs near the pushed edge slip: the friction work is
            // nonzero (and the trapezoidal rule is what closes the balance).
            assert!(friction_work.iter().all(|&w| w <= 0.0));
            assert!(friction_work[times.len() - 1] < -1e-4 * load_work[times.len() - 1]);
        } else {
            assert!(friction_work.iter().all(|&w| w == 0.0));
        }

        // pairs.csv and probes.csv: every row at a pseudo-time.
        let pairs = steps.simulation().contact().len();
        let (_, rows) = csv_rows(&std::fs::read(dir.join("pairs.csv")).unwrap());
        assert_eq!(rows.len(), pairs * (1 + times.len()));
        for (k, &t) in times.iter().enumerate() {
            for row in &rows[(k + 1) * pairs..(k + 2) * pairs] {
                assert_eq!(row[0].parse::<f64>().unwrap(), t);
            }
        }
        let (_, rows) = csv_rows(&std::fs::read(dir.join("probes.csv")).unwrap());
        let probe_times: Vec<f64> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
        assert_eq!(probe_times, [0.0, 0.0, 0.25, 0.5, 0.75, 1.0]);

        // The VTK series: the start and every second increment (2 and 4,
        // at 0.25 and 0.75), listed with their pseudo-times.
        let pvd = std::fs::read_to_string(dir.join("block.pvd")).unwrap();
        for (k, t) in [(0, "0"), (1, "0.25"), (2, "0.75")] {
            assert!(
                pvd.contains(&format!(
                    "timestep=\"{t}\" group=\"\" part=\"0\" file=\"block_{k:04}.vtu\""
                )),
                "{name}: {pvd}"
            );
        }
        assert!(!dir.join("block_0003.vtu").exists());
        let vtu = String::from_utf8_lossy(&std::fs::read(dir.join("block_0002.vtu")).unwrap())
            .into_owned();
        assert!(vtu.contains("t = 0.75 "), "{name}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
