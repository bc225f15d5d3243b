//! A minimal compressed-sparse-row matrix: what Hessian assembly needs (sum duplicates, multiply,
//! read entries). A linear solver is not needed by anything here yet.

#[derive(Clone, Debug, PartialEq)]
pub struct CsrMatrix {
    pub n: usize,
    pub row_start: Vec<usize>,
    pub cols: Vec<usize>,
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
    pub fn get(&self, r: usize, c: usize) -> f64 {
        let row = self.row_start[r]..self.row_start[r + 1];
        self.cols[row.clone()]
            .binary_search(&c)
            .map_or(0.0, |i| self.values[row.start + i])
    }
    pub fn mul_vec(&self, x: &[f64]) -> Vec<f64> {
        (0..self.n)
            .map(|r| {
                (self.row_start[r]..self.row_start[r + 1])
                    .map(|i| self.values[i] * x[self.cols[i]])
                    .sum()
            })
            .collect()
    }
    pub fn nnz(&self) -> usize {
        self.values.len()
    }
}
