//! Per-triangle geometry (weighted circumcenter, `d`, `h`, area), generic over the scalar (the
//! kernel of a vertex in a mesh is [`crate::mesh::kernel_polygon`]).

pub mod grid;
mod triangle;

pub use triangle::{cross, triangle_geometry, EdgeData, TriangleGeometry, ZeroArea};
