//! The corpus of bad files in `tests/data/bad/`: each must make `load` return an error (never
//! panic) whose message starts with `file:line: ` and names the fault. `MANIFEST.txt` lists,
//! per case: the path to load (a file, or a reference-format prefix), the file the message must
//! name, the line, and a keyword of the message.

use hotmesh::io::{load, IoError, LoadOptions};
use std::path::{Path, PathBuf};

fn bad_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/bad")
}

struct Case {
    load: String,
    file: String,
    line: usize,
    keyword: String,
}

fn manifest() -> Vec<Case> {
    let text = std::fs::read_to_string(bad_dir().join("MANIFEST.txt")).unwrap();
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| {
            let mut it = l.splitn(4, char::is_whitespace).filter(|s| !s.is_empty());
            let mut next = || {
                it.next()
                    .unwrap_or_else(|| panic!("bad manifest line {l:?}"))
                    .trim()
                    .to_string()
            };
            let load = next();
            let file = next();
            let line = next().parse().unwrap();
            let keyword = next();
            Case {
                load,
                file,
                line,
                keyword,
            }
        })
        .collect()
}

fn load_bad(name: &str) -> Result<hotmesh::io::Loaded, IoError> {
    let path = bad_dir().join(name);
    std::panic::catch_unwind(|| load(&path, &LoadOptions::default()))
        .unwrap_or_else(|_| panic!("{name}: load panicked"))
}

#[test]
fn every_bad_file_is_an_error_naming_file_and_line() {
    let cases = manifest();
    assert!(cases.len() >= 25, "the corpus has {} cases", cases.len());
    let mut failures = Vec::new();
    for c in &cases {
        match load_bad(&c.load) {
            Ok(_) => failures.push(format!("{}: loaded without error", c.load)),
            Err(e) => {
                let msg = e.to_string();
                let want = format!("{}:{}: ", c.file, c.line);
                let path = e.path().to_string_lossy().to_string();
                if !path.ends_with(&c.file) || !msg.contains(&want) || e.line() != Some(c.line) {
                    failures.push(format!("{}: expected {want:?} in {msg:?}", c.load));
                } else if !msg.to_lowercase().contains(&c.keyword.to_lowercase()) {
                    failures.push(format!(
                        "{}: expected keyword {:?} in {msg:?}",
                        c.load, c.keyword
                    ));
                } else if !msg.starts_with(&path) {
                    failures.push(format!(
                        "{}: message does not start with the path: {msg:?}",
                        c.load
                    ));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_file_in_the_corpus_is_in_the_manifest() {
    let cases = manifest();
    for entry in std::fs::read_dir(bad_dir()).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().to_string();
        if name == "MANIFEST.txt" {
            continue;
        }
        let stem = name.split(['.']).next().unwrap();
        let covered = cases.iter().any(|c| {
            let load_stem = c.load.split('.').next().unwrap();
            stem == load_stem
                || stem
                    .strip_prefix(load_stem)
                    .is_some_and(|r| r.starts_with('_'))
        });
        assert!(covered, "{name} is not exercised by MANIFEST.txt");
    }
}

#[test]
fn missing_file_is_an_error_naming_it() {
    let e = load(bad_dir().join("no_such_file.json"), &LoadOptions::default()).unwrap_err();
    assert!(matches!(e, IoError::Io { .. }));
    assert!(e.to_string().contains("no_such_file.json"), "{e}");
    let e = load(
        bad_dir().join("no_such_prefix_points.txt"),
        &LoadOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("no_such_prefix_points.txt"), "{e}");
    let e = load(bad_dir().join("what.xyz"), &LoadOptions::default()).unwrap_err();
    assert!(matches!(e, IoError::UnknownFormat { .. }), "{e}");
}

/// Prints every case's message: `cargo test --test suite io_errors:: -- --ignored --nocapture`.
#[test]
#[ignore]
fn print_messages() {
    for c in manifest() {
        match load_bad(&c.load) {
            Ok(_) => println!("{}: OK?!", c.load),
            Err(e) => println!("{}\n    {e}", c.load),
        }
    }
}

/// Every truncation and many one-byte mutations of every corpus file: `load` returns, never
/// panics.
#[test]
fn mutated_corpus_never_panics() {
    let cases = manifest();
    let names: Vec<String> = std::fs::read_dir(bad_dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    let dir = tempfile::tempdir().unwrap();
    let mut loads = 0;
    for c in &cases {
        let stem = c.load.split('.').next().unwrap();
        let group: Vec<&String> = names
            .iter()
            .filter(|n| {
                n.split('.').next() == Some(stem)
                    || n.strip_prefix(stem).is_some_and(|r| r.starts_with('_'))
            })
            .collect();
        for g in &group {
            std::fs::copy(bad_dir().join(g), dir.path().join(g)).unwrap();
        }
        for target in &group {
            let original = std::fs::read(bad_dir().join(target)).unwrap();
            let mut variants: Vec<Vec<u8>> = (0..original.len())
                .map(|k| original[..k].to_vec())
                .collect();
            for k in 0..original.len() {
                for b in [b'-', 0xff] {
                    let mut v = original.clone();
                    v[k] = b;
                    variants.push(v);
                }
            }
            for v in variants {
                std::fs::write(dir.path().join(target), &v).unwrap();
                let path = dir.path().join(&c.load);
                let r =
                    std::panic::catch_unwind(|| load(&path, &LoadOptions::default()).map(|_| ()));
                assert!(
                    r.is_ok(),
                    "{}: load panicked on {:?}",
                    target,
                    String::from_utf8_lossy(&v)
                );
                loads += 1;
            }
            std::fs::copy(bad_dir().join(target), dir.path().join(target)).unwrap();
        }
    }
    assert!(loads > 1000);
}
