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
