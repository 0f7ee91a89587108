//! Finite-element meshes (filled in by the finite-element core work).

/// Errors from mesh construction and queries.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MeshError {}
