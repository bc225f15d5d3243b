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
        path: PathBuf,
        action: &'static str,
        cause: std::io::Error,
    },
    /// The input is larger than [`max_input_bytes`](super::max_input_bytes) (an endless stream such as `/dev/zero`).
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
#[non_exhaustive]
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
