//! What the stars of a mesh say about it: where a star is ≤ 0, `Σ⋆0` against the mesh's area,
//! and why a ⋆0-weighted error can exceed the max error (hull slivers).
//!
//! `Σ_v ⋆0(v)` equals the mesh's area for any weights (the signed cells tile; see
//! [`super::stars`]), so the sum alone never reveals a bad dual. What does is `Σ|⋆0|`: when a
//! triangle's (weighted) circumcenter lies outside the mesh across a boundary edge (the
//! boundary edge has `⋆1 < 0`, as the thin triangles along the convex hull of uniform random
//! points do), the dual cells of interior vertices reach outside the domain, boundary cells
//! turn negative to compensate, and `Σ|⋆0|` exceeds the area. Every weighted L2 norm then
//! weighs vertices by more area than the domain has: `sqrt(Σ|⋆0| e²) ≤ sqrt(Σ|⋆0|) · max|e|`,
//! which is larger than `sqrt(area) · max|e|` — how the `|⋆0|`-weighted L2 error can exceed the
//! max error on a unit-area domain.
//!
//! ```
//! use hotmesh::dec::{finite_hodge_stars, StarSummary};
//! let mesh = hotmesh::testmeshes::random_delaunay(4, 200, 0.0)?;
//! let summary = StarSummary::new(&mesh, &finite_hodge_stars(&mesh)?);
//! // Σ⋆0 equals the area up to its rigorous bounds.
//! assert!((summary.star0_sum - summary.mesh_area).abs() <= summary.star0_sum_bound + summary.mesh_area_bound);
//! # Ok::<(), hotmesh::Error>(())
//! ```

use super::stars::{hodge_stars, HodgeStars};
use crate::energy::{Bounded, Vouching};
use crate::mesh::LabeledMesh;
use crate::scalar::{Exact, Scalar};
use serde::Serialize;

/// What `hotmesh dec` reports of a mesh's Hodge stars: sums with rigorous bounds and the
/// non-positive stars, decided exactly.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StarSummary {
    /// Vertices.
    pub n_vertices: usize,
    /// Edges.
    pub n_edges: usize,
    /// Triangles.
    pub n_triangles: usize,
    /// `Σ_v ⋆0(v)` (sum in vertex order) and a rigorous bound on its error.
    pub star0_sum: f64,
    /// See `star0_sum`.
    pub star0_sum_bound: f64,
    /// `Σ_v |⋆0(v)|`, and its bound.
    pub star0_abs_sum: f64,
    /// See `star0_abs_sum`.
    pub star0_abs_sum_bound: f64,
    /// `Σ_Δ |a(Δ)|`, the area the mesh covers when it is not inverted, and its bound.
    pub mesh_area: f64,
    /// See `mesh_area`.
    pub mesh_area_bound: f64,
    /// How many stars' signs the f64 running bound could not decide, so that the exact stars
    /// decided them (the lists below are exact either way).
    pub signs_decided_exactly: usize,
    /// Vertices used by a triangle with `⋆0 ≤ 0`, and how many of them are interior.
    pub nonpositive_star0: Vec<usize>,
    /// See `nonpositive_star0`.
    pub nonpositive_star0_interior: usize,
    /// Edges with `⋆1 ≤ 0`, and how many of them are on the boundary.
    pub nonpositive_star1: Vec<usize>,
    /// See `nonpositive_star1`.
    pub nonpositive_star1_boundary: usize,
    /// Triangles with `⋆2 ≤ 0` (inverted: `⋆2 = 1/a` with the signed area).
    pub nonpositive_star2: Vec<usize>,
    /// The farthest a triangle's weighted circumcenter lies outside the mesh, across a boundary
    /// edge, as a multiple of `sqrt(area / vertices)` (0 when every one is inside).
    pub max_outside_distance: f64,
    /// Plain-language explanations of what the numbers above imply.
    pub notes: Vec<String>,
}

impl StarSummary {
    /// The summary of `mesh`, whose f64 stars are `stars`. Every sign is decided with
    /// certainty and every sum carries its bound: the stars are evaluated again in
    /// `Bounded<f64>` (the same operations, so the same values), and where a bound does not
    /// settle a sign, exactly.
    pub fn new(mesh: &LabeledMesh, stars: &HodgeStars<f64>) -> Self {
        let topo = &mesh.topology;
        let bounded = hodge_stars::<Bounded<f64>>(mesh).ok();
        let uncertain = |xs: &[Bounded<f64>]| xs.iter().filter(|x| !x.sign_is_certain()).count();
        let undecided = bounded.as_ref().map_or(usize::MAX, |b| uncertain(&b.star0) + uncertain(&b.star1) + uncertain(&b.star2));
        let exact = (undecided > 0).then(|| hodge_stars::<Exact>(mesh).ok()).flatten();
        // `x ≤ 0`, certainly: from the bounded value where its sign is certain, else exactly
        // (and from f64 only if neither could be computed, which a mesh with finite stars
        // and no zero-area triangle never needs).
        let nonpositive = |f: f64, b: Option<&Bounded<f64>>, e: Option<&Exact>| match (b, e) {
            (Some(b), _) if b.sign_is_certain() => b.sign() != std::cmp::Ordering::Greater,
            (_, Some(e)) => e.sign() != std::cmp::Ordering::Greater,
            _ => !(f > 0.0),
        };
        let star0_nonpositive = |v: usize| nonpositive(stars.star0[v], bounded.as_ref().map(|b| &b.star0[v]), exact.as_ref().map(|e| &e.star0[v]));
        let star1_nonpositive = |e: usize| nonpositive(stars.star1[e], bounded.as_ref().map(|b| &b.star1[e]), exact.as_ref().map(|x| &x.star1[e]));
        let star2_nonpositive = |t: usize| nonpositive(stars.star2[t], bounded.as_ref().map(|b| &b.star2[t]), exact.as_ref().map(|x| &x.star2[t]));
        let boundary = topo.boundary_vertex_mask();
        let mut used = vec![false; mesh.n_vertices()];
        for t in topo.triangles() {
            for v in t {
                used[v.index()] = true;
            }
        }
        let nonpositive_star0: Vec<usize> =
            (0..mesh.n_vertices()).filter(|&v| used[v] && star0_nonpositive(v)).collect();
        let nonpositive_star0_interior = nonpositive_star0.iter().filter(|&&v| !boundary[v]).count();
        let nonpositive_star1: Vec<usize> = (0..topo.n_edges()).filter(|&e| star1_nonpositive(e)).collect();
        let nonpositive_star1_boundary = nonpositive_star1
            .iter()
            .filter(|&&e| topo.is_boundary_edge(crate::mesh::EdgeId::new(e)))
            .count();
        let nonpositive_star2: Vec<usize> = (0..topo.n_triangles()).filter(|&t| star2_nonpositive(t)).collect();
        // The sums in Bounded<f64>: their printed digits are vouched for by their bounds.
        let area = topo
            .triangle_ids()
            .map(|t| {
                let [a, b, c] = topo.triangle(t).map(|v| mesh.point(v).map(Bounded::<f64>::from_f64));
                let doubled = (b[0].clone() - a[0].clone()) * (c[1].clone() - a[1].clone()) - (b[1].clone() - a[1].clone()) * (c[0].clone() - a[0].clone());
                doubled.abs_value() / Bounded::from_f64(2.0)
            })
            .fold(Bounded::from_f64(0.0), |s, x| s + x);
        let (mesh_area, mesh_area_bound) = area.vouched_f64();
        let spacing = (mesh_area / mesh.n_vertices().max(1) as f64).sqrt();
        // On a boundary edge ⋆1 = h/L with h the signed distance of the circumcenter from the
        // edge (positive inside): h < 0 puts it outside, at distance -⋆1·L.
        let max_outside_distance = topo
            .boundary_edges()
            .map(|e| {
                let [a, b] = topo.edge(e).map(|v| mesh.point(v));
                let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
                (-stars.star1[e.index()] * len).max(0.0) / spacing
            })
            .fold(0.0, f64::max);
        let sum = |abs: bool| -> (f64, f64) {
            match &bounded {
                Some(b) => b.star0.iter().map(|x| if abs { x.clone().abs_value() } else { x.clone() }).fold(Bounded::from_f64(0.0), |s, x| s + x).vouched_f64(),
                None => (f64::NAN, f64::INFINITY),
            }
        };
        let ((star0_sum, star0_sum_bound), (star0_abs_sum, star0_abs_sum_bound)) = (sum(false), sum(true));
        let mut s = StarSummary {
            n_vertices: mesh.n_vertices(),
            n_edges: topo.n_edges(),
            n_triangles: topo.n_triangles(),
            star0_sum,
            star0_sum_bound,
            star0_abs_sum,
            star0_abs_sum_bound,
            mesh_area,
            mesh_area_bound,
            signs_decided_exactly: if exact.is_some() { undecided } else { 0 },
            nonpositive_star0,
            nonpositive_star0_interior,
            nonpositive_star1,
            nonpositive_star1_boundary,
            nonpositive_star2,
            max_outside_distance,
            notes: Vec::new(),
        };
        s.notes = s.explain();
        s
    }

    fn explain(&self) -> Vec<String> {
        let mut notes = Vec::new();
        // Printed to the digits their bounds vouch for (at least 3), the bounds rounded up.
        // The printed decimal's own rounding is added to the bound.
        let vouched = |x: f64, b: f64| {
            let digits = if b > 0.0 && x != 0.0 { ((x.abs() / b).log10().floor() as i64).clamp(3, 16) as usize } else { 16 };
            let text = format!("{x:.digits$e}");
            let shown: f64 = text.parse().unwrap_or(f64::NAN);
            let total = (b + (shown - x).abs()) * (1.0 + 2.0 * f64::EPSILON);
            format!("{text} (± {})", crate::energy::rounded_up(total, 1))
        };
        notes.push(format!(
            "Σ⋆0 = {} against the mesh area {}: the signed dual cells tile the mesh for any weights.",
            vouched(self.star0_sum, self.star0_sum_bound),
            vouched(self.mesh_area, self.mesh_area_bound),
        ));
        if self.nonpositive_star1_boundary > 0 {
            notes.push(format!(
                "{} boundary edges have ⋆1 ≤ 0: the circumcenters of their triangles lie outside the mesh (up to {:.3} mean spacings), \
                 typical of the thin triangles along a convex hull. The dual cells of the vertices behind them reach outside the domain, \
                 and boundary cells turn negative to keep Σ⋆0 equal to the area.",
                self.nonpositive_star1_boundary, self.max_outside_distance
            ));
        }
        let excess = self.star0_abs_sum / self.mesh_area;
        // Beyond the sums' bounds (and 1e-9), not a rounding artefact.
        if self.star0_abs_sum - self.star0_abs_sum_bound > (self.mesh_area + self.mesh_area_bound) * (1.0 + 1e-9) {
            notes.push(format!(
                "Σ|⋆0| = {:.4} × the mesh area: a |⋆0|-weighted L2 norm weighs the vertices by that much more area than the domain has, \
                 so it can exceed sqrt(area) × the max norm (it is at most sqrt(Σ|⋆0|) × max).",
                excess
            ));
        }
        if self.nonpositive_star0_interior > 0 {
            notes.push(format!(
                "{} interior vertices have ⋆0 ≤ 0: the ⋆0-weighted sum is not a norm there (reported as undefined).",
                self.nonpositive_star0_interior
            ));
        }
        if self.nonpositive_star2.len() > 0 {
            notes.push(format!("{} triangles are inverted (⋆2 ≤ 0).", self.nonpositive_star2.len()));
        }
        notes
    }
}
