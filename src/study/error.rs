//! Why a study (`paper`, an experiment) stopped: the library's own error types, each step
//! optionally named by a [`Context`] line, so the CLI can print the chain
//! ("writing c6_witness.json: No space left on device") without the library depending on anyhow.
//!
//! ```
//! use hotmesh::study::{load_experiment, StudyError};
//! // An experiment that is neither bundled nor a file is a typed error naming what was asked.
//! let err: StudyError = load_experiment("no-such-experiment").unwrap_err();
//! assert!(err.to_string().contains("no-such-experiment"));
//! ```

use std::error::Error;

/// A study's failure.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StudyError {
    /// A step, named, and why it failed (printed as the chain `what: why`).
    #[error("{what}")]
    Step {
        /// The step.
        what: String,
        /// Why it failed.
        #[source]
        source: Box<StudyError>,
    },
    /// An experiment spec that names what its mesh does not have, or a name that is a path.
    #[error("{0}")]
    Spec(String),
    /// An experiment name that is neither bundled nor a file.
    #[error("no experiment named {name:?} (and no such file); bundled: {}", bundled.join(", "))]
    UnknownExperiment {
        /// The name given.
        name: String,
        /// The bundled experiments' names.
        bundled: Vec<String>,
    },
    /// Reading or writing a study's files.
    #[error(transparent)]
    Io(#[from] std::io::Error),
    /// A mesh file.
    #[error(transparent)]
    Input(#[from] crate::io::IoError),
    /// A JSON spec or report.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// A mesh built from arrays.
    #[error(transparent)]
    Mesh(#[from] crate::mesh::MeshError),
    /// An energy evaluation.
    #[error(transparent)]
    Energy(#[from] crate::energy::EnergyError),
    /// A sweep or barrier analysis.
    #[error(transparent)]
    Landscape(#[from] crate::landscape::LandscapeError),
    /// A picture.
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
}

impl StudyError {
    /// Every error in the chain, this one first (for callers that look for a cause).
    pub fn chain(&self) -> impl Iterator<Item = &(dyn Error + 'static)> {
        std::iter::successors(Some(self as &(dyn Error + 'static)), |e| (*e).source())
    }
}

/// The studies' result type.
pub type Result<T, E = StudyError> = std::result::Result<T, E>;

/// Names the step that failed (the studies' counterpart of anyhow's `Context`).
pub trait Context<T> {
    /// The error, as the step `what` that failed.
    fn context(self, what: &str) -> Result<T>;
    /// [`Context::context`] with the name computed only on failure.
    fn with_context(self, what: impl FnOnce() -> String) -> Result<T>;
}

impl<T, E: Into<StudyError>> Context<T> for std::result::Result<T, E> {
    fn context(self, what: &str) -> Result<T> {
        self.with_context(|| what.to_string())
    }

    fn with_context(self, what: impl FnOnce() -> String) -> Result<T> {
        self.map_err(|e| StudyError::Step { what: what(), source: Box::new(e.into()) })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_named_step_keeps_its_cause_in_the_chain() {
        let io: std::result::Result<(), std::io::Error> = Err(std::io::Error::new(std::io::ErrorKind::NotFound, "gone"));
        let e = io.context("reading x.json").unwrap_err();
        let lines: Vec<String> = e.chain().map(|c| c.to_string()).collect();
        assert_eq!(lines, ["reading x.json", "gone"]);
    }
}
