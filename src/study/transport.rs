//! An independent transport computation for claim C3: `|σ| |*σ| W₂²(μ_σ, μ_*σ)` from an
//! assignment problem between equally spaced points, to compare with the closed-form theory term.
//!
//! `*σ` is the dual edge: the segment between the weighted circumcenters of the two triangles on
//! σ (from `w(σ)` to the one circumcenter on a boundary edge). Both circumcenters project onto
//! the same point `w(σ)` of σ's line (C2), so `*σ ⊥ σ` and `|*σ| = |h_k + h_l|`.
//!
//! ```
//! use hotmesh::study::transport::w2_squared_discrete;
//! // Two point sets, one shifted by (1, 0): the optimal assignment moves every point by 1.
//! let a = [[0.0, 0.0], [0.0, 1.0], [2.0, 0.5]];
//! let b = a.map(|p| [p[0] + 1.0, p[1]]);
//! assert!((w2_squared_discrete(&a, &b) - 1.0).abs() < 1e-9);
//! ```

use crate::geometry::triangle_geometry;
use crate::mesh::{EdgeId, LabeledMesh};
use pathfinding::prelude::{kuhn_munkres_min, Matrix};

/// `W₂²` between the uniform measures on the point sets `a` and `b` (same size), by an optimal
/// assignment (Kuhn–Munkres). Costs are scaled to integers with 2⁻⁴⁰ relative resolution.
pub fn w2_squared_discrete(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    assert_eq!(a.len(), b.len(), "equal sizes");
    let n = a.len();
    let cost = |i: usize, j: usize| (a[i][0] - b[j][0]).powi(2) + (a[i][1] - b[j][1]).powi(2);
    let max = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| cost(i, j))
        .fold(0.0, f64::max);
    if max == 0.0 {
        return 0.0;
    }
    let scale = 2f64.powi(40) / max;
    let m = Matrix::from_fn(n, n, |(i, j)| (cost(i, j) * scale).round() as i64);
    let (_, assignment) = kuhn_munkres_min(&m);
    assignment
        .iter()
        .enumerate()
        .map(|(i, &j)| cost(i, j))
        .sum::<f64>()
        / n as f64
}

/// `n` midpoints of equal sub-segments of `p → q`.
fn sample(p: [f64; 2], q: [f64; 2], n: usize) -> Vec<[f64; 2]> {
    (0..n)
        .map(|k| {
            let t = (k as f64 + 0.5) / n as f64;
            [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]
        })
        .collect()
}

/// The discrete estimate of `|σ| |*σ| W₂²(μ_σ, μ_*σ)` for edge `e`, with `n` points on each
/// segment. `None` when a triangle on the edge has zero area.
pub fn edge_transport_energy(mesh: &LabeledMesh, e: EdgeId, n: usize) -> Option<f64> {
    let topo = &mesh.topology;
    let [i, j] = topo.edge(e);
    let (xi, xj) = (mesh.point(i), mesh.point(j));
    let centers: Vec<[f64; 2]> = topo
        .edge_sides(e)
        .iter()
        .flatten()
        .map(|side| {
            let tri = topo.triangle(side.triangle);
            triangle_geometry(&tri.map(|v| mesh.point(v)), &tri.map(|v| mesh.weight(v)))
                .map(|g| g.circumcenter)
        })
        .collect::<Result<_, _>>()
        .ok()?;
    let u = [xj[0] - xi[0], xj[1] - xi[1]];
    let l2 = u[0] * u[0] + u[1] * u[1];
    let (p, q) = if centers.len() == 2 {
        (centers[0], centers[1])
    } else {
        // w(σ) = x_i + (D_ij / 2L²) u.
        let s = (l2 + mesh.weight(i) - mesh.weight(j)) / (2.0 * l2);
        ([xi[0] + s * u[0], xi[1] + s * u[1]], centers[0])
    };
    let dual_len = ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt();
    let w2 = w2_squared_discrete(&sample(xi, xj, n), &sample(p, q, n));
    Some(l2.sqrt() * dual_len * w2)
}
