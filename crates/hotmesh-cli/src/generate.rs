//! `generate`: initial meshes of real domains.

use hotmesh::generate::{generate, Domain, DomainSpec, PolygonDomain};
use hotmesh::io::save;
use anyhow::{Context, Result};
use serde_json::json;
use std::path::PathBuf;

pub const LONG_ABOUT: &str = "\
Generate an initial mesh with spade's constrained Delaunay refinement (30° angle limit).

The boundary is split into edges of about the mean spacing h = sqrt(2·area / (√3·N)); the
refinement's area bound is adjusted until the vertex count is within 1% of N (an error past 5%).
Every output is a constrained Delaunay triangulation (zero weights) whose boundary edges are
exactly the domain's boundary.

Domains: square [0,1]²; disk (unit disk, boundary a regular polygon of spacing h); lshape
[-1,1]² minus [0,1]×[-1,0] (re-entrant corner at the origin); holed [-1,1]² minus [-¼,¼]²;
polygon FILE. The named domains are the same shapes as `convergence --domain`.

Polygon FILE format: one vertex `x y` per line (spaces, tabs or a comma); the first ring is the
outer boundary; a line `hole` starts a new ring, a hole; blank lines and text after `#` are
ignored; rings in either orientation, optionally closed by repeating the first vertex. Rings
must be simple, holes inside the outer ring and apart from each other. Example, a square with a
square hole:

  0 0
  4 0
  4 4
  0 4
  hole
  1 1
  1 3
  3 3
  3 1

--jitter F moves each interior vertex by a uniform random offset of at most F·h (kept inside its
star) and re-triangulates; --seed S fixes that randomness (ChaCha8: same seed, same mesh).

--grading R (the named domains) makes a graded mesh instead, as a mesher with a size field
would: the spacing grows linearly from h0 at the origin (the L-shape's re-entrant corner) to R·h0
at distance 1 and beyond. Boundary split by the local spacing, interior points by
variable-radius dart throwing (seeded), constrained Delaunay, then 20 density-weighted Lloyd
iterations that keep the grading.";

/// What `generate` meshes: a named domain (the same shapes as `convergence --domain`), or a
/// polygon file.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum DomainKind {
    Square,
    Disk,
    #[value(name = "lshape", alias = "l-shape")]
    LShape,
    Holed,
    Polygon,
}

impl DomainKind {
    /// The named domain, or `None` for `polygon`.
    fn named(self) -> Option<Domain> {
        match self {
            DomainKind::Square => Some(Domain::Square),
            DomainKind::Disk => Some(Domain::Disk),
            DomainKind::LShape => Some(Domain::LShape),
            DomainKind::Holed => Some(Domain::Holed),
            DomainKind::Polygon => None,
        }
    }
}

#[derive(clap::Args, Debug)]
pub struct GenerateArgs {
    /// The domain.
    #[arg(value_enum)]
    pub domain: DomainKind,
    /// The polygon file (only for `polygon`; format in --help).
    pub file: Option<PathBuf>,
    /// About how many vertices (the result is within 5%, usually 1%; 8 to 10,000,000).
    #[arg(long, short = 'n', value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(8..=MAX_VERTICES as u64))]
    pub vertices: usize,
    /// Move interior vertices at random by up to F times the mean spacing (0 <= F < 1).
    #[arg(long, default_value_t = 0.0, value_name = "F")]
    pub jitter: f64,
    /// A graded mesh: spacing R times larger at distance 1 from the origin than at it (R ≥ 1).
    #[arg(long, value_name = "R")]
    pub grading: Option<f64>,
    /// Seed of the jitter (and of --grading's points).
    #[arg(long, default_value_t = 0, value_name = "S")]
    pub seed: u64,
    /// The mesh to write (.json, .node/.ele, .msh, .vtu).
    #[arg(short, long)]
    pub output: PathBuf,
    #[arg(long)]
    pub json: bool,
}

/// The most vertices a command generates: about 20M triangles, whose mesh, stars and Cholesky
/// factor fit this project's 24 GB machines with room to spare (1M vertices took 1.1 GB).
pub const MAX_VERTICES: usize = 10_000_000;

pub fn cmd_generate(a: &GenerateArgs) -> Result<()> {
    let spec = match (a.domain.named(), &a.file) {
        (None, Some(f)) => DomainSpec::Polygon(PolygonDomain::read(f)?),
        (None, None) => anyhow::bail!("`generate polygon` needs a polygon FILE (format: hotmesh generate --help)"),
        (Some(_), Some(f)) => anyhow::bail!("{}: a FILE is only read for `polygon`", f.display()),
        (Some(d), None) => DomainSpec::Named(d),
    };
    let source = a.file.as_ref().map_or_else(|| spec.name().to_string(), |f| f.display().to_string());
    let mesh = match a.grading {
        None => generate(&spec, a.vertices, a.jitter, a.seed).with_context(|| format!("{source}: generating a mesh"))?,
        Some(_) if a.jitter != 0.0 => anyhow::bail!("--grading and --jitter: a graded mesh is not jittered (its points are random already)"),
        Some(r) => {
            let Some(domain) = a.domain.named() else {
                anyhow::bail!("--grading is for the named domains (square, disk, lshape, holed)");
            };
            hotmesh::optimize::graded::graded_domain(domain, a.vertices, r, a.seed)
                .map_err(anyhow::Error::msg)
                .with_context(|| format!("{source}: generating a graded mesh"))?
        }
    };
    super::output::write_atomic(&a.output, |tmp| Ok(save(tmp, &mesh, &[])?))?;
    let boundary = mesh.topology.boundary_edges().count();
    if a.json {
        let out = json!({
            "domain": spec.name(),
            "polygon_file": a.file.as_ref().map(|f| f.display().to_string()),
            "requested_vertices": a.vertices,
            "vertices": mesh.n_vertices(),
            "triangles": mesh.n_triangles(),
            "boundary_edges": boundary,
            "jitter": a.jitter,
            "grading": a.grading,
            "seed": a.seed,
            "output": a.output.display().to_string(),
            "hotmesh_version": env!("CARGO_PKG_VERSION"),
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!(
            "{}: {} vertices ({} requested), {} triangles, {} boundary edges (jitter {}, seed {})",
            source,
            mesh.n_vertices(),
            a.vertices,
            mesh.n_triangles(),
            boundary,
            a.jitter,
            a.seed
        );
        eprintln!("wrote {}", a.output.display());
    }
    Ok(())
}
