//! The seam between the optimizer and the triangulation: "given moved labels on the current
//! connectivity, give the regular triangulation of the domain". Two implementations:
//!
//! - [`Retriangulator::Domain`] (the default of every method): the domain is the input mesh's
//!   boundary, whose edges are constraints, and the interior is made locally regular by Lawson
//!   flips ([`super::tri`]). It works on non-convex domains (an L-shape). A trial whose labels
//!   fold a triangle, or whose regular triangulation would hide a vertex, is rejected: the
//!   loops keep the vertex count and never hand an inverted mesh to the energy.
//! - [`Retriangulator::ConvexHull`]: `regular::repair`, the regular triangulation of the
//!   convex hull (hidden vertices allowed, folds untangled). This is \[H\]'s loop as it was.
//!
//! The persistent constrained handle of `regular` replaces `Domain` behind this enum.
//!
//! ```
//! use hotmesh::optimize::Retriangulator;
//! // Move one vertex across an edge; the domain re-triangulation flips back to a regular mesh.
//! let mesh = hotmesh::dec::unit_square_mesh(6, 0.0, 1);
//! let mut labels = mesh.labels.clone();
//! let v = (0..mesh.n_vertices()).find(|&v| !mesh.topology.boundary_vertex_mask()[v]).unwrap();
//! labels.points[v][0] += 0.08;
//! let (regular, what) = Retriangulator::Domain.apply(&mesh, &labels)?;
//! assert!(what.changed && hotmesh::regular::check(&regular).regular);
//! # Ok::<(), hotmesh::optimize::retri::Rejected>(())
//! ```

use super::tri::{FlipMesh, Stuck};
use crate::mesh::{LabeledMesh, Labels};
use crate::regular::{repair, RepairReport};
use serde::Serialize;

/// How a method re-triangulates moved labels (see the module page).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Retriangulator {
    /// Constrained to the input's boundary; flips only; folds and hidden vertices rejected.
    Domain,
    /// `regular::repair` on the convex hull (hidden vertices and untangling allowed).
    ConvexHull,
}

/// What one re-triangulation did.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Retriangulated {
    /// The flips it made.
    pub flips: usize,
    /// Hidden vertices of the result (only `ConvexHull` hides any).
    pub hidden: usize,
    /// Whether the triangles changed.
    pub changed: bool,
    /// The `regular::repair` report (only with `ConvexHull`).
    pub repair: Option<RepairReport>,
}

/// Why a re-triangulation rejected the moved labels.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Rejected {
    /// Flips cannot make the labels regular in the domain (a fold, or a non-convex quadrilateral).
    #[error("the trial labels cannot be triangulated in the domain: {0:?}")]
    Stuck(Stuck),
    /// `regular::repair` failed (its message).
    #[error("regular triangulation: {0}")]
    Regular(String),
}

impl Retriangulator {
    /// The regular triangulation of `labels`, starting from `topology_of`'s connectivity.
    pub fn apply(self, topology_of: &LabeledMesh, labels: &Labels) -> Result<(LabeledMesh, Retriangulated), Rejected> {
        match self {
            Retriangulator::Domain => {
                let mut fm = FlipMesh::from_topology(&topology_of.topology);
                let flips = fm.make_regular(labels, None).map_err(Rejected::Stuck)?;
                let mesh = if flips == 0 {
                    LabeledMesh { topology: topology_of.topology.clone(), labels: labels.clone() }
                } else {
                    fm.to_mesh(labels)
                };
                Ok((mesh, Retriangulated { flips, hidden: 0, changed: flips > 0, repair: None }))
            }
            Retriangulator::ConvexHull => {
                let moved = LabeledMesh { topology: topology_of.topology.clone(), labels: labels.clone() };
                let (r, rep) = repair(&moved).map_err(|e| Rejected::Regular(e.to_string()))?;
                let changed = r.mesh.topology.triangles() != moved.topology.triangles();
                let out = Retriangulated { flips: rep.flips, hidden: r.hidden.len(), changed, repair: Some(rep) };
                Ok((if changed { r.mesh } else { moved }, out))
            }
        }
    }
}
