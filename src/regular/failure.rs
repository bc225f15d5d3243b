//! Why a triangulation could not be imported, repaired or built: one typed reason per way it
//! can fail. [`super::repair`] turns these into a rebuild (and names the reason);
//! [`super::Handle`] returns them, leaving the handle as it was.

use super::cdt::CdtError;

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RepairFailure {
    #[error("the mesh has no triangles")]
    Empty,
    #[error("triangles {0} and {1} overlap (inconsistent orientation)")]
    Overlap(usize, usize),
    #[error("the boundary is not usable: {0}")]
    Boundary(&'static str),
    #[error("an inverted triangle with vertices {0:?} could not be untangled")]
    Untangle(Vec<usize>),
    #[error("flip budget exceeded")]
    FlipBudget,
    #[error("{0} non-regular edges cannot be flipped")]
    Unflippable(usize),
    #[error("the boundary does not wind once around the mesh")]
    Winding,
    #[error("vertex {vertex} left the domain")]
    OutsideDomain { vertex: usize },
    #[error("moving boundary vertex {vertex} makes the boundary cross itself")]
    BoundaryCrossing { vertex: usize },
    #[error("vertex {vertex} could not be inserted: its conflict region is not star-shaped")]
    Insertion { vertex: usize },
    #[error("vertex {vertex}: {what} is not finite ({value})")]
    NotFinite { vertex: usize, what: &'static str, value: f64 },
    #[error("{got} {what} for {expected} vertices")]
    Count { what: &'static str, got: usize, expected: usize },
    #[error("vertex {vertex} does not exist ({n} vertices)")]
    NoSuchVertex { vertex: usize, n: usize },
    #[error(transparent)]
    Cdt(#[from] CdtError),

}

impl RepairFailure {
    /// For a triangle's vertex list that may hold the infinite vertex: only the finite ones.
    pub(crate) fn untangle(v: [super::tds::VertexHandle; 3]) -> Self {
        RepairFailure::Untangle(v.iter().filter(|&&x| x != super::tds::INF).map(|x| x.ix()).collect())
    }
}
