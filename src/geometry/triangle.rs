//! The weighted circumcenter and the rational quantities of [SPEC §2](crate::docs::spec).
//!
//! For edge `e_ij` (opposite `x_k`) with `u = x_j - x_i` and `L² = |u|²`:
//!
//! - `D_ij = L² + w_i - w_j`, so `d_ij = D_ij / (2L)` and `d_ji = D_ji / (2L)`;
//! - `H_k = sgn(A) · cross(u, c - x_i)`, so `h_k = H_k / L`;
//!
//! where `A` is twice the signed area and `c` the weighted circumcenter. `sgn(A)` makes `h_k`
//! positive exactly when `c` and `x_k` are on the same side of the edge, whatever the triangle's
//! orientation. No square root appears, so the exact backend evaluates all of this exactly.

use crate::scalar::{Real, Scalar};
use std::cmp::Ordering;

/// A triangle of zero area: `d`, `h` and every energy are undefined there.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("zero-area triangle: the weighted circumcenter is undefined")]
pub struct ZeroArea;

/// `a.x b.y - a.y b.x`.
#[inline(always)]
pub fn cross<S: Scalar>(a: &[S; 2], b: &[S; 2]) -> S {
    a[0].clone() * b[1].clone() - a[1].clone() * b[0].clone()
}

#[inline(always)]
fn sub<S: Scalar>(a: &[S; 2], b: &[S; 2]) -> [S; 2] {
    [a[0].clone() - b[0].clone(), a[1].clone() - b[1].clone()]
}

#[inline(always)]
fn norm2<S: Scalar>(a: &[S; 2]) -> S {
    a[0].clone() * a[0].clone() + a[1].clone() * a[1].clone()
}

/// The rational data of one edge of a triangle, in the triangle's local numbering: edge `k` runs
/// from local vertex `i = k+1` to `j = k+2` (mod 3).
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeData<S> {
    /// `L²`.
    pub len2: S,
    /// `[D_ij, D_ji]`: `2L` times the signed distances from `x_i` and from `x_j` to `w(e_ij)`.
    pub d_num: [S; 2],
    /// `H_k = L h_k`.
    pub h_num: S,
}

impl<S: Real> EdgeData<S> {
    /// `(d_ij, d_ji)`.
    pub fn d(&self) -> (S, S) {
        let two_l = self.len2.sqrt_real() * S::from_f64(2.0);
        (
            self.d_num[0].clone() / two_l.clone(),
            self.d_num[1].clone() / two_l,
        )
    }
    /// The signed height `h_k` of the weighted circumcenter over the edge.
    pub fn h(&self) -> S {
        self.h_num.clone() / self.len2.sqrt_real()
    }
}

/// A triangle's geometry in scalar `S`, computed once and shared by every energy term.
#[derive(Clone, Debug, PartialEq)]
pub struct TriangleGeometry<S> {
    /// `A`: twice the signed area (positive when counter-clockwise).
    pub doubled_signed_area: S,
    /// The weighted circumcenter `w(Δ)`.
    pub circumcenter: [S; 2],
    /// Edge `k` is the one opposite local vertex `k`.
    pub edges: [EdgeData<S>; 3],
}

impl<S: Scalar> TriangleGeometry<S> {
    /// The unsigned area `a(Δ)`.
    pub fn area(&self) -> S {
        self.doubled_signed_area.abs_value() / S::from_f64(2.0)
    }
    /// The orientation: `Greater` counter-clockwise, `Less` clockwise, `Equal` flat (the sign of the computed area, not an exact predicate).
    pub fn orientation(&self) -> Ordering {
        self.doubled_signed_area.sign()
    }
}

/// Computes the weighted circumcenter and the per-edge rational data of the triangle
/// `(x[0], x[1], x[2])` with weights `w`.
///
/// The circumcenter solves `2 c·(x_j - x_0) = |x_j|² - |x_0|² - w_j + w_0` for `j = 1, 2`;
/// relative to `x_0` that is `r = (β e1⊥ - α e2⊥) / A` with `e_j = x_j - x_0`,
/// `α = (|e1|² + w0 - w1)/2`, `β = (|e2|² + w0 - w2)/2` and `p⊥ = (-p.y, p.x)`.
#[inline(always)]
pub fn triangle_geometry<S: Scalar>(
    x: &[[S; 2]; 3],
    w: &[S; 3],
) -> Result<TriangleGeometry<S>, ZeroArea> {
    let e1 = sub(&x[1], &x[0]);
    let e2 = sub(&x[2], &x[0]);
    let a = cross(&e1, &e2);
    let orientation = a.sign();
    if orientation == Ordering::Equal {
        return Err(ZeroArea);
    }
    let half = S::from_f64(0.5);
    let alpha = (norm2(&e1) + w[0].clone() - w[1].clone()) * half.clone();
    let beta = (norm2(&e2) + w[0].clone() - w[2].clone()) * half;
    let inv_a = S::one() / a.clone();
    // r = (β e1⊥ - α e2⊥)/A, with e⊥ = (-e.y, e.x).
    let r = [
        (alpha.clone() * e2[1].clone() - beta.clone() * e1[1].clone()) * inv_a.clone(),
        (beta * e1[0].clone() - alpha * e2[0].clone()) * inv_a,
    ];
    let circumcenter = [
        r[0].clone() + x[0][0].clone(),
        r[1].clone() + x[0][1].clone(),
    ];
    // Positions relative to x_0 keep the edge vectors and `c - x_i` small and well scaled.
    let rel: [[S; 2]; 3] = [[S::zero(), S::zero()], e1, e2];
    // An array literal of an inlined function, not `std::array::from_fn` of a closure: the
    // edges are built in place (a closure call moves each, 320 bytes for a 9-tangent forward
    // dual), and inside a caller compiled for AVX2 (a closure is compiled apart, without it).
    let flip = orientation == Ordering::Less;
    let edges = [edge_data(0, &rel, &r, w, flip), edge_data(1, &rel, &r, w, flip), edge_data(2, &rel, &r, w, flip)];
    Ok(TriangleGeometry {
        doubled_signed_area: a,
        circumcenter,
        edges,
    })
}

/// Edge `k` of a triangle with vertices `rel` (relative to `x_0`), weights `w` and circumcenter
/// `r` (relative to `x_0`); `flip` for a clockwise triangle.
#[inline(always)]
fn edge_data<S: Scalar>(k: usize, rel: &[[S; 2]; 3], r: &[S; 2], w: &[S; 3], flip: bool) -> EdgeData<S> {
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    let u = sub(&rel[j], &rel[i]);
    let s = sub(r, &rel[i]);
    let len2 = norm2(&u);
    let dw = w[i].clone() - w[j].clone();
    let h = cross(&u, &s);
    let h_num = if flip { -h } else { h };
    EdgeData {
        d_num: [len2.clone() + dw.clone(), len2.clone() - dw],
        len2,
        h_num,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scalar::Exact;

    fn q(x: f64) -> Exact {
        Exact::from_f64(x)
    }

    #[test]
    fn circumcenter_has_equal_power_to_all_vertices() {
        let x = [[q(0.0), q(0.0)], [q(3.0), q(0.5)], [q(1.0), q(2.0)]];
        let w = [q(0.25), q(-1.0), q(0.5)];
        let g = triangle_geometry(&x, &w).unwrap();
        let power = |v: usize| norm2(&sub(&g.circumcenter, &x[v])) - w[v].clone();
        assert_eq!(power(0), power(1));
        assert_eq!(power(1), power(2));
    }

    #[test]
    fn heights_do_not_depend_on_orientation() {
        let x: [[f64; 2]; 3] = [[0.0, 0.0], [3.0, 0.5], [1.0, 2.0]];
        let w: [f64; 3] = [0.25, -1.0, 0.5];
        let ccw = triangle_geometry(&x, &w).unwrap();
        let cw = triangle_geometry(&[x[0], x[2], x[1]], &[w[0], w[2], w[1]]).unwrap();
        // Edge 0 of the first (x1→x2) is edge 0 of the second reversed (x2→x1).
        assert!((ccw.edges[0].h_num - cw.edges[0].h_num).abs() < 1e-12);
        assert!((ccw.edges[0].d_num[0] - cw.edges[0].d_num[1]).abs() < 1e-12);
    }

    #[test]
    fn zero_area_is_an_error() {
        let x: [[f64; 2]; 3] = [[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]];
        assert_eq!(triangle_geometry(&x, &[0.0; 3]), Err(ZeroArea));
    }
}
