//! A VTK series for ParaView: one XML unstructured-grid file (`.vtu`) per
//! saved step and a collection file (`.pvd`) listing them with their times.
//!
//! The format is written directly (ASCII, full precision): it is a few
//! lines of XML, and the Rust VTK crates available either pull in C code
//! or are no longer maintained.
//!
//! Each `.vtu` holds all bodies of the simulation as one grid of
//! quadrilaterals (`VTK_QUAD`), at their *reference* coordinates, with
//!
//! - point data `displacement` and `velocity` (3 components, z = 0): apply
//!   ParaView's *Warp By Vector* filter with `displacement` to see the
//!   deformed shape;
//! - point data `contact_status` (-1: not a contact node, 0 open, 1 stick,
//!   2 slip), `normal_force`, `tangential_force` (the step's `Pn`, `Pt`,
//!   summed over the pairs a node belongs to; zero elsewhere). A surface
//!   pair's force is written on its slave node and on every master node
//!   its row acts on, times that node's share
//!   ([`ContactSet::master_shares`](crate::contact::ContactSet::master_shares):
//!   `1 - xi`, `xi` on a node-to-segment pair's segment, the coefficients
//!   `b_jl` of a mortar row), so each side's field sums to the pairs'
//!   total and the master side's is the force the master nodes carry
//!   (for mortar under a uniform pressure, `p` times each master node's
//!   tributary length);
//! - cell data `sigma_xx`, `sigma_yy`, `sigma_xy`, `von_mises` (at the
//!   element centre) and `body`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::{push_number, OutputError};
use crate::assembly::{element_stress_at_centroid, von_mises};
use crate::contact::{Counterpart, PairStatus};
use crate::element::MAX_NODES;
use crate::problem::Simulation;

/// Writes `<name>_0000.vtu`, `<name>_0001.vtu`, ... and `<name>.pvd` in a
/// directory.
#[derive(Debug)]
pub struct VtkSeries {
    directory: PathBuf,
    name: String,
    entries: Vec<(f64, String)>,
    buffer: String,
}

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.display().to_string(),
        source,
    }
}

impl VtkSeries {
    /// A series named `name` in `directory` (created if needed).
    pub fn new(directory: impl AsRef<Path>, name: &str) -> Result<VtkSeries, OutputError> {
        if name.is_empty() || name.contains(['/', '\\', '"', '<', '>', '&']) {
            return Err(OutputError::InvalidName(name.to_string()));
        }
        let directory = directory.as_ref().to_path_buf();
        std::fs::create_dir_all(&directory).map_err(io_error(&directory))?;
        Ok(VtkSeries {
            directory,
            name: name.to_string(),
            entries: Vec::new(),
            buffer: String::new(),
        })
    }

    /// Files written so far: (time, file name relative to the directory).
    pub fn entries(&self) -> &[(f64, String)] {
        &self.entries
    }

    /// Write the simulation's current state as the next file of the series.
    pub fn write(&mut self, simulation: &Simulation) -> Result<PathBuf, OutputError> {
        self.write_at(simulation, simulation.time())
    }

    /// Write the simulation's current state as the next file of the
    /// series, listed (and stamped) with `time` (a quasi-static
    /// increment's pseudo-time).
    pub fn write_at(&mut self, simulation: &Simulation, time: f64) -> Result<PathBuf, OutputError> {
        let file = format!("{}_{:04}.vtu", self.name, self.entries.len());
        let path = self.directory.join(&file);
        self.buffer.clear();
        write_vtu(&mut self.buffer, simulation, time);
        std::fs::write(&path, self.buffer.as_bytes()).map_err(io_error(&path))?;
        self.entries.push((time, file));
        Ok(path)
    }

    /// Write `<name>.pvd` listing every file with its time; returns its path.
    pub fn finish(self) -> Result<PathBuf, OutputError> {
        let mut pvd = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
        );
        for (t, file) in &self.entries {
            pvd.push_str("    <DataSet timestep=\"");
            push_number(&mut pvd, *t);
            let _ = writeln!(pvd, "\" group=\"\" part=\"0\" file=\"{file}\"/>");
        }
        pvd.push_str("  </Collection>\n</VTKFile>\n");
        let path = self.directory.join(format!("{}.pvd", self.name));
        std::fs::write(&path, pvd).map_err(io_error(&path))?;
        Ok(path)
    }
}

fn data_array(
    out: &mut String,
    kind: &str,
    name: &str,
    components: usize,
    values: impl Iterator<Item = String>,
) {
    let _ = write!(
        out,
        "        <DataArray type=\"{kind}\" Name=\"{name}\" NumberOfComponents=\"{components}\" format=\"ascii\">\n          "
    );
    for (k, v) in values.enumerate() {
        if k > 0 {
            out.push(' ');
        }
        out.push_str(&v);
    }
    out.push_str("\n        </DataArray>\n");
}

fn number(x: f64) -> String {
    let mut s = String::new();
    push_number(&mut s, x);
    s
}

fn write_vtu(out: &mut String, simulation: &Simulation, time: f64) {
    let bodies = simulation.bodies();
    let node_offsets: Vec<usize> = bodies
        .iter()
        .scan(0, |offset, b| {
            let start = *offset;
            *offset += b.mesh().node_count();
            Some(start)
        })
        .collect();
    let points: usize = bodies.iter().map(|b| b.mesh().node_count()).sum();
    let cells: usize = bodies.iter().map(|b| b.mesh().element_count()).sum();

    // Contact data per node (global node numbering across bodies).
    let mut status = vec![-1i32; points];
    let mut normal = vec![0.0; points];
    let mut tangential = vec![0.0; points];
    let step = simulation.last_step();
    for (j, pair) in simulation.contact().pairs().iter().enumerate() {
        let code = match step.contact.status[j] {
            PairStatus::Open => 0,
            PairStatus::Stick => 1,
            PairStatus::Slip => 2,
        };
        // (A master node shared by several slave nodes shows the most
        // closed status of their pairs.)
        let mut mark = |body: usize, node: usize, weight: f64, shared: bool| {
            let k = node_offsets[body] + node;
            status[k] = if shared { status[k].max(code) } else { code };
            normal[k] += weight * step.contact.normal_force[j];
            tangential[k] += weight * step.contact.tangential_force[j];
        };
        mark(pair.node.body, pair.node.node, 1.0, false);
        match pair.counterpart {
            Counterpart::Node { node, .. } => mark(node.body, node.node, 1.0, false),
            // The master nodes share the force by the row's coefficients
            // (node-to-segment: the segment's two nodes by `1 - xi`, `xi`;
            // mortar: every node under the slave node's support by
            // `b_jl`): the force the pair puts on each of them, so that
            // the master side's field is the master part of `Dn^T Pn`.
            Counterpart::Surface { .. } => {
                if let Some(shares) = simulation.contact().master_shares(j) {
                    let body = shares.body();
                    for (node, share) in shares {
                        mark(body, node, share, true);
                    }
                }
            }
            Counterpart::Obstacle(_) => {}
        }
    }

    let _ = write!(
        out,
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <!-- contact2d, t = {} -->\n  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"{points}\" NumberOfCells=\"{cells}\">\n      <PointData Vectors=\"displacement\">\n",
        number(time)
    );
    // Every body index below `bodies.len()` exists: the fields are `Some`.
    let nodal = |field: fn(&Simulation, usize) -> Option<&[f64]>| {
        (0..bodies.len())
            .flat_map(move |b| {
                field(simulation, b)
                    .unwrap_or_default()
                    .chunks_exact(2)
                    .flat_map(|v| [v[0], v[1], 0.0])
                    .collect::<Vec<_>>()
            })
            .map(number)
    };
    data_array(
        out,
        "Float64",
        "displacement",
        3,
        nodal(|s, b| s.body_displacement(b)),
    );
    data_array(
        out,
        "Float64",
        "velocity",
        3,
        nodal(|s, b| s.body_velocity(b)),
    );
    data_array(
        out,
        "Int32",
        "contact_status",
        1,
        status.iter().map(|s| s.to_string()),
    );
    data_array(
        out,
        "Float64",
        "normal_force",
        1,
        normal.iter().map(|&x| number(x)),
    );
    data_array(
        out,
        "Float64",
        "tangential_force",
        1,
        tangential.iter().map(|&x| number(x)),
    );
    out.push_str("      </PointData>\n      <CellData Scalars=\"von_mises\">\n");

    let mut stresses = Vec::with_capacity(cells);
    for (b, body) in bodies.iter().enumerate() {
        let u = simulation.body_displacement(b).unwrap_or_default();
        for (e, element) in body.mesh().elements().iter().enumerate() {
            let coords = body.mesh().element_coordinates(e).expect("element exists");
            let mut local = [0.0; 2 * MAX_NODES];
            for (a, &n) in element.nodes().iter().enumerate() {
                local[2 * a] = u[2 * n];
                local[2 * a + 1] = u[2 * n + 1];
            }
            // Elements were validated when the problem was built, so this
            // only fails for a non-finite displacement.
            let local = &local[..2 * element.nodes().len()];
            let s = element_stress_at_centroid(element.kind(), &coords, body.material(), local)
                .unwrap_or([f64::NAN; 3]);
            stresses.push((s, von_mises(s, body.material()), b));
        }
    }
    data_array(
        out,
        "Float64",
        "sigma_xx",
        1,
        stresses.iter().map(|s| number(s.0[0])),
    );
    data_array(
        out,
        "Float64",
        "sigma_yy",
        1,
        stresses.iter().map(|s| number(s.0[1])),
    );
    data_array(
        out,
        "Float64",
        "sigma_xy",
        1,
        stresses.iter().map(|s| number(s.0[2])),
    );
    data_array(
        out,
        "Float64",
        "von_mises",
        1,
        stresses.iter().map(|s| number(s.1)),
    );
    data_array(
        out,
        "Int32",
        "body",
        1,
        stresses.iter().map(|s| s.2.to_string()),
    );
    out.push_str("      </CellData>\n      <Points>\n");
    data_array(
        out,
        "Float64",
        "reference_coordinates",
        3,
        bodies
            .iter()
            .flat_map(|b| b.mesh().nodes().iter().flat_map(|p| [p[0], p[1], 0.0]))
            .map(number),
    );
    out.push_str("      </Points>\n      <Cells>\n");
    data_array(
        out,
        "Int64",
        "connectivity",
        1,
        bodies
            .iter()
            .zip(&node_offsets)
            .flat_map(|(b, &offset)| {
                b.mesh()
                    .elements()
                    .iter()
                    .flat_map(move |e| e.nodes().iter().map(move |n| n + offset))
            })
            .map(|n| n.to_string()),
    );
    data_array(
        out,
        "Int64",
        "offsets",
        1,
        bodies
            .iter()
            .flat_map(|b| b.mesh().elements())
            .scan(0, |end, e| {
                *end += e.nodes().len();
                Some(end.to_string())
            }),
    );
    data_array(
        out,
        "UInt8",
        "types",
        1,
        bodies
            .iter()
            .flat_map(|b| b.mesh().elements())
            .map(|e| e.kind().vtk_cell_type().to_string()),
    );
    out.push_str("      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
}
