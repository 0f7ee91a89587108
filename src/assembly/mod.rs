//! Element matrices of every element kind and the global sparse matrices `K`, `M`.
//!
//! This module turns two-dimensional elastic bodies ([`crate::mesh::Mesh`] plus
//! [`crate::material::Material`]) into the linear system of structural
//! dynamics on the free degrees of freedom,
//!
//! ```text
//! M U'' + K U = F ,
//! ```
//!
//! in small pieces, each usable alone:
//!
//! | piece | items |
//! |---|---|
//! | reference element (from [`crate::element`]) | [`shape_functions`], [`shape_function_derivatives`], [`jacobian`], [`jacobian_determinant`] |
//! | quadrature (from [`crate::element`]) | [`GAUSS_2X2`], [`GAUSS_LINE_2`] |
//! | element matrices (Q4) | [`element_stiffness`], [`element_consistent_mass`], [`element_lumped_mass`], [`element_stress`], [`von_mises`] |
//! | element matrices (any [`ElementKind`](crate::element::ElementKind)) | [`element_stiffness_matrix`], [`element_consistent_mass_matrix`], [`element_lumped_mass_diagonal`], [`element_stress_at_centroid`] |
//! | loads | [`add_body_force`], [`add_edge_traction`], [`add_edge_traction_field`] |
//! | numbering | [`DofMap`]: several bodies, prescribed displacements, free numbering |
//! | global matrices | [`SystemMatrices`]: `K` and `M` on one shared `faer` sparsity pattern |
//! | deformation | [`DeformationCheck`]: `det(I + grad u)` at the stiffness rule's points, [`InvertedElement`] |
//!
//! # The element
//!
//! Every element kind of [`crate::element`] is assembled (T3, Q4, T6, Q8,
//! Q9: see `docs/finite-elements.md`, section 11, and the `kinds` functions
//! above); this section describes Q4, the element of the paper's examples.
//! The four-node isoparametric quadrilateral (Q4) interpolates each
//! displacement component bilinearly in the reference coordinates,
//! `u(xi, eta) = sum_a N_a(xi, eta) u_a` (see [`shape_functions`] for the
//! `N_a`), and is integrated with the full 2x2 Gauss rule: no reduced
//! integration, no hourglass control, no incompatible modes. Its stiffness
//!
//! ```text
//! K_e = t sum_g w_g B_g^T D B_g det J_g
//! ```
//!
//! (see [`element_stiffness`] for `B`) is exact on parallelograms and has
//! exactly the three rigid-body motions as its null space. The element is
//! known to be too stiff in bending on coarse meshes (shear locking); the
//! cantilever test and `docs/finite-elements.md` measure the resulting
//! second-order convergence of the tip deflection.
//!
//! The consistent mass `M_e = rho t sum_g w_g N_g N_g^T det J_g` (each
//! direction alike) is exact on parallelograms; the lumped mass is its row
//! sum.
//!
//! # Degrees of freedom
//!
//! Node `i` of a body has the body-local DOFs `2 i` (x) and `2 i + 1` (y);
//! element-local DOFs follow the element's corner order, x before y. A
//! [`DofMap`] numbers the nodes of several bodies consecutively and removes
//! prescribed DOFs; the global matrices act on the remaining free DOFs, and
//! the prescribed values enter as the load `-K_fp u_p`.
//!
//! # Example: a clamped plate under its own weight
//!
//! ```
//! use contact2d::assembly::{add_body_force, BodyRef, DofMap, MassMatrix, SystemMatrices};
//! use contact2d::material::{Isotropic, Material};
//! use contact2d::mesh::{Edge, Mesh};
//! # fn main() -> Result<(), contact2d::Error> {
//! let mesh = Mesh::rectangle([0.0, 0.0], [2.0, 1.0], 8, 4)?;
//! let steel = Isotropic { youngs_modulus: 2.0e11, poissons_ratio: 0.3, density: 7850.0 };
//! let steel = Material::plane_stress(steel, 0.01)?;
//! let mut dofs = DofMap::new(&[mesh.node_count()]);
//! for node in mesh.edge_nodes(Edge::Left)? {
//!     dofs.prescribe(0, node, 0, 0.0)?;
//!     dofs.prescribe(0, node, 1, 0.0)?;
//! }
//! let sys = SystemMatrices::assemble(&[BodyRef::new(&mesh, &steel)], &dofs, MassMatrix::Consistent)?;
//! let mut body_load = vec![0.0; 2 * mesh.node_count()];
//! add_body_force(&mesh, &steel, [0.0, -7850.0 * 9.81], &mut body_load)?;
//! let mut load = vec![0.0; sys.free_dof_count()];
//! dofs.gather(&body_load, &mut load);
//! assert_eq!(sys.free_dof_count(), 2 * 9 * 5 - 2 * 5);
//! # Ok(()) }
//! ```

mod blocks;
mod deformation;
mod dof_map;
mod element;
mod error;
mod kinds;
mod load;
mod redistributed;
mod system;

pub(crate) use deformation::inverted_others;
pub use deformation::{DeformationCheck, InvertedElement};
pub use dof_map::DofMap;
pub use element::{
    element_consistent_mass, element_lumped_mass, element_stiffness, element_stress, von_mises,
};
pub use error::AssemblyError;
pub use kinds::{
    element_consistent_mass_matrix, element_lumped_mass_diagonal, element_stiffness_matrix,
    element_stress_at_centroid,
};
pub(crate) use load::quadratic_edge_forces;
pub use load::{add_body_force, add_edge_traction, add_edge_traction_field};
pub use redistributed::element_redistributed_mass;
// The reference element lives in `crate::element` (below `mesh`, which
// checks element validity with it); re-exported here so that the element
// matrices and their ingredients are found in one place.
pub use crate::element::{
    jacobian, jacobian_determinant, shape_function_derivatives, shape_functions, CORNERS,
    GAUSS_2X2, GAUSS_ABSCISSA, GAUSS_LINE_2, JACOBIAN_TOLERANCE,
};
pub use system::{BodyRef, MassMatrix, SystemMatrices};

#[cfg(test)]
mod tests;
