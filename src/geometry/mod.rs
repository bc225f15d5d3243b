//! Per-triangle geometry (weighted circumcenter, `d`, `h`, area) and the kernel of a vertex,
//! generic over the scalar.

mod kernel;
mod triangle;

pub use kernel::{kernel_polygon, KernelPolygon};
pub use triangle::{cross, triangle_geometry, EdgeData, TriangleGeometry, ZeroArea};
