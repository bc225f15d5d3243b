//! Initial meshes of real domains: a unit square, a disk, an L-shape, or any polygon with
//! holes, triangulated by spade's constrained Delaunay refinement (Ruppert/Chew, 30° angle
//! limit) to a requested vertex count, optionally jittered.
//!
//! The boundary is split first into edges of about the target spacing `h`, so boundary and
//! interior resolution match; the refinement's maximum triangle area is then adjusted until
//! the vertex count is within 1% of the request (an error past 5%). Jitter moves each interior
//! vertex by a uniform random offset of at most `jitter · h` (seeded ChaCha8, so a seed names
//! the same mesh everywhere), keeping it inside its star, and the result is re-triangulated
//! (constrained Delaunay again), so every output is a valid constrained Delaunay mesh whose
//! boundary edges are exactly the domain's boundary segments.
//!
//! ```
//! use hotmesh::generate::{generate, Domain, DomainSpec, PolygonDomain};
//!
//! // The L-shape, and a polygon of one's own: a triangle with a triangular hole.
//! let l = generate(&Domain::LShape.into(), 500, 0.3, 1)?;
//! let outer = vec![[0.0, 0.0], [4.0, 0.0], [2.0, 3.0]];
//! let hole = vec![[1.5, 0.5], [2.5, 0.5], [2.0, 1.5]];
//! let holed = generate(&DomainSpec::Polygon(PolygonDomain::new(outer, vec![hole])?), 300, 0.0, 1)?;
//! for m in [&l, &holed] {
//!     assert!(m.n_vertices().abs_diff(if m.n_vertices() > 400 { 500 } else { 300 }) <= 25);
//! }
//! # Ok::<(), hotmesh::Error>(())
//! ```

mod domain;
pub mod polygon;

pub use domain::Domain;
pub use polygon::{PolygonDomain, PolygonError};

use crate::mesh::LabeledMesh;
use crate::regular::cdt::{domain_faces, face_triples, spade_cdt, CdtError};
use crate::regular::constrained_delaunay;
use crate::predicates::orient2d;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use spade::{RefinementParameters, Triangulation};
use std::cmp::Ordering;

/// What [`generate`] meshes: a named [`Domain`] or any polygon with holes.
#[derive(Clone, Debug, PartialEq)]
pub enum DomainSpec {
    /// One of the named domains.
    Named(Domain),
    /// Any polygon with holes.
    Polygon(PolygonDomain),
}

impl From<Domain> for DomainSpec {
    fn from(d: Domain) -> Self {
        DomainSpec::Named(d)
    }
}

impl From<PolygonDomain> for DomainSpec {
    fn from(p: PolygonDomain) -> Self {
        DomainSpec::Polygon(p)
    }
}

impl DomainSpec {
    /// A short name, for reports.
    pub fn name(&self) -> &'static str {
        match self {
            DomainSpec::Named(d) => d.name(),
            DomainSpec::Polygon(_) => "polygon",
        }
    }

    /// Area of the domain (of the disk itself, not of its inscribed polygon).
    pub fn area(&self) -> f64 {
        match self {
            DomainSpec::Named(d) => d.area(),
            DomainSpec::Polygon(p) => p.area(),
        }
    }

    /// The polygon that is meshed (for the disk: the inscribed regular polygon with edges of
    /// about `h`).
    pub fn polygon(&self, h: f64) -> PolygonDomain {
        match self {
            DomainSpec::Named(d) => d.polygon(h),
            DomainSpec::Polygon(p) => p.clone(),
        }
    }
}

/// Why a mesh could not be generated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GenerateError {
    /// A vertex count below what the boundary alone needs.
    #[error("{requested} vertices are too few: the boundary alone needs about {boundary}")]
    TooFew {
        /// The count asked for.
        requested: usize,
        /// About how many the boundary needs.
        boundary: usize,
    },
    /// A jitter outside `[0, 1)`.
    #[error("jitter must be finite and in [0, 1), got {0}")]
    Jitter(f64),
    /// The refinement could not come within 5% of the count.
    #[error("the refinement got {got} vertices, not within 5% of the {requested} requested")]
    Missed {
        /// The count asked for.
        requested: usize,
        /// The count it reached.
        got: usize,
    },
    /// The domain's constrained triangulation failed.
    #[error("the domain cannot be triangulated: {0}")]
    Cdt(#[from] CdtError),
}

/// A constrained Delaunay mesh of `domain` with about `n` vertices (within 5%, usually 1%),
/// zero weights, vertices in Hilbert order (of their unjittered places) and triangles by their
/// smallest vertex, triangles
/// counter-clockwise, boundary edges = the domain's boundary split
/// into segments of about the mean spacing. `jitter` (in `[0, 1)`, a fraction of the mean
/// spacing) displaces interior vertices at random; `seed` fixes that randomness.
///
/// ```
/// use hotmesh::generate::{generate, Domain};
/// let a = generate(&Domain::Disk.into(), 1000, 0.2, 42)?;
/// let b = generate(&Domain::Disk.into(), 1000, 0.2, 42)?;
/// assert_eq!(a, b); // a seed names the same mesh
/// assert!(a.n_vertices().abs_diff(1000) <= 50);
/// # Ok::<(), hotmesh::generate::GenerateError>(())
/// ```
pub fn generate(domain: &DomainSpec, n: usize, jitter: f64, seed: u64) -> Result<LabeledMesh, GenerateError> {
    if !(jitter.is_finite() && (0.0..1.0).contains(&jitter)) {
        return Err(GenerateError::Jitter(jitter));
    }
    let area = domain.area();
    // Mean spacing of an equilateral mesh with n vertices: n · (√3/2) h² ≈ area.
    let h = (2.0 * area / (3f64.sqrt() * n.max(1) as f64)).sqrt();
    let poly = domain.polygon(h);
    // The boundary's share, counted before it is split: a sliver domain (a triangle 1e-15 high)
    // has a spacing so small that its splitting alone would take gigabytes.
    let boundary_estimate: f64 = poly
        .rings()
        .map(|ring| {
            let m = ring.len();
            (0..m).map(|i| (distance(ring[i], ring[(i + 1) % m]) / h).round().max(1.0)).sum::<f64>()
        })
        .sum();
    if !(boundary_estimate * 20.0 <= n as f64 * 19.0) {
        return Err(GenerateError::TooFew { requested: n, boundary: boundary_estimate.min(usize::MAX as f64) as usize });
    }
    let (points, constraints) = split_boundary(&poly, h);
    let nb = points.len();
    // Room for at least a few interior vertices per boundary vertex is not needed, but the
    // count must be reachable: the boundary alone may not exceed the request.
    if n < 8 || nb * 20 > n * 19 {
        return Err(GenerateError::TooFew { requested: n, boundary: nb });
    }
    let holes = poly.holes.len();
    // Triangles of a triangulation with n vertices, nb on the boundary and `holes` holes.
    let triangles = (2 * n + 2 * holes).saturating_sub(nb + 2).max(1);
    let mut max_area = 2.0 * area / triangles as f64;
    let mut best: Option<(usize, crate::regular::cdt::Cdt)> = None;
    for _ in 0..16 {
        let mut cdt = spade_cdt(&points, &constraints)?;
        let params = RefinementParameters::<f64>::new()
            .exclude_outer_faces(true)
            .with_max_allowed_area(max_area)
            .with_max_additional_vertices(8 * n + 1000);
        cdt.refine(params);
        let got = cdt.num_vertices();
        let miss = got.abs_diff(n);
        let better = best.as_ref().is_none_or(|(m, _)| miss < *m);
        if better {
            best = Some((miss, cdt));
        }
        if miss * 100 <= n {
            break;
        }
        // The interior vertex count scales like 1 / max_area.
        let ratio = (got.saturating_sub(nb).max(1)) as f64 / (n - nb).max(1) as f64;
        max_area *= ratio.clamp(0.25, 4.0);
    }
    let Some((miss, cdt)) = best else { return Err(GenerateError::Missed { requested: n, got: 0 }) };
    let got = cdt.num_vertices();
    if miss * 20 > n {
        return Err(GenerateError::Missed { requested: n, got });
    }
    let mut pts: Vec<[f64; 2]> = cdt.vertices().map(|v| [v.position().x, v.position().y]).collect();
    let cons: Vec<[usize; 2]> = cdt
        .undirected_edges()
        .filter(|e| e.is_constraint_edge())
        .map(|e| e.vertices().map(|v| v.fix().index()))
        .collect();
    let mut tris = face_triples(&cdt, &domain_faces(&cdt));
    // The numbering follows the unjittered points, so a vertex has the same number whatever the
    // jitter and its seed.
    let order = crate::mesh::hilbert_order(&pts);
    if jitter > 0.0 {
        let on_boundary = {
            let mut b = vec![false; pts.len()];
            cons.iter().flatten().for_each(|&v| b[v] = true);
            b
        };
        jitter_interior(&mut pts, &tris, &on_boundary, jitter * h, seed);
        tris = constrained_delaunay(&pts, &cons)?;
    }
    let invalid = |e: crate::mesh::MeshError| GenerateError::Cdt(CdtError::Point { index: 0, what: e.to_string() });
    let mesh = LabeledMesh::from_arrays(&pts, None, &tris).map_err(invalid)?;
    // Written in Hilbert order, triangles by their smallest vertex: every command that sweeps
    // the mesh then reads each triangle's vertices from nearby memory (at 1M triangles the
    // refinement's own order made the energy pass 2.4-3x slower).
    crate::grad::layout::renumber(&mesh, &order).map_err(invalid)
}

fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt()
}

/// The rings' vertices, each edge split into equal pieces of length at most about `h`, and
/// the boundary edges between them.
fn split_boundary(poly: &PolygonDomain, h: f64) -> (Vec<[f64; 2]>, Vec<[usize; 2]>) {
    let mut points = Vec::new();
    let mut edges = Vec::new();
    for ring in poly.rings() {
        let start = points.len();
        let m = ring.len();
        for i in 0..m {
            let (a, b) = (ring[i], ring[(i + 1) % m]);
            let k = ((distance(a, b) / h).round() as usize).max(1);
            for j in 0..k {
                let t = j as f64 / k as f64;
                // a + t (b − a) keeps a coordinate exact where a and b share it, so axis-
                // aligned edges stay exactly straight.
                points.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
            }
        }
        let count = points.len() - start;
        edges.extend((0..count).map(|j| [start + j, start + (j + 1) % count]));
    }
    (points, edges)
}

/// Moves each interior vertex (in index order) by a uniform offset in the disk of radius
/// `radius`, retrying a few times when the offset would leave the vertex's star (which keeps
/// it inside the domain and the mesh valid).
fn jitter_interior(pts: &mut [[f64; 2]], tris: &[[usize; 3]], on_boundary: &[bool], radius: f64, seed: u64) {
    let mut star: Vec<Vec<usize>> = vec![Vec::new(); pts.len()];
    for (t, tri) in tris.iter().enumerate() {
        for &v in tri {
            star[v].push(t);
        }
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for v in 0..pts.len() {
        if on_boundary[v] {
            continue;
        }
        for _ in 0..8 {
            let (r, a): (f64, f64) = (rng.random_range(0.0..1.0), rng.random_range(0.0..1.0));
            let (r, a) = (radius * r.sqrt(), std::f64::consts::TAU * a);
            let q = [pts[v][0] + r * a.cos(), pts[v][1] + r * a.sin()];
            let ok = star[v].iter().all(|&t| {
                let p = tris[t].map(|x| if x == v { q } else { pts[x] });
                orient2d(p[0], p[1], p[2]) == Ordering::Greater
            });
            if ok {
                pts[v] = q;
                break;
            }
        }
    }
}
