//! Linear complementarity problems: Lemke's method, projected
//! Gauss-Seidel, the frictional contact LCP, and regression cases read from
//! `tests/data`.

mod continuation;
mod files;
mod frictional;
mod lemke;
mod messages;
mod pgs;
mod regressions;
mod siconos;
mod support;
