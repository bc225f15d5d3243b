//! The library's progress reports ([`hotmesh::progress`]) drawn as indicatif bars on stderr,
//! only when stderr is a terminal (pipes and test runs stay clean).

use hotmesh::progress::{Progress, ProgressSink};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::sync::{Arc, Mutex};

/// One bar at a time: each task the library begins replaces the previous bar.
#[derive(Default)]
struct Bars(Mutex<Option<ProgressBar>>);

impl Bars {
    fn with(&self, f: impl FnOnce(&ProgressBar)) {
        if let Some(bar) = self.0.lock().unwrap_or_else(|p| p.into_inner()).as_ref() {
            f(bar);
        }
    }
}

impl ProgressSink for Bars {
    fn begin(&self, total: u64, label: &str) {
        let bar = ProgressBar::new(total);
        bar.set_style(
            ProgressStyle::with_template("{prefix} [{bar:40}] {pos}/{len} {msg} ({eta})").unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        bar.set_prefix(label.to_string());
        if let Some(old) = self.0.lock().unwrap_or_else(|p| p.into_inner()).replace(bar) {
            old.finish_and_clear();
        }
    }
    fn advance(&self, steps: u64) {
        self.with(|b| b.inc(steps));
    }
    fn relabel(&self, label: &str) {
        self.with(|b| b.set_message(label.to_string()));
    }
    fn note(&self, line: &str) {
        let mut shown = false;
        self.with(|b| {
            b.println(line);
            shown = true;
        });
        if !shown {
            eprintln!("{line}");
        }
    }
    fn end(&self) {
        if let Some(bar) = self.0.lock().unwrap_or_else(|p| p.into_inner()).take() {
            bar.finish_and_clear();
        }
    }
}

/// Bars on a terminal, silence elsewhere.
pub fn terminal() -> Progress {
    if std::io::stderr().is_terminal() {
        Progress::to(Arc::new(Bars::default()))
    } else {
        Progress::silent()
    }
}
