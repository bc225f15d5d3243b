//! The study's input meshes, seeded: a jittered grid, a random Delaunay square and an
//! L-shape, each of about `n` vertices in (a part of) the unit square.
//!
//! Boundary vertices are evenly spaced along the boundary and stay there (the methods fix
//! them). The L-shape `[0,1]² \ (½,1]²` is triangulated as the Delaunay triangulation of its
//! points with the triangles in the notch dropped; its boundary points are spaced like the
//! interior ones, so every boundary segment is a Delaunay edge (its diametral circle is
//! empty), and the generator checks that the result covers exactly the L (area ¾, every
//! triangle inside).
//!
//! ```
//! use hotmesh::optimize::study_meshes::{study_mesh, StudyMesh};
//! for kind in StudyMesh::ALL {
//!     let mesh = study_mesh(kind, 300, 1)?;
//!     assert_eq!(mesh, study_mesh(kind, 300, 1)?, "{}: a seed names the mesh", kind.name());
//! }
//! # Ok::<(), hotmesh::Failure>(())
//! ```

use crate::mesh::LabeledMesh;
use crate::regular::build_delaunay;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use serde::Serialize;

/// The meshes the optimizer studies run on, generated at any size from a seed ([`study_mesh`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum StudyMesh {
    /// Grid points of the unit square, interior ones moved by up to 0.3 spacings.
    JitteredGrid,
    /// Evenly spaced boundary points and uniform random interior points.
    RandomSquare,
    /// A jittered grid on the unit L-shape `[0,1]² \ (½,1]²`: the unit square less its
    /// upper-right quarter. Not [`crate::generate::Domain::LShape`], which is `(-1,1)²` less
    /// its lower-right quarter.
    #[cfg_attr(feature = "clap", value(alias = "l-shape"))]
    UnitLShape,
}

impl StudyMesh {
    /// Every study mesh, in the reports' order.
    pub const ALL: [StudyMesh; 3] = [StudyMesh::JitteredGrid, StudyMesh::RandomSquare, StudyMesh::UnitLShape];
    /// The name the reports print.
    pub fn name(self) -> &'static str {
        match self {
            StudyMesh::JitteredGrid => "jittered grid",
            StudyMesh::RandomSquare => "random Delaunay square",
            StudyMesh::UnitLShape => "unit L-shape",
        }
    }
}

fn in_notch(p: [f64; 2]) -> bool {
    p[0] > 0.5 && p[1] > 0.5
}

/// Grid points `(i/k, j/k)`, interior ones jittered by up to `jitter / k`, kept when `keep`.
fn jittered_points(k: usize, jitter: f64, rng: &mut ChaCha8Rng, keep: impl Fn([f64; 2]) -> bool, on_boundary: impl Fn(usize, usize) -> bool) -> Vec<[f64; 2]> {
    let h = 1.0 / k as f64;
    let mut pts = Vec::new();
    for j in 0..=k {
        for i in 0..=k {
            let mut p = [i as f64 * h, j as f64 * h];
            if !keep(p) {
                continue;
            }
            if !on_boundary(i, j) {
                p[0] += rng.random_range(-jitter..jitter) * h;
                p[1] += rng.random_range(-jitter..jitter) * h;
            }
            pts.push(p);
        }
    }
    pts
}

/// The mesh of `kind` with about `n` vertices, from `seed`.
pub fn study_mesh(kind: StudyMesh, n: usize, seed: u64) -> Result<LabeledMesh, crate::Failure> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let pts = match kind {
        StudyMesh::JitteredGrid => {
            let k = ((n as f64).sqrt().round() as usize).max(3) - 1;
            jittered_points(k, 0.3, &mut rng, |_| true, |i, j| i == 0 || j == 0 || i == k || j == k)
        }
        StudyMesh::RandomSquare => {
            // 4k boundary points, n - 4k interior, with k ≈ √n so the spacings match.
            let k = ((n as f64).sqrt().round() as usize).max(2);
            let h = 1.0 / k as f64;
            let mut pts = Vec::with_capacity(n);
            for i in 0..k {
                let t = i as f64 * h;
                pts.extend([[t, 0.0], [1.0, t], [1.0 - t, 1.0], [0.0, 1.0 - t]]);
            }
            while pts.len() < n.max(4 * k + 1) {
                let p = [rng.random_range(0.0..1.0), rng.random_range(0.0..1.0)];
                if p[0] > 0.0 && p[1] > 0.0 {
                    pts.push(p);
                }
            }
            pts
        }
        StudyMesh::UnitLShape => {
            // (k+1)² · ¾ ≈ n points; k even so that ½ is a grid line.
            let k = (((n as f64 / 0.75).sqrt() - 1.0).round() as usize / 2 * 2).max(4);
            let half = k / 2;
            jittered_points(
                k,
                0.25,
                &mut rng,
                |p| !in_notch(p),
                |i, j| i == 0 || j == 0 || (i == k && j <= half) || (j == k && i <= half) || (i == half && j >= half) || (j == half && i >= half),
            )
        }
    };
    let r = build_delaunay(&pts).map_err(|e| e.to_string())?;
    if !r.hidden.is_empty() {
        return Err(format!("{} points hidden in a Delaunay triangulation", r.hidden.len()).into());
    }
    if kind != StudyMesh::UnitLShape {
        return Ok(r.mesh);
    }
    let mesh = r.mesh;
    let tris: Vec<[usize; 3]> = mesh
        .topology
        .triangles()
        .iter()
        .map(|t| t.map(|v| v.index()))
        .filter(|t| {
            let c = t.iter().fold([0.0, 0.0], |s, &v| [s[0] + pts[v][0] / 3.0, s[1] + pts[v][1] / 3.0]);
            !in_notch(c)
        })
        .collect();
    let l = LabeledMesh::from_arrays(&pts, None, &tris).map_err(|e| e.to_string())?;
    let area: f64 = l.topology.triangle_ids().map(|t| 0.5 * l.doubled_signed_area(t)).sum();
    if (area - 0.75).abs() > 1e-9 {
        return Err(format!("the L-shape's triangles cover area {area}, not 3/4").into());
    }
    Ok(l)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_study_mesh_has_about_n_vertices_and_a_fixed_boundary() {
        for kind in StudyMesh::ALL {
            let m = study_mesh(kind, 300, 1).unwrap();
            let n = m.n_vertices();
            assert!((250..=350).contains(&n), "{kind:?}: {n} vertices");
            assert!(m.topology.unreferenced_vertices().is_empty());
            let b = m.topology.boundary_vertex_mask();
            for (v, p) in m.labels.points.iter().enumerate() {
                if b[v] {
                    let on = p[0] == 0.0 || p[1] == 0.0 || p[0] == 1.0 || p[1] == 1.0 || p[0] == 0.5 || p[1] == 0.5;
                    assert!(on, "{kind:?}: boundary vertex {v} at {p:?}");
                }
            }
        }
    }
}
