//! Restoring regularity of a whole mesh after vertices moved: flips where flips suffice, a
//! rebuild otherwise. (A [`super::Handle`] keeps the adjacency between moves instead.)
//!
//! 1. **Import** the mesh into the adjacency structure (infinite triangles on its boundary).
//!    It must be a disk: one boundary cycle, consistently oriented. Triangles that moved
//!    clockwise or flat are marked *inverted*.
//! 2. **Untangle** (only if some triangle is inverted): flip the longest edge of an inverted
//!    triangle when both new triangles are counter-clockwise (on the hull, the folded apex
//!    becomes a hull vertex); where that stalls, take a vertex of the inverted triangle out
//!    (delete its star, ear-clip the link polygon with exact orientation) and re-insert it at
//!    the end.
//! 3. **Flip** every edge that the exact, perturbed power test finds non-regular: a 2-2 flip
//!    when its quadrilateral is convex, a 3-1 flip when the reflex vertex has degree 3 and is
//!    above its neighbours' plane (it becomes hidden). Hull vertices are handled by the same
//!    flips through the infinite triangles. Edges that cannot be flipped yet are retried
//!    while progress is made.
//! 4. **Re-insert** the vertices taken out in step 2 and the previously hidden vertices (they
//!    may have become visible), by the same Bowyer–Watson insertion as `build`.
//! 5. The result is accepted only when no inverted triangle remains, every edge is regular
//!    and the hull cycle winds exactly once (so nothing overlaps). Anything else (a non-disk
//!    mesh, a fold that untangling cannot resolve, an unflippable configuration, a collinear
//!    hull vertex that should be hidden) leads to a rebuild, and the report says why.
//!
//! The perturbed regular triangulation is unique, so both paths give exactly the result of
//! [`super::build`] on the moved points. Cost: one filtered power test per edge plus the
//! flips, i.e. linear with a small constant, when few edges changed.

use super::import::{import, spatially_sorted};
use super::tds::{VertexHandle, NIL};
use super::{build, mesh_from_tds, validate, RegularError, RegularTriangulation};
use crate::mesh::LabeledMesh;

/// Which path [`repair`] took.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RepairMethod {
    /// The mesh was already regular; its topology is shared, not copied.
    Unchanged,
    /// Flips (and re-insertion of hidden points) sufficed.
    Flips,
    /// Rebuilt from scratch; `reason` says why.
    Rebuild,
}

/// What a repair did, and how.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct RepairReport {
    /// Flips, or a rebuild.
    pub method: RepairMethod,
    /// 2-2 flips done (0 for a rebuild).
    pub flips: usize,
    /// Vertices removed by 3-1 flips (they became hidden).
    pub removed: usize,
    /// Previously hidden vertices that became visible and were inserted.
    pub inserted: usize,
    /// Triangles the import found inverted (folded by the move); non-zero means the untangle
    /// step ran (with `Flips`: it succeeded, without a rebuild).
    pub inverted_on_import: usize,
    /// Of the 2-2 flips, those the untangle step made; and the vertices it took out and put
    /// back.
    pub untangle_flips: usize,
    /// See `untangle_flips`.
    pub untangle_reinserted: usize,
    /// Why flips did not suffice, for a rebuild.
    pub reason: Option<String>,
}

impl RepairReport {
    /// Nothing done (the fields a path fills in start here).
    fn none() -> Self {
        RepairReport { method: RepairMethod::Unchanged, flips: 0, removed: 0, inserted: 0, inverted_on_import: 0, untangle_flips: 0, untangle_reinserted: 0, reason: None }
    }
}

/// Restores regularity of `mesh` (typically: a regular triangulation whose vertices moved a
/// little). Cheap when few edges changed: one filtered test per edge plus the flips.
pub fn repair(mesh: &LabeledMesh) -> Result<(RegularTriangulation, RepairReport), RegularError> {
    let points = &mesh.labels.points;
    let weights = &mesh.labels.weights;
    validate(points, weights)?;
    let rebuild = |reason: super::RepairFailure| -> Result<(RegularTriangulation, RepairReport), RegularError> {
        let r = build(points, weights)?;
        let reason = Some(reason.to_string());
        Ok((r, RepairReport { method: RepairMethod::Rebuild, reason, ..RepairReport::none() }))
    };
    let mut tds = match import(mesh, false) {
        Ok(t) => t,
        Err(e) => return rebuild(e),
    };
    let inverted_on_import = tds.bad.iter().filter(|&&b| b).count();
    let previously_hidden: Vec<VertexHandle> = (0..tds.pts.len()).filter(|&v| tds.vt[v] == NIL).map(VertexHandle::new).collect();
    let (mut untangle_flips, mut pending) = (0, Vec::new());
    if tds.bad.iter().any(|&b| b) {
        match tds.untangle() {
            Ok((f, p)) => (untangle_flips, pending) = (f, p),
            Err(e) => return rebuild(e),
        }
    }
    let (flips, removed) = match tds.flip_all(None) {
        Ok((f, r)) => (f + untangle_flips, r),
        Err(e) => return rebuild(e),
    };
    // Vertices taken out while untangling go back in like hidden ones (they may stay hidden).
    // Both lists are inserted in spatial order, so each walk is short.
    for v in spatially_sorted(&tds, &pending) {
        tds.insert(v);
    }
    let mut inserted = 0;
    for v in spatially_sorted(&tds, &previously_hidden) {
        if tds.insert(v) {
            inserted += 1;
        }
    }
    if flips == 0 && removed == 0 && inserted == 0 && pending.is_empty() {
        let hidden = previously_hidden.iter().map(|v| v.ix()).collect();
        return Ok((
            RegularTriangulation { mesh: mesh.clone(), hidden },
            RepairReport { method: RepairMethod::Unchanged, ..RepairReport::none() },
        ));
    }
    let r = mesh_from_tds(&tds, points, weights)?;
    let untangle_reinserted = pending.len();
    let report = RepairReport { method: RepairMethod::Flips, flips, removed, inserted, inverted_on_import, untangle_flips, untangle_reinserted, reason: None };
    Ok((r, report))
}
