//! Sweeps of one vertex: over a grid, along a segment, and along an approach sequence toward a
//! target (geometric steps, so limits and blow-up rates can be read off).
//!
//! Grid and line coordinates are computed as `a + i (b - a) / (n - 1)`, never by accumulating a
//! step (the reference program's loops accumulated, so its "0" came out as 7.5e-16, [SPEC §9](crate::docs::spec)).
//! Parallel sweeps collect in grid order, so the output does not depend on the thread count.
//!
//! ```
//! use hotmesh::energy::{EnergySpec, Star};
//! use hotmesh::landscape::{sweep_grid, GridSpec, SweepOptions};
//! use hotmesh::testmeshes::{fig51, FIG51_FREE};
//! // Figure 5.1's free vertex over a grid covering its kernel, 5 points across.
//! let grid = GridSpec::over_kernel(&fig51(), FIG51_FREE, 5)?;
//! let sweep = sweep_grid::<hotmesh::energy::Bounded<f64>>(&fig51(), FIG51_FREE, &grid, &[EnergySpec::formula(Star::Star1)], &SweepOptions::default())?;
//! assert_eq!(sweep.values[0].len(), grid.nx * grid.ny);
//! # Ok::<(), hotmesh::landscape::LandscapeError>(())
//! ```

use super::{moved_energies_weighted, Connectivity, LandscapeError, Provenance};
use crate::energy::{EnergyError, EnergySpec, Vouching};
use crate::mesh::{LabeledMesh, TriangleId, VertexId};
use crate::scalar::Scalar;
use std::sync::Arc;
use crate::progress::Progress;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// How a sweep runs.
#[derive(Clone, Debug)]
pub struct SweepOptions {
    /// The connectivity each moved position is evaluated with (the mesh's own, or re-triangulated).
    pub connectivity: Connectivity,
    /// Whether the points are evaluated in parallel (the same values either way).
    pub parallel: bool,
    /// Told one step per evaluated point (silent by default).
    pub progress: Progress,
    /// Recorded in the provenance.
    pub input: String,
    /// Evaluate only the points marked `true` (the others are left undefined): a precision
    /// ladder re-evaluates only what the rung below could not vouch for.
    pub only: Option<Arc<Vec<bool>>>,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions { connectivity: Connectivity::Keep, parallel: true, progress: Progress::silent(), input: "mesh".into(), only: None }
    }
}

/// `n` points from `a` to `b` inclusive, each computed directly from its index.
pub fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    match n {
        0 => vec![],
        1 => vec![a],
        // `b − a` overflows only for a span beyond f64's range; there the affine combination
        // (not exact, but finite) takes over, so no grid coordinate is NaN.
        _ if !(b - a).is_finite() => (0..n).map(|i| {
            let t = (i as f64) / ((n - 1) as f64);
            if i == n - 1 { b } else { a * (1.0 - t) + b * t }
        }).collect(),
        _ => (0..n).map(|i| if i == n - 1 { b } else { a + (b - a) * (i as f64) / ((n - 1) as f64) }).collect(),
    }
}

/// A rectangular grid of positions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GridSpec {
    /// The x range `[lo, hi]`.
    pub x: [f64; 2],
    /// The y range `[lo, hi]`.
    pub y: [f64; 2],
    /// Points along x.
    pub nx: usize,
    /// Points along y.
    pub ny: usize,
}

impl GridSpec {
    /// `nx` columns over `x`, and as many rows over `y` as keep the cells about square (at
    /// least 9).
    pub fn with_square_cells(x: [f64; 2], y: [f64; 2], nx: usize) -> Self {
        let ny = (((y[1] - y[0]) / (x[1] - x[0])) * (nx as f64)).round().max(9.0) as usize;
        GridSpec { x, y, nx, ny }
    }

    /// `n × n` points over the bounding box of `v`'s kernel: every position where `v` keeps its
    /// star's triangles counter-clockwise lies inside (the default grid of `hotmesh sweep`).
    pub fn over_kernel(mesh: &LabeledMesh, v: VertexId, n: usize) -> Result<Self, LandscapeError> {
        let (_, k) = super::kernel_report(mesh, v)?;
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for p in k {
            (x0, x1, y0, y1) = (x0.min(p[0]), x1.max(p[0]), y0.min(p[1]), y1.max(p[1]));
        }
        Ok(GridSpec { x: [x0, x1], y: [y0, y1], nx: n, ny: n })
    }
}

/// Energies over a grid. `values[s][j * nx + i]` is spec `s` at `(xs[i], ys[j])`, `bounds` the
/// same for the bounds on their errors (see [`Evaluations`]).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct GridSweep {
    /// What produced the sweep.
    pub provenance: Provenance,
    /// The grid.
    pub grid: GridSpec,
    /// The x of each column.
    pub xs: Vec<f64>,
    /// The y of each row.
    pub ys: Vec<f64>,
    /// `values[s][j * nx + i]`, spec `s` at `(xs[i], ys[j])`.
    pub values: Vec<Vec<Option<f64>>>,
    /// The bounds on their errors, in the same layout.
    #[serde(default)]
    pub bounds: Vec<Vec<Option<f64>>>,
}

impl GridSweep {
    /// Spec `spec`'s value at `(xs[i], ys[j])`.
    pub fn value(&self, spec: usize, i: usize, j: usize) -> Option<f64> {
        self.values[spec][j * self.grid.nx + i]
    }
}

/// Each spec's value at each point, rounded to f64 (`values[s][i]`), and a rigorous bound on its
/// distance from the exact energy at that point (`bounds[s][i]`). Both are `None` where the
/// energy is undefined, exactly: a triangle of zero area (decided by exact predicates, or by the
/// exact type itself), or no triangulation of the moved points. A value `None` with bound
/// `Some(∞)` is one the number type could not compute (a zero area that is rounding's, not
/// exact): a higher precision can.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Evaluations {
    /// `values[s][i]`.
    pub values: Vec<Vec<Option<f64>>>,
    /// `bounds[s][i]`.
    pub bounds: Vec<Vec<Option<f64>>>,
}

impl Evaluations {
    /// The first `(spec, point)` whose value is not vouched for at relative accuracy `target`:
    /// a bound above `target · |value|`, or a value that could not be computed.
    pub fn first_unvouched(values: &[Vec<Option<f64>>], bounds: &[Vec<Option<f64>>], target: f64) -> Option<(usize, usize)> {
        bounds.iter().zip(values).enumerate().find_map(|(s, (bs, vs))| {
            bs.iter().zip(vs).position(|(b, v)| !is_vouched(*v, *b, target)).map(|i| (s, i))
        })
    }
    /// The points where some spec is not vouched for at `target`.
    pub fn unvouched_points(values: &[Vec<Option<f64>>], bounds: &[Vec<Option<f64>>], target: f64) -> Vec<bool> {
        let n = values.first().map_or(0, Vec::len);
        (0..n).map(|i| bounds.iter().zip(values).any(|(bs, vs)| !is_vouched(vs[i], bs[i], target))).collect()
    }
    /// Replaces the points `mask` marks with `other`'s (a re-evaluation at a higher precision).
    pub fn take_from(values: &mut [Vec<Option<f64>>], bounds: &mut [Vec<Option<f64>>], other_values: &[Vec<Option<f64>>], other_bounds: &[Vec<Option<f64>>], mask: &[bool]) {
        for s in 0..values.len() {
            for (i, &m) in mask.iter().enumerate() {
                if m {
                    values[s][i] = other_values[s][i];
                    bounds[s][i] = other_bounds[s][i];
                }
            }
        }
    }
}

/// Whether one evaluation is vouched for: undefined (both `None`), or a finite value whose
/// finite bound is within `target` of it, relative (a bound of 0 vouches for any value, 0
/// included; `target = ∞` asks only for finiteness, which is what an exact evaluation needs:
/// its value is beyond f64's range otherwise).
pub fn is_vouched(value: Option<f64>, bound: Option<f64>, target: f64) -> bool {
    match (value, bound) {
        (None, None) => true,
        (Some(v), Some(b)) => v.is_finite() && b.is_finite() && (b == 0.0 || target == f64::INFINITY || b <= target * v.abs()),
        _ => false,
    }
}

/// Whether the zero area that `triangle` had with `v` at `p` is exact: always in an exact type;
/// otherwise only where the connectivity is the mesh's own and `p` is exactly an f64 point, which
/// exact predicates then test.
fn zero_area_is_exact<S: Vouching>(mesh: &LabeledMesh, v: VertexId, p: &[S; 2], triangle: usize, connectivity: Connectivity) -> bool {
    if S::EXACT {
        return true;
    }
    let (Some(x), Some(y), Connectivity::Keep) = (p[0].as_exact_f64(), p[1].as_exact_f64(), connectivity) else { return false };
    if triangle >= mesh.n_triangles() {
        return false;
    }
    let [a, b, c] = mesh.topology.triangle(TriangleId::new(triangle)).map(|u| if u == v { [x, y] } else { mesh.point(u) });
    crate::predicates::orient2d(a, b, c) == std::cmp::Ordering::Equal
}

/// Evaluates at many points (with `v`'s weight replaced when `weight` is given), in order,
/// possibly in parallel, with the bound of every value.
fn eval_many<S: Vouching>(
    mesh: &LabeledMesh,
    v: VertexId,
    points: &[[S; 2]],
    weight: Option<&S>,
    specs: &[EnergySpec],
    opts: &SweepOptions,
    msg: &str,
) -> Evaluations {
    let pb = &opts.progress;
    let n = specs.len();
    let wanted = |i: usize| opts.only.as_ref().is_none_or(|m| m.get(i).copied().unwrap_or(false));
    pb.begin((0..points.len()).filter(|&i| wanted(i)).count() as u64, msg);
    let one = |(i, p): (usize, &[S; 2])| -> Vec<(Option<f64>, Option<f64>)> {
        if !wanted(i) {
            return vec![(None, None); n];
        }
        let unknown = (None, Some(f64::INFINITY));
        let r = match moved_energies_weighted(mesh, v, p, weight, specs, opts.connectivity) {
            Ok(vals) => vals
                .iter()
                .map(|x| {
                    let (f, b) = x.vouched_f64();
                    if f.is_nan() { unknown } else { (Some(f), Some(b)) }
                })
                .collect(),
            Err(LandscapeError::Energy(EnergyError::ZeroArea { triangle })) if !zero_area_is_exact(mesh, v, p, triangle, opts.connectivity) => {
                vec![unknown; n]
            }
            Err(_) => vec![(None, None); n],
        };
        pb.advance(1);
        r
    };
    let rows: Vec<Vec<(Option<f64>, Option<f64>)>> =
        if opts.parallel { points.par_iter().enumerate().map(one).collect() } else { points.iter().enumerate().map(one).collect() };
    pb.end();
    // Transpose to [spec][point].
    Evaluations {
        values: (0..n).map(|s| rows.iter().map(|r| r[s].0).collect()).collect(),
        bounds: (0..n).map(|s| rows.iter().map(|r| r[s].1).collect()).collect(),
    }
}

fn provenance<S: Scalar>(mesh: &LabeledMesh, v: VertexId, specs: &[EnergySpec], opts: &SweepOptions) -> Provenance {
    let mut p = Provenance::new::<S>(&opts.input, v, specs, opts.connectivity);
    if opts.connectivity == Connectivity::Delaunay {
        let w0 = mesh.labels.weights.first().copied().unwrap_or(0.0);
        if mesh.labels.weights.iter().any(|&w| w != w0) {
            p.notes.push("weights are unequal: M_D is the regular (weighted) triangulation, not the Delaunay one".into());
        }
    }
    p
}

/// Moves `v` over `grid` (row by row, `y` outer) and evaluates `specs` in `S`.
pub fn sweep_grid<S: Vouching>(
    mesh: &LabeledMesh,
    v: VertexId,
    grid: &GridSpec,
    specs: &[EnergySpec],
    opts: &SweepOptions,
) -> Result<GridSweep, LandscapeError> {
    if v.index() >= mesh.n_vertices() {
        return Err(LandscapeError::NoSuchVertex(v.index()));
    }
    let xs = linspace(grid.x[0], grid.x[1], grid.nx);
    let ys = linspace(grid.y[0], grid.y[1], grid.ny);
    let points: Vec<[S; 2]> =
        ys.iter().flat_map(|&y| xs.iter().map(move |&x| [S::from_f64(x), S::from_f64(y)])).collect();
    let Evaluations { values, bounds } = eval_many(mesh, v, &points, None, specs, opts, "grid sweep");
    Ok(GridSweep { provenance: provenance::<S>(mesh, v, specs, opts), grid: grid.clone(), xs, ys, values, bounds })
}

/// Energies along a segment.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct LineSweep {
    /// What produced the sweep.
    pub provenance: Provenance,
    /// The segment's start.
    pub from: [f64; 2],
    /// Its end.
    pub to: [f64; 2],
    /// The parameter in `[0, 1]`.
    pub t: Vec<f64>,
    /// The position at each `t`.
    pub points: Vec<[f64; 2]>,
    /// `values[s][i]`, and the bounds on their errors (see [`Evaluations`]).
    pub values: Vec<Vec<Option<f64>>>,
    /// The bounds on their errors.
    #[serde(default)]
    pub bounds: Vec<Vec<Option<f64>>>,
}

/// Moves `v` along the segment `from → to` in `n` points.
pub fn line_sweep<S: Vouching>(
    mesh: &LabeledMesh,
    v: VertexId,
    from: [f64; 2],
    to: [f64; 2],
    n: usize,
    specs: &[EnergySpec],
    opts: &SweepOptions,
) -> Result<LineSweep, LandscapeError> {
    if v.index() >= mesh.n_vertices() {
        return Err(LandscapeError::NoSuchVertex(v.index()));
    }
    let t = linspace(0.0, 1.0, n);
    let points: Vec<[f64; 2]> = t
        .iter()
        .enumerate()
        .map(|(i, &t)| {
            if i + 1 == n {
                to
            } else {
                [from[0] + t * (to[0] - from[0]), from[1] + t * (to[1] - from[1])]
            }
        })
        .collect();
    let sp: Vec<[S; 2]> = points.iter().map(|p| p.map(S::from_f64)).collect();
    let Evaluations { values, bounds } = eval_many(mesh, v, &sp, None, specs, opts, "line sweep");
    Ok(LineSweep { provenance: provenance::<S>(mesh, v, specs, opts), from, to, t, points, values, bounds })
}

/// An approach sequence `target + δ_n · direction`, `δ_n = start · ratio^n`, `n = 0..steps`.
/// Target and direction are in `S`, so a target such as `16/3` need not be rounded to f64.
#[derive(Clone, Debug)]
pub struct ApproachSpec<S> {
    /// The point approached.
    pub target: [S; 2],
    /// Need not be a unit vector; `δ` is measured in units of its length.
    pub direction: [S; 2],
    /// `δ_0`.
    pub start: f64,
    /// `δ_{n+1} / δ_n`.
    pub ratio: f64,
    /// The number of points.
    pub steps: usize,
    /// The moving vertex's weight all along (`None`: the mesh's own).
    pub weight: Option<S>,
}

/// Energies along an approach sequence, with the verdict per spec.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ApproachSweep {
    /// What produced the sweep.
    pub provenance: Provenance,
    /// The point approached.
    pub target: [f64; 2],
    /// The direction of approach.
    pub direction: [f64; 2],
    /// `δ_n` at each point.
    pub deltas: Vec<f64>,
    /// `values[s][n]`, the energies at `δ_n`, rounded to f64 after an evaluation in `S`, and
    /// the bounds on their errors (see [`Evaluations`]).
    pub values: Vec<Vec<Option<f64>>>,
    /// The bounds on their errors.
    #[serde(default)]
    pub bounds: Vec<Vec<Option<f64>>>,
    /// The limit verdict of each spec.
    pub verdicts: Vec<super::ApproachVerdict>,
}

/// Moves `v` along the approach sequence (sequentially: each point is cheap; the caller may run
/// several approaches in parallel) and classifies the limit of every spec.
pub fn approach_sweep<S: Vouching>(
    mesh: &LabeledMesh,
    v: VertexId,
    approach: &ApproachSpec<S>,
    specs: &[EnergySpec],
    opts: &SweepOptions,
) -> Result<ApproachSweep, LandscapeError> {
    if v.index() >= mesh.n_vertices() {
        return Err(LandscapeError::NoSuchVertex(v.index()));
    }
    let ratio = S::from_f64(approach.ratio);
    let mut delta = S::from_f64(approach.start);
    let mut deltas = Vec::with_capacity(approach.steps);
    let mut points = Vec::with_capacity(approach.steps);
    for _ in 0..approach.steps {
        // δ_n = start · ratio^n: multiplying by an exact ratio (0.5) is exact in every backend.
        points.push([
            approach.target[0].clone() + delta.clone() * approach.direction[0].clone(),
            approach.target[1].clone() + delta.clone() * approach.direction[1].clone(),
        ]);
        deltas.push(delta.to_f64());
        delta = delta * ratio.clone();
    }
    let seq = SweepOptions { parallel: false, ..opts.clone() };
    let Evaluations { values, bounds } = eval_many(mesh, v, &points, approach.weight.as_ref(), specs, &seq, "approach");
    let verdicts = values.iter().zip(&bounds).map(|(vals, bs)| super::classify_approach(&deltas, vals, Some(bs))).collect();
    Ok(ApproachSweep {
        provenance: provenance::<S>(mesh, v, specs, opts),
        target: approach.target.clone().map(|x| x.to_f64()),
        direction: approach.direction.clone().map(|x| x.to_f64()),
        deltas,
        values,
        bounds,
        verdicts,
    })
}
