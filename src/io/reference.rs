//! The reference program's three-file text format: `PREFIX_points.txt` (`x y` per line),
//! `PREFIX_weights.txt` (one weight per line) and `PREFIX_triangles.txt` (`i j k`, 1-based).
//! Whitespace is irregular and the last line may lack its newline.

use super::text::{At, Lines};
use super::{read_file, IndexBase, Indices, IoError, Loc, ParseErrorKind, RawMesh};
use std::path::{Path, PathBuf};

const SUFFIXES: [&str; 3] = ["_points.txt", "_weights.txt", "_triangles.txt"];

fn with_suffix(prefix: &Path, suffix: &str) -> PathBuf {
    let mut s = prefix.as_os_str().to_os_string();
    s.push(suffix);
    PathBuf::from(s)
}

/// The prefix a path names: `X_points.txt` (or `_weights`, `_triangles`) gives `X`; a path with
/// no such suffix is a prefix when `PREFIX_points.txt` exists.
pub(crate) fn prefix_of(path: &Path) -> Option<PathBuf> {
    let s = path.to_str()?;
    for suf in SUFFIXES {
        if let Some(p) = s.strip_suffix(suf) {
            return Some(PathBuf::from(p));
        }
    }
    if with_suffix(path, SUFFIXES[0]).is_file() {
        return Some(path.to_path_buf());
    }
    None
}

pub(crate) fn read(path: &Path) -> Result<RawMesh, IoError> {
    let prefix = prefix_of(path).unwrap_or_else(|| path.to_path_buf());
    let points_path = with_suffix(&prefix, SUFFIXES[0]);
    let weights_path = with_suffix(&prefix, SUFFIXES[1]);
    let tris_path = with_suffix(&prefix, SUFFIXES[2]);
    let mut raw = RawMesh::new(
        vec![points_path.clone(), weights_path.clone(), tris_path.clone()],
        Indices::Base(IndexBase::One),
    );
    raw.source = format!(
        "reference format: {}_{{points,weights,triangles}}.txt",
        prefix.display()
    );

    let text = read_file(&points_path)?;
    for line in Lines::new(&points_path, &text, None) {
        let at = At {
            path: &points_path,
            line: line.no,
        };
        let x = at.f64(line.tokens.first().copied(), "the x coordinate")?;
        let y = at.f64(line.tokens.get(1).copied(), "the y coordinate")?;
        at.no_more(&line.tokens, 2, "two coordinates \"x y\"")?;
        raw.points.push([x, y]);
        raw.point_locs.push(Loc {
            file: 0,
            line: line.no,
        });
    }

    if weights_path.exists() {
        let text = read_file(&weights_path)?;
        let lines = Lines::new(&weights_path, &text, None);
        let end = lines.end_line;
        let mut weights = Vec::new();
        let mut first_extra = None;
        for line in lines {
            let at = At {
                path: &weights_path,
                line: line.no,
            };
            let w = at.f64(line.tokens.first().copied(), "the weight")?;
            at.no_more(&line.tokens, 1, "one weight per line")?;
            if weights.len() == raw.points.len() && first_extra.is_none() {
                first_extra = Some(line.no);
            }
            weights.push(w);
        }
        if weights.len() != raw.points.len() {
            let line = first_extra.unwrap_or(end);
            return Err(At {
                path: &weights_path,
                line,
            }
            .err(ParseErrorKind::WeightCount {
                got: weights.len(),
                expected: raw.points.len(),
                points_file: points_path.display().to_string(),
            }));
        }
        raw.weights = Some(weights);
    } else {
        raw.warnings.push(format!(
            "{}: not found; all weights are zero",
            weights_path.display()
        ));
    }

    let text = read_file(&tris_path)?;
    for line in Lines::new(&tris_path, &text, None) {
        let at = At {
            path: &tris_path,
            line: line.no,
        };
        let mut t = [0i64; 3];
        for (k, slot) in t.iter_mut().enumerate() {
            *slot = at.int(line.tokens.get(k).copied(), "a 1-based vertex index")?;
        }
        at.no_more(&line.tokens, 3, "three vertex indices \"i j k\"")?;
        raw.push_triangle(
            t,
            Loc {
                file: 2,
                line: line.no,
            },
        );
    }
    Ok(raw)
}
