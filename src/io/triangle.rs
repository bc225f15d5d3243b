//! Shewchuk's Triangle `.node` / `.ele`.
//!
//! `.node`: `n 2 n_attributes n_markers`, then `index x y [attributes] [marker]`.
//! `.ele`: `m nodes_per_triangle(3|6) n_attributes`, then `index a b c [...] [attributes]`.
//! `#` starts a comment. Numbering starts at the first node's index (0 or 1); the `.ele` uses
//! the same base. A node attribute becomes the weight when [`LoadOptions::node_weight_attribute`]
//! says which, or when the file carries this module's `# attributes: weight ...` comment.

use super::text::{At, Lines};
use super::{
    fmt_f64, read_file, write_file, Field, FieldLocation, IndexBase, Indices, IoError, LoadOptions,
    Loc, ParseErrorKind, RawMesh,
};
use crate::mesh::LabeledMesh;
use std::path::{Path, PathBuf};

fn sibling(path: &Path, ext: &str) -> PathBuf {
    path.with_extension(ext)
}

/// Reads `.node` + `.ele`; with `points_only`, a missing `.ele` is no error (`regular` wants
/// the points alone).
pub(crate) fn read(path: &Path, options: &LoadOptions, points_only: bool) -> Result<RawMesh, IoError> {
    let node_path = sibling(path, "node");
    let ele_path = sibling(path, "ele");
    let node_text = read_file(&node_path)?;
    let ele_text = if points_only && !ele_path.exists() { None } else { Some(read_file(&ele_path)?) };
    let mut nodes = Lines::new(&node_path, &node_text, Some('#'));
    let header = nodes.next_or("the .node header \"n_vertices 2 n_attributes n_markers\"")?;
    let at = At {
        path: &node_path,
        line: header.no,
    };
    let n = at.count(header.tokens.first().copied(), "the number of vertices")?;
    let dim = at.count(header.tokens.get(1).copied(), "the dimension")?;
    let n_attr = at.count(header.tokens.get(2).copied(), "the number of attributes")?;
    let n_mark = at.count(
        header.tokens.get(3).copied(),
        "the number of boundary markers (0 or 1)",
    )?;
    at.no_more(&header.tokens, 4, "four header numbers")?;
    if dim != 2 {
        return Err(at.err(ParseErrorKind::Header {
            what: "dimension".into(),
            detail: format!("must be 2, found {dim}"),
        }));
    }
    if n_mark > 1 {
        return Err(at.err(ParseErrorKind::Header {
            what: "boundary markers".into(),
            detail: format!("must be 0 or 1, found {n_mark}"),
        }));
    }
    if n == 0 {
        return Err(at.err(ParseErrorKind::Unsupported(
            "a .node with 0 vertices (points given in a .poly file) is not supported".into(),
        )));
    }
    let declared = node_text.lines().find_map(|l| {
        l.trim_start()
            .strip_prefix("# attributes:")
            .map(|r| r.split_whitespace().map(String::from).collect::<Vec<_>>())
    });
    let weight_attr = match options.node_weight_attribute {
        Some(k) if k >= n_attr => {
            return Err(at.err(ParseErrorKind::Header {
                what: "weight attribute".into(),
                detail: format!("attribute {k} (0-based) was asked for as the weight, but the file has {n_attr} attributes"),
            }))
        }
        Some(k) => Some(k),
        None => declared.as_ref().and_then(|d| d.iter().position(|s| s == "weight")).filter(|&k| k < n_attr),
    };

    let mut raw = RawMesh::new(
        vec![node_path.clone(), ele_path.clone()],
        Indices::Base(IndexBase::Zero),
    );
    raw.source = format!("Triangle: {} + {}", node_path.display(), ele_path.display());
    if n_attr > 0 && weight_attr.is_none() {
        raw.warnings.push(format!(
            "{}:{}: {n_attr} node attributes ignored; weights are zero (choose one as the weight with --weight-attribute N)",
            node_path.display(),
            header.no
        ));
    }
    let mut weights = Vec::with_capacity(n.min(1 << 16));
    let mut base = 0i64;
    for i in 0..n {
        let line = nodes.next_or(&format!("vertex {} of {n} (the header says {n})", i + 1))?;
        let at = At {
            path: &node_path,
            line: line.no,
        };
        let idx = at.int(line.tokens.first().copied(), "the vertex number")?;
        if i == 0 {
            if idx != 0 && idx != 1 {
                return Err(at.malformed("the first vertex number to be 0 or 1", idx.to_string()));
            }
            base = idx;
        } else if idx != base + i as i64 {
            return Err(at.malformed(
                format!("vertex number {}", base + i as i64),
                idx.to_string(),
            ));
        }
        let x = at.f64(line.tokens.get(1).copied(), "the x coordinate")?;
        let y = at.f64(line.tokens.get(2).copied(), "the y coordinate")?;
        let mut w = 0.0;
        for a in 0..n_attr {
            let tok = line.tokens.get(3 + a).copied();
            if Some(a) == weight_attr {
                w = at.f64(tok, "the weight (node attribute)")?;
            } else {
                any_number(&at, tok, "a node attribute")?;
            }
        }
        if n_mark == 1 {
            at.int(line.tokens.get(3 + n_attr).copied(), "the boundary marker")?;
        }
        at.no_more(
            &line.tokens,
            3 + n_attr + n_mark,
            &format!("{} numbers (from the header)", 3 + n_attr + n_mark),
        )?;
        raw.points.push([x, y]);
        raw.point_locs.push(Loc {
            file: 0,
            line: line.no,
        });
        weights.push(w);
    }
    if let Some(extra) = nodes.next() {
        return Err(At {
            path: &node_path,
            line: extra.no,
        }
        .count_mismatch("vertices", n, n + 1 + nodes.count()));
    }
    if weight_attr.is_some() {
        raw.weights = Some(weights);
    }
    raw.indices = Some(Indices::Base(if base == 1 {
        IndexBase::One
    } else {
        IndexBase::Zero
    }));

    let Some(ele_text) = ele_text else {
        return Ok(raw);
    };
    let mut eles = Lines::new(&ele_path, &ele_text, Some('#'));
    let header = eles.next_or("the .ele header \"n_triangles nodes_per_triangle n_attributes\"")?;
    let at = At {
        path: &ele_path,
        line: header.no,
    };
    let m = at.count(header.tokens.first().copied(), "the number of triangles")?;
    let npt = at.count(
        header.tokens.get(1).copied(),
        "the nodes per triangle (3 or 6)",
    )?;
    let e_attr = at.count(
        header.tokens.get(2).copied().or(Some("0")),
        "the number of attributes",
    )?;
    at.no_more(&header.tokens, 3, "three header numbers")?;
    if npt != 3 && npt != 6 {
        return Err(at.err(ParseErrorKind::Header {
            what: "nodes per triangle".into(),
            detail: format!("must be 3 or 6, found {npt}"),
        }));
    }
    if npt == 6 {
        raw.warnings.push(format!(
            "{}:{}: quadratic triangles: the three mid-edge nodes are ignored",
            ele_path.display(),
            header.no
        ));
    }
    for i in 0..m {
        let line = eles.next_or(&format!("triangle {} of {m} (the header says {m})", i + 1))?;
        let at = At {
            path: &ele_path,
            line: line.no,
        };
        at.int(line.tokens.first().copied(), "the triangle number")?;
        let mut t = [0i64; 3];
        for (k, slot) in t.iter_mut().enumerate() {
            *slot = at.int(line.tokens.get(1 + k).copied(), "a vertex number")?;
        }
        for k in 3..npt {
            at.int(line.tokens.get(1 + k).copied(), "a vertex number")?;
        }
        for k in 0..e_attr {
            any_number(
                &at,
                line.tokens.get(1 + npt + k).copied(),
                "a triangle attribute",
            )?;
        }
        at.no_more(
            &line.tokens,
            1 + npt + e_attr,
            &format!("{} numbers (from the header)", 1 + npt + e_attr),
        )?;
        raw.push_triangle(
            t,
            Loc {
                file: 1,
                line: line.no,
            },
        );
    }
    if let Some(extra) = eles.next() {
        return Err(At {
            path: &ele_path,
            line: extra.no,
        }
        .count_mismatch("triangles", m, m + 1 + eles.count()));
    }
    Ok(raw)
}

/// A number that may be non-finite (attributes other than the weight may hold `inf`).
fn any_number(at: &At, token: Option<&str>, what: &str) -> Result<f64, IoError> {
    match token.map(str::parse::<f64>) {
        Some(Ok(x)) => Ok(x),
        _ => Err(at.malformed(format!("{what} (a number)"), token.unwrap_or("end of line"))),
    }
}

/// Writes `X.node` and `X.ele` (whichever of the two `path` names, and its sibling), 0-based.
/// Node attributes: the weight, then the point fields; triangle attributes: the cell fields.
/// A `# attributes:` comment names them, so [`super::load`] finds the weight again.
pub fn write_node_ele(path: &Path, mesh: &LabeledMesh, fields: &[Field]) -> Result<(), IoError> {
    super::check_fields(path, mesh, fields)?;
    let node_path = sibling(path, "node");
    let ele_path = sibling(path, "ele");
    let pf: Vec<&Field> = fields
        .iter()
        .filter(|f| f.location == FieldLocation::Point)
        .collect();
    let cf: Vec<&Field> = fields
        .iter()
        .filter(|f| f.location == FieldLocation::Cell)
        .collect();
    let clean = |s: &str| s.replace(char::is_whitespace, "_");
    let mut s = String::from("# written by hotmesh\n# attributes: weight");
    for f in &pf {
        s += " ";
        s += &clean(f.name);
    }
    s += &format!("\n{} 2 {} 0\n", mesh.n_vertices(), 1 + pf.len());
    for (v, p) in mesh.labels.points.iter().enumerate() {
        s += &format!(
            "{v} {} {} {}",
            fmt_f64(p[0]),
            fmt_f64(p[1]),
            fmt_f64(mesh.labels.weights[v])
        );
        for f in &pf {
            s += " ";
            s += &fmt_f64(f.values[v]);
        }
        s += "\n";
    }
    write_file(&node_path, &s)?;
    let mut s = String::from("# written by hotmesh\n");
    if !cf.is_empty() {
        s += "# attributes:";
        for f in &cf {
            s += " ";
            s += &clean(f.name);
        }
        s += "\n";
    }
    s += &format!("{} 3 {}\n", mesh.n_triangles(), cf.len());
    for (t, tri) in mesh.topology.triangles().iter().enumerate() {
        s += &format!("{t} {} {} {}", tri[0], tri[1], tri[2]);
        for f in &cf {
            s += " ";
            s += &fmt_f64(f.values[t]);
        }
        s += "\n";
    }
    write_file(&ele_path, &s)
}
