//! Gradients and Hessians of every energy, with respect to positions and weights, four ways
//! (SPEC §5): hand-derived, forward-mode duals, finite differences, second-order duals.
//!
//! Each method is a local kernel on a triangle's 9 inputs ([`local`]); one deterministic scatter
//! assembles any of them ([`gradient`]). The theory family's per-edge signs are read once from a
//! height cache and held fixed, so every method differentiates the same piecewise-smooth function.

pub mod local;
mod sparse;

pub use sparse::CsrMatrix;

use crate::energy::{EnergyError, EnergySpec, HeightCache};
use crate::mesh::{LabeledMesh, TriangleId};
use rayon::prelude::*;
use serde::Serialize;

/// How the local partials are computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// The hand-derived adjoint ([`local::analytic`]).
    Analytic,
    /// Forward-mode `DualSVec64<9>` through the generic energy code.
    Dual,
    /// Central differences with the step of [`local::fd_step`].
    Fd,
}

/// Which inputs the gradient is taken with respect to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Wrt {
    Positions,
    Weights,
    All,
}

impl Wrt {
    pub fn positions(self) -> bool {
        matches!(self, Wrt::Positions | Wrt::All)
    }
    pub fn weights(self) -> bool {
        matches!(self, Wrt::Weights | Wrt::All)
    }
}

/// An energy and its gradient, per vertex.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Gradient {
    pub value: f64,
    /// `∂E/∂(x_v, y_v)`; zero for fixed vertices, empty when positions are excluded.
    pub grad_x: Vec<[f64; 2]>,
    /// `∂E/∂w_v`; zero for fixed vertices, empty when weights are excluded.
    pub grad_w: Vec<f64>,
}

impl Gradient {
    /// The gradient as one vector: positions (x, y interleaved) then weights.
    pub fn flat(&self) -> Vec<f64> {
        self.grad_x
            .iter()
            .flat_map(|g| g.iter().copied())
            .chain(self.grad_w.iter().copied())
            .collect()
    }
}

/// The heights the sign factors need, or `None` for [H]'s signed formula, where every term
/// counts with +1.
fn heights_for(mesh: &LabeledMesh, spec: &EnergySpec) -> Result<Option<HeightCache<f64>>, EnergyError> {
    let every_term_counts = spec.family == crate::energy::Family::Formula && spec.boundary == crate::energy::BoundaryPolicy::Signed;
    if every_term_counts {
        Ok(None)
    } else {
        HeightCache::<f64>::build(&mesh.topology, &mesh.labels, true).map(Some)
    }
}

/// Triangle `t`'s sign factors and packed inputs.
fn local_problem(mesh: &LabeledMesh, spec: &EnergySpec, heights: Option<&HeightCache<f64>>, t: TriangleId) -> ([i8; 3], local::Inputs) {
    let topo = &mesh.topology;
    let factors = heights.map_or([1; 3], |h| h.factors(topo, spec, t));
    let tri = topo.triangle(t);
    (factors, local::pack(&tri.map(|v| mesh.point(v)), &tri.map(|v| mesh.weight(v))))
}

/// The sign factors and packed inputs of every triangle.
pub(crate) fn prepare(mesh: &LabeledMesh, spec: &EnergySpec) -> Result<(Vec<[i8; 3]>, Vec<local::Inputs>), EnergyError> {
    let heights = heights_for(mesh, spec)?;
    Ok(mesh.topology.triangle_ids().map(|t| local_problem(mesh, spec, heights.as_ref(), t)).unzip())
}

/// The energy and its gradient by `method`. `fixed[v]` (if given) zeroes vertex `v`'s entries.
///
/// Local results are computed in parallel but scattered in triangle order, so the result has the
/// same bits on any number of threads.
pub fn gradient(
    mesh: &LabeledMesh,
    spec: &EnergySpec,
    method: Method,
    wrt: Wrt,
    fixed: Option<&[bool]>,
) -> Result<Gradient, EnergyError> {
    let heights = heights_for(mesh, spec)?;
    let kernel = match method {
        Method::Analytic => local::analytic,
        Method::Dual => local::dual,
        Method::Fd => local::finite_difference,
    };
    // Inputs are gathered inside the parallel map, not stored: the pass is memory-bound.
    let locals: Vec<Result<(f64, local::Inputs), EnergyError>> = (0..mesh.n_triangles())
        .into_par_iter()
        .with_min_len(1024)
        .map(|t| {
            let (f, v) = local_problem(mesh, spec, heights.as_ref(), TriangleId::new(t));
            kernel(&v, spec, f).map_err(|_| EnergyError::ZeroArea { triangle: t })
        })
        .collect();
    let n = mesh.n_vertices();
    let mut g = Gradient {
        value: 0.0,
        grad_x: if wrt.positions() {
            vec![[0.0; 2]; n]
        } else {
            Vec::new()
        },
        grad_w: if wrt.weights() {
            vec![0.0; n]
        } else {
            Vec::new()
        },
    };
    // The value is summed in fixed chunks of triangles, in order: deterministic on any pool.
    let mut chunk = 0.0;
    for (t, local) in locals.into_iter().enumerate() {
        let (value, partials) = local?;
        chunk += value;
        if (t + 1) % crate::energy::CHUNK == 0 {
            g.value += chunk;
            chunk = 0.0;
        }
        let tri = mesh.topology.triangle(TriangleId::new(t));
        for (slot, v) in tri.iter().enumerate() {
            if fixed.is_some_and(|f| f[v.index()]) {
                continue;
            }
            if wrt.positions() {
                g.grad_x[v.index()][0] += partials[2 * slot];
                g.grad_x[v.index()][1] += partials[2 * slot + 1];
            }
            if wrt.weights() {
                g.grad_w[v.index()] += partials[6 + slot];
            }
        }
    }
    g.value += chunk;
    Ok(g)
}

/// The global Hessian over all inputs, ordered `[x_0, y_0, …, x_{n-1}, y_{n-1}, w_0, …, w_{n-1}]`,
/// assembled from the 9×9 local Hessians of second-order duals.
pub fn hessian(
    mesh: &LabeledMesh,
    spec: &EnergySpec,
) -> Result<(Gradient, CsrMatrix), EnergyError> {
    let (factors, inputs) = prepare(mesh, spec)?;
    let n = mesh.n_vertices();
    let locals: Vec<_> = inputs
        .par_iter()
        .zip(factors.par_iter())
        .enumerate()
        .with_min_len(256)
        .map(|(t, (v, f))| {
            local::hessian(v, spec, *f).map_err(|_| EnergyError::ZeroArea { triangle: t })
        })
        .collect();
    let global_index = |tri: &[crate::mesh::VertexId; 3], i: usize| -> usize {
        if i < 6 {
            2 * tri[i / 2].index() + i % 2
        } else {
            2 * n + tri[i - 6].index()
        }
    };
    let mut triplets = Vec::with_capacity(81 * mesh.n_triangles());
    let mut g = Gradient {
        value: 0.0,
        grad_x: vec![[0.0; 2]; n],
        grad_w: vec![0.0; n],
    };
    for (t, local) in locals.into_iter().enumerate() {
        let (value, grad, hess) = local?;
        g.value += value;
        let tri = mesh.topology.triangle(TriangleId::new(t));
        for i in 0..9 {
            let gi = global_index(&tri, i);
            if i < 6 {
                g.grad_x[gi / 2][gi % 2] += grad[i];
            } else {
                g.grad_w[gi - 2 * n] += grad[i];
            }
            for j in 0..9 {
                triplets.push((gi, global_index(&tri, j), hess[i][j]));
            }
        }
    }
    Ok((g, CsrMatrix::from_triplets(3 * n, triplets)))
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
