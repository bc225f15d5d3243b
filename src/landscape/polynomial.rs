//! \[M\]'s barrier polynomial (\[M\] §6, Thm 6.2), exactly.
//!
//! For each link edge `e_ij` (endpoints `a = x_i`, `b = x_j`, length `L`) of the moving vertex
//! `x_k`, put the edge on an axis with `s_i = 0`, `s_j = L`. \[M\]'s polynomial is then
//! `p_ij(u) = L u (u - L) - w_i (u - L) + w_j u - w_k L`, and with `u = τ L`,
//! `p_ij = L · q(τ)` where
//!
//! `q(τ) = L² τ² + (w_j - w_i - L²) τ + (w_i - w_k)`
//!
//! has **rational** coefficients (`L²` is rational), so its roots are exact when the
//! discriminant is a rational square and MPFR-accurate otherwise. With equal weights the roots
//! are `τ = 0, 1`: the edge's endpoints.
//!
//! ```
//! use hotmesh::landscape::barrier_polynomial;
//! use hotmesh::testmeshes::{fig51, FIG51_FREE};
//! // One polynomial p_ij per link edge of the free vertex.
//! let polys = barrier_polynomial(&fig51(), FIG51_FREE);
//! assert_eq!(polys.len(), 4);
//! ```

use crate::mesh::{LabeledMesh, VertexId};
use crate::scalar::{Exact, Mpfr256, Real, Scalar};
use rug::{Float, Rational};
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;

/// \[M\]'s `p_ij` for one link edge, as `p_ij = L q(τ)`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BarrierPolynomial {
    /// The link edge `(i, j)` as the patch orients it.
    pub link_edge: (usize, usize),
    /// The edge's first vertex, `x_i`.
    pub a: [f64; 2],
    /// Its second, `x_j`.
    pub b: [f64; 2],
    /// `w_i, w_j, w_k`.
    pub weights: [f64; 3],
    /// `[c0, c1, c2]` of `q(τ) = c2 τ² + c1 τ + c0`, exact fractions.
    pub q_coefficients: [String; 3],
    /// Real roots in `τ` (`u = τ L` along the edge from `a`), ascending.
    pub roots_tau: Vec<f64>,
    /// The roots as exact fractions when the discriminant is a rational square.
    pub roots_tau_exact: Option<Vec<String>>,
    /// The root points `a + τ (b - a)`.
    pub root_points: Vec<[f64; 2]>,
}

/// `c0 + τ (c1 + τ c2)`.
fn eval_q<S: Scalar>(c: &[S; 3], tau: &S) -> S {
    c[0].clone() + tau.clone() * (c[1].clone() + tau.clone() * c[2].clone())
}

/// `(b − a)·(p − a) / l2`: the parameter of `p`'s projection onto the line `a → b`.
fn tau_along<S: Scalar>(a: &[S; 2], b: &[S; 2], l2: &S, p: &[S; 2]) -> S {
    let (dx, dy) = (b[0].clone() - a[0].clone(), b[1].clone() - a[1].clone());
    (dx * (p[0].clone() - a[0].clone()) + dy * (p[1].clone() - a[1].clone())) / l2.clone()
}

/// `q(τ)` of one link edge `a → b` with weights `w_i, w_j` and centre weight `w_k`, exactly:
/// `p_ij = L q(τ)` at the point `a + τ (b − a)`, with
/// `q(τ) = L² τ² + (w_j − w_i − L²) τ + (w_i − w_k)`. The one definition of \[M\] Thm 6.2's
/// polynomial: the barrier analysis, the corner search and the root search of
/// [`crate::study::barrier_search`] all evaluate it through here.
#[derive(Clone, Debug)]
pub(crate) struct EdgeQuadratic {
    pub(crate) a: [Exact; 2],
    pub(crate) b: [Exact; 2],
    /// `[c0, c1, c2]` of `q(τ) = c2 τ² + c1 τ + c0`; `c2 = L²`.
    pub(crate) coeffs: [Exact; 3],
}

impl EdgeQuadratic {
    pub(crate) fn new(a: &[Exact; 2], b: &[Exact; 2], wi: &Exact, wj: &Exact, wk: &Exact) -> Self {
        let l2 = (b[0].clone() - a[0].clone()).square() + (b[1].clone() - a[1].clone()).square();
        let coeffs = [wi.clone() - wk.clone(), wj.clone() - wi.clone() - l2.clone(), l2];
        EdgeQuadratic { a: a.clone(), b: b.clone(), coeffs }
    }
    fn direction(&self) -> [Exact; 2] {
        [self.b[0].clone() - self.a[0].clone(), self.b[1].clone() - self.a[1].clone()]
    }
    fn from_a(&self, p: &[Exact; 2]) -> [Exact; 2] {
        [p[0].clone() - self.a[0].clone(), p[1].clone() - self.a[1].clone()]
    }
    /// `q(τ)`.
    pub(crate) fn eval(&self, tau: &Exact) -> Exact {
        eval_q(&self.coeffs, tau)
    }
    /// The parameter of `p`'s projection onto the edge's line: `(b − a)·(p − a) / L²`.
    pub(crate) fn tau_of(&self, p: &[Exact; 2]) -> Exact {
        tau_along(&self.a, &self.b, &self.coeffs[2], p)
    }
    /// `q` at the projection of `p`.
    pub(crate) fn at_point(&self, p: &[Exact; 2]) -> Exact {
        self.eval(&self.tau_of(p))
    }
    /// `q` at the projection of an MPFR point (a root that is not rational), in MPFR.
    pub(crate) fn at_mpfr_point(&self, p: &[Mpfr256; 2]) -> Mpfr256 {
        let (a, b, c) = (self.a.clone().map(|x| to_mpfr(&x)), self.b.clone().map(|x| to_mpfr(&x)), self.coeffs.clone().map(|x| to_mpfr(&x)));
        eval_q(&c, &tau_along(&a, &b, &c[2], p))
    }
    /// Whether `p` lies on the edge's line, exactly.
    pub(crate) fn on_line(&self, p: &[Exact; 2]) -> bool {
        crate::geometry::cross(&self.direction(), &self.from_a(p)).is_zero()
    }
    /// The point `a + τ (b − a)`.
    pub(crate) fn point_at(&self, tau: &Exact) -> [Exact; 2] {
        [0, 1].map(|c| self.a[c].clone() + tau.clone() * (self.b[c].clone() - self.a[c].clone()))
    }
    /// The centre weight `w_k` for which `q(τ) = 0`: `q` is `w_i − w_k` plus terms free of
    /// `w_k`, so it is `q(τ)` evaluated with `w_k = 0`. (Used by `study::barrier_search`, which
    /// the `solver` feature builds.)
    #[cfg(feature = "solver")]
    pub(crate) fn centre_weight_vanishing_at(a: &[Exact; 2], b: &[Exact; 2], wi: &Exact, wj: &Exact, tau: &Exact) -> Exact {
        EdgeQuadratic::new(a, b, wi, wj, &Exact::zero()).eval(tau)
    }
}

pub(crate) fn to_mpfr(x: &Exact) -> Mpfr256 {
    crate::scalar::Mpfr(Float::with_val(256, x.as_rational()))
}

/// Roots of `c2 τ² + c1 τ + c0` (`c2 = L² > 0`): exact when possible, and in MPFR.
pub(crate) fn q_roots(c: &[Exact; 3]) -> (Vec<Mpfr256>, Option<Vec<Exact>>) {
    let disc = c[1].square() - Exact::from_i64(4) * c[0].clone() * c[2].clone();
    match disc.sign() {
        Ordering::Less => (vec![], Some(vec![])),
        Ordering::Equal => {
            let r = -c[1].clone() / (Exact::from_i64(2) * c[2].clone());
            (vec![to_mpfr(&r)], Some(vec![r]))
        }
        Ordering::Greater => {
            let two_a = Exact::from_i64(2) * c[2].clone();
            let (num, den) = disc.as_rational().clone().into_numer_denom();
            let exact = if num.is_perfect_square() && den.is_perfect_square() {
                let s = Exact(Rational::from((num.sqrt(), den.sqrt())));
                Some(vec![(-c[1].clone() - s.clone()) / two_a.clone(), (-c[1].clone() + s) / two_a.clone()])
            } else {
                None
            };
            let sq = to_mpfr(&disc).sqrt_real();
            let mb = to_mpfr(&-c[1].clone());
            let ta = to_mpfr(&two_a);
            let mut roots = vec![(mb.clone() - sq.clone()) / ta.clone(), (mb + sq) / ta];
            if let Some(e) = &exact {
                roots = e.iter().map(to_mpfr).collect();
            }
            (roots, exact)
        }
    }
}

/// The barrier polynomial of every link edge of `v`.
pub fn barrier_polynomial(mesh: &LabeledMesh, v: VertexId) -> Vec<BarrierPolynomial> {
    let patch = mesh.patch(v);
    let ex = |u: VertexId| mesh.point(u).map(Exact::from_f64);
    let wk = Exact::from_f64(mesh.weight(v));
    patch
        .link_edges
        .iter()
        .map(|&(i, j)| {
            let (a, b) = (ex(i), ex(j));
            let c = EdgeQuadratic::new(&a, &b, &Exact::from_f64(mesh.weight(i)), &Exact::from_f64(mesh.weight(j)), &wk).coeffs;
            let (roots, exact) = q_roots(&c);
            let pa = mesh.point(i);
            let pb = mesh.point(j);
            BarrierPolynomial {
                link_edge: (i.index(), j.index()),
                a: pa,
                b: pb,
                weights: [mesh.weight(i), mesh.weight(j), mesh.weight(v)],
                q_coefficients: c.clone().map(|x| x.to_fraction_string()),
                roots_tau: roots.iter().map(Scalar::to_f64).collect(),
                roots_tau_exact: exact.map(|e| e.iter().map(Exact::to_fraction_string).collect()),
                root_points: roots
                    .iter()
                    .map(|t| {
                        let t = t.to_f64();
                        [pa[0] + t * (pb[0] - pa[0]), pa[1] + t * (pb[1] - pa[1])]
                    })
                    .collect(),
            }
        })
        .collect()
}
