//! Proptest strategies for property suites of one's own (feature `proptest`): energies,
//! meshes, weightings and thin triangles that **shrink**. The seeded generators of
//! [`crate::testmeshes`] are functions of a seed, so a failure found through them cannot be
//! reduced; these are built from proptest's own value trees, so a failing mesh shrinks toward
//! fewer points, points nearer a lattice, zero weights and thicker triangles.
//!
//! ```
//! use hotmesh::energy::{energy, evaluate, Precision};
//! use hotmesh::scalar::{Exact, Scalar};
//! use hotmesh::strategies::{delaunay_mesh, energy_spec};
//! use proptest::prelude::*;
//!
//! proptest!(ProptestConfig::with_cases(8), |(mesh in delaunay_mesh(4..12, 0.1), spec in energy_spec())| {
//!     // The bounded f64 evaluation vouches for its value against the exact one.
//!     let bounded = evaluate(&mesh, &spec, Precision::F64).unwrap();
//!     let exact: Exact = energy(&mesh, &spec).unwrap();
//!     prop_assert!((bounded.value - exact.to_f64()).abs() <= bounded.error_bound);
//! });
//! ```

use crate::energy::{BoundaryPolicy, EnergySpec, Family, Normalization, Star};
use crate::mesh::LabeledMesh;
use crate::testmeshes::{delaunay, thin_mesh, Thin};
use proptest::prelude::*;
use std::ops::Range;

/// Every [`EnergySpec`]: star, family, boundary policy and normalization, each shrinking toward
/// the first (★0, formula, signed, none).
pub fn energy_spec() -> impl Strategy<Value = EnergySpec> {
    (0..Star::ALL.len(), any::<bool>(), 0..BoundaryPolicy::ALL.len(), 0..Normalization::ALL.len()).prop_map(|(s, theory, b, n)| EnergySpec {
        star: Star::ALL[s],
        family: if theory { Family::Theory } else { Family::Formula },
        boundary: BoundaryPolicy::ALL[b],
        normalization: Normalization::ALL[n],
    })
}

/// `n` points (`n` in `count`) in the unit square, on a lattice of 1/1024 so that duplicates and
/// exact ties occur and shrinking moves them toward the origin.
pub fn points(count: Range<usize>) -> impl Strategy<Value = Vec<[f64; 2]>> {
    prop::collection::vec((0u32..=1024, 0u32..=1024), count).prop_map(|v| v.into_iter().map(|(x, y)| [x as f64 / 1024.0, y as f64 / 1024.0]).collect())
}

/// `n` lattice points (`n` in `count`, at least 3, on the lattice of [`points`]) with weights in
/// `[−weight_scale, weight_scale]` on a lattice of `weight_scale / 64`. Each vertex is one
/// element of one vector, so shrinking drops vertices and moves the rest toward the origin and
/// zero weight.
fn weighted_points(count: Range<usize>, weight_scale: f64) -> impl Strategy<Value = (Vec<[f64; 2]>, Vec<f64>)> {
    let count = count.start.max(3)..count.end.max(4);
    prop::collection::vec((0u32..=1024, 0u32..=1024, -64i32..=64), count).prop_map(move |v| {
        let points = v.iter().map(|&(x, y, _)| [x as f64 / 1024.0, y as f64 / 1024.0]).collect();
        let weights = v.iter().map(|&(_, _, k)| weight_scale * f64::from(k) / 64.0).collect();
        (points, weights)
    })
}

/// The **unweighted** Delaunay triangulation of [`weighted_points`], with the weights attached
/// afterwards: with nonzero weights it is in general *not* regular (an interior edge can have
/// `h_k + h_l < 0`), which is what a test of the energies' extrapolation to non-regular meshes
/// needs. For regular meshes use [`regular_mesh`]. Point sets with duplicates or no triangle are
/// discarded, not returned.
pub fn delaunay_mesh(count: Range<usize>, weight_scale: f64) -> impl Strategy<Value = LabeledMesh> {
    weighted_points(count, weight_scale).prop_filter_map("duplicate or collinear points", |(points, weights)| delaunay(&points, Some(&weights)))
}

/// The regular (weighted Delaunay) triangulation of [`weighted_points`], built with exact
/// predicates ([`crate::regular::build`]): every interior edge is locally regular, and a point
/// whose weight hides it is an unused vertex. Shrinks like [`delaunay_mesh`]. Point sets with no
/// triangle are discarded.
pub fn regular_mesh(count: Range<usize>, weight_scale: f64) -> impl Strategy<Value = LabeledMesh> {
    weighted_points(count, weight_scale).prop_filter_map("collinear points", |(points, weights)| {
        let r = crate::regular::build(&points, &weights).ok()?;
        (r.mesh.n_triangles() > 0).then_some(r.mesh)
    })
}

/// A mesh with a thin triangle of a kind of [`Thin`], of thickness `10^e` for `e` in
/// `log10_delta`, and weights up to half the thin-mesh scale: shrinking goes toward the
/// thickest triangle of the range, the first kind, seed 0 and zero weights.
pub fn thin_triangle_mesh(log10_delta: Range<f64>) -> impl Strategy<Value = LabeledMesh> {
    let (lo, hi) = (log10_delta.start, log10_delta.end);
    (0u64..1000, 0..Thin::ALL.len(), 0.0..1.0f64, 0.0..0.5f64).prop_filter_map("parameters no thin mesh has", move |(seed, kind, thinness, w)| {
        // `thinness` shrinks toward 0, which is the thick end of the range.
        let delta = 10f64.powf(hi - thinness * (hi - lo));
        thin_mesh(seed, Thin::ALL[kind], delta, w).ok()
    })
}
