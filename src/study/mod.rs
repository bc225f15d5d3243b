//! Studies: \[M\]'s claims and figures recomputed (`paper`), and the reference program's
//! experiments as bundled specs (`experiment`).

pub mod barrier_search;
pub mod c14_runs;
pub mod claims;
pub mod error;
pub mod experiments;
pub mod optimize_compare;
pub mod paper;
pub mod producers;
pub mod q4;
pub mod q4_square;
pub mod refinement;
pub mod retriangulation;
pub mod transport;

pub use experiments::{list_experiments, load_experiment, run_experiment, ExperimentOutcome, ExperimentSpec, Setup};
pub use error::StudyError;
pub use c14_runs::{run_c14_study, C14Report, C14StudyOptions};
pub use paper::{run_paper, ClaimOutcome, PaperOptions, PaperReport};
pub use q4_square::{run_q4_study, Q4Mesh, Q4Options, Q4Report, Q4Row, Q4Variant};
pub use refinement::{judge, refinement_study, LevelRow, Producer, RefinementOptions, RefinementReport, WeightUse};
