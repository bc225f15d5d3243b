//! VTK XML unstructured grid (`.vtu`), ASCII, for ParaView. Points get z = 0. Point data holds
//! `weight` and every point field; cell data holds every cell field. Non-finite values are
//! written as `nan`, `inf`, `-inf`.

use super::{fmt_f64, write_file, Field, FieldLocation, IoError};
use crate::mesh::LabeledMesh;
use std::fmt::Write as _;
use std::path::Path;

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn data_array(out: &mut String, name: &str, values: impl Iterator<Item = f64>) {
    let _ = writeln!(
        out,
        "        <DataArray type=\"Float64\" Name=\"{}\" format=\"ascii\">",
        xml_escape(name)
    );
    out.push_str("         ");
    for (i, v) in values.enumerate() {
        if i > 0 {
            out.push(if i % 8 == 0 { '\n' } else { ' ' });
        }
        out.push_str(&fmt_f64(v));
    }
    out.push_str("\n        </DataArray>\n");
}

/// Writes the mesh as a VTK `.vtu` file (triangles are VTK cell type 5).
pub fn write_vtu(path: &Path, mesh: &LabeledMesh, fields: &[Field]) -> Result<(), IoError> {
    write_vtu_with_edges(path, mesh, fields, &[])
}

/// [`write_vtu`], plus, when `edge_fields` is not empty, one line cell (VTK type 3) per edge of
/// the topology after the triangles, carrying those per-edge values (DEC's ⋆1). Cell arrays
/// then have one value per triangle and per edge: `nan` on the cells a field does not describe,
/// and a `cell_kind` array (2 = triangle, 1 = edge) tells them apart.
pub fn write_vtu_with_edges(path: &Path, mesh: &LabeledMesh, fields: &[Field], edge_fields: &[(&str, &[f64])]) -> Result<(), IoError> {
    super::check_fields(path, mesh, fields)?;
    let edges: &[[crate::mesh::VertexId; 2]] = if edge_fields.is_empty() { &[] } else { mesh.topology.edges() };
    for (name, v) in edge_fields {
        assert_eq!(v.len(), edges.len(), "edge field {name}: one value per edge");
    }
    let n = mesh.n_vertices();
    let nt = mesh.n_triangles();
    let m = nt + edges.len();
    let nan_edges = std::iter::repeat_n(f64::NAN, edges.len());
    let mut s = String::new();
    s += "<?xml version=\"1.0\"?>\n";
    s += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
    s += "  <UnstructuredGrid>\n";
    let _ = writeln!(
        s,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{m}\">"
    );
    s += "      <PointData Scalars=\"weight\">\n";
    data_array(&mut s, "weight", mesh.labels.weights.iter().copied());
    for f in fields
        .iter()
        .filter(|f| f.location == FieldLocation::Point && f.name != "weight")
    {
        data_array(&mut s, f.name, f.values.iter().copied());
    }
    s += "      </PointData>\n      <CellData>\n";
    for f in fields.iter().filter(|f| f.location == FieldLocation::Cell) {
        data_array(&mut s, f.name, f.values.iter().copied().chain(nan_edges.clone()));
    }
    if !edges.is_empty() {
        data_array(&mut s, "cell_kind", std::iter::repeat_n(2.0, nt).chain(std::iter::repeat_n(1.0, edges.len())));
    }
    for (name, v) in edge_fields {
        data_array(&mut s, name, std::iter::repeat_n(f64::NAN, nt).chain(v.iter().copied()));
    }
    s += "      </CellData>\n      <Points>\n";
    s += "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for p in &mesh.labels.points {
        let _ = writeln!(s, "         {} {} 0", fmt_f64(p[0]), fmt_f64(p[1]));
    }
    s += "        </DataArray>\n      </Points>\n      <Cells>\n";
    s += "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for t in mesh.topology.triangles() {
        let _ = writeln!(s, "         {} {} {}", t[0], t[1], t[2]);
    }
    for e in edges {
        let _ = writeln!(s, "         {} {}", e[0], e[1]);
    }
    s += "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n         ";
    let offsets: Vec<String> = (1..=nt).map(|i| 3 * i).chain((1..=edges.len()).map(|i| 3 * nt + 2 * i)).map(|o| o.to_string()).collect();
    s += &offsets.join(" ");
    s += "\n        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n         ";
    let types: Vec<&str> = std::iter::repeat_n("5", nt).chain(std::iter::repeat_n("3", edges.len())).collect();
    s += &types.join(" ");
    s +=
        "\n        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
    write_file(path, &s)
}
