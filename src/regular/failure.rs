//! Why a triangulation could not be imported, repaired or built: one typed reason per way it
//! can fail. [`super::repair`] turns these into a rebuild (and names the reason);
//! [`super::Handle`] returns them, leaving the handle as it was.

use super::cdt::CdtError;

/// Why a triangulation could not be imported, repaired or built (each message names the
/// vertex, triangle or count at fault).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RepairFailure {
    /// The mesh has no triangles.
    #[error("the mesh has no triangles")]
    Empty,
    /// Two triangles (by number) overlap: the orientation is inconsistent.
    #[error("triangles {0} and {1} overlap (inconsistent orientation)")]
    Overlap(usize, usize),
    /// The boundary cannot serve as the domain's (why, in words).
    #[error("the boundary is not usable: {0}")]
    Boundary(&'static str),
    /// An inverted triangle (its vertices) that flips could not untangle.
    #[error("an inverted triangle with vertices {0:?} could not be untangled")]
    Untangle(Vec<usize>),
    /// More flips than the repair's budget (a guard against a bug: flips end on valid input).
    #[error("flip budget exceeded")]
    FlipBudget,
    /// This many non-regular edges have non-convex quadrilaterals.
    #[error("{0} non-regular edges cannot be flipped")]
    Unflippable(usize),
    /// The boundary loop does not wind once around the mesh.
    #[error("the boundary does not wind once around the mesh")]
    Winding,
    /// A moved vertex left the domain.
    #[error("vertex {vertex} left the domain")]
    OutsideDomain {
        /// The vertex.
        vertex: usize,
    },
    /// A moved boundary vertex would make the boundary cross itself.
    #[error("moving boundary vertex {vertex} makes the boundary cross itself")]
    BoundaryCrossing {
        /// The vertex.
        vertex: usize,
    },
    /// A vertex whose insertion region is not star-shaped.
    #[error("vertex {vertex} could not be inserted: its conflict region is not star-shaped")]
    Insertion {
        /// The vertex.
        vertex: usize,
    },
    /// A coordinate or weight that is NaN or infinite.
    #[error("vertex {vertex}: {what} is not finite ({value})")]
    NotFinite {
        /// The vertex.
        vertex: usize,
        /// "a coordinate" or "the weight".
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// A list with the wrong number of entries.
    #[error("{got} {what} for {expected} vertices")]
    Count {
        /// What was counted ("labels", "weights", ...).
        what: &'static str,
        /// Its length.
        got: usize,
        /// The number of vertices.
        expected: usize,
    },
    /// A move names a vertex the triangulation does not have.
    #[error("vertex {vertex} does not exist ({n} vertices)")]
    NoSuchVertex {
        /// The vertex.
        vertex: usize,
        /// The number of vertices.
        n: usize,
    },
    /// The constrained triangulation of the domain failed.
    #[error(transparent)]
    Cdt(#[from] CdtError),
}

impl RepairFailure {
    /// For a triangle's vertex list that may hold the infinite vertex: only the finite ones.
    pub(crate) fn untangle(v: [super::tds::VertexHandle; 3]) -> Self {
        RepairFailure::Untangle(v.iter().filter(|&&x| x != super::tds::INF).map(|x| x.ix()).collect())
    }
}
