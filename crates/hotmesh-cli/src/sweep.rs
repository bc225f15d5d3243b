//! `sweep`: one vertex over a grid, a segment or an approach sequence.

use super::args::EnergyArgs;
use super::commands::{Session, vertex_at, vertex_of};
use anyhow::{Context, Result};
use hotmesh::energy::EnergySpec;
use std::path::Path;

/// What `hotmesh sweep` moves the vertex over.
pub(super) enum SweepShape {
    /// A grid over x0,x1,y0,y1 (default: the kernel's bounding box).
    Grid(Option<[f64; 4]>),
    Line([f64; 2], [f64; 2]),
    /// Target and direction.
    Approach([f64; 2], [f64; 2]),
}

enum SweepOutput {
    Grid(hotmesh::landscape::GridSweep),
    Line(hotmesh::landscape::LineSweep),
    Approach(hotmesh::landscape::ApproachSweep),
}

/// One sweep in the number type of `--precision`.
struct SweepJob<'a> {
    mesh: &'a hotmesh::mesh::LabeledMesh,
    vertex: hotmesh::mesh::VertexId,
    shape: &'a SweepShape,
    grid: Option<hotmesh::landscape::GridSpec>,
    n: usize,
    spec: EnergySpec,
    opts: hotmesh::landscape::SweepOptions,
}

impl hotmesh::energy::AtPrecision for SweepJob<'_> {
    type Output = Result<SweepOutput, hotmesh::landscape::LandscapeError>;
    fn run<S: hotmesh::scalar::Scalar>(self) -> Self::Output {
        use hotmesh::landscape::{approach_sweep, line_sweep, sweep_grid, ApproachSpec};
        let specs = [self.spec];
        Ok(match (self.shape, &self.grid) {
            (SweepShape::Line(a, b), _) => SweepOutput::Line(line_sweep::<S>(self.mesh, self.vertex, *a, *b, self.n, &specs, &self.opts)?),
            (SweepShape::Approach(target, direction), _) => {
                let approach = ApproachSpec { target: target.map(S::from_f64), direction: direction.map(S::from_f64), start: 0.1, ratio: 0.5, steps: self.n, weight: None };
                SweepOutput::Approach(approach_sweep::<S>(self.mesh, self.vertex, &approach, &specs, &self.opts)?)
            }
            (SweepShape::Grid(_), Some(grid)) => SweepOutput::Grid(sweep_grid::<S>(self.mesh, self.vertex, grid, &specs, &self.opts)?),
            (SweepShape::Grid(_), None) => unreachable!("the grid is resolved before dispatch"),
        })
    }
}

#[allow(clippy::too_many_arguments)]
pub(super) fn cmd_sweep(session: &Session, path: &Path,
    v: usize,
    shape: SweepShape,
    n: usize,
    connectivity: hotmesh::landscape::Connectivity,
    args: &EnergyArgs,
    output: &Path,
    plot: Option<&Path>,
) -> Result<()> {
    use hotmesh::plot::{curve_plot, CurveOptions, Overlay, Series};
    use hotmesh::landscape::{csv, GridSpec, SweepOptions};
    use hotmesh::plot as lplot;
    super::output::distinct_outputs(path, &[("-o", Some(output)), ("--plot", plot)])?;
    let loaded = session.load_mesh(path)?;
    let vid = vertex_of(&loaded, v)?;
    anyhow::ensure!((2..=2000).contains(&n), "--n {n}: choose between 2 and 2000");
    // δ halves each step from 0.1: past ~1000 steps it leaves f64's range, where the CSV,
    // the verdict and the log-scale plot are reported.
    anyhow::ensure!(
        !matches!(shape, SweepShape::Approach(..)) || n <= 1000,
        "--n {n}: an approach takes at most 1000 halvings (δ = 0.1·2^-1000 ≈ 1e-302)"
    );
    if let SweepShape::Approach(_, d) = &shape {
        anyhow::ensure!(d[0] != 0.0 || d[1] != 0.0, "--approach: the direction dx,dy must not be zero");
    }
    let grid = match &shape {
        SweepShape::Grid(bounds) => {
            Some(match bounds {
                Some(b) => GridSpec { x: [b[0], b[1]], y: [b[2], b[3]], nx: n, ny: n },
                None => GridSpec::over_kernel(&loaded.mesh, vid, n).with_context(|| vertex_at(&loaded, v))?,
            })
        }
        _ => None,
    };
    let spec = args.spec();
    let opts = SweepOptions { connectivity, parallel: true, progress: crate::progress::terminal(), input: loaded.source.clone() };
    let job = SweepJob { mesh: &loaded.mesh, vertex: vid, shape: &shape, grid, n, spec, opts };
    let result = args.precision.dispatch(job).with_context(|| vertex_at(&loaded, v))?;
    let text = match &result {
        SweepOutput::Grid(s) => csv::grid_csv(s),
        SweepOutput::Line(s) => csv::line_csv(s),
        SweepOutput::Approach(s) => csv::approach_csv(s),
    };
    if let Some(p) = plot {
        super::output::picture_extension(p)?;
    }
    super::output::write_text(output, &text)?;
    eprintln!("wrote {} ({} precision)", output.display(), args.precision);
    if let SweepOutput::Approach(s) = &result {
        println!("{spec} toward ({}, {}): {}", s.target[0], s.target[1], s.verdicts[0].limit.short());
    }
    if let Some(p) = plot {
        let title = format!("{spec} over vertex {v}");
        match &result {
            SweepOutput::Grid(s) => {
                let opts = lplot::ContourOptions { title, ..Default::default() };
                super::output::write_atomic(p, |tmp| Ok(lplot::contour_map(tmp, s, 0, &Overlay::of_mesh(&loaded.mesh, vid, true), &opts)?))?;
            }
            SweepOutput::Line(s) => {
                let series = [Series { label: spec.to_string(), x: s.t.clone(), y: s.values[0].clone() }];
                let opts = CurveOptions { title, x_label: "t along the segment".into(), caption: lplot::caption(&s.provenance), ..Default::default() };
                super::output::write_atomic(p, |tmp| Ok(curve_plot(tmp, &series, &opts)?))?;
            }
            SweepOutput::Approach(s) => {
                let series = [Series { label: spec.to_string(), x: s.deltas.clone(), y: s.values[0].clone() }];
                let opts = CurveOptions { title, x_label: "δ".into(), y_label: "energy".into(), log_x: true, log_abs_y: true, caption: lplot::caption(&s.provenance), ..Default::default() };
                super::output::write_atomic(p, |tmp| Ok(curve_plot(tmp, &series, &opts)?))?;
            }
        }
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}
