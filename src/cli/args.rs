//! Argument definitions (clap derive).

use crate::energy::{BoundaryPolicy, EnergySpec, Family, Normalization, Precision, Star};
use crate::grad::{Method, Wrt};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// HOT-type energies of meshes for Discrete Exterior Calculus, in every precision.
///
/// MESH arguments accept JSON (`{"points", "weights"?, "triangles"}`, 0-based), the reference
/// program's three-file format (give the PREFIX of PREFIX_points.txt), Triangle .node/.ele,
/// Gmsh .msh 2.2/4.1, OBJ and OFF. Orientation is normalized on load and reported.
#[derive(Parser, Debug)]
#[command(name = "hotmesh", version, about, long_about = None, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Evaluate an energy (or, with --all, every star and family) of a mesh.
    Energy {
        mesh: PathBuf,
        #[command(flatten)]
        energy: EnergyArgs,
        /// Evaluate f_0, f_1, f_2 and t_1 (signed and theory boundary) and print a table.
        #[arg(long)]
        all: bool,
        /// Write each triangle's contribution to this CSV file.
        #[arg(long, value_name = "FILE.csv")]
        per_triangle: Option<PathBuf>,
        /// Print one JSON object (stable keys: value, exact, spec, precision, triangles, condition).
        #[arg(long)]
        json: bool,
    },
    /// The gradient of an energy with respect to positions and/or weights.
    Grad {
        mesh: PathBuf,
        #[command(flatten)]
        energy: EnergyArgs,
        /// Differentiate with respect to positions, weights, or both.
        #[arg(long, value_enum, default_value = "all")]
        wrt: Wrt,
        /// analytic (hand-derived), dual (forward-mode dual numbers) or fd (finite differences).
        #[arg(long, value_enum, default_value = "analytic")]
        method: Method,
        /// Print JSON: value, grad_x ([[gx, gy], ...]), grad_w ([...]).
        #[arg(long)]
        json: bool,
    },
    /// Counts, boundary, orientation and degeneracies of a mesh.
    Info {
        mesh: PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Convert between mesh formats (the output extension picks the format: .json, .node/.ele,
    /// .msh, .vtu). A .vtu output carries per-triangle ★0/★1/★2 energies and per-vertex weights.
    Convert { input: PathBuf, output: PathBuf },
    /// Draw the mesh with its power dual overlaid (inverted triangles in red) to SVG or PNG.
    Plot {
        mesh: PathBuf,
        /// Output picture (.svg or .png).
        #[arg(short, long)]
        output: PathBuf,
        /// Leave out the power dual.
        #[arg(long)]
        no_dual: bool,
        /// Picture width and height in pixels.
        #[arg(long, default_value_t = 800)]
        size: u32,
    },
    /// Energy reports on the bundled meshes ([M] Figure 5.1 and the reference program's
    /// Figure 1 example).
    Report {
        #[arg(long)]
        json: bool,
    },
}

/// The energy to evaluate: star × family × boundary policy × normalization, and the precision.
#[derive(Args, Debug, Clone)]
pub struct EnergyArgs {
    /// The Hodge star whose error the energy bounds.
    #[arg(long, value_enum, default_value = "1")]
    pub star: Star,
    /// formula: [H]'s formulas extrapolated as they stand (f); theory: the transport-based
    /// extrapolation of [M] (t), each edge signed by sgn(h_k + h_l).
    #[arg(long, value_enum, default_value = "formula")]
    pub family: Family,
    /// How boundary edges count. Default: signed for formula, theory for theory.
    #[arg(long, value_enum)]
    pub boundary: Option<BoundaryPolicy>,
    /// Divide each triangle's contribution by its area (area) or squared area (area2, HOT-bar).
    #[arg(long, value_enum, default_value = "none")]
    pub normalize: Normalization,
    /// f64, mpfr:BITS (64..4096), exact (rational, the ground truth), or auto (f64, escalating
    /// until the estimated relative error is below 1e-12).
    #[arg(long, default_value = "f64")]
    pub precision: Precision,
}

impl EnergyArgs {
    pub fn spec(&self) -> EnergySpec {
        let default_boundary = match self.family {
            Family::Formula => BoundaryPolicy::Signed,
            Family::Theory => BoundaryPolicy::Theory,
        };
        EnergySpec {
            star: self.star,
            family: self.family,
            boundary: self.boundary.unwrap_or(default_boundary),
            normalization: self.normalize,
        }
    }
}
