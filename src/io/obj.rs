//! Wavefront OBJ: `v x y [z [w]]` and `f a b c ...` (1-based; negative indices count back from
//! the last vertex; `a/b/c` references use their first part). z is dropped (one notice with the
//! largest |z| when it is not zero). Polygons with more
//! than three vertices are fan-triangulated with a notice. Other statements are ignored.

use super::text::{At, Lines};
use super::{decode_text, Indices, IoError, Loc, ParseErrorKind, RawMesh};
use std::collections::BTreeMap;
use std::path::Path;

/// Parses the bytes of one file (`path` names it in messages).
pub(crate) fn parse(path: &Path, bytes: &[u8]) -> Result<RawMesh, IoError> {
    let text = decode_text(path, bytes)?;
    let mut raw = RawMesh::new(vec![path.to_path_buf()], Indices::Resolved);
    raw.source = format!("OBJ: {}", path.display());
    let mut fanned = 0usize;
    let mut first_fan = 0usize;
    let mut ignored: BTreeMap<String, (usize, usize)> = BTreeMap::new();
    for line in Lines::new(path, text, Some('#')) {
        let at = At {
            path,
            line: line.no,
        };
        match line.tokens[0] {
            "v" => {
                let x = at.f64(line.tokens.get(1).copied(), "the x coordinate")?;
                let y = at.f64(line.tokens.get(2).copied(), "the y coordinate")?;
                for k in 3..line.tokens.len().min(5) {
                    let c = at.f64(line.tokens.get(k).copied(), "a coordinate")?;
                    if k == 3 {
                        raw.note_z(c, line.no);
                    }
                }
                at.no_more(&line.tokens, 5, "\"v x y [z [w]]\"")?;
                raw.points.push([x, y]);
                raw.point_locs.push(Loc {
                    file: 0,
                    line: line.no,
                });
            }
            "f" => {
                let n = raw.points.len() as i64;
                let mut written = Vec::new();
                let mut resolved = Vec::new();
                for tok in &line.tokens[1..] {
                    let first = tok.split('/').next().unwrap_or("");
                    let i = at.int(Some(first), "a vertex reference")?;
                    let r = if i > 0 {
                        i - 1
                    } else if i < 0 {
                        n + i
                    } else {
                        return Err(at.err(ParseErrorKind::ZeroIndexInOneBased {
                            hint: "; OBJ vertex references start at 1 (or count back from -1)"
                                .into(),
                        }));
                    };
                    if r < 0 || r >= n {
                        return Err(at.err(ParseErrorKind::IndexOutOfRange {
                            index: i,
                            base: super::IndexBase::One,
                            n_vertices: n as usize,
                            hint: format!("; only {n} vertices are defined before this line"),
                        }));
                    }
                    written.push(i);
                    resolved.push(r);
                }
                if resolved.len() < 3 {
                    return Err(at.malformed(
                        "a face with at least 3 vertices",
                        line.tokens[1..].join(" "),
                    ));
                }
                if resolved.len() > 3 {
                    if fanned == 0 {
                        first_fan = line.no;
                    }
                    fanned += 1;
                }
                for k in 1..resolved.len() - 1 {
                    raw.push_resolved_triangle(
                        [resolved[0], resolved[k], resolved[k + 1]],
                        [written[0], written[k], written[k + 1]],
                        Loc {
                            file: 0,
                            line: line.no,
                        },
                    );
                }
            }
            other => {
                let e = ignored.entry(other.to_string()).or_insert((0, line.no));
                e.0 += 1;
            }
        }
    }
    if fanned > 0 {
        raw.warnings.push(format!(
            "{}:{first_fan}: {fanned} polygon(s) with more than 3 vertices fan-triangulated",
            path.display()
        ));
    }
    for (kw, (count, line)) in ignored {
        raw.warnings.push(format!(
            "{}:{line}: ignored {count} {kw:?} statement(s)",
            path.display()
        ));
    }
    Ok(raw)
}
