//! The weighted primal–dual diagonal Hodge stars of [SPEC §7](crate::docs::spec) (\[G\], \[H\]).
//!
//! Per triangle, from [`triangle_geometry`] (edge `k` opposite local vertex `k`, from local
//! `i = k+1` to `j = k+2`, `d_ij = D_ij/(2L)`, `h_k = H_k/L`):
//!
//! - `⋆1(σ) += h_k / L = H_k / L²` (an interior edge gets `(h_k + h_l)/L`, a boundary edge its one
//!   `h_k/L`);
//! - `⋆0(i) += ½ d_ij h_k = D_ij H_k / (4 L²)` and `⋆0(j) += D_ji H_k / (4 L²)`: the signed
//!   area of the two right triangles `x_i, w(σ), c` and `x_j, w(σ), c`;
//! - `⋆2(Δ) = 1/a(Δ)`.
//!
//! No square root appears, so the stars are rational in the inputs and this one kernel runs in
//! every backend (`f64`, MPFR, exact rationals).
//!
//! **Sum of ⋆0.** Per triangle, `Σ_k ½ L_k h_k = a(Δ)` for any weights (the three triangles
//! `c, x_i, x_j` tile `Δ` with signs, whether `c` is inside or not), and the two halves `d_ij`,
//! `d_ji` add to `L`. So `Σ_v ⋆0(v) = Σ_Δ a(Δ)`: the area of the domain for any weights and any
//! boundary, with the boundary edges' single `h` (tested exactly in `tests/suite/dec.rs`). The
//! individual ⋆0 may be negative (weighted cells, obtuse hull triangles); on an inverted mesh
//! the sum is the sum of *unsigned* areas, not the covered area.
//!
//! ```
//! use hotmesh::dec::hodge_stars;
//! use hotmesh::scalar::{Exact, Scalar};
//! // In exact arithmetic the (signed) dual cells tile the mesh: Σ ⋆0 is its area.
//! let mesh = hotmesh::testmeshes::random_delaunay(1, 30, 1e-3)?;
//! let stars = hodge_stars::<Exact>(&mesh)?;
//! let total = stars.star0.iter().fold(Exact::zero(), |s, a| s + a.clone()).to_f64();
//! let area: f64 = mesh.topology.triangle_ids().map(|t| mesh.doubled_signed_area(t) / 2.0).sum();
//! assert!((total - area).abs() <= 1e-12 * area);
//! # Ok::<(), hotmesh::Error>(())
//! ```

use crate::geometry::{triangle_geometry, ZeroArea};
use crate::mesh::{EdgeId, LabeledMesh, TriangleId, VertexId};
use crate::scalar::Scalar;

use super::DecError;

/// The three diagonal Hodge stars of a mesh, indexed by vertex, edge and triangle id.
#[derive(Clone, Debug, PartialEq)]
pub struct HodgeStars<S> {
    /// Signed dual (power-cell) areas, one per vertex.
    pub star0: Vec<S>,
    /// `|⋆σ| / |σ|`, one per edge (the edge order of [`crate::mesh::Topology::edges`]).
    pub star1: Vec<S>,
    /// `1/a(Δ)`, one per triangle.
    pub star2: Vec<S>,
}

impl<S: Scalar> HodgeStars<S> {
    /// `⋆0` of vertex `v`: its (signed) power-cell area.
    pub fn star0(&self, v: VertexId) -> &S {
        &self.star0[v.index()]
    }
    /// `⋆1` of edge `e`: its dual edge's signed length over its length.
    pub fn star1(&self, e: EdgeId) -> &S {
        &self.star1[e.index()]
    }
    /// `⋆2` of triangle `t`: one over its area.
    pub fn star2(&self, t: TriangleId) -> &S {
        &self.star2[t.index()]
    }
    /// Edges with `⋆1 ≤ 0` (where the Laplacian may stop being positive definite).
    pub fn nonpositive_star1(&self) -> Vec<EdgeId> {
        self.star1
            .iter()
            .enumerate()
            .filter(|(_, s)| s.sign() != std::cmp::Ordering::Greater)
            .map(|(e, _)| EdgeId::new(e))
            .collect()
    }
}

/// The f64 stars, refused when one is not finite ([`DecError::NotFinite`]): coordinates near
/// the ends of f64's range (a mesh scaled by 1e120, or by 1e-160) overflow or underflow the
/// squared lengths, and every number computed from such stars would be NaN.
pub fn finite_hodge_stars(mesh: &LabeledMesh) -> Result<HodgeStars<f64>, DecError> {
    let stars = hodge_stars::<f64>(mesh)?;
    for (star, values) in [(0, &stars.star0), (1, &stars.star1), (2, &stars.star2)] {
        if let Some(index) = values.iter().position(|v| !v.is_finite()) {
            return Err(DecError::NotFinite { star, index, value: values[index] });
        }
    }
    Ok(stars)
}

/// One triangle's contributions to the stars, in its local numbering: `star1[k]` to the edge
/// opposite local vertex `k`, `star0[v]` to local vertex `v`, and `star2 = 1/a(Δ)`. The stars of
/// a mesh are the sums of these ([`hodge_stars`]); the adjoint gradient of the DEC error
/// ([`super::dec_error()`]) differentiates this same kernel in dual numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct TriangleStars<S> {
    /// Each corner's share of its vertex's `⋆0`.
    pub star0: [S; 3],
    /// Each edge's share of its `⋆1` (edge `k` opposite corner `k`).
    pub star1: [S; 3],
    /// `⋆2`: one over the area.
    pub star2: S,
}

/// The star contributions of the triangle with points `x` and weights `w`.
pub fn triangle_stars<S: Scalar>(x: &[[S; 2]; 3], w: &[S; 3]) -> Result<TriangleStars<S>, ZeroArea> {
    let g = triangle_geometry(x, w)?;
    let quarter = S::from_f64(0.25);
    let mut star0: [S; 3] = std::array::from_fn(|_| S::zero());
    let star1: [S; 3] = std::array::from_fn(|k| {
        let ed = &g.edges[k];
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let h_over_l = ed.h_num.clone() / ed.len2.clone();
        let q = h_over_l.clone() * quarter.clone();
        star0[i] = star0[i].clone() + ed.d_num[0].clone() * q.clone();
        star0[j] = star0[j].clone() + ed.d_num[1].clone() * q;
        h_over_l
    });
    Ok(TriangleStars { star0, star1, star2: S::one() / g.area() })
}

/// The stars in any scalar: positions and weights are converted with `S::from_f64` (exact for
/// the exact and MPFR backends). A zero-area triangle is [`DecError::ZeroArea`].
pub fn hodge_stars<S: Scalar>(mesh: &LabeledMesh) -> Result<HodgeStars<S>, DecError> {
    let topo = &mesh.topology;
    let mut star0 = vec![S::zero(); mesh.n_vertices()];
    let mut star1 = vec![S::zero(); topo.n_edges()];
    let mut star2 = Vec::with_capacity(topo.n_triangles());
    for t in topo.triangle_ids() {
        let tri = topo.triangle(t);
        let x = tri.map(|v| {
            let p = mesh.point(v);
            [S::from_f64(p[0]), S::from_f64(p[1])]
        });
        let w = tri.map(|v| S::from_f64(mesh.weight(v)));
        let ts = triangle_stars(&x, &w).map_err(|ZeroArea| DecError::ZeroArea {
            triangle: t.index(),
        })?;
        let edges = topo.triangle_edges(t);
        for k in 0..3 {
            let (e, v) = (edges[k].index(), tri[k].index());
            star1[e] = star1[e].clone() + ts.star1[k].clone();
            star0[v] = star0[v].clone() + ts.star0[k].clone();
        }
        star2.push(ts.star2);
    }
    Ok(HodgeStars {
        star0,
        star1,
        star2,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scalar::Exact;

    #[test]
    fn equilateral_triangle_stars() {
        let m = crate::testmeshes::equilateral_triangle();
        let s = hodge_stars::<f64>(&m).unwrap();
        let area = 3f64.sqrt() / 4.0;
        for a in &s.star0 {
            assert!((a - area / 3.0).abs() < 1e-15); // the circumcenter is the centroid
        }
        for e in &s.star1 {
            assert!((e - 1.0 / (2.0 * 3f64.sqrt())).abs() < 1e-15); // cot 60° / 2
        }
        assert!((s.star2[0] - 1.0 / area).abs() < 1e-13);
    }

    #[test]
    fn weighted_single_triangle_cells_tile_exactly() {
        let m = LabeledMesh::from_arrays(
            &[[0.0, 0.0], [3.0, 0.5], [1.0, 2.0]],
            Some(&[0.25, -1.0, 0.5]),
            &[[0, 1, 2]],
        )
        .unwrap();
        let s = hodge_stars::<Exact>(&m).unwrap();
        let sum = s.star0.iter().cloned().fold(Exact::zero(), |a, b| a + b);
        assert_eq!(sum, Exact::one() / s.star2[0].clone());
    }
}
