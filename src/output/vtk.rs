//! A VTK series for ParaView: one XML unstructured-grid file (`.vtu`) per
//! saved step and a collection file (`.pvd`) listing them with their times.
//!
//! The format is written directly: it is a few lines of XML, and the Rust
//! VTK crates available either pull in C code or are no longer
//! maintained. By default ([`VtkEncoding::Compressed`]) the arrays are
//! appended binary data compressed with zlib (`<AppendedData
//! encoding="raw">` with `compressor="vtkZLibDataCompressor"`, blocks of
//! 32 KiB, `UInt64` headers): exact values, and the many zero entries of
//! the contact fields and the z components cost almost nothing: about a
//! third of the ASCII size.
//! [`VtkEncoding::Binary`] writes the same data uncompressed (for readers
//! without zlib), and [`VtkEncoding::Ascii`] as text (full precision, every
//! number reads back to the same `f64`), for reading by eye or by tools
//! that parse only ASCII ([`VtkSeries::with_encoding`],
//! [`VtkOutput::with_encoding`](super::VtkOutput::with_encoding)). One
//! frame of the refined Example 2 (2,145 points) takes 473 KB in ASCII,
//! 443 KB uncompressed and 153 KB compressed (the non-zero `f64`
//! values themselves compress little).
//!
//! Each `.vtu` holds all bodies of the simulation as one grid of
//! their elements (the VTK cell type of each kind), at their *reference*
//! coordinates, with
//!
//! - point data `displacement` and `velocity` (3 components, z = 0): apply
//!   ParaView's *Warp By Vector* filter with `displacement` to see the
//!   deformed shape;
//! - point data `contact_status` (-1: not a contact node, 0 open, 1 stick,
//!   2 slip; on the slave node and on the master nodes its row acts on);
//! - point data on the slave (first) node of each pair only, zero
//!   elsewhere, summed over the pairs a node belongs to:
//!   `normal_force`, `tangential_force` (the step's total forces,
//!   [`StepOutcome::total_normal_force`](crate::integrator::StepOutcome::total_normal_force),
//!   N: the LCP forces plus the impulses over the time step), so that each
//!   field sums to the contact's total force once; `contact_pressure`,
//!   `contact_shear` (Pa,
//!   [`StepOutcome::contact_pressure`](crate::integrator::StepOutcome::contact_pressure));
//! - point data `reaction_force` (3 components, N): the reactions at the
//!   prescribed and fixed nodes
//!   ([`Simulation::reactions`](crate::problem::Simulation::reactions)),
//!   zero at the other nodes;
//! - cell data `sigma_xx`, `sigma_yy`, `sigma_xy`, `von_mises` (at the
//!   element centre) and `body`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::{push_number, OutputError};
use crate::assembly::{element_stress_at_centroid, von_mises};
use crate::contact::{Counterpart, PairStatus};
use crate::element::MAX_NODES;
use crate::problem::Simulation;

/// How the arrays of a `.vtu` file are written.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum VtkEncoding {
    /// Appended binary data compressed with zlib
    /// (`compressor="vtkZLibDataCompressor"`, `header_type="UInt64"`):
    /// exact values, the smallest files, read by ParaView, VTK and meshio.
    /// The default.
    #[default]
    Compressed,
    /// Appended raw binary data, uncompressed (`<AppendedData
    /// encoding="raw">`, `header_type="UInt64"`): exact values, for readers
    /// built without zlib.
    Binary,
    /// Text, every number in its shortest round-trip form.
    Ascii,
}

/// The uncompressed size of the blocks of a compressed array (VTK's own
/// default).
const COMPRESSION_BLOCK: usize = 32 * 1024;

/// zlib's level: 6 is zlib's default, most of the gain at a fraction of
/// the time of level 9.
const COMPRESSION_LEVEL: u8 = 6;

/// Writes `<name>_0000.vtu`, `<name>_0001.vtu`, ... and `<name>.pvd` in a
/// directory.
#[derive(Debug)]
pub struct VtkSeries {
    directory: PathBuf,
    name: String,
    entries: Vec<(f64, String)>,
    encoding: VtkEncoding,
    buffer: Vec<u8>,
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
            encoding: VtkEncoding::default(),
            buffer: Vec::new(),
        })
    }

    /// Write the arrays with `encoding` ([`VtkEncoding::Compressed`] by
    /// default).
    pub fn with_encoding(mut self, encoding: VtkEncoding) -> VtkSeries {
        self.encoding = encoding;
        self
    }

    /// The encoding of the arrays.
    pub fn encoding(&self) -> VtkEncoding {
        self.encoding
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
        write_vtu(&mut self.buffer, simulation, time, self.encoding);
        std::fs::write(&path, &self.buffer).map_err(io_error(&path))?;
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

/// The values of one data array.
enum Values {
    F64(Vec<f64>),
    I32(Vec<i32>),
    I64(Vec<i64>),
    U8(Vec<u8>),
}

impl Values {
    fn type_name(&self) -> &'static str {
        match self {
            Values::F64(_) => "Float64",
            Values::I32(_) => "Int32",
            Values::I64(_) => "Int64",
            Values::U8(_) => "UInt8",
        }
    }

    fn byte_len(&self) -> usize {
        match self {
            Values::F64(v) => 8 * v.len(),
            Values::I32(v) => 4 * v.len(),
            Values::I64(v) => 8 * v.len(),
            Values::U8(v) => v.len(),
        }
    }

    fn push_bytes(&self, out: &mut Vec<u8>) {
        match self {
            Values::F64(v) => v
                .iter()
                .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
            Values::I32(v) => v
                .iter()
                .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
            Values::I64(v) => v
                .iter()
                .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
            Values::U8(v) => out.extend_from_slice(v),
        }
    }

    fn push_text(&self, out: &mut String) {
        fn join<T>(out: &mut String, v: &[T], mut push: impl FnMut(&mut String, &T)) {
            for (k, x) in v.iter().enumerate() {
                if k > 0 {
                    out.push(' ');
                }
                push(out, x);
            }
        }
        match self {
            Values::F64(v) => join(out, v, |o, &x| push_number(o, x)),
            Values::I32(v) => join(out, v, |o, x| {
                let _ = write!(o, "{x}");
            }),
            Values::I64(v) => join(out, v, |o, x| {
                let _ = write!(o, "{x}");
            }),
            Values::U8(v) => join(out, v, |o, x| {
                let _ = write!(o, "{x}");
            }),
        }
    }
}

/// One data array: its name, components and values.
struct Array {
    name: &'static str,
    components: usize,
    values: Values,
}

/// The arrays of one file, by section, written in `encoding`.
struct Grid {
    points: usize,
    cells: usize,
    point_data: Vec<Array>,
    cell_data: Vec<Array>,
    coordinates: Array,
    cell_arrays: Vec<Array>,
}

impl Grid {
    /// The whole `.vtu` into `out`: the XML, and for the binary encodings
    /// the appended data (each array preceded by its `UInt64` header: the
    /// byte count, or for [`VtkEncoding::Compressed`] the block count, the
    /// block size, the size of a partial last block and each block's
    /// compressed size).
    fn write(&self, out: &mut Vec<u8>, encoding: VtkEncoding, time: f64) {
        let all: Vec<&Array> = self
            .point_data
            .iter()
            .chain(&self.cell_data)
            .chain(std::iter::once(&self.coordinates))
            .chain(&self.cell_arrays)
            .collect();
        let appended: Vec<Vec<u8>> = match encoding {
            VtkEncoding::Ascii => Vec::new(),
            VtkEncoding::Binary => all
                .iter()
                .map(|a| {
                    let mut bytes = Vec::with_capacity(8 + a.values.byte_len());
                    bytes.extend_from_slice(&(a.values.byte_len() as u64).to_le_bytes());
                    a.values.push_bytes(&mut bytes);
                    bytes
                })
                .collect(),
            VtkEncoding::Compressed => all.iter().map(|a| compressed(&a.values)).collect(),
        };
        let compressor = if encoding == VtkEncoding::Compressed {
            " compressor=\"vtkZLibDataCompressor\""
        } else {
            ""
        };
        let mut xml = String::new();
        let _ = write!(
            xml,
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\"{}>\n  <!-- contact2d, t = {} -->\n  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n      <PointData Vectors=\"displacement\">\n",
            compressor,
            number(time),
            self.points,
            self.cells
        );
        let mut offset = 0usize;
        let mut index = 0usize;
        let mut section = |xml: &mut String, arrays: &[Array]| {
            for a in arrays {
                let _ = write!(
                    xml,
                    "        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\"",
                    a.values.type_name(),
                    a.name,
                    a.components
                );
                if encoding == VtkEncoding::Ascii {
                    xml.push_str(" format=\"ascii\">\n          ");
                    a.values.push_text(xml);
                    xml.push_str("\n        </DataArray>\n");
                } else {
                    let _ = writeln!(xml, " format=\"appended\" offset=\"{offset}\"/>");
                    offset += appended[index].len();
                }
                index += 1;
            }
        };
        section(&mut xml, &self.point_data);
        xml.push_str("      </PointData>\n      <CellData Scalars=\"von_mises\">\n");
        section(&mut xml, &self.cell_data);
        xml.push_str("      </CellData>\n      <Points>\n");
        section(&mut xml, std::slice::from_ref(&self.coordinates));
        xml.push_str("      </Points>\n      <Cells>\n");
        section(&mut xml, &self.cell_arrays);
        xml.push_str("      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n");
        out.extend_from_slice(xml.as_bytes());
        if encoding != VtkEncoding::Ascii {
            out.extend_from_slice(b"  <AppendedData encoding=\"raw\">\n   _");
            for bytes in &appended {
                out.extend_from_slice(bytes);
            }
            out.extend_from_slice(b"\n  </AppendedData>\n");
        }
        out.extend_from_slice(b"</VTKFile>\n");
    }
}

/// One array as VTK's zlib-compressed appended data: the header (block
/// count, uncompressed block size, uncompressed size of a partial last
/// block or 0 when the last block is full, then each block's compressed
/// size, all `UInt64`) followed by the blocks, each compressed alone.
fn compressed(values: &Values) -> Vec<u8> {
    let mut raw = Vec::with_capacity(values.byte_len());
    values.push_bytes(&mut raw);
    let blocks: Vec<Vec<u8>> = raw
        .chunks(COMPRESSION_BLOCK)
        .map(|block| miniz_oxide::deflate::compress_to_vec_zlib(block, COMPRESSION_LEVEL))
        .collect();
    let mut out =
        Vec::with_capacity(8 * (3 + blocks.len()) + blocks.iter().map(Vec::len).sum::<usize>());
    let header = [
        blocks.len() as u64,
        COMPRESSION_BLOCK as u64,
        (raw.len() % COMPRESSION_BLOCK) as u64,
    ];
    for h in header
        .into_iter()
        .chain(blocks.iter().map(|b| b.len() as u64))
    {
        out.extend_from_slice(&h.to_le_bytes());
    }
    for block in &blocks {
        out.extend_from_slice(block);
    }
    out
}

fn number(x: f64) -> String {
    let mut s = String::new();
    push_number(&mut s, x);
    s
}

fn write_vtu(out: &mut Vec<u8>, simulation: &Simulation, time: f64, encoding: VtkEncoding) {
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
    let mut pressure = vec![0.0; points];
    let mut shear = vec![0.0; points];
    let step = simulation.last_step();
    for (j, pair) in simulation.contact().pairs().iter().enumerate() {
        let code = match step.contact.status[j] {
            PairStatus::Open => 0,
            PairStatus::Stick => 1,
            PairStatus::Slip => 2,
        };
        // (A master node shared by several slave nodes shows the most
        // closed status of their pairs.)
        let mut mark = |body: usize, node: usize, shared: bool| {
            let k = node_offsets[body] + node;
            status[k] = if shared { status[k].max(code) } else { code };
        };
        mark(pair.node.body, pair.node.node, false);
        // The forces and tractions on the slave (first) node only, so
        // that each field sums to the pairs' total once.
        let k = node_offsets[pair.node.body] + pair.node.node;
        let total = |v: &[f64]| v.get(j).copied().unwrap_or(0.0);
        normal[k] += total(&step.total_normal_force);
        tangential[k] += total(&step.total_tangential_force);
        pressure[k] += total(&step.contact_pressure);
        shear[k] += total(&step.contact_shear);
        match pair.counterpart {
            Counterpart::Node { node, .. } => mark(node.body, node.node, false),
            Counterpart::Surface { .. } => {
                if let Some(shares) = simulation.contact().master_shares(j) {
                    let body = shares.body();
                    for (node, _) in shares {
                        mark(body, node, true);
                    }
                }
            }
            Counterpart::Obstacle(_) => {}
        }
    }
    let mut reaction = vec![0.0; 3 * points];
    for (b, &offset) in node_offsets.iter().enumerate() {
        if let Some(r) = simulation.reactions(b) {
            for (&node, force) in r.nodes.iter().zip(&r.forces) {
                reaction[3 * (offset + node)] = force[0];
                reaction[3 * (offset + node) + 1] = force[1];
            }
        }
    }

    // Every body index below `bodies.len()` exists: the fields are `Some`.
    let nodal = |field: fn(&Simulation, usize) -> Option<&[f64]>| {
        Values::F64(
            (0..bodies.len())
                .flat_map(|b| {
                    field(simulation, b)
                        .unwrap_or_default()
                        .chunks_exact(2)
                        .flat_map(|v| [v[0], v[1], 0.0])
                })
                .collect(),
        )
    };
    let array = |name, components, values| Array {
        name,
        components,
        values,
    };
    let point_data = vec![
        array("displacement", 3, nodal(|s, b| s.body_displacement(b))),
        array("velocity", 3, nodal(|s, b| s.body_velocity(b))),
        array("contact_status", 1, Values::I32(status)),
        array("normal_force", 1, Values::F64(normal)),
        array("tangential_force", 1, Values::F64(tangential)),
        array("contact_pressure", 1, Values::F64(pressure)),
        array("contact_shear", 1, Values::F64(shear)),
        array("reaction_force", 3, Values::F64(reaction)),
    ];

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
    let stress =
        |f: fn(&([f64; 3], f64, usize)) -> f64| Values::F64(stresses.iter().map(f).collect());
    let cell_data = vec![
        array("sigma_xx", 1, stress(|s| s.0[0])),
        array("sigma_yy", 1, stress(|s| s.0[1])),
        array("sigma_xy", 1, stress(|s| s.0[2])),
        array("von_mises", 1, stress(|s| s.1)),
        array(
            "body",
            1,
            Values::I32(stresses.iter().map(|s| s.2 as i32).collect()),
        ),
    ];
    let coordinates = array(
        "reference_coordinates",
        3,
        Values::F64(
            bodies
                .iter()
                .flat_map(|b| b.mesh().nodes().iter().flat_map(|p| [p[0], p[1], 0.0]))
                .collect(),
        ),
    );
    let elements = || bodies.iter().flat_map(|b| b.mesh().elements());
    let cell_arrays = vec![
        array(
            "connectivity",
            1,
            Values::I64(
                bodies
                    .iter()
                    .zip(&node_offsets)
                    .flat_map(|(b, &offset)| {
                        b.mesh()
                            .elements()
                            .iter()
                            .flat_map(move |e| e.nodes().iter().map(move |n| (n + offset) as i64))
                    })
                    .collect(),
            ),
        ),
        array(
            "offsets",
            1,
            Values::I64(
                elements()
                    .scan(0i64, |end, e| {
                        *end += e.nodes().len() as i64;
                        Some(*end)
                    })
                    .collect(),
            ),
        ),
        array(
            "types",
            1,
            Values::U8(elements().map(|e| e.kind().vtk_cell_type()).collect()),
        ),
    ];
    Grid {
        points,
        cells,
        point_data,
        cell_data,
        coordinates,
        cell_arrays,
    }
    .write(out, encoding, time);
}
