//! Barrier analysis of an interior vertex (\[M\] §6, Thm 6.2).
//!
//! Thm 6.2: approaching a point `c` of the line of a link edge `e_ij` (non-tangentially),
//! `t → ∞` iff `p(c) ≠ 0` for some link edge on that line; [`super::polynomial`] holds `p_ij`
//! and its roots, [`super::limits`] the classification of an approach sequence.
//!
//! The analysis probes every kernel vertex, every kernel-edge midpoint and every root of a `q`
//! that lies on the kernel boundary, approaching each along a geometric sequence in MPFR-256
//! (f64 would cancel: the circumcenter of a collapsing triangle is a difference of O(1)
//! quantities divided by the vanishing height). The measured verdict (finite limit, ±∞ with the
//! log-log rate) is reported for every requested energy, next to what Thm 6.2 predicts.
//!
//! ```
//! use hotmesh::energy::{EnergySpec, Star};
//! use hotmesh::landscape::{barrier_analysis, BarrierOptions};
//! use hotmesh::testmeshes::{fig51, FIG51_FREE};
//! // [M] Thm 6.1: f_{1,2} has no barrier on Figure 5.1's kernel; the probes measure the limits.
//! let opts = BarrierOptions { steps: 12, ..BarrierOptions::default() };
//! let report = barrier_analysis(&fig51(), FIG51_FREE, &[EnergySpec::formula(Star::Star1)], &opts)?;
//! assert_eq!(report.kernel_exact.len(), 4); // the kernel is a quadrilateral
//! assert!(!report.probes.is_empty());
//! # Ok::<(), hotmesh::landscape::LandscapeError>(())
//! ```

use super::sweep::{approach_sweep, ApproachSpec, ApproachSweep, SweepOptions};
use super::limits::{classify_approach, Limit};
use super::polynomial::{barrier_polynomial, q_roots, to_mpfr, BarrierPolynomial, EdgeQuadratic};
use super::{kernel, Connectivity, LandscapeError, Provenance};
use crate::energy::{totals_with, Bounded, EnergySpec, HeightCache, VertexLabels};
use crate::mesh::{LabeledMesh, Topology, VertexId};
use crate::scalar::{Exact, Mpfr256, Real, Scalar};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;

/// Options of [`barrier_analysis`].
#[derive(Clone, Debug)]
pub struct BarrierOptions {
    /// Steps of each approach sequence (`δ_n = δ_0 2^-n`).
    pub steps: usize,
    /// `δ_0` as a fraction of the distance from the target to the kernel's centroid.
    pub start_fraction: f64,
    /// Whether the approach sequences run in parallel (the same values either way).
    pub parallel: bool,
    /// The input's name, for the provenance.
    pub input: String,
}

impl Default for BarrierOptions {
    fn default() -> Self {
        BarrierOptions { steps: 36, start_fraction: 0.25, parallel: true, input: "mesh".into() }
    }
}

/// One probed point of the kernel boundary.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BarrierProbe {
    /// `kernel vertex`, `kernel edge midpoint`, `root of p_ij`.
    pub kind: String,
    /// The probed point.
    pub target: [f64; 2],
    /// Exact coordinates where the target is rational.
    pub target_exact: Option<[String; 2]>,
    /// Indices into [`BarrierReport::polynomials`] of the link edges whose line holds the target.
    pub lines: Vec<usize>,
    /// `q(τ)` of each of those edges at the target (`p_ij = L q`).
    pub q_values: Vec<f64>,
    /// Thm 6.2's prediction for `t`: finite iff every `q` above vanishes.
    pub theorem_finite: bool,
    /// The measured approach to the target.
    pub approach: ApproachSweep,
}

/// Everything [`barrier_analysis`] found.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BarrierReport {
    /// What produced it.
    pub provenance: Provenance,
    /// The kernel's corners, exactly (fractions).
    pub kernel_exact: Vec<[String; 2]>,
    /// The same corners in f64.
    pub kernel: Vec<[f64; 2]>,
    /// `p_ij` of each link edge.
    pub polynomials: Vec<BarrierPolynomial>,
    /// Every probed point and its approach.
    pub probes: Vec<BarrierProbe>,
}

impl BarrierReport {
    /// A Markdown summary: the polynomials, then one row per probe with each energy's verdict.
    pub fn to_markdown(&self) -> String {
        let mut s = String::new();
        s += &format!("Kernel of vertex {} (exact): ", self.provenance.vertex);
        s += &self.kernel_exact.iter().map(|p| format!("({}, {})", p[0], p[1])).collect::<Vec<_>>().join(", ");
        s += "\n\n| link edge | q(τ) = c2 τ² + c1 τ + c0 | roots τ | root points |\n|---|---|---|---|\n";
        for p in &self.polynomials {
            let roots = match &p.roots_tau_exact {
                Some(e) => e.join(", "),
                None => p.roots_tau.iter().map(|r| format!("{r:.12}")).collect::<Vec<_>>().join(", "),
            };
            let pts = p.root_points.iter().map(|q| format!("({:.6}, {:.6})", q[0], q[1])).collect::<Vec<_>>().join(", ");
            s += &format!(
                "| {}–{} | c2={}, c1={}, c0={} | {} | {} |\n",
                p.link_edge.0, p.link_edge.1, p.q_coefficients[2], p.q_coefficients[1], p.q_coefficients[0], roots, pts
            );
        }
        s += "\n| probe | target | Thm 6.2 (t) |";
        for sp in &self.provenance.specs {
            s += &format!(" {sp} |");
        }
        s += "\n|---|---|---|";
        for _ in &self.provenance.specs {
            s += "---|";
        }
        s += "\n";
        for p in &self.probes {
            let tgt = match &p.target_exact {
                Some(e) => format!("({}, {})", e[0], e[1]),
                None => format!("({:.9}, {:.9})", p.target[0], p.target[1]),
            };
            s += &format!("| {} | {} | {} |", p.kind, tgt, if p.theorem_finite { "finite" } else { "∞" });
            for v in &p.approach.verdicts {
                s += &format!(" {} |", v.short());
            }
            s += "\n";
        }
        s
    }
}

enum Target {
    Exact([Exact; 2]),
    Mpfr([Mpfr256; 2]),
}

impl Target {
    fn mpfr(&self) -> [Mpfr256; 2] {
        match self {
            Target::Exact(p) => [to_mpfr(&p[0]), to_mpfr(&p[1])],
            Target::Mpfr(p) => p.clone(),
        }
    }
}

/// A point of the kernel boundary to approach, before the approach is run.
struct PlannedProbe {
    kind: String,
    target: Target,
    /// The link lines through the target.
    lines: Vec<usize>,
    /// `q` of each of those lines at the target.
    q_values: Vec<f64>,
    /// Whether Thm 6.2 predicts a finite limit (every `q` on the lines vanishes).
    theorem_finite: bool,
    /// The unit direction the approach comes from.
    direction: [Mpfr256; 2],
}

impl PlannedProbe {
    fn new(kind: &str, target: Target, lines: &[usize], q_values: &[f64], theorem_finite: bool, direction: [Mpfr256; 2]) -> Self {
        PlannedProbe { kind: kind.into(), target, lines: lines.to_vec(), q_values: q_values.to_vec(), theorem_finite, direction }
    }
}

/// The patch of interior vertex `v` and its exact kernel polygon: what every barrier probe
/// starts from; an error when `v` is on the boundary or its kernel has no interior.
fn interior_patch_and_kernel(mesh: &LabeledMesh, v: VertexId) -> Result<(crate::mesh::Patch, Vec<[Exact; 2]>), LandscapeError> {
    let patch = mesh.patch(v);
    if patch.triangles.is_empty() {
        return Err(LandscapeError::Unreferenced(v.index()));
    }
    if !patch.interior {
        return Err(LandscapeError::NotInterior(v.index()));
    }
    let kern = kernel::<Exact>(mesh, v)?.vertices;
    if kern.len() < 3 {
        return Err(LandscapeError::EmptyKernel(v.index()));
    }
    Ok((patch, kern))
}

/// Probes the kernel boundary of interior vertex `v` for every energy in `specs`.
pub fn barrier_analysis(
    mesh: &LabeledMesh,
    v: VertexId,
    specs: &[EnergySpec],
    opts: &BarrierOptions,
) -> Result<BarrierReport, LandscapeError> {
    let (patch, kern) = interior_patch_and_kernel(mesh, v)?;
    let polys = barrier_polynomial(mesh, v);
    let ex = |u: VertexId| mesh.point(u).map(Exact::from_f64);
    let wk = Exact::from_f64(mesh.weight(v));
    // q of every link edge, exactly.
    let edges: Vec<EdgeQuadratic> = patch
        .link_edges
        .iter()
        .map(|&(i, j)| EdgeQuadratic::new(&ex(i), &ex(j), &Exact::from_f64(mesh.weight(i)), &Exact::from_f64(mesh.weight(j)), &wk))
        .collect();
    let n = kern.len();
    let centroid = {
        let sx = kern.iter().fold(Exact::zero(), |a, p| a + p[0].clone());
        let sy = kern.iter().fold(Exact::zero(), |a, p| a + p[1].clone());
        [sx / Exact::from_i64(n as i64), sy / Exact::from_i64(n as i64)]
    };
    let cm = [to_mpfr(&centroid[0]), to_mpfr(&centroid[1])];
    let mut probes: Vec<PlannedProbe> = Vec::new();
    let unit = |d: [Mpfr256; 2]| {
        let l = (d[0].square() + d[1].square()).sqrt_real();
        [d[0].clone() / l.clone(), d[1].clone() / l]
    };
    for i in 0..n {
        let (p, q) = (&kern[i], &kern[(i + 1) % n]);
        // The vertex.
        let lines: Vec<usize> = (0..edges.len()).filter(|&e| edges[e].on_line(p)).collect();
        let qv: Vec<Exact> = lines.iter().map(|&e| edges[e].at_point(p)).collect();
        let fin = qv.iter().all(Exact::is_zero);
        let pm = [to_mpfr(&p[0]), to_mpfr(&p[1])];
        let dir = unit([cm[0].clone() - pm[0].clone(), cm[1].clone() - pm[1].clone()]);
        let qf: Vec<f64> = qv.iter().map(Exact::to_f64).collect();
        probes.push(PlannedProbe::new("kernel vertex", Target::Exact(p.clone()), &lines, &qf, fin, dir));
        // Two skewed approaches to the corner, 1:3 and 3:1 between its two kernel edges: a limit
        // at a corner may depend on the direction.
        let prev = &kern[(i + n - 1) % n];
        let ua = unit([to_mpfr(&q[0]) - pm[0].clone(), to_mpfr(&q[1]) - pm[1].clone()]);
        let ub = unit([to_mpfr(&prev[0]) - pm[0].clone(), to_mpfr(&prev[1]) - pm[1].clone()]);
        let three = Mpfr256::from_f64(3.0);
        for (wa, wb) in [(three.clone(), Mpfr256::one()), (Mpfr256::one(), three.clone())] {
            let d = unit([
                wa.clone() * ua[0].clone() + wb.clone() * ub[0].clone(),
                wa.clone() * ua[1].clone() + wb.clone() * ub[1].clone(),
            ]);
            probes.push(PlannedProbe::new("kernel vertex (skewed)", Target::Exact(p.clone()), &lines, &qf, fin, d));
        }
        // The edge's lines and inward normal (the kernel is counter-clockwise: left is inside).
        let seg_lines: Vec<usize> = (0..edges.len()).filter(|&e| edges[e].on_line(p) && edges[e].on_line(q)).collect();
        let qm = [to_mpfr(&q[0]), to_mpfr(&q[1])];
        let normal = unit([pm[1].clone() - qm[1].clone(), qm[0].clone() - pm[0].clone()]);
        let mid = [
            (p[0].clone() + q[0].clone()) / Exact::from_i64(2),
            (p[1].clone() + q[1].clone()) / Exact::from_i64(2),
        ];
        let qv: Vec<Exact> = seg_lines.iter().map(|&e| edges[e].at_point(&mid)).collect();
        let fin = !qv.is_empty() && qv.iter().all(Exact::is_zero);
        let qf: Vec<f64> = qv.iter().map(Exact::to_f64).collect();
        probes.push(PlannedProbe::new("kernel edge midpoint", Target::Exact(mid), &seg_lines, &qf, fin, normal.clone()));
        // Roots of q strictly inside this kernel edge.
        for &e in &seg_lines {
            let (roots, exact) = q_roots(&edges[e].coeffs);
            let (ta, tb) = (edges[e].tau_of(p), edges[e].tau_of(q));
            let (lo, hi) = if ta < tb { (ta, tb) } else { (tb, ta) };
            for (r_i, r) in roots.iter().enumerate() {
                let (inside, target) = match &exact {
                    Some(ex_roots) => {
                        let t = &ex_roots[r_i];
                        (*t > lo && *t < hi, Target::Exact(edges[e].point_at(t)))
                    }
                    None => {
                        let a = [to_mpfr(&edges[e].a[0]), to_mpfr(&edges[e].a[1])];
                        let b = [to_mpfr(&edges[e].b[0]), to_mpfr(&edges[e].b[1])];
                        let pt = [
                            a[0].clone() + r.clone() * (b[0].clone() - a[0].clone()),
                            a[1].clone() + r.clone() * (b[1].clone() - a[1].clone()),
                        ];
                        (r.0 > *lo.as_rational() && r.0 < *hi.as_rational(), Target::Mpfr(pt))
                    }
                };
                if !inside {
                    continue;
                }
                // The other edges on this line must vanish too; evaluate in MPFR.
                let tm = target.mpfr();
                let qv: Vec<f64> = seg_lines
                    .iter()
                    .map(|&e2| edges[e2].at_mpfr_point(&tm).to_f64())
                    .collect();
                let fin = qv.iter().all(|x| x.abs() < 1e-60);
                probes.push(PlannedProbe::new("root of p_ij", target, &seg_lines, &qv, fin, normal.clone()));
            }
        }
    }
    let sweep_opts = SweepOptions { connectivity: Connectivity::Keep, parallel: false, input: opts.input.clone(), ..SweepOptions::default() };
    let run = |PlannedProbe { kind, target, lines, q_values, theorem_finite, direction: dir }: &PlannedProbe| {
        let tm = target.mpfr();
        let dist = ((cm[0].clone() - tm[0].clone()).square() + (cm[1].clone() - tm[1].clone()).square()).sqrt_real().to_f64();
        // A power of two, so δ_n = δ_0 2^-n is exact.
        let start = 2f64.powi((dist * opts.start_fraction).log2().floor() as i32);
        // In Bounded<MPFR-256>: the target is taken as exact, and every value carries its bound.
        let spec = ApproachSpec { target: tm.map(Bounded::exact), direction: dir.clone().map(Bounded::exact), start, ratio: 0.5, steps: opts.steps, weight: None };
        let approach = approach_sweep::<Bounded<Mpfr256>>(mesh, v, &spec, specs, &sweep_opts)?;
        Ok(BarrierProbe {
            kind: kind.clone(),
            target: approach.target,
            target_exact: match target {
                Target::Exact(p) => Some([p[0].to_fraction_string(), p[1].to_fraction_string()]),
                Target::Mpfr(_) => None,
            },
            lines: lines.clone(),
            q_values: q_values.clone(),
            theorem_finite: *theorem_finite,
            approach,
        })
    };
    let probes: Vec<Result<BarrierProbe, LandscapeError>> =
        if opts.parallel { probes.par_iter().map(run).collect() } else { probes.iter().map(run).collect() };
    let probes = probes.into_iter().collect::<Result<Vec<_>, _>>()?;
    Ok(BarrierReport {
        provenance: Provenance::new::<Mpfr256>(&opts.input, v, specs, Connectivity::Keep),
        kernel_exact: kern.iter().map(|p| [p[0].to_fraction_string(), p[1].to_fraction_string()]).collect(),
        kernel: kern.iter().map(|p| [p[0].to_f64(), p[1].to_f64()]).collect(),
        polynomials: polys,
        probes,
    })
}

// ---------------------------------------------------------------- C10 at kernel corners

/// Whether every interior edge is locally regular (`h_k + h_l ≥ 0`, exactly; [proofs/C5.md](crate::docs::proofs::c5)) for
/// any labels. With an embedded mesh whose boundary is its convex hull this makes it regular.
pub fn locally_regular_with<L: VertexLabels<Exact>>(topo: &Topology, labels: &L) -> bool {
    let Ok(h) = HeightCache::<Exact>::build(topo, labels, false) else { return false };
    topo.edge_ids().all(|e| match topo.edge_sides(e) {
        [Some(a), Some(b)] => {
            let s = h.get(a.triangle, a.opposite as usize).clone() + h.get(b.triangle, b.opposite as usize).clone();
            s.sign() != Ordering::Less
        }
        _ => true,
    })
}

/// Every point and weight of a mesh as an exact rational, so that solved weights (such as
/// `68/9`) and corner targets (such as `(16/3, -1/3)`) are carried without rounding.
#[derive(Clone, Debug)]
struct ExactLabels {
    points: Vec<[Exact; 2]>,
    weights: Vec<Exact>,
}

impl ExactLabels {
    fn of(mesh: &LabeledMesh) -> Self {
        ExactLabels {
            points: mesh.labels.points.iter().map(|p| p.map(Exact::from_f64)).collect(),
            weights: mesh.labels.weights.iter().map(|&w| Exact::from_f64(w)).collect(),
        }
    }
}

impl VertexLabels<Exact> for ExactLabels {
    fn point(&self, v: VertexId) -> [Exact; 2] {
        self.points[v.index()].clone()
    }
    fn weight(&self, v: VertexId) -> Exact {
        self.weights[v.index()].clone()
    }
}

/// One case of the corner search: a kernel corner `b` that is not a link vertex, one link line
/// through `b` taken as \[M\]'s axis, and a weighting.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CornerCase {
    /// The corner, exactly and as f64.
    pub corner: [String; 2],
    /// See `corner`.
    pub corner_f64: [f64; 2],
    /// The link edges `(i, j)` whose line holds the corner (at least two at a corner).
    pub lines: Vec<(usize, usize)>,
    /// The link edge taken as \[M\]'s axis; the vertex comes in along its inward normal.
    pub axis: (usize, usize),
    /// The approach direction `n` (the axis edge's inward normal, not normalized): the vertex is
    /// at `b + δ n`.
    pub normal: [String; 2],
    /// Which weights the search solved for, and the resulting weights (exact fractions).
    pub weighting: String,
    /// See `weighting`.
    pub weights: Vec<String>,
    /// Every interior edge locally regular at the vertex's own position (exactly).
    pub regular: bool,
    /// `q_e(τ_e(b))` of each line in `lines` (`p_e = L_e q_e`, same zeros), exact.
    pub q_values: Vec<String>,
    /// \[M\]'s statement: finite iff `p_axis(b) = 0`.
    pub stated_finite: bool,
    /// The corrected statement: finite iff `p_e(b) = 0` for every link edge whose line holds `b`.
    pub corrected_finite: bool,
    /// `(δ, E(b + δ n))`, each value computed in exact rationals (then rounded to f64).
    pub samples: Vec<(f64, f64)>,
    /// What the samples tend to (classified as [`classify_approach`] does).
    pub limit: Limit,
}

impl CornerCase {
    /// A counterexample to \[M\]'s statement: it predicts a finite limit, the energy blows up.
    pub fn refutes_statement(&self) -> bool {
        self.stated_finite && !self.limit.is_finite()
    }
    /// The corrected statement predicts the measured outcome.
    pub fn corrected_holds(&self) -> bool {
        self.corrected_finite == self.limit.is_finite()
    }
}

/// The depths of a corner approach, `δ = 10⁻³ … 10⁻⁷`, exact.
const CORNER_DEPTHS: [i32; 5] = [3, 4, 5, 6, 7];

/// \[M\] Thm 6.2 at the kernel corners of interior vertex `v`, in exact rationals.
///
/// \[M\]'s statement looks at one axis: approaching `c` on the line of a link edge, `t` stays
/// finite iff `p_ij(c) = 0` for the link edges *on that axis*. At a kernel corner `b` two link
/// lines meet, and both of their triangles flatten. For every corner that is not a link vertex
/// (the theorem's hypothesis) and every link line through it taken as the axis, the search
/// evaluates `spec` at `b + δ n` (`n` the axis edge's inward normal, when it points into the
/// kernel) under three weightings: the mesh's own; the free weight solved exactly so that
/// `p_axis(b) = 0` (the statement then predicts finite); and in addition one weight of each other
/// line solved so that its `p` vanishes too (both statements predict finite).
pub fn corner_search(mesh: &LabeledMesh, v: VertexId, spec: &EnergySpec) -> Result<Vec<CornerCase>, LandscapeError> {
    let (patch, kern) = interior_patch_and_kernel(mesh, v)?;
    let base = ExactLabels::of(mesh);
    let links: Vec<(VertexId, VertexId)> = patch.link_edges.clone();
    let sub = |a: &[Exact; 2], b: &[Exact; 2]| [a[0].clone() - b[0].clone(), a[1].clone() - b[1].clone()];
    // q_e under the weights `w` (p_e = L_e q_e).
    let q_of = |e: (VertexId, VertexId), w: &[Exact]| {
        EdgeQuadratic::new(&base.points[e.0.index()], &base.points[e.1.index()], &w[e.0.index()], &w[e.1.index()], &w[v.index()])
    };
    let on_line = |e: (VertexId, VertexId), p: &[Exact; 2]| q_of(e, &base.weights).on_line(p);
    let q_at = |e: (VertexId, VertexId), p: &[Exact; 2], w: &[Exact]| q_of(e, w).at_point(p);
    // q is affine in each weight: the weight `u` that makes q_e(p) vanish, if q depends on it.
    let solve = |e: (VertexId, VertexId), p: &[Exact; 2], w: &[Exact], u: usize| {
        let mut w0 = w.to_vec();
        w0[u] = Exact::zero();
        let q0 = q_at(e, p, &w0);
        w0[u] = Exact::one();
        let slope = q_at(e, p, &w0) - q0.clone();
        (!slope.is_zero()).then(|| -q0 / slope)
    };
    let m = kern.len();
    let mut cases = Vec::new();
    for (ci, b) in kern.iter().enumerate() {
        if links.iter().any(|&(i, j)| base.points[i.index()] == *b || base.points[j.index()] == *b) {
            continue; // a link vertex: outside the theorem's hypothesis (an edge length → 0).
        }
        let lines: Vec<(VertexId, VertexId)> = links.iter().copied().filter(|&e| on_line(e, b)).collect();
        let (next, prev) = (sub(&kern[(ci + 1) % m], b), sub(&kern[(ci + m - 1) % m], b));
        for &axis in &lines {
            let d = sub(&base.points[axis.1.index()], &base.points[axis.0.index()]);
            // The centre is left of a → b, so the left normal points into the kernel side.
            let n = [-d[1].clone(), d[0].clone()];
            let cross = crate::geometry::cross::<Exact>;
            if cross(&next, &n).sign() != Ordering::Greater || cross(&n, &prev).sign() != Ordering::Greater {
                continue; // the normal leaves the kernel at this corner.
            }
            let mut weightings = vec![("the mesh's own".to_string(), base.weights.clone())];
            let mut w = base.weights.clone();
            let Some(wk) = solve(axis, b, &w, v.index()) else { continue };
            w[v.index()] = wk;
            weightings.push(("free weight solved so that p_axis(b) = 0".into(), w.clone()));
            let mut all = Some(w);
            for &e in lines.iter().filter(|&&e| e != axis) {
                let endpoint_elsewhere = |u: VertexId| lines.iter().any(|&f| f != e && (f.0 == u || f.1 == u));
                all = all.and_then(|w| {
                    [e.0, e.1].into_iter().filter(|&u| !endpoint_elsewhere(u)).find_map(|u| {
                        let mut w2 = w.clone();
                        w2[u.index()] = solve(e, b, &w, u.index())?;
                        Some(w2)
                    })
                });
            }
            if let Some(w) = all {
                weightings.push(("free weight and one weight of every other line solved so that p_e(b) = 0 on every line".into(), w));
            }
            for (weighting, w) in weightings {
                let labels = ExactLabels { points: base.points.clone(), weights: w.clone() };
                let q_values: Vec<Exact> = lines.iter().map(|&e| q_at(e, b, &w)).collect();
                let axis_q = q_at(axis, b, &w);
                let mut samples = Vec::new();
                for k in CORNER_DEPTHS {
                    let delta = Exact::ratio(1, 10i64.pow(k as u32));
                    let mut moved = labels.clone();
                    moved.points[v.index()] = [0, 1].map(|c| b[c].clone() + delta.clone() * n[c].clone());
                    let e = totals_with::<Exact, _>(&mesh.topology, &moved, std::slice::from_ref(spec), false)
                        .map_err(LandscapeError::from)?;
                    samples.push((delta.to_f64(), e[0].to_f64()));
                }
                let deltas: Vec<f64> = samples.iter().map(|s| s.0).collect();
                let values: Vec<Option<f64>> = samples.iter().map(|s| Some(s.1)).collect();
                cases.push(CornerCase {
                    corner: b.clone().map(|c| c.to_fraction_string()),
                    corner_f64: b.clone().map(|c| c.to_f64()),
                    lines: lines.iter().map(|e| (e.0.index(), e.1.index())).collect(),
                    axis: (axis.0.index(), axis.1.index()),
                    normal: n.clone().map(|c| c.to_fraction_string()),
                    weighting,
                    weights: w.iter().map(Exact::to_fraction_string).collect(),
                    regular: locally_regular_with(&mesh.topology, &labels),
                    stated_finite: axis_q.is_zero(),
                    corrected_finite: q_values.iter().all(Exact::is_zero),
                    q_values: q_values.iter().map(Exact::to_fraction_string).collect(),
                    samples,
                    limit: classify_approach(&deltas, &values, None).limit,
                });
            }
        }
    }
    Ok(cases)
}
