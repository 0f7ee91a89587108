//! Code shared by the example programs.
//!
//! Each example that needs it declares `mod common;` and then uses, for
//! instance, `common::plot::line_chart` (figures) or
//! `common::model::output_root` (turning simulation states into figure data).

// This module is compiled once per example, and no single example uses every
// item in it, so the items an example leaves unused would each be reported
// as dead code in that example.
#![allow(dead_code)]

pub mod hertz;
pub mod model;
/// The figures, from the unpublished workspace member `figures/`
/// (`contact2d-figures`), so that the published crate ships no plotting
/// code and no font.
pub use contact2d_figures as plot;
