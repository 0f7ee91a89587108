//! The conventions of the dense workspaces shared by the two basis
//! representations: the "no position" marker of their index lists and the
//! growth of their square arrays.
//!
//! A leaf, so that the representations need not import the solver.

/// "No position": a variable that is not in a list.
pub(super) const NONE: usize = usize::MAX;

/// Grow a square workspace to `cap x cap` (never shrinks).
pub(super) fn grow_square(v: &mut Vec<f64>, cap: usize) {
    if v.len() < cap * cap {
        v.resize(cap * cap, 0.0);
    }
}
