//! Property-based fuzzing of the public API: every constructor that takes
//! user numbers, the Gmsh and LCP file readers, and whole problem
//! descriptions run for a few steps. The property is always the same: no
//! panic, and no non-finite result without an error (an `Ok` value is
//! usable: further calls on it neither panic nor produce NaN).
//!
//! Each property runs twice:
//! - a test with a small case count, in CI (the whole binary takes a few
//!   seconds in release);
//! - an `#[ignore]`d test `<name>_long` with the case count from the
//!   environment variable `FUZZ_CASES` (default 100,000):
//!
//! ```text
//! FUZZ_CASES=100000 cargo test --release --test fuzz -- --ignored
//! FUZZ_CASES=100000 cargo test --release --test fuzz problems_long -- --ignored
//! ```
//!
//! A failure is shrunk by proptest and printed with the minimal input; a
//! long run prints its seed and the command that replays it
//! (`FUZZ_SEED=<seed>`), and saves the report in
//! `target/tmp/fuzz-failures/`.
//! Input classes excluded because of a known defect being fixed elsewhere
//! say so in a comment where the strategy leaves them out.

#[macro_use]
mod support;

mod constructors;
mod gmsh;
mod lcp_reader;
mod problems;
mod statics;
