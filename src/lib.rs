//! hotmesh: HOT-type energies of meshes for Discrete Exterior Calculus, in every precision.
//!
//! Data flows one way: `scalar → geometry → mesh → energy → gradient → optimize → study / CLI`.

pub mod barrier_search;
pub mod dec;
pub mod energy;
pub mod generate;
pub mod geometry;
pub mod grad;
pub mod io;
pub mod landscape;
pub mod mesh;
pub mod optimize;
pub mod plot;
pub mod predicates;
pub mod progress;
pub mod regular;
pub mod scalar;
pub mod study;
pub mod testmeshes;
pub mod transport;
