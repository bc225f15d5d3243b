//! What a loaded mesh is, as plain serializable data: its counts and degeneracies
//! ([`MeshInfo`], `hotmesh info`), and the provenance every JSON output records
//! ([`InputProvenance`]).

use super::{Format, Loaded};
use serde::Serialize;

/// Counts, boundary, orientation and degeneracies of a loaded mesh.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MeshInfo {
    pub input: String,
    pub format: Format,
    pub vertices: usize,
    pub triangles: usize,
    pub edges: usize,
    pub boundary_edges: usize,
    pub euler_characteristic: i64,
    /// Connected components of the orientation (one per piece of the mesh).
    pub orientation_components: usize,
    /// Triangles whose vertex order was reversed on load, to counter-clockwise.
    pub flipped_on_load: usize,
    /// Triangles clockwise after normalization (inverted relative to their component).
    pub inverted_triangles: Vec<usize>,
    pub zero_area_triangles: Vec<usize>,
    pub unreferenced_vertices: Vec<usize>,
    pub weights: WeightRange,
}

/// The range of the weights (`min > max` for a mesh with no vertex).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WeightRange {
    pub min: f64,
    pub max: f64,
    pub all_zero: bool,
}

/// What produced an output from this input: recorded in every JSON object the CLI writes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InputProvenance {
    pub hotmesh_version: &'static str,
    pub input: String,
    pub orientation: OrientationCounts,
}

/// How many triangles load flipped, found inverted, found of zero area.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OrientationCounts {
    pub flipped: usize,
    pub inverted: usize,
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
