//! The per-iteration log every method writes: one [`IterRow`] per iteration, as CSV and JSON,
//! mesh-quality columns, and the energy-against-iteration picture.

use crate::mesh::LabeledMesh;
use crate::predicates::orient2d;
use serde::Serialize;
use std::cmp::Ordering;
use std::fmt::Write;

/// One iteration of any method. Energies are the method's objective (★-HOT of its spec);
/// `trial` is `f(M')`, the objective of the moved labels on the old connectivity (the
/// extrapolation \[H\]'s loop sees), `after` is `E(M'')` on the re-triangulated mesh.
#[derive(Clone, Debug, Default, Serialize)]
pub struct IterRow {
    /// The stage that made the row: "hot", "nsh", "lloyd", "odt" (nsh's warm start is logged
    /// under the smoother's name).
    pub stage: String,
    pub iter: usize,
    /// `E(M)`: the objective at the start of the iteration.
    pub energy: f64,
    /// `f(M')` of the last step of the iteration.
    pub trial: f64,
    /// `E(M'')`: the objective at the end of the iteration.
    pub after: f64,
    pub flips: usize,
    pub collapses: usize,
    pub removals: usize,
    pub insertions: usize,
    /// Accepted step lengths of the position and weight line searches (0: no step).
    pub step_x: f64,
    pub step_w: f64,
    /// Which line-search rule accepted the position step: "strong-wolfe", "armijo", "none",
    /// or "smoother" (Lloyd/ODT take no line search).
    pub search: String,
    /// `‖∇E‖₂` over the free variables, at the start of the iteration (positions and weights).
    pub grad_norm: f64,
    /// Largest vertex move of the iteration, in mean edge lengths.
    pub max_move: f64,
    pub min_angle_deg: f64,
    pub max_angle_deg: f64,
    pub inverted: usize,
    pub hidden: usize,
    pub vertices: usize,
    /// Seconds since the method started.
    pub wall_s: f64,
}

/// Smallest and largest interior angle in degrees, and the number of clockwise or flat
/// triangles.
pub fn angles(mesh: &LabeledMesh) -> (f64, f64, usize) {
    use rayon::prelude::*;
    // In parallel: min, max and a count do not depend on the order of combination, so the
    // result is the same on any number of threads.
    let one = |tri: &[crate::mesh::VertexId; 3]| -> (f64, f64, usize) {
        let p = tri.map(|v| mesh.point(v));
        if orient2d(p[0], p[1], p[2]) != Ordering::Greater {
            return (180.0, 0.0, 1);
        }
        let (mut lo, mut hi) = (180.0f64, 0.0f64);
        for k in 0..3 {
            let (a, b, c) = (p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
            let (u, v) = ([b[0] - a[0], b[1] - a[1]], [c[0] - a[0], c[1] - a[1]]);
            let ang = (u[0] * v[1] - u[1] * v[0]).atan2(u[0] * v[0] + u[1] * v[1]).to_degrees();
            lo = lo.min(ang);
            hi = hi.max(ang);
        }
        (lo, hi, 0)
    };
    mesh.topology
        .triangles()
        .par_iter()
        .with_min_len(4096)
        .map(one)
        .reduce(|| (180.0, 0.0, 0), |x, y| (x.0.min(y.0), x.1.max(y.1), x.2 + y.2))
}

pub const CSV_HEADER: &str = "stage,iter,energy,trial,after,flips,collapses,removals,insertions,step_x,step_w,search,grad_norm,max_move,min_angle_deg,max_angle_deg,inverted,hidden,vertices,wall_s";

pub fn to_csv(rows: &[IterRow]) -> String {
    let mut s = String::from(CSV_HEADER);
    s.push('\n');
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{:e},{:e},{:e},{},{},{},{},{:e},{:e},{},{:e},{:e},{},{},{},{},{},{}",
            r.stage,
            r.iter,
            r.energy,
            r.trial,
            r.after,
            r.flips,
            r.collapses,
            r.removals,
            r.insertions,
            r.step_x,
            r.step_w,
            r.search,
            r.grad_norm,
            r.max_move,
            r.min_angle_deg,
            r.max_angle_deg,
            r.inverted,
            r.hidden,
            r.vertices,
            r.wall_s
        );
    }
    s
}

/// Equality of everything but the wall time: the same run on another machine or thread count
/// is the same result.
impl PartialEq for IterRow {
    fn eq(&self, o: &Self) -> bool {
        let mut a = self.clone();
        a.wall_s = o.wall_s;
        let key = |r: &IterRow| serde_json::to_string(r).unwrap_or_default();
        key(&a) == key(o)
    }
}
