//! The geometry of the classical smoothers: (weighted) circumcenters, vertex stars in cyclic
//! order, the domain's boundary, and the update targets. The weights are the mesh's
//! own, held fixed: with zero weights the cells are Voronoi cells and the triangulation
//! Delaunay, as in the classical methods; with weights, power cells of the regular
//! triangulation (the smoothers move positions only and keep every weight).
//!
//! - **Lloyd / CVT**: the centroid of the vertex's (power) cell restricted to the domain. On a
//!   regular mesh the cell of an interior vertex is the polygon of the weighted circumcenters of
//!   its triangles, in cyclic order. A cell that holds its vertex and meets no boundary edge
//!   (found through a grid of the boundary edges, [`DomainBoundary`]) lies in the domain and is
//!   taken whole; any other is clipped by the mesh triangles it meets (Sutherland–Hodgman with
//!   the convex cell as the clipper), so non-convex domains and holes need nothing special.
//! - **ODT** (Chen–Xu's optimal Delaunay triangulation): the area-weighted mean of the
//!   circumcenters of the vertex's triangles, `x_v = Σ_T |T| c_T / Σ_T |T|`.
//!
//! ```
//! use hotmesh::optimize::cells::{lloyd_target, odt_target, DomainBoundary, Stars};
//! let mesh = hotmesh::dec::unit_square_mesh(8, 0.3, 1);
//! let stars = Stars::new(&mesh, None);
//! let boundary = DomainBoundary::of(&mesh);
//! let v = (0..mesh.n_vertices()).find(|&v| !mesh.topology.boundary_vertex_mask()[v]).unwrap();
//! // Where Lloyd (the cell's centroid) and ODT (the area-weighted circumcentres) would move v.
//! let (to_lloyd, to_odt) = (lloyd_target(&mesh, &stars, &boundary, v, None), odt_target(&mesh, &stars, v));
//! assert!(to_lloyd.is_some() && to_odt.is_some());
//! ```

use super::sizing::SizingField;
use crate::geometry::grid::{bounding_box, BoxGrid};
use crate::mesh::LabeledMesh;
use rayon::prelude::*;

/// A point.
pub type P = [f64; 2];

/// The weighted circumcenter of triangle `t` (the crate's one formula,
/// [`crate::geometry::triangle_geometry`]); NaN for a triangle of zero area, which no target
/// then uses.
fn circumcenter(mesh: &LabeledMesh, t: usize) -> P {
    let tri = mesh.topology.triangles()[t];
    let (x, w) = (tri.map(|v| mesh.point(v)), tri.map(|v| mesh.labels.weights[v.index()]));
    crate::geometry::triangle_geometry::<f64>(&x, &w).map_or([f64::NAN; 2], |g| g.circumcenter)
}

/// The radius of triangle `t`'s incircle, `2 area / perimeter` (negative when clockwise).
pub fn inradius(mesh: &LabeledMesh, t: usize) -> f64 {
    let [a, b, c] = mesh.topology.triangles()[t].map(|v| mesh.point(v));
    // No hypot: its overflow guard costs, and squared lengths overflow only past 1e154, far
    // beyond the scales whose energies are finite in f64 (which the optimizer needs).
    let d = |p: P, q: P| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
    2.0 * area(a, b, c) / (d(a, b) + d(b, c) + d(c, a))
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

/// The density of a polygon's moments: a sizing field's `ρ = h⁻⁴`, looked up at the corners
/// or given there (as `h`). The number is a background triangle at or near the polygon, where
/// the field's lookups start ([`SizingField::h_near`]).
#[derive(Clone, Copy)]
enum Density<'a> {
    Field(&'a SizingField, usize),
    Corners(&'a SizingField, &'a [f64], usize),
}

/// Mass and first moments `(∫ρ, ∫ρx, ∫ρy)` of a closed polygon under the density `ρ`: the
/// polygon fanned from its vertex mean into signed triangles, each of mass its area times the
/// mean of its corners' densities, at its centroid (exact for constant ρ, second order for
/// smooth ρ: the smoothers' densities vary on the scale of many cells, and a cell's corners are
/// triangle circumcenters whose density is computed once per triangle). Without a density, the
/// shoelace moments exactly.
fn density_moments(poly: &[P], density: Option<Density<'_>>) -> (f64, f64, f64) {
    let Some(density) = density else { return moments(poly) };
    if poly.is_empty() {
        return (0.0, 0.0, 0.0);
    }
    let k = poly.len() as f64;
    let m = poly.iter().fold([0.0, 0.0], |a, p| [a[0] + p[0] / k, a[1] + p[1] / k]);
    let (field, rho, near): (_, Vec<f64>, _) = match density {
        Density::Field(f, near) => (f, poly.iter().map(|&p| f.h_near(p, near).powi(-4)).collect(), near),
        Density::Corners(f, h, near) => (f, h.iter().map(|h| h.powi(-4)).collect(), near),
    };
    let rho_m = field.h_near(m, near).powi(-4);
    let (mut a, mut mx, mut my) = (0.0, 0.0, 0.0);
    for i in 0..poly.len() {
        let j = (i + 1) % poly.len();
        let (p, q) = (poly[i], poly[j]);
        let w = area(m, p, q) * (rho_m + rho[i] + rho[j]) / 3.0;
        let g = centroid([m, p, q]);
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

/// The mesh's view for the smoothers: each vertex's star in counter-clockwise order, each
/// triangle's weighted circumcenter, and the spacing at each triangle's sample point. The
/// points move every iteration, so the circumcenters and spacings are made afresh each time;
/// the stars are patched where flips changed them ([`Stars::update`]), in the same order a
/// fresh build gives.
pub struct Stars {
    /// Vertex `v`'s triangles are `items[offsets[v]..][..len[v]]`; its room runs to
    /// `offsets[v + 1]`, [`STAR_SLACK`] more than it needed when built, so that flips can grow
    /// it in place.
    offsets: Vec<usize>,
    len: Vec<u32>,
    items: Vec<u32>,
    /// The weighted circumcenter of each triangle (NaN at zero area).
    pub circumcenters: Vec<P>,
    /// With a sizing field, `h` at each triangle's sample point ([`Sample`]); else empty.
    pub h: Vec<f64>,
}

/// The room a star has beyond its size when built: a flip adds one triangle to two stars, and
/// a star that outgrows its room makes [`Stars::update`] build them all again.
const STAR_SLACK: usize = 3;

/// Where a smoother samples the sizing field once per triangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sample {
    /// Lloyd: the cell's corners (the density of a piece of cell is the mean of its corners').
    Circumcenter,
    /// ODT: the triangle's centroid.
    Centroid,
}

/// Writes into `out` the star of the vertex at corner `k` of triangle `t`, counter-clockwise,
/// in its one canonical order, and returns its size; `None` if it does not fit in `out`. A
/// boundary vertex's star starts at the triangle with no clockwise neighbour; an interior
/// star ends at its highest-numbered triangle, so the order (and every sum over a star) does
/// not depend on which triangle the walk starts from.
fn walk_star(topo: &crate::mesh::Topology, t: usize, k: usize, out: &mut [u32]) -> Option<usize> {
    use crate::mesh::TriangleId;
    // In a counter-clockwise triangle `(v, a, b)` the next triangle counter-clockwise about
    // `v` is across the edge `v b`, opposite `a`; clockwise, across `v a`.
    let counter_clockwise = |out: &mut [u32], (mut t, mut k): (TriangleId, usize)| -> Result<(usize, bool), ()> {
        let start = t;
        for i in 0..out.len() {
            out[i] = t.index() as u32;
            match topo.twin(t, (k + 1) % 3) {
                Some(s) if s.triangle == start => return Ok((i + 1, true)),
                Some(s) => (t, k) = (s.triangle, (s.opposite as usize + 1) % 3),
                None => return Ok((i + 1, false)),
            }
        }
        Err(())
    };
    let from = (TriangleId::new(t), k);
    let (size, closed) = counter_clockwise(out, from).ok()?;
    if closed {
        let last = (0..size).max_by_key(|&i| out[i]).expect("a star has a triangle");
        out[..size].rotate_left(last + 1);
        return Some(size);
    }
    // Met the boundary: walk clockwise to the star's other end and fill from there.
    let (mut t, mut k) = from;
    for _ in 0..out.len() {
        match topo.twin(t, (k + 2) % 3) {
            Some(s) => (t, k) = (s.triangle, (s.opposite as usize + 2) % 3),
            None => return counter_clockwise(out, (t, k)).ok().map(|(size, _)| size),
        }
    }
    None
}

impl Stars {
    /// The view of `mesh`, with the spacing sampled once per triangle where a field is given.
    pub fn new(mesh: &LabeledMesh, field: Option<(&SizingField, Sample)>) -> Self {
        let n = mesh.n_vertices();
        let tris = mesh.topology.triangles();
        // One triangle of each vertex, its local index there, and the star's size.
        let mut first = vec![(u32::MAX, 0u8); n];
        let mut count = vec![0u32; n];
        for (t, tri) in tris.iter().enumerate() {
            for (k, v) in tri.iter().enumerate() {
                first[v.index()] = (t as u32, k as u8);
                count[v.index()] += 1;
            }
        }
        let mut offsets = Vec::with_capacity(n + 1);
        offsets.push(0);
        for &c in &count {
            let room = if c == 0 { 0 } else { c as usize + STAR_SLACK };
            offsets.push(offsets.last().unwrap() + room);
        }
        let mut items = vec![0u32; offsets[n]];
        let mut rooms: Vec<&mut [u32]> = Vec::with_capacity(n);
        let mut rest = items.as_mut_slice();
        for v in 0..n {
            let (head, tail) = rest.split_at_mut(offsets[v + 1] - offsets[v]);
            rooms.push(head);
            rest = tail;
        }
        let topo = &mesh.topology;
        // The walked size is the count for a vertex whose triangles make one fan (every vertex
        // of a valid mesh).
        let len = rooms
            .into_par_iter()
            .with_min_len(256)
            .zip(&first)
            .map(|(room, &(t, k))| if room.is_empty() { 0 } else { walk_star(topo, t as usize, k as usize, room).map_or(0, |size| size as u32) })
            .collect();
        let mut stars = Stars { offsets, len, items, circumcenters: Vec::new(), h: Vec::new() };
        stars.sample(mesh, field);
        stars
    }

    /// The view of `mesh` after flips changed the triangles `changed` of the mesh `self` was
    /// made for (same vertices and triangle count): the stars of their vertices walked again in
    /// place (all of them built again if one outgrew its room), the circumcenters and spacings
    /// made afresh. The same view, bit for bit, as [`Stars::new`] of `mesh`.
    pub fn update(self, mesh: &LabeledMesh, changed: &[usize], field: Option<(&SizingField, Sample)>) -> Self {
        let tris = mesh.topology.triangles();
        let mut stars = self;
        // Each vertex once, from one of its changed triangles.
        let mut from = vec![(u32::MAX, 0u8); stars.len.len()];
        let mut vertices = Vec::new();
        for &t in changed {
            for (k, v) in tris[t].iter().enumerate() {
                if from[v.index()].0 == u32::MAX {
                    vertices.push(v.index());
                }
                from[v.index()] = (t as u32, k as u8);
            }
        }
        for v in vertices {
            let (t, k) = from[v];
            let room = &mut stars.items[stars.offsets[v]..stars.offsets[v + 1]];
            match walk_star(&mesh.topology, t as usize, k as usize, room) {
                Some(size) => stars.len[v] = size as u32,
                None => return Stars::new(mesh, field),
            }
        }
        stars.sample(mesh, field);
        stars
    }

    /// The circumcenters, and the spacing at each triangle's sample point.
    fn sample(&mut self, mesh: &LabeledMesh, field: Option<(&SizingField, Sample)>) {
        let tris = mesh.topology.triangles();
        self.circumcenters = (0..tris.len()).into_par_iter().with_min_len(1024).map(|t| circumcenter(mesh, t)).collect();
        let circumcenters = &self.circumcenters;
        self.h = match field {
            None => Vec::new(),
            Some((f, sample)) => (0..tris.len())
                .into_par_iter()
                .with_min_len(1024)
                .map(|t| match sample {
                    Sample::Circumcenter => f.h_near(circumcenters[t], t),
                    Sample::Centroid => f.h_near(centroid(tris[t].map(|x| mesh.point(x))), t),
                })
                .collect(),
        };
    }

    /// Vertex `v`'s triangles, counter-clockwise.
    pub fn star(&self, v: usize) -> &[u32] {
        &self.items[self.offsets[v]..][..self.len[v] as usize]
    }
}

fn centroid([a, b, c]: [P; 3]) -> P {
    [(a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0]
}

/// The domain's boundary edges (the smoothers keep every boundary vertex fixed, so this is
/// built once), bucketed for "does this cell reach the boundary".
pub struct DomainBoundary {
    edges: Vec<[P; 2]>,
    grid: BoxGrid,
}

impl DomainBoundary {
    /// The boundary of `mesh`'s domain.
    pub fn of(mesh: &LabeledMesh) -> Self {
        let edges: Vec<[P; 2]> = mesh.topology.boundary_vertex_pairs().iter().map(|e| e.map(|v| mesh.labels.points[v])).collect();
        let boxes: Vec<_> = edges.iter().map(|e| bounding_box(e)).collect();
        // The boundary is a curve: about four edges per cell along it.
        let grid = BoxGrid::new(&boxes, (edges.len() / 4).max(1));
        DomainBoundary { edges, grid }
    }

    /// Whether some boundary edge meets the convex counter-clockwise polygon `poly`
    /// (touching counts: the caller then clips, which is right either way).
    fn meets(&self, poly: &[P]) -> bool {
        self.grid.any_near(bounding_box(poly), |e| segment_meets_convex(self.edges[e], poly))
    }
}

/// The side of `p` from the directed line `a → b` (positive on the left).
fn side(a: P, b: P, p: P) -> f64 {
    (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
}

/// Separating axes: the segment misses the convex polygon iff both its ends are strictly
/// outside one of the polygon's edges, or the whole polygon is strictly on one side of it.
fn segment_meets_convex([p, q]: [P; 2], poly: &[P]) -> bool {
    let outside_an_edge = (0..poly.len()).any(|i| {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        side(a, b, p) < 0.0 && side(a, b, q) < 0.0
    });
    let sides = || poly.iter().map(|&c| side(p, q, c));
    !(outside_an_edge || sides().all(|s| s > 0.0) || sides().all(|s| s < 0.0))
}

/// Whether `p` is inside or on the convex counter-clockwise polygon `poly`.
fn inside_convex(p: P, poly: &[P]) -> bool {
    (0..poly.len()).all(|i| side(poly[i], poly[(i + 1) % poly.len()], p) >= 0.0)
}

/// The weighted circumcenters of vertex `v`'s triangles, in its star's order.
fn cell(stars: &Stars, v: usize) -> Vec<P> {
    stars.star(v).iter().map(|&t| stars.circumcenters[t as usize]).collect()
}

/// Mass and first moments of the part of the convex cell `poly` of vertex `v` inside the
/// domain: the cell clipped by each mesh triangle it meets, found by a walk through the
/// neighbours from `v`'s star (the triangles tile the domain, so the pieces do too, holes
/// included). A cell that reaches across a notch of the domain keeps only the part connected
/// to `v`'s star through the mesh.
fn clipped_moments(mesh: &LabeledMesh, stars: &Stars, v: usize, poly: &[P], density: Option<&SizingField>) -> (f64, f64, f64) {
    let topo = &mesh.topology;
    let bb = bounding_box(poly);
    let mut seen: Vec<u32> = stars.star(v).to_vec();
    let mut sum = (0.0, 0.0, 0.0);
    let mut next = 0;
    while next < seen.len() {
        let t = crate::mesh::TriangleId::new(seen[next] as usize);
        next += 1;
        let tri = topo.triangle(t).map(|x| mesh.point(x));
        let tb = bounding_box(&tri);
        if tb.0[0] > bb.1[0] || tb.0[1] > bb.1[1] || tb.1[0] < bb.0[0] || tb.1[1] < bb.0[1] {
            continue;
        }
        let piece = clip(&tri, poly);
        if piece.len() < 3 {
            continue;
        }
        let m = density_moments(&piece, density.map(|f| Density::Field(f, t.index())));
        sum = (sum.0 + m.0, sum.1 + m.1, sum.2 + m.2);
        for k in 0..3 {
            if let Some(s) = topo.twin(t, k) {
                let u = s.triangle.index() as u32;
                if !seen.contains(&u) {
                    seen.push(u);
                }
            }
        }
    }
    sum
}

/// Lloyd's target for interior vertex `v`: the centroid of its Voronoi cell within the domain,
/// under the sizing field's density `ρ = h⁻⁴` when there is one ([`super::sizing`]). A cell
/// that meets no boundary edge and holds `v` lies inside the domain and is taken whole; any
/// other is clipped to the domain.
pub fn lloyd_target(mesh: &LabeledMesh, stars: &Stars, boundary: &DomainBoundary, v: usize, density: Option<&SizingField>) -> Option<P> {
    let poly = cell(stars, v);
    let (a, mx, my) = if inside_convex(mesh.labels.points[v], &poly) && !boundary.meets(&poly) {
        let corner_h: Option<Vec<f64>> = density.map(|_| stars.star(v).iter().map(|&t| stars.h[t as usize]).collect());
        let near = stars.star(v).first().map_or(0, |&t| t as usize);
        density_moments(&poly, density.zip(corner_h.as_deref()).map(|(f, h)| Density::Corners(f, h, near)))
    } else {
        clipped_moments(mesh, stars, v, &poly, density)
    };
    (a > 0.0 && mx.is_finite() && my.is_finite()).then(|| [mx / a, my / a])
}

/// Laplacian smoothing's target for interior vertex `v`: the mean of its neighbours (each
/// counted once, however many of `v`'s triangles it is in).
pub fn laplacian_target(mesh: &LabeledMesh, stars: &Stars, v: usize) -> Option<P> {
    let tris = mesh.topology.triangles();
    let mut neighbours: Vec<usize> = stars.star(v).iter().flat_map(|&t| tris[t as usize].map(|x| x.index())).filter(|&u| u != v).collect();
    neighbours.sort_unstable();
    neighbours.dedup();
    let n = neighbours.len() as f64;
    let (sx, sy) = neighbours.iter().fold((0.0, 0.0), |(sx, sy), &u| {
        let p = mesh.point(crate::mesh::VertexId::new(u));
        (sx + p[0], sy + p[1])
    });
    (n > 0.0 && sx.is_finite() && sy.is_finite()).then(|| [sx / n, sy / n])
}

/// ODT's target for interior vertex `v`; with a sizing field (`stars` built with
/// [`Sample::Centroid`]), each triangle's area is weighted by `h⁻³` at its centroid (Chen's
/// density-weighted ODT, with the exponent that keeps the spacing: `super::sizing`).
pub fn odt_target(mesh: &LabeledMesh, stars: &Stars, v: usize) -> Option<P> {
    let tris = mesh.topology.triangles();
    let (mut s, mut sx, mut sy) = (0.0, 0.0, 0.0);
    for &t in stars.star(v) {
        let t = t as usize;
        let [a, b, c] = tris[t].map(|x| mesh.point(x));
        // h⁻³ at the centroid, not Lloyd's h⁻⁴: see the note on ODT in `super::sizing`.
        let rho = stars.h.get(t).map_or(1.0, |h| h.powi(-3));
        let (ar, cc) = (area(a, b, c) * rho, stars.circumcenters[t]);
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

    /// The star of every vertex, found by rotation, is its triangles in counter-clockwise fan
    /// order: each next triangle shares the edge from the vertex to the last corner of the one
    /// before. On a jittered square and on an L-shape (a re-entrant corner).
    /// Stars patched after flips ([`Stars::update`]) are those a fresh build gives, in the same
    /// order (so sums over a star keep their bits), with the same circumcenters, round after
    /// round of moves and flips on one view.
    #[test]
    fn stars_updated_after_flips_are_the_fresh_stars() {
        use crate::optimize::tri::FlipMesh;
        let mut current = crate::dec::unit_square_mesh(14, 0.3, 9);
        let fixed = current.topology.boundary_vertex_mask();
        let mut fm = FlipMesh::from_topology(&current.topology);
        let mut stars = Stars::new(&current, None);
        let mut total = 0;
        for round in 0..6 {
            for v in 0..current.n_vertices() {
                if !fixed[v] {
                    let s = 0.012 * (((v * 7 + round * 13) % 11) as f64 / 10.0 - 0.5);
                    current.labels.points[v][(v + round) % 2] += s;
                }
            }
            total += fm.make_regular(&current.labels, None).unwrap();
            let changed: Vec<usize> = fm.take_touched().into_iter().map(|t| t as usize).collect();
            std::sync::Arc::make_mut(&mut current.topology).reconnect(&changed, |t| fm.slot_triangle(t), |t, k| fm.across(t, k));
            stars = stars.update(&current, &changed, None);
            let fresh = Stars::new(&current, None);
            for v in 0..current.n_vertices() {
                assert_eq!(stars.star(v), fresh.star(v), "round {round}, vertex {v}");
            }
            let bits = |s: &Stars| s.circumcenters.iter().map(|c| c.map(f64::to_bits)).collect::<Vec<_>>();
            assert_eq!(bits(&stars), bits(&fresh), "round {round}");
        }
        assert!(total >= 10, "only {total} flips: the patch went untested");
    }

    #[test]
    fn stars_are_counter_clockwise_fans() {
        let lshape = crate::generate::generate(&crate::generate::Domain::LShape.into(), 400, 0.3, 2).unwrap();
        for mesh in [crate::dec::unit_square_mesh(7, 0.3, 1), lshape] {
            let stars = Stars::new(&mesh, None);
            let tris = mesh.topology.triangles();
            for v in 0..mesh.n_vertices() {
                let star = stars.star(v);
                let mut expected: Vec<u32> = (0..tris.len() as u32).filter(|&t| tris[t as usize].iter().any(|x| x.index() == v)).collect();
                let mut got = star.to_vec();
                expected.sort();
                got.sort();
                assert_eq!(got, expected, "vertex {v}: the star's triangles");
                let after_v = |t: u32| {
                    let tri = tris[t as usize].map(|x| x.index());
                    let k = tri.iter().position(|&x| x == v).unwrap();
                    (tri[(k + 1) % 3], tri[(k + 2) % 3])
                };
                for w in star.windows(2) {
                    assert_eq!(after_v(w[0]).1, after_v(w[1]).0, "vertex {v}: {} then {} is not a counter-clockwise step", w[0], w[1]);
                }
            }
        }
    }

    /// Every interior cell of an L-shape clipped by the mesh's triangles has the area of the
    /// cell within the L computed independently (the L's outline clipped by the cell), and a
    /// cell that meets no boundary edge is the cell itself.
    #[test]
    fn cells_clipped_by_the_mesh_are_cells_within_the_domain() {
        let generated = crate::generate::generate(&crate::generate::Domain::LShape.into(), 600, 0.3, 3).unwrap();
        // A quality mesh has every circumcenter inside: push the interior corner of a few
        // boundary triangles to just inside their boundary edge, so that those triangles turn
        // obtuse and the cells of their corners reach outside the domain.
        let on_boundary = generated.topology.boundary_vertex_mask();
        let mut labels = generated.labels.clone();
        let mut moved = vec![false; generated.n_vertices()];
        for tri in generated.topology.triangles().iter().step_by(7) {
            let t = tri.map(|x| x.index());
            let Some(k) = (0..3).find(|&k| !on_boundary[t[k]] && on_boundary[t[(k + 1) % 3]] && on_boundary[t[(k + 2) % 3]]) else { continue };
            let (v, a, b) = (t[k], labels.points[t[(k + 1) % 3]], labels.points[t[(k + 2) % 3]]);
            if std::mem::replace(&mut moved[v], true) {
                continue;
            }
            // The triangle is counter-clockwise, so the domain is to the left of b → a.
            let (m, n) = ([(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0], [b[1] - a[1], a[0] - b[0]]);
            labels.points[v] = [m[0] - 0.1 * n[0], m[1] - 0.1 * n[1]];
        }
        let (mesh, _) = super::super::retri::Retriangulator::Domain.apply(&generated, &labels).unwrap();
        let stars = Stars::new(&mesh, None);
        let boundary = DomainBoundary::of(&mesh);
        let outline = vec![[-1.0, -1.0], [0.0, -1.0], [0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [-1.0, 1.0]];
        let interior: Vec<usize> = (0..mesh.n_vertices()).filter(|&v| !mesh.topology.boundary_vertex_mask()[v]).collect();
        let (mut whole, mut crossing) = (0, 0);
        for &v in &interior {
            let poly = cell(&stars, v);
            let clipped = clipped_moments(&mesh, &stars, v, &poly, None);
            let inside = moments(&clip(&outline, &poly));
            assert!((clipped.0 - inside.0).abs() <= 1e-12 * inside.0.abs().max(1e-300), "vertex {v}: clipped area {} against {}", clipped.0, inside.0);
            if boundary.meets(&poly) {
                crossing += 1;
            } else {
                whole += 1;
                assert!((clipped.0 - moments(&poly).0).abs() <= 1e-12 * clipped.0, "vertex {v}: an inside cell changed by clipping");
            }
        }
        assert!(whole > 100 && crossing > 0, "{whole} whole cells, {crossing} crossing");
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
