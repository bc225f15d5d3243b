//! Labeled abstract triangulations: a [`Topology`] plus [`Labels`] (positions and weights).
//!
//! The connectivity is data, not derived from positions: once a vertex moves, triangles may be
//! inverted or overlap, and every energy is still defined ([SPEC §1](crate::docs::spec)).
//!
//! ```
//! use hotmesh::mesh::{LabeledMesh, VertexId};
//! // Two triangles sharing the edge 1–2; the connectivity is data, the labels move freely.
//! let mesh = LabeledMesh::from_arrays(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]], None, &[[0, 1, 2], [1, 3, 2]])?;
//! assert_eq!(mesh.topology.boundary_edges().count(), 4);
//! let folded = mesh.with_moves(&[(VertexId::new(3), [0.2, 0.2], 0.0)]).expect("finite labels");
//! assert!(folded.doubled_signed_area(hotmesh::mesh::TriangleId::new(1)) < 0.0); // inverted, still a mesh
//! # Ok::<(), hotmesh::mesh::MeshError>(())
//! ```

mod corners;
mod hilbert;
mod ids;
mod kernel;
mod orientation;
mod patch;
pub(crate) mod topology;

pub use hilbert::{hilbert_keys, hilbert_order};
pub use ids::{EdgeId, TriangleId, VertexId};
pub use kernel::{kernel_polygon, KernelPolygon};
pub use orientation::OrientationReport;
pub use patch::Patch;
pub(crate) use corners::Corners;
pub use topology::{edge_endpoints, EdgeSide, Topology, MAX_TRIANGLES};

/// Triangles in a canonical form: each from its smallest vertex (the orientation kept), the
/// list sorted. Two triangulations of the same labels are the same iff their canonical forms
/// are equal, whatever order and rotation each lists its triangles in.
pub fn canonical_triangles(triangles: impl IntoIterator<Item = [usize; 3]>) -> Vec<[usize; 3]> {
    let mut v: Vec<[usize; 3]> = triangles
        .into_iter()
        .map(|t| {
            let m = (0..3).min_by_key(|&i| t[i]).unwrap_or(0);
            [t[m], t[(m + 1) % 3], t[(m + 2) % 3]]
        })
        .collect();
    v.sort_unstable();
    v
}

use std::sync::Arc;

/// Why a mesh is not a valid labeled abstract triangulation.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MeshError {
    /// A triangle names a vertex the mesh does not have.
    #[error("triangle {triangle}: vertex index {index} (slot {slot}) is out of range; the mesh has {n_vertices} vertices")]
    IndexOutOfRange {
        /// The triangle.
        triangle: usize,
        /// Which of its three corners (0, 1, 2).
        slot: usize,
        /// The index given.
        index: usize,
        /// The number of vertices.
        n_vertices: usize,
    },
    /// A triangle with a vertex twice.
    #[error("triangle {triangle} repeats a vertex: {vertices:?}")]
    RepeatedVertex {
        /// The triangle.
        triangle: usize,
        /// Its vertices.
        vertices: [usize; 3],
    },
    /// An edge of three or more triangles.
    #[error("edge {edge:?} is shared by more than two triangles (at least {triangles:?})")]
    NonManifoldEdge {
        /// The edge's vertices.
        edge: [usize; 2],
        /// Three triangles on it.
        triangles: [usize; 3],
    },
    /// A triangle listed twice.
    #[error("triangle {triangle} repeats triangle {first} (the same three vertices)")]
    DuplicateTriangle {
        /// The repeat.
        triangle: usize,
        /// The first listing.
        first: usize,
    },
    /// Two fans of triangles that meet only at a vertex.
    #[error("vertex {vertex} is a bow-tie: triangles {triangles:?} meet only there (its neighbourhood is not a disk)")]
    BowTie {
        /// The vertex.
        vertex: usize,
        /// A triangle of each fan.
        triangles: [usize; 2],
    },
    /// Labels whose count is not the number of vertices.
    #[error("{what} has {got} entries, expected {expected} (one per vertex)")]
    LabelCount {
        /// "points" or "weights".
        what: &'static str,
        /// Their number.
        got: usize,
        /// The number of vertices.
        expected: usize,
    },
    /// A coordinate or weight that is NaN or infinite.
    #[error("vertex {vertex}: {what} is not finite ({value})")]
    NotFinite {
        /// The vertex.
        vertex: usize,
        /// "a coordinate" or "the weight".
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// A triangle of zero area where the operation needs a positive one.
    #[error("triangle {triangle} has zero area")]
    ZeroArea {
        /// The triangle.
        triangle: usize,
    },
    /// More triangles than a topology holds ([`MAX_TRIANGLES`]).
    #[error("{count} triangles: more than the {limit} a mesh can hold")]
    TooManyTriangles {
        /// The number given.
        count: usize,
        /// [`MAX_TRIANGLES`].
        limit: usize,
    },
    /// No orientation of the triangles agrees across every edge.
    #[error("the triangles cannot be oriented consistently (a Möbius-like strip around triangle {triangle})")]
    NonOrientable {
        /// A triangle on the strip.
        triangle: usize,
    },
}

/// Positions and weights, one per vertex.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Labels {
    /// The position of each vertex.
    pub points: Vec<[f64; 2]>,
    /// The weight of each vertex (the squared radius of its power circle; 0: Delaunay/Voronoi).
    pub weights: Vec<f64>,
}

impl Labels {
    /// Validates that the two lists have the same length and hold finite numbers.
    pub fn new(points: Vec<[f64; 2]>, weights: Vec<f64>) -> Result<Self, MeshError> {
        if weights.len() != points.len() {
            return Err(MeshError::LabelCount {
                what: "weights",
                got: weights.len(),
                expected: points.len(),
            });
        }
        for (v, p) in points.iter().enumerate() {
            for &value in p {
                if !value.is_finite() {
                    return Err(MeshError::NotFinite {
                        vertex: v,
                        what: "a coordinate",
                        value,
                    });
                }
            }
        }
        for (v, &value) in weights.iter().enumerate() {
            if !value.is_finite() {
                return Err(MeshError::NotFinite {
                    vertex: v,
                    what: "the weight",
                    value,
                });
            }
        }
        Ok(Labels { points, weights })
    }
    /// All weights zero (the Delaunay case).
    pub fn unweighted(points: Vec<[f64; 2]>) -> Self {
        let n = points.len();
        Labels {
            points,
            weights: vec![0.0; n],
        }
    }
    /// The number of vertices labeled.
    pub fn len(&self) -> usize {
        self.points.len()
    }
    /// Whether no vertex is labeled.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
}

/// A labeled abstract triangulation `M = (points, weights, triangles)`.
///
/// The topology sits behind an `Arc`: moving vertices or changing weights (what sweeps and the
/// optimizer do) clones only the labels.
#[derive(Clone, PartialEq)]
pub struct LabeledMesh {
    /// The abstract triangulation, shared between labelings (an optimizer's trial points share
    /// their mesh's).
    pub topology: Arc<Topology>,
    /// Positions and weights.
    pub labels: Labels,
}

/// What a mesh is: its points, weights and triangles (not the topology's internal edge and
/// adjacency tables, which made a 3-vertex proptest failure 135 lines long).
impl std::fmt::Debug for LabeledMesh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let triangles: Vec<[usize; 3]> = self.topology.triangles().iter().map(|t| t.map(|v| v.index())).collect();
        f.debug_struct("LabeledMesh")
            .field("points", &self.labels.points)
            .field("weights", &self.labels.weights)
            .field("triangles", &triangles)
            .finish()
    }
}

impl LabeledMesh {
    /// A mesh of `topology` labeled by `labels` (one label per vertex, or [`MeshError::LabelCount`]).
    pub fn new(topology: Topology, labels: Labels) -> Result<Self, MeshError> {
        Self::with_shared_topology(Arc::new(topology), labels)
    }

    /// [`LabeledMesh::new`] on a topology already shared (no copy of it).
    pub fn with_shared_topology(
        topology: Arc<Topology>,
        labels: Labels,
    ) -> Result<Self, MeshError> {
        if labels.len() != topology.n_vertices() {
            return Err(MeshError::LabelCount {
                what: "points",
                got: labels.len(),
                expected: topology.n_vertices(),
            });
        }
        Ok(LabeledMesh { topology, labels })
    }

    /// From bare arrays, as tests and examples write meshes.
    pub fn from_arrays(
        points: &[[f64; 2]],
        weights: Option<&[f64]>,
        triangles: &[[usize; 3]],
    ) -> Result<Self, MeshError> {
        let weights = weights.map_or_else(|| vec![0.0; points.len()], <[f64]>::to_vec);
        let labels = Labels::new(points.to_vec(), weights)?;
        let topology = Topology::from_indices(points.len(), triangles)?;
        Self::new(topology, labels)
    }

    /// The number of vertices (unreferenced ones included).
    pub fn n_vertices(&self) -> usize {
        self.topology.n_vertices()
    }
    /// The number of triangles.
    pub fn n_triangles(&self) -> usize {
        self.topology.n_triangles()
    }
    /// Vertex `v`'s position.
    pub fn point(&self, v: VertexId) -> [f64; 2] {
        self.labels.points[v.index()]
    }
    /// Vertex `v`'s weight.
    pub fn weight(&self, v: VertexId) -> f64 {
        self.labels.weights[v.index()]
    }
    /// Twice the signed area of triangle `t` (positive when counter-clockwise), in f64.
    pub fn doubled_signed_area(&self, t: TriangleId) -> f64 {
        let [a, b, c] = self.topology.triangle(t).map(|v| self.point(v));
        (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    }
    /// Triangles whose area is exactly zero (exact orientation test).
    pub fn zero_area_triangles(&self) -> Vec<TriangleId> {
        self.topology
            .triangle_ids()
            .filter(|&t| orientation::exact_orientation(self, t) == std::cmp::Ordering::Equal)
            .collect()
    }
    /// Fails with [`MeshError::ZeroArea`] on the first zero-area triangle.
    pub fn require_nondegenerate(&self) -> Result<(), MeshError> {
        match self.zero_area_triangles().first() {
            Some(t) => Err(MeshError::ZeroArea {
                triangle: t.index(),
            }),
            None => Ok(()),
        }
    }
    /// The same mesh with new labels for some vertices, sharing the topology: each move sets a
    /// vertex's position and weight. Validated as [`Labels::new`] validates (a non-finite
    /// number is an error, not a silent zero in exact arithmetic), and an index past the last
    /// vertex is an error.
    pub fn with_moves(&self, moves: &[(VertexId, [f64; 2], f64)]) -> Result<Self, MeshError> {
        let mut labels = self.labels.clone();
        for &(v, p, w) in moves {
            let n = labels.points.len();
            if v.index() >= n {
                return Err(MeshError::LabelCount { what: "moved vertex index", got: v.index(), expected: n });
            }
            labels.points[v.index()] = p;
            labels.weights[v.index()] = w;
        }
        let labels = Labels::new(labels.points, labels.weights)?;
        Ok(LabeledMesh { topology: self.topology.clone(), labels })
    }
    /// The same mesh with vertex `v` moved to `p`, sharing the topology.
    pub fn with_vertex_moved(&self, v: VertexId, p: [f64; 2]) -> Self {
        let mut m = self.clone();
        m.labels.points[v.index()] = p;
        m
    }
    /// Reorients the triangles consistently (adjacent triangles traverse their common edge in
    /// opposite directions), then per connected component so that most of the signed area is
    /// counter-clockwise. Reports which triangles were flipped and which remain inverted.
    pub fn normalize_orientation(&mut self) -> Result<OrientationReport, MeshError> {
        orientation::normalize(self)
    }
    /// The star of vertex `v`: its triangles and its link, in order.
    pub fn patch(&self, v: VertexId) -> Patch {
        Patch::of(self, v)
    }
}

/// A mesh in JSON (or any serde format) as the mesh file format writes it: `points`,
/// `weights`, `triangles` (0-based). Reading validates as [`LabeledMesh::from_arrays`] does.
#[derive(serde::Serialize, serde::Deserialize)]
struct MeshArrays {
    points: Vec<[f64; 2]>,
    weights: Vec<f64>,
    triangles: Vec<[usize; 3]>,
}

impl serde::Serialize for LabeledMesh {
    fn serialize<Ser: serde::Serializer>(&self, serializer: Ser) -> Result<Ser::Ok, Ser::Error> {
        MeshArrays {
            points: self.labels.points.clone(),
            weights: self.labels.weights.clone(),
            triangles: self.topology.triangles().iter().map(|t| t.map(VertexId::index)).collect(),
        }
        .serialize(serializer)
    }
}

impl<'de> serde::Deserialize<'de> for LabeledMesh {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let a = MeshArrays::deserialize(deserializer)?;
        LabeledMesh::from_arrays(&a.points, Some(&a.weights), &a.triangles).map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn serde_round_trips_and_validates() {
        let m = crate::testmeshes::fig51();
        let json = serde_json::to_string(&m).unwrap();
        let back: LabeledMesh = serde_json::from_str(&json).unwrap();
        assert_eq!(back, m);
        let bad = r#"{"points": [[0, 0], [1, 0], [0, 1]], "weights": [0, 0, 0], "triangles": [[0, 1, 5]]}"#;
        assert!(serde_json::from_str::<LabeledMesh>(bad).is_err());
    }

    #[test]
    fn bulk_moves_validate() {
        let m = crate::testmeshes::fig51();
        let moved = m.with_moves(&[(VertexId(0), [0.5, 0.25], 1.0), (VertexId(1), [2.0, 0.0], 0.0)]).unwrap();
        assert_eq!(moved.labels.points[0], [0.5, 0.25]);
        assert_eq!(moved.labels.weights[0], 1.0);
        assert!(Arc::ptr_eq(&moved.topology, &m.topology));
        assert!(m.with_moves(&[(VertexId(0), [f64::NAN, 0.0], 0.0)]).is_err());
        assert!(m.with_moves(&[(VertexId(99), [0.0, 0.0], 0.0)]).is_err());
    }

    #[test]
    fn validation_names_the_fault() {
        let p = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
        assert!(matches!(
            LabeledMesh::from_arrays(&p, None, &[[0, 1, 7]]),
            Err(MeshError::IndexOutOfRange { index: 7, .. })
        ));
        assert!(matches!(
            LabeledMesh::from_arrays(&p, None, &[[0, 1, 1]]),
            Err(MeshError::RepeatedVertex { triangle: 0, .. })
        ));
        // The same triangle twice (here reversed) is a duplicate, caught before manifoldness.
        assert!(matches!(
            LabeledMesh::from_arrays(&p, None, &[[0, 1, 2], [0, 1, 3], [1, 0, 2]]),
            Err(MeshError::DuplicateTriangle { triangle: 2, first: 0 })
        ));
        let p5 = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, -1.0], [1.0, 1.0]];
        assert!(matches!(
            LabeledMesh::from_arrays(&p5, None, &[[0, 1, 2], [1, 0, 3], [0, 1, 4]]),
            Err(MeshError::NonManifoldEdge { edge: [0, 1], .. })
        ));
        assert!(matches!(
            LabeledMesh::from_arrays(&p, Some(&[0.0]), &[[0, 1, 2]]),
            Err(MeshError::LabelCount { .. })
        ));
        let bad = [[0.0, f64::NAN], [1.0, 0.0], [0.0, 1.0]];
        assert!(matches!(
            LabeledMesh::from_arrays(&bad, None, &[[0, 1, 2]]),
            Err(MeshError::NotFinite { vertex: 0, .. })
        ));
        let flat = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]];
        let m = LabeledMesh::from_arrays(&flat, None, &[[0, 1, 2]]).unwrap();
        assert_eq!(
            m.require_nondegenerate(),
            Err(MeshError::ZeroArea { triangle: 0 })
        );
    }

    #[test]
    fn edges_and_boundary_of_a_square() {
        let p = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let m = LabeledMesh::from_arrays(&p, None, &[[0, 1, 2], [0, 2, 3]]).unwrap();
        assert_eq!(m.topology.n_edges(), 5);
        assert_eq!(m.topology.boundary_edges().count(), 4);
        assert_eq!(m.topology.euler_characteristic(), 1);
        let t0 = TriangleId(0);
        // Edge 1 of [0,1,2] is (2,0), shared with triangle 1.
        let twin = m.topology.twin(t0, 1).unwrap();
        assert_eq!(twin.triangle, TriangleId(1));
        assert!(m.topology.twin(t0, 0).is_none());
    }
}
