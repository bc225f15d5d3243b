//! A minimal compressed-sparse-row matrix: what Hessian assembly needs (sum duplicates, multiply,
//! read entries). A linear solver is not needed by anything here yet.

/// A square sparse matrix in compressed rows (the Hessian's layout).
#[derive(Clone, Debug, PartialEq)]
pub struct CsrMatrix {
    /// Rows (and columns).
    pub n: usize,
    /// Row `r`'s entries are `row_start[r]..row_start[r + 1]`.
    pub row_start: Vec<usize>,
    /// Each entry's column, increasing within a row.
    pub cols: Vec<usize>,
    /// Each entry's value.
    pub values: Vec<f64>,
}

impl CsrMatrix {
    /// Sums duplicate entries. Deterministic: entries are sorted by (row, col) with a stable sort,
    /// so duplicates are added in the order they were given.
    pub fn from_triplets(n: usize, mut t: Vec<(usize, usize, f64)>) -> Self {
        t.sort_by_key(|&(r, c, _)| (r, c));
        let mut row_start = vec![0; n + 1];
        let mut cols = Vec::new();
        let mut values: Vec<f64> = Vec::new();
        let mut last = None;
        for (r, c, v) in t {
            if last == Some((r, c)) {
                *values.last_mut().expect("an entry exists") += v;
            } else {
                cols.push(c);
                values.push(v);
                row_start[r + 1] += 1;
                last = Some((r, c));
            }
        }
        for r in 0..n {
            row_start[r + 1] += row_start[r];
        }
        CsrMatrix {
            n,
            row_start,
            cols,
            values,
        }
    }
    /// The zero matrix with the sparsity of a Hessian over `[x, y per vertex…, w per vertex…]`
    /// of a function that is a sum over `triangles`: entry `(r, c)` is structural when the
    /// vertices of `r` and `c` share a triangle. Columns are sorted in each row.
    pub fn vertex_pattern(n_vertices: usize, triangles: &[[crate::mesh::VertexId; 3]]) -> Self {
        let mut neighbours: Vec<Vec<usize>> = vec![Vec::new(); n_vertices];
        for tri in triangles {
            for a in tri {
                neighbours[a.index()].extend(tri.iter().map(|b| b.index()));
            }
        }
        let n = 3 * n_vertices;
        let mut row_start = Vec::with_capacity(n + 1);
        row_start.push(0);
        let mut cols = Vec::new();
        let mut rows_of_vertex: Vec<Vec<usize>> = Vec::with_capacity(n_vertices);
        for nb in neighbours.iter_mut() {
            nb.sort_unstable();
            nb.dedup();
            let row: Vec<usize> = nb
                .iter()
                .flat_map(|&u| [2 * u, 2 * u + 1])
                .chain(nb.iter().map(|&u| 2 * n_vertices + u))
                .collect();
            rows_of_vertex.push(row);
        }
        // Rows x_v, y_v for every vertex, then w_v: the same columns for the three rows of v.
        let order = (0..n_vertices).flat_map(|v| [v, v]).chain(0..n_vertices);
        for v in order {
            cols.extend_from_slice(&rows_of_vertex[v]);
            row_start.push(cols.len());
        }
        let values = vec![0.0; cols.len()];
        CsrMatrix {
            n,
            row_start,
            cols,
            values,
        }
    }
    /// Adds each triangle's local 9×9 block (inputs `[x0, y0, x1, y1, x2, y2, w0, w1, w2]`, as
    /// [`super::local::hessian`] orders them) into a matrix with [`CsrMatrix::vertex_pattern`]'s
    /// layout, in parallel over vertices: each vertex's three rows are its own, and every entry
    /// is summed over the triangles in triangle order, as adding the triangles one after another
    /// would, so the bits do not depend on the thread count. One search per vertex pair of a
    /// triangle, not one per entry.
    pub fn add_triangle_blocks<'a>(
        &mut self,
        triangles: &[[crate::mesh::VertexId; 3]],
        block: impl Fn(usize) -> &'a [[f64; 9]; 9] + Sync,
    ) {
        let n_vertices = self.n / 3;
        // (triangle, slot) of each vertex, in triangle order: a counting sort.
        let mut start = vec![0usize; n_vertices + 1];
        for tri in triangles {
            for v in tri {
                start[v.index() + 1] += 1;
            }
        }
        for v in 0..n_vertices {
            start[v + 1] += start[v];
        }
        let mut incident = vec![(0usize, 0usize); start[n_vertices]];
        let mut next = start.clone();
        for (t, tri) in triangles.iter().enumerate() {
            for (slot, v) in tri.iter().enumerate() {
                incident[next[v.index()]] = (t, slot);
                next[v.index()] += 1;
            }
        }
        // Each vertex's rows as its own slices: x and y (adjacent rows), and w.
        let (xy, w) = self.values.split_at_mut(self.row_start[2 * n_vertices]);
        let mut xy_rows = Vec::with_capacity(n_vertices);
        let mut rest = xy;
        for v in 0..n_vertices {
            let (mine, more) = rest.split_at_mut(self.row_start[2 * v + 2] - self.row_start[2 * v]);
            xy_rows.push(mine);
            rest = more;
        }
        let mut w_rows = Vec::with_capacity(n_vertices);
        let mut rest = w;
        for v in 0..n_vertices {
            let (mine, more) = rest.split_at_mut(self.row_start[2 * n_vertices + v + 1] - self.row_start[2 * n_vertices + v]);
            w_rows.push(mine);
            rest = more;
        }
        let (row_start, cols) = (&self.row_start, &self.cols);
        use rayon::prelude::*;
        xy_rows.into_par_iter().zip(w_rows).enumerate().for_each(|(a, (xy, w))| {
            // The row of x_a lists x_u, y_u for each neighbour u in order, then w_u.
            let row_cols = &cols[row_start[2 * a]..row_start[2 * a + 1]];
            let len = row_cols.len();
            let n_nb = len / 3;
            for &(t, sa) in &incident[start[a]..start[a + 1]] {
                let local = block(t);
                for (sb, b) in triangles[t].iter().enumerate() {
                    let p = row_cols[..2 * n_nb].binary_search(&(2 * b.index())).expect("entry in the sparsity pattern") / 2;
                    let columns = [(2 * sb, 2 * p), (2 * sb + 1, 2 * p + 1), (6 + sb, 2 * n_nb + p)];
                    for (j, c) in columns {
                        xy[c] += local[2 * sa][j];
                        xy[len + c] += local[2 * sa + 1][j];
                        w[c] += local[6 + sa][j];
                    }
                }
            }
        });
    }
    /// Adds `v` to the structural entry `(r, c)`.
    ///
    /// # Panics
    /// If `(r, c)` is not in the pattern (a caller's bug: the pattern is built from the same
    /// triangles).
    pub fn add(&mut self, r: usize, c: usize, v: f64) {
        let row = self.row_start[r]..self.row_start[r + 1];
        let i = self.cols[row.clone()]
            .binary_search(&c)
            .expect("entry in the sparsity pattern");
        self.values[row.start + i] += v;
    }
    /// Entry `(r, c)` (0 where none is stored).
    pub fn get(&self, r: usize, c: usize) -> f64 {
        let row = self.row_start[r]..self.row_start[r + 1];
        self.cols[row.clone()]
            .binary_search(&c)
            .map_or(0.0, |i| self.values[row.start + i])
    }
    /// `A x`.
    pub fn mul_vec(&self, x: &[f64]) -> Vec<f64> {
        (0..self.n)
            .map(|r| {
                (self.row_start[r]..self.row_start[r + 1])
                    .map(|i| self.values[i] * x[self.cols[i]])
                    .sum()
            })
            .collect()
    }
    /// Stored entries.
    pub fn nnz(&self) -> usize {
        self.values.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The parallel per-vertex assembly has the bits of adding the triangles' blocks one entry
    /// after another in triangle order.
    #[test]
    fn triangle_blocks_add_as_one_entry_after_another() {
        let mesh = crate::testmeshes::jittered_grid(5, 9, 7, 0.2, 0.01);
        let tris = mesh.topology.triangles();
        let n = mesh.n_vertices();
        let blocks: Vec<[[f64; 9]; 9]> = (0..tris.len())
            .map(|t| std::array::from_fn(|i| std::array::from_fn(|j| ((t * 81 + i * 9 + j) as f64 * 0.618).sin() / 3.0)))
            .collect();
        let global = |tri: &[crate::mesh::VertexId; 3], i: usize| if i < 6 { 2 * tri[i / 2].index() + i % 2 } else { 2 * n + tri[i - 6].index() };
        let mut one_by_one = CsrMatrix::vertex_pattern(n, tris);
        for (tri, block) in tris.iter().zip(&blocks) {
            for (i, row) in block.iter().enumerate() {
                for (j, &v) in row.iter().enumerate() {
                    one_by_one.add(global(tri, i), global(tri, j), v);
                }
            }
        }
        let mut parallel = CsrMatrix::vertex_pattern(n, tris);
        parallel.add_triangle_blocks(tris, |t| &blocks[t]);
        assert_eq!(parallel.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), one_by_one.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
        assert!(parallel.values.iter().filter(|v| **v != 0.0).count() > parallel.nnz() / 2);
    }
}
