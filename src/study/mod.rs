//! Studies: \[M\]'s claims and figures recomputed (`paper`), and the reference program's
//! experiments as bundled specs (`experiment`).

pub mod claims;
pub mod error;
pub mod experiments;
pub mod paper;

pub use experiments::{list_experiments, load_experiment, run_experiment, ExperimentOutcome, ExperimentSpec, Setup};
pub use error::StudyError;
pub use paper::{run_paper, ClaimOutcome, PaperOptions, PaperReport};
