//! What a loaded mesh is, as plain serializable data: its counts and degeneracies
//! ([`MeshInfo`], `hotmesh info`), and the provenance every JSON output records
//! ([`InputProvenance`]).

use super::{Format, Loaded};
use serde::Serialize;

/// Counts, boundary, orientation and degeneracies of a loaded mesh.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MeshInfo {
    /// The path the mesh was read from.
    pub input: String,
    /// Its format.
    pub format: Format,
    /// Vertices (unreferenced ones included).
    pub vertices: usize,
    /// Triangles.
    pub triangles: usize,
    /// Edges.
    pub edges: usize,
    /// Edges of one triangle.
    pub boundary_edges: usize,
    /// `V − E + F` over the referenced vertices (1 for a disk).
    pub euler_characteristic: i64,
    /// Connected components of the orientation (one per piece of the mesh).
    pub orientation_components: usize,
    /// Triangles whose vertex order was reversed on load, to counter-clockwise.
    pub flipped_on_load: usize,
    /// Triangles clockwise after normalization (inverted relative to their component).
    pub inverted_triangles: Vec<usize>,
    /// Triangles of zero area (exactly, by orientation predicates).
    pub zero_area_triangles: Vec<usize>,
    /// Vertices no triangle uses.
    pub unreferenced_vertices: Vec<usize>,
    /// The range of the weights.
    pub weights: WeightRange,
}

/// The range of the weights (`min > max` for a mesh with no vertex).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WeightRange {
    /// The smallest weight.
    pub min: f64,
    /// The largest.
    pub max: f64,
    /// Whether every weight is 0 (a Delaunay mesh's labels).
    pub all_zero: bool,
}

/// What produced an output from this input: recorded in every JSON object the CLI writes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InputProvenance {
    /// The version of the program that wrote the output.
    pub hotmesh_version: &'static str,
    /// The input's path.
    pub input: String,
    /// What loading did to the orientation.
    pub orientation: OrientationCounts,
}

/// How many triangles load flipped, found inverted, found of zero area.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OrientationCounts {
    /// Triangles reversed to counter-clockwise on load.
    pub flipped: usize,
    /// Triangles inverted relative to their component.
    pub inverted: usize,
    /// Triangles of zero area.
    pub degenerate: usize,
}

impl Loaded {
    /// The mesh's counts and degeneracies.
    pub fn info(&self) -> MeshInfo {
        let m = &self.mesh;
        let topo = &m.topology;
        let weights = &m.labels.weights;
        let (min, max) = weights.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &w| (a.min(w), b.max(w)));
        let indices = |ts: &[crate::mesh::TriangleId]| ts.iter().map(|t| t.index()).collect();
        MeshInfo {
            input: self.source.clone(),
            format: self.format,
            vertices: m.n_vertices(),
            triangles: m.n_triangles(),
            edges: topo.n_edges(),
            boundary_edges: topo.boundary_edges().count(),
            euler_characteristic: topo.euler_characteristic(),
            orientation_components: self.orientation.components,
            flipped_on_load: self.orientation.flipped.len(),
            inverted_triangles: indices(&self.orientation.inverted),
            zero_area_triangles: indices(&self.orientation.degenerate),
            unreferenced_vertices: topo.unreferenced_vertices().iter().map(|v| v.index()).collect(),
            weights: WeightRange { min, max, all_zero: weights.iter().all(|&w| w == 0.0) },
        }
    }

    /// The provenance of outputs computed from this input.
    pub fn provenance(&self) -> InputProvenance {
        InputProvenance {
            hotmesh_version: env!("CARGO_PKG_VERSION"),
            input: self.source.clone(),
            orientation: OrientationCounts {
                flipped: self.orientation.flipped.len(),
                inverted: self.orientation.inverted.len(),
                degenerate: self.orientation.degenerate.len(),
            },
        }
    }
}
