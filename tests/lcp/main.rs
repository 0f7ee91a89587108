//! Linear complementarity problems: Lemke's method, projected
//! Gauss-Seidel, the frictional contact LCP, and regression cases read from
//! `tests/data`.

mod frictional;
mod lemke;
mod pgs;
mod regressions;
mod support;
