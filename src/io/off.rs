//! OFF: `OFF`, then `n_vertices n_faces n_edges`, the vertices `x y z`, and the faces
//! `k i_1 ... i_k [colour]`, 0-based. z is dropped (one notice with the largest |z| when it is not zero); polygons are fan-triangulated with a notice.
//! `#` starts a comment. The counts may follow `OFF` on its own line.

use super::text::{At, Lines};
use super::{decode_text, fmt_f64, write_file, Field, IndexBase, Indices, IoError, Loc, ParseErrorKind, RawMesh};
use crate::mesh::LabeledMesh;
use std::path::Path;

/// Parses the bytes of one file (`path` names it in messages).
pub(crate) fn parse(path: &Path, bytes: &[u8]) -> Result<RawMesh, IoError> {
    let text = decode_text(path, bytes)?;
    let mut lines = Lines::new(path, text, Some('#'));
    let mut raw = RawMesh::new(vec![path.to_path_buf()], Indices::Base(IndexBase::Zero));
    raw.source = format!("OFF: {}", path.display());
    let first = lines.next_or("the OFF header")?;
    let at = At {
        path,
        line: first.no,
    };
    let kw = first.tokens[0];
    if !kw.ends_with("OFF") {
        return Err(at.malformed("the keyword OFF on the first line", kw));
    }
    if kw.contains('n') || kw.contains('4') {
        return Err(at.err(ParseErrorKind::Unsupported(format!(
            "{kw} (n-dimensional or homogeneous OFF) is not supported"
        ))));
    }
    let extra_per_vertex = kw.matches(['C', 'N']).count(); // colours/normals follow x y z
    let (counts, cat) = if first.tokens.len() > 1 {
        (first.tokens[1..].to_vec(), at)
    } else {
        let l = lines.next_or("the counts \"n_vertices n_faces n_edges\"")?;
        let a = At { path, line: l.no };
        (l.tokens, a)
    };
    let nv = cat.count(counts.first().copied(), "the number of vertices")?;
    let nf = cat.count(counts.get(1).copied(), "the number of faces")?;
    if counts.len() > 2 {
        cat.count(counts.get(2).copied(), "the number of edges")?;
    }
    cat.no_more(&counts, 3, "three counts")?;
    for i in 0..nv {
        let l = lines.next_or(&format!("vertex {} of {nv} (the header says {nv})", i + 1))?;
        let at = At { path, line: l.no };
        let x = at.f64(l.tokens.first().copied(), "the x coordinate")?;
        let y = at.f64(l.tokens.get(1).copied(), "the y coordinate")?;
        if l.tokens.len() > 2 {
            let z = at.f64(l.tokens.get(2).copied(), "the z coordinate")?;
            raw.note_z(z, l.no);
        }
        if extra_per_vertex == 0 {
            at.no_more(
                &l.tokens,
                3,
                &format!("vertex {} of {nv} (the header's count) as \"x y z\"", i + 1),
            )?;
        }
        raw.points.push([x, y]);
        raw.point_locs.push(Loc {
            file: 0,
            line: l.no,
        });
    }
    let mut fanned = (0usize, 0usize);
    for i in 0..nf {
        let l = lines.next_or(&format!("face {} of {nf} (the header says {nf})", i + 1))?;
        let at = At { path, line: l.no };
        let k = at.count(
            l.tokens.first().copied(),
            "the number of vertices of the face",
        )?;
        if k < 3 {
            return Err(at.malformed("a face with at least 3 vertices", format!("{k}")));
        }
        let mut idx = Vec::with_capacity(k.min(1 << 16));
        for j in 0..k {
            let tok = l.tokens.get(1 + j).copied();
            if tok.is_none() {
                return Err(at.count_mismatch("vertices of the face", k, j));
            }
            idx.push(at.int(tok, "a 0-based vertex index")?);
        }
        // Anything after the indices is a colour; it must be numbers.
        for tok in &l.tokens[1 + k..] {
            if tok.parse::<f64>().is_err() {
                return Err(
                    at.malformed("a colour value (a number) after the face's indices", *tok)
                );
            }
        }
        if k > 3 {
            if fanned.0 == 0 {
                fanned.1 = l.no;
            }
            fanned.0 += 1;
        }
        for j in 1..k - 1 {
            let t = [idx[0], idx[j], idx[j + 1]];
            raw.push_triangle(
                t,
                Loc {
                    file: 0,
                    line: l.no,
                },
            );
        }
    }
    if let Some(l) = lines.next() {
        return Err(At { path, line: l.no }.malformed(
            "end of file after the faces (the header's counts)",
            l.tokens.join(" "),
        ));
    }
    if fanned.0 > 0 {
        raw.warnings.push(format!(
            "{}:{}: {} polygon(s) with more than 3 vertices fan-triangulated",
            path.display(),
            fanned.1,
            fanned.0
        ));
    }
    Ok(raw)
}

/// Writes `OFF` with z = 0 and the triangles as 3-gons, in the mesh's vertex order (so it reads
/// back to the same mesh). OFF has no place for weights or fields: a mesh with a non-zero
/// weight, or any field, is refused rather than written without them.
pub fn write_off(path: &Path, mesh: &LabeledMesh, fields: &[Field]) -> Result<(), IoError> {
    let refuse = |what: String| Err(IoError::Unsupported { path: path.to_path_buf(), what });
    if let Some(v) = mesh.labels.weights.iter().position(|&w| w != 0.0) {
        return refuse(format!("OFF cannot hold weights (vertex {v} has weight {}); write .json, .msh or .node/.ele", mesh.labels.weights[v]));
    }
    if let Some(f) = fields.first() {
        return refuse(format!("OFF cannot hold fields (\"{}\"); write .json, .msh or .vtu", f.name));
    }
    let mut s = format!("OFF\n# written by hotmesh\n{} {} 0\n", mesh.n_vertices(), mesh.n_triangles());
    for p in &mesh.labels.points {
        s += &format!("{} {} 0\n", fmt_f64(p[0]), fmt_f64(p[1]));
    }
    for t in mesh.topology.triangles() {
        s += &format!("3 {} {} {}\n", t[0], t[1], t[2]);
    }
    write_file(path, &s)
}
