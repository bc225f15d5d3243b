//! Per-triangle geometry (weighted circumcenter, `d`, `h`, area), generic over the scalar (the
//! kernel of a vertex in a mesh is [`crate::mesh::kernel_polygon`]).
//!
//! ```
//! use hotmesh::geometry::triangle_geometry;
//! use hotmesh::scalar::{Exact, Scalar};
//! // The unit right triangle, weights 0: the circumcenter is the hypotenuse's midpoint, exactly.
//! let x = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]].map(|p| p.map(Exact::from_f64));
//! let g = triangle_geometry(&x, &[0.0; 3].map(Exact::from_f64))?;
//! assert_eq!(g.circumcenter, [Exact::ratio(1, 2), Exact::ratio(1, 2)]);
//! # Ok::<(), hotmesh::geometry::ZeroArea>(())
//! ```

pub mod grid;
mod triangle;

pub use triangle::{cross, triangle_geometry, EdgeData, TriangleGeometry, ZeroArea};
