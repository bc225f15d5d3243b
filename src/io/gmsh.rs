//! Gmsh `.msh`, ASCII, versions 2.2 and 4.1 (binary files go to `gmsh_binary`). Triangles
//! (element type 2) are read, 6-node triangles (type 9) by their corners; other elements are
//! ignored with a notice. Node tags may be arbitrary; vertices are numbered in the
//! order the nodes appear. A `$NodeData` view named `"weight"` (one component) gives the
//! weights; the writer emits one.

use super::text::{At, Line, Lines};
use super::{
    fmt_f64, write_file, Field, FieldLocation, Indices, IoError, Loc, ParseErrorKind,
    RawMesh,
};
use crate::mesh::LabeledMesh;
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

#[derive(Clone, Copy, PartialEq)]
enum Version {
    V2,
    V41,
}

struct Reader<'a> {
    lines: Lines<'a>,
    path: &'a Path,
}

impl<'a> Reader<'a> {
    fn at(&self, l: &Line) -> At<'a> {
        At {
            path: self.path,
            line: l.no,
        }
    }
    fn next(&mut self, expected: &str) -> Result<Line<'a>, IoError> {
        self.lines.next_or(expected)
    }
    /// The next line must be `$End<name>`; anything else means a count was wrong.
    fn end(&mut self, name: &str, what: &str, expected: usize) -> Result<(), IoError> {
        let l = self.next(&format!("$End{name}"))?;
        if l.tokens[0] != format!("$End{name}") {
            let at = self.at(&l);
            return Err(at.malformed(
                format!("$End{name} after {expected} {what} (the header's count)"),
                l.tokens.join(" "),
            ));
        }
        Ok(())
    }
    /// A data line inside a section: a `$` line here means the section ended early.
    fn data(
        &mut self,
        section: &str,
        expected: &str,
        what: &str,
        count: usize,
        got: usize,
    ) -> Result<Line<'a>, IoError> {
        let l = self.next(expected)?;
        if l.tokens[0].starts_with('$') {
            return Err(self
                .at(&l)
                .count_mismatch(format!("{what} in ${section}"), count, got));
        }
        Ok(l)
    }
}

fn element_name(t: i64) -> &'static str {
    match t {
        1 => "line",
        2 => "triangle",
        3 => "quadrangle",
        4 => "tetrahedron",
        5 => "hexahedron",
        6 => "prism",
        7 => "pyramid",
        8 => "3-node line",
        9 => "6-node triangle",
        15 => "point",
        _ => "element",
    }
}

/// The format line of a `.msh` header, read from the raw bytes before any UTF-8 check (a
/// binary file is not text past its header): version, file type (1: binary), data size.
fn format_line(bytes: &[u8]) -> Option<(String, i64, usize)> {
    let mut lines = bytes.split(|&b| b == b'\n').map(|l| String::from_utf8_lossy(l).trim().to_string());
    lines.find(|l| !l.is_empty()).filter(|l| l == "$MeshFormat")?;
    let format = lines.next()?;
    let mut t = format.split_whitespace();
    Some((t.next()?.to_string(), t.next()?.parse().ok()?, t.next().and_then(|d| d.parse().ok()).unwrap_or(8)))
}

/// Parses the bytes of one `.msh` file, ASCII or binary (`path` names it in messages).
pub(crate) fn parse(path: &Path, bytes: &[u8]) -> Result<RawMesh, IoError> {
    if let Some((version, 1, size)) = format_line(&bytes[..bytes.len().min(1 << 10)]) {
        let v41 = match version.as_str() {
            "4.1" => true,
            "2.2" | "2.1" | "2" | "2.0" => false,
            v => {
                return Err(IoError::Parse(super::ParseError {
                    path: path.to_path_buf(),
                    line: 2,
                    kind: ParseErrorKind::Unsupported(format!("msh version {v} is not supported (only 2.2 and 4.1)")),
                }))
            }
        };
        if size != 4 && size != 8 {
            return Err(IoError::Parse(super::ParseError {
                path: path.to_path_buf(),
                line: 2,
                kind: ParseErrorKind::Unsupported(format!("binary .msh data size {size}: only 4 or 8 bytes are read")),
            }));
        }
        return super::gmsh_binary::read(path, bytes, v41, size);
    }
    let text = super::decode_text(path, bytes)?;
    let mut r = Reader {
        lines: Lines::new(path, text, None),
        path,
    };
    let mut raw = RawMesh::new(vec![path.to_path_buf()], Indices::Resolved);
    let first = r.next("$MeshFormat")?;
    if first.tokens[0] != "$MeshFormat" {
        return Err(r.at(&first).malformed(
            "$MeshFormat on the first line (a Gmsh .msh file)",
            first.tokens[0],
        ));
    }
    let l = r.next("the format line \"version file-type data-size\"")?;
    let at = r.at(&l);
    let version = match l.tokens[0] {
        "2.2" | "2.1" | "2" | "2.0" => Version::V2,
        "4.1" => Version::V41,
        v => {
            return Err(at.err(ParseErrorKind::Unsupported(format!(
                "msh version {v} is not supported (only 2.2 and 4.1)"
            ))))
        }
    };
    let ft = at.int(l.tokens.get(1).copied(), "the file type (0 for ASCII)")?;
    if ft != 0 {
        return Err(at.err(ParseErrorKind::Unsupported(
            "binary .msh is not supported (file type 1); save as ASCII".into(),
        )));
    }
    r.end("MeshFormat", "lines", 1)?;
    raw.source = format!(
        "Gmsh {}: {}",
        if version == Version::V2 { "2.2" } else { "4.1" },
        path.display()
    );

    let mut tag_index = TagIndex::default();
    let mut seen_nodes = false;
    let mut seen_elements = false;
    let mut ignored: BTreeMap<i64, (usize, usize)> = BTreeMap::new(); // type -> (count, first line)
    let mut second_order: Option<(usize, usize)> = None; // (count, first line) of type 9

    let mut weight_data: Option<WeightView> = None;

    while let Some(l) = r.lines.next() {
        let at = r.at(&l);
        match l.tokens[0] {
            "$Nodes" => {
                if seen_nodes {
                    return Err(at.malformed("one $Nodes section", "a second $Nodes"));
                }
                seen_nodes = true;
                let h = r.next("the $Nodes header")?;
                let hat = r.at(&h);
                let mut add = |raw: &mut RawMesh, tag: i64, p: [f64; 2], line: usize, at: At| {
                    if !tag_index.insert(tag, raw.points.len()) {
                        return Err(at.malformed("a new node tag", format!("tag {tag} again")));
                    }
                    raw.points.push(p);
                    raw.point_locs.push(Loc { file: 0, line });
                    Ok(())
                };
                match version {
                    Version::V2 => {
                        let n = hat.count(h.tokens.first().copied(), "the number of nodes")?;
                        for i in 0..n {
                            let l = r.data("Nodes", "a node line \"tag x y z\"", "nodes", n, i)?;
                            let at = r.at(&l);
                            let tag = at.int(l.tokens.first().copied(), "the node tag")?;
                            let x = at.f64(l.tokens.get(1).copied(), "the x coordinate")?;
                            let y = at.f64(l.tokens.get(2).copied(), "the y coordinate")?;
                            let z = at.f64(l.tokens.get(3).copied(), "the z coordinate")?;
                            raw.note_z(z, l.no);
                            at.no_more(&l.tokens, 4, "\"tag x y z\"")?;
                            add(&mut raw, tag, [x, y], l.no, at)?;
                        }
                        r.end("Nodes", "nodes", n)?;
                    }
                    Version::V41 => {
                        let blocks =
                            hat.count(h.tokens.first().copied(), "the number of entity blocks")?;
                        let n = hat.count(h.tokens.get(1).copied(), "the number of nodes")?;
                        let mut total = 0;
                        for _ in 0..blocks {
                            let b = r.data("Nodes", "an entity block header", "nodes", n, total)?;
                            let bat = r.at(&b);
                            let dim =
                                bat.count(b.tokens.first().copied(), "the entity dimension")?;
                            bat.int(b.tokens.get(1).copied(), "the entity tag")?;
                            let parametric =
                                bat.count(b.tokens.get(2).copied(), "the parametric flag")?;
                            let k = bat.count(
                                b.tokens.get(3).copied(),
                                "the number of nodes in the block",
                            )?;
                            let mut tags = Vec::with_capacity(k.min(1 << 16));
                            for i in 0..k {
                                let l = r.data(
                                    "Nodes",
                                    "a node tag",
                                    "nodes of this entity block",
                                    k,
                                    i,
                                )?;
                                let at = r.at(&l);
                                tags.push((at.int(l.tokens.first().copied(), "the node tag")?, at));
                                at.no_more(&l.tokens, 1, "one node tag per line")?;
                            }
                            let extra = if parametric == 1 { dim } else { 0 };
                            for (i, (tag, _)) in tags.into_iter().enumerate() {
                                let l = r.data(
                                    "Nodes",
                                    "a coordinate line \"x y z\"",
                                    "coordinate lines of this entity block",
                                    k,
                                    i,
                                )?;
                                let at = r.at(&l);
                                let x = at.f64(l.tokens.first().copied(), "the x coordinate")?;
                                let y = at.f64(l.tokens.get(1).copied(), "the y coordinate")?;
                                let z = at.f64(l.tokens.get(2).copied(), "the z coordinate")?;
                                raw.note_z(z, l.no);
                                at.no_more(
                                    &l.tokens,
                                    3 + extra,
                                    "\"x y z\" (and the parametric coordinates)",
                                )?;
                                add(&mut raw, tag, [x, y], l.no, at)?;
                            }
                            total += k;
                        }
                        if total != n {
                            return Err(hat.count_mismatch("nodes", n, total));
                        }
                        r.end("Nodes", "entity blocks", blocks)?;
                    }
                }
            }
            "$Elements" => {
                if !seen_nodes {
                    return Err(at.malformed("$Nodes before $Elements", "$Elements"));
                }
                seen_elements = true;
                let h = r.next("the $Elements header")?;
                let hat = r.at(&h);
                let mut element = |raw: &mut RawMesh,
                                   ty: i64,
                                   nodes: &[&str],
                                   at: At,
                                   line: usize|
                 -> Result<(), IoError> {
                    // On the stack: a vector per element was a million allocations.
                    let (mut short, mut long) = ([0i64; MAX_ELEMENT_NODES], Vec::new());
                    let tags: &mut [i64] = if nodes.len() <= MAX_ELEMENT_NODES {
                        &mut short[..nodes.len()]
                    } else {
                        long.resize(nodes.len(), 0);
                        &mut long
                    };
                    for (tag, t) in tags.iter_mut().zip(nodes) {
                        *tag = at.int(Some(t), "a node tag")?;
                    }
                    push_element(raw, &tag_index, &mut ignored, &mut second_order, ty, tags, line)
                        .map_err(|kind| at.err(kind))
                };
                match version {
                    Version::V2 => {
                        let m = hat.count(h.tokens.first().copied(), "the number of elements")?;
                        for i in 0..m {
                            let l = r.data("Elements", "an element line", "elements", m, i)?;
                            let at = r.at(&l);
                            at.int(l.tokens.first().copied(), "the element tag")?;
                            let ty = at.int(l.tokens.get(1).copied(), "the element type")?;
                            let nt = at.count(l.tokens.get(2).copied(), "the number of tags")?;
                            if nt > l.tokens.len() - 3 {
                                return Err(
                                    at.malformed(format!("{nt} tags"), l.tokens[3..].join(" "))
                                );
                            }
                            element(&mut raw, ty, &l.tokens[3 + nt..], at, l.no)?;
                        }
                        r.end("Elements", "elements", m)?;
                    }
                    Version::V41 => {
                        let blocks =
                            hat.count(h.tokens.first().copied(), "the number of entity blocks")?;
                        let m = hat.count(h.tokens.get(1).copied(), "the number of elements")?;
                        let mut total = 0;
                        for _ in 0..blocks {
                            let b =
                                r.data("Elements", "an entity block header", "elements", m, total)?;
                            let bat = r.at(&b);
                            bat.count(b.tokens.first().copied(), "the entity dimension")?;
                            bat.int(b.tokens.get(1).copied(), "the entity tag")?;
                            let ty = bat.int(b.tokens.get(2).copied(), "the element type")?;
                            let k = bat.count(
                                b.tokens.get(3).copied(),
                                "the number of elements in the block",
                            )?;
                            for i in 0..k {
                                let l = r.data(
                                    "Elements",
                                    "an element line",
                                    "elements of this entity block",
                                    k,
                                    i,
                                )?;
                                let at = r.at(&l);
                                at.int(l.tokens.first().copied(), "the element tag")?;
                                element(&mut raw, ty, &l.tokens[1..], at, l.no)?;
                            }
                            total += k;
                        }
                        if total != m {
                            return Err(hat.count_mismatch("elements", m, total));
                        }
                        r.end("Elements", "entity blocks", blocks)?;
                    }
                }
            }
            "$NodeData" => {
                let start = l.no;
                let ns = r.next("the number of string tags")?;
                let nat = r.at(&ns);
                let n_str = nat.count(ns.tokens.first().copied(), "the number of string tags")?;
                let mut name = String::new();
                for i in 0..n_str {
                    let s = r.data("NodeData", "a string tag", "string tags", n_str, i)?;
                    if i == 0 {
                        name = s.tokens.join(" ").trim_matches('"').to_string();
                    }
                }
                let nr = r.next("the number of real tags")?;
                let n_real = r
                    .at(&nr)
                    .count(nr.tokens.first().copied(), "the number of real tags")?;
                for i in 0..n_real {
                    r.data("NodeData", "a real tag", "real tags", n_real, i)?;
                }
                let ni = r.next("the number of integer tags")?;
                let n_int = r
                    .at(&ni)
                    .count(ni.tokens.first().copied(), "the number of integer tags")?;
                let mut ints = Vec::new();
                for i in 0..n_int {
                    let l = r.data("NodeData", "an integer tag", "integer tags", n_int, i)?;
                    ints.push(r.at(&l).int(l.tokens.first().copied(), "an integer tag")?);
                }
                let comps = ints.get(1).copied().unwrap_or(1);
                let count = ints.get(2).copied().unwrap_or(0).max(0) as usize;
                let mut values = Vec::new();
                for i in 0..count {
                    let l = r.data("NodeData", "\"node-tag value...\"", "values", count, i)?;
                    if name == "weight" && comps == 1 {
                        let at = r.at(&l);
                        let tag = at.int(l.tokens.first().copied(), "the node tag")?;
                        let w = at.f64(l.tokens.get(1).copied(), "the weight")?;
                        at.no_more(&l.tokens, 2, "\"node-tag weight\"")?;
                        values.push((
                            tag,
                            w,
                            Loc {
                                file: 0,
                                line: l.no,
                            },
                        ));
                    }
                }
                r.end("NodeData", "values", count)?;
                if name == "weight" && comps == 1 {
                    weight_data = Some((start, values));
                } else {
                    raw.warnings.push(format!(
                        "{}:{start}: $NodeData {name:?} ignored",
                        path.display()
                    ));
                }
            }
            s if s.starts_with("$End") => {
                return Err(at.malformed("a section start", s));
            }
            s if s.starts_with('$') => {
                let name = &s[1..];
                let end = format!("$End{name}");
                loop {
                    let l = r.next(&end)?;
                    if l.tokens[0] == end {
                        break;
                    }
                }
            }
            s => return Err(at.malformed("a section start such as $Nodes", s)),
        }
    }
    if !seen_nodes {
        return Err(r.lines.eof("a $Nodes section"));
    }
    if !seen_elements {
        return Err(r.lines.eof("an $Elements section"));
    }
    wrap_up(raw, path, tag_index, second_order, ignored, weight_data)
}

/// Node tag → vertex index, for both readers. Gmsh and meshio number nodes 1, 2, 3, … in the
/// order they write them, so those tags cost nothing (an identity prefix) or live in a vector
/// (a hashed map of 500k tags was 20% of loading a 1M-triangle binary file); any tag out of
/// that sequence goes to a hash map.
#[derive(Debug, Default)]
pub(crate) struct TagIndex {
    /// Tags `1..=identity` are vertices `0..identity`.
    identity: usize,
    /// `in_sequence[k]`: the vertex of tag `identity + 1 + k`, for the tags that follow.
    in_sequence: Vec<usize>,
    /// Every other tag.
    others: HashMap<i64, usize>,
}

impl TagIndex {
    /// The tags in sequence, `1..=identity + in_sequence.len()`.
    fn sequence_len(&self) -> usize {
        self.identity + self.in_sequence.len()
    }

    /// Records that `tag` is vertex `index`; `false` (and nothing recorded) if `tag` was seen.
    pub(super) fn insert(&mut self, tag: i64, index: usize) -> bool {
        let next = self.sequence_len() as i64 + 1;
        if tag == next && (self.others.is_empty() || !self.others.contains_key(&tag)) {
            if self.in_sequence.is_empty() && index == self.identity {
                self.identity += 1;
            } else {
                self.in_sequence.push(index);
            }
            return true;
        }
        if (1..next).contains(&tag) {
            return false;
        }
        self.others.insert(tag, index).is_none()
    }

    /// The vertex of `tag`.
    pub(super) fn get(&self, tag: i64) -> Option<usize> {
        if tag >= 1 && tag <= self.identity as i64 {
            Some(tag as usize - 1)
        } else if tag >= 1 && tag <= self.sequence_len() as i64 {
            Some(self.in_sequence[tag as usize - self.identity - 1])
        } else {
            self.others.get(&tag).copied()
        }
    }

    /// The tag of vertex `v`, for messages (a search, outside the identity prefix).
    pub(crate) fn tag_of(&self, v: usize) -> i64 {
        if v < self.identity {
            return v as i64 + 1;
        }
        let in_sequence = self.in_sequence.iter().position(|&u| u == v).map(|k| (self.identity + 1 + k) as i64);
        in_sequence.or_else(|| self.others.iter().find(|&(_, &u)| u == v).map(|(&tag, _)| tag)).unwrap_or(v as i64 + 1)
    }
}

/// The most nodes an element of the types read has (a 27-node hexahedron).
pub(super) const MAX_ELEMENT_NODES: usize = 27;

/// One element: a triangle (type 2) or a 6-node triangle (type 9, read by its corners, the
/// first three nodes) becomes a triangle; other types are counted for one notice each.
pub(super) fn push_element(
    raw: &mut RawMesh,
    tag_index: &TagIndex,
    ignored: &mut BTreeMap<i64, (usize, usize)>,
    second_order: &mut Option<(usize, usize)>,
    ty: i64,
    tags: &[i64],
    line: usize,
) -> Result<(), ParseErrorKind> {
    if ty != 2 && ty != 9 {
        ignored.entry(ty).or_insert((0, line)).0 += 1;
        return Ok(());
    }
    let corners = if ty == 9 { 6 } else { 3 };
    if tags.len() != corners {
        let found: Vec<String> = tags.iter().map(i64::to_string).collect();
        return Err(ParseErrorKind::Malformed {
            expected: format!("{corners} node tags for a {}", element_name(ty)),
            found: found.join(" "),
        });
    }
    if ty == 9 {
        second_order.get_or_insert((0, line)).0 += 1;
    }
    let mut res = [0i64; 3];
    for k in 0..3 {
        res[k] = match tag_index.get(tags[k]) {
            Some(i) => i as i64,
            None => return Err(ParseErrorKind::UnknownNodeTag { tag: tags[k] }),
        };
    }
    // As written, a triangle is its node tags: `finish` gives them back from the tag index.
    raw.push_triangle(res, Loc { file: 0, line });
    Ok(())
}

/// The `$NodeData "weight"` view: its first line, then (node tag, weight, where).
pub(super) type WeightView = (usize, Vec<(i64, f64, Loc)>);

/// The notices and the weights, from what either reader collected.
pub(super) fn wrap_up(
    mut raw: RawMesh,
    path: &Path,
    tag_index: TagIndex,
    second_order: Option<(usize, usize)>,
    ignored: BTreeMap<i64, (usize, usize)>,
    weight_data: Option<WeightView>,
) -> Result<RawMesh, IoError> {
    if let Some((count, line)) = second_order {
        raw.warnings.push(format!(
            "{}:{line}: read {count} 6-node triangle(s) (type 9) by their corner nodes; the mid-edge nodes are unused",
            path.display()
        ));
    }
    for (ty, (count, line)) in ignored {
        raw.warnings.push(format!(
            "{}:{line}: ignored {count} element(s) of type {ty} ({}); only triangles (type 2) are read",
            path.display(),
            element_name(ty)
        ));
    }
    if let Some((start, values)) = weight_data {
        let mut w = vec![0.0; raw.points.len()];
        let mut set = vec![false; raw.points.len()];
        for (tag, value, loc) in values {
            match tag_index.get(tag) {
                Some(i) => {
                    w[i] = value;
                    set[i] = true;
                }
                None => return Err(raw.err(loc, ParseErrorKind::UnknownNodeTag { tag })),
            }
        }
        let missing = set.iter().filter(|&&s| !s).count();
        if missing > 0 {
            return Err(raw.err(
                Loc {
                    file: 0,
                    line: start,
                },
                ParseErrorKind::WeightCount {
                    got: raw.points.len() - missing,
                    expected: raw.points.len(),
                    points_file: "$Nodes".into(),
                },
            ));
        }
        raw.weights = Some(w);
    }
    raw.written = super::raw::Written::Tags(tag_index);
    Ok(raw)
}

fn data_block(s: &mut String, kind: &str, name: &str, values: &[f64]) {
    s.push_str(&format!(
        "${kind}\n1\n\"{}\"\n1\n0.0\n3\n0\n1\n{}\n",
        name.replace('"', "'"),
        values.len()
    ));
    for (i, v) in values.iter().enumerate() {
        s.push_str(&format!("{} {}\n", i + 1, fmt_f64(*v)));
    }
    s.push_str(&format!("$End{kind}\n"));
}

/// Writes Gmsh 4.1 ASCII: one surface entity with every node (tags 1..n) and every triangle,
/// the weights as `$NodeData "weight"`, point fields as `$NodeData`, cell fields as
/// `$ElementData`.
pub fn write_msh41(path: &Path, mesh: &LabeledMesh, fields: &[Field]) -> Result<(), IoError> {
    super::check_fields(path, mesh, fields)?;
    let n = mesh.n_vertices();
    let m = mesh.n_triangles();
    let mut s = String::from("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n");
    s += &format!("$Nodes\n1 {n} 1 {n}\n2 1 0 {n}\n");
    for i in 1..=n {
        s += &format!("{i}\n");
    }
    for p in &mesh.labels.points {
        s += &format!("{} {} 0\n", fmt_f64(p[0]), fmt_f64(p[1]));
    }
    s += "$EndNodes\n";
    s += &format!("$Elements\n1 {m} 1 {m}\n2 1 2 {m}\n");
    for (t, tri) in mesh.topology.triangles().iter().enumerate() {
        s += &format!(
            "{} {} {} {}\n",
            t + 1,
            tri[0].index() + 1,
            tri[1].index() + 1,
            tri[2].index() + 1
        );
    }
    s += "$EndElements\n";
    for_each_view(mesh, fields, |kind, name, values| data_block(&mut s, kind, name, values));
    write_file(path, &s)
}

/// The data views a `.msh` file carries, for both writers: the weights as `$NodeData`
/// `"weight"`, then each field as `$NodeData` or `$ElementData` (kind, name, values).
pub(super) fn for_each_view(mesh: &LabeledMesh, fields: &[Field], mut view: impl FnMut(&str, &str, &[f64])) {
    view("NodeData", "weight", &mesh.labels.weights);
    for f in fields {
        match f.location {
            // The weights are already there; a second "weight" view would shadow them.
            FieldLocation::Point if f.name == "weight" => {}
            FieldLocation::Point => view("NodeData", f.name, f.values),
            FieldLocation::Cell => view("ElementData", f.name, f.values),
        }
    }
}

#[cfg(test)]
mod tag_index_tests {
    use super::TagIndex;

    /// Tags in sequence, out of it, negative, and repeated: every lookup finds its vertex, and
    /// a repeated tag is refused whichever store holds it.
    #[test]
    fn every_tag_finds_its_vertex_and_repeats_are_refused() {
        let mut t = TagIndex::default();
        // Vertices 0, 1 by tags 1, 2 (the identity), then tags out of order and vertices
        // listed out of order.
        let tags = [1, 2, 5, 3, 4, 6, -7, 0, 100];
        let vertices = [0, 1, 2, 4, 3, 5, 6, 7, 8];
        for (&v, &tag) in vertices.iter().zip(&tags) {
            assert!(t.insert(tag, v), "tag {tag}");
        }
        for (&v, &tag) in vertices.iter().zip(&tags) {
            assert_eq!(t.get(tag), Some(v), "tag {tag}");
            assert_eq!(t.tag_of(v), tag, "vertex {v}");
        }
        for &tag in &tags {
            assert!(!t.insert(tag, 99), "tag {tag} twice");
        }
        assert_eq!(t.get(7), None);
        assert_eq!(t.get(99), None);
    }
}
