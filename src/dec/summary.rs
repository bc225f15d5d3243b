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

use super::stars::HodgeStars;
use crate::mesh::LabeledMesh;
use serde::Serialize;

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StarSummary {
    pub n_vertices: usize,
    pub n_edges: usize,
    pub n_triangles: usize,
    /// `Σ_v ⋆0(v)` (f64 sum in vertex order).
    pub star0_sum: f64,
    /// `Σ_v |⋆0(v)|`.
    pub star0_abs_sum: f64,
    /// `Σ_Δ |a(Δ)|`, the area the mesh covers when it is not inverted.
    pub mesh_area: f64,
    /// Vertices used by a triangle with `⋆0 ≤ 0`, and how many of them are interior.
    pub nonpositive_star0: Vec<usize>,
    pub nonpositive_star0_interior: usize,
    /// Edges with `⋆1 ≤ 0`, and how many of them are on the boundary.
    pub nonpositive_star1: Vec<usize>,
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
    pub fn new(mesh: &LabeledMesh, stars: &HodgeStars<f64>) -> Self {
        let topo = &mesh.topology;
        let boundary = topo.boundary_vertex_mask();
        let mut used = vec![false; mesh.n_vertices()];
        for t in topo.triangles() {
            for v in t {
                used[v.index()] = true;
            }
        }
        let nonpositive_star0: Vec<usize> =
            (0..mesh.n_vertices()).filter(|&v| used[v] && !(stars.star0[v] > 0.0)).collect();
        let nonpositive_star0_interior = nonpositive_star0.iter().filter(|&&v| !boundary[v]).count();
        let nonpositive_star1: Vec<usize> = (0..topo.n_edges()).filter(|&e| !(stars.star1[e] > 0.0)).collect();
        let nonpositive_star1_boundary = nonpositive_star1
            .iter()
            .filter(|&&e| topo.is_boundary_edge(crate::mesh::EdgeId::new(e)))
            .count();
        let nonpositive_star2: Vec<usize> = (0..topo.n_triangles()).filter(|&t| !(stars.star2[t] > 0.0)).collect();
        let mesh_area: f64 = topo.triangle_ids().map(|t| mesh.doubled_signed_area(t).abs() / 2.0).sum();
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
        let star0_sum: f64 = stars.star0.iter().sum();
        let star0_abs_sum: f64 = stars.star0.iter().map(|a| a.abs()).sum();
        let mut s = StarSummary {
            n_vertices: mesh.n_vertices(),
            n_edges: topo.n_edges(),
            n_triangles: topo.n_triangles(),
            star0_sum,
            star0_abs_sum,
            mesh_area,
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
        notes.push(format!(
            "Σ⋆0 = {:.15e} against the mesh area {:.15e} (relative difference {:.1e}): the signed dual cells tile the mesh for any weights.",
            self.star0_sum,
            self.mesh_area,
            (self.star0_sum - self.mesh_area).abs() / self.mesh_area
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
        if excess > 1.0 + 1e-9 {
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
