//! `proofs/` is true to the code: every test and script a note or the index cites exists, and
//! each claim's status in the index says what its note's status line says.
//!
//! Citations are read from backticked spans: `tests/suite/x.rs::name` names a test function, a
//! following `::other` one more in the same file (or in the last file named alone, `x.rs`); `scripts/x.py` (or a bare `x.py`) a script.
//! Statuses are compared by their verdict words (proved, refuted, false, open, checked): the
//! index row's status cell and the note's `**Status: …**` must use the same set.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The backticked spans of `text`, in order.
fn code_spans(text: &str) -> Vec<&str> {
    text.split('`').skip(1).step_by(2).collect()
}

/// Every `(file, function)` a text cites, and every script.
fn citations(text: &str) -> (Vec<(String, String)>, BTreeSet<String>) {
    let mut tests = Vec::new();
    let mut scripts = BTreeSet::new();
    let mut file: Option<String> = None;
    for span in code_spans(text) {
        if span.starts_with("cargo ") || span.contains(' ') {
            continue;
        }
        if let Some((f, name)) = span.split_once(".rs::") {
            file = Some(format!("{f}.rs"));
            tests.push((format!("{f}.rs"), name.to_string()));
        } else if span.ends_with(".rs") {
            file = Some(span.to_string());
        } else if let Some(name) = span.strip_prefix("::") {
            let f = file.clone().unwrap_or_else(|| panic!("`{span}` follows no cited file"));
            tests.push((f, name.to_string()));
        }
    }
    for word in text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '.' || c == '/')) {
        if let Some(stem) = word.strip_suffix(".py").filter(|s| !s.is_empty() && !s.ends_with('/')) {
            scripts.insert(stem.rsplit('/').next().unwrap_or(stem).to_string());
        }
    }
    (tests, scripts)
}

const VERDICTS: [&str; 5] = ["proved", "refuted", "false", "open", "checked"];

fn verdicts(text: &str) -> BTreeSet<&'static str> {
    let lower = text.to_lowercase();
    VERDICTS.into_iter().filter(|v| lower.split(|c: char| !c.is_alphanumeric()).any(|w| w == *v)).collect()
}

/// The index's claim rows: (claim, status cell, note file or None).
fn index_rows(index: &str) -> Vec<(String, String, Option<String>)> {
    index
        .lines()
        .filter(|l| l.starts_with("| C"))
        .map(|l| {
            let cells: Vec<&str> = l.split('|').map(str::trim).collect();
            let claim = cells[1].split_whitespace().next().unwrap_or_default().to_string();
            let note = cells[3].split_once("](").map(|(_, rest)| rest.trim_end_matches(')').to_string());
            (claim, cells[2].to_string(), note)
        })
        .collect()
}

/// A note's status: the bold span that opens with `**Status:`.
fn note_status(note: &str) -> Option<String> {
    let start = note.find("**Status:")? + "**Status:".len();
    let end = note[start..].find("**")?;
    Some(note[start..start + end].to_string())
}

#[test]
fn every_cited_test_and_script_exists() {
    let dir = root().join("proofs");
    let mut missing = Vec::new();
    let mut cited = 0;
    let mut notes: Vec<PathBuf> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|x| x == "md")).collect();
    notes.sort();
    for note in &notes {
        let text = read(note);
        let (tests, scripts) = citations(&text);
        for (file, name) in tests {
            cited += 1;
            let path = root().join(&file);
            let found = path.exists() && read(&path).contains(&format!("fn {name}("));
            if !found {
                missing.push(format!("{}: {file}::{name}", note.display()));
            }
        }
        for s in scripts {
            if !root().join("scripts").join(format!("{s}.py")).exists() {
                missing.push(format!("{}: scripts/{s}.py", note.display()));
            }
        }
    }
    assert!(cited >= 20, "only {cited} test citations found: is the citation syntax still `file.rs::name`?");
    assert!(missing.is_empty(), "cited but missing:\n{}", missing.join("\n"));
}

#[test]
fn index_statuses_agree_with_the_notes() {
    let index = read(&root().join("proofs/README.md"));
    let rows = index_rows(&index);
    assert!(rows.len() >= 15, "expected a row per claim C1..C15, found {}", rows.len());
    let mut disagreements = Vec::new();
    for (claim, status, note) in &rows {
        let row_verdicts = verdicts(status);
        let Some(note) = note else {
            disagreements.push(format!("{claim}: no note"));
            continue;
        };
        let text = read(&root().join("proofs").join(note));
        let Some(note_line) = note_status(&text) else {
            disagreements.push(format!("{claim}: {note} has no **Status: …** line"));
            continue;
        };
        let note_verdicts = verdicts(&note_line);
        if row_verdicts.is_empty() || row_verdicts != note_verdicts {
            disagreements.push(format!("{claim}: index says {row_verdicts:?}, {note} says {note_verdicts:?}"));
        }
    }
    assert!(disagreements.is_empty(), "{}", disagreements.join("\n"));
}

#[test]
fn the_checks_catch_a_missing_test_and_a_wrong_status() {
    let (tests, _) = citations("see `tests/suite/claims_c8.rs::kernel_of_fig51_is_exact`, `::no_such_test`");
    assert_eq!(tests[1], ("tests/suite/claims_c8.rs".to_string(), "no_such_test".to_string()));
    assert!(!read(&root().join(&tests[1].0)).contains("fn no_such_test("));
    assert_ne!(verdicts("**open** (note to come)"), verdicts("proved (formula family)"));
}
