//! The output writers: what is written reads back, exactly.

use contact2d::output::{HistoryWriter, PairsWriter, Probe, ProbesWriter, VtkEncoding, VtkSeries};
use contact2d::paper::{self, plate};

mod quasi_static;
mod results;
#[path = "../support/two_blocks.rs"]
mod two_blocks;

pub(crate) fn csv_rows(bytes: &[u8]) -> (Vec<String>, Vec<Vec<String>>) {
    let text = String::from_utf8(bytes.to_vec()).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

#[test]
fn csv_tables_read_back_exactly() {
    let mut sim = paper::oblique_plate(0.4).unwrap().build().unwrap();
    let mut history = HistoryWriter::new(Vec::new()).unwrap();
    let mut pairs = PairsWriter::new(Vec::new()).unwrap();
    let mut probes =
        ProbesWriter::new(Vec::new(), &sim, vec![Probe::new("A", 0, plate::POINT_A)]).unwrap();
    assert!(ProbesWriter::new(Vec::new(), &sim, vec![Probe::new("B", 0, 999)]).is_err());
    assert!(ProbesWriter::new(Vec::new(), &sim, vec![Probe::new("a,b", 0, 1)]).is_err());
    let mut expected_uy = vec![];
    let mut expected_pn8 = vec![];
    let mut record = |s: &contact2d::problem::Simulation| {
        history.write(s).unwrap();
        pairs.write(s).unwrap();
        probes.write(s).unwrap();
        expected_uy.push(s.node_displacement(0, plate::POINT_A).unwrap()[1]);
        expected_pn8.push(s.last_step().contact.normal_force[8]);
    };
    record(&sim);
    sim.run_until(0.1, &mut record).unwrap();
    let (header, rows) = csv_rows(&history.finish().unwrap());
    assert_eq!(
        header.join(","),
        "t,kinetic_energy,elastic_energy,external_work,contact_work,impulse_energy_change,\
prescribed_work,energy_residual,step_impulse_energy_change,total_normal_force,total_tangential_force,\
pairs_open,pairs_stick,pairs_slip,lcp_pivots,lcp_residual,damping_work"
    );
    assert_eq!(rows.len(), 21);
    for (k, row) in rows.iter().enumerate() {
        // Times are k dt exactly.
        assert_eq!(row[0].parse::<f64>().unwrap(), k as f64 * plate::TIME_STEP);
        // pairs_open, pairs_stick, pairs_slip.
        let counts: usize = row[11..14]
            .iter()
            .map(|c| c.parse::<usize>().unwrap())
            .sum();
        assert_eq!(counts, 17);
    }
    assert_eq!(rows[0][11], "17", "all pairs open at t = 0");
    let (header, rows) = csv_rows(&pairs.finish().unwrap());
    assert_eq!(header.len(), 9);
    assert_eq!(rows.len(), 21 * 17);
    for (k, row) in rows.iter().filter(|r| r[1] == "8").enumerate() {
        assert_eq!(row[2], "8");
        assert_eq!(row[3], "", "a rigid obstacle has no second node");
        assert_eq!(
            row[5].parse::<f64>().unwrap().to_bits(),
            expected_pn8[k].to_bits()
        );
        assert!(["open", "stick", "slip"].contains(&row[4].as_str()));
    }
    let (header, rows) = csv_rows(&probes.finish().unwrap());
    assert_eq!(header.join(","), "t,probe,ux,uy,vx,vy");
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row[1], "A");
        assert_eq!(
            row[3].parse::<f64>().unwrap().to_bits(),
            expected_uy[k].to_bits()
        );
    }
}

/// The energy balance checked from `history.csv` alone, column by name: on
/// every row the residual column is the balance of the other columns, and
/// it is round-off for the trapezoidal rule; the columns hold what
/// `Energies` holds, with its signs; no negative zero anywhere.
#[test]
fn history_csv_closes_the_energy_balance_on_its_own() {
    for (name, build) in [
        ("oblique plate", paper::oblique_plate(0.4).unwrap()),
        ("round plate", paper::round_plate().unwrap()),
    ] {
        let mut sim = build.build().unwrap();
        let mut history = HistoryWriter::new(Vec::new()).unwrap();
        let mut impulse_energy = vec![];
        history.write(&sim).unwrap();
        impulse_energy.push(sim.energies().impulse_energy_change);
        sim.run_until(0.2_f64.min(100.0 * sim.time_step()), |s| {
            impulse_energy.push(s.energies().impulse_energy_change);
            history.write(s).map_err(contact2d::Error::from)
        })
        .unwrap();
        let bytes = history.finish().unwrap();
        let text = String::from_utf8(bytes.clone()).unwrap();
        assert!(
            !text
                .split([',', '\n'])
                .any(|field| field.starts_with("-0") && field.parse::<f64>() == Ok(0.0)),
            "{name}: a negative zero"
        );
        let (header, rows) = csv_rows(&bytes);
        let column = |key: &str| header.iter().position(|h| h == key).unwrap();
        let value = |row: &[String], key: &str| row[column(key)].parse::<f64>().unwrap();
        let initial = value(&rows[0], "kinetic_energy") + value(&rows[0], "elastic_energy");
        let mut impacts = 0.0;
        for (k, row) in rows.iter().enumerate() {
            let work = value(row, "external_work")
                + value(row, "contact_work")
                + value(row, "impulse_energy_change")
                + value(row, "prescribed_work")
                + value(row, "damping_work");
            let residual =
                value(row, "kinetic_energy") + value(row, "elastic_energy") - initial - work;
            let written = value(row, "energy_residual");
            assert!(
                (residual - written).abs() <= 1e-14 * initial,
                "{name} row {k}: {residual} vs {written}"
            );
            assert!(
                written.abs() <= 1e-12 * initial,
                "{name} row {k}: {written}"
            );
            // The cumulative column is the sum of the per-step one, with
            // the sign of Energies::impulse_energy_change.
            impacts += value(row, "step_impulse_energy_change");
            assert_eq!(value(row, "impulse_energy_change"), impulse_energy[k]);
            assert!((impacts - impulse_energy[k]).abs() <= 1e-14 * initial);
            assert!(value(row, "contact_work") <= 0.0);
        }
        assert!(
            value(rows.last().unwrap(), "contact_work") < 0.0,
            "{name}: contact did work"
        );
    }
}

/// The `k`-th DataArray named `name` of a `.vtu` file, as numbers.
pub(crate) fn vtu_array(text: &str, name: &str) -> Vec<f64> {
    let start = text
        .find(&format!("Name=\"{name}\""))
        .unwrap_or_else(|| panic!("no array {name}"));
    let body_start = start + text[start..].find('>').unwrap() + 1;
    let body_end = body_start + text[body_start..].find("</DataArray>").unwrap();
    text[body_start..body_end]
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect()
}

#[test]
fn vtk_series_reads_back() {
    let dir = std::env::temp_dir().join(format!("contact2d-vtk-{}", std::process::id()));
    let mut sim = paper::rod_impact(contact2d::integrator::KimKwak::trapezoidal())
        .unwrap()
        .build()
        .unwrap();
    let mut series = VtkSeries::new(&dir, "rods")
        .unwrap()
        .with_encoding(VtkEncoding::Ascii);
    series.write(&sim).unwrap();
    for _ in 0..10 {
        sim.step().unwrap();
    }
    let path = series.write(&sim).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let nodes = 61 * 7 + 31 * 7;
    let cells = 60 * 6 + 30 * 6;
    assert!(text.contains(&format!(
        "NumberOfPoints=\"{nodes}\" NumberOfCells=\"{cells}\""
    )));
    let displacement = vtu_array(&text, "displacement");
    assert_eq!(displacement.len(), 3 * nodes);
    for (k, pair) in sim.displacement().chunks_exact(2).enumerate() {
        assert_eq!(displacement[3 * k].to_bits(), pair[0].to_bits());
        assert_eq!(displacement[3 * k + 1].to_bits(), pair[1].to_bits());
        assert_eq!(displacement[3 * k + 2], 0.0);
    }
    let status = vtu_array(&text, "contact_status");
    assert_eq!(
        status.iter().filter(|&&s| s >= 0.0).count(),
        14,
        "7 pairs, two nodes each"
    );
    let normal = vtu_array(&text, "normal_force");
    let total: f64 = sim.last_step().total_normal_force.iter().sum();
    // Node-to-node pairs have no master shares.
    assert!((0..7).all(|j| sim.contact().master_shares(j).is_none()));
    // Each pair's total force is written once, on its first node.
    assert!((normal.iter().sum::<f64>() - total).abs() <= 1e-12 * total.abs());
    assert!(total > 0.0, "the rods are pressed together");
    let sxx = vtu_array(&text, "sigma_xx");
    assert_eq!(sxx.len(), cells);
    assert!(
        sxx.iter().any(|&s| s < 0.0),
        "compressive stress near the interface"
    );
    let connectivity = vtu_array(&text, "connectivity");
    assert_eq!(connectivity.len(), 4 * cells);
    assert!(connectivity.iter().all(|&n| (n as usize) < nodes));
    let pvd_path = series.finish().unwrap();
    let pvd = std::fs::read_to_string(&pvd_path).unwrap();
    assert!(pvd.contains("timestep=\"0\" group=\"\" part=\"0\" file=\"rods_0000.vtu\""));
    let t10 = 10.0 * contact2d::paper::rods::TIME_STEP;
    let mut expected = String::new();
    expected.push_str(&format!("{t10:e}"));
    assert!(pvd.contains(&format!("timestep=\"{expected}\"")), "{pvd}");
    assert!(dir.join("rods_0001.vtu").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The Python that runs `check_vtk.py`: `CONTACT2D_PYTHON` if set (a venv
/// with meshio or vtk), else `python3`.
pub(crate) fn python() -> String {
    std::env::var("CONTACT2D_PYTHON").unwrap_or_else(|_| "python3".into())
}

/// The VTK series opened by real readers (VTK's own Python package and
/// meshio, whichever are installed) through `check_vtk.py`: every file
/// opens without a warning or an error, with the right points, quads and
/// arrays. Skips, with a note, where python3 or both readers are missing.
#[test]
fn vtk_series_opens_in_real_readers() {
    let dir = std::env::temp_dir().join(format!("contact2d-vtk-reader-{}", std::process::id()));
    let mut sim = paper::round_plate().unwrap().build().unwrap();
    let mut series = VtkSeries::new(&dir, "round").unwrap();
    series.write(&sim).unwrap();
    sim.run_until(60.0 * paper::round::TIME_STEP, |s| {
        if s.step_count() % 20 == 0 {
            series.write(s).map(|_| ()).map_err(contact2d::Error::from)
        } else {
            Ok(())
        }
    })
    .unwrap();
    let pvd = series.finish().unwrap();
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/output/check_vtk.py");
    let (points, cells) = (81, 64);
    let output = match std::process::Command::new(python())
        .arg(&script)
        .arg(&pvd)
        .arg(points.to_string())
        .arg(cells.to_string())
        .output()
    {
        Ok(output) => output,
        Err(e) => {
            eprintln!("skipped: cannot run python3 ({e})");
            return;
        }
    };
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    if output.status.code() == Some(3) {
        eprintln!("skipped: {stdout}");
        return;
    }
    assert!(
        output.status.success() && stderr.trim().is_empty(),
        "{stdout}\n{stderr}"
    );
    assert!(stdout.contains("opened 4 files"), "{stdout}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Surface pairs in `pairs.csv` and the VTK file: the second member is
/// the master node nearer the closest point (empty when the slave node is
/// not in contact, whose gap is `inf`), and each pair's normal force is
/// written on its slave node only, so that the file's total is the pairs'
/// total.
#[test]
fn surface_pairs_are_written_without_lying() {
    use contact2d::prelude::*;
    // Overhanging on the right: three slave nodes beyond the master.
    let (builder, lower, upper) = two_blocks::stacked(0.6, 0.8);
    let mut sim = builder
        .surface_contact(
            Surface::edge(upper, Edge::Bottom),
            Surface::edge(lower, Edge::Top),
            0.3,
            SurfaceMethod::NodeToSegment,
        )
        .with_gravity([0.0, -9.81])
        .with_time_step(2e-3)
        .build()
        .unwrap();
    for _ in 0..20 {
        sim.step().unwrap();
    }
    let mut pairs = PairsWriter::new(Vec::new()).unwrap();
    pairs.write(&sim).unwrap();
    let (header, rows) = csv_rows(&pairs.finish().unwrap());
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    assert_eq!(rows.len(), 6);
    let top = sim
        .body(lower)
        .unwrap()
        .mesh()
        .edge_nodes(Edge::Top)
        .unwrap();
    for (j, row) in rows.iter().enumerate() {
        let second = &row[col("body2_node")];
        if sim.contact().is_active(j) {
            let node: usize = second.parse().unwrap();
            assert!(top.contains(&node), "pair {j}: {node} is on the master");
            // The row's master nodes: the segment's two, by 1 - xi and xi.
            let (p, _, nodes) = sim.contact().master_point(j).unwrap();
            let shares = sim.contact().master_shares(j).unwrap();
            assert_eq!(shares.body(), lower.index());
            let shares: Vec<(usize, f64)> = shares.collect();
            assert_eq!(
                shares,
                [(nodes[p.segment], 1.0 - p.xi), (nodes[p.segment + 1], p.xi)]
            );
        } else {
            assert!(second.is_empty(), "pair {j}: {second:?}");
            assert_eq!(row[col("gap")], "inf");
            assert!(sim.contact().master_shares(j).is_none());
        }
    }
    let dir = std::env::temp_dir().join(format!("contact2d-vtk-surface-{}", std::process::id()));
    let mut series = VtkSeries::new(&dir, "blocks")
        .unwrap()
        .with_encoding(VtkEncoding::Ascii);
    let path = series.write(&sim).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let normal = vtu_array(&text, "normal_force");
    let total: f64 = sim.last_step().total_normal_force.iter().sum();
    assert!(total > 0.0);
    assert!((normal.iter().sum::<f64>() - total).abs() <= 1e-12 * total);
    std::fs::remove_dir_all(&dir).unwrap();
}
