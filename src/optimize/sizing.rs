//! Sizing fields: the local mesh spacing `h(x)` a method is asked to keep, and the density
//! `ρ = h⁻⁴` the smoothers weight their targets with.
//!
//! **Why `h⁻⁴`.** In 2D a centroidal Voronoi tessellation with density `ρ` has cells of
//! diameter `h ∝ ρ^{-1/4}` (Gersho's conjecture, proved in 2D: the cell energy `∫ρ|x − c|²`
//! per cell scales like `ρ h⁴`, and equidistributing it over a fixed number of cells gives
//! `ρ h⁴ = const`). The same equidistribution holds for ODT's interpolation error
//! `∫ρ |u_I − u|` of `u = |x|²`, whose per-triangle value scales like `ρ |T| h²`
//! ([`proofs/sizing.md`](crate::docs::proofs::sizing)). So `ρ = h⁻⁴` asks both for the spacing `h`, up to one global factor
//! that the fixed vertex count decides.
//!
//! **ODT's exponent is 3.** ODT's density-weighted update `x = Σ ρ_Δ|Δ| c_Δ / Σ ρ_Δ|Δ|` is the
//! exact minimizer of the weighted interpolation error only for constant `ρ` (it drops the
//! derivatives of `ρ_Δ` with respect to the vertex). Its fixed points balance the first moments
//! of the vertex's triangles, each pulling with weight `ρ|Δ| ∼ ρh²` at a lever arm `∼ h`, so
//! they equidistribute `ρh³`: the spacing `h` needs `ρ = h⁻³`. Measured on a graded L-shape
//! (2,999 vertices, spacing ×6 from the re-entrant corner outwards, 188 vertices within 0.1 of
//! the corner): ODT keeps 188 with `h⁻³`, 232 with `h⁻⁴`, 155 with `h⁻²`, 82 unweighted;
//! Lloyd keeps 171 with `h⁻⁴` (105 unweighted). Since the smoothers sample the field once per
//! triangle (at circumcenters for Lloyd, centroids for ODT): ODT 187, Lloyd 170, unweighted
//! Lloyd 106 (`generate lshape --vertices 3000 --grading 6 --seed 1`, 300 iterations).
//!
//! **The HOT objectives** weight each triangle's energy by `ρ = (h_ref/h)⁴` at its centroid
//! ([`crate::grad::density_weighted_gradient`]): a triangle's ★-HOT term scales like its size
//! to the fourth, so `ρE_Δ` is the energy of the triangle measured in units of the local target
//! spacing, and the same equidistribution as Lloyd's (`ρh⁴ = const`) keeps `h`.
//!
//! **`input`** (the methods' default) is the input mesh's own spacing: at each vertex the mean
//! length of its edges, smoothed by a few Jacobi passes over the mesh graph (a jittered mesh's
//! spacing is noisy, and `h⁻⁴` would amplify the noise fourfold), interpolated linearly in the
//! input's triangles. It is fixed once, from the input: an optimizer never undoes the grading it
//! was given, and never drifts towards its own.
//!
//! ```
//! use hotmesh::optimize::sizing::SizingField;
//! // The spacing a mesh already has, as a field: about 1/8 on an 8×8 grid of the square.
//! let mesh = hotmesh::dec::unit_square_mesh(8, 0.0, 1);
//! let field = SizingField::input_spacing(&mesh);
//! let h = field.h([0.5, 0.5]);
//! assert!(h > 0.08 && h < 0.2, "{h}");
//! ```

use crate::geometry::grid::{bounding_box, BoxGrid};
use crate::mesh::LabeledMesh;

/// What spacing the methods keep.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Sizing {
    /// The input mesh's local spacing, smoothed and interpolated.
    Input,
    /// Constant spacing: the classical, unweighted methods.
    Uniform,
    /// The spacing at each vertex of the input (positive and finite; a function of position is
    /// sampled there by the caller, e.g. `optimize --sizing "0.01 + 0.05*r"`), linear in the
    /// input's triangles.
    Values(Vec<f64>),
}

/// Jacobi passes that smooth the input's per-vertex spacing (each averages a vertex with the
/// mean of its neighbours, half and half): about three rings of averaging.
const SMOOTHING_PASSES: usize = 8;

/// A spacing field on a background mesh: values at its vertices, linear in its triangles.
#[derive(Clone, Debug)]
pub struct SizingField {
    /// Each background triangle's corners as `[x, y, h]`, together: a lookup that visits a
    /// triangle reads one or two cache lines, not three points and three values scattered
    /// over the vertex arrays.
    corners: Vec<[[f64; 3]; 3]>,
    h: Vec<f64>,
    /// The mean of `h`.
    h_ref: f64,
    grid: BoxGrid,
    /// `across[t][k]`: the triangle across the edge opposite local vertex `k`, or `u32::MAX`.
    across: Vec<[u32; 3]>,
}

/// How many triangles [`SizingField::h_near`] walks through before it asks the grid.
const WALK_STEPS: usize = 8;

impl SizingField {
    /// The field of `sizing` for `mesh` (`None` for uniform). Values that are not one positive
    /// finite number per vertex are an error naming the first bad one.
    pub fn of(mesh: &LabeledMesh, sizing: &Sizing) -> Result<Option<SizingField>, crate::Failure> {
        match sizing {
            Sizing::Uniform => Ok(None),
            Sizing::Input => Ok(Some(SizingField::input_spacing(mesh))),
            Sizing::Values(h) if h.len() != mesh.n_vertices() => {
                Err(format!("the sizing has {} values for {} vertices", h.len(), mesh.n_vertices()).into())
            }
            Sizing::Values(h) => match h.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
                Some(v) => Err(format!("the sizing at vertex {v} is {}: a spacing must be positive and finite", h[v]).into()),
                None => Ok(Some(SizingField::from_values(mesh, h.clone()))),
            },
        }
    }

    /// The smoothed mean edge length at each vertex of `mesh`, interpolated in its triangles.
    pub fn input_spacing(mesh: &LabeledMesh) -> SizingField {
        let n = mesh.n_vertices();
        let (mut sum, mut count) = (vec![0.0; n], vec![0usize; n]);
        let mut neighbours: Vec<Vec<usize>> = vec![Vec::new(); n];
        for &[a, b] in mesh.topology.edges() {
            let (a, b) = (a.index(), b.index());
            let (p, q) = (mesh.labels.points[a], mesh.labels.points[b]);
            let l = (p[0] - q[0]).hypot(p[1] - q[1]);
            for (x, y) in [(a, b), (b, a)] {
                sum[x] += l;
                count[x] += 1;
                neighbours[x].push(y);
            }
        }
        let mut h: Vec<f64> = (0..n).map(|v| if count[v] > 0 { sum[v] / count[v] as f64 } else { 0.0 }).collect();
        for _ in 0..SMOOTHING_PASSES {
            h = (0..n)
                .map(|v| {
                    let nb = &neighbours[v];
                    if nb.is_empty() {
                        return h[v];
                    }
                    0.5 * h[v] + 0.5 * nb.iter().map(|&u| h[u]).sum::<f64>() / nb.len() as f64
                })
                .collect();
        }
        Self::from_values(mesh, h)
    }

    /// A field with the given spacing at each vertex of `mesh`.
    pub fn from_values(mesh: &LabeledMesh, h: Vec<f64>) -> SizingField {
        let points = &mesh.labels.points;
        let triangles = mesh.topology.triangles();
        let boxes: Vec<_> = triangles.iter().map(|t| bounding_box(&t.map(|v| points[v.index()]))).collect();
        let corners = triangles.iter().map(|t| t.map(|v| [points[v.index()][0], points[v.index()][1], h[v.index()]])).collect();
        // About one triangle per cell.
        let grid = BoxGrid::new(&boxes, (triangles.len() as f64).sqrt().ceil() as usize);
        let h_ref = h.iter().sum::<f64>() / h.len().max(1) as f64;
        let topo = &mesh.topology;
        let across = (0..triangles.len())
            .map(|t| std::array::from_fn(|k| topo.twin(crate::mesh::TriangleId::new(t), k).map_or(u32::MAX, |s| s.triangle.0)))
            .collect();
        SizingField { corners, h, h_ref, grid, across }
    }

    /// `h(p)`: linear in the background triangle that contains `p`; outside every triangle
    /// (a point on a curved boundary's chord, rounding), the value of the nearest triangle's
    /// barycentric coordinates clamped to it.
    pub fn h(&self, p: [f64; 2]) -> f64 {
        self.h_and_gradient(p).0
    }

    /// `h(p)` and `∇h(p)` (constant in each background triangle; zero outside them, where the
    /// value is clamped).
    pub fn h_and_gradient(&self, p: [f64; 2]) -> (f64, [f64; 2]) {
        let bucket = self.grid.at(p);
        let all: Vec<u32>;
        let candidates = if bucket.is_empty() {
            all = (0..self.corners.len() as u32).collect();
            &all
        } else {
            bucket
        };
        let mut best = (f64::NEG_INFINITY, f64::NAN, [0.0; 2]);
        for &t in candidates {
            let l = self.barycentric(t as usize, p);
            let inside = l.iter().cloned().fold(f64::INFINITY, f64::min);
            if inside > best.0 {
                let (value, grad) = self.value_in(t as usize, l, inside >= 0.0);
                best = (inside, value, grad);
                if inside >= 0.0 {
                    break;
                }
            }
        }
        (best.1, best.2)
    }

    /// `h(p)` for a point that is likely in or near background triangle `hint` (a
    /// circumcenter or centroid of the triangle with that number, on a mesh that moved a
    /// little since this field's background): a short walk from `hint` towards `p` finds its
    /// triangle in a few steps, and only a point the walk does not reach asks the grid
    /// ([`SizingField::h`]; the grid's buckets cost a few cache misses a lookup). A point
    /// inside one background triangle gets the same value either way; on a shared edge or
    /// corner the walk may take the other triangle, whose value differs only by rounding.
    pub fn h_near(&self, p: [f64; 2], hint: usize) -> f64 {
        let mut t = hint;
        for _ in 0..WALK_STEPS {
            let Some(&across) = self.across.get(t) else { break };
            let l = self.barycentric(t, p);
            // Towards `p`: across the edge it is furthest beyond.
            let k = (0..3).fold(0, |k, j| if l[j] < l[k] { j } else { k });
            if l[k] >= 0.0 {
                return self.value_in(t, l, true).0;
            }
            if across[k] == u32::MAX {
                break;
            }
            t = across[k] as usize;
        }
        self.h(p)
    }

    /// The barycentric coordinates of `p` in background triangle `t`.
    #[inline]
    fn barycentric(&self, t: usize, p: [f64; 2]) -> [f64; 3] {
        let [a, b, c] = self.corners[t];
        let d = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        let l1 = ((b[0] - p[0]) * (c[1] - p[1]) - (b[1] - p[1]) * (c[0] - p[0])) / d;
        let l2 = ((c[0] - p[0]) * (a[1] - p[1]) - (c[1] - p[1]) * (a[0] - p[0])) / d;
        [l1, l2, 1.0 - l1 - l2]
    }

    /// `h` in triangle `t` at barycentric coordinates `l` (clamped to the triangle), and its
    /// gradient there when `p` is `inside` (zero outside, where the value is clamped).
    #[inline]
    fn value_in(&self, t: usize, l: [f64; 3], inside: bool) -> (f64, [f64; 2]) {
        let corners = self.corners[t];
        let clamped = l.map(|x| x.max(0.0));
        let s: f64 = clamped.iter().sum();
        let value = (0..3).map(|k| clamped[k] * corners[k][2]).sum::<f64>() / s;
        // ∇λ_k = perp(edge opposite k) / d, so ∇h = Σ h_k ∇λ_k.
        let grad = if inside {
            let [a, b, c] = corners;
            let d = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
            let [ha, hb, hc] = corners.map(|c| c[2]);
            [
                (ha * (b[1] - c[1]) + hb * (c[1] - a[1]) + hc * (a[1] - b[1])) / d,
                (ha * (c[0] - b[0]) + hb * (a[0] - c[0]) + hc * (b[0] - a[0])) / d,
            ]
        } else {
            [0.0; 2]
        };
        (value, grad)
    }

    /// `ρ(p) = h(p)⁻⁴`.
    pub fn density(&self, p: [f64; 2]) -> f64 {
        self.h(p).powi(-4)
    }

    /// The mean of `h` at the background vertices: the reference spacing of a dimensionless
    /// density `(h_ref/h)⁴`.
    pub fn mean_spacing(&self) -> f64 {
        self.h_ref
    }

    /// `ρ = (h_ref/h)⁴` and `∇ρ = −4 ρ ∇h / h`, with `h_ref` the mean spacing.
    pub fn relative_density_and_gradient(&self, p: [f64; 2]) -> (f64, [f64; 2]) {
        let (h, g) = self.h_and_gradient(p);
        let rho = (self.mean_spacing() / h).powi(4);
        (rho, [-4.0 * rho * g[0] / h, -4.0 * rho * g[1] / h])
    }
}

/// A shared sizing field in options that are compared and serialized: equal when it is the
/// same field, serialized as a description.
#[derive(Clone, Debug)]
pub struct SharedSizing(pub std::sync::Arc<SizingField>);

impl PartialEq for SharedSizing {
    fn eq(&self, other: &Self) -> bool {
        std::sync::Arc::ptr_eq(&self.0, &other.0)
    }
}

impl serde::Serialize for SharedSizing {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&format!("the input's spacing on {} vertices", self.0.h.len()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_linear_field_is_reproduced_inside_and_clamped_outside() {
        let mesh = crate::dec::unit_square_mesh(6, 0.3, 1);
        let h: Vec<f64> = mesh.labels.points.iter().map(|p| 1.0 + 2.0 * p[0] + 3.0 * p[1]).collect();
        let f = SizingField::from_values(&mesh, h);
        for p in [[0.1, 0.2], [0.55, 0.45], [0.99, 0.01], [0.0, 0.0], [1.0, 1.0]] {
            assert!((f.h(p) - (1.0 + 2.0 * p[0] + 3.0 * p[1])).abs() < 1e-12, "{p:?}");
        }
        // Outside the square: the nearest boundary's value.
        assert!((f.h([1.2, 0.5]) - 4.5).abs() < 1e-12);
        let (_, g) = f.h_and_gradient([0.3, 0.6]);
        assert!((g[0] - 2.0).abs() < 1e-12 && (g[1] - 3.0).abs() < 1e-12, "{g:?}");
    }

    #[test]
    fn the_input_spacing_of_a_uniform_grid_is_its_spacing() {
        let mesh = crate::dec::unit_square_mesh(10, 0.0, 1);
        let f = SizingField::input_spacing(&mesh);
        // Edges of length 0.1 and diagonals 0.141: the mean at an interior vertex is between.
        let h = f.h([0.5, 0.5]);
        assert!(h > 0.1 && h < 0.1415, "{h}");
    }

    /// The walk from a hint finds the value the grid finds, from any starting triangle, for
    /// points inside, on the boundary and outside the background (where both clamp).
    #[test]
    fn a_lookup_from_any_hint_is_the_grids_lookup() {
        let mesh = crate::dec::unit_square_mesh(12, 0.35, 4);
        let h: Vec<f64> = mesh.labels.points.iter().map(|p| 0.05 + p[0] * p[0] + 0.3 * p[1]).collect();
        let f = SizingField::from_values(&mesh, h);
        let nt = mesh.n_triangles();
        let (mut same_bits, mut total) = (0, 0);
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..2000 {
            // A sixth of the points lie outside the unit square.
            let p = [1.2 * next() - 0.1, 1.2 * next() - 0.1];
            let hint = (next() * nt as f64) as usize;
            let (near, grid) = (f.h_near(p, hint), f.h(p));
            assert!((near - grid).abs() <= 1e-14 * grid, "{p:?} from {hint}: {near} against {grid}");
            same_bits += usize::from(near == grid);
            total += 1;
        }
        // Ties (a point on a shared edge) are rare: nearly all lookups agree to the bit.
        assert!(same_bits * 100 >= total * 99, "{same_bits} of {total}");
        // A hint past the background's triangles is no hint.
        assert_eq!(f.h_near([0.5, 0.5], nt + 7), f.h([0.5, 0.5]));
    }
}
