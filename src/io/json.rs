//! JSON: `{"points": [[x, y], ...], "weights": [...], "triangles": [[i, j, k], ...]}`, 0-based,
//! weights optional (zero when absent). Extra keys are ignored on reading; the writer adds
//! `"point_fields"` and `"cell_fields"` objects when given fields.

use super::{
    fmt_f64, decode_text, write_file, Field, FieldLocation, IndexBase, Indices, IoError, Loc,
    ParseErrorKind, RawMesh,
};
use crate::mesh::LabeledMesh;
use std::path::Path;

#[derive(serde::Deserialize)]
struct JsonMesh {
    points: Vec<Vec<f64>>,
    #[serde(default)]
    weights: Option<Vec<f64>>,
    /// Absent or empty in a point set (`regular`'s input); a mesh load then says "no triangles".
    #[serde(default)]
    triangles: Vec<[i64; 3]>,
}

/// Parses the bytes of one file (`path` names it in messages).
pub(crate) fn parse(path: &Path, bytes: &[u8]) -> Result<RawMesh, IoError> {
    let text = decode_text(path, bytes)?;
    let mut raw = RawMesh::new(vec![path.to_path_buf()], Indices::Base(IndexBase::Zero));
    raw.source = format!("JSON: {}", path.display());
    match super::json_scan::scan(text) {
        // A weight count that does not match is the serde path's to report (it names the line).
        Some(scanned) if scanned.weights.as_ref().is_none_or(|w| w.len() == scanned.points.len()) => {
            Ok(from_scanned(raw, scanned))
        }
        _ => parse_with_serde(raw, path, text),
    }
}

/// The general reader: serde_json's parse, then the checks, with the line of every fault.
fn parse_with_serde(mut raw: RawMesh, path: &Path, text: &str) -> Result<RawMesh, IoError> {
    let at_line = |line: usize| Loc {
        file: 0,
        line: line.max(1),
    };
    let parsed: JsonMesh = serde_json::from_str(text).map_err(|e| {
        let msg = e.to_string();
        // serde_json appends " at line L column C"; the line goes in front instead.
        let msg = msg
            .rsplit_once(" at line ")
            .map_or(msg.as_str(), |(m, _)| m)
            .to_string();
        // An index that is no i64 (2^64, 1.5, -0.5e3) reads as "floating point ..., expected
        // i64": say what an index must be.
        let msg = match msg.strip_suffix(", expected i64") {
            Some(found) => format!("{}: a vertex index must be an integer from 0 to 2^63 - 1", found.replace("invalid type: ", "").replace("invalid value: ", "")),
            None => msg,
        };
        raw.err(at_line(e.line()), ParseErrorKind::Json(msg))
    })?;
    let point_lines = element_lines(text, "points");
    let weight_lines = element_lines(text, "weights");
    let tri_lines = element_lines(text, "triangles");
    let line_of = |lines: &[usize], i: usize| lines.get(i).copied().unwrap_or(1);
    for (i, p) in parsed.points.iter().enumerate() {
        let loc = at_line(line_of(&point_lines, i));
        if p.len() != 2 && p.len() != 3 {
            return Err(raw.err(
                loc,
                ParseErrorKind::Malformed {
                    expected: "a point [x, y] (or [x, y, z], z ignored)".into(),
                    found: format!("an array of {} numbers", p.len()),
                },
            ));
        }
        raw.points.push([p[0], p[1]]);
        raw.point_locs.push(loc);
    }
    if let Some(w) = parsed.weights {
        if w.len() != raw.points.len() {
            let line = weight_lines
                .get(raw.points.len())
                .or(weight_lines.last())
                .copied()
                .unwrap_or(1);
            return Err(raw.err(
                at_line(line),
                ParseErrorKind::WeightCount {
                    got: w.len(),
                    expected: raw.points.len(),
                    points_file: format!("\"points\" in {}", path.display()),
                },
            ));
        }
        raw.weights = Some(w);
    }
    for (i, t) in parsed.triangles.iter().enumerate() {
        raw.push_triangle(*t, at_line(line_of(&tri_lines, i)));
    }
    Ok(raw)
}

/// The fast scan's arrays as a [`RawMesh`] (the scan already gave up on everything the serde
/// path would refuse or report, see `json_scan`).
fn from_scanned(mut raw: RawMesh, s: super::json_scan::Scanned) -> RawMesh {
    raw.point_locs = s.point_lines;
    raw.points = s.points;
    raw.weights = s.weights;
    raw.tri_locs = s.triangle_lines;
    // `written` stays `Stored`: the triangles are as written.
    raw.triangles = s.triangles;
    raw
}

/// The 1-based line where each element of the top-level array `key` starts. A small scanner
/// that understands strings and nesting; it is only used for messages, so on odd input it may
/// return fewer lines (callers then fall back to line 1).
fn element_lines(text: &str, key: &str) -> Vec<usize> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut line = 1;
    let mut depth = 0i32;
    let mut i = 0;
    // State: waiting for the key at depth 1, then for its array, then inside it.
    let mut want_array = false;
    let mut array_depth: Option<i32> = None;
    let mut expect_element = false;
    while i < bytes.len() {
        let b = bytes[i];
        match b {
            b'\n' => line += 1,
            b'"' => {
                let start = i + 1;
                i += 1;
                while i < bytes.len() && bytes[i] != b'"' {
                    if bytes[i] == b'\\' {
                        i += 1;
                    }
                    if i < bytes.len() && bytes[i] == b'\n' {
                        line += 1;
                    }
                    i += 1;
                }
                let s = &text[start..i.min(bytes.len())];
                if depth == 1 && array_depth.is_none() && s == key {
                    want_array = true;
                } else if array_depth == Some(depth) && expect_element {
                    out.push(line);
                    expect_element = false;
                }
            }
            b'[' | b'{' => {
                if array_depth == Some(depth) && expect_element {
                    out.push(line);
                    expect_element = false;
                }
                depth += 1;
                if want_array && b == b'[' && depth == 2 {
                    array_depth = Some(depth);
                    want_array = false;
                    expect_element = true;
                }
            }
            b']' | b'}' => {
                if array_depth == Some(depth) {
                    return out;
                }
                depth -= 1;
            }
            b',' => {
                if array_depth == Some(depth) {
                    expect_element = true;
                }
            }
            b if b.is_ascii_whitespace() || b == b':' => {}
            _ => {
                if array_depth == Some(depth) && expect_element {
                    out.push(line);
                    expect_element = false;
                }
            }
        }
        i += 1;
    }
    out
}

fn array(values: impl Iterator<Item = String>) -> String {
    format!("[{}]", values.collect::<Vec<_>>().join(", "))
}

/// Writes `{"points", "weights", "triangles"}`, one element per line, plus the fields.
pub fn write_json(path: &Path, mesh: &LabeledMesh, fields: &[Field]) -> Result<(), IoError> {
    super::check_fields(path, mesh, fields)?;
    let mut s = String::from("{\n  \"points\": [\n");
    let pts: Vec<String> = mesh
        .labels
        .points
        .iter()
        .map(|p| format!("    [{}, {}]", fmt_json(p[0]), fmt_json(p[1])))
        .collect();
    s += &pts.join(",\n");
    s += "\n  ],\n  \"weights\": [\n";
    let ws: Vec<String> = mesh
        .labels
        .weights
        .iter()
        .map(|&w| format!("    {}", fmt_json(w)))
        .collect();
    s += &ws.join(",\n");
    s += "\n  ],\n  \"triangles\": [\n";
    let ts: Vec<String> = mesh
        .topology
        .triangles()
        .iter()
        .map(|t| format!("    [{}, {}, {}]", t[0], t[1], t[2]))
        .collect();
    s += &ts.join(",\n");
    s += "\n  ]";
    for (loc, key) in [
        (FieldLocation::Point, "point_fields"),
        (FieldLocation::Cell, "cell_fields"),
    ] {
        let fs: Vec<String> = fields
            .iter()
            .filter(|f| f.location == loc)
            .map(|f| {
                format!(
                    "    {}: {}",
                    serde_json::to_string(f.name).unwrap_or_else(|_| "\"?\"".into()),
                    array(f.values.iter().map(|&x| fmt_json(x)))
                )
            })
            .collect();
        if !fs.is_empty() {
            s += &format!(",\n  \"{key}\": {{\n{}\n  }}", fs.join(",\n"));
        }
    }
    s += "\n}\n";
    write_file(path, &s)
}

/// JSON has no NaN or infinity: those become `null` (only fields can hold them).
fn fmt_json(x: f64) -> String {
    if x.is_finite() {
        fmt_f64(x)
    } else {
        "null".into()
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn element_lines_follow_nesting() {
        let t = "{\"a\": [[9]],\n \"points\": [\n [0, 1],\n [2, 3]],\n\"triangles\": [[0,1,2],\n[1,2,3]]}";
        assert_eq!(super::element_lines(t, "points"), vec![3, 4]);
        assert_eq!(super::element_lines(t, "triangles"), vec![5, 6]);
        assert!(super::element_lines(t, "weights").is_empty());
    }
}
