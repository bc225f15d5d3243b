//! Mesh files: one module per format. Every reader returns a typed [`IoError`] whose `Display`
//! starts with `path:line: ` and says what was expected; no input makes a reader panic.
//!
//! | format | read | write | notes |
//! |---|---|---|---|
//! | JSON `{"points", "weights"?, "triangles"}` | yes | yes | 0-based |
//! | reference three-file text (`PREFIX_points.txt` …) | yes | no | 1-based |
//! | Shewchuk's Triangle `.node` / `.ele` | yes | yes | base from the first node number |
//! | Gmsh `.msh` 2.2 and 4.1, ASCII and binary | yes | 4.1 ASCII | triangles (type 9 by its corners); `$NodeData "weight"` |
//! | Wavefront `.obj`, `.off` | yes | no | z ignored, polygons fanned |
//! | VTK `.vtu` (ASCII XML) | no | yes | point and cell fields |
//!
//! [`load`] detects the format, normalizes the orientation (SPEC §8: the reference example is
//! clockwise) and collects notices in [`Loaded::warnings`]. [`save`] dispatches on the extension.

mod gmsh;
mod gmsh_binary;
mod json;
mod obj;
mod off;
mod reference;
mod text;
mod triangle;
mod vtu;

use crate::mesh::{LabeledMesh, MeshError, OrientationReport};
use std::fmt;
use std::path::{Path, PathBuf};

pub use gmsh::write_msh41;
pub use json::write_json;
pub use triangle::write_node_ele;
pub use vtu::{write_vtu, write_vtu_with_edges};

/// Why a mesh file could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// The file could not be opened, read or written. (`cause` is not a `source`: it is part of
    /// this message, so an error chain does not print it twice.)
    #[error("{}: {action}: {cause}", path.display())]
    Io {
        path: PathBuf,
        action: &'static str,
        cause: std::io::Error,
    },
    /// The input is larger than [`max_input_bytes`] (an endless stream such as `/dev/zero`).
    #[error("{}: the input is larger than {limit} bytes; raise the limit with HOTMESH_MAX_INPUT_BYTES", path.display())]
    TooLarge { path: PathBuf, limit: u64 },
    /// The content is wrong at a known line.
    #[error(transparent)]
    Parse(#[from] ParseError),
    /// The extension names no format this module knows.
    #[error("{}: unknown mesh format (expected .json, .node, .ele, .msh, .obj, .off, or a PREFIX with PREFIX_points.txt beside it; .vtu is written, not read)", path.display())]
    UnknownFormat { path: PathBuf },
    /// The format can be written but not read (or the reverse).
    #[error("{}: {what}", path.display())]
    Unsupported { path: PathBuf, what: String },
    /// A field passed to a writer does not match the mesh.
    #[error("{}: field {name:?} has {got} values, expected {expected} (one per {per})", path.display())]
    FieldLength {
        path: PathBuf,
        name: String,
        got: usize,
        expected: usize,
        per: &'static str,
    },
}

impl IoError {
    /// The line the error is about, when it is about one.
    pub fn line(&self) -> Option<usize> {
        match self {
            IoError::Parse(p) => Some(p.line),
            _ => None,
        }
    }
    /// The file the error is about.
    pub fn path(&self) -> &Path {
        match self {
            IoError::Io { path, .. }
            | IoError::TooLarge { path, .. }
            | IoError::UnknownFormat { path }
            | IoError::Unsupported { path, .. }
            | IoError::FieldLength { path, .. } => path,
            IoError::Parse(p) => &p.path,
        }
    }
    pub(crate) fn read(path: &Path, source: std::io::Error) -> Self {
        IoError::Io {
            path: path.to_path_buf(),
            action: "cannot read",
            cause: source,
        }
    }
    pub(crate) fn write(path: &Path, source: std::io::Error) -> Self {
        IoError::Io {
            path: path.to_path_buf(),
            action: "cannot write",
            cause: source,
        }
    }
}

/// A fault at `path:line`. Lines are 1-based; line 0 is never used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}:{line}: {kind}", path.display())]
pub struct ParseError {
    pub path: PathBuf,
    pub line: usize,
    pub kind: ParseErrorKind,
}

/// Whether a file's vertex indices count from 0 or from 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IndexBase {
    Zero,
    One,
}

impl fmt::Display for IndexBase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            IndexBase::Zero => "0-based",
            IndexBase::One => "1-based",
        })
    }
}

/// What was wrong at the line of a [`ParseError`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParseErrorKind {
    #[error("expected {expected}, found {}", short(.found))]
    Malformed { expected: String, found: String },
    #[error(
        "{what} is not finite ({}); every coordinate and weight must be a finite number", short(.found)
    )]
    NotFinite { what: &'static str, found: String },
    #[error("expected {expected}, found end of file")]
    UnexpectedEof { expected: String },
    #[error("{what}: the header says {expected}, the file has {got}")]
    CountMismatch {
        what: String,
        expected: usize,
        got: usize,
    },
    #[error("{what}: {detail}")]
    Header { what: String, detail: String },
    #[error("vertex index {index} is out of range: the file is {base} and has {n_vertices} vertices{hint}")]
    IndexOutOfRange {
        index: i64,
        base: IndexBase,
        n_vertices: usize,
        hint: String,
    },
    #[error("node tag {tag} is not defined in $Nodes")]
    UnknownNodeTag { tag: i64 },
    #[error("vertex index 0 in a 1-based file{hint}")]
    ZeroIndexInOneBased { hint: String },
    #[error("a triangle repeats a vertex: {vertices:?} (as written in the file)")]
    RepeatedVertex { vertices: [i64; 3] },
    #[error("edge {edge:?} (as written) is shared by more than two triangles; the others are at lines {others:?}")]
    NonManifoldEdge { edge: [i64; 2], others: Vec<usize> },
    #[error("{got} weights for {expected} points (from {points_file}); need one weight per point")]
    WeightCount {
        got: usize,
        expected: usize,
        points_file: String,
    },
    #[error(
        "the triangles cannot be oriented consistently (a Möbius-like strip through this triangle)"
    )]
    NonOrientable,
    #[error("no triangles in the file")]
    NoTriangles,
    #[error("this triangle repeats the one at line {first} (the same three vertices, in either orientation)")]
    DuplicateTriangle { first: usize },
    #[error("vertex {vertex:?} (as written) is a bow-tie: this triangle and the one at line {other} meet only at it")]
    BowTie { vertex: i64, other: usize },
    #[error("{0}")]
    Json(String),
    #[error("{0}")]
    Unsupported(String),
}

/// A token as messages quote it: at most 40 characters (a 10,000-digit number is not echoed).
fn short(token: &str) -> String {
    const MAX: usize = 40;
    match token.char_indices().nth(MAX) {
        None => format!("{token:?}"),
        Some((cut, _)) => format!("{:?}... ({} characters)", &token[..cut], token.chars().count()),
    }
}

/// A file format, detected from the path or forced by [`LoadOptions::format`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Format {
    Json,
    /// The reference program's `PREFIX_{points,weights,triangles}.txt`.
    Reference,
    /// Shewchuk's Triangle `.node` + `.ele`.
    Triangle,
    /// Gmsh `.msh`, version 2.2 or 4.1, ASCII.
    Gmsh,
    Obj,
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
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        Some(match ext.as_str() {
            "json" => Format::Json,
            "node" | "ele" => Format::Triangle,
            "msh" => Format::Gmsh,
            "obj" => Format::Obj,
            "off" => Format::Off,
            "vtu" => Format::Vtu,
            _ => return None,
        })
    }
}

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
    pub mesh: LabeledMesh,
    pub orientation: OrientationReport,
    /// Notices: ignored elements, fanned polygons, zero-area triangles, unused vertices, flips.
    /// Each starts with `path:line: ` where a line is known.
    pub warnings: Vec<String>,
    /// What was read, e.g. `reference format: HOT_fig1_{points,weights,triangles}.txt`.
    pub source: String,
    pub format: Format,
    /// Where each triangle and vertex was read, for messages about them after loading.
    pub locations: Locations,
}

/// The file and line of every triangle and vertex of a [`Loaded`] mesh.
#[derive(Clone, Debug, Default)]
pub struct Locations {
    files: Vec<PathBuf>,
    triangles: Vec<Loc>,
    vertices: Vec<Loc>,
}

impl Locations {
    fn at(&self, loc: Option<&Loc>) -> Option<String> {
        let l = loc?;
        Some(format!("{}:{}", self.files.get(l.file)?.display(), l.line))
    }
    /// `path:line` of triangle `t` (0-based, in load order).
    pub fn triangle(&self, t: usize) -> Option<String> {
        self.at(self.triangles.get(t))
    }
    /// `path:line` of vertex `v`.
    pub fn vertex(&self, v: usize) -> Option<String> {
        self.at(self.vertices.get(v))
    }
}

/// Reads a mesh, detecting its format.
pub fn load(path: impl AsRef<Path>, options: &LoadOptions) -> Result<Loaded, IoError> {
    let (raw, format) = read_raw(path.as_ref(), options, false)?;
    raw.finish(format, options)
}

/// The weighted points of a file, for `regular`: any mesh format, with or without triangles
/// (those present are ignored, not checked): a `.node` without `.ele`, a face-less OBJ, JSON
/// with `"triangles": []` or none. Returns the points, the weights (zero when absent) and the
/// notices.
pub fn load_points(path: impl AsRef<Path>, options: &LoadOptions) -> Result<(Vec<[f64; 2]>, Vec<f64>, Vec<String>), IoError> {
    read_raw(path.as_ref(), options, true)?.0.into_points()
}

/// Detects the format and runs its reader.
fn read_raw(path: &Path, options: &LoadOptions, points_only: bool) -> Result<(RawMesh, Format), IoError> {
    let format = match options.format {
        Some(f) => f,
        None => Format::detect(path).ok_or_else(|| IoError::UnknownFormat {
            path: path.to_path_buf(),
        })?,
    };
    let raw = match format {
        Format::Json => json::read(path)?,
        Format::Reference => reference::read(path)?,
        Format::Triangle => triangle::read(path, options, points_only)?,
        Format::Gmsh => gmsh::read(path)?,
        Format::Obj => obj::read(path)?,
        Format::Off => off::read(path)?,
        Format::Vtu => {
            return Err(IoError::Unsupported {
                path: path.to_path_buf(),
                what: "reading .vtu is not supported (it is an output format)".into(),
            })
        }
    };
    Ok((raw, format))
}

/// A named per-vertex or per-triangle array for writers that carry fields.
#[derive(Clone, Copy, Debug)]
pub struct Field<'a> {
    pub name: &'a str,
    pub location: FieldLocation,
    pub values: &'a [f64],
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FieldLocation {
    /// One value per vertex.
    Point,
    /// One value per triangle.
    Cell,
}

impl<'a> Field<'a> {
    pub fn point(name: &'a str, values: &'a [f64]) -> Self {
        Field {
            name,
            location: FieldLocation::Point,
            values,
        }
    }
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

/// Writes a mesh, choosing the format from the extension: `.json`, `.node` or `.ele` (writes
/// both), `.msh` (4.1), `.vtu`. Weights always go along; `fields` go where the format can hold
/// them (all of them in JSON, `.vtu` and `.msh`; as attributes in `.node`/`.ele`).
pub fn save(path: impl AsRef<Path>, mesh: &LabeledMesh, fields: &[Field]) -> Result<(), IoError> {
    let path = path.as_ref();
    check_fields(path, mesh, fields)?;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("json") => write_json(path, mesh, fields),
        Some("node") | Some("ele") => write_node_ele(path, mesh, fields),
        Some("msh") => write_msh41(path, mesh, fields),
        Some("vtu") => write_vtu(path, mesh, fields),
        Some("obj") | Some("off") | Some("txt") => Err(IoError::Unsupported {
            path: path.to_path_buf(),
            what: "this format is read-only here; write .json, .node/.ele, .msh or .vtu".into(),
        }),
        _ => Err(IoError::UnknownFormat {
            path: path.to_path_buf(),
        }),
    }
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

/// Reads at most `limit` bytes (a larger input is [`IoError::TooLarge`]).
pub(crate) fn read_bytes(path: &Path, limit: u64) -> Result<Vec<u8>, IoError> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(|e| IoError::read(path, e))?;
    if file.metadata().is_ok_and(|m| m.is_dir()) {
        return Err(IoError::read(path, std::io::Error::other("is a directory")));
    }
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| IoError::read(path, e))?;
    if bytes.len() as u64 > limit {
        return Err(IoError::TooLarge { path: path.to_path_buf(), limit });
    }
    Ok(bytes)
}

/// The first `n` bytes of a file (all of it when shorter).
pub(crate) fn read_head(path: &Path, n: u64) -> Result<Vec<u8>, IoError> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(|e| IoError::read(path, e))?;
    let mut bytes = Vec::new();
    file.take(n).read_to_end(&mut bytes).map_err(|e| IoError::read(path, e))?;
    Ok(bytes)
}

/// Reads a whole file as text, mapping the error to [`IoError::Io`]. A UTF-8 byte-order mark
/// is dropped (Windows editors write one; left in, it would glue itself to the first token).
pub(crate) fn read_file(path: &Path) -> Result<String, IoError> {
    let mut bytes = read_bytes(path, max_input_bytes())?;
    if bytes.starts_with(b"\xEF\xBB\xBF") {
        bytes.drain(..3);
    }
    String::from_utf8(bytes).map_err(|e| {
        // Name the line of the first invalid byte.
        let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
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

/// Where something was read: an index into [`RawMesh::files`] and a 1-based line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub(crate) struct Loc {
    pub file: usize,
    pub line: usize,
}

/// How triangle indices in a [`RawMesh`] are to be read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Indices {
    /// Raw file indices in this base, checked (and base confusion diagnosed) by `finish`.
    Base(IndexBase),
    /// Already resolved to 0-based positions by the reader (Gmsh tags, OBJ negatives); still
    /// checked for range.
    Resolved,
}

/// What a reader produces: arrays plus where each entry came from, before validation.
#[derive(Debug, Default)]
pub(crate) struct RawMesh {
    pub files: Vec<PathBuf>,
    pub points: Vec<[f64; 2]>,
    pub weights: Option<Vec<f64>>,
    /// Triangles as written (raw indices when `indices` is `Base`).
    pub triangles: Vec<[i64; 3]>,
    /// Triangles as written in the file, for messages (same as `triangles` unless resolved).
    pub written: Vec<[i64; 3]>,
    pub tri_locs: Vec<Loc>,
    pub point_locs: Vec<Loc>,
    pub warnings: Vec<String>,
    pub source: String,
    pub indices: Option<Indices>,
    /// The largest |z| read and its line, for the one notice that z was dropped.
    pub max_z: Option<(f64, usize)>,
}

impl RawMesh {
    pub fn new(files: Vec<PathBuf>, indices: Indices) -> Self {
        RawMesh {
            files,
            indices: Some(indices),
            ..Default::default()
        }
    }

    pub fn err(&self, loc: Loc, kind: ParseErrorKind) -> IoError {
        IoError::Parse(ParseError {
            path: self.files[loc.file].clone(),
            line: loc.line,
            kind,
        })
    }

    pub fn at(&self, loc: Loc) -> String {
        format!("{}:{}", self.files[loc.file].display(), loc.line)
    }

    /// Records a z coordinate that is dropped (the meshes are planar).
    pub fn note_z(&mut self, z: f64, line: usize) {
        if z != 0.0 && self.max_z.is_none_or(|(m, _)| z.abs() > m) {
            self.max_z = Some((z.abs(), line));
        }
    }

    /// The points and weights alone, for inputs whose triangles are not wanted (`regular`):
    /// no triangle is required, and those present are not checked.
    pub fn into_points(self) -> Result<(Vec<[f64; 2]>, Vec<f64>, Vec<String>), IoError> {
        let n = self.points.len();
        let weights = self.weights.clone().unwrap_or_else(|| vec![0.0; n]);
        let labels = crate::mesh::Labels::new(self.points.clone(), weights).map_err(|e| self.map_mesh_error(e))?;
        let mut warnings = self.warnings.clone();
        warnings.extend(self.z_notice());
        Ok((labels.points, labels.weights, warnings))
    }

    fn z_notice(&self) -> Option<String> {
        self.max_z.map(|(z, line)| {
            format!(
                "{}: z coordinates dropped (the mesh is read as planar); the largest |z| is {z:e}, at line {line}",
                self.files[0].display()
            )
        })
    }

    pub fn push_triangle(&mut self, raw: [i64; 3], written: [i64; 3], loc: Loc) {
        self.triangles.push(raw);
        self.written.push(written);
        self.tri_locs.push(loc);
    }

    /// Converts indices, validates, builds the mesh, normalizes orientation, collects warnings.
    pub fn finish(mut self, format: Format, options: &LoadOptions) -> Result<Loaded, IoError> {
        let n = self.points.len();
        if self.triangles.is_empty() {
            let loc = Loc {
                file: self.files.len() - 1,
                line: 1,
            };
            return Err(self.err(loc, ParseErrorKind::NoTriangles));
        }
        let indices = self.indices.unwrap_or(Indices::Resolved);
        let (min, max) = self
            .triangles
            .iter()
            .flatten()
            .fold((i64::MAX, i64::MIN), |(a, b), &i| (a.min(i), b.max(i)));
        let mut tris = Vec::with_capacity(self.triangles.len());
        for (t, raw) in self.triangles.iter().enumerate() {
            let loc = self.tri_locs[t];
            let mut tri = [0usize; 3];
            for (slot, &i) in raw.iter().enumerate() {
                let zero_based = match indices {
                    Indices::Base(IndexBase::One) => {
                        if i == 0 {
                            let hint = if max < n as i64 {
                                format!(
                                    "; the indices run from {min} to {max} for {n} vertices, so the file looks 0-based"
                                )
                            } else {
                                String::new()
                            };
                            return Err(self.err(loc, ParseErrorKind::ZeroIndexInOneBased { hint }));
                        }
                        i.saturating_sub(1)
                    }
                    Indices::Base(IndexBase::Zero) | Indices::Resolved => i,
                };
                if zero_based < 0 || zero_based >= n as i64 {
                    let base = match indices {
                        Indices::Base(b) => b,
                        Indices::Resolved => IndexBase::Zero,
                    };
                    let hint = match indices {
                        Indices::Base(IndexBase::Zero) if i == n as i64 && min >= 1 => format!(
                            "; the indices run from {min} to {max}, so the file looks 1-based"
                        ),
                        _ => String::new(),
                    };
                    return Err(self.err(
                        loc,
                        ParseErrorKind::IndexOutOfRange {
                            index: i,
                            base,
                            n_vertices: n,
                            hint,
                        },
                    ));
                }
                tri[slot] = zero_based as usize;
            }
            tris.push(tri);
        }
        let weights = self.weights.take();
        let mut mesh = LabeledMesh::from_arrays(&self.points, weights.as_deref(), &tris)
            .map_err(|e| self.map_mesh_error(e))?;
        if let Some((v, [t0, t1])) = mesh.topology.bowtie_vertex() {
            return Err(self.map_mesh_error(MeshError::BowTie { vertex: v.index(), triangles: [t0.index(), t1.index()] }));
        }
        let mut warnings = std::mem::take(&mut self.warnings);
        warnings.extend(self.z_notice());
        // One line per kind of notice, however many items: a 1M-point file must not print 1M.
        let zero = mesh.zero_area_triangles();
        if let Some(first) = zero.first() {
            let listed: Vec<String> = zero.iter().take(5).map(|t| format!("{:?}", self.written[t.index()])).collect();
            warnings.push(format!(
                "{}: {} triangle(s) of zero area: {}{} (as written)",
                self.at(self.tri_locs[first.index()]),
                zero.len(),
                listed.join(", "),
                if zero.len() > 5 { ", ..." } else { "" }
            ));
        }
        let unused = mesh.topology.unreferenced_vertices();
        if let Some(first) = unused.first() {
            let at = match self.point_locs.get(first.index()) {
                Some(&l) => self.at(l),
                None => self.files[0].display().to_string(),
            };
            let listed: Vec<String> = unused.iter().take(10).map(|v| v.index().to_string()).collect();
            warnings.push(format!(
                "{at}: {} vertex/vertices not used by any triangle (0-based: {}{})",
                unused.len(),
                listed.join(", "),
                if unused.len() > 10 { ", ..." } else { "" }
            ));
        }
        let orientation = if options.normalize_orientation {
            let report = mesh
                .normalize_orientation()
                .map_err(|e| self.map_mesh_error(e))?;
            if !report.flipped.is_empty() {
                warnings.push(format!(
                    "{}: orientation normalized: reversed {} of {} triangles to make them counter-clockwise (y up)",
                    self.files[self.files.len() - 1].display(),
                    report.flipped.len(),
                    mesh.n_triangles()
                ));
            }
            if !report.inverted.is_empty() {
                let lines: Vec<String> = report
                    .inverted
                    .iter()
                    .take(10)
                    .map(|t| self.tri_locs[t.index()].line.to_string())
                    .collect();
                warnings.push(format!(
                    "{}: {} triangles remain inverted after normalization (lines {}{})",
                    self.files[self.files.len() - 1].display(),
                    report.inverted.len(),
                    lines.join(", "),
                    if report.inverted.len() > 10 {
                        ", ..."
                    } else {
                        ""
                    }
                ));
            }
            report
        } else {
            OrientationReport::default()
        };
        Ok(Loaded {
            mesh,
            orientation,
            warnings,
            source: self.source,
            format,
            locations: Locations { files: self.files, triangles: self.tri_locs, vertices: self.point_locs },
        })
    }

    /// Maps a [`MeshError`], which names triangle indices, back to the file line of that triangle.
    fn map_mesh_error(&self, e: MeshError) -> IoError {
        let tri_loc = |t: usize| self.tri_locs.get(t).copied().unwrap_or_default();
        match e {
            MeshError::RepeatedVertex { triangle, .. } => self.err(
                tri_loc(triangle),
                ParseErrorKind::RepeatedVertex {
                    vertices: self.written[triangle],
                },
            ),
            MeshError::NonManifoldEdge { edge, triangles } => {
                let t = triangles[2];
                let w = self.written[t];
                let tri = &self.triangles[t];
                // The edge as written: find the written entries whose resolved index matches.
                let to_written = |v: usize| {
                    let base_shift =
                        matches!(self.indices, Some(Indices::Base(IndexBase::One))) as i64;
                    tri.iter()
                        .position(|&r| r - base_shift == v as i64)
                        .map_or(v as i64, |k| w[k])
                };
                self.err(
                    tri_loc(t),
                    ParseErrorKind::NonManifoldEdge {
                        edge: [to_written(edge[0]), to_written(edge[1])],
                        others: vec![tri_loc(triangles[0]).line, tri_loc(triangles[1]).line],
                    },
                )
            }
            MeshError::DuplicateTriangle { triangle, first } => self.err(
                tri_loc(triangle),
                ParseErrorKind::DuplicateTriangle { first: tri_loc(first).line },
            ),
            MeshError::BowTie { vertex, triangles } => {
                let [first, t] = triangles;
                let written = self.triangles[t]
                    .iter()
                    .position(|&r| r - matches!(self.indices, Some(Indices::Base(IndexBase::One))) as i64 == vertex as i64)
                    .map_or(vertex as i64, |k| self.written[t][k]);
                self.err(tri_loc(t), ParseErrorKind::BowTie { vertex: written, other: tri_loc(first).line })
            }
            MeshError::NonOrientable { triangle } => {
                self.err(tri_loc(triangle), ParseErrorKind::NonOrientable)
            }
            MeshError::ZeroArea { triangle } => self.err(
                tri_loc(triangle),
                ParseErrorKind::Unsupported("zero-area triangle".into()),
            ),
            MeshError::NotFinite {
                vertex,
                what,
                value,
            } => self.err(
                self.point_locs.get(vertex).copied().unwrap_or_default(),
                ParseErrorKind::NotFinite {
                    what,
                    found: value.to_string(),
                },
            ),
            MeshError::LabelCount {
                what,
                got,
                expected,
            } => self.err(
                Loc { file: 0, line: 1 },
                ParseErrorKind::CountMismatch {
                    what: what.to_string(),
                    expected,
                    got,
                },
            ),
            MeshError::IndexOutOfRange {
                triangle,
                index,
                n_vertices,
                ..
            } => self.err(
                tri_loc(triangle),
                ParseErrorKind::IndexOutOfRange {
                    index: index as i64,
                    base: IndexBase::Zero,
                    n_vertices,
                    hint: String::new(),
                },
            ),
        }
    }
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
