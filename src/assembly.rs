//! Assembly (filled in by the finite-element core work).

/// Errors from assembly.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AssemblyError {}
