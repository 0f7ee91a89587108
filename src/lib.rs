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
//! | [`mesh`] | nodes, bilinear quadrilaterals, generators, node sets |
//! | [`material`] | linear elastic isotropic material (plane stress / strain) |
//! | [`assembly`] | element matrices and global sparse `K`, `M`, loads, DOF map |
//! | [`reference`] | exact one-dimensional solutions (bars in unilateral contact) |
//! | [`lcp`] | linear complementarity problems: Lemke, projected Gauss–Seidel, the frictional contact LCP |
//!
//! Equation numbers in the documentation, "(eq. N)", refer to the paper;
//! the corrected formulation lives in `docs/theory.md`.

pub mod assembly;
pub mod error;
pub mod lcp;
pub mod material;
pub mod mesh;
pub mod reference;

pub use error::Error;
