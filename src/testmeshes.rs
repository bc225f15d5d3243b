//! Meshes every test, benchmark and study shares: the paper's examples, [SPEC](crate::docs::spec)'s reference
//! triangles, and seeded random generators (Delaunay, weighted, inverted, and thin: caps,
//! needles, slivers).
//!
//! Random meshes take an explicit seed and use ChaCha8, whose stream is fixed across platforms
//! and versions, so a seed names the same mesh everywhere.
//!
//! ```
//! use hotmesh::testmeshes::{fig51, random_delaunay, thin_mesh, Thin};
//! assert_eq!(fig51().n_vertices(), 5); // [M] Figure 5.1: five points, vertex 4 the free one
//! let a = random_delaunay(11, 100, 1e-3)?;
//! assert_eq!(a, random_delaunay(11, 100, 1e-3)?); // the seed names the mesh
//! let needles = thin_mesh(1, Thin::Needle, 1e-8, 0.0)?;
//! assert!(needles.n_triangles() > 0);
//! # Ok::<(), hotmesh::testmeshes::TestMeshError>(())
//! ```

use crate::mesh::{LabeledMesh, MeshError, VertexId};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use spade::{DelaunayTriangulation, HasPosition, Point2, Triangulation};

/// The \[M\] Figure 5.1 mesh: points `(0,-1), (0,1), (4,0), (8,0), (6,0)`, vertex 4 = (6,0) free.
pub fn fig51() -> LabeledMesh {
    let points = [[0.0, -1.0], [0.0, 1.0], [4.0, 0.0], [8.0, 0.0], [6.0, 0.0]];
    let triangles = [[0, 1, 2], [1, 2, 4], [0, 2, 4], [1, 4, 3], [0, 4, 3]];
    let mut m = LabeledMesh::from_arrays(&points, None, &triangles).expect("valid");
    m.normalize_orientation().expect("orientable");
    m
}

/// The free vertex (6,0) of [`fig51`].
pub const FIG51_FREE: VertexId = VertexId(4);

/// The unit right triangle `(0,0), (1,0), (0,1)`.
pub fn unit_right_triangle() -> LabeledMesh {
    LabeledMesh::from_arrays(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], None, &[[0, 1, 2]])
        .expect("valid")
}

/// The equilateral triangle of side 1 (its apex is irrational, so only f64-close).
pub fn equilateral_triangle() -> LabeledMesh {
    let h = 3f64.sqrt() / 2.0;
    LabeledMesh::from_arrays(&[[0.0, 0.0], [1.0, 0.0], [0.5, h]], None, &[[0, 1, 2]])
        .expect("valid")
}

#[derive(Clone, Copy)]
struct Indexed {
    p: Point2<f64>,
    index: usize,
}

impl HasPosition for Indexed {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.p
    }
}

/// The Delaunay triangulation of `points` (spade's `bulk_load`), in input numbering, with
/// counter-clockwise triangles. Returns `None` when spade rejects the input or it is degenerate.
pub fn delaunay(points: &[[f64; 2]], weights: Option<&[f64]>) -> Option<LabeledMesh> {
    let verts: Vec<Indexed> = points
        .iter()
        .enumerate()
        .map(|(index, p)| Indexed {
            p: Point2::new(p[0], p[1]),
            index,
        })
        .collect();
    let dt = DelaunayTriangulation::<Indexed>::bulk_load(verts).ok()?;
    if dt.num_vertices() != points.len() {
        return None; // duplicates were merged
    }
    let tris: Vec<[usize; 3]> = dt
        .inner_faces()
        .map(|f| f.vertices().map(|v| v.data().index))
        .collect();
    if tris.is_empty() {
        return None;
    }
    let mut m = LabeledMesh::from_arrays(points, weights, &tris).ok()?;
    m.normalize_orientation().ok()?;
    Some(m)
}

/// Uniform in `[-r, r]`, and 0 when `r` is 0 (an empty range would panic).
fn symmetric(rng: &mut ChaCha8Rng, r: f64) -> f64 {
    if r > 0.0 {
        rng.random_range(-r..r)
    } else {
        0.0
    }
}

/// `n` uniform points in the unit square (at least 3, in general position with probability 1).
pub fn random_points(rng: &mut ChaCha8Rng, n: usize) -> Vec<[f64; 2]> {
    (0..n)
        .map(|_| [rng.random_range(0.0..1.0), rng.random_range(0.0..1.0)])
        .collect()
}

/// A seeded random Delaunay mesh of `n` points with weights uniform in `[0, weight_scale)`.
/// A weight scale that is not finite is an error: no draw could ever give a valid mesh.
pub fn random_delaunay(seed: u64, n: usize, weight_scale: f64) -> Result<LabeledMesh, TestMeshError> {
    if !weight_scale.is_finite() {
        return Err(TestMeshError::Parameter { name: "weight_scale", value: weight_scale, why: "must be finite" });
    }
    Ok(draw_delaunay(seed, n, weight_scale))
}

/// [`random_delaunay`] with zero weights, which cannot fail.
pub(crate) fn random_delaunay_unweighted(seed: u64, n: usize) -> LabeledMesh {
    draw_delaunay(seed, n, 0.0)
}

/// Draws until the points and weights (`weight_scale` finite) make a valid Delaunay mesh.
fn draw_delaunay(seed: u64, n: usize, weight_scale: f64) -> LabeledMesh {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    loop {
        let pts = random_points(&mut rng, n.max(3));
        let w: Vec<f64> = (0..pts.len())
            .map(|_| rng.random_range(0.0..1.0) * weight_scale)
            .collect();
        if let Some(m) = delaunay(&pts, Some(&w)) {
            return m;
        }
    }
}

/// A labeled abstract triangulation: a random Delaunay mesh whose vertices are then displaced by
/// up to `jitter` (relative to the unit square), so some triangles invert or overlap, with
/// weights of either sign up to `weight_scale`. Zero-area triangles are re-drawn.
pub fn random_abstract(seed: u64, n: usize, jitter: f64, weight_scale: f64) -> LabeledMesh {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x9E37_79B9_7F4A_7C15);
    let base = random_delaunay_unweighted(seed, n);
    loop {
        let mut m = base.clone();
        for p in m.labels.points.iter_mut() {
            p[0] += symmetric(&mut rng, jitter);
            p[1] += symmetric(&mut rng, jitter);
        }
        for w in m.labels.weights.iter_mut() {
            *w = symmetric(&mut rng, weight_scale);
        }
        if m.zero_area_triangles().is_empty() {
            return m;
        }
    }
}

/// Why a test mesh could not be made from its parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TestMeshError {
    /// A parameter outside its range.
    #[error("{name} = {value}: {why}")]
    Parameter {
        /// The parameter's name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must be.
        why: &'static str,
    },
    /// The vertices and triangles do not make a valid mesh.
    #[error(transparent)]
    Mesh(#[from] MeshError),
}

/// A regular grid of `nx × ny` squares on `[0, nx] × [0, ny]`, each split along a diagonal,
/// scaled by `scale`. Meshes of any size for benchmarks; every triangle has the same shape. A
/// scale that is not finite and positive is an error.
pub fn grid(nx: usize, ny: usize, scale: f64) -> Result<LabeledMesh, TestMeshError> {
    if !(scale.is_finite() && scale > 0.0) {
        return Err(TestMeshError::Parameter { name: "scale", value: scale, why: "must be finite and positive" });
    }
    let id = |i: usize, j: usize| j * (nx + 1) + i;
    let mut points = Vec::with_capacity((nx + 1) * (ny + 1));
    for j in 0..=ny {
        for i in 0..=nx {
            points.push([i as f64 * scale, j as f64 * scale]);
        }
    }
    let mut tris = Vec::with_capacity(2 * nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            tris.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            tris.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    Ok(LabeledMesh::from_arrays(&points, None, &tris)?)
}

/// A grid with every vertex displaced by up to `jitter` spacings and weights in
/// `[0, weight_scale)`: a cheap, large, realistic mesh for benchmarks.
pub fn jittered_grid(
    seed: u64,
    nx: usize,
    ny: usize,
    jitter: f64,
    weight_scale: f64,
) -> LabeledMesh {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut m = grid(nx, ny, 1.0).expect("a grid of unit squares is a valid mesh");
    for p in m.labels.points.iter_mut() {
        p[0] += symmetric(&mut rng, jitter);
        p[1] += symmetric(&mut rng, jitter);
    }
    for w in m.labels.weights.iter_mut() {
        *w = rng.random_range(0.0..1.0) * weight_scale;
    }
    m
}

/// The badly shaped triangles of the degenerate-configuration suites, by their 2D names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Thin {
    /// One angle near 180°: a vertex sits `delta` inside the middle of the opposite edge.
    Cap,
    /// One edge `delta` long, with a tiny angle opposite it and two near 90°.
    Needle,
    /// Every triangle flat: a random Delaunay mesh with `y` scaled by `delta`.
    Sliver,
}

impl Thin {
    /// The three kinds, in the order the suites sweep them.
    pub const ALL: [Thin; 3] = [Thin::Cap, Thin::Needle, Thin::Sliver];
}

/// A seeded mesh with thin triangles of the given kind, of thickness `delta` relative to a unit
/// size, with weights of either sign up to `weight_scale · delta²` (weights are squared lengths,
/// so this keeps the weighted circumcenters near the thin triangles instead of far away).
///
/// Caps and needles are fans: a centre vertex and 5 to 8 vertices on the unit circle (a convex
/// ring, so every fan triangle is counter-clockwise) with one fan triangle made thin.
///
/// `delta` must be finite and positive (at most 2 for a needle: a chord of the unit circle), and
/// `weight_scale` finite; anything else is an error, never a mesh with NaN coordinates.
pub fn thin_mesh(seed: u64, kind: Thin, delta: f64, weight_scale: f64) -> Result<LabeledMesh, TestMeshError> {
    if !(delta.is_finite() && delta > 0.0) {
        return Err(TestMeshError::Parameter { name: "delta", value: delta, why: "must be finite and positive" });
    }
    if kind == Thin::Needle && delta > 2.0 {
        return Err(TestMeshError::Parameter { name: "delta", value: delta, why: "a needle's short edge is a chord of the unit circle, at most 2 long" });
    }
    if !weight_scale.is_finite() {
        return Err(TestMeshError::Parameter { name: "weight_scale", value: weight_scale, why: "must be finite" });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xC0FF_EE00_7417_0001);
    let mut mesh = match kind {
        Thin::Sliver => {
            let mut m = random_delaunay_unweighted(seed, 5 + (seed % 12) as usize);
            for p in m.labels.points.iter_mut() {
                p[1] *= delta;
            }
            m
        }
        Thin::Cap | Thin::Needle => {
            let k = 5 + (seed % 4) as usize;
            let gap = std::f64::consts::TAU / k as f64;
            let mut angles: Vec<f64> = (0..k)
                .map(|i| (i as f64 + symmetric(&mut rng, 0.3)) * gap)
                .collect();
            if kind == Thin::Needle {
                // Ring vertex 1 a chord of length `delta` from ring vertex 0.
                angles[1] = angles[0] + 2.0 * (delta / 2.0).asin();
            }
            let ring: Vec<[f64; 2]> = angles.iter().map(|a| [a.cos(), a.sin()]).collect();
            let centre = if kind == Thin::Cap {
                // On the chord from ring 0 to ring 1, moved `delta` towards the inside.
                let s = rng.random_range(0.3..0.7);
                let (a, b) = (ring[0], ring[1]);
                let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
                let len = ex.hypot(ey);
                let inward = [-ey / len, ex / len];
                [
                    a[0] + s * ex + delta * inward[0],
                    a[1] + s * ey + delta * inward[1],
                ]
            } else {
                [symmetric(&mut rng, 0.2), symmetric(&mut rng, 0.2)]
            };
            let mut points = vec![centre];
            points.extend(ring);
            let triangles: Vec<[usize; 3]> = (0..k).map(|i| [0, 1 + i, 1 + (i + 1) % k]).collect();
            LabeledMesh::from_arrays(&points, None, &triangles)?
        }
    };
    for w in mesh.labels.weights.iter_mut() {
        *w = symmetric(&mut rng, weight_scale * delta * delta);
    }
    Ok(mesh)
}
