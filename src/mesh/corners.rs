//! Each vertex's corners (the triangles at it, with its slot in each), by one counting sort.

use super::VertexId;

/// Each vertex's corners, in triangle order: corner `(t, slot)` is triangle `t`, whose vertex
/// `slot` is the vertex. One counting sort, two arrays (4 bytes a corner, packed `4 t + slot`
/// as [`super::topology::HalfEdge`]s are), no vector per vertex: the bow-tie check at loading
/// and the Hessian's assembly both walk vertices this way.
pub(crate) struct Corners {
    start: Vec<u32>,
    corners: Vec<u32>,
}

impl Corners {
    /// The corners of `triangles` over `n_vertices` vertices (every index below it, fewer
    /// than 2³⁰ triangles: what a [`super::Topology`] holds).
    pub(crate) fn new(n_vertices: usize, triangles: &[[VertexId; 3]]) -> Self {
        debug_assert!(triangles.len() < super::topology::MAX_TRIANGLES);
        let mut start = vec![0u32; n_vertices + 1];
        for v in triangles.iter().flatten() {
            start[v.index() + 1] += 1;
        }
        for v in 0..n_vertices {
            start[v + 1] += start[v];
        }
        // Each vertex's next free slot, kept in `start[v + 1]`'s place shifted down by one
        // vertex: filling moves it to the bucket's end, which is the next bucket's start.
        let mut corners = vec![0u32; 3 * triangles.len()];
        for (t, tri) in triangles.iter().enumerate() {
            for (slot, v) in tri.iter().enumerate() {
                let next = &mut start[v.index()];
                corners[*next as usize] = ((t as u32) << 2) | slot as u32;
                *next += 1;
            }
        }
        // `start[v]` is now v's end, that is v + 1's start: shift back.
        start.copy_within(0..n_vertices, 1);
        start[0] = 0;
        Corners { start, corners }
    }

    /// Vertex `v`'s corners as `(triangle, slot)`, in triangle order.
    pub(crate) fn of(&self, v: usize) -> impl ExactSizeIterator<Item = (usize, usize)> + '_ {
        self.corners[self.start[v] as usize..self.start[v + 1] as usize].iter().map(|&c| ((c >> 2) as usize, (c & 3) as usize))
    }

    /// The vertices that share a triangle with `v` (`v` among them), sorted, into `out`.
    pub(crate) fn neighbours(&self, triangles: &[[VertexId; 3]], v: usize, out: &mut Vec<u32>) {
        out.clear();
        out.extend(self.of(v).flat_map(|(t, _)| triangles[t].map(|u| u.0)));
        out.sort_unstable();
        out.dedup();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every corner is listed once, under its vertex, in triangle order.
    #[test]
    fn every_corner_is_listed_under_its_vertex_in_triangle_order() {
        let mesh = crate::testmeshes::jittered_grid(4, 5, 3, 0.2, 0.0);
        let tris = mesh.topology.triangles();
        let corners = Corners::new(mesh.n_vertices(), tris);
        let mut seen = 0;
        for v in 0..mesh.n_vertices() {
            let listed: Vec<(usize, usize)> = corners.of(v).collect();
            let expected: Vec<(usize, usize)> =
                tris.iter().enumerate().filter_map(|(t, tri)| tri.iter().position(|u| u.index() == v).map(|s| (t, s))).collect();
            assert_eq!(listed, expected, "vertex {v}");
            seen += listed.len();
        }
        assert_eq!(seen, 3 * tris.len());
    }
}
