//! The geometry of the classical smoothers: (weighted) circumcenters, vertex stars in cyclic
//! order, the domain's boundary loops, and the two update targets. The weights are the mesh's
//! own, held fixed: with zero weights the cells are Voronoi cells and the triangulation
//! Delaunay, as in the classical methods; with weights, power cells of the regular
//! triangulation (the smoothers move positions only and keep every weight).
//!
//! - **Lloyd / CVT**: the centroid of the vertex's (power) cell restricted to the domain. On a
//!   regular mesh the cell of an interior vertex is the polygon of the weighted circumcenters of
//!   its triangles, in cyclic order. Cells of vertices within two rings of the boundary are
//!   clipped to the domain (Sutherland–Hodgman, with the convex cell as the clipper and each
//!   boundary loop as the subject, which may be non-convex; holes have negative area and
//!   subtract). Deeper cells are taken whole: their circumcenters lie inside the domain on any
//!   mesh whose boundary triangles are not degenerate.
//! - **ODT** (Chen–Xu's optimal Delaunay triangulation): the area-weighted mean of the
//!   circumcenters of the vertex's triangles, `x_v = Σ_T |T| c_T / Σ_T |T|`.

use super::sizing::SizingField;
use crate::mesh::LabeledMesh;
use rayon::prelude::*;

pub type P = [f64; 2];

/// The weighted circumcenter of triangle `t` (the crate's one formula,
/// [`crate::geometry::triangle_geometry`]); NaN for a triangle of zero area, which no target
/// then uses.
fn circumcenter(mesh: &LabeledMesh, t: usize) -> P {
    let tri = mesh.topology.triangles()[t];
    let (x, w) = (tri.map(|v| mesh.point(v)), tri.map(|v| mesh.labels.weights[v.index()]));
    crate::geometry::triangle_geometry::<f64>(&x, &w).map_or([f64::NAN; 2], |g| g.circumcenter)
}

fn area(a: P, b: P, c: P) -> f64 {
    0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
}

/// Signed area and first moments `(A, ∫x, ∫y)` of a closed polygon (shoelace).
fn moments(poly: &[P]) -> (f64, f64, f64) {
    let (mut a, mut mx, mut my) = (0.0, 0.0, 0.0);
    for i in 0..poly.len() {
        let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
        let cr = p[0] * q[1] - q[0] * p[1];
        a += cr;
        mx += (p[0] + q[0]) * cr;
        my += (p[1] + q[1]) * cr;
    }
    (a / 2.0, mx / 6.0, my / 6.0)
}

/// Mass and first moments `(∫ρ, ∫ρx, ∫ρy)` of a closed polygon under the density `ρ`: the
/// polygon fanned from its vertex mean into signed triangles, each integrated by its centroid
/// (exact for constant ρ; the smoothers' densities vary on the scale of many cells). Without a
/// density, the shoelace moments exactly.
fn density_moments(poly: &[P], density: Option<&SizingField>) -> (f64, f64, f64) {
    let Some(field) = density else { return moments(poly) };
    if poly.is_empty() {
        return (0.0, 0.0, 0.0);
    }
    let k = poly.len() as f64;
    let m = poly.iter().fold([0.0, 0.0], |a, p| [a[0] + p[0] / k, a[1] + p[1] / k]);
    let (mut a, mut mx, mut my) = (0.0, 0.0, 0.0);
    for i in 0..poly.len() {
        let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
        let t = area(m, p, q);
        let g = [(m[0] + p[0] + q[0]) / 3.0, (m[1] + p[1] + q[1]) / 3.0];
        let w = t * field.density(g);
        a += w;
        mx += w * g[0];
        my += w * g[1];
    }
    (a, mx, my)
}

/// Sutherland–Hodgman: `subject` clipped by the convex counter-clockwise `clip`.
fn clip(subject: &[P], clip: &[P]) -> Vec<P> {
    let mut out = subject.to_vec();
    for i in 0..clip.len() {
        if out.is_empty() {
            break;
        }
        let (a, b) = (clip[i], clip[(i + 1) % clip.len()]);
        let side = |p: P| (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
        let input = std::mem::take(&mut out);
        for j in 0..input.len() {
            let (p, q) = (input[j], input[(j + 1) % input.len()]);
            let (sp, sq) = (side(p), side(q));
            if sp >= 0.0 {
                out.push(p);
            }
            if (sp >= 0.0) != (sq >= 0.0) {
                let t = sp / (sp - sq);
                out.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
            }
        }
    }
    out
}

/// The mesh's static view for the smoothers: stars in cyclic order, boundary loops, and which
/// vertices are near the boundary. The connectivity changes between iterations, so this is
/// rebuilt each time (linear).
pub struct Stars {
    /// Triangle indices around each vertex, counter-clockwise.
    pub star: Vec<Vec<usize>>,
    /// Within two rings of a boundary vertex.
    pub near_boundary: Vec<bool>,
}

impl Stars {
    pub fn new(mesh: &LabeledMesh) -> Self {
        let n = mesh.n_vertices();
        let tris = mesh.topology.triangles();
        let mut star: Vec<Vec<usize>> = vec![Vec::new(); n];
        for (t, tri) in tris.iter().enumerate() {
            for v in tri {
                star[v.index()].push(t);
            }
        }
        // Each triangle's angle about the vertex is computed once (a comparator that computed
        // it spent a quarter of a smoother step in atan2), the stars in parallel.
        star.par_iter_mut().enumerate().for_each(|(v, s)| {
            let c = mesh.labels.points[v];
            let key = |t: usize| {
                let g = tris[t].iter().fold([0.0, 0.0], |acc, x| {
                    let p = mesh.point(*x);
                    [acc[0] + p[0], acc[1] + p[1]]
                });
                (g[1] / 3.0 - c[1]).atan2(g[0] / 3.0 - c[0])
            };
            let mut keyed: Vec<(f64, usize)> = s.iter().map(|&t| (key(t), t)).collect();
            keyed.sort_by(|a, b| a.0.total_cmp(&b.0));
            *s = keyed.into_iter().map(|(_, t)| t).collect();
        });
        let boundary = mesh.topology.boundary_vertex_mask();
        let mut ring = boundary.clone();
        for _ in 0..2 {
            let mut next = ring.clone();
            for tri in tris {
                if tri.iter().any(|v| ring[v.index()]) {
                    for v in tri {
                        next[v.index()] = true;
                    }
                }
            }
            ring = next;
        }
        Stars { star, near_boundary: ring }
    }
}

/// The boundary loops of the domain (the union of the mesh's triangles): the outer boundary
/// counter-clockwise, holes clockwise.
pub fn boundary_loops(mesh: &LabeledMesh) -> Vec<Vec<P>> {
    let topo = &mesh.topology;
    let mut next = std::collections::BTreeMap::new();
    for t in topo.triangle_ids() {
        let tri = topo.triangle(t);
        for k in 0..3 {
            if topo.twin(t, k).is_none() {
                next.insert(tri[(k + 1) % 3].index(), tri[(k + 2) % 3].index());
            }
        }
    }
    let mut loops = Vec::new();
    loop {
        let Some(start) = next.keys().next().copied() else { break };
        let mut lp = Vec::new();
        let mut v = start;
        while let Some(w) = next.remove(&v) {
            lp.push(mesh.labels.points[v]);
            v = w;
        }
        loops.push(lp);
    }
    loops
}

/// The weighted circumcenters of vertex `v`'s triangles, in its star's order.
fn cell(mesh: &LabeledMesh, stars: &Stars, v: usize) -> Vec<P> {
    stars.star[v].iter().map(|&t| circumcenter(mesh, t)).collect()
}

/// Lloyd's target for interior vertex `v`: the centroid of its Voronoi cell within the domain,
/// under the sizing field's density `ρ = h⁻⁴` when there is one ([`super::sizing`]).
pub fn lloyd_target(mesh: &LabeledMesh, stars: &Stars, loops: &[Vec<P>], v: usize, density: Option<&SizingField>) -> Option<P> {
    let poly = cell(mesh, stars, v);
    let (a, mx, my) = if stars.near_boundary[v] {
        loops
            .iter()
            .map(|lp| density_moments(&clip(lp, &poly), density))
            .fold((0.0, 0.0, 0.0), |s, m| (s.0 + m.0, s.1 + m.1, s.2 + m.2))
    } else {
        density_moments(&poly, density)
    };
    (a > 0.0 && mx.is_finite() && my.is_finite()).then(|| [mx / a, my / a])
}

/// Laplacian smoothing's target for interior vertex `v`: the mean of its neighbours (each
/// counted once, however many of `v`'s triangles it is in).
pub fn laplacian_target(mesh: &LabeledMesh, stars: &Stars, v: usize) -> Option<P> {
    let tris = mesh.topology.triangles();
    let mut neighbours: Vec<usize> = stars.star[v].iter().flat_map(|&t| tris[t].map(|x| x.index())).filter(|&u| u != v).collect();
    neighbours.sort_unstable();
    neighbours.dedup();
    let n = neighbours.len() as f64;
    let (sx, sy) = neighbours.iter().fold((0.0, 0.0), |(sx, sy), &u| {
        let p = mesh.point(crate::mesh::VertexId::new(u));
        (sx + p[0], sy + p[1])
    });
    (n > 0.0 && sx.is_finite() && sy.is_finite()).then(|| [sx / n, sy / n])
}

/// ODT's target for interior vertex `v`; with a sizing field, each triangle's area is weighted
/// by `h⁻³` at its centroid (Chen's density-weighted ODT, with the exponent that keeps the
/// spacing: `super::sizing`).
pub fn odt_target(mesh: &LabeledMesh, stars: &Stars, v: usize, density: Option<&SizingField>) -> Option<P> {
    let tris = mesh.topology.triangles();
    let (mut s, mut sx, mut sy) = (0.0, 0.0, 0.0);
    for &t in &stars.star[v] {
        let [a, b, c] = tris[t].map(|x| mesh.point(x));
        // h⁻³, not Lloyd's h⁻⁴: see the note on ODT in `super::sizing`.
        let rho = density.map_or(1.0, |f| f.h([(a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0]).powi(-3));
        let (ar, cc) = (area(a, b, c) * rho, circumcenter(mesh, t));
        s += ar;
        sx += ar * cc[0];
        sy += ar * cc[1];
    }
    (s > 0.0 && sx.is_finite() && sy.is_finite()).then(|| [sx / s, sy / s])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_a_square_cell_by_an_l_shape() {
        // L-shape: [0,2]² minus [1,2]×[1,2]; cell [0.5,1.5]²: inside part is 3/4 of it.
        let l = vec![[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0], [1.0, 2.0], [0.0, 2.0]];
        let cell = vec![[0.5, 0.5], [1.5, 0.5], [1.5, 1.5], [0.5, 1.5]];
        let (a, mx, my) = moments(&clip(&l, &cell));
        assert!((a - 0.75).abs() < 1e-15, "{a}");
        // Centroid of three unit quarter-squares at (0.75,0.75), (1.25,0.75), (0.75,1.25).
        assert!((mx / a - 2.75 / 3.0).abs() < 1e-14 && (my / a - 2.75 / 3.0).abs() < 1e-14);
    }

    #[test]
    fn circumcenter_has_equal_power_distance() {
        let pts = [[0.1, 0.2], [1.3, -0.4], [0.7, 0.9]];
        for w in [[0.0; 3], [0.01, -0.02, 0.03]] {
            let mesh = LabeledMesh::from_arrays(&pts, Some(&w), &[[0, 1, 2]]).unwrap();
            let o = circumcenter(&mesh, 0);
            let power = |i: usize| (pts[i][0] - o[0]).powi(2) + (pts[i][1] - o[1]).powi(2) - w[i];
            assert!((power(0) - power(1)).abs() < 1e-13 && (power(0) - power(2)).abs() < 1e-13, "{w:?}");
        }
    }
}
