//! Argument definitions (clap derive).

use hotmesh::energy::{BoundaryPolicy, EnergySpec, Family, Normalization, Precision, Star};
use hotmesh::grad::{GradientMethod, Wrt};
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
    /// Triangle .node input: read node attribute N (0-based) as the vertex weight (by default
    /// weights are zero and attributes are reported as ignored).
    #[arg(long, global = true, value_name = "N")]
    pub weight_attribute: Option<usize>,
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
        /// analytic (hand-derived), fwd (the project's forward dual), reverse (reverse-mode
        /// tape), complex (complex step), fd (finite differences), exact (exact rationals, the
        /// ground truth; slow) or dual (num-dual's forward dual, the reference).
        #[arg(long, value_enum, default_value = "analytic")]
        method: GradientMethod,
        /// Print JSON: value, grad_x ([[gx, gy], ...]), grad_w ([...]).
        #[arg(long)]
        json: bool,
        /// Instead of one gradient: a table of every method (time over one energy evaluation,
        /// max relative error against the exact gradient and its bound, the shape ℓ²/2A of the
        /// triangle where the method is worst), Hessian-vector product and Hessian timings, and
        /// an accuracy-against-cost picture (--plot). The exact reference costs about a
        /// millisecond a triangle: see --reference. A scrambled vertex numbering is renumbered in
        /// Hilbert order first (reported).
        #[arg(long)]
        compare: bool,
        /// With --compare: what errors are measured against. `auto` (the default): the full exact
        /// gradient up to 20,000 triangles, else `sample:10000`; `full`: the exact gradient of
        /// the whole mesh (global and local errors); `sample:N`: the exact local gradients of N
        /// evenly spread triangles (local errors only, no exact row); `none`: timings only.
        #[arg(long, default_value = "auto", requires = "compare", value_parser = parse_reference)]
        reference: ReferenceArg,
        /// With --compare: where to write the picture (PNG; without it no picture is drawn).
        #[arg(long, value_name = "FILE.png", requires = "compare")]
        plot: Option<PathBuf>,
        /// With --compare: timing repeats per method (the best is reported; 1 to 1000).
        #[arg(long, default_value_t = 3, requires = "compare", value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=1000))]
        repeats: usize,
    },
    /// Counts, boundary, orientation and degeneracies of a mesh.
    Info {
        mesh: PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Convert between mesh formats (the output extension picks the format: .json, .node/.ele,
    /// .msh, .obj, .off, .vtu), weights included where the format holds them.
    Convert {
        input: PathBuf,
        output: PathBuf,
        /// Also write each triangle's ★0/★1/★2 energies (formula family, vouched `auto`
        /// precision) as cell data, where the format holds it (.json, .msh, .vtu). Off by
        /// default: a conversion computes nothing it does not write.
        #[arg(long)]
        energies: bool,
        /// Write a .msh output as Gmsh 4.1 binary (what `gmsh -bin` and meshio write): smaller,
        /// and read several times faster than ASCII.
        #[arg(long)]
        binary: bool,
    },
    /// Draw the mesh with its power dual overlaid (inverted triangles in red) to SVG or PNG.
    Plot {
        mesh: PathBuf,
        /// Output picture (.svg or .png).
        #[arg(short, long)]
        output: PathBuf,
        /// Leave out the power dual.
        #[arg(long)]
        no_dual: bool,
        /// Picture width and height in pixels (16 to 8192).
        #[arg(long, default_value_t = 800, value_parser = clap::value_parser!(u32).range(16..=crate::output::MAX_PICTURE_SIZE as i64))]
        size: u32,
    },
    /// Energy reports on the bundled meshes ([M] Figure 5.1 and the reference program's
    /// Figure 1 example).
    Report {
        #[arg(long)]
        json: bool,
    },
    /// Regenerate every computational claim of [M] (C4-C12, C14) into DIR: report.md with
    /// PASS/FAIL per claim, report.json, CSVs and the pictures (Fig 3.1, 5.1, 5.2 analogues).
    Paper {
        #[arg(long, default_value = "out/paper")]
        out: PathBuf,
        /// Small grids and short approach sequences (a few seconds).
        #[arg(long)]
        quick: bool,
        /// Write SVG pictures instead of PNG.
        #[arg(long)]
        svg: bool,
    },
    /// Run one of the reference program's experiments (SPEC §9), bundled in
    /// examples/experiments/, or a spec file; `list` names them.
    Experiment {
        /// An experiment name, a path to a spec JSON, or `list`.
        name: String,
        #[arg(long, default_value = "out/experiments")]
        out: PathBuf,
    },
    /// The kernel of a vertex's patch (exact where the input is): the positions from which the
    /// whole link is visible.
    Kernel {
        mesh: PathBuf,
        #[arg(long)]
        vertex: usize,
        #[arg(long)]
        json: bool,
    },
    /// Barrier analysis ([M] Thm 6.2) of an interior vertex: p_ij and its roots per link edge,
    /// and measured limits and blow-up rates along approach sequences (MPFR) for every energy.
    Barrier {
        mesh: PathBuf,
        #[arg(long)]
        vertex: usize,
        #[arg(long)]
        json: bool,
    },
    /// Sweep one vertex over a grid: a CSV of energies and a contour map with the mesh, the
    /// kernel and the vertex drawn on it.
    Sweep {
        mesh: PathBuf,
        #[arg(long)]
        vertex: usize,
        /// The grid's box: x0,x1,y0,y1 (default: the kernel's bounding box).
        #[arg(long, value_name = "X0,X1,Y0,Y1", value_parser = four_numbers, allow_hyphen_values = true)]
        bounds: Option<[f64; 4]>,
        /// Sweep along the segment x0,y0,x1,y1 instead of a grid (N points); --plot draws the curve.
        #[arg(long, value_name = "X0,Y0,X1,Y1", value_parser = four_numbers, allow_hyphen_values = true, conflicts_with = "bounds")]
        line: Option<[f64; 4]>,
        /// Approach the point tx,ty from the direction dx,dy: the vertex at target + δ·direction
        /// for δ = 0.1, 0.05, … (N halvings), then the limit verdict (finite, ±∞ with the
        /// log-log rate). Use --precision mpfr:256 or exact where f64 would cancel.
        #[arg(long, value_name = "TX,TY,DX,DY", value_parser = four_numbers, allow_hyphen_values = true, conflicts_with_all = ["bounds", "line"])]
        approach: Option<[f64; 4]>,
        /// Grid points per axis, points along a line, or steps of an approach.
        #[arg(long, default_value_t = 101)]
        n: usize,
        /// keep: the connectivity stays (M(x,y)); delaunay: re-triangulate (M_D(x,y)).
        #[arg(long, value_enum, default_value = "keep")]
        connectivity: hotmesh::landscape::Connectivity,
        #[command(flatten)]
        energy: EnergyArgs,
        /// Output CSV.
        #[arg(short, long, default_value = "out/sweep.csv")]
        output: PathBuf,
        /// Also draw the contour map (.png or .svg).
        #[arg(long)]
        plot: Option<PathBuf>,
    },
    /// Build the regular triangulation of weighted points (a mesh file whose triangles are
    /// ignored, or JSON with points and weights). Hidden points are reported.
    Regular {
        points: PathBuf,
        #[arg(short, long)]
        output: PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Optimize a mesh: [N]'s method (nsh, default), [H]'s loop (hot), or the classical smoothers
    /// (lloyd, odt), all with boundary vertices and weights fixed and the input's boundary
    /// edges as constraints. See `hotmesh optimize --help`.
    Optimize(super::optimize::OptimizeArgs),
    /// Every method on a jittered grid, a random Delaunay square and an L-shape: ★1/★2-HOT,
    /// angles, DEC Poisson error, time. Writes report.md and report.json.
    OptimizeStudy(super::optimize::StudyArgs),
    /// [M] §8 questions 1-3 at scale: every method on the study meshes of 1k-10k vertices. Q1: how
    /// often re-triangulation raises the energy above the extrapolation f(M') the line search
    /// saw; Q2: formula- vs theory-driven final energies and DEC errors; Q3: distinct local
    /// minima from perturbed starts. Writes report.md and report.json; --c14 runs the 40-point
    /// C14 study over seeds instead.
    RetriangulationStudy(super::retriangulation_study::RetriangulationStudyArgs),
    /// Solve the Poisson problem -Δu = f with DEC (weighted diagonal Hodge stars, L = d0ᵀ⋆1 d0)
    /// for a manufactured solution, with its Dirichlet data on the boundary, and report the
    /// error in the ⋆0-weighted L2 norm and the max norm at vertices. Solver: sparse Cholesky
    /// with nested-dissection ordering (faer), CG when the matrix is indefinite; the residual is
    /// checked. Every norm is printed with a rigorous bound (an H-matrix certificate of the
    /// solve, the norms in bounded arithmetic); where the certificate fails, exit 3.
    Poisson(super::dec::PoissonArgs),
    /// The weighted Hodge stars of a mesh: where ⋆0, ⋆1 or ⋆2 is ≤ 0, Σ⋆0 against the area,
    /// and what hull slivers do to the dual cells; --stars -o FILE writes them (.csv/.json/.vtu).
    Dec(super::dec::DecArgs),
    /// Convergence under refinement: generate meshes of a domain level by level, optionally
    /// optimize each (--method), solve a known problem, fit the orders; writes a CSV, report.md
    /// and a log-log PNG.
    Convergence(super::dec::ConvergenceArgs),
    /// [M] §8 question 4 under refinement: DEC errors and orders on generated meshes of the
    /// square, disk and L-shape and on the same meshes optimized by each --method, with their
    /// weights and with zero weights; CSV, report.md (with the answer) and a log-log PNG.
    DecStudy(super::dec::DecStudyArgs),
    /// Check a mesh for regularity, exactly: non-locally-regular interior edges, inverted
    /// triangles, whether the boundary is the convex hull, and (apart from that) whether the mesh
    /// is the constrained regular triangulation of its own boundary (L-shapes, holes).
    Check {
        mesh: PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Generate an initial mesh of a square, disk, L-shape or polygon with holes (spade's
    /// constrained Delaunay refinement), with about N vertices.
    #[command(long_about = super::generate::LONG_ABOUT)]
    Generate(super::generate::GenerateArgs),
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
    /// to MPFR-256 and exact until the rigorous relative error bound is within 1e-12). At f64 or
    /// MPFR a value whose bound exceeds 1e-6 relative is refused with exit code 3.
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

/// Four comma-separated finite numbers (`--bounds`, `--line`, `--approach`).
fn four_numbers(s: &str) -> Result<[f64; 4], String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|t| t.trim().parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| format!("{t:?} is not a finite number")))
        .collect::<Result<_, _>>()?;
    v.try_into().map_err(|v: Vec<f64>| format!("expected 4 comma-separated numbers, got {}", v.len()))
}

/// `grad --compare --reference`: a reference, or `None` for the library's choice by mesh size.
#[derive(Clone, Copy, Debug)]
pub struct ReferenceArg(pub Option<hotmesh::grad::compare::Reference>);

/// `auto`, `full`, `sample:N` (N ≥ 1) or `none`, for `grad --compare --reference`.
fn parse_reference(s: &str) -> Result<ReferenceArg, String> {
    use hotmesh::grad::compare::Reference;
    match s {
        "auto" => Ok(ReferenceArg(None)),
        "full" => Ok(ReferenceArg(Some(Reference::Full))),
        "none" => Ok(ReferenceArg(Some(Reference::None))),
        _ => match s.strip_prefix("sample:").map(str::parse::<usize>) {
            Some(Ok(n)) if n >= 1 => Ok(ReferenceArg(Some(Reference::Sample(n)))),
            _ => Err(format!("'{s}': expected auto, full, none or sample:N with N a positive integer")),
        },
    }
}
