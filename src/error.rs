//! One error type for the whole crate: every module's error converts into [`Error`], so a
//! program that calls several modules can `?` them all into one `Result`.
//!
//! ```
//! use hotmesh::energy::{evaluate, EnergySpec, Precision, Star};
//! fn star1_of(path: &str) -> Result<f64, hotmesh::Error> {
//!     let mesh = hotmesh::io::load(path, &Default::default())?.mesh; // an IoError
//!     let e = evaluate(&mesh, &EnergySpec::formula(Star::Star1), Precision::F64)?; // an EnergyError
//!     Ok(e.value)
//! }
//! assert!(matches!(star1_of("no/such/file.json"), Err(hotmesh::Error::Io(_))));
//! ```
//!
//! The module errors stay the precise types their functions return; this enum only gathers
//! them. It is `#[non_exhaustive]`: a new module's error is a new variant, not a breaking change.

/// Any error of the crate, by the module it came from (each variant's message is the module
/// error's own).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Reading or writing a mesh file ([`crate::io`]).
    #[error(transparent)]
    Io(#[from] crate::io::IoError),
    /// Building a mesh from arrays ([`crate::mesh`]).
    #[error(transparent)]
    Mesh(#[from] crate::mesh::MeshError),
    /// Evaluating an energy or a gradient ([`crate::energy`], [`crate::grad`]).
    #[error(transparent)]
    Energy(#[from] crate::energy::EnergyError),
    /// A value the requested precision cannot vouch for ([`crate::energy::evaluate`]).
    #[error(transparent)]
    Unvouched(#[from] crate::energy::Unvouched),
    /// A triangle of zero area where the geometry needs a circumcenter.
    #[error(transparent)]
    ZeroArea(#[from] crate::geometry::ZeroArea),
    /// Building a regular triangulation ([`crate::regular::build`]).
    #[error(transparent)]
    Regular(#[from] crate::regular::RegularError),
    /// Repairing one after moves ([`crate::regular::Handle`]).
    #[error(transparent)]
    Repair(#[from] crate::regular::RepairFailure),
    /// A constrained triangulation ([`crate::regular`]'s constrained builds).
    #[error(transparent)]
    Cdt(#[from] crate::regular::CdtError),
    /// Generating an initial mesh ([`crate::generate`]).
    #[error(transparent)]
    Generate(#[from] crate::generate::GenerateError),
    /// A polygon domain file or outline ([`crate::generate`]).
    #[error(transparent)]
    Polygon(#[from] crate::generate::PolygonError),
    /// Optimizing a mesh ([`crate::optimize`]).
    #[error(transparent)]
    Optimize(#[from] crate::optimize::OptimizeError),
    /// A trial the optimizer's re-triangulation rejected ([`crate::optimize::Retriangulator`]).
    #[error(transparent)]
    Rejected(#[from] crate::optimize::retri::Rejected),
    /// Energy landscapes and barriers ([`crate::landscape`]).
    #[error(transparent)]
    Landscape(#[from] crate::landscape::LandscapeError),
    /// Drawing a picture ([`crate::plot`]).
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
    /// The reference meshes of the tests ([`crate::testmeshes`]).
    #[error(transparent)]
    TestMesh(#[from] crate::testmeshes::TestMeshError),
    /// DEC operators and solves ([`crate::dec`]).
    #[error(transparent)]
    Dec(#[from] crate::dec::DecError),
    /// A sparse solver backend ([`crate::dec`]).
    #[cfg(feature = "solver")]
    #[error(transparent)]
    Backend(#[from] crate::dec::solver::BackendError),
    /// The studies and experiments ([`crate::study`]).
    #[cfg(feature = "solver")]
    #[error(transparent)]
    Study(#[from] crate::study::StudyError),
    /// A failure described by its message alone (the few entry points whose causes are too
    /// varied for a type of their own: [`Failure`]).
    #[error(transparent)]
    Failure(#[from] Failure),
}

/// An error that is its message: what the entry points return whose failures come from many
/// layers at once (a study mesh generated, optimized and checked), already worded for the user.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct Failure(pub String);

impl From<String> for Failure {
    fn from(message: String) -> Self {
        Failure(message)
    }
}

impl From<&str> for Failure {
    fn from(message: &str) -> Self {
        Failure(message.to_string())
    }
}
