//! What a reader produces before validation, and the validation that turns it into a mesh
//! ([`RawMesh::finish`]): index bases, ranges, orientation, notices.

use super::gmsh::TagIndex;
use super::locations::{Loc, LocRuns};
use super::{Format, IndexBase, IoError, LoadOptions, Loaded, Locations, ParseError, ParseErrorKind};
use crate::mesh::{LabeledMesh, Labels, MeshError, OrientationReport, Topology, VertexId};
use std::path::PathBuf;

/// Triangle indices as a reader found them, 12 bytes a triangle: each index as a `u32` where it
/// is one (every valid index is: a mesh has fewer than 2³² vertices), else [`OUTSIDE_U32`], with
/// the first triangle that has such an index kept whole for its message. `finish` turns the
/// array into the mesh's triangles in place.
#[derive(Debug, Default, PartialEq)]
pub(crate) struct RawTriangles {
    pub indices: Vec<[u32; 3]>,
    first_outside: Option<(usize, [i64; 3])>,
    /// The smallest and largest index pushed, for the hints on index bases.
    range: Option<(i64, i64)>,
}

/// An index outside `0..u32::MAX` in [`RawTriangles::indices`].
const OUTSIDE_U32: u32 = u32::MAX;

impl RawTriangles {
    pub fn push(&mut self, tri: [i64; 3]) {
        let (lo, hi) = (tri[0].min(tri[1]).min(tri[2]), tri[0].max(tri[1]).max(tri[2]));
        self.range = Some(self.range.map_or((lo, hi), |(a, b)| (a.min(lo), b.max(hi))));
        let fits = |i: i64| (0..i64::from(OUTSIDE_U32)).contains(&i);
        if !tri.iter().all(|&i| fits(i)) && self.first_outside.is_none() {
            self.first_outside = Some((self.indices.len(), tri));
        }
        self.indices.push(tri.map(|i| if fits(i) { i as u32 } else { OUTSIDE_U32 }));
    }
    /// Entry `slot` of triangle `t` as read.
    fn raw(&self, t: usize, slot: usize) -> i64 {
        match self.indices[t][slot] {
            // Only the first triangle with an index outside is kept; `finish` stops there.
            OUTSIDE_U32 => self.first_outside.filter(|&(first, _)| first == t).map_or(i64::from(OUTSIDE_U32), |(_, tri)| tri[slot]),
            i => i64::from(i),
        }
    }
    pub fn len(&self) -> usize {
        self.indices.len()
    }
    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }
}

/// How to give a triangle as written in its file, for messages, from its 0-based vertices.
#[derive(Debug, Default)]
pub(crate) enum Written {
    /// As stored: the 0-based index plus the base's offset.
    #[default]
    Stored,
    /// Written otherwise, triangle by triangle (OBJ's relative indices).
    PerTriangle(Vec<[i64; 3]>),
    /// By Gmsh node tags.
    Tags(TagIndex),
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
    /// Triangles as read (raw indices when `indices` is `Base`).
    pub triangles: RawTriangles,
    /// How the triangles were written, where that differs from `triangles` (resolved indices).
    pub written: Written,
    pub tri_locs: LocRuns,
    pub point_locs: LocRuns,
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
        let labels = crate::mesh::Labels::new(self.points.clone(), weights).map_err(|e| self.map_mesh_error(e, &[]))?;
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

    /// Triangle `t` as written in the file, from its 0-based vertices `tri` after `finish`
    /// resolved them.
    fn written(&self, t: usize, tri: [VertexId; 3]) -> [i64; 3] {
        match &self.written {
            Written::Stored => {
                let offset = i64::from(matches!(self.indices, Some(Indices::Base(IndexBase::One))));
                tri.map(|v| v.0 as i64 + offset)
            }
            Written::PerTriangle(w) => w[t],
            Written::Tags(tags) => tri.map(|v| tags.tag_of(v.index())),
        }
    }

    /// A triangle written as read.
    pub fn push_triangle(&mut self, raw: [i64; 3], loc: Loc) {
        if let Written::PerTriangle(w) = &mut self.written {
            w.push(raw);
        }
        self.triangles.push(raw);
        self.tri_locs.push(loc);
    }

    /// A triangle whose indices the reader resolved (`raw`) from what was `written` (OBJ's
    /// relative indices): the written form is kept from the first triangle where they differ.
    pub fn push_resolved_triangle(&mut self, raw: [i64; 3], written: [i64; 3], loc: Loc) {
        if raw != written && matches!(self.written, Written::Stored) {
            let so_far = (0..self.triangles.len()).map(|t| [0, 1, 2].map(|k| self.triangles.raw(t, k))).collect();
            self.written = Written::PerTriangle(so_far);
        }
        if let Written::PerTriangle(w) = &mut self.written {
            w.push(written);
        }
        self.triangles.push(raw);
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
        let (min, max) = self.triangles.range.unwrap_or((0, 0));
        for t in 0..self.triangles.len() {
            for slot in 0..3 {
                let i = self.triangles.raw(t, slot);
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
                            return Err(self.err(self.tri_locs.at(t), ParseErrorKind::ZeroIndexInOneBased { hint }));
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
                        self.tri_locs.at(t),
                        ParseErrorKind::IndexOutOfRange {
                            index: i,
                            base,
                            n_vertices: n,
                            hint,
                        },
                    ));
                }
            }
        }
        // Every index is in range: to 0-based in place, and the array becomes the topology's
        // (the same layout, so collecting reuses it: no second copy of the triangles).
        let shift = u32::from(matches!(indices, Indices::Base(IndexBase::One)));
        let tris: Vec<[VertexId; 3]> = std::mem::take(&mut self.triangles.indices).into_iter().map(|t| t.map(|i| VertexId(i - shift))).collect();
        let points = std::mem::take(&mut self.points);
        let weights = self.weights.take().unwrap_or_else(|| vec![0.0; points.len()]);
        let labels = Labels::new(points, weights).map_err(|e| self.map_mesh_error(e, &tris))?;
        let topology = Topology::new_or_return(n, tris).map_err(|(e, tris)| self.map_mesh_error(e, &tris))?;
        let mut mesh = LabeledMesh::new(topology, labels).map_err(|e| self.map_mesh_error(e, &[]))?;
        if let Some((v, [t0, t1])) = mesh.topology.bowtie_vertex() {
            return Err(self.map_mesh_error(MeshError::BowTie { vertex: v.index(), triangles: [t0.index(), t1.index()] }, mesh.topology.triangles()));
        }
        let mut warnings = std::mem::take(&mut self.warnings);
        warnings.extend(self.z_notice());
        // The normalization decides every triangle's exact sign, so its degenerate list is the
        // zero-area list (flips keep triangle numbers and zero areas).
        let normalized = if options.normalize_orientation {
            let loaded = mesh.topology.clone();
            Some(mesh.normalize_orientation().map_err(|e| self.map_mesh_error(e, loaded.triangles()))?)
        } else {
            None
        };
        // One line per kind of notice, however many items: a 1M-point file must not print 1M.
        let zero = match &normalized {
            Some(report) => report.degenerate.clone(),
            None => mesh.zero_area_triangles(),
        };
        if let Some(first) = zero.first() {
            // As loaded: a triangle the normalization reversed is reversed back.
            let flipped: &[crate::mesh::TriangleId] = normalized.as_ref().map_or(&[], |r| &r.flipped);
            let as_loaded = |t: crate::mesh::TriangleId| {
                let [a, b, c] = mesh.topology.triangle(t);
                if flipped.binary_search(&t).is_ok() { [a, c, b] } else { [a, b, c] }
            };
            let listed: Vec<String> = zero.iter().take(5).map(|&t| format!("{:?}", self.written(t.index(), as_loaded(t)))).collect();
            warnings.push(format!(
                "{}: {} triangle(s) of zero area: {}{} (as written)",
                self.at(self.tri_locs.at(first.index())),
                zero.len(),
                listed.join(", "),
                if zero.len() > 5 { ", ..." } else { "" }
            ));
        }
        let unused = mesh.topology.unreferenced_vertices();
        if let Some(first) = unused.first() {
            let at = match self.point_locs.get(first.index()) {
                Some(l) => self.at(l),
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
                    .map(|t| self.tri_locs.at(t.index()).line.to_string())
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

    /// Maps a [`MeshError`], which names triangle indices, back to the file line of that
    /// triangle; `tris` are the triangles (0-based) the error's numbers refer to.
    fn map_mesh_error(&self, e: MeshError, tris: &[[VertexId; 3]]) -> IoError {
        let tri_loc = |t: usize| self.tri_locs.at(t);
        // Vertex `v` of triangle `t` as written.
        let written_vertex = |t: usize, v: usize| {
            let tri = tris[t];
            tri.iter().position(|u| u.index() == v).map_or(v as i64, |k| self.written(t, tri)[k])
        };
        match e {
            MeshError::RepeatedVertex { triangle, .. } => self.err(
                tri_loc(triangle),
                ParseErrorKind::RepeatedVertex {
                    vertices: self.written(triangle, tris[triangle]),
                },
            ),
            MeshError::NonManifoldEdge { edge, triangles } => {
                let t = triangles[2];
                self.err(
                    tri_loc(t),
                    ParseErrorKind::NonManifoldEdge {
                        edge: [written_vertex(t, edge[0]), written_vertex(t, edge[1])],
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
                self.err(tri_loc(t), ParseErrorKind::BowTie { vertex: written_vertex(t, vertex), other: tri_loc(first).line })
            }
            MeshError::TooManyTriangles { count, limit } => self.err(
                tri_loc(limit),
                ParseErrorKind::Unsupported(format!("{count} triangles: more than the {limit} a mesh can hold")),
            ),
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
                self.point_locs.at(vertex),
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
