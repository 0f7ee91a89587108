//! # contact2d
//!
//! Dynamic analysis of two-dimensional frictional contact between elastic
//! bodies: bilinear finite elements in space, the Kim–Kwak quadratic-in-time
//! integrator, and one linear complementarity problem (LCP) per time step
//! that decides, for every contact pair, whether it is open, sticking or
//! slipping (J. O. Kim and B. M. Kwak, *Computers & Structures*, 1996).
//!
//! The crate is organised as a pipeline of small modules, each with one job:
//!
//! | module | job |
//! |---|---|
//! | [`element`] | the Q4 reference element: shape functions, Jacobian, Gauss rules, validity check |
//! | [`mesh`] | nodes, bilinear quadrilaterals, generators, node sets |
//! | [`material`] | linear elastic isotropic material (plane stress / strain) |
//! | [`assembly`] | element matrices and global sparse `K`, `M`, loads, DOF map |
//! | [`contact`] | contact pairs, obstacles, the rows of `Dn`, `Dt` and the gaps |
//! | [`lcp`] | linear complementarity problems: Lemke, projected Gauss–Seidel, the frictional contact LCP |
//! | [`integrator`] | the Kim–Kwak scheme with the impact correction |
//! | [`problem`] | the builder and the running [`Simulation`](problem::Simulation) |
//! | [`output`] | CSV time histories and VTK series for ParaView |
//! | [`paper`] | the paper's three benchmark problems, exactly as specified |
//! | [`reference`](mod@reference) | exact one-dimensional solutions (bars in unilateral contact) |
//!
//! Equation numbers in the documentation, "(eq. N)", refer to the paper;
//! the corrected formulation lives in `docs/theory.md`.

#![deny(missing_docs)]
// Finite-element and LCP code is index arithmetic on several arrays at once
// (entry `2a + i` of an element matrix couples to `2b + j`; row `i` of a
// tableau against column `j` of the basis). Explicit index loops say that
// more plainly than zipped iterator chains, so the lint is off crate-wide
// rather than in each such file.
#![allow(clippy::needless_range_loop)]

pub mod assembly;
pub mod contact;
pub mod element;
pub mod error;
pub mod integrator;
mod kernels;
pub mod lcp;
mod linalg;
pub mod material;
pub mod mesh;
pub mod output;
pub mod paper;
pub mod problem;
pub mod reference;

pub use error::Error;
pub use linalg::FactorizationError;

/// The names most programs need.
pub mod prelude {
    pub use crate::assembly::MassMatrix;
    pub use crate::contact::{BodyId, Friction, Obstacle, PairStatus};
    pub use crate::integrator::{Factorization, ImpactCorrection, KimKwak};
    pub use crate::lcp::{LcpSolver, Lemke, Pgs};
    pub use crate::material::{Isotropic, Material};
    pub use crate::mesh::{Edge, Mesh};
    pub use crate::problem::{
        Body, DynamicContactProblem, Energies, Load, Motion, Simulation, TimeFunction,
    };
    pub use crate::Error;
}

/// The README's Rust example, compiled and run as a doctest so that it
/// stays true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
