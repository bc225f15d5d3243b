//! Meshes for DEC problems and benches: renumberings (shuffled, spatially sorted) of a mesh,
//! and seeded meshes of the square, the L-shape and the square with a hole (spade's
//! constrained Delaunay refinement) until `generate` provides them.
//!
//! ```
//! use hotmesh::dec::{refined_domain, shuffled, spatially_sorted};
//! use hotmesh::generate::Domain;
//! let holed = refined_domain(Domain::Holed, 400, 1);
//! // Renumberings change the order of the vertices, not the mesh.
//! let (a, b) = (shuffled(&holed, 2), spatially_sorted(&holed));
//! assert_eq!((a.n_vertices(), a.n_triangles()), (b.n_vertices(), b.n_triangles()));
//! ```

use crate::mesh::LabeledMesh;
use rand::rngs::ChaCha8Rng;
use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};

/// The same mesh with vertex `v` renamed `new_of_old[v]` (a permutation): same triangles, same
/// labels, only the numbering changes.
pub fn renumbered(mesh: &LabeledMesh, new_of_old: &[usize]) -> LabeledMesh {
    let n = mesh.n_vertices();
    assert_eq!(new_of_old.len(), n, "one new index per vertex");
    let mut points = vec![[0.0; 2]; n];
    let mut weights = vec![0.0; n];
    for (old, &new) in new_of_old.iter().enumerate() {
        points[new] = mesh.labels.points[old];
        weights[new] = mesh.labels.weights[old];
    }
    let tris: Vec<[usize; 3]> = mesh.topology.triangles().iter().map(|t| t.map(|v| new_of_old[v.index()])).collect();
    LabeledMesh::from_arrays(&points, Some(&weights), &tris).expect("a renumbering keeps the mesh valid")
}

/// A uniformly random renumbering (ChaCha8, `seed`).
pub fn shuffled(mesh: &LabeledMesh, seed: u64) -> LabeledMesh {
    let mut perm: Vec<usize> = (0..mesh.n_vertices()).collect();
    perm.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
    renumbered(mesh, &perm)
}

/// Renumbered along a Z-order (Morton) curve of the bounding box: neighbours get nearby
/// numbers, the numbering a mesher or a space-filling-curve sort would give.
pub fn spatially_sorted(mesh: &LabeledMesh) -> LabeledMesh {
    let pts = &mesh.labels.points;
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in pts {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let key = |p: &[f64; 2]| -> u64 {
        let q = |k: usize| (((p[k] - lo[k]) / (hi[k] - lo[k]).max(f64::MIN_POSITIVE)) * 65535.0) as u64;
        let spread = |mut x: u64| {
            x &= 0xFFFF;
            x = (x | (x << 8)) & 0x00FF_00FF;
            x = (x | (x << 4)) & 0x0F0F_0F0F;
            x = (x | (x << 2)) & 0x3333_3333;
            (x | (x << 1)) & 0x5555_5555
        };
        spread(q(0)) | (spread(q(1)) << 1)
    };
    let mut order: Vec<usize> = (0..pts.len()).collect();
    order.sort_by_key(|&v| (key(&pts[v]), v));
    let mut new_of_old = vec![0; pts.len()];
    for (new, &old) in order.iter().enumerate() {
        new_of_old[old] = new;
    }
    renumbered(mesh, &new_of_old)
}

/// Delaunay of `n` uniform random points in the unit square (ChaCha8, `seed`), in the order
/// drawn: a random vertex numbering. The domain is their convex hull (hull slivers included).
pub fn random_square(n: usize, seed: u64) -> LabeledMesh {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let pts: Vec<[f64; 2]> = (0..n).map(|_| [rng.random_range(0.0..1.0), rng.random_range(0.0..1.0)]).collect();
    crate::testmeshes::delaunay(&pts, None).expect("random points triangulate")
}

/// The domains of the DEC problems with known solutions: the crate's one list of named
/// domains, the same shapes [`crate::generate::generate`] meshes.
pub use crate::generate::Domain;

/// The mesh of a refined constrained Delaunay triangulation: its inner faces less the ones the
/// refinement excluded (outside the constraints), counter-clockwise, vertices numbered by first
/// use.
pub fn refined_mesh(
    cdt: &spade::ConstrainedDelaunayTriangulation<spade::Point2<f64>>,
    refinement: &spade::RefinementResult,
) -> Result<LabeledMesh, crate::mesh::MeshError> {
    use spade::Triangulation;
    let excluded: std::collections::HashSet<_> = refinement.excluded_faces.iter().copied().collect();
    let mut id = vec![usize::MAX; cdt.num_vertices()];
    let (mut pts, mut tris) = (Vec::new(), Vec::new());
    for f in cdt.inner_faces() {
        if excluded.contains(&f.fix()) {
            continue;
        }
        tris.push(f.vertices().map(|v| {
            let k = v.fix().index();
            if id[k] == usize::MAX {
                id[k] = pts.len();
                let p = v.position();
                pts.push([p.x, p.y]);
            }
            id[k]
        }));
    }
    let mut m = LabeledMesh::from_arrays(&pts, None, &tris)?;
    m.normalize_orientation()?;
    Ok(m)
}

/// A quality mesh of `domain` with about `n` vertices: spade's constrained Delaunay
/// refinement (angles ≥ 30° away from constraints, triangle areas ≤ about `2·area/n`), the
/// vertices then numbered randomly (ChaCha8, `seed`), as an unstructured mesher would leave
/// them. Deterministic.
pub fn refined_domain(domain: Domain, n: usize, seed: u64) -> LabeledMesh {
    use spade::{ConstrainedDelaunayTriangulation, Point2, RefinementParameters, Triangulation};
    let area = domain.area();
    let h = (area / n.max(4) as f64).sqrt();
    let mut cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::new();
    for lp in domain.study_rings(h) {
        for k in 0..lp.len() {
            let (a, b) = (lp[k], lp[(k + 1) % lp.len()]);
            cdt.add_constraint_edge(Point2::new(a[0], a[1]), Point2::new(b[0], b[1])).expect("finite points");
        }
    }
    // Refinement leaves triangles of about half the bound on average: T ≈ 2V.
    let params = RefinementParameters::<f64>::new()
        .with_max_allowed_area(1.1 * area / n.max(4) as f64)
        .exclude_outer_faces(true)
        .with_max_additional_vertices(4 * n + 1000);
    let res = cdt.refine(params);
    let m = refined_mesh(&cdt, &res).expect("spade's refinement is a valid mesh");
    shuffled(&m, seed)
}
