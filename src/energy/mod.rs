//! HOT-type energies: one generic evaluation path for every star, family, boundary policy and
//! normalization ([SPEC §3](crate::docs::spec)).
//!
//! ```
//! use hotmesh::energy::{energy, evaluate, EnergySpec, Normalization, Precision, Star};
//! use hotmesh::scalar::{Exact, Scalar};
//!
//! let mesh = hotmesh::testmeshes::fig51();
//! // ★2-HOT-bar: the formula family, normalized by the squared area.
//! let spec = EnergySpec::formula(Star::Star2).normalized(Normalization::Area2);
//! let exact: Exact = energy(&mesh, &spec)?;
//! let f64_run = evaluate(&mesh, &spec, Precision::F64)?;
//! assert!((f64_run.value - exact.to_f64()).abs() <= f64_run.error_bound);
//! # Ok::<(), hotmesh::energy::EnergyError>(())
//! ```

mod assemble;
mod bounded;
mod breakdown;
mod filter;
mod precision;
mod sb;
mod spec;
mod terms;

pub use assemble::{
    apply_sign, edge_factor, energies, energy, energy_par, totals_with, triangle_energy, triangle_inputs, EnergyError, HeightCache,
    MovedVertex, VertexLabels,
};
// The chunk size is how the crate's passes share one deterministic order, not an interface.
pub(crate) use assemble::CHUNK;
pub use bounded::{Bounded, BoundedParts, Rounding, Vouching};
pub use breakdown::{breakdown, breakdown_with, Breakdown};
pub use precision::{
    evaluate, evaluate_with, AtFloatPrecision, AtPrecision, Evaluated, Parts, Precision, Unvouched, rounded_up, AUTO_TARGET, MPFR_BITS,
    VOUCH_TARGET,
};
pub use sb::sb_energy;
pub use spec::{BoundaryPolicy, EnergySpec, Family, Normalization, SbSpec, Star};
pub use terms::{EdgeMoments, LocalTerms};
