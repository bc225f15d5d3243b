//! A minimal compressed-sparse-row matrix: what Hessian assembly needs (sum duplicates, multiply,
//! read entries). A linear solver is not needed by anything here yet.

/// A square sparse matrix in compressed rows (the Hessian's layout).
#[derive(Clone, Debug, PartialEq)]
pub struct CsrMatrix {
    /// Rows (and columns).
    pub n: usize,
    /// Row `r`'s entries are `row_start[r]..row_start[r + 1]`.
    pub row_start: Vec<usize>,
    /// Each entry's column, increasing within a row. `u32`, half of `usize`: at 100k triangles
    /// the columns are 12.5 MB instead of 25 of fresh memory, whose first touch is a good part
    /// of a one-shot Hessian's time; `n` is at most `u32::MAX` (checked where a matrix is
    /// made).
    pub cols: Vec<u32>,
    /// Each entry's value.
    pub values: Vec<f64>,
}

impl CsrMatrix {
    /// Sums duplicate entries. Deterministic: entries are sorted by (row, col) with a stable sort,
    /// so duplicates are added in the order they were given.
    ///
    /// # Panics
    /// If `n` exceeds `u32::MAX` (see [`CsrMatrix::cols`]).
    pub fn from_triplets(n: usize, mut t: Vec<(usize, usize, f64)>) -> Self {
        assert!(u32::try_from(n).is_ok(), "{n} rows: the columns are u32");
        t.sort_by_key(|&(r, c, _)| (r, c));
        let mut row_start = vec![0; n + 1];
        let mut cols = Vec::new();
        let mut values: Vec<f64> = Vec::new();
        let mut last = None;
        for (r, c, v) in t {
            if last == Some((r, c)) {
                *values.last_mut().expect("an entry exists") += v;
            } else {
                cols.push(c as u32);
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
        Self::assemble_blocks(n_vertices, triangles, None)
    }

    /// The sum of each triangle's local 9×9 block (inputs `[x0, y0, x1, y1, x2, y2, w0, w1,
    /// w2]`, as [`super::local::hessian`] orders them) in [`CsrMatrix::vertex_pattern`]'s layout:
    /// the pattern and the values built together, in parallel over vertices. Each vertex's three
    /// rows are its own, and every entry is summed over the triangles in triangle order, as
    /// adding the triangles one after another would, so the bits do not depend on the thread
    /// count.
    pub fn from_triangle_blocks<'a>(
        n_vertices: usize,
        triangles: &[[crate::mesh::VertexId; 3]],
        block: impl Fn(usize) -> &'a [[f64; 9]; 9] + Sync,
    ) -> Self {
        Self::assemble_blocks(n_vertices, triangles, Some(&block))
    }

    /// [`CsrMatrix::from_triangle_blocks`], or the pattern alone (`block` `None`). Two parallel
    /// passes over the vertices: the first counts each vertex's neighbours (its rows' length),
    /// the second writes its rows. Before, the pattern was built sequentially from a vector per
    /// vertex and cost as much as assembling the values.
    fn assemble_blocks<'a>(
        n_vertices: usize,
        triangles: &[[crate::mesh::VertexId; 3]],
        block: Option<&(dyn Fn(usize) -> &'a [[f64; 9]; 9] + Sync)>,
    ) -> Self {
        use rayon::prelude::*;
        let incidence = crate::mesh::Corners::new(n_vertices, triangles);
        let degree: Vec<usize> = (0..n_vertices)
            .into_par_iter()
            .map_init(Vec::new, |nb, v| {
                incidence.neighbours(triangles, v, nb);
                nb.len()
            })
            .collect();
        // Rows x_v, y_v for every vertex, then w_v: each of the three lists x_u, y_u for every
        // neighbour u, then w_u.
        let n = 3 * n_vertices;
        assert!(u32::try_from(n).is_ok(), "{n_vertices} vertices: the columns are u32");
        let mut row_start = Vec::with_capacity(n + 1);
        row_start.push(0);
        for len in degree.iter().flat_map(|&d| [3 * d, 3 * d]).chain(degree.iter().map(|&d| 3 * d)) {
            row_start.push(row_start.last().copied().unwrap_or(0) + len);
        }
        let nnz = row_start[n];
        let mut cols = vec![0u32; nnz];
        let mut values = vec![0.0; nnz];
        // Each vertex's rows as its own slices: x and y (adjacent rows), and w.
        let split = |entries: usize| -> (Vec<usize>, Vec<usize>) {
            let xy = (0..n_vertices).map(|v| row_start[2 * v + 2] - row_start[2 * v]).collect();
            let w = (0..n_vertices).map(|v| row_start[2 * n_vertices + v + 1] - row_start[2 * n_vertices + v]).collect();
            debug_assert_eq!(entries, nnz);
            (xy, w)
        };
        let (xy_len, w_len) = split(nnz);
        let rows = split_rows(&mut cols, &xy_len, &w_len).into_par_iter().zip(split_rows(&mut values, &xy_len, &w_len));
        rows.enumerate().for_each_init(Vec::new, |nb, (a, ((xy_cols, w_cols), (xy, w)))| {
            incidence.neighbours(triangles, a, nb);
            let d = nb.len();
            let w0 = 2 * n_vertices as u32;
            let row = nb.iter().flat_map(|&u| [2 * u, 2 * u + 1]).chain(nb.iter().map(|&u| w0 + u));
            for (k, c) in row.enumerate() {
                xy_cols[k] = c;
                xy_cols[3 * d + k] = c;
                w_cols[k] = c;
            }
            let Some(block) = block else { return };
            // Written before they are read: the fresh zeroed pages of `values` would otherwise
            // be mapped to the shared zero page by the first read and copied at the first
            // write, and each such copy flushes the other threads' TLBs.
            xy.fill(0.0);
            w.fill(0.0);
            for (t, sa) in incidence.of(a) {
                let local = block(t);
                for (sb, b) in triangles[t].iter().enumerate() {
                    let p = nb.binary_search(&(b.index() as u32)).expect("a neighbour");
                    add_block_rows(local, sa, sb, [2 * p, 2 * p + 1, 2 * d + p], 3 * d, xy, w);
                }
            }
        });
        CsrMatrix { n, row_start, cols, values }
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
        self.sum_triangle_blocks(triangles, &block, false);
    }

    /// [`CsrMatrix::add_triangle_blocks`] into zeros: the values become the blocks' sum, with
    /// [`CsrMatrix::from_triangle_blocks`]'s bits, in the pattern the matrix has.
    pub fn set_triangle_blocks<'a>(
        &mut self,
        triangles: &[[crate::mesh::VertexId; 3]],
        block: impl Fn(usize) -> &'a [[f64; 9]; 9] + Sync,
    ) {
        self.sum_triangle_blocks(triangles, &block, true);
    }

    fn sum_triangle_blocks<'a>(
        &mut self,
        triangles: &[[crate::mesh::VertexId; 3]],
        block: &(dyn Fn(usize) -> &'a [[f64; 9]; 9] + Sync),
        from_zero: bool,
    ) {
        let n_vertices = self.n / 3;
        let incidence = crate::mesh::Corners::new(n_vertices, triangles);
        let xy_len: Vec<usize> = (0..n_vertices).map(|v| self.row_start[2 * v + 2] - self.row_start[2 * v]).collect();
        let w_len: Vec<usize> = (0..n_vertices).map(|v| self.row_start[2 * n_vertices + v + 1] - self.row_start[2 * n_vertices + v]).collect();
        let (row_start, cols) = (&self.row_start, &self.cols);
        use rayon::prelude::*;
        split_rows(&mut self.values, &xy_len, &w_len).into_par_iter().enumerate().for_each(|(a, (xy, w))| {
            if from_zero {
                xy.fill(0.0);
                w.fill(0.0);
            }
            // The row of x_a lists x_u, y_u for each neighbour u in order, then w_u.
            let row_cols = &cols[row_start[2 * a]..row_start[2 * a + 1]];
            let len = row_cols.len();
            let n_nb = len / 3;
            for (t, sa) in incidence.of(a) {
                let local = block(t);
                for (sb, b) in triangles[t].iter().enumerate() {
                    let p = row_cols[..2 * n_nb].binary_search(&(2 * b.0)).expect("entry in the sparsity pattern") / 2;
                    add_block_rows(local, sa, sb, [2 * p, 2 * p + 1, 2 * n_nb + p], len, xy, w);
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
        let i = u32::try_from(c)
            .ok()
            .and_then(|c| self.cols[row.clone()].binary_search(&c).ok())
            .expect("entry in the sparsity pattern");
        self.values[row.start + i] += v;
    }
    /// Entry `(r, c)` (0 where none is stored).
    pub fn get(&self, r: usize, c: usize) -> f64 {
        let row = self.row_start[r]..self.row_start[r + 1];
        u32::try_from(c)
            .ok()
            .and_then(|c| self.cols[row.clone()].binary_search(&c).ok())
            .map_or(0.0, |i| self.values[row.start + i])
    }
    /// `A x`.
    pub fn mul_vec(&self, x: &[f64]) -> Vec<f64> {
        (0..self.n)
            .map(|r| {
                (self.row_start[r]..self.row_start[r + 1])
                    .map(|i| self.values[i] * x[self.cols[i] as usize])
                    .sum()
            })
            .collect()
    }
    /// Stored entries.
    pub fn nnz(&self) -> usize {
        self.values.len()
    }
}

/// Adds the rows of local vertex `sa` (its x, y and w rows) of a triangle's block, at the
/// columns of local vertex `sb` (its x, y and w), into the vertex's rows: `xy` holds its x row
/// then its y row (`row_len` entries each), `w` its w row, and `at` the three columns' places in a
/// row.
#[inline(always)]
fn add_block_rows(local: &[[f64; 9]; 9], sa: usize, sb: usize, at: [usize; 3], row_len: usize, xy: &mut [f64], w: &mut [f64]) {
    for (j, c) in [2 * sb, 2 * sb + 1, 6 + sb].into_iter().zip(at) {
        xy[c] += local[2 * sa][j];
        xy[row_len + c] += local[2 * sa + 1][j];
        w[c] += local[6 + sa][j];
    }
}

/// `entries` (a vertex-pattern matrix's columns or values) cut into each vertex's rows: its x
/// and y rows together (`xy_len[v]` entries) and its w row (`w_len[v]`).
fn split_rows<'s, T>(entries: &'s mut [T], xy_len: &[usize], w_len: &[usize]) -> Vec<(&'s mut [T], &'s mut [T])> {
    let (mut xy, mut w) = entries.split_at_mut(xy_len.iter().sum());
    xy_len
        .iter()
        .zip(w_len)
        .map(|(&a, &b)| {
            let (mine_xy, more_xy) = std::mem::take(&mut xy).split_at_mut(a);
            let (mine_w, more_w) = std::mem::take(&mut w).split_at_mut(b);
            (xy, w) = (more_xy, more_w);
            (mine_xy, mine_w)
        })
        .collect()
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
        let bits = |m: &CsrMatrix| m.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&parallel), bits(&one_by_one));
        assert!(parallel.values.iter().filter(|v| **v != 0.0).count() > parallel.nnz() / 2);
        // Pattern and values built together: the same matrix.
        assert_eq!(CsrMatrix::from_triangle_blocks(n, tris, |t| &blocks[t]), parallel);
        // Set into a matrix of the same pattern holding other values: the same again.
        let mut reused = parallel.clone();
        reused.values.iter_mut().for_each(|v| *v = 7.0);
        reused.set_triangle_blocks(tris, |t| &blocks[t]);
        assert_eq!(bits(&reused), bits(&parallel));
        // The pattern is exactly the pairs of inputs whose vertices share a triangle, each row
        // sorted.
        let expected: std::collections::BTreeSet<(usize, usize)> =
            tris.iter().flat_map(|tri| (0..9).flat_map(move |i| (0..9).map(move |j| (global(tri, i), global(tri, j))))).collect();
        let stored: Vec<(usize, usize)> = (0..parallel.n).flat_map(|r| parallel.cols[parallel.row_start[r]..parallel.row_start[r + 1]].iter().map(move |&c| (r, c as usize))).collect();
        assert_eq!(stored, expected.into_iter().collect::<Vec<_>>());
    }
}
