//! The per-iteration log every method writes: one [`IterRow`] per iteration, as CSV and JSON,
//! mesh-quality columns, and the energy-against-iteration picture.
//!
//! ```
//! use hotmesh::optimize::log::{angles, to_csv, CSV_HEADER};
//! let mesh = hotmesh::dec::unit_square_mesh(4, 0.0, 1);
//! let (min_deg, max_deg, inverted) = angles(&mesh);
//! assert_eq!(inverted, 0);
//! assert!((min_deg - 45.0).abs() < 1e-9 && (max_deg - 90.0).abs() < 1e-9); // right isosceles triangles
//! assert!(to_csv(&[]).starts_with(CSV_HEADER));
//! ```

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
    /// The iteration within its stage, from 0.
    pub iter: usize,
    /// `E(M)`: the objective at the start of the iteration.
    pub energy: f64,
    /// `f(M')` of the last step of the iteration.
    pub trial: f64,
    /// `E(M'')`: the objective at the end of the iteration.
    pub after: f64,
    /// Edge flips of the re-triangulation.
    pub flips: usize,
    /// nsh's collapse moves accepted (a vertex removed and re-inserted elsewhere).
    pub collapses: usize,
    /// Vertices removed (only when the count may change).
    pub removals: usize,
    /// Vertices inserted.
    pub insertions: usize,
    /// Accepted step lengths of the position and weight line searches (0: no step).
    pub step_x: f64,
    /// See `step_x`.
    pub step_w: f64,
    /// Which line-search rule accepted the position step: "strong-wolfe", "armijo", "none",
    /// or "smoother" (Lloyd/ODT take no line search).
    pub search: String,
    /// `‖∇E‖₂` over the free variables, at the start of the iteration (positions and weights).
    pub grad_norm: f64,
    /// Largest vertex move of the iteration, in mean edge lengths.
    pub max_move: f64,
    /// The smallest angle of the mesh after the iteration, in degrees.
    pub min_angle_deg: f64,
    /// The largest.
    pub max_angle_deg: f64,
    /// Clockwise or flat triangles after it.
    pub inverted: usize,
    /// Hidden (unreferenced) vertices after it.
    pub hidden: usize,
    /// The vertex count after it.
    pub vertices: usize,
    /// Seconds since the method started.
    pub wall_s: f64,
    /// A rigorous bound on `|after − E*(M'')|`, `E*` the exact energy of the iteration's mesh
    /// ([`energy_bound`]); `None` where the objective has no bounded evaluation (a sizing-weighted
    /// energy, the DEC error). `energy` is the previous row's `after`, so it has that row's bound.
    pub after_bound: Option<f64>,
}

/// A rigorous bound on `|value − E*(mesh)|`: `value` is what the optimizer computed (its
/// gradient pass's sum), `E*` the exact objective: the energy `spec`, or with `density` the
/// sizing-weighted `Σ_Δ ρ(c_Δ) E_Δ`, `ρ` taken as the f64 data it is at the f64 centroid
/// `c_Δ`. The objective is summed again in [`Bounded`](crate::energy::Bounded) arithmetic from
/// the f64 bounded evaluation's per-triangle values and bounds; the bound is that sum's bound
/// plus the distance between the two f64 values. `None` when the evaluation fails or bounds
/// nothing.
pub fn energy_bound(mesh: &LabeledMesh, spec: &crate::energy::EnergySpec, density: Option<&dyn Fn([f64; 2]) -> f64>, value: f64) -> Option<f64> {
    use crate::energy::Bounded;
    use crate::scalar::Scalar;
    let evaluated = crate::energy::evaluate(mesh, spec, crate::energy::Precision::F64).ok()?;
    let (computed, bound) = match density {
        None => (evaluated.value, evaluated.error_bound),
        Some(rho) => {
            if evaluated.per_triangle.len() != mesh.topology.n_triangles() {
                return None;
            }
            let sum = mesh.topology.triangle_ids().zip(evaluated.per_triangle.iter().zip(&evaluated.per_triangle_bound)).fold(
                Bounded::<f64>::zero(),
                |sum, (t, (&value, &bound))| {
                    let p = mesh.topology.triangle(t).map(|v| mesh.point(v));
                    let centroid = [0, 1].map(|c| (p[0][c] + p[1][c] + p[2][c]) / 3.0);
                    sum + Bounded::from_f64(rho(centroid)) * Bounded { value, bound }
                },
            );
            (sum.value, sum.f64_error_bound())
        }
    };
    let bound = (bound + (value - computed).abs()).next_up();
    bound.is_finite().then_some(bound)
}

/// Smallest and largest interior angle in degrees, and the number of clockwise or flat
/// triangles.
pub fn angles(mesh: &LabeledMesh) -> (f64, f64, usize) {
    use rayon::prelude::*;
    // A corner `(cross, dot)` of a counter-clockwise triangle has the angle
    // `atan2(cross, dot)`, decreasing in `cot = dot / cross`: the extremes are found by
    // comparing cotangents (a division, not an atan2, per corner) and only the two winners go
    // through atan2. Ties are broken by the corner's own numbers, so the winner, like the
    // count, is the same on any number of threads.
    #[derive(Clone, Copy)]
    struct Corner {
        cot: f64,
        cross: f64,
        dot: f64,
    }
    let order = |x: &Corner, y: &Corner| x.cot.total_cmp(&y.cot).then(x.cross.total_cmp(&y.cross)).then(x.dot.total_cmp(&y.dot));
    let sharper = |x: Corner, y: Corner| if order(&x, &y).is_ge() { x } else { y };
    let blunter = |x: Corner, y: Corner| if order(&x, &y).is_le() { x } else { y };
    let none = (None::<Corner>, None::<Corner>, 0usize);
    let one = |tri: &[crate::mesh::VertexId; 3]| {
        let p = tri.map(|v| mesh.point(v));
        if orient2d(p[0], p[1], p[2]) != Ordering::Greater {
            return (None, None, 1);
        }
        let corner = |k: usize| {
            let (a, b, c) = (p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
            let (u, v) = ([b[0] - a[0], b[1] - a[1]], [c[0] - a[0], c[1] - a[1]]);
            let (cross, dot) = (u[0] * v[1] - u[1] * v[0], u[0] * v[0] + u[1] * v[1]);
            Corner { cot: dot / cross, cross, dot }
        };
        let c = [corner(0), corner(1), corner(2)];
        (Some(sharper(sharper(c[0], c[1]), c[2])), Some(blunter(blunter(c[0], c[1]), c[2])), 0)
    };
    let pick = |f: &dyn Fn(Corner, Corner) -> Corner, x: Option<Corner>, y: Option<Corner>| match (x, y) {
        (Some(x), Some(y)) => Some(f(x, y)),
        (x, None) => x,
        (None, y) => y,
    };
    let (lo, hi, inverted) = mesh
        .topology
        .triangles()
        .par_iter()
        .with_min_len(4096)
        .map(one)
        .reduce(|| none, |x, y| (pick(&sharper, x.0, y.0), pick(&blunter, x.1, y.1), x.2 + y.2));
    let degrees = |c: Option<Corner>, empty: f64| c.map_or(empty, |c| c.cross.atan2(c.dot).to_degrees());
    (degrees(lo, 180.0), degrees(hi, 0.0), inverted)
}

/// The columns of [`to_csv`].
pub const CSV_HEADER: &str = "stage,iter,energy,trial,after,flips,collapses,removals,insertions,step_x,step_w,search,grad_norm,max_move,min_angle_deg,max_angle_deg,inverted,hidden,vertices,wall_s,after_bound";

/// The rows as CSV with [`CSV_HEADER`], numbers in full precision.
pub fn to_csv(rows: &[IterRow]) -> String {
    let mut s = String::from(CSV_HEADER);
    s.push('\n');
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{:e},{:e},{:e},{},{},{},{},{:e},{:e},{},{:e},{:e},{},{},{},{},{},{},{}",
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
            r.wall_s,
            r.after_bound.map_or(String::new(), |b| format!("{b:e}"))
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
