//! Global sparse stiffness and mass matrices on the free DOFs.

use faer::sparse::{SparseColMat, SparseColMatRef, SymbolicSparseColMat, SymbolicSparseColMatRef};

use super::blocks::PairedBlocks;
use super::deformation::DeformationCheck;
use super::kinds::{kind_stiffness_and_mass, lumped_diagonal, ElementProperties, MAX_DOFS};
use super::redistributed::redistribute_scalar_mass;
use super::{AssemblyError, DofMap};
use crate::element::{check_element, ElementKind, GeometryDefect, MAX_NODES};
use crate::material::Material;
use crate::mesh::{Element, Mesh};

/// Which mass matrix to assemble.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum MassMatrix {
    /// The consistent mass `rho t integral of N_a N_b dA` (the paper's choice).
    #[default]
    Consistent,
    /// The row-sum lumped (diagonal) mass.
    Lumped,
    /// The consistent mass with the mass of the contact nodes moved to the
    /// other nodes of their elements, so that contact nodes carry none
    /// (Khenous, Laborde and Renard 2008; Hager, Hueber and Wohlmuth
    /// 2008): each element keeps its total mass, and as much of its centre
    /// of mass and rotational inertia as its remaining nodes allow (see
    /// [`element_redistributed_mass`](super::element_redistributed_mass)).
    /// `M` is singular on the contact DOFs; assembled by
    /// [`SystemMatrices::assemble_redistributed`].
    Redistributed,
}

/// A body for assembly: a borrowed mesh and its material.
#[derive(Clone, Copy, Debug)]
pub struct BodyRef<'a> {
    /// The body's mesh.
    pub mesh: &'a Mesh,
    /// The body's material.
    pub material: &'a Material,
}

impl<'a> BodyRef<'a> {
    /// Pair a mesh with a material.
    pub const fn new(mesh: &'a Mesh, material: &'a Material) -> BodyRef<'a> {
        BodyRef { mesh, material }
    }
}

/// Marks an element-matrix entry that couples a prescribed DOF.
const NOT_FREE: u32 = u32::MAX;

/// The global stiffness `K` and mass `M` of one or several bodies on the
/// free DOFs of a [`DofMap`], stored on one shared sparsity pattern.
///
/// # Storage
///
/// Both matrices are `N x N` (`N = free_dof_count()`), symmetric, and stored in
/// full (both triangles) in compressed sparse columns with sorted row
/// indices, on the same [`faer::sparse::SymbolicSparseColMat`]: entry
/// `(i, j)` is in the pattern when free DOFs `i` and `j` belong to nodes
/// that share an element. Because the pattern is shared, any combination
/// `a M + b K` (such as the integrator's `M* = (2/dt^2) M + 2 beta K`) is an
/// elementwise combination of the two value arrays
/// ([`SystemMatrices::combination`], [`SystemMatrices::combination_into`]),
/// and one symbolic Cholesky analysis of the pattern serves every such
/// matrix. A lumped mass is stored on the same pattern (zero off the
/// diagonal) and also as a diagonal vector.
///
/// # Assembly
///
/// [`SystemMatrices::assemble`] computes the pattern once, directly from the
/// element connectivity (no triplet sort), together with a scatter map
/// giving, for each of the 64 entries of each element matrix, its position
/// in the value arrays. Filling values is then one pass over the elements
/// computing `K_e` and `M_e` together and adding them in place;
/// [`SystemMatrices::reassemble`] repeats only that pass (new materials or
/// moved nodes, same connectivity) without allocating.
///
/// Entries of `K_e` coupling a free DOF `i` to a prescribed DOF `p` go into
/// the constant load `-K_fp u_p` ([`SystemMatrices::prescribed_load`]);
/// those coupling two prescribed DOFs into the constant
/// `u_p^T K_pp u_p / 2` of [`SystemMatrices::elastic_energy`].
///
/// ```
/// use contact2d::assembly::{BodyRef, DofMap, MassMatrix, SystemMatrices};
/// use contact2d::material::{Isotropic, Material};
/// use contact2d::mesh::Mesh;
/// # fn main() -> Result<(), contact2d::Error> {
/// let mesh = Mesh::rectangle([0.0, 0.0], [0.08, 0.04], 16, 8)?;
/// let parameters = Isotropic { youngs_modulus: 1.0e4, poissons_ratio: 0.0, density: 1.0e4 };
/// let mat = Material::plane_stress(parameters, 0.01)?;
/// let dofs = DofMap::new(&[mesh.node_count()]);
/// let sys = SystemMatrices::assemble(&[BodyRef::new(&mesh, &mat)], &dofs, MassMatrix::Consistent)?;
/// assert_eq!(sys.free_dof_count(), 306);
/// // M* = (2 / dt^2) M + 2 beta K on the shared pattern
/// let (dt, beta) = (0.005, 0.25);
/// let m_star = sys.combination(2.0 / (dt * dt), 2.0 * beta);
/// assert_eq!(m_star.compute_nnz(), sys.stiffness().compute_nnz());
/// # Ok(()) }
/// ```
#[derive(Clone, Debug)]
pub struct SystemMatrices {
    dofs: DofMap,
    mass_kind: MassMatrix,
    symbolic: SymbolicSparseColMat<usize>,
    stiffness: Vec<f64>,
    mass: Vec<f64>,
    lumped: Option<Vec<f64>>,
    /// For the redistributed mass: per body, per node, whether it is a
    /// contact node (carries no mass).
    massless: Option<Vec<Vec<bool>>>,
    /// For each element of each body in turn, `(2n)^2` positions in the
    /// value arrays (`n` its number of nodes), entry `2n q + p` for
    /// element-matrix entry `(p, q)`.
    positions: Vec<u32>,
    /// Connectivity assembled, per body, to check `reassemble`.
    connectivity: Vec<Vec<Element>>,
    prescribed_load: Vec<f64>,
    prescribed_energy: f64,
    /// `K` by 2 x 2 node blocks when the pattern allows (every node free).
    stiffness_blocks: Option<PairedBlocks>,
    /// The elements' gradients at their stiffness rule's points, for the
    /// check that a displacement inverts none.
    deformation: DeformationCheck,
}

pub(super) fn check_bodies(bodies: &[BodyRef<'_>], dofs: &DofMap) -> Result<(), AssemblyError> {
    if bodies.len() != dofs.body_count() {
        return Err(AssemblyError::SizeMismatch {
            what: "list of bodies",
            expected: dofs.body_count(),
            found: bodies.len(),
        });
    }
    for (body, b) in bodies.iter().enumerate() {
        if b.mesh.node_count() != dofs.node_count(body) {
            return Err(AssemblyError::NodeCountMismatch {
                body,
                expected: dofs.node_count(body),
                found: b.mesh.node_count(),
            });
        }
    }
    Ok(())
}

/// Free indices of the `2n` DOFs of an element (`usize::MAX` for
/// prescribed ones) and their global DOFs; entries past `2n` are unused.
fn element_dofs(
    conn: &[usize],
    offset: usize,
    free_of_global: &[usize],
) -> ([usize; MAX_DOFS], [usize; MAX_DOFS]) {
    let mut global = [0; MAX_DOFS];
    let mut free = [0; MAX_DOFS];
    for a in 0..conn.len() {
        for c in 0..2 {
            let g = 2 * (offset + conn[a]) + c;
            global[2 * a + c] = g;
            free[2 * a + c] = free_of_global[g];
        }
    }
    (free, global)
}

/// Compressed-column pattern of the node-adjacency graph expanded to free DOFs.
fn build_pattern(bodies: &[BodyRef<'_>], dofs: &DofMap) -> (Vec<usize>, Vec<usize>) {
    let free_of_global = dofs.free_of_global();
    let mut col_ptr = Vec::with_capacity(dofs.free_dof_count() + 1);
    col_ptr.push(0);
    // A structured mesh has at most 9 neighbours per node, 18 rows per column.
    let mut row_idx = Vec::with_capacity(18 * dofs.free_dof_count());
    let mut offset = 0;
    let mut neighbours = Vec::with_capacity(32);
    for body in bodies {
        let mesh = body.mesh;
        let nn = mesh.node_count();
        // elements of each node, compressed
        let mut start = vec![0usize; nn + 1];
        for conn in mesh.elements() {
            for &n in conn {
                start[n + 1] += 1;
            }
        }
        for n in 0..nn {
            start[n + 1] += start[n];
        }
        let mut cursor = start.clone();
        let mut elements_of = vec![0usize; start[nn]];
        for (e, conn) in mesh.elements().iter().enumerate() {
            for &n in conn {
                elements_of[cursor[n]] = e;
                cursor[n] += 1;
            }
        }
        for node in 0..nn {
            neighbours.clear();
            for &e in &elements_of[start[node]..start[node + 1]] {
                neighbours.extend_from_slice(mesh.elements()[e].nodes());
            }
            neighbours.sort_unstable();
            neighbours.dedup();
            for c in 0..2 {
                if free_of_global[2 * (offset + node) + c] == usize::MAX {
                    continue;
                }
                for &m in &neighbours {
                    for c2 in 0..2 {
                        let f = free_of_global[2 * (offset + m) + c2];
                        if f != usize::MAX {
                            row_idx.push(f);
                        }
                    }
                }
                col_ptr.push(row_idx.len());
            }
        }
        offset += nn;
    }
    (col_ptr, row_idx)
}

impl SystemMatrices {
    /// Assemble `K` and `M` of `bodies` (body `b` numbered as body `b` of
    /// `dofs`) on the free DOFs of `dofs`, with the chosen mass matrix.
    ///
    /// # Errors
    /// [`AssemblyError::SizeMismatch`] if the number of bodies differs from
    /// `dofs.body_count()`, [`AssemblyError::NodeCountMismatch`] if a mesh
    /// has a different number of nodes than `dofs` expects,
    /// [`AssemblyError::TooLarge`] beyond about `4 x 10^9` nonzeros.
    pub fn assemble(
        bodies: &[BodyRef<'_>],
        dofs: &DofMap,
        mass: MassMatrix,
    ) -> Result<SystemMatrices, AssemblyError> {
        if mass == MassMatrix::Redistributed {
            return Err(AssemblyError::RedistributedNeedsContactNodes);
        }
        Self::assemble_with(bodies, dofs, mass, None)
    }

    /// Assemble `K` and the redistributed mass ([`MassMatrix::Redistributed`])
    /// with the contact nodes `contact_nodes`, each `(body, node)`: they
    /// carry no mass.
    ///
    /// # Errors
    /// As [`SystemMatrices::assemble`], [`AssemblyError::UnknownBody`] or
    /// [`AssemblyError::UnknownNode`] for a contact node that does not
    /// exist, and [`AssemblyError::MasslessElement`] for an element whose
    /// four nodes are contact nodes.
    pub fn assemble_redistributed(
        bodies: &[BodyRef<'_>],
        dofs: &DofMap,
        contact_nodes: &[(usize, usize)],
    ) -> Result<SystemMatrices, AssemblyError> {
        let mut massless: Vec<Vec<bool>> = bodies
            .iter()
            .map(|b| vec![false; b.mesh.node_count()])
            .collect();
        for &(body, node) in contact_nodes {
            let nodes = massless.get_mut(body).ok_or(AssemblyError::UnknownBody {
                body,
                body_count: bodies.len(),
            })?;
            let node_count = nodes.len();
            *nodes.get_mut(node).ok_or(AssemblyError::UnknownNode {
                body,
                node,
                node_count,
            })? = true;
        }
        Self::assemble_with(bodies, dofs, MassMatrix::Redistributed, Some(massless))
    }

    fn assemble_with(
        bodies: &[BodyRef<'_>],
        dofs: &DofMap,
        mass: MassMatrix,
        massless: Option<Vec<Vec<bool>>>,
    ) -> Result<SystemMatrices, AssemblyError> {
        check_bodies(bodies, dofs)?;
        let n = dofs.free_dof_count();
        let (col_ptr, row_idx) = build_pattern(bodies, dofs);
        let nnz = row_idx.len();
        if nnz >= NOT_FREE as usize {
            return Err(AssemblyError::TooLarge { nnz });
        }
        let free_of_global = dofs.free_of_global();
        let entry_count: usize = bodies
            .iter()
            .flat_map(|b| b.mesh.elements())
            .map(|e| 4 * e.nodes().len() * e.nodes().len())
            .sum();
        let mut positions = Vec::with_capacity(entry_count);
        let mut offset = 0;
        for body in bodies {
            for conn in body.mesh.elements() {
                let size = 2 * conn.nodes().len();
                let (free, _) = element_dofs(conn.nodes(), offset, free_of_global);
                for &col in &free[..size] {
                    if col == usize::MAX {
                        positions.extend(std::iter::repeat_n(NOT_FREE, size));
                        continue;
                    }
                    let (lo, hi) = (col_ptr[col], col_ptr[col + 1]);
                    let rows = &row_idx[lo..hi];
                    for &row in &free[..size] {
                        let pos = if row == usize::MAX {
                            NOT_FREE
                        } else {
                            match rows.binary_search(&row) {
                                // nnz < u32::MAX was checked above
                                Ok(k) => (lo + k) as u32,
                                // unreachable: the pattern holds every element coupling
                                Err(_) => NOT_FREE,
                            }
                        };
                        positions.push(pos);
                    }
                }
            }
            offset += body.mesh.node_count();
        }
        let symbolic = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        let mut this = SystemMatrices {
            dofs: dofs.clone(),
            mass_kind: mass,
            symbolic,
            stiffness: vec![0.0; nnz],
            mass: vec![0.0; nnz],
            lumped: (mass == MassMatrix::Lumped).then(|| vec![0.0; n]),
            massless,
            positions,
            connectivity: bodies.iter().map(|b| b.mesh.elements().to_vec()).collect(),
            prescribed_load: vec![0.0; n],
            prescribed_energy: 0.0,
            stiffness_blocks: None,
            deformation: DeformationCheck::default(),
        };
        this.stiffness_blocks = PairedBlocks::detect(&this.symbolic);
        this.fill(bodies)?;
        this.deformation = DeformationCheck::new(bodies, dofs)?;
        Ok(this)
    }

    /// Recompute all values in place for the same meshes (same connectivity;
    /// node coordinates may have moved) and possibly new materials, without
    /// reallocating. The DOF map and the mass kind stay those of
    /// [`SystemMatrices::assemble`].
    ///
    /// # Errors
    /// As [`SystemMatrices::assemble`], plus [`AssemblyError::PatternMismatch`]
    /// if a mesh's connectivity differs from the one assembled first. The
    /// values are unchanged on error.
    pub fn reassemble(&mut self, bodies: &[BodyRef<'_>]) -> Result<(), AssemblyError> {
        check_bodies(bodies, &self.dofs)?;
        for (body, (b, conn)) in bodies.iter().zip(&self.connectivity).enumerate() {
            if b.mesh.elements() != conn.as_slice() {
                return Err(AssemblyError::PatternMismatch { body });
            }
        }
        self.fill(bodies)?;
        self.deformation.refill(bodies);
        Ok(())
    }

    /// One pass over all elements adding `K_e` and `M_e` into the value arrays.
    fn fill(&mut self, bodies: &[BodyRef<'_>]) -> Result<(), AssemblyError> {
        // Validate every element first, so that values stay unchanged on error.
        for (body, b) in bodies.iter().enumerate() {
            if let Some(massless) = &self.massless {
                for (element, conn) in b.mesh.elements().iter().enumerate() {
                    if conn.kind() != ElementKind::Quadrilateral4 {
                        return Err(AssemblyError::RedistributedNeedsQuadrilaterals {
                            body,
                            element,
                            kind: conn.kind(),
                        });
                    }
                    if conn.nodes().iter().all(|&n| massless[body][n]) {
                        return Err(AssemblyError::MasslessElement { body, element });
                    }
                }
            }
            let nodes = b.mesh.nodes();
            for (element, conn) in b.mesh.elements().iter().enumerate() {
                let mut coords = [[0.0; 2]; MAX_NODES];
                for (c, &n) in coords.iter_mut().zip(conn) {
                    *c = nodes[n];
                }
                if let Err(defect) = check_element(conn.kind(), &coords[..conn.nodes().len()]) {
                    let jacobian = match defect {
                        GeometryDefect::Jacobian(j) => j,
                        // Meshes are validated when built (this is not
                        // reached with a mesh of this crate).
                        GeometryDefect::NonFinite | GeometryDefect::Unevaluable(_) => f64::NAN,
                    };
                    return Err(AssemblyError::InvalidMeshElement {
                        body,
                        element,
                        jacobian,
                    });
                }
            }
        }
        self.stiffness.fill(0.0);
        self.mass.fill(0.0);
        self.prescribed_load.fill(0.0);
        self.prescribed_energy = 0.0;
        if let Some(l) = self.lumped.as_mut() {
            l.fill(0.0);
        }
        let free_of_global = self.dofs.free_of_global();
        let mut k = [[0.0; MAX_DOFS]; MAX_DOFS];
        let mut m = [[0.0; MAX_NODES]; MAX_NODES];
        let mut offset = 0;
        let mut base = 0;
        for (body_index, body) in bodies.iter().enumerate() {
            let properties = ElementProperties::of(body.material);
            let nodes = body.mesh.nodes();
            for conn in body.mesh.elements() {
                let kind = conn.kind();
                let count = conn.nodes().len();
                let size = 2 * count;
                let mut coords = [[0.0; 2]; MAX_NODES];
                for (c, &n) in coords.iter_mut().zip(conn) {
                    *c = nodes[n];
                }
                kind_stiffness_and_mass(kind, &coords[..count], &properties, &mut k, &mut m);
                if let Some(massless) = &self.massless {
                    // Q4 only: other kinds were refused above.
                    let corners = [coords[0], coords[1], coords[2], coords[3]];
                    let massless: [bool; 4] =
                        std::array::from_fn(|a| massless[body_index][conn[a]]);
                    let mut m4: [[f64; 4]; 4] =
                        std::array::from_fn(|a| std::array::from_fn(|b| m[a][b]));
                    redistribute_scalar_mass(&corners, massless, &mut m4)
                        .expect("elements with all nodes massless were refused above");
                    for a in 0..4 {
                        m[a][..4].copy_from_slice(&m4[a]);
                    }
                }
                let pos = &self.positions[base..base + size * size];
                let (free, global) = element_dofs(conn.nodes(), offset, free_of_global);
                for q in 0..size {
                    for p in 0..size {
                        let at = pos[size * q + p];
                        if at != NOT_FREE {
                            let at = at as usize;
                            self.stiffness[at] += k[p][q];
                            if self.lumped.is_none() && p % 2 == q % 2 {
                                self.mass[at] += m[p / 2][q / 2];
                            }
                        } else if free[q] == usize::MAX {
                            let uq = self.dofs.prescribed_value(global[q]).unwrap_or(0.0);
                            if free[p] != usize::MAX {
                                self.prescribed_load[free[p]] -= k[p][q] * uq;
                            } else {
                                let up = self.dofs.prescribed_value(global[p]).unwrap_or(0.0);
                                self.prescribed_energy += 0.5 * up * k[p][q] * uq;
                            }
                        }
                    }
                }
                if let Some(lumped) = self.lumped.as_mut() {
                    let diagonal = lumped_diagonal(kind, &m);
                    for p in 0..size {
                        if free[p] != usize::MAX {
                            lumped[free[p]] += diagonal[p / 2];
                            self.mass[pos[(size + 1) * p] as usize] += diagonal[p / 2];
                        }
                    }
                }
                base += size * size;
            }
            offset += body.mesh.node_count();
        }
        if let Some(blocks) = self.stiffness_blocks.as_mut() {
            blocks.refill(&self.symbolic, &self.stiffness);
        }
        Ok(())
    }

    /// Whether `K` is also stored by 2 x 2 node blocks (every node free),
    /// which [`stiffness_times`](Self::stiffness_times) then uses.
    #[cfg(test)]
    pub(crate) fn has_node_blocks(&self) -> bool {
        self.stiffness_blocks.is_some()
    }

    /// Number of free DOFs `N`, the order of the matrices.
    pub fn free_dof_count(&self) -> usize {
        self.dofs.free_dof_count()
    }

    /// The check that a displacement turns no element inside out, for
    /// these meshes (built with the matrices).
    pub fn deformation(&self) -> &DeformationCheck {
        &self.deformation
    }

    /// The DOF map the matrices were assembled for.
    pub fn dofs(&self) -> &DofMap {
        &self.dofs
    }

    /// The shared sparsity pattern of `K`, `M` and every combination: give
    /// it to a symbolic Cholesky analysis once.
    pub fn pattern(&self) -> SymbolicSparseColMatRef<'_, usize> {
        self.symbolic.as_ref()
    }

    /// The stiffness matrix `K_ff` (full symmetric storage).
    pub fn stiffness(&self) -> SparseColMatRef<'_, usize, f64> {
        SparseColMatRef::new(self.symbolic.as_ref(), &self.stiffness)
    }

    /// The mass matrix `M_ff` (full symmetric storage; for a lumped mass,
    /// zero off the diagonal).
    pub fn mass(&self) -> SparseColMatRef<'_, usize, f64> {
        SparseColMatRef::new(self.symbolic.as_ref(), &self.mass)
    }

    /// The values of `K` in the order of [`SystemMatrices::pattern`].
    pub fn stiffness_values(&self) -> &[f64] {
        &self.stiffness
    }

    /// The values of `M` in the order of [`SystemMatrices::pattern`].
    pub fn mass_values(&self) -> &[f64] {
        &self.mass
    }

    /// Consistent, lumped or redistributed.
    pub fn mass_kind(&self) -> MassMatrix {
        self.mass_kind
    }

    /// For the redistributed mass, per body and node, whether the node is
    /// a contact node (carries no mass); `None` for the other masses.
    pub fn massless_nodes(&self) -> Option<&[Vec<bool>]> {
        self.massless.as_deref()
    }

    /// The diagonal of a lumped mass matrix on the free DOFs; `None` for a
    /// consistent mass.
    pub fn lumped_mass_diagonal(&self) -> Option<&[f64]> {
        self.lumped.as_deref()
    }

    /// `a M + b K` on the shared pattern, in a newly allocated matrix.
    pub fn combination(
        &self,
        mass_coefficient: f64,
        stiffness_coefficient: f64,
    ) -> SparseColMat<usize, f64> {
        let values = self
            .mass
            .iter()
            .zip(&self.stiffness)
            .map(|(&m, &k)| mass_coefficient * m + stiffness_coefficient * k)
            .collect();
        SparseColMat::new(self.symbolic.clone(), values)
    }

    /// `a M + b K` written into `out`, which must have been made by
    /// [`SystemMatrices::combination`] (or otherwise have the same pattern);
    /// no allocation.
    ///
    /// # Panics
    /// If `out` has a different size or number of nonzeros (and, in debug
    /// builds, a different pattern).
    pub fn combination_into(
        &self,
        mass_coefficient: f64,
        stiffness_coefficient: f64,
        out: &mut SparseColMat<usize, f64>,
    ) {
        let n = self.free_dof_count();
        assert!(
            out.nrows() == n && out.ncols() == n && out.val().len() == self.stiffness.len(),
            "combination_into: the output matrix does not have the shared pattern"
        );
        debug_assert!(
            out.symbolic().col_ptr() == self.symbolic.col_ptr()
                && out.symbolic().row_idx() == self.symbolic.row_idx()
        );
        for ((o, &m), &k) in out
            .val_mut()
            .iter_mut()
            .zip(&self.mass)
            .zip(&self.stiffness)
        {
            *o = mass_coefficient * m + stiffness_coefficient * k;
        }
    }

    /// The load on the free DOFs due to the prescribed displacements,
    /// `-K_fp u_p` (constant; zero without nonzero prescribed values).
    pub fn prescribed_load(&self) -> &[f64] {
        &self.prescribed_load
    }

    /// The elastic energy `U^T K U / 2` over all DOFs, `U` made of `u_free`
    /// and the prescribed values:
    /// `u_f^T K_ff u_f / 2 + u_f^T K_fp u_p + u_p^T K_pp u_p / 2`.
    /// No allocation.
    ///
    /// # Panics
    /// If `u_free.len() != self.free_dof_count()`.
    pub fn elastic_energy(&self, u_free: &[f64]) -> f64 {
        let n = self.free_dof_count();
        assert_eq!(u_free.len(), n, "elastic_energy: wrong vector length");
        let col_ptr = self.symbolic.col_ptr();
        let row_idx = self.symbolic.row_idx();
        let mut quadratic = 0.0;
        for j in 0..n {
            let range = col_ptr[j]..col_ptr[j + 1];
            quadratic +=
                u_free[j] * column_dot(&row_idx[range.clone()], &self.stiffness[range], u_free);
        }
        let linear: f64 = u_free
            .iter()
            .zip(&self.prescribed_load)
            .map(|(u, f)| u * f)
            .sum();
        0.5 * quadratic - linear + self.prescribed_energy
    }

    fn symmetric_times(&self, values: &[f64], x: &[f64], y: &mut [f64]) {
        let n = self.free_dof_count();
        assert!(
            x.len() == n && y.len() == n,
            "matrix-vector product: wrong vector length"
        );
        let col_ptr = self.symbolic.col_ptr();
        let row_idx = self.symbolic.row_idx();
        // The matrix is symmetric, so row j is column j: y_j = column_j . x
        for (j, yj) in y.iter_mut().enumerate() {
            let range = col_ptr[j]..col_ptr[j + 1];
            *yj = column_dot(&row_idx[range.clone()], &values[range], x);
        }
    }

    /// `y = K x` on the free DOFs, into a preallocated `y`.
    ///
    /// # Panics
    /// If `x` or `y` does not have length `free_dof_count()`.
    pub fn stiffness_times(&self, x: &[f64], y: &mut [f64]) {
        match &self.stiffness_blocks {
            Some(blocks) => {
                let n = self.free_dof_count();
                assert!(
                    x.len() == n && y.len() == n,
                    "matrix-vector product: wrong vector length"
                );
                blocks.times(x, y);
            }
            None => self.symmetric_times(&self.stiffness, x, y),
        }
    }

    /// `ku = K u` and `mv = M v` in one pass over the shared sparsity
    /// pattern (the integrator needs both at every step), into
    /// preallocated vectors.
    ///
    /// # Panics
    /// If a vector does not have length `free_dof_count()`.
    pub fn stiffness_and_mass_times(&self, u: &[f64], ku: &mut [f64], v: &[f64], mv: &mut [f64]) {
        if self.lumped.is_some() {
            self.stiffness_times(u, ku);
            self.mass_times(v, mv);
            return;
        }
        let n = self.free_dof_count();
        assert!(
            u.len() == n && ku.len() == n && v.len() == n && mv.len() == n,
            "matrix-vector product: wrong vector length"
        );
        let col_ptr = self.symbolic.col_ptr();
        let row_idx = self.symbolic.row_idx();
        // The matrices are symmetric, so row j is column j.
        for j in 0..n {
            let range = col_ptr[j]..col_ptr[j + 1];
            let rows = &row_idx[range.clone()];
            let k_values = &self.stiffness[range.clone()];
            let m_values = &self.mass[range];
            let (sk, sm) = column_dot_pair(rows, k_values, u, m_values, v);
            ku[j] = sk;
            mv[j] = sm;
        }
    }

    /// `y = M x` on the free DOFs, into a preallocated `y` (a diagonal
    /// scaling for a lumped mass).
    ///
    /// # Panics
    /// If `x` or `y` does not have length `free_dof_count()`.
    pub fn mass_times(&self, x: &[f64], y: &mut [f64]) {
        match &self.lumped {
            Some(diag) => {
                let n = self.free_dof_count();
                assert!(
                    x.len() == n && y.len() == n,
                    "matrix-vector product: wrong vector length"
                );
                for ((yi, &d), &xi) in y.iter_mut().zip(diag).zip(x) {
                    *yi = d * xi;
                }
            }
            None => self.symmetric_times(&self.mass, x, y),
        }
    }
}

/// `sum_k values[k] x[rows[k]]` with four partial sums: a column of a Q4
/// matrix has 8 to 18 entries, and one running sum would make the product
/// wait on the latency of every addition.
#[inline(always)]
fn column_dot(rows: &[usize], values: &[f64], x: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let (rc, vc) = (rows.chunks_exact(4), values.chunks_exact(4));
    let (rr, vr) = (rc.remainder(), vc.remainder());
    for (r, v) in rc.zip(vc) {
        for k in 0..4 {
            acc[k] += v[k] * x[r[k]];
        }
    }
    let mut s = (acc[0] + acc[2]) + (acc[1] + acc[3]);
    for (&r, &v) in rr.iter().zip(vr) {
        s += v * x[r];
    }
    s
}

/// [`column_dot`] of two matrices on the same pattern at once (the row
/// indices are read once).
#[inline(always)]
fn column_dot_pair(rows: &[usize], a: &[f64], x: &[f64], b: &[f64], y: &[f64]) -> (f64, f64) {
    let (mut sa, mut sb) = ([0.0f64; 4], [0.0f64; 4]);
    let (rc, ac, bc) = (rows.chunks_exact(4), a.chunks_exact(4), b.chunks_exact(4));
    let (rr, ar, br) = (rc.remainder(), ac.remainder(), bc.remainder());
    for ((r, av), bv) in rc.zip(ac).zip(bc) {
        for k in 0..4 {
            sa[k] += av[k] * x[r[k]];
            sb[k] += bv[k] * y[r[k]];
        }
    }
    let mut ta = (sa[0] + sa[2]) + (sa[1] + sa[3]);
    let mut tb = (sb[0] + sb[2]) + (sb[1] + sb[3]);
    for ((&r, &av), &bv) in rr.iter().zip(ar).zip(br) {
        ta += av * x[r];
        tb += bv * y[r];
    }
    (ta, tb)
}
