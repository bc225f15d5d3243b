//! The supported formats, as one table: extensions, reader and writer of each. Detection,
//! `load` and `save` all dispatch through [`FORMATS`], so a new format is one entry here plus
//! its module (ARCHITECTURE.md, "Add a file format").

use super::{check_fields, gmsh, json, obj, off, read_input, max_input_bytes, reference, triangle, vtu, Field, IoError, LoadOptions, RawMesh};
use crate::mesh::LabeledMesh;
use std::path::Path;

/// A file format, detected from the path or forced by [`LoadOptions::format`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Format {
    /// hotmesh's JSON `{points, weights, triangles}`.
    Json,
    /// The reference program's `PREFIX_{points,weights,triangles}.txt`.
    Reference,
    /// Shewchuk's Triangle `.node` + `.ele`.
    Triangle,
    /// Gmsh `.msh`, version 2.2 or 4.1, ASCII.
    Gmsh,
    /// Wavefront `.obj` (vertices and faces).
    Obj,
    /// `.off` (Object File Format).
    Off,
    /// VTK XML unstructured grid (write only).
    Vtu,
}

impl Format {
    /// Detects from the extension; a path without a known extension whose `PREFIX_points.txt`
    /// sibling exists (or a path ending in `_points.txt` etc.) is the reference format.
    pub fn detect(path: &Path) -> Option<Format> {
        if reference::prefix_of(path).is_some() {
            return Some(Format::Reference);
        }
        // A `.txt` is the reference format only with its siblings (above).
        Format::of_extension(path).filter(|&f| f != Format::Reference)
    }

    /// The format an extension names (case-insensitive), without the reference format's
    /// sibling-file rule.
    fn of_extension(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        FORMATS.iter().find(|f| f.extensions.contains(&ext.as_str())).map(|f| f.format)
    }

    /// This format's entry in [`FORMATS`].
    pub fn info(self) -> &'static FormatInfo {
        FORMATS.iter().find(|f| f.format == self).expect("every format has an entry")
    }
}

/// How a format is read.
#[derive(Clone, Copy)]
pub(crate) enum Reader {
    /// From the bytes of one file (so also from any reader: [`super::load_from`]).
    Bytes(fn(&Path, &[u8]) -> Result<RawMesh, IoError>),
    /// From several files found beside the path (`.node` + `.ele`, the reference triplet);
    /// `points_only` accepts a file without triangles.
    Files(fn(&Path, &LoadOptions, bool) -> Result<RawMesh, IoError>),
    /// Not read (an output format).
    None,
}

/// A writer: the path, the mesh and the fields to carry where the format can hold them.
pub type Writer = fn(&Path, &LabeledMesh, &[Field]) -> Result<(), IoError>;

/// One row of the format table.
pub struct FormatInfo {
    /// The format.
    pub format: Format,
    /// Lower-case extensions without the dot; the first is the one a writer is named by.
    pub extensions: &'static [&'static str],
    pub(crate) reader: Reader,
    /// Its writer, when it can be written.
    pub writer: Option<Writer>,
}

/// Every format: what detection, [`super::load`] and [`super::save`] dispatch on.
pub static FORMATS: &[FormatInfo] = &[
    FormatInfo { format: Format::Json, extensions: &["json"], reader: Reader::Bytes(json::parse), writer: Some(json::write_json) },
    FormatInfo { format: Format::Reference, extensions: &["txt"], reader: Reader::Files(|p, _, _| reference::read(p)), writer: None },
    FormatInfo { format: Format::Triangle, extensions: &["node", "ele"], reader: Reader::Files(triangle::read), writer: Some(triangle::write_node_ele) },
    FormatInfo { format: Format::Gmsh, extensions: &["msh"], reader: Reader::Bytes(gmsh::parse), writer: Some(gmsh::write_msh41) },
    FormatInfo { format: Format::Obj, extensions: &["obj"], reader: Reader::Bytes(obj::parse), writer: None },
    FormatInfo { format: Format::Off, extensions: &["off"], reader: Reader::Bytes(off::parse), writer: Some(off::write_off) },
    FormatInfo { format: Format::Vtu, extensions: &["vtu"], reader: Reader::None, writer: Some(vtu::write_vtu) },
];

/// The extensions that can be written, for messages: `.json, .node/.ele, ...`.
fn writable() -> String {
    let names: Vec<String> = FORMATS
        .iter()
        .filter(|f| f.writer.is_some())
        .map(|f| f.extensions.iter().map(|e| format!(".{e}")).collect::<Vec<_>>().join("/"))
        .collect();
    names.join(", ")
}

/// Detects the format and runs its reader.
pub(crate) fn read_raw(path: &Path, options: &LoadOptions, points_only: bool) -> Result<(RawMesh, Format), IoError> {
    let format = match options.format {
        Some(f) => f,
        None => Format::detect(path).ok_or_else(|| IoError::UnknownFormat {
            path: path.to_path_buf(),
        })?,
    };
    let raw = match format.info().reader {
        Reader::Bytes(parse) => parse(path, &read_input(path, max_input_bytes())?)?,
        Reader::Files(read) => read(path, options, points_only)?,
        Reader::None => {
            return Err(IoError::Unsupported {
                path: path.to_path_buf(),
                what: format!("reading .{} is not supported (it is an output format)", format.info().extensions[0]),
            })
        }
    };
    Ok((raw, format))
}

/// Writes a mesh, choosing the format from the extension: `.json`, `.node` or `.ele` (writes
/// both), `.msh` (4.1), `.vtu`. Weights always go along; `fields` go where the format can hold
/// them (all of them in JSON, `.vtu` and `.msh`; as attributes in `.node`/`.ele`).
///
/// ```
/// let mesh = hotmesh::testmeshes::fig51();
/// let path = std::env::temp_dir().join(format!("hotmesh-save-doc-{}.json", std::process::id()));
/// hotmesh::io::save(&path, &mesh, &[])?;
/// // An extension no format has is refused before anything is written.
/// assert!(hotmesh::io::save(path.with_extension("xyz"), &mesh, &[]).is_err());
/// # Ok::<(), hotmesh::io::IoError>(())
/// ```
pub fn save(path: impl AsRef<Path>, mesh: &LabeledMesh, fields: &[Field]) -> Result<(), IoError> {
    let path = path.as_ref();
    check_fields(path, mesh, fields)?;
    let Some(format) = Format::of_extension(path) else {
        return Err(IoError::UnknownFormat { path: path.to_path_buf() });
    };
    match format.info().writer {
        Some(write) => write(path, mesh, fields),
        None => Err(IoError::Unsupported {
            path: path.to_path_buf(),
            what: format!("this format is read-only here; write {}", writable()),
        }),
    }
}
