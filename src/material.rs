//! Materials (filled in by the finite-element core work).

/// Errors from material construction.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MaterialError {}
