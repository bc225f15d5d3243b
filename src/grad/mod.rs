//! Gradients and Hessians of every energy, with respect to positions and weights ([SPEC §5](crate::docs::spec)),
//! by seven methods behind one [`GradientMethod`]: hand-derived, the project's forward dual, reverse
//! mode, complex step, finite differences, exact forward duals, and num-dual as the reference.
//!
//! Each method is a local kernel on a triangle's 9 inputs ([`local`]); one deterministic scatter
//! assembles any of them ([`gradient`]). The theory family's per-edge signs are read once from a
//! height cache and held fixed, so every method differentiates the same piecewise-smooth function.
//! Second derivatives ([`hvp`], [`hessian`]) are forward duals over the hand-derived adjoint.
//!
//! # Example
//!
//! The hand-derived gradient of ★1-HOT against the exact one, positions and weights:
//!
//! ```
//! use hotmesh::energy::{EnergySpec, Star};
//! use hotmesh::grad::{gradient, GradientMethod, Wrt};
//!
//! let mesh = hotmesh::testmeshes::fig51();
//! let spec = EnergySpec::formula(Star::Star1);
//! let fast = gradient(&mesh, &spec, GradientMethod::Analytic, Wrt::All, None)?;
//! let exact = gradient(&mesh, &spec, GradientMethod::Exact, Wrt::All, None)?;
//! let scale = exact.grad_x.iter().flatten().chain(&exact.grad_w).fold(0.0f64, |m, g| m.max(g.abs()));
//! for (a, b) in fast.grad_x.iter().flatten().chain(&fast.grad_w).zip(exact.grad_x.iter().flatten().chain(&exact.grad_w)) {
//!     assert!((a - b).abs() <= 1e-12 * scale);
//! }
//! # Ok::<(), hotmesh::energy::EnergyError>(())
//! ```

mod adjoint;
pub mod lanes;
mod assemble;
pub mod compare;
pub mod layout;
pub mod local;
pub mod reverse;
mod sparse;

pub use adjoint::adjoint;
pub use sparse::CsrMatrix;

use crate::energy::{EnergyError, EnergySpec, HeightCache};
use crate::mesh::{LabeledMesh, TriangleId};
use crate::scalar::{Exact, Scalar};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// How the local partials are computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum GradientMethod {
    /// The hand-derived adjoint ([`local::analytic`]), over a mesh run in lanes of four
    /// triangles ([`lanes`]).
    Analytic,
    /// The project's forward dual `Fwd<f64, 9>` through the generic energy code ([`local::fwd`]).
    Fwd,
    /// Reverse mode through the generic energy code: recorded once per sign pattern, replayed
    /// over lanes of triangles ([`reverse`]; per triangle, [`local::reverse`]).
    Reverse,
    /// Complex step, `Im f(x + ih)/h` with `h` 2^-300 of the input's scale, 9 directions in lanes
    /// of four ([`local::complex_step`]).
    Complex,
    /// Central differences with the step of [`local::fd_step`].
    Fd,
    /// Exact forward duals `Fwd<Exact, 9>` with exact sign factors, summed exactly and rounded
    /// once: the ground truth the others are measured against. Slow.
    Exact,
    /// num-dual's `DualSVec64<9>` through the generic energy code: the independent reference
    /// for the project's own forward dual.
    Dual,
}

impl GradientMethod {
    /// Every method (num-dual's `Dual`, the reference, last).
    pub const ALL: [GradientMethod; 7] = [
        GradientMethod::Analytic,
        GradientMethod::Fwd,
        GradientMethod::Reverse,
        GradientMethod::Complex,
        GradientMethod::Fd,
        GradientMethod::Exact,
        GradientMethod::Dual,
    ];

    /// The f64 local kernel (for [`GradientMethod::Exact`], the exact kernel rounded per triangle; the
    /// global exact gradient sums before rounding).
    pub fn kernel(self) -> local::Kernel {
        match self {
            GradientMethod::Analytic => local::analytic,
            GradientMethod::Fwd => local::fwd,
            GradientMethod::Reverse => local::reverse,
            GradientMethod::Complex => local::complex_step,
            GradientMethod::Fd => local::finite_difference,
            GradientMethod::Exact => local::exact_rounded,
            GradientMethod::Dual => local::dual,
        }
    }

    /// The name in reports and `--method`.
    pub fn name(self) -> &'static str {
        match self {
            GradientMethod::Analytic => "analytic",
            GradientMethod::Fwd => "fwd",
            GradientMethod::Reverse => "reverse",
            GradientMethod::Complex => "complex",
            GradientMethod::Fd => "fd",
            GradientMethod::Exact => "exact",
            GradientMethod::Dual => "dual",
        }
    }
}

/// Which inputs the gradient is taken with respect to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Wrt {
    /// The vertex positions.
    Positions,
    /// The vertex weights.
    Weights,
    /// Both.
    All,
}

impl Wrt {
    /// Whether the positions are included.
    pub fn positions(self) -> bool {
        matches!(self, Wrt::Positions | Wrt::All)
    }
    /// Whether the weights are included.
    pub fn weights(self) -> bool {
        matches!(self, Wrt::Weights | Wrt::All)
    }
}

/// An energy and its gradient, per vertex, in scalar `S`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GradientOf<S> {
    /// The energy.
    pub value: S,
    /// `∂E/∂(x_v, y_v)`; zero for fixed vertices, empty when positions are excluded.
    pub grad_x: Vec<[S; 2]>,
    /// `∂E/∂w_v`; zero for fixed vertices, empty when weights are excluded.
    pub grad_w: Vec<S>,
}

/// `xs[new]` moved to `out[order[new]]` (empty stays empty: an excluded part of a gradient).
fn unpermuted<T>(xs: Vec<T>, order: &[usize]) -> Vec<T> {
    if xs.is_empty() {
        return xs;
    }
    let mut out: Vec<Option<T>> = (0..xs.len()).map(|_| None).collect();
    for (new, x) in xs.into_iter().enumerate() {
        out[order[new]] = Some(x);
    }
    out.into_iter().map(|x| x.expect("order is a permutation")).collect()
}

/// An energy and its gradient in f64.
pub type Gradient = GradientOf<f64>;

impl<S: Scalar> GradientOf<S> {
    /// The gradient as one vector: positions (x, y interleaved) then weights.
    pub fn flat(&self) -> Vec<S> {
        self.grad_x
            .iter()
            .flat_map(|g| g.iter().cloned())
            .chain(self.grad_w.iter().cloned())
            .collect()
    }
    /// The gradient of a renumbered mesh in the original numbering: `order[new] = old` (as
    /// [`layout::by_first_use`] returns it).
    pub fn in_numbering(self, order: &[usize]) -> Self {
        GradientOf { value: self.value, grad_x: unpermuted(self.grad_x, order), grad_w: unpermuted(self.grad_w, order) }
    }
    /// Every number rounded to the nearest f64.
    pub fn to_f64(&self) -> Gradient {
        GradientOf {
            value: self.value.to_f64(),
            grad_x: self.grad_x.iter().map(|g| [g[0].to_f64(), g[1].to_f64()]).collect(),
            grad_w: self.grad_w.iter().map(Scalar::to_f64).collect(),
        }
    }
}

/// The heights the sign factors need, in scalar `S`, or `None` for \[H\]'s signed formula, where
/// every term counts with +1.
fn heights_for<S: Scalar>(
    mesh: &LabeledMesh,
    spec: &EnergySpec,
) -> Result<Option<HeightCache<S>>, EnergyError> {
    if spec.every_term_counts() {
        Ok(None)
    } else {
        HeightCache::<S>::build(&mesh.topology, &mesh.labels, true).map(Some)
    }
}

/// Triangle `t`'s sign factors and packed inputs.
#[inline(always)]
fn local_problem<S: Scalar>(
    mesh: &LabeledMesh,
    spec: &EnergySpec,
    heights: Option<&HeightCache<S>>,
    t: TriangleId,
) -> ([i8; 3], local::Inputs) {
    let topo = &mesh.topology;
    let factors = heights.map_or([1; 3], |h| h.factors(topo, spec, t));
    let tri = topo.triangle(t);
    (factors, local::pack(&tri.map(|v| mesh.point(v)), &tri.map(|v| mesh.weight(v))))
}

/// The sign factors and packed inputs of every triangle.
pub(crate) fn prepare(
    mesh: &LabeledMesh,
    spec: &EnergySpec,
) -> Result<(Vec<[i8; 3]>, Vec<local::Inputs>), EnergyError> {
    let heights = heights_for::<f64>(mesh, spec)?;
    Ok(mesh.topology.triangle_ids().map(|t| local_problem(mesh, spec, heights.as_ref(), t)).unzip())
}

/// `kernel` on the triangles `triangles`, in parallel, in their order (for callers that need each
/// triangle's result, not only the sums). Heights (for the sign factors) are in scalar `H`.
fn local_results_at<H: Scalar, R: Send>(
    mesh: &LabeledMesh,
    spec: &EnergySpec,
    triangles: impl IndexedParallelIterator<Item = usize>,
    kernel: impl Fn(TriangleId, &local::Inputs, [i8; 3]) -> Result<R, crate::geometry::ZeroArea> + Sync,
) -> Result<Vec<R>, EnergyError> {
    let heights = heights_for::<H>(mesh, spec)?;
    triangles
        .map(|t| {
            let t = TriangleId::new(t);
            let (f, v) = local_problem(mesh, spec, heights.as_ref(), t);
            kernel(t, &v, f).map_err(|_| EnergyError::ZeroArea { triangle: t.index() })
        })
        .collect()
}

/// The energy and per-vertex sums of a kernel's per-slot results ([`assemble::assemble`]),
/// gathering each triangle's inputs and sign factors (heights in scalar `H`) inside the pass.
fn pass<H: Scalar, S: Scalar, const K: usize>(
    mesh: &LabeledMesh,
    spec: &EnergySpec,
    fixed: Option<&[bool]>,
    kernel: impl Fn(TriangleId, &local::Inputs, [i8; 3]) -> Result<(S, [[S; K]; 3]), crate::geometry::ZeroArea> + Sync,
) -> Result<(S, Vec<[S; K]>), EnergyError> {
    check_fixed(mesh, fixed)?;
    let heights = heights_for::<H>(mesh, spec)?;
    assemble::assemble(mesh, fixed, assemble::per_triangle(|t| {
        let (f, v) = local_problem(mesh, spec, heights.as_ref(), t);
        kernel(t, &v, f)
    }))
}

/// The energy and its gradient by `method`. `fixed[v]` (if given) zeroes vertex `v`'s entries.
///
/// The same bits on any number of threads (the kernels' results are summed in a fixed order). [`GradientMethod::Exact`] takes its sign
/// factors from exact heights and sums exactly, then rounds each number once.
///
/// ```
/// use hotmesh::energy::{EnergySpec, Star};
/// use hotmesh::grad::{gradient, GradientMethod, Wrt};
/// let mesh = hotmesh::testmeshes::random_delaunay(3, 40, 1e-3)?;
/// let spec = EnergySpec::formula(Star::Star1);
/// // The boundary fixed: its vertices' entries are zero.
/// let fixed = mesh.topology.boundary_vertex_mask();
/// let g = gradient(&mesh, &spec, GradientMethod::Analytic, Wrt::Positions, Some(&fixed))?;
/// assert!(g.grad_w.is_empty() && g.grad_x.len() == mesh.n_vertices());
/// assert!(fixed.iter().zip(&g.grad_x).all(|(&f, d)| !f || *d == [0.0, 0.0]));
/// # Ok::<(), hotmesh::Error>(())
/// ```
pub fn gradient(
    mesh: &LabeledMesh,
    spec: &EnergySpec,
    method: GradientMethod,
    wrt: Wrt,
    fixed: Option<&[bool]>,
) -> Result<Gradient, EnergyError> {
    if method == GradientMethod::Exact {
        return Ok(exact_gradient(mesh, spec, wrt, fixed)?.to_f64());
    }
    let (value, sums) = if matches!(method, GradientMethod::Reverse | GradientMethod::Analytic) {
        batched_gradient(mesh, spec, method, fixed)?
    } else {
        let kernel = method.kernel();
        pass::<f64, f64, 3>(mesh, spec, fixed, |_, v, f| {
            kernel(v, spec, f).map(|(value, g)| (value, assemble::slots(&g)))
        })?
    };
    Ok(assemble::into_gradient(value, &sums, wrt))
}

/// [`pass`] for kernels that take a batch of triangles at once: `batch` gets the first
/// triangle's number and each triangle's sign factors and inputs, and appends their results to
/// its output, in the same order.
fn batched_pass<const K: usize>(
    mesh: &LabeledMesh,
    spec: &EnergySpec,
    fixed: Option<&[bool]>,
    batch: impl Fn(usize, &[([i8; 3], local::Inputs)], &mut Vec<assemble::LocalResult<f64, K>>) + Sync,
) -> Result<(f64, Vec<[f64; K]>), EnergyError> {
    check_fixed(mesh, fixed)?;
    let heights = heights_for::<f64>(mesh, spec)?;
    assemble::assemble(mesh, fixed, |range, out| {
        let start = range.start;
        let problems: Vec<_> = range.map(|t| local_problem(mesh, spec, heights.as_ref(), TriangleId::new(t))).collect();
        batch(start, &problems, out);
    })
}

/// The energy and gradient sums by a batched method: reverse mode replayed over lanes
/// ([`reverse::reverse_batch`]), the analytic adjoint in lanes ([`lanes::analytic`]).
fn batched_gradient(
    mesh: &LabeledMesh,
    spec: &EnergySpec,
    method: GradientMethod,
    fixed: Option<&[bool]>,
) -> Result<(f64, Vec<[f64; 3]>), EnergyError> {
    let slots = |(value, g): (f64, local::Inputs)| (value, assemble::slots(&g));
    batched_pass(mesh, spec, fixed, |_, problems, out| match method {
        GradientMethod::Reverse => out.extend(reverse::reverse_batch(problems, spec).into_iter().map(|r| r.map(slots))),
        _ => lanes::batched_append(
            problems.len(),
            |i| problems[i].0,
            |l, f| lanes::analytic(&l.map(|i| &problems[i].1), spec, f),
            |i| local::analytic(&problems[i].1, spec, problems[i].0),
            slots,
            out,
        ),
    })
}

fn check_fixed(mesh: &LabeledMesh, fixed: Option<&[bool]>) -> Result<(), EnergyError> {
    match fixed.filter(|m| m.len() != mesh.n_vertices()) {
        Some(mask) => Err(EnergyError::FixedMask { got: mask.len(), expected: mesh.n_vertices() }),
        None => Ok(()),
    }
}

/// The density-weighted energy `Σ_Δ ρ(c_Δ) E_Δ` (`c_Δ` the centroid) and its gradient: the
/// analytic kernel and the product rule, `∂(ρE)/∂x_i = ρ ∂E/∂x_i + E ∇ρ(c)/3`. `density`
/// returns `ρ` and `∇ρ` at a point. This is how the HOT objectives honour a sizing field
/// ([`crate::optimize::sizing`]): with `ρ = (h_ref/h)⁴` a triangle's energy, which scales like
/// its size to the fourth, is measured in units of the local target spacing.
pub fn density_weighted_gradient(
    mesh: &LabeledMesh,
    spec: &EnergySpec,
    density: &(dyn Fn([f64; 2]) -> (f64, [f64; 2]) + Sync),
    wrt: Wrt,
    fixed: Option<&[bool]>,
) -> Result<Gradient, EnergyError> {
    let (value, sums) = pass::<f64, f64, 3>(mesh, spec, fixed, |_, v, f| {
        let (e, mut g) = local::analytic(v, spec, f)?;
        let (rho, d) = density([(v[0] + v[2] + v[4]) / 3.0, (v[1] + v[3] + v[5]) / 3.0]);
        for gi in g.iter_mut() {
            *gi *= rho;
        }
        for i in 0..3 {
            g[2 * i] += e * d[0] / 3.0;
            g[2 * i + 1] += e * d[1] / 3.0;
        }
        Ok((rho * e, assemble::slots(&g)))
    })?;
    Ok(assemble::into_gradient(value, &sums, wrt))
}

/// The exact gradient: exact sign factors, exact local gradients, exact sums.
pub fn exact_gradient(
    mesh: &LabeledMesh,
    spec: &EnergySpec,
    wrt: Wrt,
    fixed: Option<&[bool]>,
) -> Result<GradientOf<Exact>, EnergyError> {
    let (value, sums) = pass::<Exact, Exact, 3>(mesh, spec, fixed, |_, v, f| {
        local::exact(v, spec, f).map(|(value, g)| (value, assemble::slots(&g)))
    })?;
    Ok(assemble::into_gradient(value, &sums, wrt))
}

/// The local direction of triangle `t`: its 9 inputs' entries of `direction`, which is laid out
/// like [`Gradient::flat`] for `wrt` (zero for the inputs `wrt` excludes).
fn gather_direction(mesh: &LabeledMesh, wrt: Wrt, direction: &[f64], t: TriangleId) -> local::Inputs {
    let tri = mesh.topology.triangle(t);
    let offset = if wrt.positions() { 2 * mesh.n_vertices() } else { 0 };
    let mut d = [0.0; 9];
    for (slot, v) in tri.iter().enumerate() {
        if wrt.positions() {
            d[2 * slot] = direction[2 * v.index()];
            d[2 * slot + 1] = direction[2 * v.index() + 1];
        }
        if wrt.weights() {
            d[6 + slot] = direction[offset + v.index()];
        }
    }
    d
}

/// A gradient and a Hessian-vector product at the same point.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HessianVectorProduct {
    /// The energy and its gradient.
    pub gradient: Gradient,
    /// `H d`, laid out like [`Gradient::flat`] for the `wrt` given.
    pub hv: Vec<f64>,
}

/// The gradient and `H d` for a direction `d` laid out like [`Gradient::flat`] for `wrt`
/// (`2n`, `n` or `3n` numbers), for Newton-CG: forward duals over the analytic adjoint, in one
/// pass, with no Hessian stored. `fixed[v]` zeroes vertex `v`'s rows (give `d` zero there too
/// for the Hessian of the free block). Same bits on any number of threads.
pub fn hvp(
    mesh: &LabeledMesh,
    spec: &EnergySpec,
    direction: &[f64],
    wrt: Wrt,
    fixed: Option<&[bool]>,
) -> Result<HessianVectorProduct, EnergyError> {
    let n = mesh.n_vertices();
    let expected = if wrt.positions() { 2 * n } else { 0 } + if wrt.weights() { n } else { 0 };
    assert_eq!(direction.len(), expected, "hvp: the direction has the wrong length for {wrt:?}");
    let six = |(value, g, hv): (f64, local::Inputs, local::Inputs)| {
        let (g, hv) = (assemble::slots(&g), assemble::slots(&hv));
        (value, std::array::from_fn(|s| [g[s][0], g[s][1], g[s][2], hv[s][0], hv[s][1], hv[s][2]]))
    };
    let (value, sums) = batched_pass::<6>(mesh, spec, fixed, |start, problems, out| {
        // Beside the problems, not in them: see `lanes::batched_into`.
        let directions: Vec<local::Inputs> =
            (start..start + problems.len()).map(|t| gather_direction(mesh, wrt, direction, TriangleId::new(t))).collect();
        lanes::batched_append(
            problems.len(),
            |i| problems[i].0,
            |l, f| lanes::hvp(&l.map(|i| &problems[i].1), &l.map(|i| &directions[i]), spec, f),
            |i| local::hvp(&problems[i].1, &directions[i], spec, problems[i].0),
            six,
            out,
        )
    })?;
    // Straight from the sums into the outputs: every intermediate array of this size is fresh
    // memory, and its page faults cost as much as the kernel itself at 100k triangles.
    let gradient = GradientOf {
        value,
        grad_x: if wrt.positions() { sums.iter().map(|s| [s[0], s[1]]).collect() } else { Vec::new() },
        grad_w: if wrt.weights() { sums.iter().map(|s| s[2]).collect() } else { Vec::new() },
    };
    let mut hv = Vec::with_capacity(direction.len());
    if wrt.positions() {
        hv.extend(sums.iter().flat_map(|s| [s[3], s[4]]));
    }
    if wrt.weights() {
        hv.extend(sums.iter().map(|s| s[5]));
    }
    Ok(HessianVectorProduct { gradient, hv })
}

/// The global Hessian over all inputs, ordered `[x_0, y_0, …, x_{n-1}, y_{n-1}, w_0, …, w_{n-1}]`,
/// assembled from the 9×9 local Hessians of forward duals over the analytic adjoint, into the
/// sparsity pattern of the vertex adjacency (no triplet sort), in parallel over vertices
/// ([`CsrMatrix::from_triangle_blocks`]). Entries are summed in triangle order: the same bits on
/// any number of threads. [`hessian_with`] does the same with buffers kept between calls.
pub fn hessian(
    mesh: &LabeledMesh,
    spec: &EnergySpec,
) -> Result<(Gradient, CsrMatrix), EnergyError> {
    let mut workspace = HessianWorkspace::default();
    let gradient = hessian_with(&mut workspace, mesh, spec)?;
    let matrix = workspace.matrix.take().map(|(_, m)| m).expect("hessian_with leaves its matrix");
    Ok((gradient, matrix))
}

/// What [`hessian_with`] keeps between calls: the local Hessians' buffer (728 bytes a triangle)
/// and the matrix with its sparsity pattern, kept while the triangles stay the same. A Newton
/// iteration assembles a Hessian of one connectivity at every step; with these kept, a step
/// costs the local Hessians and the values, not a fresh pattern and about 125 MB of fresh memory
/// at 100k triangles, whose page faults cost as much as the rest.
#[derive(Default)]
pub struct HessianWorkspace {
    /// The local Hessians, per chunk of [`assemble::BATCH`] triangles.
    locals: Vec<Vec<Result<lanes::LocalHessian, crate::geometry::ZeroArea>>>,
    /// The triangles (and vertex count) the pattern was built for, and the matrix.
    matrix: Option<((usize, Vec<[crate::mesh::VertexId; 3]>), CsrMatrix)>,
}

impl HessianWorkspace {
    /// The Hessian of the last successful [`hessian_with`] call.
    pub fn matrix(&self) -> Option<&CsrMatrix> {
        self.matrix.as_ref().map(|(_, m)| m)
    }
}

/// [`hessian`], with the Hessian left in `workspace` ([`HessianWorkspace::matrix`]) and the
/// gradient returned: the same bits as [`hessian`], reusing the workspace's buffers, and its
/// sparsity pattern when the mesh has the triangles of the previous call.
///
/// ```
/// use hotmesh::energy::{EnergySpec, Star};
/// use hotmesh::grad::{hessian, hessian_with, HessianWorkspace};
/// let mesh = hotmesh::testmeshes::random_delaunay(3, 40, 1e-3)?;
/// let spec = EnergySpec::formula(Star::Star1);
/// let mut workspace = HessianWorkspace::default();
/// let moved = mesh.with_vertex_moved(hotmesh::mesh::VertexId(7), {
///     let [x, y] = mesh.point(hotmesh::mesh::VertexId(7));
///     [x + 1e-3, y]
/// });
/// for m in [&mesh, &moved] {
///     let g = hessian_with(&mut workspace, m, &spec)?;
///     let (g1, h1) = hessian(m, &spec)?;
///     assert_eq!((g, workspace.matrix()), (g1, Some(&h1)));
/// }
/// # Ok::<(), hotmesh::Error>(())
/// ```
pub fn hessian_with(workspace: &mut HessianWorkspace, mesh: &LabeledMesh, spec: &EnergySpec) -> Result<Gradient, EnergyError> {
    // The local Hessians, in lanes of triangles, in parallel chunks (in triangle order).
    let (factors, inputs) = prepare(mesh, spec)?;
    // Kept per chunk, where they were computed, each written once. One array of them all
    // (74 MB at 100k triangles) is fresh memory on every call, and its first touch (a page fault
    // per 4 KiB) took longer than the kernel; chunks of 188 KB are recycled by the allocator.
    let chunks = &mut workspace.locals;
    chunks.resize_with(factors.len().div_ceil(assemble::BATCH), Vec::new);
    chunks.par_iter_mut().enumerate().for_each(|(c, out)| {
        let range = c * assemble::BATCH..((c + 1) * assemble::BATCH).min(factors.len());
        let (factors, inputs) = (&factors[range.clone()], &inputs[range]);
        out.clear();
        lanes::batched_append(
            factors.len(),
            |i| factors[i],
            |l, f| lanes::hessian(&l.map(|i| &inputs[i]), spec, f),
            |i| local::hessian(&inputs[i], spec, factors[i]),
            |r| r,
            out,
        );
    });
    // In triangle order: the failure named is the first triangle's, on any thread count.
    if let Some(t) = chunks.iter().flatten().position(|r| r.is_err()) {
        return Err(EnergyError::ZeroArea { triangle: t });
    }
    let chunks = &workspace.locals;
    let local = |t: usize| match &chunks[t / assemble::BATCH][t % assemble::BATCH] {
        Ok(h) => h,
        Err(_) => unreachable!("no triangle failed (checked above)"),
    };
    let triangles = mesh.topology.triangles();
    match &mut workspace.matrix {
        Some(((n, tris), h)) if *n == mesh.n_vertices() && tris.as_slice() == triangles => {
            h.set_triangle_blocks(triangles, |t| &local(t).2);
        }
        kept => {
            let h = CsrMatrix::from_triangle_blocks(mesh.n_vertices(), triangles, |t| &local(t).2);
            *kept = Some(((mesh.n_vertices(), triangles.to_vec()), h));
        }
    }
    // The gradient, summed as `gradient` sums it.
    let (value, sums) = assemble::assemble(mesh, None, assemble::per_triangle(|t| {
        let (value, g, _) = local(t.index());
        Ok((*value, assemble::slots(g)))
    }))?;
    Ok(assemble::into_gradient(value, &sums, Wrt::All))
}

/// The reference program's approach, as a baseline: perturb each input of each vertex and
/// re-evaluate the triangles incident to it (second-order central differences, step of
/// [`local::fd_step`] taken from the vertex's first triangle).
pub fn global_finite_difference(
    mesh: &LabeledMesh,
    spec: &EnergySpec,
) -> Result<Gradient, EnergyError> {
    let (factors, inputs) = prepare(mesh, spec)?;
    let n = mesh.n_vertices();
    let mut incident: Vec<Vec<(usize, usize)>> = vec![Vec::new(); n];
    for (t, tri) in mesh.topology.triangles().iter().enumerate() {
        for (slot, v) in tri.iter().enumerate() {
            incident[v.index()].push((t, slot));
        }
    }
    let value = crate::energy::energy_par::<f64>(mesh, spec)?;
    let zero_area = |t: usize| EnergyError::ZeroArea { triangle: t };
    // Vertices in parallel, like the other methods (each vertex's three partials are
    // independent, so the bits do not depend on the thread count).
    let partials: Vec<[f64; 3]> = incident
        .par_iter()
        .map(|tris| -> Result<[f64; 3], EnergyError> {
            let Some(&(t0, _)) = tris.first() else {
                return Ok([0.0; 3]);
            };
            let mut out = [0.0; 3];
            for (c, slot_out) in out.iter_mut().enumerate() {
                let h = local::fd_step(&inputs[t0], if c < 2 { 0 } else { 6 }, 2);
                for &(t, slot) in tris {
                    let i = if c < 2 { 2 * slot + c } else { 6 + slot };
                    let (mut plus, mut minus) = (inputs[t], inputs[t]);
                    plus[i] += h;
                    minus[i] -= h;
                    let fp = local::local_value(&plus, spec, factors[t]).map_err(|_| zero_area(t))?;
                    let fm = local::local_value(&minus, spec, factors[t]).map_err(|_| zero_area(t))?;
                    *slot_out += (fp - fm) / (2.0 * h);
                }
            }
            Ok(out)
        })
        .collect::<Result<_, _>>()?;
    let g = Gradient {
        value,
        grad_x: partials.iter().map(|p| [p[0], p[1]]).collect(),
        grad_w: partials.iter().map(|p| p[2]).collect(),
    };
    Ok(g)
}

/// Test inputs for the batched kernels: triangles of both orientations, the sign patterns
/// `[1, 1, 1]`, `[1, -1, 0]` and `[0, 1, -1]` in turn, and every `flat_every`-th one of zero area
/// (`x2` on the line through `x0` and `x1`), from a fixed linear congruential sequence.
#[cfg(test)]
pub(crate) fn mixed_problems(seed: u64, n: usize, flat_every: usize) -> Vec<([i8; 3], local::Inputs)> {
    let mut state = seed;
    let mut next = || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|k| {
            let mut v: local::Inputs = std::array::from_fn(|i| if i < 6 { next() } else { 0.01 * next() });
            if k % flat_every == 0 {
                v[4] = 2.0 * v[2] - v[0];
                v[5] = 2.0 * v[3] - v[1];
            }
            ([[1, 1, 1], [1, -1, 0], [0, 1, -1]][k % 3], v)
        })
        .collect()
}
