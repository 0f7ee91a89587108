//! Linear complementarity problems (filled in by the LCP work).

/// Errors from LCP construction and solution.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LcpError {}
