//! The crate's guides, the Markdown files of `docs/` shown as rustdoc
//! pages, so that they read the same on docs.rs as in the repository.
//!
//! Each guide links to the others by reference-style links whose
//! definitions sit at the end of its file (relative paths, right on
//! GitHub); the definitions placed here before each file come first and so
//! win, turning those links into links between these pages and the figures
//! into absolute URLs of the repository's copies (the published crate does
//! not ship the PNG files).
//!
//! | page | what it is for |
//! |---|---|
//! | [`theory`] | the method with the paper's equation numbers: pairs and gaps, the Kim–Kwak integrator, the frictional LCP, the impact correction, the energy identities |
//! | [`validation`] | the paper's three examples, paper against contact2d, with figures and exact one-dimensional solutions |
//! | [`lcp`] | the complementarity solvers: Lemke with the lexicographic rule, projected Gauss–Seidel, tolerances, residual, warm starts, LCP files |
//! | [`finite_elements`] | the Q4 element, matrices and loads, the DOF map, prescribed displacements, and their verification |
//! | [`performance`] | benchmarks: assembly and factorization, LCP solvers, the cost of a contact step |
//!
//! The architecture (modules and data flow) is in the repository's
//! [`docs/architecture.md`](https://github.com/contact2d/contact2d/blob/main/docs/architecture.md).

/// Where the figures are published: the repository's `docs/figures/`.
macro_rules! figures {
    () => {
        "https://raw.githubusercontent.com/contact2d/contact2d/main/docs/figures/"
    };
}

/// Link definitions shared by every guide; they precede the file's own.
macro_rules! guide_links {
    () => {
        concat!(
            "[theory.md]: crate::docs::theory\n",
            "[validation.md]: crate::docs::validation\n",
            "[lcp.md]: crate::docs::lcp\n",
            "[finite-elements.md]: crate::docs::finite_elements\n",
            "[performance.md]: crate::docs::performance\n",
            "[performance.md#lcp-solvers]: crate::docs::performance#lcp-solvers\n",
            "[architecture.md]: https://github.com/contact2d/contact2d/blob/main/docs/architecture.md\n",
        )
    };
}

/// The figures of the validation page, by their paths relative to `docs/`.
macro_rules! figure_links {
    ($($name:literal),* $(,)?) => {
        concat!($("[figures/", $name, "]: ", figures!(), $name, "\n"),*)
    };
}

#[doc = guide_links!()]
#[doc = include_str!("../docs/theory.md")]
pub mod theory {}

#[doc = guide_links!()]
#[doc = figure_links!(
    "rods_contact_stress_undamped.png",
    "rods_contact_stress_damped.png",
    "rods_status_map_undamped.png",
    "plate_ux_A.png",
    "plate_uy_A.png",
    "plate_deformed_t0.05.png",
    "plate_snapshots_mu0.4.png",
    "round_normal_forces.png",
    "round_tangential_forces.png",
    "round_energies.png",
    "round_shapes.png",
)]
#[doc = include_str!("../docs/validation.md")]
pub mod validation {}

#[doc = guide_links!()]
#[doc = include_str!("../docs/lcp.md")]
pub mod lcp {}

#[doc = guide_links!()]
#[doc = include_str!("../docs/finite-elements.md")]
pub mod finite_elements {}

#[doc = guide_links!()]
#[doc = include_str!("../docs/performance.md")]
pub mod performance {}
