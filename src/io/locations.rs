//! Where each triangle and vertex of a file was read, kept as runs: a file's items mostly sit
//! one per line, or all on one line, or one block to a section, so a million triangles take a
//! few runs instead of a million 16-byte entries (16 MB of fresh memory, a page fault per
//! 4 KiB of it, for messages that are almost never printed).

use std::path::PathBuf;

/// Where something was read: an index into the files read and a 1-based line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub(crate) struct Loc {
    pub file: usize,
    pub line: usize,
}

/// Items `first..` of one file, item `first + i` at line `line + i * step`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Run {
    first: usize,
    file: usize,
    line: usize,
    step: usize,
}

/// The [`Loc`] of items `0..len`, pushed in order, stored as runs of evenly spaced lines.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct LocRuns {
    runs: Vec<Run>,
    len: usize,
}

impl LocRuns {
    /// The next item's location.
    pub fn push(&mut self, loc: Loc) {
        let i = self.len;
        self.len += 1;
        if let Some(run) = self.runs.last_mut() {
            let k = i - run.first;
            if run.file == loc.file {
                if k == 1 && loc.line >= run.line {
                    run.step = loc.line - run.line;
                    return;
                }
                if k > 1 && run.line + k * run.step == loc.line {
                    return;
                }
            }
        }
        self.runs.push(Run { first: i, file: loc.file, line: loc.line, step: 0 });
    }

    /// Item `i`'s location.
    pub fn get(&self, i: usize) -> Option<Loc> {
        if i >= self.len {
            return None;
        }
        let run = self.runs[self.runs.partition_point(|r| r.first <= i) - 1];
        Some(Loc { file: run.file, line: run.line + (i - run.first) * run.step })
    }

    /// Item `i`'s location, or line 1 of file 0 where it is not known.
    pub fn at(&self, i: usize) -> Loc {
        self.get(i).unwrap_or_default()
    }

    /// The number of items.
    #[cfg(test)]
    pub fn len(&self) -> usize {
        self.len
    }
}

/// The file and line of every triangle and vertex of a [`super::Loaded`] mesh.
#[derive(Clone, Debug, Default)]
pub struct Locations {
    pub(crate) files: Vec<PathBuf>,
    pub(crate) triangles: LocRuns,
    pub(crate) vertices: LocRuns,
}

impl Locations {
    fn at(&self, loc: Option<Loc>) -> Option<String> {
        let l = loc?;
        Some(format!("{}:{}", self.files.get(l.file)?.display(), l.line))
    }
    /// `path:line` of triangle `t` (0-based, in load order).
    pub fn triangle(&self, t: usize) -> Option<String> {
        self.at(self.triangles.get(t))
    }
    /// `path:line` of vertex `v`.
    pub fn vertex(&self, v: usize) -> Option<String> {
        self.at(self.vertices.get(v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    proptest::proptest! {
        /// Any sequence of locations reads back as pushed, however it splits into runs.
        #[test]
        fn runs_read_back_what_was_pushed(locs in proptest::collection::vec((0usize..2, 1usize..6), 0..40)) {
            let mut runs = LocRuns::default();
            // Lines mostly increasing, as files are read: each one a small step from the last.
            let mut line = 1;
            let locs: Vec<Loc> = locs.into_iter().map(|(file, step)| { line += step % 3; Loc { file, line: if step == 5 { 1 } else { line } } }).collect();
            for &l in &locs {
                runs.push(l);
            }
            proptest::prop_assert_eq!(runs.len(), locs.len());
            for (i, &l) in locs.iter().enumerate() {
                proptest::prop_assert_eq!(runs.get(i), Some(l));
            }
            proptest::prop_assert_eq!(runs.get(locs.len()), None);
        }
    }

    #[test]
    fn one_item_per_line_is_one_run() {
        let mut runs = LocRuns::default();
        for i in 0..1000 {
            runs.push(Loc { file: 1, line: 7 + i });
        }
        assert_eq!(runs.runs.len(), 1);
        assert_eq!(runs.get(999), Some(Loc { file: 1, line: 1006 }));
    }
}
