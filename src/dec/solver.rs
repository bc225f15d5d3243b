//! Sparse symmetric positive definite solves for the DEC Laplacian.
//!
//! The system is stored once, as the lower triangle of a CSC matrix ([`SpdMatrix`]), and any
//! of three back ends solves it ([`Backend`]):
//!
//! - [`Backend::FaerLlt`], the default: faer's sparse Cholesky `L Lᵀ` with its approximate
//!   minimum degree (AMD) fill-reducing ordering (supernodal when the fill is large). The
//!   ordering makes the fill, hence the time, independent of the vertex numbering. Run
//!   sequentially ([`faer::Par::Seq`]) so that the same input gives the same bits on any
//!   number of threads.
//! - [`Backend::NalgebraCholesky`]: `nalgebra-sparse`'s CSC Cholesky in the given order (no
//!   fill-reducing ordering). Kept only as the yardstick the benches compare against.
//! - [`Backend::JacobiCg`]: conjugate gradients with the diagonal as preconditioner, the
//!   fallback when Cholesky meets a non-positive pivot (some `⋆1 < 0`): CG may still converge
//!   on an indefinite system, and the caller checks the residual either way.
//!
//! No back end vouches for its own answer: [`SpdMatrix::relative_residual`] is computed after
//! every solve by the caller ([`super::poisson`]) and a solution is only returned with it.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{factorize_symbolic_cholesky, SymbolicCholesky, SymmetricOrdering};
use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use faer::{Conj, MatMut, Par, Side};
use serde::Serialize;

/// The relative residual CG aims for: a tenth of what a returned solution may have, so that
/// the independent residual check after the solve does not fail by rounding.
pub const CG_TARGET: f64 = 1e-11;

/// A symmetric matrix, lower triangle (diagonal included) in CSC with sorted row indices.
#[derive(Clone, Debug)]
pub struct SpdMatrix {
    lower: SparseColMat<usize, f64>,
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
    pub x: Vec<f64>,
    /// CG iterations (`None` for a factorization).
    pub iterations: Option<usize>,
    /// Stored entries of the Cholesky factor (the fill), when one was computed.
    pub factor_nnz: Option<usize>,
}

/// Why a back end gave no answer.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BackendError {
    #[error("Cholesky met a non-positive pivot: the matrix is not (numerically) positive definite")]
    NotPositiveDefinite,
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
        SpdMatrix { lower: SparseColMat::new(symbolic, values) }
    }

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
        assert_eq!(b.len(), self.n());
        match backend {
            Backend::FaerLlt => self.solve_faer(b),
            Backend::NalgebraCholesky => {
                let chol = nalgebra_sparse::factorization::CscCholesky::factor(&self.to_nalgebra())
                    .map_err(|_| BackendError::NotPositiveDefinite)?;
                let factor_nnz = chol.l().nnz();
                let x = chol.solve(&nalgebra::DVector::from_column_slice(b));
                Ok(RawSolve {
                    x: x.column(0).iter().copied().collect(),
                    iterations: None,
                    factor_nnz: Some(factor_nnz),
                })
            }
            Backend::JacobiCg => {
                let (x, it) = self.jacobi_cg(b, 20 * self.n() + 100);
                Ok(RawSolve {
                    x,
                    iterations: Some(it),
                    factor_nnz: None,
                })
            }
        }
    }

    /// The AMD-ordered symbolic factorization (the fill pattern).
    pub fn symbolic_cholesky(&self) -> Result<SymbolicCholesky<usize>, BackendError> {
        factorize_symbolic_cholesky(self.lower.symbolic(), Side::Lower, SymmetricOrdering::Amd, Default::default())
            .map_err(|e| BackendError::Other(format!("{e:?}")))
    }

    fn solve_faer(&self, b: &[f64]) -> Result<RawSolve, BackendError> {
        let other = |e: faer::dyn_stack::mem::AllocError| BackendError::Other(format!("{e:?}"));
        let symbolic = self.symbolic_cholesky()?;
        let par = Par::Seq;
        let mut values = vec![0.0f64; symbolic.len_val()];
        let mut mem = MemBuffer::try_new(symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default()))
            .map_err(other)?;
        let llt = symbolic
            .factorize_numeric_llt(
                &mut values,
                self.lower.as_ref(),
                Side::Lower,
                Default::default(),
                par,
                MemStack::new(&mut mem),
                Default::default(),
            )
            // The numeric factorization's only error is a non-positive pivot.
            .map_err(|_| BackendError::NotPositiveDefinite)?;
        let mut x = b.to_vec();
        let mut mem = MemBuffer::try_new(symbolic.solve_in_place_scratch::<f64>(1, par)).map_err(other)?;
        let n = self.n();
        llt.solve_in_place_with_conj(Conj::No, MatMut::from_column_major_slice_mut(&mut x, n, 1), par, MemStack::new(&mut mem));
        Ok(RawSolve {
            x,
            iterations: None,
            factor_nnz: Some(symbolic.len_val()),
        })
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
