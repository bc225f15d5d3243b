//! Connectivity with no geometry: triangles, edges, and which triangles share each edge.

use super::ids::{EdgeId, TriangleId, VertexId};
use super::MeshError;
use std::collections::HashMap;

/// One side of an edge: the triangle and the local index (0, 1, 2) of the vertex opposite the
/// edge in it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EdgeSide {
    /// The triangle on this side.
    pub triangle: TriangleId,
    /// Its local vertex (0, 1, 2) opposite the edge.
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
    /// The one or two sides of each edge as half-edges; the second is [`NO_HALF_EDGE`] on the
    /// boundary. Packed, 8 bytes an edge instead of 16 for two `Option<EdgeSide>`.
    edge_sides: Vec<[HalfEdge; 2]>,
}

/// The local vertex pair `(i, j)` of the edge opposite local vertex `k`, in the triangle's
/// cyclic order.
#[inline(always)]
pub const fn edge_endpoints(k: usize) -> (usize, usize) {
    ((k + 1) % 3, (k + 2) % 3)
}

/// A half-edge, edge `k` of triangle `t`, packed as `4 t + k`: unpacked by a shift, not a
/// division. Triangles are numbered below [`MAX_TRIANGLES`] so that it fits a `u32`.
pub(crate) type HalfEdge = u32;

/// "No half-edge": the other side of a boundary edge.
pub(crate) const NO_HALF_EDGE: HalfEdge = u32::MAX;

/// The most triangles a topology holds (2³⁰, about a billion: a mesh that size needs far more
/// memory than the machines it runs on, and the packed [`HalfEdge`] needs the bits).
pub const MAX_TRIANGLES: usize = 1 << 30;

/// Edge `k` of triangle `t` as a [`HalfEdge`].
#[inline(always)]
pub(crate) fn half_edge(t: usize, k: usize) -> HalfEdge {
    ((t as u32) << 2) | k as u32
}

/// The [`EdgeSide`] of a half-edge.
#[inline(always)]
fn side_of(h: HalfEdge) -> EdgeSide {
    EdgeSide { triangle: TriangleId(h >> 2), opposite: (h & 3) as u8 }
}

/// The vertex pair `(smaller, larger)` of half-edge `h`.
#[inline(always)]
fn half_edge_key(triangles: &[[VertexId; 3]], h: HalfEdge) -> (u32, u32) {
    let tri = triangles[(h >> 2) as usize];
    let (i, j) = edge_endpoints((h & 3) as usize);
    (tri[i].0.min(tri[j].0), tri[i].0.max(tri[j].0))
}

/// Each half-edge's twin (the same edge in the neighbouring triangle, or [`NO_HALF_EDGE`] on
/// the boundary), found without hashing: the half-edges are bucketed by their smaller vertex
/// (a counting sort), and within a bucket, a handful of entries, those with the same larger
/// vertex pair up. `None` when the triangles are not a valid topology (an index out of range, a
/// repeated vertex, a triangle listed twice, an edge of three or more triangles): the hashing
/// construction then finds the first fault and names it.
///
/// A bucket holds half-edge numbers only (4 bytes each, not 8 with the larger vertex beside
/// them): at a million triangles fresh memory costs a page fault per 4 KiB, about as much as
/// the work done in it, and the larger vertex is read back from the triangle, which a
/// Hilbert-ordered mesh keeps near.
fn adjacency_by_buckets(n_vertices: usize, triangles: &[[VertexId; 3]]) -> Option<Vec<[HalfEdge; 3]>> {
    if triangles.len() >= MAX_TRIANGLES || n_vertices >= u32::MAX as usize {
        return None;
    }
    for tri in triangles {
        let [a, b, c] = tri.map(VertexId::index);
        if a.max(b).max(c) >= n_vertices || a == b || b == c || a == c {
            return None;
        }
    }
    // Counting sort, filled from each bucket's end: `end[v]` ends up at the start of v's
    // bucket, so one array serves as both.
    let mut end = vec![0u32; n_vertices + 1];
    for tri in triangles {
        for k in 0..3 {
            let (i, j) = edge_endpoints(k);
            end[tri[i].min(tri[j]).index()] += 1;
        }
    }
    let mut total = 0;
    for slot in end.iter_mut() {
        total += *slot;
        *slot = total;
    }
    let mut bucketed = vec![0 as HalfEdge; total as usize];
    for (t, tri) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (i, j) = edge_endpoints(k);
            let slot = &mut end[tri[i].min(tri[j]).index()];
            *slot -= 1;
            bucketed[*slot as usize] = half_edge(t, k);
        }
    }
    let mut twins = vec![[NO_HALF_EDGE; 3]; triangles.len()];
    let opposite = |h: HalfEdge| triangles[(h >> 2) as usize][(h & 3) as usize];
    let mut pair = |h0: HalfEdge, h1: HalfEdge| {
        // Two triangles on one edge with the same third vertex are one triangle listed twice.
        if opposite(h0) == opposite(h1) {
            return false;
        }
        twins[(h0 >> 2) as usize][(h0 & 3) as usize] = h1;
        twins[(h1 >> 2) as usize][(h1 & 3) as usize] = h0;
        true
    };
    let mut large: Vec<(u32, HalfEdge)> = Vec::new();
    for v in 0..n_vertices {
        let bucket = &bucketed[end[v] as usize..end[v + 1] as usize];
        // A bucket holds about six entries: pairing them by comparison beats sorting them.
        // A large one (a vertex of high degree) is sorted, so the work stays n log n.
        if bucket.len() > 16 {
            large.clear();
            large.extend(bucket.iter().map(|&h| (half_edge_key(triangles, h).1, h)));
            large.sort_unstable();
            for run in large.chunk_by(|a, b| a.0 == b.0) {
                match run {
                    [_] => {}
                    [a, b] if pair(a.1, b.1) => {}
                    _ => return None,
                }
            }
            continue;
        }
        let mut larger = [0u32; 16];
        for (w, &h) in larger.iter_mut().zip(bucket) {
            *w = half_edge_key(triangles, h).1;
        }
        let larger = &larger[..bucket.len()];
        for i in 0..bucket.len() {
            let w = larger[i];
            let mut partners = (i + 1..bucket.len()).filter(|&j| larger[j] == w);
            match (partners.next(), partners.next()) {
                (None, _) => {}
                // The partner, when it is not the second of a pair met already: an edge's
                // first entry sees every other entry of its edge.
                (Some(j), None) => {
                    if larger[..i].contains(&w) {
                        continue;
                    }
                    if !pair(bucket[i], bucket[j]) {
                        return None;
                    }
                }
                (Some(_), Some(_)) => return None,
            }
        }
    }
    Some(twins)
}

/// Whether the link edges of a vertex (at most 32) form one chain: grown from the first edge
/// at both of its ends, an edge at a time. Manifold edges give each link vertex at most two
/// link edges, so the chain grows one way at each end.
fn link_is_connected(link: &[[u32; 2]]) -> bool {
    let mut reached: u32 = 1;
    let all = if link.len() == 32 { u32::MAX } else { (1 << link.len()) - 1 };
    for start_end in [link[0][0], link[0][1]] {
        let mut end = start_end;
        while let Some(i) = (0..link.len()).find(|&i| reached & (1 << i) == 0 && link[i].contains(&end)) {
            reached |= 1 << i;
            end = if link[i][0] == end { link[i][1] } else { link[i][0] };
        }
    }
    reached == all
}

impl Topology {
    /// Builds and validates: every index is below `n_vertices`, no triangle repeats a vertex, no
    /// triangle is listed twice (in either orientation: it would close a two-triangle "surface"
    /// and count its energy twice), and no edge has more than two triangles.
    pub fn new(n_vertices: usize, triangles: Vec<[VertexId; 3]>) -> Result<Self, MeshError> {
        Self::new_or_return(n_vertices, triangles).map_err(|(e, _)| e)
    }

    /// [`Topology::new`], giving the triangles back with the error, for callers that name the
    /// fault in their own terms (a file's lines) and keep no second copy of the triangles.
    pub(crate) fn new_or_return(n_vertices: usize, triangles: Vec<[VertexId; 3]>) -> Result<Self, (MeshError, Vec<[VertexId; 3]>)> {
        match adjacency_by_buckets(n_vertices, &triangles) {
            Some(twins) => Ok(Self::from_adjacency_unchecked(n_vertices, triangles, twins)),
            None => match Self::new_by_hashing(n_vertices, &triangles) {
                Ok((edges, triangle_edges, edge_sides)) => Ok(Topology { n_vertices, triangles, edges, triangle_edges, edge_sides }),
                Err(e) => Err((e, triangles)),
            },
        }
    }

    /// [`Topology::new`]'s reference construction: one hash-map look-up per triangle and per
    /// half-edge, in triangle order, so that the first fault met is the one named. The bucketed
    /// construction gives the same topology on every valid input and defers to this one on the
    /// rest (`topology_construction_agrees` checks both claims).
    #[allow(clippy::type_complexity)]
    fn new_by_hashing(n_vertices: usize, triangles: &[[VertexId; 3]]) -> Result<(Vec<[VertexId; 2]>, Vec<[EdgeId; 3]>, Vec<[HalfEdge; 2]>), MeshError> {
        if triangles.len() >= MAX_TRIANGLES {
            return Err(MeshError::TooManyTriangles { count: triangles.len(), limit: MAX_TRIANGLES });
        }
        let mut seen: HashMap<[VertexId; 3], usize> = HashMap::with_capacity(triangles.len());
        let mut edges = Vec::new();
        let mut edge_sides: Vec<[HalfEdge; 2]> = Vec::new();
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
                let side = half_edge(t, k);
                let e = *index.entry(key).or_insert_with(|| {
                    edges.push([key.0, key.1]);
                    edge_sides.push([NO_HALF_EDGE, NO_HALF_EDGE]);
                    EdgeId::new(edges.len() - 1)
                });
                let sides = &mut edge_sides[e.index()];
                if sides[0] == NO_HALF_EDGE {
                    sides[0] = side;
                } else if sides[1] == NO_HALF_EDGE {
                    sides[1] = side;
                } else {
                    return Err(MeshError::NonManifoldEdge {
                        edge: [key.0.index(), key.1.index()],
                        triangles: [(sides[0] >> 2) as usize, (sides[1] >> 2) as usize, t],
                    });
                }
                *slot = e;
            }
            triangle_edges.push(te);
        }
        Ok((edges, triangle_edges, edge_sides))
    }

    /// A vertex whose triangles form two or more fans that share only the vertex (a "bow-tie":
    /// its neighbourhood is not a disk or half-disk), with one triangle of two different fans.
    pub fn bowtie_vertex(&self) -> Option<(VertexId, [TriangleId; 2])> {
        if self.every_vertex_has_one_fan() {
            None
        } else {
            self.bowtie_by_union_find()
        }
    }

    /// Whether every used vertex's triangles form one fan. Each triangle at a vertex `v`
    /// contributes an edge to `v`'s link (its other two vertices), and the triangles form one
    /// fan exactly when that link is connected. So the check buckets each vertex's link edges
    /// together (a counting sort by vertex, in triangle order) and looks at each bucket alone:
    /// no walk through the mesh, whose jumps cost a cache miss a step at a million triangles.
    /// When this says no, [`Topology::bowtie_by_union_find`] finds the two fans to name.
    fn every_vertex_has_one_fan(&self) -> bool {
        let corners = super::corners::Corners::new(self.n_vertices, &self.triangles);
        let mut link: Vec<[u32; 2]> = Vec::new();
        let mut ends: Vec<(u32, u32)> = Vec::new();
        let mut parent: Vec<u32> = Vec::new();
        (0..self.n_vertices).all(|v| {
            link.clear();
            link.extend(corners.of(v).map(|(t, c)| {
                let tri = self.triangles[t];
                [tri[(c + 1) % 3].0, tri[(c + 2) % 3].0]
            }));
            let link = &link[..];
            if link.len() <= 1 {
                return true;
            }
            if link.len() <= 32 {
                return link_is_connected(link);
            }
            // A vertex of high degree: union-find over the link's edges, joining those that share an end.
            ends.clear();
            ends.extend(link.iter().enumerate().flat_map(|(i, e)| [(e[0], i as u32), (e[1], i as u32)]));
            ends.sort_unstable();
            parent.clear();
            parent.extend(0..link.len() as u32);
            fn root(parent: &mut [u32], mut a: u32) -> u32 {
                while parent[a as usize] != a {
                    parent[a as usize] = parent[parent[a as usize] as usize];
                    a = parent[a as usize];
                }
                a
            }
            let mut components = link.len();
            for pair in ends.windows(2) {
                if pair[0].0 == pair[1].0 {
                    let (a, b) = (root(&mut parent, pair[0].1), root(&mut parent, pair[1].1));
                    if a != b {
                        parent[a as usize] = b;
                        components -= 1;
                    }
                }
            }
            components == 1
        })
    }

    /// [`Topology::bowtie_vertex`] by union-find over corners, which names the first vertex
    /// (in triangle order) with two fans and a triangle of each.
    fn bowtie_by_union_find(&self) -> Option<(VertexId, [TriangleId; 2])> {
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

    /// The number of vertices (unreferenced ones included).
    pub fn n_vertices(&self) -> usize {
        self.n_vertices
    }
    /// The number of triangles.
    pub fn n_triangles(&self) -> usize {
        self.triangles.len()
    }
    /// The number of edges.
    pub fn n_edges(&self) -> usize {
        self.edges.len()
    }
    /// Every triangle's vertices, counter-clockwise once the mesh is oriented.
    pub fn triangles(&self) -> &[[VertexId; 3]] {
        &self.triangles
    }
    /// Triangle `t`'s vertices.
    pub fn triangle(&self, t: TriangleId) -> [VertexId; 3] {
        self.triangles[t.index()]
    }
    /// Every edge's vertices, the smaller first, numbered in the order their first triangle
    /// lists them.
    pub fn edges(&self) -> &[[VertexId; 2]] {
        &self.edges
    }
    /// Edge `e`'s vertices.
    pub fn edge(&self, e: EdgeId) -> [VertexId; 2] {
        self.edges[e.index()]
    }
    /// Triangle `t`'s edges, edge `k` opposite its vertex `k`.
    pub fn triangle_edges(&self, t: TriangleId) -> [EdgeId; 3] {
        self.triangle_edges[t.index()]
    }
    /// Edge `e`'s one or two sides (the second `None` on the boundary).
    pub fn edge_sides(&self, e: EdgeId) -> [Option<EdgeSide>; 2] {
        self.edge_sides[e.index()].map(|h| (h != NO_HALF_EDGE).then(|| side_of(h)))
    }
    /// Whether edge `e` has one triangle only.
    pub fn is_boundary_edge(&self, e: EdgeId) -> bool {
        self.edge_sides[e.index()][1] == NO_HALF_EDGE
    }
    /// The other side of edge `k` of triangle `t`, if the edge is interior.
    pub fn twin(&self, t: TriangleId, k: usize) -> Option<EdgeSide> {
        let e = self.triangle_edges[t.index()][k];
        let [a, b] = self.edge_sides[e.index()];
        let other = if a == half_edge(t.index(), k) { b } else { a };
        (other != NO_HALF_EDGE).then(|| side_of(other))
    }
    /// Every triangle's id, in order.
    pub fn triangle_ids(&self) -> impl Iterator<Item = TriangleId> + '_ {
        (0..self.triangles.len()).map(TriangleId::new)
    }
    /// Every edge's id, in order.
    pub fn edge_ids(&self) -> impl Iterator<Item = EdgeId> + '_ {
        (0..self.edges.len()).map(EdgeId::new)
    }
    /// The boundary edges, in order.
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
    /// for triangulation code that maintains neighbours itself. `twins[t][k]` is the half-edge
    /// ([`half_edge`]) across edge `k` of `t`, or [`NO_HALF_EDGE`] on the boundary. The caller
    /// guarantees validity and symmetry. Edge numbering and sides come out exactly as
    /// [`Topology::new`] would produce them.
    pub(crate) fn from_adjacency_unchecked(n_vertices: usize, triangles: Vec<[VertexId; 3]>, mut twins: Vec<[HalfEdge; 3]>) -> Self {
        let nt = triangles.len();
        // The exact count, so that no array grows (and is copied) on the way: every interior
        // edge has two half-edges, every boundary edge one.
        let boundary = twins.iter().flatten().filter(|&&h| h == NO_HALF_EDGE).count();
        let n_edges = (3 * nt + boundary) / 2;
        let mut edges = Vec::with_capacity(n_edges);
        let mut edge_sides = Vec::with_capacity(n_edges);
        // Edges are numbered at their first half-edge in (triangle, slot) order. `twins`
        // turns into the triangles' edges in place (no second 12-byte-a-triangle array): a
        // half-edge whose twin comes first takes the edge already written at the twin.
        for t in 0..nt {
            for k in 0..3 {
                let (h, twin) = (half_edge(t, k), twins[t][k]);
                twins[t][k] = if twin < h {
                    twins[(twin >> 2) as usize][(twin & 3) as usize]
                } else {
                    let (i, j) = edge_endpoints(k);
                    let (a, b) = (triangles[t][i], triangles[t][j]);
                    edges.push([a.min(b), a.max(b)]);
                    edge_sides.push([h, twin]);
                    (edges.len() - 1) as u32
                };
            }
        }
        let triangle_edges = twins.into_iter().map(|te| te.map(EdgeId)).collect();
        Topology { n_vertices, triangles, edges, triangle_edges, edge_sides }
    }
    /// The topology after flips in place: the triangles in `slots` (sorted, distinct) become
    /// `triangle(t)`, and the other side of each of their edges is `across(t, k)` (triangle and
    /// local index, `None` on the boundary), consistent with every triangle not in `slots`.
    /// Flips keep the vertex, triangle and edge counts, so every array is updated in place in
    /// time proportional to `slots`, not rebuilt.
    ///
    /// An edge that survives keeps its number; the numbers of the edges that disappeared (the
    /// flipped diagonals) go to the new ones in the order of `slots`. So edges are numbered by
    /// history, not in the order [`Topology::new`] would give them: a loop that flips every
    /// iteration uses this, and makes the canonical topology once at the end.
    pub(crate) fn reconnect(
        &mut self,
        slots: &[usize],
        triangle: impl Fn(usize) -> [VertexId; 3],
        across: impl Fn(usize, usize) -> Option<(usize, usize)>,
    ) {
        let mut gone: Vec<EdgeId> = slots.iter().flat_map(|&t| self.triangle_edges[t]).collect();
        gone.sort_unstable();
        gone.dedup();
        // The old edges of the slots by their endpoints: each new edge with the same endpoints
        // is that edge.
        let mut by_ends: HashMap<[VertexId; 2], EdgeId> = gone.iter().map(|&e| (self.edges[e.index()], e)).collect();
        for &t in slots {
            self.triangles[t] = triangle(t);
        }
        let touched = |t: usize| slots.binary_search(&t).is_ok();
        let mut fresh = Vec::new();
        for &t in slots {
            for k in 0..3 {
                let (h, other) = (half_edge(t, k), across(t, k));
                let twin = other.map_or(NO_HALF_EDGE, |(u, j)| half_edge(u, j));
                // Each edge once, from its first side among the slots.
                if other.is_some_and(|(u, _)| touched(u)) && twin < h {
                    continue;
                }
                let (i, j) = edge_endpoints(k);
                let (a, b) = (self.triangles[t][i], self.triangles[t][j]);
                let ends = [a.min(b), a.max(b)];
                // Sides in increasing order, as `Topology::new` writes them.
                let sides = if twin == NO_HALF_EDGE || h < twin { [h, twin] } else { [twin, h] };
                match by_ends.remove(&ends) {
                    Some(e) => self.attach(e, sides, (t, k), other),
                    None => fresh.push((ends, sides, (t, k), other)),
                }
            }
        }
        let mut freed: Vec<EdgeId> = by_ends.into_values().collect();
        freed.sort_unstable();
        assert_eq!(freed.len(), fresh.len(), "flips keep the number of edges");
        for (e, (ends, sides, side, other)) in freed.into_iter().zip(fresh) {
            self.edges[e.index()] = ends;
            self.attach(e, sides, side, other);
        }
    }

    /// Makes `e` the edge of `side` and of `other` (its twin, if any), with `sides` as its sides.
    fn attach(&mut self, e: EdgeId, sides: [HalfEdge; 2], side: (usize, usize), other: Option<(usize, usize)>) {
        self.edge_sides[e.index()] = sides;
        self.triangle_edges[side.0][side.1] = e;
        if let Some((u, j)) = other {
            self.triangle_edges[u][j] = e;
        }
    }

    /// The same topology with vertex `v` renamed `new_of_old[v]` (a permutation): triangles,
    /// edges and their sides keep their numbers, so nothing is validated or searched again.
    pub(crate) fn relabeled(&self, new_of_old: &[usize]) -> Self {
        assert_eq!(new_of_old.len(), self.n_vertices, "a new number for every vertex");
        let new = |v: VertexId| VertexId::new(new_of_old[v.index()]);
        Topology {
            n_vertices: self.n_vertices,
            triangles: self.triangles.iter().map(|t| t.map(new)).collect(),
            edges: self.edges.iter().map(|&[a, b]| {
                let (a, b) = (new(a), new(b));
                [a.min(b), a.max(b)]
            }).collect(),
            triangle_edges: self.triangle_edges.clone(),
            edge_sides: self.edge_sides.clone(),
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Both constructions on the same triangles: the bucketed one (what `new` runs first) and
    /// the hashing one.
    fn both(n: usize, tris: &[[usize; 3]]) -> (Option<Topology>, Result<Topology, MeshError>) {
        let tris: Vec<[VertexId; 3]> = tris.iter().map(|t| t.map(VertexId::new)).collect();
        let bucketed = adjacency_by_buckets(n, &tris).map(|nb| Topology::from_adjacency_unchecked(n, tris.clone(), nb));
        let hashed = Topology::new_by_hashing(n, &tris).map(|(edges, triangle_edges, edge_sides)| Topology { n_vertices: n, triangles: tris, edges, triangle_edges, edge_sides });
        (bucketed, hashed)
    }

    /// A k × k grid of squares, each cut by a diagonal whose direction and the vertex order
    /// of each triangle vary with `seed`, and the triangles listed in a shuffled order.
    fn grid(k: usize, seed: u64) -> Vec<[usize; 3]> {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(seed);
        let v = |i: usize, j: usize| i * (k + 1) + j;
        let mut tris = Vec::new();
        for i in 0..k {
            for j in 0..k {
                let (a, b, c, d) = (v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
                let pair = if rng.random::<bool>() { [[a, b, c], [a, c, d]] } else { [[a, b, d], [b, c, d]] };
                for t in pair {
                    let r = rng.random_range(0..3);
                    tris.push([t[r], t[(r + 1) % 3], t[(r + 2) % 3]]);
                }
            }
        }
        for i in (1..tris.len()).rev() {
            tris.swap(i, rng.random_range(0..=i));
        }
        tris
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(2048))]
        /// On any triangle list over a few vertices (most of them invalid in some way), the
        /// bucketed construction gives up exactly where the hashing one fails, and otherwise
        /// builds the same topology, edge numbering and sides included.
        #[test]
        fn topology_construction_agrees(tris in proptest::collection::vec(proptest::array::uniform3(0usize..7), 0..12)) {
            let (bucketed, hashed) = both(6, &tris);
            match (bucketed, hashed) {
                (Some(b), Ok(h)) => proptest::prop_assert_eq!(b, h),
                (None, Err(_)) => {}
                (b, h) => proptest::prop_assert!(false, "bucketed {:?}, hashed {:?}", b.is_some(), h),
            }
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(2048))]
        /// The fan walk and the union-find agree on whether a valid topology has a bow-tie.
        #[test]
        fn bowtie_checks_agree(tris in proptest::collection::vec(proptest::array::uniform3(0usize..7), 0..12)) {
            if let (_, Ok(topo)) = both(7, &tris) {
                proptest::prop_assert_eq!(topo.every_vertex_has_one_fan(), topo.bowtie_by_union_find().is_none());
            }
        }
    }

    #[test]
    fn topology_construction_agrees_on_valid_grids_and_their_corruptions() {
        for seed in 0..20 {
            let tris = grid(9, seed);
            let (bucketed, hashed) = both(100, &tris);
            assert_eq!(bucketed.expect("a grid is valid"), *hashed.as_ref().unwrap());
            assert!(hashed.unwrap().every_vertex_has_one_fan());
            // With two unused vertices 100 and 101: a repeated triangle (reversed), two more
            // triangles on an edge (at least three in all), an index out of range.
            let t = tris[seed as usize];
            for bad in [vec![[t[0], t[2], t[1]]], vec![[t[0], t[1], 100], [t[1], t[0], 101]], vec![[t[0], t[1], 102]]] {
                let mut corrupt = tris.clone();
                corrupt.extend(&bad);
                let (bucketed, hashed) = both(102, &corrupt);
                assert!(bucketed.is_none() && hashed.is_err(), "{bad:?}");
            }
            // Two grids that share one corner vertex: a bow-tie, which the fan check sees.
            let mut pair = tris.clone();
            pair.extend(grid(9, seed + 1).iter().map(|t| t.map(|v| if v == 0 { 0 } else { v + 100 })));
            let (bucketed, hashed) = both(200, &pair);
            let topo = hashed.unwrap();
            assert_eq!(bucketed.unwrap(), topo);
            assert!(!topo.every_vertex_has_one_fan());
            assert_eq!(topo.bowtie_vertex().map(|(v, _)| v), Some(VertexId(0)));
        }
    }
}
