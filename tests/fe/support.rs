//! Helpers shared by the finite-element integration tests.
#![allow(dead_code)]

use contact2d::assembly::SystemMatrices;
use faer::linalg::solvers::Solve;
use faer::Side;

/// Solve `K_ff u_f = rhs` by sparse Cholesky (faer, AMD ordering).
pub fn solve_static(sys: &SystemMatrices, rhs: &[f64]) -> Vec<f64> {
    let llt = sys
        .stiffness()
        .sp_cholesky(Side::Lower)
        .expect("K_ff is positive definite");
    let mut x = faer::Mat::from_fn(rhs.len(), 1, |i, _| rhs[i]);
    llt.solve_in_place(x.as_mut());
    (0..rhs.len()).map(|i| x[(i, 0)]).collect()
}

/// Eigenvalues (ascending) of a dense symmetric 8x8 matrix.
pub fn eigenvalues8(k: &[[f64; 8]; 8]) -> Vec<f64> {
    faer::Mat::from_fn(8, 8, |i, j| k[i][j])
        .self_adjoint_eigenvalues(Side::Lower)
        .expect("eigenvalues converge")
}

/// Largest absolute entry.
pub fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// Area of a straight-edged quadrilateral (shoelace formula).
pub fn quad_area(p: &[[f64; 2]; 4]) -> f64 {
    0.5 * (0..4)
        .map(|a| {
            let b = (a + 1) % 4;
            p[a][0] * p[b][1] - p[b][0] * p[a][1]
        })
        .sum::<f64>()
}
