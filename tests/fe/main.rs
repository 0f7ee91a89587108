//! Finite elements: element properties (proptest), patch tests, the
//! cantilever's convergence, Gmsh import, locking and a rubber seal, and the errors of invalid meshes, materials,
//! elements, loads and degrees of freedom.

mod cantilever;
mod disk_drop;
mod gmsh;
mod invalid;
mod kind_statics;
mod kinds;
mod locking;
mod patch;
mod properties;
mod rubber;
mod support;
