//! Mesh files: one module per format. Every reader returns a typed [`IoError`] whose `Display`
//! starts with `path:line: ` and says what was expected; no input makes a reader panic.
//!
//! | format | read | write | notes |
//! |---|---|---|---|
//! | JSON `{"points", "weights"?, "triangles"}` | yes | yes | 0-based |
//! | reference three-file text (`PREFIX_points.txt` …) | yes | no | 1-based |
//! | Shewchuk's Triangle `.node` / `.ele` | yes | yes | base from the first node number |
//! | Gmsh `.msh` 2.2 and 4.1, ASCII and binary | yes | 4.1 ASCII | triangles (type 9 by its corners); `$NodeData "weight"` |
//! | Wavefront `.obj` | yes | no | z ignored, polygons fanned |
//! | `.off` | yes | yes (unweighted meshes) | z ignored (written 0), polygons fanned |
//! | VTK `.vtu` (ASCII XML) | no | yes | point and cell fields |
//!
//! [`load`] detects the format, normalizes the orientation ([SPEC §8](crate::docs::spec): the reference example is
//! clockwise) and collects notices in [`Loaded::warnings`]; [`load_from`] and [`load_str`] read
//! a single-file format from any reader or string. [`save`] dispatches on the extension. The
//! table of formats is [`FORMATS`] (`format.rs`); errors are in `error.rs`, the validation of
//! what a reader produced in `raw.rs`.
//!
//! ```
//! use hotmesh::io::{load, save, LoadOptions};
//!
//! let mesh = hotmesh::testmeshes::fig51();
//! let dir = std::env::temp_dir().join(format!("hotmesh-io-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir)?;
//! for name in ["fig51.json", "fig51.msh", "fig51.node"] {
//!     let path = dir.join(name);
//!     save(&path, &mesh, &[])?;
//!     let back = load(&path, &LoadOptions::default())?;
//!     assert_eq!(back.mesh.n_triangles(), mesh.n_triangles());
//! }
//! // Bad input is a typed error naming the file and line, never a panic.
//! std::fs::write(dir.join("bad.json"), "{\"points\": [[0, 0], [1]]}")?;
//! let err = load(dir.join("bad.json"), &LoadOptions::default()).unwrap_err();
//! assert!(err.to_string().contains("bad.json"));
//! std::fs::remove_dir_all(&dir)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod error;
mod format;
mod gmsh;
mod gmsh_binary;
mod json;
mod json_scan;
mod locations;
mod obj;
mod off;
mod raw;
mod reference;
mod summary;
mod text;
mod triangle;
mod vtu;

use crate::mesh::{LabeledMesh, OrientationReport};
use std::path::Path;

pub use error::{IndexBase, IoError, ParseError, ParseErrorKind};
pub use summary::{InputProvenance, MeshInfo, OrientationCounts, WeightRange};
use format::read_raw;
pub use format::{save, Format, FormatInfo, Writer, FORMATS};
pub(crate) use format::Reader;
pub use gmsh::write_msh41;
pub use gmsh_binary::write_msh41_binary;
pub use json::write_json;
pub use triangle::write_node_ele;
pub use off::write_off;
pub use locations::Locations;
pub(crate) use locations::Loc;
pub(crate) use raw::{Indices, RawMesh};
pub use vtu::{write_vtu, write_vtu_with_edges};

/// How to read a mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadOptions {
    /// Force a format instead of detecting it from the path.
    pub format: Option<Format>,
    /// Triangle `.node`: which node attribute (0-based) carries the weight. `None`: weights zero
    /// (a notice is emitted when the file has attributes).
    pub node_weight_attribute: Option<usize>,
    /// Reorient the triangles consistently and counter-clockwise (default true).
    pub normalize_orientation: bool,
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions {
            format: None,
            node_weight_attribute: None,
            normalize_orientation: true,
        }
    }
}

/// A loaded mesh, what normalization changed, and the notices collected while reading.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The mesh, oriented counter-clockwise.
    pub mesh: LabeledMesh,
    /// What orienting it changed.
    pub orientation: OrientationReport,
    /// Notices: ignored elements, fanned polygons, zero-area triangles, unused vertices, flips.
    /// Each starts with `path:line: ` where a line is known.
    pub warnings: Vec<String>,
    /// What was read, e.g. `reference format: HOT_fig1_{points,weights,triangles}.txt`.
    pub source: String,
    /// The format it was read as.
    pub format: Format,
    /// Where each triangle and vertex was read, for messages about them after loading.
    pub locations: Locations,
}

/// Reads a mesh, detecting its format.
///
/// ```
/// use hotmesh::io::{load, LoadOptions};
/// let path = std::env::temp_dir().join(format!("hotmesh-load-doc-{}.node", std::process::id()));
/// hotmesh::io::save(&path, &hotmesh::testmeshes::fig51(), &[])?; // Triangle's .node/.ele pair
/// let loaded = load(&path, &LoadOptions::default())?;
/// assert_eq!(loaded.mesh.n_vertices(), hotmesh::testmeshes::fig51().n_vertices());
/// println!("{}: {} warnings", loaded.source, loaded.warnings.len());
/// # Ok::<(), hotmesh::Error>(())
/// ```
pub fn load(path: impl AsRef<Path>, options: &LoadOptions) -> Result<Loaded, IoError> {
    let (raw, format) = read_raw(path.as_ref(), options, false)?;
    raw.finish(format, options)
}

/// Reads a mesh of a single-file format (JSON, Gmsh, OBJ, OFF) from any reader; `name` stands
/// for the file in messages (`name:line: ...`). The same size limit as files applies
/// ([`max_input_bytes`]). Formats made of several files are refused.
pub fn load_from(mut reader: impl std::io::Read, format: Format, name: &str, options: &LoadOptions) -> Result<Loaded, IoError> {
    let path = Path::new(name);
    let Reader::Bytes(parse) = format.info().reader else {
        return Err(IoError::Unsupported {
            path: path.to_path_buf(),
            what: format!("{format:?} is read from files (several, or by name), not from a stream"),
        });
    };
    use std::io::Read;
    let limit = max_input_bytes();
    let mut bytes = Vec::new();
    reader.by_ref().take(limit.saturating_add(1)).read_to_end(&mut bytes).map_err(|e| IoError::read(path, e))?;
    if bytes.len() as u64 > limit {
        return Err(IoError::TooLarge { path: path.to_path_buf(), limit });
    }
    parse(path, &bytes)?.finish(format, options)
}

/// [`load_from`] a string.
pub fn load_str(text: &str, format: Format, name: &str, options: &LoadOptions) -> Result<Loaded, IoError> {
    load_from(text.as_bytes(), format, name, options)
}

/// The weighted points of a file, for `regular`: any mesh format, with or without triangles
/// (those present are ignored, not checked): a `.node` without `.ele`, a face-less OBJ, JSON
/// with `"triangles": []` or none. Returns the points, the weights (zero when absent) and the
/// notices.
pub fn load_points(path: impl AsRef<Path>, options: &LoadOptions) -> Result<(Vec<[f64; 2]>, Vec<f64>, Vec<String>), IoError> {
    read_raw(path.as_ref(), options, true)?.0.into_points()
}

/// A named per-vertex or per-triangle array for writers that carry fields.
#[derive(Clone, Copy, Debug)]
pub struct Field<'a> {
    /// Its name in the file.
    pub name: &'a str,
    /// Per vertex or per triangle.
    pub location: FieldLocation,
    /// One value per vertex or triangle.
    pub values: &'a [f64],
}

/// Whether a field has one value per vertex or per triangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FieldLocation {
    /// One value per vertex.
    Point,
    /// One value per triangle.
    Cell,
}

impl<'a> Field<'a> {
    /// A per-vertex field.
    pub fn point(name: &'a str, values: &'a [f64]) -> Self {
        Field {
            name,
            location: FieldLocation::Point,
            values,
        }
    }
    /// A per-triangle field.
    pub fn cell(name: &'a str, values: &'a [f64]) -> Self {
        Field {
            name,
            location: FieldLocation::Cell,
            values,
        }
    }
}

/// Checks every field's length against the mesh.
pub(crate) fn check_fields(
    path: &Path,
    mesh: &LabeledMesh,
    fields: &[Field],
) -> Result<(), IoError> {
    for f in fields {
        let (expected, per) = match f.location {
            FieldLocation::Point => (mesh.n_vertices(), "vertex"),
            FieldLocation::Cell => (mesh.n_triangles(), "triangle"),
        };
        if f.values.len() != expected {
            return Err(IoError::FieldLength {
                path: path.to_path_buf(),
                name: f.name.to_string(),
                got: f.values.len(),
                expected,
                per,
            });
        }
    }
    Ok(())
}


/// Formats an f64 so that it reads back bit for bit (shortest round-trip form).
pub(crate) fn fmt_f64(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        }
    } else {
        format!("{x:?}")
    }
}

/// Writes a whole file, mapping the error to [`IoError::Io`].
pub(crate) fn write_file(path: &Path, text: &str) -> Result<(), IoError> {
    std::fs::write(path, text).map_err(|e| IoError::write(path, e))
}

/// The default of [`max_input_bytes`]: 2 GiB, several times the largest mesh the CLI is meant
/// for (a 1M-point JSON mesh is about 80 MB).
pub const DEFAULT_MAX_INPUT_BYTES: u64 = 2 << 30;

/// The largest input a reader accepts: `HOTMESH_MAX_INPUT_BYTES` when set to a number, else
/// [`DEFAULT_MAX_INPUT_BYTES`]. Inputs are streamed up to it, so an endless input fails fast
/// instead of filling the memory.
pub fn max_input_bytes() -> u64 {
    std::env::var("HOTMESH_MAX_INPUT_BYTES")
        .ok()
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or(DEFAULT_MAX_INPUT_BYTES)
}

/// An input file's bytes: mapped from the page cache where the file is large, read otherwise.
pub(crate) enum Input {
    /// A large regular file, mapped read-only: no copy of its bytes and no fresh memory for
    /// them (on a 57 MB mesh, the copy and the page faults of its buffer were a third of
    /// `hotmesh info`'s time).
    Mapped(memmap2::Mmap),
    /// A small file, or one that cannot be mapped (a pipe, a special file), read whole.
    Read(Vec<u8>),
}

impl std::ops::Deref for Input {
    type Target = [u8];
    fn deref(&self) -> &[u8] {
        match self {
            Input::Mapped(m) => m,
            Input::Read(v) => v,
        }
    }
}

/// Files from this size on are mapped ([`Input::Mapped`]).
const MAP_FROM_BYTES: u64 = 1 << 20;

/// Reads at most `limit` bytes (a larger input is [`IoError::TooLarge`]).
pub(crate) fn read_input(path: &Path, limit: u64) -> Result<Input, IoError> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(|e| IoError::read(path, e))?;
    let metadata = file.metadata().map_err(|e| IoError::read(path, e))?;
    if metadata.is_dir() {
        return Err(IoError::read(path, std::io::Error::other("is a directory")));
    }
    if metadata.is_file() && metadata.len() > limit {
        return Err(IoError::TooLarge { path: path.to_path_buf(), limit });
    }
    if metadata.is_file() && metadata.len() >= MAP_FROM_BYTES {
        // SAFETY: the map is read-only and private to this process; what it cannot guard
        // against is another process truncating the file while it is read (then the read
        // faults), the accepted risk of every tool that maps its inputs.
        if let Ok(map) = unsafe { memmap2::Mmap::map(&file) } {
            return Ok(Input::Mapped(map));
        }
    }
    // The file's size up front: read into one block, not a vector grown by doubling (each
    // growth a copy of everything read so far).
    let size = metadata.len().min(limit);
    let mut bytes = Vec::with_capacity(usize::try_from(size).unwrap_or(0).saturating_add(1));
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| IoError::read(path, e))?;
    if bytes.len() as u64 > limit {
        return Err(IoError::TooLarge { path: path.to_path_buf(), limit });
    }
    Ok(Input::Read(bytes))
}

/// Reads a whole file as text, mapping the error to [`IoError::Io`]. A UTF-8 byte-order mark
/// is dropped (Windows editors write one; left in, it would glue itself to the first token).
pub(crate) fn read_file(path: &Path) -> Result<String, IoError> {
    decode_text(path, &read_input(path, max_input_bytes())?).map(str::to_owned)
}

/// The bytes of an input (named `path` in messages) as text: a UTF-8 byte-order mark dropped,
/// invalid UTF-8 an error naming its line.
pub(crate) fn decode_text<'a>(path: &Path, bytes: &'a [u8]) -> Result<&'a str, IoError> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    std::str::from_utf8(bytes).map_err(|e| {
        // Name the line of the first invalid byte.
        let good = &bytes[..e.valid_up_to()];
        let line = 1 + good.iter().filter(|&&b| b == b'\n').count();
        IoError::Parse(ParseError {
            path: path.to_path_buf(),
            line,
            kind: ParseErrorKind::Malformed {
                expected: "UTF-8 text".into(),
                found: "invalid byte sequence (binary file?)".into(),
            },
        })
    })
}



#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fmt_f64_round_trips() {
        for x in [0.1, 1e300, -2.5e-310, 3.0, 1.0 / 3.0] {
            assert_eq!(fmt_f64(x).parse::<f64>().unwrap().to_bits(), x.to_bits());
        }
    }

    #[test]
    fn a_mapped_file_reads_as_the_same_bytes_read_whole() {
        // Large enough to be mapped: the mesh is the one a stream of the same bytes gives.
        let mesh = crate::testmeshes::jittered_grid(5, 120, 120, 0.25, 0.01);
        let path = std::env::temp_dir().join(format!("hotmesh-mapped-{}.json", std::process::id()));
        save(&path, &mesh, &[]).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert!(bytes.len() as u64 >= MAP_FROM_BYTES, "{} bytes: too small to be mapped", bytes.len());
        let input = read_input(&path, max_input_bytes()).unwrap();
        assert!(matches!(input, Input::Mapped(_)));
        assert_eq!(&*input, &bytes[..]);
        let mapped = load(&path, &LoadOptions::default()).unwrap().mesh;
        let streamed = load_from(&bytes[..], Format::Json, "stream.json", &LoadOptions::default()).unwrap().mesh;
        assert_eq!(mapped.labels.points, streamed.labels.points);
        assert_eq!(mapped.topology.triangles(), streamed.topology.triangles());
        // Over the limit, refused before anything is read or mapped.
        assert!(matches!(read_input(&path, 10), Err(IoError::TooLarge { limit: 10, .. })));
        std::fs::remove_file(&path).ok();
    }

    #[test]
    fn detects_formats() {
        assert_eq!(Format::detect(Path::new("a/b.MSH")), Some(Format::Gmsh));
        assert_eq!(Format::detect(Path::new("a/b.ele")), Some(Format::Triangle));
        assert_eq!(
            Format::detect(Path::new("a/b_points.txt")),
            Some(Format::Reference)
        );
        assert_eq!(Format::detect(Path::new("a/b.xyz")), None);
    }
}
