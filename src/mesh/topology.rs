//! Connectivity with no geometry: triangles, edges, and which triangles share each edge.

use super::ids::{EdgeId, TriangleId, VertexId};
use super::MeshError;
use std::collections::HashMap;

/// One side of an edge: the triangle and the local index (0, 1, 2) of the vertex opposite the
/// edge in it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EdgeSide {
    pub triangle: TriangleId,
    pub opposite: u8,
}

/// The topology of a triangulation. Built once, validated, and shared by every labeling.
///
/// Local convention: edge `k` of a triangle `[a, b, c]` is the one opposite its `k`-th vertex,
/// i.e. edge 0 = (b, c), edge 1 = (c, a), edge 2 = (a, b).
#[derive(Clone, Debug, PartialEq)]
pub struct Topology {
    n_vertices: usize,
    triangles: Vec<[VertexId; 3]>,
    /// `edges[e] = [i, j]` with `i < j`.
    edges: Vec<[VertexId; 2]>,
    /// `triangle_edges[t][k]`: the edge opposite local vertex `k`.
    triangle_edges: Vec<[EdgeId; 3]>,
    /// The one or two sides of each edge; the second is `None` on the boundary.
    edge_sides: Vec<[Option<EdgeSide>; 2]>,
}

/// The local vertex pair `(i, j)` of the edge opposite local vertex `k`, in the triangle's
/// cyclic order.
#[inline(always)]
pub const fn edge_endpoints(k: usize) -> (usize, usize) {
    ((k + 1) % 3, (k + 2) % 3)
}

impl Topology {
    /// Builds and validates: every index is below `n_vertices`, no triangle repeats a vertex, no
    /// triangle is listed twice (in either orientation: it would close a two-triangle "surface"
    /// and count its energy twice), and no edge has more than two triangles.
    pub fn new(n_vertices: usize, triangles: Vec<[VertexId; 3]>) -> Result<Self, MeshError> {
        let mut seen: HashMap<[VertexId; 3], usize> = HashMap::with_capacity(triangles.len());
        let mut edges = Vec::new();
        let mut edge_sides: Vec<[Option<EdgeSide>; 2]> = Vec::new();
        let mut triangle_edges = Vec::with_capacity(triangles.len());
        let mut index: HashMap<(VertexId, VertexId), EdgeId> =
            HashMap::with_capacity(triangles.len() * 2);
        for (t, tri) in triangles.iter().enumerate() {
            for (slot, v) in tri.iter().enumerate() {
                if v.index() >= n_vertices {
                    return Err(MeshError::IndexOutOfRange {
                        triangle: t,
                        slot,
                        index: v.index(),
                        n_vertices,
                    });
                }
            }
            if tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] {
                return Err(MeshError::RepeatedVertex {
                    triangle: t,
                    vertices: tri.map(|v| v.index()),
                });
            }
            let mut key = *tri;
            key.sort_unstable();
            if let Some(&first) = seen.get(&key) {
                return Err(MeshError::DuplicateTriangle { triangle: t, first });
            }
            seen.insert(key, t);
            let mut te = [EdgeId(0); 3];
            for (k, slot) in te.iter_mut().enumerate() {
                let (i, j) = edge_endpoints(k);
                let key = (tri[i].min(tri[j]), tri[i].max(tri[j]));
                let side = EdgeSide {
                    triangle: TriangleId::new(t),
                    opposite: k as u8,
                };
                let e = *index.entry(key).or_insert_with(|| {
                    edges.push([key.0, key.1]);
                    edge_sides.push([None, None]);
                    EdgeId::new(edges.len() - 1)
                });
                let sides = &mut edge_sides[e.index()];
                if sides[0].is_none() {
                    sides[0] = Some(side);
                } else if sides[1].is_none() {
                    sides[1] = Some(side);
                } else {
                    return Err(MeshError::NonManifoldEdge {
                        edge: [key.0.index(), key.1.index()],
                        triangles: [
                            sides[0].map_or(0, |s| s.triangle.index()),
                            sides[1].map_or(0, |s| s.triangle.index()),
                            t,
                        ],
                    });
                }
                *slot = e;
            }
            triangle_edges.push(te);
        }
        Ok(Topology {
            n_vertices,
            triangles,
            edges,
            triangle_edges,
            edge_sides,
        })
    }

    /// A vertex whose triangles form two or more fans that share only the vertex (a "bow-tie":
    /// its neighbourhood is not a disk or half-disk), with one triangle of two different fans.
    pub fn bowtie_vertex(&self) -> Option<(VertexId, [TriangleId; 2])> {
        // Union-find over corners (triangle, local vertex): a corner joins the corners of the
        // same vertex across the two edges of its triangle that meet there.
        let n = 3 * self.triangles.len();
        let mut parent: Vec<usize> = (0..n).collect();
        fn find(parent: &mut [usize], mut a: usize) -> usize {
            while parent[a] != a {
                parent[a] = parent[parent[a]];
                a = parent[a];
            }
            a
        }
        for (t, tri) in self.triangles.iter().enumerate() {
            for c in 0..3 {
                // The two edges at corner c are the ones opposite the other two corners.
                for k in [(c + 1) % 3, (c + 2) % 3] {
                    let Some(side) = self.twin(TriangleId::new(t), k) else { continue };
                    let other = self.triangles[side.triangle.index()];
                    let oc = other.iter().position(|&v| v == tri[c]).expect("a twin shares the edge's vertices");
                    let (a, b) = (find(&mut parent, 3 * t + c), find(&mut parent, 3 * side.triangle.index() + oc));
                    parent[a] = b;
                }
            }
        }
        let mut fan: Vec<Option<(usize, usize)>> = vec![None; self.n_vertices]; // (root, corner)
        for (t, tri) in self.triangles.iter().enumerate() {
            for c in 0..3 {
                let root = find(&mut parent, 3 * t + c);
                match fan[tri[c].index()] {
                    None => fan[tri[c].index()] = Some((root, t)),
                    Some((r, first)) if r != root => {
                        return Some((tri[c], [TriangleId::new(first), TriangleId::new(t)]))
                    }
                    Some(_) => {}
                }
            }
        }
        None
    }

    /// Convenience constructor from bare 0-based indices.
    pub fn from_indices(n_vertices: usize, triangles: &[[usize; 3]]) -> Result<Self, MeshError> {
        Self::new(
            n_vertices,
            triangles.iter().map(|t| t.map(VertexId::new)).collect(),
        )
    }

    pub fn n_vertices(&self) -> usize {
        self.n_vertices
    }
    pub fn n_triangles(&self) -> usize {
        self.triangles.len()
    }
    pub fn n_edges(&self) -> usize {
        self.edges.len()
    }
    pub fn triangles(&self) -> &[[VertexId; 3]] {
        &self.triangles
    }
    pub fn triangle(&self, t: TriangleId) -> [VertexId; 3] {
        self.triangles[t.index()]
    }
    pub fn edges(&self) -> &[[VertexId; 2]] {
        &self.edges
    }
    pub fn edge(&self, e: EdgeId) -> [VertexId; 2] {
        self.edges[e.index()]
    }
    pub fn triangle_edges(&self, t: TriangleId) -> [EdgeId; 3] {
        self.triangle_edges[t.index()]
    }
    pub fn edge_sides(&self, e: EdgeId) -> [Option<EdgeSide>; 2] {
        self.edge_sides[e.index()]
    }
    pub fn is_boundary_edge(&self, e: EdgeId) -> bool {
        self.edge_sides[e.index()][1].is_none()
    }
    /// The other side of edge `k` of triangle `t`, if the edge is interior.
    pub fn twin(&self, t: TriangleId, k: usize) -> Option<EdgeSide> {
        let e = self.triangle_edges[t.index()][k];
        let [a, b] = self.edge_sides[e.index()];
        let a = a?;
        if a.triangle == t && a.opposite as usize == k {
            b
        } else {
            Some(a)
        }
    }
    pub fn triangle_ids(&self) -> impl Iterator<Item = TriangleId> + '_ {
        (0..self.triangles.len()).map(TriangleId::new)
    }
    pub fn edge_ids(&self) -> impl Iterator<Item = EdgeId> + '_ {
        (0..self.edges.len()).map(EdgeId::new)
    }
    pub fn boundary_edges(&self) -> impl Iterator<Item = EdgeId> + '_ {
        self.edge_ids().filter(|&e| self.is_boundary_edge(e))
    }
    /// `mask[v]`: whether vertex `v` is on a boundary edge.
    pub fn boundary_vertex_mask(&self) -> Vec<bool> {
        let mut mask = vec![false; self.n_vertices];
        for e in self.boundary_edges() {
            for v in self.edge(e) {
                mask[v.index()] = true;
            }
        }
        mask
    }
    /// Each boundary edge as its vertex pair, in the orientation of the triangle that has it
    /// (so the domain lies to the left): the constraints of the mesh's domain.
    pub fn boundary_vertex_pairs(&self) -> Vec<[usize; 2]> {
        self.boundary_edges()
            .filter_map(|e| {
                let s = self.edge_sides(e)[0]?;
                let tri = self.triangle(s.triangle);
                let k = s.opposite as usize;
                Some([tri[(k + 1) % 3].index(), tri[(k + 2) % 3].index()])
            })
            .collect()
    }
    /// Vertices that no triangle uses.
    pub fn unreferenced_vertices(&self) -> Vec<VertexId> {
        let mut used = vec![false; self.n_vertices];
        for t in &self.triangles {
            for v in t {
                used[v.index()] = true;
            }
        }
        (0..self.n_vertices)
            .filter(|&v| !used[v])
            .map(VertexId::new)
            .collect()
    }
    /// `V - E + F` over the referenced vertices.
    pub fn euler_characteristic(&self) -> i64 {
        let v = (self.n_vertices - self.unreferenced_vertices().len()) as i64;
        v - self.edges.len() as i64 + self.triangles.len() as i64
    }
    /// The triangles incident to `v`, with `v`'s local index in each.
    pub fn vertex_triangles(&self, v: VertexId) -> Vec<(TriangleId, usize)> {
        self.triangles
            .iter()
            .enumerate()
            .filter_map(|(t, tri)| {
                tri.iter()
                    .position(|&x| x == v)
                    .map(|k| (TriangleId::new(t), k))
            })
            .collect()
    }
    /// Builds from triangles whose adjacency is already known, without hashing: the fast path
    /// for triangulation code that maintains neighbours itself. `neighbors[t][k]` is the
    /// triangle across edge `k` of `t` with the local index of its vertex opposite that edge,
    /// or `None` on the boundary. The caller guarantees validity and symmetry. Edge numbering
    /// and sides come out exactly as [`Topology::new`] would produce them.
    pub(crate) fn from_adjacency_unchecked(
        n_vertices: usize,
        triangles: Vec<[VertexId; 3]>,
        neighbors: &[[Option<(u32, u8)>; 3]],
    ) -> Self {
        let nt = triangles.len();
        let mut edges = Vec::with_capacity(nt * 3 / 2 + 2);
        let mut edge_sides = Vec::with_capacity(nt * 3 / 2 + 2);
        let mut triangle_edges = vec![[EdgeId(u32::MAX); 3]; nt];
        for t in 0..nt {
            for k in 0..3 {
                if triangle_edges[t][k].0 != u32::MAX {
                    continue;
                }
                let (i, j) = edge_endpoints(k);
                let (a, b) = (triangles[t][i], triangles[t][j]);
                let e = EdgeId::new(edges.len());
                edges.push([a.min(b), a.max(b)]);
                let first = EdgeSide { triangle: TriangleId::new(t), opposite: k as u8 };
                let second = neighbors[t][k].map(|(nt, nk)| {
                    triangle_edges[nt as usize][nk as usize] = e;
                    EdgeSide { triangle: TriangleId(nt), opposite: nk }
                });
                edge_sides.push([Some(first), second]);
                triangle_edges[t][k] = e;
            }
        }
        Topology { n_vertices, triangles, edges, triangle_edges, edge_sides }
    }
    /// Reverses the orientation of triangle `t` (swaps its last two vertices) and rebuilds the
    /// local edge tables, which depend on the vertex order.
    pub(crate) fn with_flipped(&self, flip: &[bool]) -> Self {
        let tris = self
            .triangles
            .iter()
            .zip(flip)
            .map(|(t, &f)| if f { [t[0], t[2], t[1]] } else { *t })
            .collect();
        Topology::new(self.n_vertices, tris).expect("flipping preserves validity")
    }
}
