//! Why a mesh file could not be read or written: typed errors whose `Display` starts with
//! `path:line: ` and says what was expected.

use std::fmt;
use std::path::{Path, PathBuf};

/// Why a mesh file could not be read or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum IoError {
    /// The file could not be opened, read or written. (`cause` is not a `source`: it is part of
    /// this message, so an error chain does not print it twice.)
    #[error("{}: {action}: {cause}", path.display())]
    Io {
        /// The user's path (never a temporary file's).
        path: PathBuf,
        /// What was attempted: "cannot read", "cannot write", ...
        action: &'static str,
        /// The operating system's error.
        cause: std::io::Error,
    },
    /// The input is larger than [`max_input_bytes`](super::max_input_bytes) (an endless stream such as `/dev/zero`).
    #[error("{}: the input is larger than {limit} bytes; raise the limit with HOTMESH_MAX_INPUT_BYTES", path.display())]
    TooLarge {
        /// The file or stream.
        path: PathBuf,
        /// The limit in bytes.
        limit: u64,
    },
    /// The content is wrong at a known line.
    #[error(transparent)]
    Parse(#[from] ParseError),
    /// The extension names no format this module knows.
    #[error("{}: unknown mesh format (expected .json, .node, .ele, .msh, .obj, .off, or a PREFIX with PREFIX_points.txt beside it; .vtu is written, not read)", path.display())]
    UnknownFormat {
        /// The file whose extension is unknown.
        path: PathBuf,
    },
    /// The format can be written but not read (or the reverse).
    #[error("{}: {what}", path.display())]
    Unsupported {
        /// The file.
        path: PathBuf,
        /// What the format cannot do.
        what: String,
    },
    /// A field passed to a writer does not match the mesh.
    #[error("{}: field {name:?} has {got} values, expected {expected} (one per {per})", path.display())]
    FieldLength {
        /// The file being written.
        path: PathBuf,
        /// The field's name.
        name: String,
        /// Its number of values.
        got: usize,
        /// The mesh's number of vertices or triangles.
        expected: usize,
        /// "vertex" or "triangle".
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
    /// The user's path.
    pub path: PathBuf,
    /// The 1-based line (for binary Gmsh files, the line of the section header).
    pub line: usize,
    /// What was wrong there.
    pub kind: ParseErrorKind,
}

/// Whether a file's vertex indices count from 0 or from 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IndexBase {
    /// The first vertex is 0 (JSON, OFF, `.node` files that say so).
    Zero,
    /// The first vertex is 1 (OBJ, Gmsh tags, most `.node` files).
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
#[non_exhaustive]
pub enum ParseErrorKind {
    /// A token of the wrong kind.
    #[error("expected {expected}, found {}", short(.found))]
    Malformed {
        /// What the format needs here.
        expected: String,
        /// What the file has (quoted to 40 characters in the message).
        found: String,
    },
    /// A coordinate or weight that is NaN or infinite.
    #[error(
        "{what} is not finite ({}); every coordinate and weight must be a finite number", short(.found)
    )]
    NotFinite {
        /// "a coordinate" or "a weight".
        what: &'static str,
        /// The token as written.
        found: String,
    },
    /// The file ends early.
    #[error("expected {expected}, found end of file")]
    UnexpectedEof {
        /// What was still to come.
        expected: String,
    },
    /// A count in a header that the data does not match.
    #[error("{what}: the header says {expected}, the file has {got}")]
    CountMismatch {
        /// What is counted.
        what: String,
        /// The header's count.
        expected: usize,
        /// The data's.
        got: usize,
    },
    /// A header that is not what the format says.
    #[error("{what}: {detail}")]
    Header {
        /// Which header.
        what: String,
        /// What is wrong with it.
        detail: String,
    },
    #[error("vertex index {index} is out of range: the file is {base} and has {n_vertices} vertices{hint}")]
    /// A triangle names a vertex the file does not have.
    IndexOutOfRange {
        /// The index as written.
        index: i64,
        /// How the file counts.
        base: IndexBase,
        /// How many vertices it has.
        n_vertices: usize,
        /// A guess at the cause (the other index base), or empty.
        hint: String,
    },
    /// A Gmsh element names a node tag that `$Nodes` does not define.
    #[error("node tag {tag} is not defined in $Nodes")]
    UnknownNodeTag {
        /// The tag.
        tag: i64,
    },
    /// Index 0 in a file that counts from 1.
    #[error("vertex index 0 in a 1-based file{hint}")]
    ZeroIndexInOneBased {
        /// A guess at the cause, or empty.
        hint: String,
    },
    /// A triangle with a vertex twice.
    #[error("a triangle repeats a vertex: {vertices:?} (as written in the file)")]
    RepeatedVertex {
        /// Its vertices as written.
        vertices: [i64; 3],
    },
    /// An edge of three or more triangles.
    #[error("edge {edge:?} (as written) is shared by more than two triangles; the others are at lines {others:?}")]
    NonManifoldEdge {
        /// The edge's vertices as written.
        edge: [i64; 2],
        /// The lines of the other triangles on it.
        others: Vec<usize>,
    },
    /// A weights file that does not have one weight per point.
    #[error("{got} weights for {expected} points (from {points_file}); need one weight per point")]
    WeightCount {
        /// Weights read.
        got: usize,
        /// Points read.
        expected: usize,
        /// The file the points came from.
        points_file: String,
    },
    /// No orientation of the triangles agrees across every edge.
    #[error(
        "the triangles cannot be oriented consistently (a Möbius-like strip through this triangle)"
    )]
    NonOrientable,
    /// A file without triangles.
    #[error("no triangles in the file")]
    NoTriangles,
    /// A triangle listed twice.
    #[error("this triangle repeats the one at line {first} (the same three vertices, in either orientation)")]
    DuplicateTriangle {
        /// The line of its first listing.
        first: usize,
    },
    /// Two triangles that meet only at a vertex, with no edge path between them around it.
    #[error("vertex {vertex:?} (as written) is a bow-tie: this triangle and the one at line {other} meet only at it")]
    BowTie {
        /// The vertex as written.
        vertex: i64,
        /// The line of the other triangle.
        other: usize,
    },
    /// JSON that is not a mesh (serde's message).
    #[error("{0}")]
    Json(String),
    /// Something valid that this reader does not support (e.g. a Gmsh version).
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
