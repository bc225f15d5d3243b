//! Gmsh `.msh` binary (file type 1), versions 2.2 and 4.1: meshio's default and Gmsh's `-bin`.
//!
//! Section headers (`$Nodes`, ...) are text lines; the data between them is binary in the
//! endianness the header's integer `1` announces, with `size_t` of the header's data size.
//! `$Nodes` and `$Elements` are read (triangles, and 6-node triangles by their corners, as in
//! the ASCII reader); `$NodeData "weight"` gives the weights; every other section, `$Entities`
//! included, is skipped to its `$End` line. Messages name the line of the section they are in
//! (a binary file has lines only between its sections).

use super::gmsh::{push_element, wrap_up, TagIndex, WeightView, MAX_ELEMENT_NODES};
use super::{Field, IoError, Loc, ParseError, ParseErrorKind, RawMesh};
use crate::mesh::LabeledMesh;
use std::collections::BTreeMap;
use std::path::Path;

struct Cursor<'a> {
    bytes: &'a [u8],
    pos: usize,
    path: &'a Path,
    little: bool,
    size_t: usize,
}

impl<'a> Cursor<'a> {
    /// The 1-based line of the current position (newlines before it, plus one).
    fn line(&self) -> usize {
        1 + self.bytes[..self.pos.min(self.bytes.len())].iter().filter(|&&b| b == b'\n').count()
    }
    fn err(&self, kind: ParseErrorKind) -> IoError {
        IoError::Parse(ParseError { path: self.path.to_path_buf(), line: self.line(), kind })
    }
    fn eof(&self, expected: &str) -> IoError {
        self.err(ParseErrorKind::UnexpectedEof { expected: expected.into() })
    }
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], IoError> {
        let end = self.pos.checked_add(n).filter(|&e| e <= self.bytes.len()).ok_or_else(|| self.eof(what))?;
        let s = &self.bytes[self.pos..end];
        self.pos = end;
        Ok(s)
    }
    /// A text line (without its `\r\n`), skipping blank lines.
    fn text_line(&mut self, what: &str) -> Result<String, IoError> {
        loop {
            if self.pos >= self.bytes.len() {
                return Err(self.eof(what));
            }
            let rest = &self.bytes[self.pos..];
            let n = rest.iter().position(|&b| b == b'\n').unwrap_or(rest.len());
            let line = String::from_utf8_lossy(&rest[..n]).trim().to_string();
            self.pos += (n + 1).min(rest.len());
            if !line.is_empty() {
                return Ok(line);
            }
        }
    }
    fn int(&mut self, n: usize, what: &str) -> Result<u64, IoError> {
        let b = self.take(n, what)?;
        Ok(self.decode(b))
    }
    /// An unsigned integer of `b.len()` bytes in the file's endianness; the common sizes by
    /// one load each (this is most of reading a binary file).
    fn decode(&self, b: &[u8]) -> u64 {
        match (b.len(), self.little) {
            (8, true) => <[u8; 8]>::try_from(b).map_or(0, u64::from_le_bytes),
            (8, false) => <[u8; 8]>::try_from(b).map_or(0, u64::from_be_bytes),
            (4, true) => <[u8; 4]>::try_from(b).map_or(0, |a| u64::from(u32::from_le_bytes(a))),
            (4, false) => <[u8; 4]>::try_from(b).map_or(0, |a| u64::from(u32::from_be_bytes(a))),
            _ => {
                let n = b.len();
                (0..n).fold(0u64, |v, k| (v << 8) | u64::from(if self.little { b[n - 1 - k] } else { b[k] }))
            }
        }
    }
    fn i32(&mut self, what: &str) -> Result<i64, IoError> {
        Ok(i64::from(self.int(4, what)? as u32 as i32))
    }
    fn size(&mut self, what: &str) -> Result<usize, IoError> {
        let v = self.int(self.size_t, what)?;
        // Counts beyond what the file can hold are corrupt: checked before any allocation.
        usize::try_from(v).ok().filter(|&v| v <= self.bytes.len()).ok_or_else(|| {
            self.err(ParseErrorKind::Malformed { expected: format!("{what} (at most the file's size)"), found: v.to_string() })
        })
    }
    fn tag(&mut self, what: &str) -> Result<i64, IoError> {
        Ok(self.int(self.size_t, what)? as i64)
    }
    fn f64(&mut self, what: &'static str) -> Result<f64, IoError> {
        let v = f64::from_bits(self.int(8, what)?);
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.err(ParseErrorKind::NotFinite { what, found: v.to_string() }))
        }
    }
    /// Skips to the line `$End<name>`.
    fn skip_section(&mut self, name: &str) -> Result<(), IoError> {
        let end = format!("$End{name}");
        let rest = &self.bytes[self.pos..];
        let at = rest.windows(end.len()).position(|w| w == end.as_bytes()).ok_or_else(|| self.eof(&end))?;
        self.pos += at;
        self.end(name)
    }
    fn end(&mut self, name: &str) -> Result<(), IoError> {
        let l = self.text_line(&format!("$End{name}"))?;
        if l != format!("$End{name}") {
            return Err(self.err(ParseErrorKind::Malformed { expected: format!("$End{name} (a count in ${name} is wrong)"), found: l }));
        }
        Ok(())
    }
}

/// Nodes per element of the Gmsh types a 2D or 3D mesh commonly holds (the rest cannot be
/// skipped in a binary file without knowing their size).
fn nodes_per_element(ty: i64) -> Option<usize> {
    Some(match ty {
        1 => 2,
        2 => 3,
        3 => 4,
        4 => 4,
        5 => 8,
        6 => 6,
        7 => 5,
        8 => 3,
        9 => 6,
        10 => 9,
        11 => 10,
        12 => 27,
        13 => 18,
        14 => 14,
        15 => 1,
        16 => 8,
        17 => 20,
        18 => 15,
        19 => 13,
        20 => 9,
        21 => 10,
        _ => return None,
    })
}

/// Reads a binary `.msh` whose header said version `v41` (else 2.2) and data size `size_t`.
pub(crate) fn read(path: &Path, bytes: &[u8], v41: bool, size_t: usize) -> Result<RawMesh, IoError> {
    let mut c = Cursor { bytes, pos: 0, path, little: true, size_t };
    let mut raw = RawMesh::new(vec![path.to_path_buf()], super::Indices::Resolved);
    raw.source = format!("Gmsh {} binary: {}", if v41 { "4.1" } else { "2.2" }, path.display());
    c.text_line("$MeshFormat")?;
    c.text_line("the format line")?;
    if c.int(4, "the endianness marker (the integer 1)")? != 1 {
        c.pos -= 4;
        c.little = false;
        if c.int(4, "the endianness marker (the integer 1)")? != 1 {
            return Err(c.err(ParseErrorKind::Malformed { expected: "the binary integer 1 after the format line".into(), found: "another value".into() }));
        }
    }
    c.end("MeshFormat")?;
    let mut tag_index = TagIndex::default();
    let mut ignored = BTreeMap::new();
    let mut second_order = None;
    let mut weight_data: Option<WeightView> = None;
    let (mut seen_nodes, mut seen_elements) = (false, false);
    while c.pos < c.bytes.len() {
        let Ok(header) = c.text_line("a section") else { break };
        match header.as_str() {
            "$Nodes" => {
                seen_nodes = true;
                read_nodes(&mut c, &mut raw, &mut tag_index, v41)?;
                c.end("Nodes")?;
            }
            "$Elements" => {
                if !seen_nodes {
                    return Err(c.err(ParseErrorKind::Malformed { expected: "$Nodes before $Elements".into(), found: header }));
                }
                seen_elements = true;
                read_elements(&mut c, &mut raw, &tag_index, &mut ignored, &mut second_order, v41)?;
                c.end("Elements")?;
            }
            "$NodeData" => {
                let start = c.line() - 1;
                let view = read_node_data(&mut c)?;
                c.end("NodeData")?;
                match view {
                    Some(values) => weight_data = Some((start, values)),
                    None => raw.warnings.push(format!("{}:{start}: $NodeData ignored (only a one-component view named \"weight\" is read)", path.display())),
                }
            }
            s if s.starts_with('$') && !s.starts_with("$End") => c.skip_section(&s[1..])?,
            s => {
                return Err(c.err(ParseErrorKind::Malformed { expected: "a section start such as $Nodes".into(), found: s.to_string() }))
            }
        }
    }
    if !seen_nodes || !seen_elements {
        return Err(c.eof(if seen_nodes { "an $Elements section" } else { "a $Nodes section" }));
    }
    wrap_up(raw, path, tag_index, second_order, ignored, weight_data)
}

fn add_node(c: &Cursor, raw: &mut RawMesh, tag_index: &mut TagIndex, tag: i64, p: [f64; 3], line: usize) -> Result<(), IoError> {
    if !tag_index.insert(tag, raw.points.len()) {
        return Err(c.err(ParseErrorKind::Malformed { expected: "a new node tag".into(), found: format!("tag {tag} again") }));
    }
    raw.note_z(p[2], line);
    raw.points.push([p[0], p[1]]);
    raw.point_locs.push(Loc { file: 0, line });
    Ok(())
}

fn read_nodes(c: &mut Cursor, raw: &mut RawMesh, tag_index: &mut TagIndex, v41: bool) -> Result<(), IoError> {
    let line = c.line();
    let xyz = |c: &mut Cursor| -> Result<[f64; 3], IoError> {
        Ok([c.f64("the x coordinate")?, c.f64("the y coordinate")?, c.f64("the z coordinate")?])
    };
    if !v41 {
        let n: usize = c.text_line("the number of nodes")?.parse().map_err(|_| c.err(ParseErrorKind::Malformed { expected: "the number of nodes".into(), found: "not a count".into() }))?;
        for _ in 0..n {
            let tag = c.i32("a node tag")?;
            let p = xyz(c)?;
            add_node(c, raw, tag_index, tag, p, line)?;
        }
        return Ok(());
    }
    let blocks = c.size("the number of entity blocks")?;
    let n = c.size("the number of nodes")?;
    c.size("the smallest node tag")?;
    c.size("the largest node tag")?;
    let mut total = 0;
    for _ in 0..blocks {
        let dim = c.i32("the entity dimension")?;
        c.i32("the entity tag")?;
        let parametric = c.i32("the parametric flag")?;
        let k = c.size("the number of nodes in the block")?;
        // The block's tags come first, then its coordinates: the tags are read where they lie.
        let tags = c.take(k.checked_mul(c.size_t).ok_or_else(|| c.eof("the node tags"))?, "the node tags")?;
        for tag in tags.chunks_exact(c.size_t) {
            let tag = c.decode(tag) as i64;
            let p = xyz(c)?;
            if parametric == 1 {
                c.take(8 * dim.clamp(0, 3) as usize, "the parametric coordinates")?;
            }
            add_node(c, raw, tag_index, tag, p, line)?;
        }
        total += k;
    }
    if total != n {
        return Err(c.err(ParseErrorKind::CountMismatch { what: "nodes".into(), expected: n, got: total }));
    }
    Ok(())
}

fn read_elements(
    c: &mut Cursor,
    raw: &mut RawMesh,
    tag_index: &TagIndex,
    ignored: &mut BTreeMap<i64, (usize, usize)>,
    second_order: &mut Option<(usize, usize)>,
    v41: bool,
) -> Result<(), IoError> {
    let line = c.line();
    let unknown = |c: &Cursor, ty: i64| c.err(ParseErrorKind::Unsupported(format!("element type {ty} in a binary .msh: its size is not known here")));
    if !v41 {
        let m: usize = c.text_line("the number of elements")?.parse().map_err(|_| c.err(ParseErrorKind::Malformed { expected: "the number of elements".into(), found: "not a count".into() }))?;
        let mut done = 0;
        while done < m {
            let ty = c.i32("the element type")?;
            let count = c.i32("the number of elements that follow")?.max(0) as usize;
            let n_tags = c.i32("the number of tags")?.max(0) as usize;
            let nodes = nodes_per_element(ty).ok_or_else(|| unknown(c, ty))?;
            for _ in 0..count {
                c.i32("the element number")?;
                c.take(4 * n_tags, "the element's tags")?;
                let mut tags = [0i64; MAX_ELEMENT_NODES];
                for tag in &mut tags[..nodes] {
                    *tag = c.i32("a node tag")?;
                }
                push_element(raw, tag_index, ignored, second_order, ty, &tags[..nodes], line).map_err(|k| c.err(k))?;
            }
            done += count.max(1);
        }
        return Ok(());
    }
    let blocks = c.size("the number of entity blocks")?;
    let m = c.size("the number of elements")?;
    c.size("the smallest element tag")?;
    c.size("the largest element tag")?;
    let mut total = 0;
    for _ in 0..blocks {
        c.i32("the entity dimension")?;
        c.i32("the entity tag")?;
        let ty = c.i32("the element type")?;
        let k = c.size("the number of elements in the block")?;
        let nodes = nodes_per_element(ty).ok_or_else(|| unknown(c, ty))?;
        for _ in 0..k {
            c.tag("the element tag")?;
            let mut tags = [0i64; MAX_ELEMENT_NODES];
            for tag in &mut tags[..nodes] {
                *tag = c.tag("a node tag")?;
            }
            push_element(raw, tag_index, ignored, second_order, ty, &tags[..nodes], line).map_err(|k| c.err(k))?;
        }
        total += k;
    }
    if total != m {
        return Err(c.err(ParseErrorKind::CountMismatch { what: "elements".into(), expected: m, got: total }));
    }
    Ok(())
}

/// A `$NodeData` section: `Some` values when it is the one-component view `"weight"`.
fn read_node_data(c: &mut Cursor) -> Result<Option<Vec<(i64, f64, Loc)>>, IoError> {
    let count = |c: &mut Cursor, what: &str| -> Result<usize, IoError> {
        c.text_line(what)?.parse().map_err(|_| c.err(ParseErrorKind::Malformed { expected: what.into(), found: "not a count".into() }))
    };
    let n_str = count(c, "the number of string tags")?;
    let mut name = String::new();
    for i in 0..n_str {
        let s = c.text_line("a string tag")?;
        if i == 0 {
            name = s.trim_matches('"').to_string();
        }
    }
    let n_real = count(c, "the number of real tags")?;
    for _ in 0..n_real {
        c.text_line("a real tag")?;
    }
    let n_int = count(c, "the number of integer tags")?;
    let mut ints = Vec::new();
    for _ in 0..n_int {
        ints.push(count(c, "an integer tag")?);
    }
    let comps = ints.get(1).copied().unwrap_or(1);
    let n = ints.get(2).copied().unwrap_or(0);
    let line = c.line();
    let mut values = Vec::new();
    for _ in 0..n {
        let tag = c.i32("the node tag")?;
        let first = c.f64("the weight")?;
        for _ in 1..comps {
            c.f64("a component")?;
        }
        values.push((tag, first, Loc { file: 0, line }));
    }
    Ok((name == "weight" && comps == 1).then_some(values))
}

/// Writes Gmsh 4.1 binary (little-endian, 8-byte `size_t`), what Gmsh's `-bin` and meshio
/// write: nodes and triangles in one entity block each, the weights as the `$NodeData` view
/// `"weight"`, and `fields` as `$NodeData`/`$ElementData` views. A 1M-triangle mesh is 48 MB
/// against the ASCII file's 66 MB, and reads in a fraction of its time.
pub fn write_msh41_binary(path: &Path, mesh: &LabeledMesh, fields: &[Field]) -> Result<(), IoError> {
    super::check_fields(path, mesh, fields)?;
    let (n, m) = (mesh.n_vertices() as u64, mesh.n_triangles() as u64);
    let mut b: Vec<u8> = Vec::with_capacity(60 * n as usize + 40 * m as usize + 1024);
    let size = |b: &mut Vec<u8>, v: u64| b.extend_from_slice(&v.to_le_bytes());
    let int = |b: &mut Vec<u8>, v: i32| b.extend_from_slice(&v.to_le_bytes());
    let float = |b: &mut Vec<u8>, v: f64| b.extend_from_slice(&v.to_le_bytes());
    b.extend_from_slice(b"$MeshFormat\n4.1 1 8\n");
    int(&mut b, 1);
    // A section of one entity block: blocks, count, min and max tag; then the block's entity
    // dimension, entity tag, a third int (parametric flag or element type) and its count.
    let one_block = |b: &mut Vec<u8>, count: u64, third: i32| {
        for v in [1, count, 1, count] {
            size(b, v);
        }
        for v in [2, 1, third] {
            int(b, v);
        }
        size(b, count);
    };
    b.extend_from_slice(b"\n$EndMeshFormat\n$Nodes\n");
    one_block(&mut b, n, 0);
    for tag in 1..=n {
        size(&mut b, tag);
    }
    for p in &mesh.labels.points {
        for c in [p[0], p[1], 0.0] {
            float(&mut b, c);
        }
    }
    b.extend_from_slice(b"\n$EndNodes\n$Elements\n");
    one_block(&mut b, m, 2);
    for (t, tri) in mesh.topology.triangles().iter().enumerate() {
        size(&mut b, t as u64 + 1);
        for v in tri {
            size(&mut b, v.0 as u64 + 1);
        }
    }
    b.extend_from_slice(b"\n$EndElements\n");
    // One view: its header as text, then (tag as int, value as double) per entity.
    let view = |b: &mut Vec<u8>, kind: &str, name: &str, values: &[f64]| {
        b.extend_from_slice(format!("${kind}\n1\n\"{}\"\n1\n0.0\n3\n0\n1\n{}\n", name.replace('"', "'"), values.len()).as_bytes());
        for (i, &v) in values.iter().enumerate() {
            int(b, i as i32 + 1);
            float(b, v);
        }
        b.extend_from_slice(format!("\n$End{kind}\n").as_bytes());
    };
    super::gmsh::for_each_view(mesh, fields, |kind, name, values| view(&mut b, kind, name, values));
    std::fs::write(path, &b).map_err(|e| IoError::write(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A weighted mesh with a field written in binary reads back as the same mesh, bit for bit,
    /// and as the same mesh the ASCII writer's file gives.
    #[test]
    fn a_binary_file_reads_back_as_the_mesh_written() {
        let mut mesh = crate::testmeshes::jittered_grid(3, 6, 5, 0.3, 0.0);
        for (v, w) in mesh.labels.weights.iter_mut().enumerate() {
            *w = 1e-3 * (v as f64).sin();
        }
        let dir = std::env::temp_dir();
        let (bin, text) = (dir.join(format!("hotmesh-bin-{}.msh", std::process::id())), dir.join(format!("hotmesh-txt-{}.msh", std::process::id())));
        let energy: Vec<f64> = (0..mesh.n_triangles()).map(|t| t as f64 / 7.0).collect();
        write_msh41_binary(&bin, &mesh, &[Field::cell("energy", &energy)]).unwrap();
        super::super::gmsh::write_msh41(&text, &mesh, &[]).unwrap();
        let options = super::super::LoadOptions::default();
        let (from_bin, from_text) = (super::super::load(&bin, &options).unwrap(), super::super::load(&text, &options).unwrap());
        assert!(from_bin.source.contains("4.1 binary"), "{}", from_bin.source);
        for loaded in [&from_bin, &from_text] {
            assert_eq!(loaded.mesh.labels, mesh.labels);
            assert_eq!(loaded.mesh.topology.triangles(), mesh.topology.triangles());
        }
        let _ = (std::fs::remove_file(&bin), std::fs::remove_file(&text));
    }

    /// A binary 4.1 file as meshio writes it: two triangles of the unit square, a z of 0.
    fn square_41(little: bool) -> Vec<u8> {
        let mut b = Vec::new();
        let int = |b: &mut Vec<u8>, v: u32| b.extend(if little { v.to_le_bytes() } else { v.to_be_bytes() });
        let size = |b: &mut Vec<u8>, v: u64| b.extend(if little { v.to_le_bytes() } else { v.to_be_bytes() });
        let float = |b: &mut Vec<u8>, v: f64| b.extend(if little { v.to_le_bytes() } else { v.to_be_bytes() });
        b.extend(b"$MeshFormat\n4.1 1 8\n");
        int(&mut b, 1);
        b.extend(b"\n$EndMeshFormat\n$Entities\n\x01\x02\x03garbage\n$EndEntities\n$Nodes\n");
        for v in [1, 4, 1, 4] {
            size(&mut b, v);
        }
        int(&mut b, 2);
        int(&mut b, 1);
        int(&mut b, 0);
        size(&mut b, 4);
        for t in 1..=4 {
            size(&mut b, t);
        }
        for p in [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]] {
            float(&mut b, p[0]);
            float(&mut b, p[1]);
            float(&mut b, 0.0);
        }
        b.extend(b"\n$EndNodes\n$Elements\n");
        for v in [1, 2, 1, 2] {
            size(&mut b, v);
        }
        int(&mut b, 2);
        int(&mut b, 1);
        int(&mut b, 2);
        size(&mut b, 2);
        for (tag, tri) in [(1u64, [1u64, 2, 3]), (2, [1, 3, 4])] {
            size(&mut b, tag);
            for v in tri {
                size(&mut b, v);
            }
        }
        b.extend(b"\n$EndElements\n");
        b
    }

    #[test]
    fn reads_binary_41_in_either_endianness() {
        for little in [true, false] {
            let raw = read(Path::new("sq.msh"), &square_41(little), true, 8).unwrap();
            assert_eq!(raw.points, vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
            assert_eq!(raw.triangles.indices, vec![[0, 1, 2], [0, 2, 3]]);
        }
    }

    #[test]
    fn a_truncated_binary_file_is_an_error() {
        let b = square_41(true);
        for cut in [30, 120, b.len() - 20] {
            assert!(read(Path::new("sq.msh"), &b[..cut], true, 8).is_err());
        }
    }
}
