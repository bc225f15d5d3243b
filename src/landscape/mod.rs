//! Energy landscapes of one moving vertex: sweeps (grid, line, approach sequences), the patch
//! kernel, barrier analysis (\[M\] Thm 6.2), and a convexity probe (\[M\] Thm 5.1).
//!
//! Every sweep moves one vertex `v` of a labeled mesh to a point `(x, y)` and evaluates any list
//! of [`EnergySpec`]s there, in any [`Scalar`], either keeping the connectivity (`M(x, y)`) or
//! re-triangulating (`M_D(x, y)`, see [`Connectivity`]). Results carry a [`Provenance`] that names
//! what produced them.
//!
//! ```
//! use hotmesh::energy::{EnergySpec, Star};
//! use hotmesh::landscape::{line_sweep, SweepOptions};
//! use hotmesh::testmeshes::{fig51, FIG51_FREE};
//! // [M] Figure 5.1's free vertex moved along a segment, in exact arithmetic, each value rounded
//! // once to f64 with its bound.
//! let sweep = line_sweep::<hotmesh::scalar::Exact>(&fig51(), FIG51_FREE, [5.0, 0.0], [7.0, 0.0], 5, &[EnergySpec::formula(Star::Star1)], &SweepOptions::default())?;
//! assert_eq!(sweep.values[0].len(), 5);
//! assert!(sweep.values[0].iter().all(|v| v.is_some()));
//! # Ok::<(), hotmesh::landscape::LandscapeError>(())
//! ```

pub mod barrier;
pub mod limits;
pub mod polynomial;
pub mod convexity;
pub mod csv;
pub mod sweep;

pub use barrier::{barrier_analysis, BarrierOptions, BarrierProbe, BarrierReport};
pub use limits::{classify_approach, ApproachVerdict, Limit};
pub use polynomial::{barrier_polynomial, BarrierPolynomial};
pub use convexity::{convexity_probe, exact_second_difference, ConvexityOptions, ConvexityReport, ConvexityWitness, Lines};
pub use sweep::{
    approach_sweep, is_vouched, line_sweep, linspace, sweep_grid, ApproachSpec, ApproachSweep, Evaluations, GridSpec, GridSweep,
    LineSweep, SweepOptions,
};

use crate::energy::{EnergyError, EnergySpec, MovedVertex, totals_with};
use crate::mesh::{kernel_polygon, KernelPolygon};
use crate::mesh::{LabeledMesh, Topology, VertexId};
use crate::scalar::{Exact, Scalar};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// How the mesh is connected once the vertex has moved.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Connectivity {
    /// `M(x, y)`: the original triangles, whatever the new position (may invert).
    Keep,
    /// `M_D(x, y)`: the regular triangulation of the moved weighted points (`regular::build`,
    /// exact predicates), which is the Delaunay triangulation when the weights are equal.
    Delaunay,
}

impl std::fmt::Display for Connectivity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Connectivity::Keep => "keep (M(x,y))",
            Connectivity::Delaunay => "delaunay (M_D(x,y))",
        })
    }
}

/// Why a landscape computation failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LandscapeError {
    /// A vertex index out of range.
    #[error("vertex {0} is not in the mesh")]
    NoSuchVertex(usize),
    /// A vertex whose link is not a single cycle or path.
    #[error("vertex {0}: its link is not a single cycle or path, so it has no kernel")]
    NoKernel(usize),
    /// A boundary vertex where an interior one is needed.
    #[error("vertex {0} is on the boundary; barrier analysis needs an interior vertex")]
    NotInterior(usize),
    /// A vertex no triangle uses.
    #[error("vertex {0} is in no triangle; barrier analysis needs an interior vertex")]
    Unreferenced(usize),
    /// A kernel that is empty or degenerate.
    #[error("the kernel of vertex {0} is empty or degenerate")]
    EmptyKernel(usize),
    /// No triangulation of the moved points (coincident or collinear).
    #[error("re-triangulation failed at ({x}, {y}) (coincident or collinear points)")]
    Retriangulation {
        /// The x of the moved vertex.
        x: f64,
        /// Its y.
        y: f64,
    },
    /// An energy evaluation failed.
    #[error(transparent)]
    Energy(#[from] EnergyError),
}

/// What produced an output: recorded in every CSV header, JSON file and picture caption.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// The version of the program that produced it.
    pub hotmesh_version: String,
    /// `Display` of each spec, and the spec itself.
    pub specs: Vec<String>,
    /// The specs themselves.
    pub spec_values: Vec<EnergySpec>,
    /// `f64`, `mpfr:256`, `exact`.
    pub precision: String,
    /// The connectivity the moved vertex was evaluated with.
    pub connectivity: Connectivity,
    /// The vertex moved.
    pub vertex: usize,
    /// What the mesh was (a file, or the name of a built-in mesh).
    pub input: String,
    /// The seed of any randomness (None: none used).
    pub seed: Option<u64>,
    /// Anything else worth knowing (e.g. "Delaunay ignores the unequal weights").
    pub notes: Vec<String>,
}

impl Provenance {
    /// The provenance of a sweep of `vertex` of `input` in the scalar `S`, for `specs`.
    pub fn new<S: Scalar>(input: &str, vertex: VertexId, specs: &[EnergySpec], connectivity: Connectivity) -> Self {
        Provenance {
            hotmesh_version: env!("CARGO_PKG_VERSION").to_string(),
            specs: specs.iter().map(ToString::to_string).collect(),
            spec_values: specs.to_vec(),
            precision: S::precision_name(),
            connectivity,
            vertex: vertex.index(),
            input: input.to_string(),
            seed: None,
            notes: Vec::new(),
        }
    }
    /// One line per field, each prefixed with `prefix` (`# ` for CSV headers).
    pub fn lines(&self, prefix: &str) -> String {
        let mut s = String::new();
        s += &format!("{prefix}hotmesh {}\n", self.hotmesh_version);
        s += &format!("{prefix}input: {}\n", self.input);
        s += &format!("{prefix}moving vertex: {}\n", self.vertex);
        s += &format!("{prefix}connectivity: {}\n", self.connectivity);
        s += &format!("{prefix}precision: {}\n", self.precision);
        for (i, sp) in self.specs.iter().enumerate() {
            s += &format!("{prefix}energy {i}: {sp}\n");
        }
        if let Some(seed) = self.seed {
            s += &format!("{prefix}seed: {seed}\n");
        }
        for n in &self.notes {
            s += &format!("{prefix}note: {n}\n");
        }
        s
    }
    /// A short one-line caption for pictures.
    pub fn caption(&self) -> String {
        format!(
            "{} | {} | {} | v{} | hotmesh {}",
            self.specs.join(", "),
            self.connectivity,
            self.precision,
            self.vertex,
            self.hotmesh_version
        )
    }
}

/// The kernel of `v`'s patch, in scalar `S` (exact for [`Exact`]: the inputs are f64, which
/// convert exactly).
pub fn kernel<S: Scalar>(mesh: &LabeledMesh, v: VertexId) -> Result<KernelPolygon<S>, LandscapeError> {
    if v.index() >= mesh.n_vertices() {
        return Err(LandscapeError::NoSuchVertex(v.index()));
    }
    kernel_polygon::<S>(mesh, v).ok_or(LandscapeError::NoKernel(v.index()))
}

/// The kernel with exact vertices as fractions (`"16/3"`) and as f64, for reports.
pub fn kernel_report(mesh: &LabeledMesh, v: VertexId) -> Result<(Vec<[String; 2]>, Vec<[f64; 2]>), LandscapeError> {
    let k = kernel::<Exact>(mesh, v)?;
    let exact = k.vertices.iter().map(|p| [p[0].to_fraction_string(), p[1].to_fraction_string()]).collect();
    let approx = k.vertices.iter().map(|p| [p[0].to_f64(), p[1].to_f64()]).collect();
    Ok((exact, approx))
}

/// The topology of `M_D`: the regular triangulation (exact predicates; Delaunay when the weights
/// are equal) of `mesh`'s weighted points with `v` at `p` (f64), in the mesh's vertex numbering.
/// Hidden points stay as unused vertices. `None` when there is no triangle (all collinear).
pub fn retriangulated(mesh: &LabeledMesh, v: VertexId, p: [f64; 2]) -> Option<Arc<Topology>> {
    retriangulated_with_weight(mesh, v, p, mesh.weight(v))
}

/// [`retriangulated`] with `v`'s weight `w` as well.
fn retriangulated_with_weight(mesh: &LabeledMesh, v: VertexId, p: [f64; 2], w: f64) -> Option<Arc<Topology>> {
    let mut pts = mesh.labels.points.clone();
    pts[v.index()] = p;
    let mut weights = mesh.labels.weights.clone();
    weights[v.index()] = w;
    let r = crate::regular::build(&pts, &weights).ok()?;
    (r.mesh.n_triangles() > 0).then_some(r.mesh.topology)
}

/// The energies of `mesh` with `v` moved to `p` (in `S`, never rounded to f64 except to pick the
/// re-triangulated connectivity): the building block of every sweep.
pub fn moved_energies<S: Scalar>(
    mesh: &LabeledMesh,
    v: VertexId,
    p: &[S; 2],
    specs: &[EnergySpec],
    connectivity: Connectivity,
) -> Result<Vec<S>, LandscapeError> {
    moved_energies_weighted(mesh, v, p, None, specs, connectivity)
}

/// [`moved_energies`] with `v`'s weight replaced as well (`None`: the mesh's own). The weight
/// is in `S` too: one solved so that a power difference vanishes is rational, and rounding it
/// to f64 would move the point it makes special.
pub fn moved_energies_weighted<S: Scalar>(
    mesh: &LabeledMesh,
    v: VertexId,
    p: &[S; 2],
    weight: Option<&S>,
    specs: &[EnergySpec],
    connectivity: Connectivity,
) -> Result<Vec<S>, LandscapeError> {
    if v.index() >= mesh.n_vertices() {
        return Err(LandscapeError::NoSuchVertex(v.index()));
    }
    let weight = weight.cloned().unwrap_or_else(|| S::from_f64(mesh.weight(v)));
    let labels = MovedVertex { base: &mesh.labels, vertex: v, point: p.clone(), weight };
    match connectivity {
        Connectivity::Keep => Ok(totals_with(&mesh.topology, &labels, specs, false)?),
        Connectivity::Delaunay => {
            let pf = [p[0].to_f64(), p[1].to_f64()];
            let topo = retriangulated_with_weight(mesh, v, pf, labels.weight.to_f64())
                .ok_or(LandscapeError::Retriangulation { x: pf[0], y: pf[1] })?;
            Ok(totals_with(&topo, &labels, specs, false)?)
        }
    }
}
