//! Progress reporting without a terminal library: long computations (sweeps, studies) tell a
//! [`Progress`] handle how far they are, and whoever called them decides how to show it (the
//! CLI draws indicatif bars; tests and library callers leave it silent, the default).
//!
//! The handle is `Sync` and takes `&self`, because sweeps advance it from rayon's threads.
//!
//! ```
//! use hotmesh::progress::{Progress, ProgressSink};
//! use std::sync::{atomic::{AtomicU64, Ordering}, Arc};
//! /// Counts the steps a computation reports.
//! struct Counter(AtomicU64);
//! impl ProgressSink for Counter {
//!     fn advance(&self, steps: u64) {
//!         self.0.fetch_add(steps, Ordering::Relaxed);
//!     }
//! }
//! let counter = Arc::new(Counter(AtomicU64::new(0)));
//! let progress = Progress::to(counter.clone());
//! progress.begin(3, "three steps");
//! (0..3).for_each(|_| progress.advance(1));
//! progress.end();
//! assert_eq!(counter.0.load(Ordering::Relaxed), 3);
//! ```

use std::sync::Arc;

/// Where progress goes. Every method has a default that ignores it.
pub trait ProgressSink: Send + Sync {
    /// A task of `total` steps named `label` begins (it replaces any task still running).
    fn begin(&self, _total: u64, _label: &str) {}
    /// `steps` more steps of the current task are done.
    fn advance(&self, _steps: u64) {}
    /// The current task's label changes (what it is working on now).
    fn relabel(&self, _label: &str) {}
    /// A line to show beside the progress (a failed run inside a study).
    fn note(&self, _line: &str) {}
    /// The current task is finished.
    fn end(&self) {}
}

/// A cheap, cloneable handle on an optional [`ProgressSink`]; [`Progress::silent`] (the
/// default) reports nothing.
#[derive(Clone, Default)]
pub struct Progress(Option<Arc<dyn ProgressSink>>);

impl Progress {
    /// Reports nothing.
    pub fn silent() -> Self {
        Progress(None)
    }

    /// Reports to `sink`.
    pub fn to(sink: Arc<dyn ProgressSink>) -> Self {
        Progress(Some(sink))
    }

    /// Whether anything listens.
    pub fn is_on(&self) -> bool {
        self.0.is_some()
    }

    /// Starts a bar of `total` steps named `label`.
    pub fn begin(&self, total: u64, label: &str) {
        if let Some(s) = &self.0 {
            s.begin(total, label);
        }
    }

    /// Advances the bar by `steps`.
    pub fn advance(&self, steps: u64) {
        if let Some(s) = &self.0 {
            s.advance(steps);
        }
    }

    /// Renames the bar.
    pub fn relabel(&self, label: &str) {
        if let Some(s) = &self.0 {
            s.relabel(label);
        }
    }

    /// Shows `line` through the sink (a silent handle drops it: the library never prints).
    pub fn note(&self, line: &str) {
        if let Some(s) = &self.0 {
            s.note(line);
        }
    }

    /// Ends the bar.
    pub fn end(&self) {
        if let Some(s) = &self.0 {
            s.end();
        }
    }
}

/// Two handles are equal when they report to the same sink (or both to none), so options that
/// hold one can still be compared.
impl PartialEq for Progress {
    fn eq(&self, other: &Self) -> bool {
        match (&self.0, &other.0) {
            (None, None) => true,
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }
}

impl std::fmt::Debug for Progress {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(if self.is_on() { "Progress(on)" } else { "Progress(silent)" })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicU64, Ordering};

    /// Counts what it is told.
    #[derive(Default)]
    struct Count {
        total: AtomicU64,
        done: AtomicU64,
        ended: AtomicU64,
    }

    impl ProgressSink for Count {
        fn begin(&self, total: u64, _label: &str) {
            self.total.store(total, Ordering::SeqCst);
        }
        fn advance(&self, steps: u64) {
            self.done.fetch_add(steps, Ordering::SeqCst);
        }
        fn end(&self) {
            self.ended.fetch_add(1, Ordering::SeqCst);
        }
    }

    #[test]
    fn a_handle_forwards_to_its_sink_and_silent_drops_everything() {
        let count = Arc::new(Count::default());
        let p = Progress::to(count.clone());
        assert!(p.is_on() && !Progress::silent().is_on());
        p.begin(5, "five");
        (0..5).for_each(|_| p.clone().advance(1));
        p.end();
        assert_eq!(count.total.load(Ordering::SeqCst), 5);
        assert_eq!(count.done.load(Ordering::SeqCst), 5);
        assert_eq!(count.ended.load(Ordering::SeqCst), 1);
        Progress::silent().advance(1);
    }
}
