//! Sparse symmetric positive definite solves for the DEC Laplacian.
//!
//! The system is stored once, as the lower triangle of a CSC matrix ([`SpdMatrix`]), and any
//! of three back ends solves it ([`Backend`]):
//!
//! - [`Backend::FaerLlt`], the default: faer's sparse Cholesky `L Lᵀ` (supernodal when the
//!   fill is large) under a fill-reducing order ([`FillOrdering`]): geometric nested dissection
//!   ([`super::ordering`]) when the matrix knows its unknowns' points
//!   ([`SpdMatrix::with_points`]), faer's approximate minimum degree (AMD) otherwise. Either
//!   makes the fill, hence the time, independent of the vertex numbering. The factorization
//!   runs sequentially ([`faer::Par::Seq`]) so that the same input gives the same bits on any
//!   number of threads.
//! - [`Backend::NalgebraCholesky`]: `nalgebra-sparse`'s CSC Cholesky in the given order (no
//!   fill-reducing ordering). Kept only as the yardstick the benches compare against.
//! - [`Backend::JacobiCg`]: conjugate gradients with the diagonal as preconditioner, the
//!   fallback when Cholesky meets a non-positive pivot (some `⋆1 < 0`): CG may still converge
//!   on an indefinite system, and the caller checks the residual either way.
//!
//! No back end vouches for its own answer: [`SpdMatrix::relative_residual`] is computed after
//! every solve by the caller ([`super::poisson`]) and a solution is only returned with it.
//! A solve reports the exact entry count of its factor ([`super::ordering::factor_nnz`]) and
//! the time of each stage ([`Stage`]).
//!
//! ```
//! use hotmesh::dec::SpdMatrix;
//! // [[4, 1], [1, 3]] from its lower triangle; solve A x = (1, 2).
//! let a = SpdMatrix::from_lower_triplets(2, &[(0, 0, 4.0), (1, 0, 1.0), (1, 1, 3.0)]);
//! let x = a.factor()?.solve(&[1.0, 2.0])?;
//! assert!((4.0 * x[0] + x[1] - 1.0).abs() < 1e-14 && (x[0] + 3.0 * x[1] - 2.0).abs() < 1e-14);
//! # Ok::<(), hotmesh::dec::solver::BackendError>(())
//! ```

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{factorize_symbolic_cholesky, LltRef, SymbolicCholesky, SymmetricOrdering};
use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use faer::perm::PermRef;
use faer::{Conj, MatMut, Par, Side};
use serde::Serialize;
use std::time::Instant;
use super::ordering::{factor_nnz, nested_dissection, Graph};

/// The relative residual CG aims for: a tenth of what a returned solution may have, so that
/// the independent residual check after the solve does not fail by rounding.
pub const CG_TARGET: f64 = 1e-11;

/// A symmetric matrix, lower triangle (diagonal included) in CSC with sorted row indices.
#[derive(Clone, Debug)]
pub struct SpdMatrix {
    lower: SparseColMat<usize, f64>,
    /// The point of each unknown, when known: the geometry nested dissection splits.
    points: Option<Vec<[f64; 2]>>,
    /// The fill-reducing order a faer factorization uses.
    ordering: FillOrdering,
}

/// How the Cholesky factor's fill-reducing order is found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FillOrdering {
    /// Geometric nested dissection of the unknowns' points ([`super::ordering`]).
    NestedDissection,
    /// faer's approximate minimum degree.
    Amd,
}

/// One stage of a solve and its wall time. Times are measurements, not results: they are the
/// one part of a solve's report that differs between runs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Stage {
    /// "ordering", "symbolic", "numeric", "solve", ...
    pub name: &'static str,
    /// Its wall time.
    pub seconds: f64,
}

impl Stage {
    /// Runs `f` and records its time under `name`.
    pub fn timed<T>(stages: &mut Vec<Stage>, name: &'static str, f: impl FnOnce() -> T) -> T {
        let start = Instant::now();
        let out = f();
        stages.push(Stage { name, seconds: start.elapsed().as_secs_f64() });
        out
    }
}

/// A symbolic factorization and what it cost.
pub struct Analysis {
    /// faer's symbolic factorization (with the permutation it uses).
    pub symbolic: SymbolicCholesky<usize>,
    /// The fill-reducing order it was made with.
    pub ordering: FillOrdering,
    /// Entries of `L`, diagonal included (not faer's padded buffer length).
    pub factor_nnz: usize,
    /// The ordering's and the analysis' stages.
    pub stages: Vec<Stage>,
}

/// Which solver produced a solution.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Backend {
    /// faer sparse Cholesky with AMD ordering.
    FaerLlt,
    /// nalgebra-sparse CSC Cholesky, natural order (the yardstick).
    NalgebraCholesky,
    /// Jacobi-preconditioned conjugate gradients.
    JacobiCg,
}

/// A solve's raw output (its residual is checked by the caller).
#[derive(Clone, Debug, PartialEq)]
pub struct RawSolve {
    /// The solution.
    pub x: Vec<f64>,
    /// CG iterations (`None` for a factorization).
    pub iterations: Option<usize>,
    /// Entries of the Cholesky factor `L`, diagonal included (its fill), when one was computed.
    pub factor_nnz: Option<usize>,
    /// The fill-reducing order, for a faer factorization.
    pub ordering: Option<FillOrdering>,
    /// The solve's stages.
    pub stages: Vec<Stage>,
}

/// A numeric Cholesky factorization `P A Pᵀ = L Lᵀ` ([`SpdMatrix::factor`]).
pub struct Factor {
    symbolic: SymbolicCholesky<usize>,
    values: Vec<f64>,
    /// The fill-reducing order used.
    pub ordering: FillOrdering,
    /// Entries of `L`, diagonal included.
    pub factor_nnz: usize,
    /// The analysis' and the factorization's stages.
    pub stages: Vec<Stage>,
}

impl Factor {
    /// `A⁻¹ b` by the two triangular solves (sequential: the same bits on any thread count).
    /// The residual is not checked here.
    pub fn solve(&self, b: &[f64]) -> Result<Vec<f64>, BackendError> {
        let n = b.len();
        let mut x = b.to_vec();
        let mut mem = MemBuffer::try_new(self.symbolic.solve_in_place_scratch::<f64>(1, Par::Seq))
            .map_err(|e| BackendError::Other(format!("{e:?}")))?;
        LltRef::<'_, usize, f64>::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(&mut x, n, 1),
            Par::Seq,
            MemStack::new(&mut mem),
        );
        Ok(x)
    }
}

/// Why a back end gave no answer.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BackendError {
    /// A non-positive pivot: the matrix is not (numerically) positive definite.
    #[error("Cholesky met a non-positive pivot: the matrix is not (numerically) positive definite")]
    NotPositiveDefinite,
    /// Any other failure of the back end (its message).
    #[error("the sparse solver failed: {0}")]
    Other(String),
}

impl SpdMatrix {
    /// From `(row, col, value)` entries of the lower triangle (`row >= col`); duplicates are
    /// summed, in the order given (so the sum is deterministic). Built directly in compressed
    /// columns by a counting sort on the column and a small stable sort within each column:
    /// faer's general triplet constructor took 10 s for the 7M entries of a 1M-vertex mesh.
    pub fn from_lower_triplets(n: usize, entries: &[(usize, usize, f64)]) -> Self {
        let mut start = vec![0usize; n + 1];
        for &(r, c, _) in entries {
            assert!(r >= c && r < n, "lower-triangle entry ({r}, {c}) of an {n}×{n} matrix");
            start[c + 1] += 1;
        }
        for c in 0..n {
            start[c + 1] += start[c];
        }
        let mut next = start.clone();
        let mut by_column = vec![(0usize, 0.0f64); entries.len()];
        for &(r, c, v) in entries {
            by_column[next[c]] = (r, v);
            next[c] += 1;
        }
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::with_capacity(entries.len());
        let mut values = Vec::with_capacity(entries.len());
        col_ptr.push(0usize);
        for c in 0..n {
            let column = &mut by_column[start[c]..start[c + 1]];
            column.sort_by_key(|&(r, _)| r); // stable: duplicates keep the given order
            for &(r, v) in column.iter() {
                if row_idx.len() > col_ptr[c] && row_idx.last() == Some(&r) {
                    *values.last_mut().expect("a row was pushed") += v;
                } else {
                    row_idx.push(r);
                    values.push(v);
                }
            }
            col_ptr.push(row_idx.len());
        }
        let symbolic = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        SpdMatrix { lower: SparseColMat::new(symbolic, values), points: None, ordering: FillOrdering::Amd }
    }

    /// The same matrix, told the point of each unknown: its factorization is then ordered by
    /// nested dissection.
    pub fn with_points(mut self, points: Vec<[f64; 2]>) -> Self {
        assert_eq!(points.len(), self.n(), "one point per unknown");
        self.points = Some(points);
        self.ordering = FillOrdering::NestedDissection;
        self
    }

    /// The same matrix, factored under `ordering` (nested dissection needs the points).
    pub fn ordered_by(mut self, ordering: FillOrdering) -> Self {
        self.ordering = ordering;
        self
    }

    /// The order a faer factorization uses: nested dissection once the points are known, AMD
    /// before, unless set by [`SpdMatrix::ordered_by`].
    pub fn fill_ordering(&self) -> FillOrdering {
        self.ordering
    }

    /// The matrix's adjacency graph (its off-diagonal pattern, both triangles).
    pub fn graph(&self) -> Graph {
        Graph::from_lower(self.n(), self.lower.col_ptr(), self.lower.row_idx())
    }

    /// The unknowns' points, when the matrix has them (for nested dissection).
    pub fn points(&self) -> Option<&[[f64; 2]]> {
        self.points.as_deref()
    }

    /// The order of the matrix.
    pub fn n(&self) -> usize {
        self.lower.nrows()
    }

    /// Stored entries of the lower triangle.
    pub fn nnz_lower(&self) -> usize {
        self.lower.val().len()
    }

    /// Visits every stored lower entry `(row, col, value)`, column by column.
    fn for_each_lower(&self, mut f: impl FnMut(usize, usize, f64)) {
        let (cp, ri, val) = (self.lower.col_ptr(), self.lower.row_idx(), self.lower.val());
        for c in 0..self.n() {
            for k in cp[c]..cp[c + 1] {
                f(ri[k], c, val[k]);
            }
        }
    }

    /// `A x` with the full symmetric `A`.
    pub fn matvec(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.n()];
        self.for_each_lower(|r, c, v| {
            y[r] += v * x[c];
            if r != c {
                y[c] += v * x[r];
            }
        });
        y
    }

    /// Its diagonal.
    pub fn diagonal(&self) -> Vec<f64> {
        let mut d = vec![0.0; self.n()];
        self.for_each_lower(|r, c, v| {
            if r == c {
                d[r] = v;
            }
        });
        d
    }

    /// `‖A x − b‖₂ / ‖b‖₂` (absolute when `b = 0`).
    pub fn relative_residual(&self, x: &[f64], b: &[f64]) -> f64 {
        let ax = self.matvec(x);
        let r = ax.iter().zip(b).map(|(p, q)| (p - q) * (p - q)).sum::<f64>().sqrt();
        let nb = norm(b);
        if nb > 0.0 {
            r / nb
        } else {
            r
        }
    }

    /// The full symmetric matrix for nalgebra-sparse.
    pub fn to_nalgebra(&self) -> nalgebra_sparse::CscMatrix<f64> {
        let mut coo = nalgebra_sparse::CooMatrix::new(self.n(), self.n());
        self.for_each_lower(|r, c, v| {
            coo.push(r, c, v);
            if r != c {
                coo.push(c, r, v);
            }
        });
        nalgebra_sparse::CscMatrix::from(&coo)
    }

    /// MatrixMarket coordinate format, symmetric (lower triangle, 1-based): what
    /// `scripts/scipy_spsolve.py` reads to time scipy on the same matrix.
    pub fn write_matrix_market(&self, w: &mut impl std::io::Write) -> std::io::Result<()> {
        writeln!(w, "%%MatrixMarket matrix coordinate real symmetric")?;
        writeln!(w, "{} {} {}", self.n(), self.n(), self.nnz_lower())?;
        let mut res = Ok(());
        self.for_each_lower(|r, c, v| {
            if res.is_ok() {
                res = writeln!(w, "{} {} {:e}", r + 1, c + 1, v);
            }
        });
        res
    }

    /// Solves `A x = b` with `backend`. The residual is not checked here.
    pub fn solve(&self, b: &[f64], backend: Backend) -> Result<RawSolve, BackendError> {
        Ok(self.solve_keeping_factor(b, backend)?.0)
    }

    /// [`SpdMatrix::solve`], and faer's factorization when `backend` made one, so that more
    /// right-hand sides (a rigorous bound's, an adjoint's) cost two triangular solves each.
    pub fn solve_keeping_factor(&self, b: &[f64], backend: Backend) -> Result<(RawSolve, Option<Factor>), BackendError> {
        assert_eq!(b.len(), self.n());
        let raw = match backend {
            Backend::FaerLlt => {
                let (raw, factor) = self.solve_faer(b)?;
                return Ok((raw, Some(factor)));
            }
            Backend::NalgebraCholesky => {
                let chol = nalgebra_sparse::factorization::CscCholesky::factor(&self.to_nalgebra())
                    .map_err(|_| BackendError::NotPositiveDefinite)?;
                let factor_nnz = chol.l().nnz();
                let x = chol.solve(&nalgebra::DVector::from_column_slice(b));
                RawSolve {
                    x: x.column(0).iter().copied().collect(),
                    iterations: None,
                    factor_nnz: Some(factor_nnz),
                    ordering: None,
                    stages: Vec::new(),
                }
            }
            Backend::JacobiCg => {
                let mut stages = Vec::new();
                let (x, it) = Stage::timed(&mut stages, "conjugate gradients", || self.jacobi_cg(b, 20 * self.n() + 100));
                RawSolve {
                    x,
                    iterations: Some(it),
                    factor_nnz: None,
                    ordering: None,
                    stages,
                }
            }
        };
        Ok((raw, None))
    }

    /// The symbolic factorization (the fill pattern) under `ordering`, with the exact entry
    /// count of `L` and the time of each step.
    pub fn analyse(&self, ordering: FillOrdering) -> Result<Analysis, BackendError> {
        let failed = |e: faer::sparse::FaerError| BackendError::Other(format!("{e:?}"));
        let mut stages = Vec::new();
        let graph = Stage::timed(&mut stages, "graph", || self.graph());
        let symbolic = match (ordering, &self.points) {
            (FillOrdering::NestedDissection, Some(points)) => {
                let forward = Stage::timed(&mut stages, "nested dissection", || nested_dissection(points, &graph));
                let mut inverse = vec![0usize; forward.len()];
                for (k, &v) in forward.iter().enumerate() {
                    inverse[v] = k;
                }
                let perm = PermRef::new_checked(&forward, &inverse, self.n());
                Stage::timed(&mut stages, "symbolic", || {
                    factorize_symbolic_cholesky(self.lower.symbolic(), Side::Lower, SymmetricOrdering::Custom(perm), Default::default())
                })
            }
            (FillOrdering::NestedDissection, None) => {
                return Err(BackendError::Other("nested dissection needs the unknowns' points".into()))
            }
            (FillOrdering::Amd, _) => Stage::timed(&mut stages, "AMD + symbolic", || {
                factorize_symbolic_cholesky(self.lower.symbolic(), Side::Lower, SymmetricOrdering::Amd, Default::default())
            }),
        }
        .map_err(failed)?;
        let factor_nnz = Stage::timed(&mut stages, "count nnz(L)", || match symbolic.perm() {
            Some(p) => factor_nnz(&graph, p.arrays().0),
            None => factor_nnz(&graph, &(0..self.n()).collect::<Vec<_>>()),
        }) as usize;
        Ok(Analysis { symbolic, ordering, factor_nnz, stages })
    }

    /// The symbolic factorization under [`SpdMatrix::fill_ordering`].
    pub fn symbolic_cholesky(&self) -> Result<SymbolicCholesky<usize>, BackendError> {
        Ok(self.analyse(self.fill_ordering())?.symbolic)
    }

    /// faer's numeric Cholesky factorization under [`SpdMatrix::fill_ordering`], kept so that
    /// several right-hand sides (a solve and its adjoint) share one factorization.
    pub fn factor(&self) -> Result<Factor, BackendError> {
        let other = |e: faer::dyn_stack::mem::AllocError| BackendError::Other(format!("{e:?}"));
        let Analysis { symbolic, ordering, factor_nnz, mut stages } = self.analyse(self.fill_ordering())?;
        let numeric_start = Instant::now();
        let mut values = vec![0.0f64; symbolic.len_val()];
        let mut mem = MemBuffer::try_new(symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()))
            .map_err(other)?;
        symbolic
            .factorize_numeric_llt(
                &mut values,
                self.lower.as_ref(),
                Side::Lower,
                Default::default(),
                Par::Seq,
                MemStack::new(&mut mem),
                Default::default(),
            )
            // The numeric factorization's only error is a non-positive pivot.
            .map_err(|_| BackendError::NotPositiveDefinite)?;
        stages.push(Stage { name: "numeric factorization", seconds: numeric_start.elapsed().as_secs_f64() });
        Ok(Factor { symbolic, values, ordering, factor_nnz, stages })
    }

    fn solve_faer(&self, b: &[f64]) -> Result<(RawSolve, Factor), BackendError> {
        let mut factor = self.factor()?;
        let solve_start = Instant::now();
        let x = factor.solve(b)?;
        let mut stages = std::mem::take(&mut factor.stages);
        stages.push(Stage { name: "triangular solves", seconds: solve_start.elapsed().as_secs_f64() });
        let raw = RawSolve {
            x,
            iterations: None,
            factor_nnz: Some(factor.factor_nnz),
            ordering: Some(factor.ordering),
            stages,
        };
        Ok((raw, factor))
    }

    /// Jacobi-preconditioned CG from zero. Stops at relative residual [`CG_TARGET`], after
    /// `max_iter` iterations, or at a breakdown (`pᵀAp ≤ 0`: the system is indefinite).
    pub fn jacobi_cg(&self, b: &[f64], max_iter: usize) -> (Vec<f64>, usize) {
        let n = b.len();
        let diag: Vec<f64> = self.diagonal().iter().map(|d| if d.abs() > 0.0 { d.abs() } else { 1.0 }).collect();
        let nb = norm(b).max(f64::MIN_POSITIVE);
        let mut x = vec![0.0; n];
        let mut r = b.to_vec();
        let mut z: Vec<f64> = r.iter().zip(&diag).map(|(r, d)| r / d).collect();
        let mut p = z.clone();
        let mut rz = dot(&r, &z);
        for it in 0..max_iter {
            if norm(&r) / nb < CG_TARGET {
                return (x, it);
            }
            let ap = self.matvec(&p);
            let pap = dot(&p, &ap);
            if !(pap > 0.0) {
                return (x, it);
            }
            let alpha = rz / pap;
            for k in 0..n {
                x[k] += alpha * p[k];
                r[k] -= alpha * ap[k];
                z[k] = r[k] / diag[k];
            }
            let rz_new = dot(&r, &z);
            let beta = rz_new / rz;
            rz = rz_new;
            for k in 0..n {
                p[k] = z[k] + beta * p[k];
            }
        }
        (x, max_iter)
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 1D Dirichlet Laplacian tridiag(-1, 2, -1), SPD.
    fn tridiag(n: usize) -> SpdMatrix {
        let mut e = Vec::new();
        for i in 0..n {
            e.push((i, i, 2.0));
            if i > 0 {
                e.push((i, i - 1, -1.0));
            }
        }
        SpdMatrix::from_lower_triplets(n, &e)
    }

    #[test]
    fn every_backend_solves_a_tridiagonal_system() {
        let a = tridiag(50);
        let b: Vec<f64> = (0..50).map(|i| (i as f64 * 0.3).sin()).collect();
        for be in [Backend::FaerLlt, Backend::NalgebraCholesky, Backend::JacobiCg] {
            let s = a.solve(&b, be).unwrap();
            let r = a.relative_residual(&s.x, &b);
            assert!(r < 1e-10, "{be:?}: residual {r:e}");
        }
        // A tridiagonal matrix has no fill: L has n + (n-1) entries.
        assert_eq!(a.solve(&b, Backend::FaerLlt).unwrap().factor_nnz, Some(99));
    }

    /// The 5-point Laplacian of a `k × k` grid (Dirichlet), with its points.
    fn grid(k: usize) -> SpdMatrix {
        let mut e = Vec::new();
        for c in 0..k * k {
            e.push((c, c, 4.0));
            if c % k + 1 < k {
                e.push((c + 1, c, -1.0));
            }
            if c + k < k * k {
                e.push((c + k, c, -1.0));
            }
        }
        let points = (0..k * k).map(|c| [(c % k) as f64, (c / k) as f64]).collect();
        SpdMatrix::from_lower_triplets(k * k, &e).with_points(points)
    }

    #[test]
    fn both_orders_solve_and_count_the_fill_they_make() {
        let a = grid(40);
        let b: Vec<f64> = (0..a.n()).map(|i| (i as f64 * 0.7).cos()).collect();
        assert_eq!(a.fill_ordering(), FillOrdering::NestedDissection);
        let mut fills = Vec::new();
        for ordering in [FillOrdering::NestedDissection, FillOrdering::Amd] {
            let analysis = a.analyse(ordering).unwrap();
            // The exact count never exceeds faer's buffer, which may pad supernodes, and is at
            // least the matrix's own lower triangle.
            assert!(analysis.factor_nnz <= analysis.symbolic.len_val(), "{ordering:?}");
            assert!(analysis.factor_nnz >= a.nnz_lower(), "{ordering:?}");
            fills.push(analysis.factor_nnz);
        }
        let s = a.solve(&b, Backend::FaerLlt).unwrap();
        assert_eq!((s.ordering, s.factor_nnz), (Some(FillOrdering::NestedDissection), Some(fills[0])));
        assert!(a.relative_residual(&s.x, &b) < 1e-12);
        // Without points the default is AMD, with the same answer up to rounding.
        let plain = SpdMatrix { points: None, ..a.clone().ordered_by(FillOrdering::Amd) };
        let t = plain.solve(&b, Backend::FaerLlt).unwrap();
        assert_eq!((t.ordering, t.factor_nnz), (Some(FillOrdering::Amd), Some(fills[1])));
        assert!(s.x.iter().zip(&t.x).all(|(p, q)| (p - q).abs() <= 1e-12 * (1.0 + q.abs())));
        assert!(plain.analyse(FillOrdering::NestedDissection).is_err());
    }

    #[test]
    fn indefinite_matrix_is_refused_by_cholesky() {
        let a = SpdMatrix::from_lower_triplets(2, &[(0, 0, 1.0), (1, 0, 2.0), (1, 1, 1.0)]);
        assert_eq!(a.solve(&[1.0, 1.0], Backend::FaerLlt).unwrap_err(), BackendError::NotPositiveDefinite);
        assert_eq!(a.solve(&[1.0, 1.0], Backend::NalgebraCholesky).unwrap_err(), BackendError::NotPositiveDefinite);
    }

    #[test]
    fn duplicates_are_summed_and_matvec_is_symmetric() {
        let a = SpdMatrix::from_lower_triplets(2, &[(0, 0, 1.0), (0, 0, 1.0), (1, 0, -1.0), (1, 1, 3.0)]);
        assert_eq!(a.matvec(&[1.0, 0.0]), vec![2.0, -1.0]);
        assert_eq!(a.matvec(&[0.0, 1.0]), vec![-1.0, 3.0]);
        assert_eq!(a.diagonal(), vec![2.0, 3.0]);
    }
}
