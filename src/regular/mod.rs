//! Regular (weighted Delaunay) triangulations with exact predicates.
//!
//! - [`build`]: incremental Bowyer–Watson insertion in BRIO/Hilbert order, with a remembering
//!   stochastic walk from the last triangle created, on a compact array-based structure with
//!   an infinite vertex. Points whose power cell is empty are **hidden** and reported.
//! - [`check`]: exact verification of a labeled mesh (non-regular edges, inverted triangles,
//!   whether the boundary is the convex hull).
//! - [`repair`]: restore regularity after vertices moved, by flips when flips suffice and by
//!   a rebuild otherwise; the report says which.
//! - [`Handle`]: a persistent *constrained* regular triangulation of a domain (boundary edges
//!   are constraints; holes and re-entrant corners allowed) that repairs moves by flips in
//!   time proportional to the moved stars and the flips.
//! - [`constrained_delaunay`]: spade's constrained Delaunay triangulation of a domain, the
//!   zero-weight reference.
//! - [`fuzz_build`]: the entry point for fuzz targets; builds and verifies, never panics.
//!
//! # Example
//!
//! Build a regular triangulation, move a vertex far enough to break it, repair it and check
//! the result exactly:
//!
//! ```
//! use hotmesh::mesh::VertexId;
//! use hotmesh::regular::{build, check, repair};
//!
//! let points: Vec<[f64; 2]> = (0..30).map(|i| {
//!     let t = i as f64;
//!     [(t * 0.618_034).fract(), (t * 0.414_214).fract()]
//! }).collect();
//! let weights = vec![0.0; points.len()];
//! let rt = build(&points, &weights)?;
//! assert!(check(&rt.mesh).regular);
//! let moved = rt.mesh.with_moves(&[(VertexId::new(7), [0.52, 0.48], 0.01)]).expect("finite labels");
//! let (repaired, report) = repair(&moved)?;
//! assert!(check(&repaired.mesh).regular);
//! println!("repaired by {:?} with {} flips", report.method, report.flips);
//! # Ok::<(), hotmesh::regular::RegularError>(())
//! ```
//!
//! # Tie-breaks (documented rules)
//!
//! All degeneracies are resolved by the symbolic perturbation of [`crate::predicates`]: the
//! lifted height of input point `i` is `x² + y² − w − ε^(i+1)`. Hence:
//!
//! - **Duplicate positions**: among points at exactly the same position, the one with the
//!   **largest weight** is kept; among equal weights, the **smallest input index**. The others
//!   are hidden.
//! - **Cocircular / equal-power configurations** (integer grids, points on one circle): the
//!   output is the regular triangulation of the perturbed points. Every edge of it is locally
//!   regular in the unperturbed, non-strict sense of [SPEC §1](crate::docs::spec).
//! - **A point exactly on the lower hull** (on the plane of the triangle it falls in): kept
//!   iff the perturbation puts it below, i.e. roughly iff its index is the smallest involved.
//! - **Collinear points on the hull** are vertices (and split hull edges) unless hidden by
//!   their weights in the one-dimensional sense.
//! - **All points collinear** (or fewer than three distinct positions): there is no triangle;
//!   the output has no triangles and hides exactly the points hidden in the one-dimensional
//!   regular triangulation along the line.

pub mod cdt;
mod boundary;
mod check;
mod failure;
mod flips;
mod handle;
mod import;
mod repair;
mod untangle;
mod spatial;
mod tds;

pub use cdt::{constrained_delaunay, CdtError};
pub use boundary::{BoundaryMode, BoundaryRule, BoundaryRules};
pub use check::{check, convex_hull, exposed_hidden, CheckReport};
pub use failure::RepairFailure;
pub use handle::{Handle, MoveReport, RepairPath, VertexMove};
pub use repair::{repair, RepairMethod, RepairReport};
pub use spatial::brio_order;

use crate::mesh::{LabeledMesh, MeshError, Topology};
use crate::predicates::{self, WPoint};
use std::cmp::Ordering;
use tds::{Tds, VertexHandle, NIL};

/// Why a regular triangulation could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RegularError {
    /// Not one weight per point.
    #[error("{got} weights for {expected} points")]
    WeightCount {
        /// Weights given.
        got: usize,
        /// Points given.
        expected: usize,
    },
    /// A coordinate or weight that is NaN or infinite.
    #[error("point {index}: {what} is not finite ({value})")]
    NotFinite {
        /// The point.
        index: usize,
        /// "a coordinate" or "the weight".
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// More points than the triangulation's 32-bit indices hold.
    #[error("too many points ({0}); at most 2^32 - 2 are supported")]
    TooMany(usize),
    /// Building the result as a mesh failed (the mesh error says why).
    #[error(transparent)]
    Mesh(#[from] MeshError),
}

/// A regular triangulation in input numbering.
#[derive(Clone, Debug, PartialEq)]
pub struct RegularTriangulation {
    /// All input points and weights; the triangles use input indices. Hidden points are
    /// unreferenced vertices.
    pub mesh: LabeledMesh,
    /// Input indices of the hidden points, ascending.
    pub hidden: Vec<usize>,
}

impl RegularTriangulation {
    /// The triangles as input-index triples, counter-clockwise.
    pub fn triangles(&self) -> Vec<[usize; 3]> {
        self.mesh.topology.triangles().iter().map(|t| t.map(|v| v.index())).collect()
    }
}

pub(crate) fn validate(points: &[[f64; 2]], weights: &[f64]) -> Result<(), RegularError> {
    if weights.len() != points.len() {
        return Err(RegularError::WeightCount { got: weights.len(), expected: points.len() });
    }
    if points.len() >= u32::MAX as usize - 1 {
        return Err(RegularError::TooMany(points.len()));
    }
    for (i, p) in points.iter().enumerate() {
        for &value in p {
            if !value.is_finite() {
                return Err(RegularError::NotFinite { index: i, what: "a coordinate", value });
            }
        }
        if !weights[i].is_finite() {
            return Err(RegularError::NotFinite { index: i, what: "the weight", value: weights[i] });
        }
    }
    Ok(())
}

enum Constructed {
    Triangulated(Box<Tds>),
    Collinear(Vec<usize>),
}

fn construct(points: &[[f64; 2]], weights: &[f64]) -> Result<Constructed, RegularError> {
    validate(points, weights)?;
    let n = points.len();
    let order = spatial::brio_order(points);
    let pts: Vec<WPoint> = order.iter().map(|&i| WPoint::new(points[i as usize], weights[i as usize])).collect();
    let mut tds = Tds::new(pts, order, 2 * n + 16);
    // The first non-degenerate triangle, in insertion order.
    let a = VertexHandle::new(0);
    let b = (1..n).map(VertexHandle::new).find(|&v| tds.pts[v.ix()].p != tds.pts[0].p);
    let c = b.and_then(|b| (b.ix() + 1..n).map(VertexHandle::new).find(|&v| tds.orient(a, b, v) != Ordering::Equal));
    let (b, c) = match (b, c) {
        (Some(b), Some(c)) => (b, c),
        _ => return Ok(Constructed::Collinear(hidden_collinear(points, weights))),
    };
    if tds.orient(a, b, c) == Ordering::Greater {
        tds.init(a, b, c);
    } else {
        tds.init(a, c, b);
    }
    for v in (1..n).map(VertexHandle::new) {
        if v != b && v != c {
            tds.insert(v);
        }
    }
    Ok(Constructed::Triangulated(Box::new(tds)))
}

/// Triangles (input indices, counter-clockwise) and hidden input indices (ascending), without
/// assembling a [`LabeledMesh`]. This is the core of [`build`].
pub fn triangulate(points: &[[f64; 2]], weights: &[f64]) -> Result<(Vec<[usize; 3]>, Vec<usize>), RegularError> {
    Ok(match construct(points, weights)? {
        Constructed::Triangulated(tds) => output(&tds),
        Constructed::Collinear(hidden) => (Vec::new(), hidden),
    })
}

pub(crate) fn output(tds: &Tds) -> (Vec<[usize; 3]>, Vec<usize>) {
    let prio = &tds.prio;
    let tris = tds.finite_triangles().map(|(_, t)| t.map(|v| prio[v.ix()] as usize)).collect();
    (tris, hidden_of(tds))
}

fn hidden_of(tds: &Tds) -> Vec<usize> {
    let prio = &tds.prio;
    let mut hidden: Vec<usize> =
        (0..tds.pts.len()).filter(|&v| tds.vt[v] == NIL).map(|v| prio[v] as usize).collect();
    hidden.sort_unstable();
    hidden
}

/// The topology of a triangulation's finite triangles, in input numbering, built from the
/// known adjacency (no hashing).
pub(crate) fn topology_from_tds(tds: &Tds, n_vertices: usize) -> Topology {
    let prio = &tds.prio;
    // Each live finite triangle's index among the output's (ghosts and dead slots: none).
    let mut newid: Vec<Option<u32>> = vec![None; tds.tv.len()];
    let mut tris = Vec::with_capacity(tds.tv.len() / 2 + 1);
    for (t, v) in tds.finite_triangles() {
        newid[t.ix()] = Some(tris.len() as u32);
        tris.push((t, v));
    }
    let twins: Vec<[crate::mesh::topology::HalfEdge; 3]> = tris
        .iter()
        .map(|&(t, v)| {
            std::array::from_fn(|k| {
                let n = tds.tn[t.ix()][k];
                newid[n.ix()].map_or(crate::mesh::topology::NO_HALF_EDGE, |m| {
                    let (a, b) = (v[tds::nx(k)], v[tds::pv(k)]);
                    crate::mesh::topology::half_edge(m as usize, tds.slot_not_in(n, a, b))
                })
            })
        })
        .collect();
    let triangles: Vec<[crate::mesh::VertexId; 3]> =
        tris.iter().map(|(_, v)| v.map(|x| crate::mesh::VertexId(prio[x.ix()]))).collect();
    Topology::from_adjacency_unchecked(n_vertices, triangles, twins)
}

/// The labeled mesh of a triangulation, in input numbering.
pub(crate) fn mesh_from_tds(tds: &Tds, points: &[[f64; 2]], weights: &[f64]) -> Result<RegularTriangulation, RegularError> {
    let topology = topology_from_tds(tds, points.len());
    let labels = crate::mesh::Labels { points: points.to_vec(), weights: weights.to_vec() };
    let mesh = LabeledMesh::new(topology, labels)?;
    Ok(RegularTriangulation { mesh, hidden: hidden_of(tds) })
}

/// The regular triangulation of weighted points (see the module docs for the tie-break
/// rules). Non-finite input is a typed error; every finite input succeeds.
///
/// ```
/// use hotmesh::regular::{build, check};
/// // Five points; the centre's weight is so negative that its power cell is empty: it is hidden.
/// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
/// let rt = build(&points, &[0.0, 0.0, 0.0, 0.0, -1.0])?;
/// assert_eq!(rt.hidden, vec![4]);
/// assert_eq!(rt.mesh.n_triangles(), 2);
/// assert!(check(&rt.mesh).regular);
/// # Ok::<(), hotmesh::regular::RegularError>(())
/// ```
pub fn build(points: &[[f64; 2]], weights: &[f64]) -> Result<RegularTriangulation, RegularError> {
    match construct(points, weights)? {
        Constructed::Triangulated(tds) => mesh_from_tds(&tds, points, weights),
        Constructed::Collinear(hidden) => {
            let mesh = LabeledMesh::from_arrays(points, Some(weights), &[])?;
            Ok(RegularTriangulation { mesh, hidden })
        }
    }
}

/// [`build`] with all weights zero: the Delaunay triangulation.
pub fn build_delaunay(points: &[[f64; 2]]) -> Result<RegularTriangulation, RegularError> {
    build(points, &vec![0.0; points.len()])
}

/// Hidden points when all points are collinear: the one-dimensional regular triangulation
/// along the line (lower hull of the lifted points, with the same perturbation).
pub(crate) fn hidden_collinear(points: &[[f64; 2]], weights: &[f64]) -> Vec<usize> {
    let n = points.len();
    if n == 0 {
        return Vec::new();
    }
    let wp = |i: usize| WPoint::new(points[i], weights[i]);
    let axis = match (1..n).find(|&i| points[i] != points[0]) {
        Some(i) if points[i][0] != points[0][0] => 0,
        Some(_) => 1,
        None => 0,
    };
    let mut idx: Vec<usize> = (0..n).collect();
    // `+ 0.0` maps −0 to +0 so that equal positions are adjacent.
    idx.sort_by(|&i, &j| (points[i][axis] + 0.0).total_cmp(&(points[j][axis] + 0.0)).then(i.cmp(&j)));
    let mut hidden = Vec::new();
    // Duplicates: keep the largest weight, then the smallest index.
    let mut winners: Vec<usize> = Vec::new();
    for &i in &idx {
        if let Some(&last) = winners.last() {
            if points[last] == points[i] {
                let better = weights[i] > weights[last] || (weights[i] == weights[last] && i < last);
                if better {
                    hidden.push(last);
                    *winners.last_mut().unwrap_or(&mut 0) = i;
                } else {
                    hidden.push(i);
                }
                continue;
            }
        }
        winners.push(i);
    }
    // Lower hull (monotone chain) of the lifted points along the line.
    let mut stack: Vec<usize> = Vec::new();
    for &q in &winners {
        while stack.len() >= 2 {
            let (a, b) = (stack[stack.len() - 2], stack[stack.len() - 1]);
            if predicates::lifted_below_1d_sos(wp(a), a, wp(q), q, wp(b), b) == Ordering::Greater {
                break;
            }
            hidden.push(b);
            stack.pop();
        }
        stack.push(q);
    }
    hidden.sort_unstable();
    hidden
}

/// For fuzz targets and property tests: builds the regular triangulation of the given
/// (possibly garbage) input and verifies every invariant by exact tests. Returns a
/// description of the first violation. Never panics on any input.
pub fn fuzz_build(points: &[[f64; 2]], weights: &[f64]) -> Result<(), crate::Failure> {
    let r = match build(points, weights) {
        Ok(r) => r,
        Err(RegularError::NotFinite { .. } | RegularError::WeightCount { .. }) => return Ok(()),
        Err(e) => return Err(format!("build failed on finite input: {e}").into()),
    };
    verify(&r)
}

/// Exact verification of a build result: [`check`] passes (boundary = convex hull, no
/// inverted triangle, every interior edge locally regular), every hidden point is truly
/// hidden, and the hidden list is exactly the unreferenced vertices (for collinear input,
/// exactly the points hidden in the one-dimensional regular triangulation).
pub fn verify(r: &RegularTriangulation) -> Result<(), crate::Failure> {
    let rep = check(&r.mesh);
    if !rep.hull_ok {
        return Err("boundary is not the convex hull".into());
    }
    if !rep.inverted_triangles.is_empty() {
        return Err(format!("inverted triangles {:?}", rep.inverted_triangles).into());
    }
    if !rep.non_regular_edges.is_empty() {
        return Err(format!("non-regular edges {:?}", rep.non_regular_edges).into());
    }
    if !rep.exposed_hidden.is_empty() {
        return Err(format!("hidden points below the lower hull: {:?}", rep.exposed_hidden).into());
    }
    let unref: Vec<usize> = if r.mesh.n_triangles() == 0 {
        hidden_collinear(&r.mesh.labels.points, &r.mesh.labels.weights)
    } else {
        r.mesh.topology.unreferenced_vertices().iter().map(|v| v.index()).collect()
    };
    if unref != r.hidden {
        return Err(format!("hidden list {:?} differs from unreferenced vertices {:?}", r.hidden, unref).into());
    }
    if r.mesh.n_triangles() > 0 && r.mesh.topology.euler_characteristic() != 1 {
        return Err(format!("Euler characteristic {}", r.mesh.topology.euler_characteristic()).into());
    }
    Ok(())
}

#[cfg(test)]
mod tests;
