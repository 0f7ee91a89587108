//! The results users look for: the step's total contact forces, the
//! contact pressure and shear per slave node, the resultant of each
//! contact request, the reactions at fixed nodes, and the VTK fields
//! that carry them, read back by a real VTK reader.

#[allow(dead_code)]
#[path = "../../examples/common/hertz.rs"]
mod hertz;

use contact2d::output::{HistoryWriter, VtkEncoding, VtkSeries};
use contact2d::prelude::*;

use crate::two_blocks;

/// The sliding block of the surface tests under the paper's scheme (its
/// impulses at almost every sliding step): over 0.6 s the mean of the
/// vertical resultant of the step's total contact forces (forces plus
/// impulses over the step) is the block's weight, while the LCP forces
/// alone are off by the impulses.
#[test]
fn a_sliding_blocks_total_contact_force_balances_its_weight() {
    let (builder, upper) = two_blocks::sliding_block(3.0, 0.2, SurfaceMethod::NodeToSegment);
    let mut sim = builder
        .with_integrator(KimKwak::trapezoidal())
        .build()
        .unwrap();
    let weight = sim.body_mass(upper).unwrap() * two_blocks::G;
    let (mut total, mut forces_only, mut steps) = (0.0, 0.0, 0usize);
    let p0 = sim.body_momentum(upper).unwrap()[1];
    sim.run_until(0.6, |s| {
        let step = s.last_step();
        let contact = s.contact();
        let resultant = s.contact_resultant(0).unwrap();
        assert_eq!(resultant.kind, "surface_contact");
        assert_eq!(resultant.body, upper);
        let mut vertical = 0.0;
        for j in 0..contact.len() {
            let (n, t) = (contact.normals()[j], contact.tangent(j));
            forces_only +=
                step.contact.normal_force[j] * n[1] + step.contact.tangential_force[j] * t[1];
            vertical += step.total_normal_force[j] * n[1] + step.total_tangential_force[j] * t[1];
        }
        assert!((resultant.force[1] - vertical).abs() <= 1e-12 * weight);
        total += vertical;
        steps += 1;
    })
    .unwrap();
    // The block's vertical momentum at the end (it bounces a little)
    // accounts for what the contact force did not balance of the weight.
    let p1 = sim.body_momentum(upper).unwrap()[1];
    let duration = steps as f64 * sim.time_step();
    let mean = total / steps as f64;
    let mean_forces = forces_only / steps as f64;
    let expected = weight + (p1 - p0) / duration;
    let error = (mean - expected).abs() / weight;
    let error_forces = (mean_forces - expected).abs() / weight;
    eprintln!(
        "sliding block (paper's impulses): mean total contact force {:.4} % off the weight, the \
         LCP forces alone {:.3} %",
        100.0 * error,
        100.0 * error_forces
    );
    assert!(error < 3e-4, "{error:e}");
    assert!(error_forces > 10.0 * error, "{error_forces:e}");
}

/// Hertz (the models of `tests/dynamics/hertz.rs`): the contact pressure
/// read directly at the slave node on the axis is Hertz's `p0`, within the
/// 3 % that test allows the fitted `p0` at `n = 10`, for the rigid flat
/// (a rigid obstacle: the tributary length along the cylinder's bottom)
/// and the elastic block with mortar. Node-to-segment on the non-matching
/// block transmits the pressure with the nodal oscillation of its rows
/// (the fit over the contact in `tests/dynamics/hertz.rs` smooths it to
/// 0.84 %): its centre node's pressure is its force over its tributary
/// length, half its chain segment, as defined, whatever the oscillation.
#[test]
fn hertz_pressure_at_the_centre_is_p0() {
    for foundation in [
        hertz::Foundation::RigidFlat,
        hertz::Foundation::ElasticBlock {
            method: SurfaceMethod::NodeToSegment,
            ratio: 1.3,
        },
        hertz::Foundation::ElasticBlock {
            method: SurfaceMethod::Mortar,
            ratio: 1.3,
        },
    ] {
        let (builder, _) = hertz::builder(10, foundation);
        let mut sim = builder.build().unwrap();
        let weights_before: Vec<Option<f64>> = (0..sim.contact().len())
            .map(|j| sim.contact().mortar_weight(j))
            .collect();
        let solution = sim.solve_static().unwrap();
        let contact = sim.contact();
        // The weights are those the solve's rows had: unchanged.
        for (j, w) in weights_before.iter().enumerate() {
            assert_eq!(*w, contact.mortar_weight(j), "pair {j}");
        }
        let centre = (0..contact.len())
            .find(|&j| contact.first_node_dofs(j).reference[0] == 0.0)
            .unwrap();
        let p = solution.contact_pressure[centre];
        assert_eq!(
            p.to_bits(),
            sim.last_step().contact_pressure[centre].to_bits()
        );
        let error = (p - foundation.p0()).abs() / foundation.p0();
        eprintln!(
            "hertz n=10 {foundation:?}: pressure at the centre {:.4e} Pa, {:.3} % off p0",
            p,
            100.0 * error
        );
        let node_to_segment = matches!(
            foundation,
            hertz::Foundation::ElasticBlock {
                method: SurfaceMethod::NodeToSegment,
                ..
            }
        );
        if node_to_segment {
            // The neighbour along the chain, in the reference configuration
            // (the rows' is the reference's to the displacements, 1e-5 h).
            let x = |j: usize| contact.first_node_dofs(j).reference;
            let next = (0..contact.len())
                .filter(|&j| j != centre)
                .min_by(|&a, &b| x(a)[0].total_cmp(&x(b)[0]))
                .unwrap();
            let half = 0.5 * (x(next)[0] - x(centre)[0]).hypot(x(next)[1] - x(centre)[1]);
            let expected = solution.contact.normal_force[centre] / half;
            assert!((p - expected).abs() < 1e-4 * expected, "{p} vs {expected}");
            // Measured 8.7 %.
            assert!(error < 0.1, "{foundation:?}: {error:e}");
        } else {
            // Measured 0.031 % (rigid flat) and 0.14 % (mortar).
            assert!(error < 0.03, "{foundation:?}: {error:e}");
        }
        // Every pressure is finite and compressive or zero; the shear of a
        // frictionless contact is zero.
        assert!(solution
            .contact_pressure
            .iter()
            .all(|p| p.is_finite() && *p >= 0.0));
        assert!(solution.contact_shear.iter().all(|&s| s == 0.0));
    }
}

/// A block resting on a floor (static): the resultant of its obstacle
/// request is its weight, its moment about the slave nodes' centroid
/// zero (the pressure is symmetric), and the pressure times the area sums
/// to the weight.
#[test]
fn a_resting_blocks_resultant_is_its_weight() {
    let mesh = Mesh::rectangle([0.0, 0.0], [0.1, 0.05], 4, 2).unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    let steel = Isotropic {
        youngs_modulus: 2e11,
        poissons_ratio: 0.3,
        density: 7800.0,
    };
    let mut builder = DynamicContactProblem::builder();
    let block = builder.add_body(Body::new(
        mesh,
        Material::plane_stress(steel, 0.01).unwrap(),
    ));
    let mut sim = builder
        .rigid_obstacle(Obstacle::floor(0.0).unwrap(), block, bottom, 0.5)
        .with_gravity([0.0, -9.81])
        .with_time_step(1e-5)
        .build()
        .unwrap();
    let solution = sim.solve_static().unwrap();
    let weight = 7800.0 * 0.1 * 0.05 * 0.01 * 9.81;
    let resultants = sim.contact_resultants();
    assert_eq!(resultants.len(), 1);
    let r = resultants[0];
    assert_eq!((r.request, r.kind, r.body), (0, "rigid_obstacle", block));
    assert!((r.force[1] - weight).abs() < 1e-12 * weight, "{r:?}");
    assert!(r.force[0].abs() < 1e-12 * weight, "{r:?}");
    assert!(r.moment.abs() < 1e-12 * weight * 0.1, "{r:?}");
    assert!(
        (r.point[0] - 0.05).abs() < 1e-12 && r.point[1].abs() < 1e-9,
        "{r:?}"
    );
    // Tributary lengths 0.0125 at the ends, 0.025 inside; thickness 0.01.
    let contact = sim.contact();
    let area: f64 = (0..contact.len()).map(|j| contact.contact_area(j)).sum();
    assert!((area - 0.1 * 0.01).abs() < 1e-15, "{area}");
    let force: f64 = (0..contact.len())
        .map(|j| solution.contact_pressure[j] * contact.contact_area(j))
        .sum();
    assert!((force - weight).abs() < 1e-12 * weight);
    // The history file has the request's columns.
    let mut history = HistoryWriter::new_for(Vec::new(), &sim).unwrap();
    history.write(&sim).unwrap();
    let (header, rows) = crate::csv_rows(&history.finish().unwrap());
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let fy: f64 = rows[0][col("request0_fy")].parse().unwrap();
    assert_eq!(fy.to_bits(), r.force[1].to_bits());
    let _: f64 = rows[0][col("request0_moment")].parse().unwrap();
}

/// A cantilever clamped at its left end under gravity, at rest in its
/// static state: the reactions at the clamped nodes sum to its weight,
/// upward, and balance its moment.
#[test]
fn a_clamped_cantilevers_reactions_sum_to_its_weight() {
    let mesh = Mesh::rectangle([0.0, 0.0], [1.0, 0.1], 20, 2).unwrap();
    let left = mesh.edge_nodes(Edge::Left).unwrap();
    let steel = Isotropic {
        youngs_modulus: 2e11,
        poissons_ratio: 0.3,
        density: 7800.0,
    };
    let beam = Body::new(mesh, Material::plane_stress(steel, 0.02).unwrap())
        .with_fixed_nodes(left.clone());
    let mut sim = DynamicContactProblem::builder()
        .body(beam)
        .with_gravity([0.0, -9.81])
        .with_time_step(1e-4)
        .start_from_equilibrium()
        .build()
        .unwrap();
    let weight = 7800.0 * 1.0 * 0.1 * 0.02 * 9.81;
    let reactions = sim.reactions(0).unwrap();
    let mut nodes = left.clone();
    nodes.sort_unstable();
    assert_eq!(reactions.nodes, nodes);
    let [rx, ry] = reactions.resultant;
    eprintln!("cantilever: reactions {rx:.3e}, {ry:.6e} N; weight {weight:.6e} N");
    assert!((ry - weight).abs() < 1e-9 * weight, "{ry} vs {weight}");
    assert!(rx.abs() < 1e-9 * weight, "{rx}");
    // The clamp carries the moment: the horizontal reactions pull at the
    // top and push at the bottom, about the weight times half the length.
    let moment: f64 = reactions
        .nodes
        .iter()
        .zip(&reactions.forces)
        .map(|(&n, f)| -(sim.body(0).unwrap().mesh().nodes()[n][1] - 0.05) * f[0])
        .sum();
    assert!((moment - 0.5 * weight).abs() < 1e-6 * weight, "{moment}");
    // A step from rest keeps them (the state does not move).
    sim.step().unwrap();
    let after = sim.reactions(0).unwrap();
    assert!(
        (after.resultant[1] - weight).abs() < 1e-6 * weight,
        "{after:?}"
    );
    assert!(sim.reactions(1).is_none());
}

/// A block resting on a block with a fixed base (static, surface contact):
/// the base's reactions carry both weights; the upper block has none.
#[test]
fn a_static_block_on_a_fixed_base_is_carried_by_its_reactions() {
    let (builder, lower, upper) = two_blocks::stacked(0.3, 0.4);
    let mut sim = builder
        .surface_contact(
            Surface::edge(upper, Edge::Bottom),
            Surface::edge(lower, Edge::Top),
            0.3,
            SurfaceMethod::NodeToSegment,
        )
        .with_gravity([0.0, -two_blocks::G])
        .with_time_step(1e-3)
        .build()
        .unwrap();
    sim.solve_static().unwrap();
    let weights = (sim.body_mass(lower).unwrap() + sim.body_mass(upper).unwrap()) * two_blocks::G;
    let base = sim.reactions(lower).unwrap();
    assert!(
        (base.resultant[1] - weights).abs() < 1e-9 * weights,
        "{base:?}"
    );
    assert!(base.resultant[0].abs() < 1e-9 * weights, "{base:?}");
    let top = sim.reactions(upper).unwrap();
    assert!(top.nodes.is_empty() && top.resultant == [0.0, 0.0]);
    let r = sim.contact_resultant(0).unwrap();
    let upper_weight = sim.body_mass(upper).unwrap() * two_blocks::G;
    assert!(
        (r.force[1] - upper_weight).abs() < 1e-9 * upper_weight,
        "{r:?}"
    );
}

/// The new point fields in binary (the default) and ASCII files, read
/// back by a real VTK reader (`check_vtk.py`: meshio or VTK), with the
/// values of the simulation: the pressure and shear on the slave nodes,
/// the reactions at the fixed nodes, the forces once per pair.
#[test]
fn vtk_fields_read_back_by_a_real_reader_in_every_encoding() {
    let (builder, lower, upper) = two_blocks::stacked(0.3, 0.4);
    let mut sim = builder
        .surface_contact(
            Surface::edge(upper, Edge::Bottom),
            Surface::edge(lower, Edge::Top),
            0.3,
            SurfaceMethod::Mortar,
        )
        .with_gravity([0.0, -two_blocks::G])
        .with_time_step(1e-3)
        .start_from_equilibrium()
        .build()
        .unwrap();
    sim.step().unwrap();
    let lower_nodes = sim.body(lower).unwrap().mesh().node_count();
    let points = lower_nodes + sim.body(upper).unwrap().mesh().node_count();
    // The expected point fields, node by node over both bodies.
    let mut pressure = vec![0.0; points];
    let mut shear = vec![0.0; points];
    let mut normal = vec![0.0; points];
    let step = sim.last_step();
    for (j, pair) in sim.contact().pairs().iter().enumerate() {
        assert_eq!(pair.node.body, upper.index());
        let k = lower_nodes + pair.node.node;
        pressure[k] += step.contact_pressure[j];
        shear[k] += step.contact_shear[j];
        normal[k] += step.total_normal_force[j];
    }
    assert!(pressure.iter().any(|&p| p > 0.0));
    let mut reaction = vec![0.0; 3 * points];
    let base = sim.reactions(lower).unwrap();
    for (&n, f) in base.nodes.iter().zip(&base.forces) {
        reaction[3 * n] = f[0];
        reaction[3 * n + 1] = f[1];
    }
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:e}"))
            .collect::<Vec<_>>()
            .join(",")
    };
    let expected = format!(
        "{{\"contact_pressure\": [{}], \"contact_shear\": [{}], \"normal_force\": [{}], \
         \"reaction_force\": [{}]}}",
        list(&pressure),
        list(&shear),
        list(&normal),
        list(&reaction)
    );
    let mut sizes = Vec::new();
    for (encoding, name) in [
        (VtkEncoding::Compressed, "compressed"),
        (VtkEncoding::Binary, "binary"),
        (VtkEncoding::Ascii, "ascii"),
    ] {
        let dir = std::env::temp_dir().join(format!(
            "contact2d-vtk-fields-{name}-{}",
            std::process::id()
        ));
        let mut series = VtkSeries::new(&dir, "blocks").unwrap();
        if encoding != VtkEncoding::Compressed {
            series = series.with_encoding(encoding);
        }
        assert_eq!(series.encoding(), encoding);
        let file = series.write(&sim).unwrap();
        sizes.push(std::fs::metadata(&file).unwrap().len());
        let bytes = std::fs::read(&file).unwrap();
        let text = String::from_utf8_lossy(&bytes);
        assert_eq!(
            text.contains("<AppendedData encoding=\"raw\">"),
            encoding != VtkEncoding::Ascii
        );
        assert_eq!(
            text.contains("compressor=\"vtkZLibDataCompressor\""),
            encoding == VtkEncoding::Compressed
        );
        let pvd = series.finish().unwrap();
        let expected_path = dir.join("expected.json");
        std::fs::write(&expected_path, &expected).unwrap();
        let script =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/output/check_vtk.py");
        let cells = sim
            .bodies()
            .iter()
            .map(|b| b.mesh().element_count())
            .sum::<usize>();
        let output = match std::process::Command::new(crate::python())
            .arg(&script)
            .arg(&pvd)
            .arg(points.to_string())
            .arg(cells.to_string())
            .arg(&expected_path)
            .output()
        {
            Ok(output) => output,
            Err(e) => {
                eprintln!("skipped: cannot run python ({e})");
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
            "{name}: {stdout}\n{stderr}"
        );
        assert!(stdout.contains("checked the fields"), "{name}: {stdout}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
    eprintln!(
        "one frame of {points} points: {} bytes compressed, {} bytes binary, {} bytes ASCII",
        sizes[0], sizes[1], sizes[2]
    );
    assert!(sizes[0] < sizes[1] && sizes[1] < sizes[2], "{sizes:?}");
}

/// The size of one frame of a realistic model (the oblique plate refined
/// 4 times, 2,145 points, after its first contact) in the three encodings:
/// uncompressed binary is barely smaller than ASCII (the many zeros of the
/// contact fields and z components are one character of text), and the
/// default, compressed, is about a third of the ASCII size (measured 0.33:
/// the non-zero `f64` values themselves compress little).
#[test]
fn a_compressed_frame_is_a_third_of_an_ascii_one() {
    let mut sim = contact2d::paper::oblique_plate_refined(0.4, 4)
        .unwrap()
        .build()
        .unwrap();
    sim.run_until(0.1, |_| {}).unwrap();
    assert!(sim.last_step().total_normal_force.iter().any(|&p| p > 0.0));
    let mut sizes = Vec::new();
    for encoding in [
        VtkEncoding::Compressed,
        VtkEncoding::Binary,
        VtkEncoding::Ascii,
    ] {
        let dir = std::env::temp_dir().join(format!(
            "contact2d-vtk-size-{encoding:?}-{}",
            std::process::id()
        ));
        let mut series = VtkSeries::new(&dir, "plate")
            .unwrap()
            .with_encoding(encoding);
        let file = series.write(&sim).unwrap();
        sizes.push(std::fs::metadata(&file).unwrap().len());
        std::fs::remove_dir_all(&dir).unwrap();
    }
    let points = sim.bodies()[0].mesh().node_count();
    eprintln!(
        "one frame of {points} points: {} bytes compressed, {} bytes binary, {} bytes ASCII \
         (compressed / ASCII {:.3})",
        sizes[0],
        sizes[1],
        sizes[2],
        sizes[0] as f64 / sizes[2] as f64
    );
    assert_eq!(points, 2145);
    assert!(sizes[1] < sizes[2], "{sizes:?}");
    assert!(5 * sizes[0] < 2 * sizes[2], "{sizes:?}");
}
