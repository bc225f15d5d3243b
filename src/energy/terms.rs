//! The local kernel: one triangle's per-edge energy terms, from its 9 inputs.
//!
//! Everything an energy family needs from a triangle is, per edge `k`: the sum over both
//! directions of `d³h` and of `d h³` (from which all three stars are linear combinations), the
//! height numerator `H_k` (whose sign the theory family and the boundary policies read), and
//! the triangle's area (for the normalization).

use super::spec::{EnergySpec, Normalization, Star};
use crate::geometry::{triangle_geometry, EdgeData, TriangleGeometry, ZeroArea};
use crate::scalar::Scalar;

/// `Σ d³h` and `Σ d h³` over the two half-edges of one edge of one triangle:
/// `Σ d³h = H (D_ij³ + D_ji³) / (8 L⁴)` and `Σ d h³ = H³ / L²` ([SPEC §2](crate::docs::spec), rational form).
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeMoments<S> {
    /// `Σ d³h` over the edge's two half-edges.
    pub d3h: S,
    /// `Σ d h³` over the edge's two half-edges.
    pub dh3: S,
}

impl<S: Scalar> EdgeMoments<S> {
    /// The moments of one edge's data.
    #[inline(always)]
    pub fn of(e: &EdgeData<S>) -> Self {
        let l4 = e.len2.square();
        let d3 = e.d_num[0].cube() + e.d_num[1].cube();
        EdgeMoments {
            d3h: e.h_num.clone() * d3 / (S::from_f64(8.0) * l4),
            dh3: e.h_num.cube() / e.len2.clone(),
        }
    }

    /// The star-`p` energy of this edge in this triangle, `E_p(σ, Δ)`.
    #[inline(always)]
    pub fn star_term(&self, star: Star) -> S {
        let (cp, cq) = star.twelfths();
        (S::from_i64(cp) * self.d3h.clone() + S::from_i64(cq) * self.dh3.clone()) / S::from_i64(12)
    }

    /// `E_p(σ, Δ)` times the triangle's normalizer (see [`LocalTerms::normalizer`]), before any
    /// sign is applied.
    #[inline(always)]
    pub fn edge_value(&self, spec: &EnergySpec, normalizer: Option<&S>) -> S {
        let v = self.star_term(spec.star);
        match normalizer {
            Some(n) => v * n.clone(),
            None => v,
        }
    }
}

/// The per-edge data of one triangle that every family is assembled from.
#[derive(Clone, Debug, PartialEq)]
pub struct LocalTerms<S> {
    /// The triangle's area, weighted circumcenter and edges.
    pub geometry: TriangleGeometry<S>,
    /// The moments of edge `k`, opposite local vertex `k`.
    pub moments: [EdgeMoments<S>; 3],
}

impl<S: Scalar> LocalTerms<S> {
    /// The terms of the triangle with corners `x` and weights `w`; [`ZeroArea`] when it is flat.
    #[inline(always)]
    pub fn new(x: &[[S; 2]; 3], w: &[S; 3]) -> Result<Self, ZeroArea> {
        let geometry = triangle_geometry(x, w)?;
        // An array literal of an inlined function builds the moments in place (see
        // `triangle_geometry`).
        let e = &geometry.edges;
        let moments = [EdgeMoments::of(&e[0]), EdgeMoments::of(&e[1]), EdgeMoments::of(&e[2])];
        Ok(LocalTerms { geometry, moments })
    }

    /// `H_k` of edge `k`: its sign is the sign of `h_k`.
    #[inline(always)]
    pub fn h_num(&self, k: usize) -> &S {
        &self.geometry.edges[k].h_num
    }

    /// The factor every contribution of this triangle is multiplied by: 1, `1/a` or `1/a²`.
    #[inline(always)]
    pub fn normalizer(&self, normalization: Normalization) -> Option<S> {
        normalization.factor(&self.geometry.doubled_signed_area)
    }

    /// `E_p(σ_k, Δ)`, normalized as `spec` says, before any sign is applied.
    #[inline(always)]
    pub fn edge_value(&self, k: usize, spec: &EnergySpec, normalizer: Option<&S>) -> S {
        self.moments[k].edge_value(spec, normalizer)
    }
}
