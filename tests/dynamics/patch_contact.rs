//! The contact patch test (Taylor and Papadopoulos 1991): two blocks with
//! non-matching meshes across a flat frictionless interface, a uniform
//! pressure on top. The exact solution is a uniform stress `sigma_yy = -p`
//! in both blocks, which bilinear elements represent exactly; a contact
//! discretization passes if it transmits it exactly. Mortar rows do;
//! node-to-segment rows do not (their nodal forces are not the consistent
//! ones of a uniform pressure on the slave mesh).

use contact2d::assembly::element_stress;
use contact2d::output::VtkSeries;
use contact2d::prelude::*;

const PRESSURE: f64 = 1.0e5;
const THICKNESS: f64 = 0.1;

fn material() -> Material {
    Material::plane_strain(
        Isotropic {
            youngs_modulus: 1.0e7,
            poissons_ratio: 0.3,
            density: 1000.0,
        },
        THICKNESS,
    )
    .unwrap()
}

/// Lower block `[0, 1] x [-0.4, 0]`, 5 x 2 elements, on rollers with its
/// bottom-left node pinned; upper block `[0, 1] x [0, 0.3]`, 7 x 2
/// elements (the slave side), its top-left node held in x only (the
/// interface is frictionless: nothing else fixes its horizontal
/// position), the pressure on its top. Solved statically.
pub(crate) fn patch_test(method: SurfaceMethod) -> (Simulation, BodyId, BodyId) {
    let lower_mesh = Mesh::rectangle([0.0, -0.4], [1.0, 0.4], 5, 2).unwrap();
    let upper_mesh = Mesh::rectangle([0.0, 0.0], [1.0, 0.3], 7, 2).unwrap();
    let bottom = lower_mesh.edge_nodes(Edge::Bottom).unwrap();
    let top_left = upper_mesh
        .edge_nodes(Edge::Top)
        .unwrap()
        .into_iter()
        .find(|&n| upper_mesh.nodes()[n][0] == 0.0)
        .unwrap();
    let mut lower_body =
        Body::new(lower_mesh, material()).with_prescribed_displacement(bottom[0], 0, 0.0);
    for &n in &bottom {
        lower_body = lower_body.with_prescribed_displacement(n, 1, 0.0);
    }
    let upper_body = Body::new(upper_mesh, material())
        .with_prescribed_displacement(top_left, 0, 0.0)
        .with_load(Load::pressure(Edge::Top, PRESSURE));
    let mut builder = DynamicContactProblem::builder();
    let lower = builder.add_body(lower_body);
    let upper = builder.add_body(upper_body);
    let mut sim = builder
        .surface_contact(
            Surface::edge(upper, Edge::Bottom),
            Surface::edge(lower, Edge::Top),
            Friction::frictionless(),
            method,
        )
        .with_time_step(1e-3)
        .build()
        .unwrap();
    sim.solve_static().unwrap();
    (sim, lower, upper)
}

/// The tributary length of every slave node (half of each of its segments).
fn tributary(sim: &Simulation, upper: BodyId) -> Vec<f64> {
    let mesh = sim.body(upper).unwrap().mesh();
    let chain: Vec<[f64; 2]> = {
        let mut nodes = mesh.edge_nodes(Edge::Bottom).unwrap();
        nodes.sort_by(|&a, &b| mesh.nodes()[a][0].total_cmp(&mesh.nodes()[b][0]));
        nodes.iter().map(|&n| mesh.nodes()[n]).collect()
    };
    (0..chain.len())
        .map(|j| {
            let half = |a: usize, b: usize| 0.5 * (chain[b][0] - chain[a][0]).abs();
            (if j > 0 { half(j - 1, j) } else { 0.0 })
                + (if j + 1 < chain.len() {
                    half(j, j + 1)
                } else {
                    0.0
                })
        })
        .collect()
}

/// The largest deviation of the interface stress from the pressure,
/// relative: `Pn_j / (w_j t)` per slave node, and the stresses. `w_j` is
/// the slave node's tributary length in the reference configuration (the
/// mortar weight there): the pressure is applied per unit reference
/// length, and the mortar weights of the solved state are longer by the
/// lateral strain.
pub(crate) fn interface_error(sim: &Simulation, upper: BodyId) -> (f64, Vec<f64>) {
    let contact = sim.contact();
    let forces = &sim.last_step().contact.normal_force;
    let tributary = tributary(sim, upper);
    let mut stress = Vec::new();
    // The slave chain runs counterclockwise along the bottom: x increasing.
    for j in 0..contact.len() {
        stress.push(forces[j] / (tributary[j] * THICKNESS));
    }
    let worst = stress
        .iter()
        .map(|s| (s - PRESSURE).abs() / PRESSURE)
        .fold(0.0_f64, f64::max);
    (worst, stress)
}

/// The largest deviation of any element's stress from `(0, -p, 0)`,
/// relative to `p`, over both blocks.
pub(crate) fn field_error(sim: &Simulation) -> f64 {
    let mut worst: f64 = 0.0;
    for b in 0..2 {
        let body = sim.body(b).unwrap();
        let u = sim.body_displacement(b).unwrap();
        let mesh = body.mesh();
        for e in mesh.elements() {
            let coords: [[f64; 2]; 4] = std::array::from_fn(|a| mesh.nodes()[e[a]]);
            let mut ue = [0.0; 8];
            for (a, &n) in e.nodes().iter().enumerate() {
                ue[2 * a] = u[2 * n];
                ue[2 * a + 1] = u[2 * n + 1];
            }
            let s = element_stress(&coords, body.material(), &ue).unwrap();
            let d = [s[0], s[1] + PRESSURE, s[2]];
            worst = worst.max(d.iter().fold(0.0_f64, |m, x| m.max(x.abs())) / PRESSURE);
        }
    }
    worst
}

#[test]
fn mortar_passes_the_contact_patch_test() {
    let (sim, _, upper) = patch_test(SurfaceMethod::Mortar);
    assert_eq!(sim.contact().len(), 8, "one pair per slave node");
    assert!((0..8).all(|j| sim.contact().is_active(j)));
    let (interface, stress) = interface_error(&sim, upper);
    let field = field_error(&sim);
    eprintln!(
        "patch test, Mortar: interface stress off by {interface:.2e}, element stresses by \
         {field:.2e} (relative to p); stresses {stress:?}"
    );
    assert!(interface < 1e-8, "interface stress off by {interface:e}");
    assert!(field < 1e-8, "stress field off by {field:e}");
    // The weights are the slave nodes' tributary lengths (full overlap)
    // on the deformed interface: they sum to its current length. (The
    // simulation's contact set keeps the rows the solve used, those of the
    // reference configuration, whose weights sum to 1: the solved state's
    // are those of a set updated on it.)
    let reference: f64 = (0..8)
        .map(|j| sim.contact().mortar_weight(j).unwrap())
        .sum();
    assert!((reference - 1.0).abs() < 1e-12, "{reference}");
    let mut solved = sim.contact().clone();
    solved.update(sim.displacement());
    let w: f64 = (0..8).map(|j| solved.mortar_weight(j).unwrap()).sum();
    let (slave, _) = solved.surface_positions(0);
    let length = slave[slave.len() - 1][0] - slave[0][0];
    assert!(length > 1.001, "the interface did stretch: {length}");
    assert!((w - length).abs() < 1e-12 * length, "{w} vs {length}");
}

#[test]
fn node_to_segment_fails_the_contact_patch_test_by_a_measured_amount() {
    let (sim, _, upper) = patch_test(SurfaceMethod::NodeToSegment);
    let (interface, stress) = interface_error(&sim, upper);
    let field = field_error(&sim);
    eprintln!(
        "patch test, NodeToSegment: interface stress off by {interface:.2e}, element stresses \
         by {field:.2e} (relative to p); stresses {stress:?}"
    );
    // Known not to pass: the error is well above round-off (and the
    // mortar test above is not passing by a coincidence of the set-up).
    assert!(interface > 1e-3, "{interface:e}");
    assert!(field > 1e-3, "{field:e}");
    assert_eq!(sim.contact().mortar_weight(0), None);
}

/// The `name` DataArray of a `.vtu` file, as numbers.
fn vtu_array(text: &str, name: &str) -> Vec<f64> {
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

/// The nodal contact forces of the mortar patch test: a mortar pair's
/// force is spread over every master node of its row by the row's
/// coefficients (`Dn^T Pn`, [`ContactSet::master_shares`]), so the master
/// side carries the load to round-off, each node `p t` times its
/// tributary length (the consistent nodal forces of the uniform pressure,
/// eq. M8 of `docs/theory.md`), as the slave side does in the VTK file
/// (which writes the forces on the slave side only, and the pressure `p`
/// there); not all of it on one master node per pair.
#[test]
fn mortar_forces_are_the_consistent_nodal_forces_on_both_sides() {
    let (sim, lower, upper) = patch_test(SurfaceMethod::Mortar);
    let contact = sim.contact();
    let load = PRESSURE * 1.0 * THICKNESS;
    // Every row's shares sum to 1 and reach more than one master node.
    for j in 0..contact.len() {
        let shares: Vec<(usize, f64)> = contact.master_shares(j).unwrap().collect();
        let sum: f64 = shares.iter().map(|s| s.1).sum();
        assert!((sum - 1.0).abs() < 1e-13, "pair {j}: {shares:?}");
        assert!(shares.len() >= 2, "pair {j}: {shares:?}");
        assert_eq!(contact.master_shares(j).unwrap().body(), lower.index());
    }
    let dir = std::env::temp_dir().join(format!("contact2d-vtk-mortar-{}", std::process::id()));
    let mut series = VtkSeries::new(&dir, "patch")
        .unwrap()
        .with_encoding(contact2d::output::VtkEncoding::Ascii);
    let path = series.write(&sim).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let written = vtu_array(&text, "normal_force");
    let pressure = vtu_array(&text, "contact_pressure");
    let lower_mesh = sim.body(lower).unwrap().mesh();
    let upper_mesh = sim.body(upper).unwrap().mesh();
    let offset = |b: BodyId| {
        if b == lower {
            0
        } else {
            lower_mesh.node_count()
        }
    };
    // The master side's nodal forces from the rows' shares; the VTK
    // fields are zero there.
    let mut master = vec![0.0; lower_mesh.node_count()];
    for j in 0..contact.len() {
        for (node, share) in contact.master_shares(j).unwrap() {
            master[node] += share * sim.last_step().total_normal_force[j];
        }
    }
    let mut normal = written.clone();
    for (n, &force) in master.iter().enumerate() {
        assert_eq!(written[n], 0.0, "master node {n}");
        assert_eq!(pressure[n], 0.0, "master node {n}");
        normal[n] = force;
    }
    for j in 0..contact.len() {
        let node = contact.pairs()[j].node.node;
        let p = pressure[offset(upper) + node];
        assert!((p - PRESSURE).abs() < 1e-10 * PRESSURE, "pair {j}: {p}");
    }
    for (body, mesh) in [(lower, lower_mesh), (upper, upper_mesh)] {
        let edge = if body == lower {
            Edge::Top
        } else {
            Edge::Bottom
        };
        let mut nodes = mesh.edge_nodes(edge).unwrap();
        nodes.sort_by(|&a, &b| mesh.nodes()[a][0].total_cmp(&mesh.nodes()[b][0]));
        let xs: Vec<f64> = nodes.iter().map(|&n| mesh.nodes()[n][0]).collect();
        let mut total = 0.0;
        let mut worst: f64 = 0.0;
        for (k, &n) in nodes.iter().enumerate() {
            let left = if k > 0 {
                0.5 * (xs[k] - xs[k - 1])
            } else {
                0.0
            };
            let right = if k + 1 < xs.len() {
                0.5 * (xs[k + 1] - xs[k])
            } else {
                0.0
            };
            let expected = PRESSURE * THICKNESS * (left + right);
            let force = normal[offset(body) + n];
            total += force;
            worst = worst.max((force - expected).abs() / expected);
        }
        let error = (total - load).abs() / load;
        eprintln!(
            "patch test VTK, body {}: nodal normal forces sum to the load to {error:.2e}, each \
             within {worst:.2e} of p t (tributary length)",
            body.index()
        );
        assert!(error < 1e-12, "body {}: {total} vs {load}", body.index());
        assert!(worst < 1e-10, "body {}: {worst:e}", body.index());
    }
}
