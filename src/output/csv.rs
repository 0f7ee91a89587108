//! Time-history tables as CSV.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use super::{push_number, OutputError};
use crate::contact::{BodyId, Counterpart, PairStatus};
use crate::problem::Simulation;

/// A CSV file being written: the destination, its name for messages, and
/// a line buffer reused from row to row.
struct Table<W: Write> {
    writer: W,
    path: String,
    line: String,
}

impl Table<BufWriter<File>> {
    fn create(path: &Path, header: &str) -> Result<Self, OutputError> {
        let name = path.display().to_string();
        if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent).map_err(|source| OutputError::Io {
                path: name.clone(),
                source,
            })?;
        }
        let file = File::create(path).map_err(|source| OutputError::Io {
            path: name.clone(),
            source,
        })?;
        Table::new(BufWriter::new(file), name, header)
    }
}

impl<W: Write> Table<W> {
    fn new(writer: W, path: String, header: &str) -> Result<Self, OutputError> {
        let mut table = Table {
            writer,
            path,
            line: String::with_capacity(256),
        };
        table.line.push_str(header);
        table.end_line()?;
        Ok(table)
    }

    fn number(&mut self, x: f64) {
        if !self.line.is_empty() {
            self.line.push(',');
        }
        push_number(&mut self.line, x);
    }

    fn text(&mut self, s: &str) {
        if !self.line.is_empty() {
            self.line.push(',');
        }
        self.line.push_str(s);
    }

    fn integer(&mut self, k: usize) {
        use std::fmt::Write as _;
        if !self.line.is_empty() {
            self.line.push(',');
        }
        let _ = write!(self.line, "{k}");
    }

    fn end_line(&mut self) -> Result<(), OutputError> {
        self.line.push('\n');
        let result = self.writer.write_all(self.line.as_bytes());
        self.line.clear();
        result.map_err(|source| OutputError::Io {
            path: self.path.clone(),
            source,
        })
    }

    fn finish(mut self) -> Result<W, OutputError> {
        self.writer.flush().map_err(|source| OutputError::Io {
            path: self.path.clone(),
            source,
        })?;
        Ok(self.writer)
    }
}

fn status_name(status: PairStatus) -> &'static str {
    match status {
        PairStatus::Open => "open",
        PairStatus::Stick => "stick",
        PairStatus::Slip => "slip",
    }
}

/// `history.csv`: one row per step, from the initial state; every term of
/// the energy balance is a column, so the balance can be checked from the
/// file alone.
///
/// | column | unit | meaning |
/// |---|---|---|
/// | `t` | s | time `n dt` (a quasi-static increment's pseudo-time with [`write_at`](HistoryWriter::write_at)) |
/// | `kinetic_energy` | J | `V^T M V / 2` ([`Energies::kinetic`]) |
/// | `elastic_energy` | J | `U^T K U / 2` ([`Energies::elastic`]) |
/// | `external_work` | J | work of the external loads since `t = 0` ([`Energies::external_work`]) |
/// | `contact_work` | J | work of the contact forces since `t = 0`, negative when contact absorbs energy ([`Energies::contact_work`]) |
/// | `impulse_energy_change` | J | kinetic energy change of all impact impulses since `t = 0`, negative when they removed energy ([`Energies::impulse_energy_change`]) |
/// | `prescribed_work` | J | work done through the prescribed motions since `t = 0` ([`Energies::prescribed_work`]; zero without motions) |
/// | `energy_residual` | J | [`Energies::residual`] |
/// | `step_impulse_energy_change` | J | the impulses' kinetic energy change in this step alone (same sign) |
/// | `total_normal_force`, `total_tangential_force` | N | the step's total contact forces summed over the pairs, `sum (Pn + Phi / dt)`, `sum (Pt + Psi / dt)` ([`StepOutcome::total_normal_force`](crate::integrator::StepOutcome::total_normal_force): the LCP forces and the impulses over the step) |
/// | `pairs_open`, `pairs_stick`, `pairs_slip` | | pair counts by status |
/// | `lcp_pivots` | | Lemke pivots (or PGS sweeps) over the step's LCPs |
/// | `lcp_residual` | | the largest dimensionless LCP residual |
/// | `damping_work` | J | work of the Rayleigh damping forces since `t = 0`, negative ([`Energies::damping_work`]; zero without damping) |
/// | `request<r>_fx`, `request<r>_fy`, `request<r>_moment` | N, N m | with [`HistoryWriter::create_for`]: for each contact request `r` of the builder (in the order added) its resultant force on the slave body and its moment about the request's slave-node centroid ([`Simulation::contact_resultant`]) |
///
/// The works and energies carry the signs of [`Energies`], so that on
/// every row
///
/// ```text
/// energy_residual = kinetic_energy + elastic_energy - (kinetic_energy + elastic_energy at t = 0)
///                   - external_work - contact_work - impulse_energy_change - prescribed_work
///                   - damping_work
/// ```
///
/// (to round-off; zero itself for the trapezoidal rule, the numerical
/// dissipation otherwise). A negative zero is written `0`.
///
/// [`Energies`]: crate::problem::Energies
/// [`Energies::kinetic`]: crate::problem::Energies::kinetic
/// [`Energies::elastic`]: crate::problem::Energies::elastic
/// [`Energies::external_work`]: crate::problem::Energies::external_work
/// [`Energies::contact_work`]: crate::problem::Energies::contact_work
/// [`Energies::impulse_energy_change`]: crate::problem::Energies::impulse_energy_change
/// [`Energies::prescribed_work`]: crate::problem::Energies::prescribed_work
/// [`Energies::residual`]: crate::problem::Energies::residual
/// [`Energies::damping_work`]: crate::problem::Energies::damping_work
pub struct HistoryWriter<W: Write = BufWriter<File>> {
    table: Table<W>,
    /// Contact requests with resultant columns.
    requests: usize,
}

const HISTORY_HEADER: &str = "t,kinetic_energy,elastic_energy,external_work,contact_work,\
impulse_energy_change,prescribed_work,energy_residual,step_impulse_energy_change,\
total_normal_force,total_tangential_force,pairs_open,pairs_stick,pairs_slip,lcp_pivots,lcp_residual,damping_work";

impl HistoryWriter {
    /// Create (or truncate) the file, creating its directory, and write the header.
    pub fn create(path: impl AsRef<Path>) -> Result<Self, OutputError> {
        Ok(HistoryWriter {
            table: Table::create(path.as_ref(), HISTORY_HEADER)?,
            requests: 0,
        })
    }

    /// As [`create`](Self::create), with three more columns per contact
    /// request of `simulation` (`request<r>_fx`, `request<r>_fy`,
    /// `request<r>_moment`: its [`Simulation::contact_resultant`]) after
    /// the others; [`Recorder`](super::Recorder) writes these.
    pub fn create_for(
        path: impl AsRef<Path>,
        simulation: &Simulation,
    ) -> Result<Self, OutputError> {
        let requests = simulation.contact_request_count();
        Ok(HistoryWriter {
            table: Table::create(path.as_ref(), &history_header(requests))?,
            requests,
        })
    }
}

/// The header with the resultant columns of `requests` contact requests.
fn history_header(requests: usize) -> String {
    use std::fmt::Write as _;
    let mut header = String::from(HISTORY_HEADER);
    for r in 0..requests {
        let _ = write!(header, ",request{r}_fx,request{r}_fy,request{r}_moment");
    }
    header
}

impl<W: Write> HistoryWriter<W> {
    /// Write to any destination (the header first).
    pub fn new(writer: W) -> Result<Self, OutputError> {
        Ok(HistoryWriter {
            table: Table::new(writer, "history".into(), HISTORY_HEADER)?,
            requests: 0,
        })
    }

    /// As [`new`](Self::new), with the resultant columns of
    /// [`create_for`](HistoryWriter::create_for).
    pub fn new_for(writer: W, simulation: &Simulation) -> Result<Self, OutputError> {
        let requests = simulation.contact_request_count();
        Ok(HistoryWriter {
            table: Table::new(writer, "history".into(), &history_header(requests))?,
            requests,
        })
    }

    /// Append the row of the simulation's current state.
    pub fn write(&mut self, simulation: &Simulation) -> Result<(), OutputError> {
        self.write_at(simulation, simulation.time())
    }

    /// Append the row of the simulation's current state with `time` in the
    /// `t` column (a quasi-static increment's pseudo-time, see
    /// [`Recorder::record_quasi_static`](super::Recorder::record_quasi_static)).
    pub fn write_at(&mut self, simulation: &Simulation, time: f64) -> Result<(), OutputError> {
        let step = simulation.last_step();
        let energies = simulation.energies();
        let count = |s: PairStatus| step.contact.status.iter().filter(|&&x| x == s).count();
        let t = &mut self.table;
        // `+ 0.0` turns a negative zero into zero (and changes nothing else).
        for x in [
            time,
            energies.kinetic,
            energies.elastic,
            energies.external_work,
            energies.contact_work,
            energies.impulse_energy_change,
            energies.prescribed_work,
            energies.residual(),
            step.impulse_energy_change,
            step.total_normal_force.iter().sum(),
            step.total_tangential_force.iter().sum(),
        ] {
            t.number(x + 0.0);
        }
        t.integer(count(PairStatus::Open));
        t.integer(count(PairStatus::Stick));
        t.integer(count(PairStatus::Slip));
        t.integer(step.lcp_pivots + step.lcp_iterations);
        t.number(step.lcp_residual);
        t.number(energies.damping_work + 0.0);
        for r in 0..self.requests {
            let (force, moment) = simulation
                .contact_resultant(r)
                .map_or(([0.0; 2], 0.0), |c| (c.force, c.moment));
            t.number(force[0] + 0.0);
            t.number(force[1] + 0.0);
            t.number(moment + 0.0);
        }
        t.end_line()
    }

    /// Flush and return the destination.
    pub fn finish(self) -> Result<W, OutputError> {
        self.table.finish()
    }
}

/// `pairs.csv`: one row per contact pair per step (long format), from the
/// initial state.
///
/// Columns: `t, pair, body1_node, body2_node, status, normal_force,
/// tangential_force, gap, slip`. Nodes are body-local numbers;
/// `body2_node` is empty for a rigid obstacle; for a surface contact it is
/// the master node nearer the slave node's closest point on the master
/// surface (the larger weight of the row; for a mortar row the master node
/// of largest coefficient), empty when the slave node is not in contact
/// (then `gap` is `inf`). The forces are the pair's LCP forces
/// (`StepOutcome::contact`, without the step's impulses; the totals are
/// [`StepOutcome::total_normal_force`](crate::integrator::StepOutcome::total_normal_force)
/// and the columns of [`HistoryWriter`]); how a surface pair's
/// force is split over all the master nodes of its row is
/// [`ContactSet::master_shares`](crate::contact::ContactSet::master_shares)
/// (and the VTK files' nodal fields). `gap` and `slip` are the
/// step's end values `gap3`, `slip3` (at `t = 0`: the initial gap and 0).
pub struct PairsWriter<W: Write = BufWriter<File>> {
    table: Table<W>,
}

const PAIRS_HEADER: &str =
    "t,pair,body1_node,body2_node,status,normal_force,tangential_force,gap,slip";

impl PairsWriter {
    /// Create (or truncate) the file, creating its directory, and write the header.
    pub fn create(path: impl AsRef<Path>) -> Result<Self, OutputError> {
        Ok(PairsWriter {
            table: Table::create(path.as_ref(), PAIRS_HEADER)?,
        })
    }
}

impl<W: Write> PairsWriter<W> {
    /// Write to any destination (the header first).
    pub fn new(writer: W) -> Result<Self, OutputError> {
        Ok(PairsWriter {
            table: Table::new(writer, "pairs".into(), PAIRS_HEADER)?,
        })
    }

    /// Append the rows of the simulation's current state.
    pub fn write(&mut self, simulation: &Simulation) -> Result<(), OutputError> {
        self.write_at(simulation, simulation.time())
    }

    /// Append the rows of the simulation's current state with `time` in the
    /// `t` column (see [`HistoryWriter::write_at`]).
    pub fn write_at(&mut self, simulation: &Simulation, time: f64) -> Result<(), OutputError> {
        let step = simulation.last_step();
        let c = &step.contact;
        for (j, pair) in simulation.contact().pairs().iter().enumerate() {
            let t = &mut self.table;
            t.number(time);
            t.integer(j);
            t.integer(pair.node.node);
            match pair.counterpart {
                Counterpart::Node { node, .. } => t.integer(node.node),
                Counterpart::Obstacle(_) => t.text(""),
                // The master node nearer the closest point (the larger
                // weight of the row); empty when not in contact.
                Counterpart::Surface { .. } => match simulation.contact().master_point(j) {
                    Some((p, _, nodes)) => t.integer(nodes[p.segment + usize::from(p.xi > 0.5)]),
                    None => t.text(""),
                },
            }
            t.text(status_name(c.status[j]));
            t.number(c.normal_force[j]);
            t.number(c.tangential_force[j]);
            t.number(c.gap[j]);
            t.number(c.slip[j]);
            t.end_line()?;
        }
        Ok(())
    }

    /// Flush and return the destination.
    pub fn finish(self) -> Result<W, OutputError> {
        self.table.finish()
    }
}

/// A named node whose motion is recorded.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Probe {
    /// Name written in the `probe` column (no commas, quotes or line breaks).
    pub name: String,
    /// Body index.
    pub body: usize,
    /// Body-local node index.
    pub node: usize,
}

impl Probe {
    /// A probe on `node` of `body` (a [`BodyId`] or a bare body index).
    pub fn new(name: impl Into<String>, body: impl Into<BodyId>, node: usize) -> Probe {
        Probe {
            name: name.into(),
            body: body.into().index(),
            node,
        }
    }
}

/// `probes.csv`: `t, probe, ux, uy, vx, vy` for named probe nodes, one row
/// per probe per step, from the initial state.
pub struct ProbesWriter<W: Write = BufWriter<File>> {
    table: Table<W>,
    probes: Vec<Probe>,
}

const PROBES_HEADER: &str = "t,probe,ux,uy,vx,vy";

fn check_probes(simulation: &Simulation, probes: &[Probe]) -> Result<(), OutputError> {
    for p in probes {
        if p.name.contains([',', '"', '\n', '\r']) {
            return Err(OutputError::InvalidName(p.name.clone()));
        }
        if simulation.node_displacement(p.body, p.node).is_none() {
            return Err(OutputError::UnknownProbeNode {
                name: p.name.clone(),
                body: p.body,
                node: p.node,
            });
        }
    }
    Ok(())
}

impl ProbesWriter {
    /// Create (or truncate) the file for `probes` of `simulation`, checking
    /// that every probe node exists.
    pub fn create(
        path: impl AsRef<Path>,
        simulation: &Simulation,
        probes: Vec<Probe>,
    ) -> Result<Self, OutputError> {
        check_probes(simulation, &probes)?;
        Ok(ProbesWriter {
            table: Table::create(path.as_ref(), PROBES_HEADER)?,
            probes,
        })
    }
}

impl<W: Write> ProbesWriter<W> {
    /// Write to any destination.
    pub fn new(
        writer: W,
        simulation: &Simulation,
        probes: Vec<Probe>,
    ) -> Result<Self, OutputError> {
        check_probes(simulation, &probes)?;
        Ok(ProbesWriter {
            table: Table::new(writer, "probes".into(), PROBES_HEADER)?,
            probes,
        })
    }

    /// The probes.
    pub fn probes(&self) -> &[Probe] {
        &self.probes
    }

    /// Append the rows of the simulation's current state.
    pub fn write(&mut self, simulation: &Simulation) -> Result<(), OutputError> {
        self.write_at(simulation, simulation.time())
    }

    /// Append the rows of the simulation's current state with `time` in the
    /// `t` column (see [`HistoryWriter::write_at`]).
    pub fn write_at(&mut self, simulation: &Simulation, time: f64) -> Result<(), OutputError> {
        for p in &self.probes {
            let u = simulation
                .node_displacement(p.body, p.node)
                .expect("checked when the writer was created");
            let v = simulation
                .node_velocity(p.body, p.node)
                .expect("checked when the writer was created");
            let t = &mut self.table;
            t.number(time);
            t.text(&p.name);
            t.number(u[0]);
            t.number(u[1]);
            t.number(v[0]);
            t.number(v[1]);
            t.end_line()?;
        }
        Ok(())
    }

    /// Flush and return the destination.
    pub fn finish(self) -> Result<W, OutputError> {
        self.table.finish()
    }
}
