//! Studies: \[M\]'s claims and figures recomputed (`paper`), the reference program's
//! experiments as bundled specs (`experiment`), and the measurements of \[M\] §8's open
//! questions.
//!
//! A user needs the entry points, each with its options and its report (the reports' rows are
//! plain data, serializable, and each report renders itself as Markdown):
//!
//! | entry point | what it computes | CLI |
//! |---|---|---|
//! | [`run_paper`] | every claim of [SPEC §4](crate::docs::spec), judged, with its figures | `paper` |
//! | [`claims::all`] | the same claims one by one (`Claim::judge`) | |
//! | [`run_experiment`], [`list_experiments`] | the reference program's experiments | `experiment` |
//! | [`run_c14_study`] | C14 and Questions 1–3 over 40-point optimizer runs | `retriangulation-study --c14` |
//! | [`retriangulation::run_retriangulation_study`] | Questions 1–3 at 1k–10k vertices, every method | `retriangulation-study` |
//! | [`q4::run_q4_refinement`] | Question 4 under refinement: is the DEC error lower on optimized meshes? | `dec-study` |
//! | [`run_q4_study`] | Question 4 on four fixed meshes, ★1-HOT against HOT-bar ★1 | (library only) |
//! | [`refinement_study`] with a [`Producer`] | a known solution under refinement, any mesh producer | `convergence` |
//! | [`optimize_compare::run_compare`] | every method on the study meshes, judged alike | `optimize-study` |
//! | [`barrier_search`] | the search for \[M\] §7's conjecture | |
//! | [`transport`] | the independent check of claim C3 | |
//!
//! The other public items are those reports' parts and the claims' evidence, public so that
//! scripts and the test suite can read every number a report prints.
//!
//! ```
//! use hotmesh::study::claims::{all, Options};
//! // C8: the kernel of [M] Figure 5.1's free vertex, computed exactly.
//! let c8 = all().into_iter().find(|c| c.id() == "C8").expect("registered");
//! let judged = c8.judge(&Options::quick());
//! assert!(judged.verdict.pass, "{:?}", judged.verdict.reasons);
//! ```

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
