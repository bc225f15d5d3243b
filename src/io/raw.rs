//! What a reader produces before validation, and the validation that turns it into a mesh
//! ([`RawMesh::finish`]): index bases, ranges, orientation, notices.

use super::{Format, IndexBase, IoError, LoadOptions, Loaded, Locations, ParseError, ParseErrorKind};
use crate::mesh::{LabeledMesh, MeshError, OrientationReport};
use std::path::PathBuf;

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
    /// Triangles as written in the file, for messages, where they differ from `triangles`
    /// (resolved indices); empty when they are the same ([`RawMesh::written`]).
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

    /// Triangle `t` as written in the file.
    pub fn written(&self, t: usize) -> [i64; 3] {
        self.written.get(t).copied().unwrap_or(self.triangles[t])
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
        // The normalization decides every triangle's exact sign, so its degenerate list is the
        // zero-area list (flips keep triangle numbers and zero areas).
        let normalized = if options.normalize_orientation {
            Some(mesh.normalize_orientation().map_err(|e| self.map_mesh_error(e))?)
        } else {
            None
        };
        // One line per kind of notice, however many items: a 1M-point file must not print 1M.
        let zero = match &normalized {
            Some(report) => report.degenerate.clone(),
            None => mesh.zero_area_triangles(),
        };
        if let Some(first) = zero.first() {
            let listed: Vec<String> = zero.iter().take(5).map(|t| format!("{:?}", self.written(t.index()))).collect();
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
        let orientation = if let Some(report) = normalized {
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
                    vertices: self.written(triangle),
                },
            ),
            MeshError::NonManifoldEdge { edge, triangles } => {
                let t = triangles[2];
                let w = self.written(t);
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
                    .map_or(vertex as i64, |k| self.written(t)[k]);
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
