//! hotmesh: HOT-type energies of meshes for Discrete Exterior Calculus, in every precision.
//!
//! The reference for every formula is SPEC.md ([`docs::spec`], with the proofs in [`docs::proofs`]); the command line is the separate `hotmesh-cli`
//! crate (binary `hotmesh`), which only parses, calls this library and prints.
//!
//! # Modules, in the direction data flows
//!
//! `scalar → predicates / geometry → mesh → energy → grad → regular / optimize → landscape /
//! dec → study`, with `io`, `generate` and `testmeshes` feeding meshes in, and `plot` drawing
//! them out. Results move rightwards; nothing here prints or parses arguments (the CLI does).
//!
//! - [`scalar`]: the number types (f64, MPFR, exact rationals, duals, complex step) behind one
//!   [`scalar::Scalar`] trait; every formula is written once, generic over it.
//! - [`predicates`], [`geometry`]: exact orientation and power tests; per-triangle weighted
//!   circumcenters, `d`, `h`, areas, and a vertex's kernel.
//! - [`mesh`]: labeled triangulations (topology plus positions and weights).
//! - [`io`] (files in every supported format, typed errors with `file:line`), [`generate`]
//!   (meshes of real domains), [`testmeshes`] (the paper's examples and seeded random meshes).
//! - [`energy`]: every star × family × boundary policy × normalization, evaluated in one generic
//!   path, with rigorous error bounds ([`energy::evaluate`]).
//! - [`grad`]: gradients and Hessians by seven methods.
//! - [`regular`]: regular (weighted Delaunay) triangulations; [`optimize`]: the \[H\]/\[M\]
//!   optimization loop and the classical smoothers.
//! - [`landscape`]: one vertex swept over grids, lines and approach sequences, kernels and
//!   barriers (\[M\] Thm 6.2).
//! - [`dec`]: weighted Hodge stars, the DEC Laplacian and Poisson solves under refinement.
//! - [`study`]: \[M\]'s claims and figures recomputed, and the bundled experiments; among them
//!   [`study::barrier_search`], the search for \[M\] §7's conjecture, and [`study::transport`],
//!   the independent transport check of claim C3.
//! - `strategies` (feature `proptest`): proptest strategies of meshes, weightings, thin
//!   triangles and energies that shrink, for property suites of one's own.
//! - [`plot`] (SVG/PNG pictures) and [`progress`] (how long computations report how far they
//!   are, silent unless the caller listens).
//!
//! # Cargo features
//!
//! | feature | default | what it adds |
//! |---|---|---|
//! | `plot` | on | [`plot`]'s SVG and PNG pictures (plotters, with an embedded font: no system libraries). Without it the entry points refuse with [`plot::PlotError::NotBuilt`]. |
//! | `solver` | on | DEC's Laplacian and Poisson solves ([`dec::poisson`], [`dec::solver`], on faer's sparse Cholesky) and [`study`], which is built on them. Without it [`dec`] keeps its Hodge stars. |
//! | `proptest` | off | `strategies`: proptest strategies of meshes, regular meshes, weightings, thin triangles and energies that shrink, for one's own property suites; re-exports `proptest`. |
//! | `clap` | off | `clap::ValueEnum` on the enums a command line parses (the `hotmesh` CLI turns it on). |
//!
//! MPFR and exact rationals are always built (rug, with its bundled GMP and MPFR: the first
//! build needs `m4` and takes a few minutes, then it is cached).
//!
//! # Reference documents
//!
//! [`docs::spec`] is SPEC.md, the specification every formula, sign convention and claim comes
//! from; [`docs::proofs`] holds the proofs. The papers are cited as \[M\], \[H\], \[G\] and
//! \[N\], as SPEC does.
//!
//! # Example
//!
//! ★1-HOT of \[M\]'s Figure 5.1 mesh in three precisions, from the same generic code: f64,
//! 256-bit MPFR and exact rationals. The bounded f64 evaluation lies within the error bound it
//! reports of the exact value; evaluated in `Bounded<Mpfr256>`, one result carries the full
//! MPFR value and a rigorous bound on its error:
//!
//! ```
//! use hotmesh::energy::{energy, evaluate, Bounded, EnergySpec, Precision, Star};
//! use hotmesh::scalar::{Exact, Mpfr256, Scalar};
//!
//! let mesh = hotmesh::testmeshes::fig51();
//! let spec = EnergySpec::formula(Star::Star1);
//! let in_f64: f64 = energy(&mesh, &spec)?;
//! let in_mpfr: Mpfr256 = energy(&mesh, &spec)?;
//! let exact: Exact = energy(&mesh, &spec)?;
//! let bounded = evaluate(&mesh, &spec, Precision::F64)?;
//! assert!((bounded.value - exact.to_f64()).abs() <= bounded.error_bound);
//! assert!((in_f64 - exact.to_f64()).abs() <= bounded.error_bound);
//! assert!((in_mpfr.to_f64() - exact.to_f64()).abs() <= 1e-60 * exact.to_f64().abs());
//! let carried: Bounded<Mpfr256> = energy(&mesh, &spec)?;
//! assert_eq!(carried.value, in_mpfr); // the same bits as MPFR alone
//! assert!((carried.value.to_f64() - exact.to_f64()).abs() <= carried.f64_error_bound());
//! println!("{spec}: {in_f64} in f64, {} exactly (f64 within {:.1e})", exact.0, bounded.error_bound);
//! # Ok::<(), hotmesh::energy::EnergyError>(())
//! ```


// Every public item says what it is (the count was driven to zero; now it stays there), and
// every intra-doc link resolves.
#![deny(missing_docs)]
#![deny(rustdoc::broken_intra_doc_links, rustdoc::private_intra_doc_links)]
/// The crates whose types appear in this crate's signatures, re-exported so that a user's code
/// names exactly the versions this crate was built with: `num_dual` (its dual numbers are
/// [`scalar::Scalar`]s), `rug` (behind [`scalar::Mpfr`] and [`scalar::Exact`]) and `rand` (the
/// seeded generators take its `ChaCha8Rng`).
pub use num_dual;
pub use rand;
pub use rug;
/// `nalgebra`: the vectors inside `num_dual`'s `DualSVec64` scalars; `nalgebra_sparse` and `faer` (with the `solver`
/// feature): what [`dec::d0`], [`dec::laplacian`] and [`dec::solver::SpdMatrix`] return;
/// `proptest` (with the `proptest` feature): what `strategies` build.
pub use nalgebra;
#[cfg(feature = "solver")]
pub use faer;
#[cfg(feature = "solver")]
pub use nalgebra_sparse;
#[cfg(feature = "proptest")]
pub use proptest;

mod error;
pub use error::{Error, Failure};

mod avx2;
pub mod dec;
pub mod docs;
pub mod energy;
pub mod fit;
pub mod generate;
pub mod geometry;
pub mod grad;
pub mod io;
pub mod landscape;
pub mod mesh;
pub mod optimize;
pub mod plot;
pub mod predicates;
pub mod progress;
pub mod regular;
pub mod scalar;
#[cfg(feature = "proptest")]
pub mod strategies;
#[cfg(feature = "solver")]
pub mod study;
pub mod testmeshes;
