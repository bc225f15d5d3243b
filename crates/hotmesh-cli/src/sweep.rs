//! `sweep`: one vertex over a grid, a segment or an approach sequence.

use super::args::EnergyArgs;
use super::commands::{Session, vertex_at, vertex_of};
use anyhow::{Context, Result};
use hotmesh::energy::{Bounded, EnergySpec, Precision, Unvouched, Vouching, AUTO_TARGET, VOUCH_TARGET};
use hotmesh::landscape::SweepOptions;
use hotmesh::scalar::Exact;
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

/// One sweep, to be run in a number type that bounds its errors (`Bounded<f64>`,
/// `Bounded<MPFR>`, or exact).
struct SweepJob<'a> {
    mesh: &'a hotmesh::mesh::LabeledMesh,
    vertex: hotmesh::mesh::VertexId,
    shape: &'a SweepShape,
    grid: Option<hotmesh::landscape::GridSpec>,
    n: usize,
    spec: EnergySpec,
    opts: hotmesh::landscape::SweepOptions,
}

impl SweepJob<'_> {
    fn run<S: Vouching>(&self) -> Result<SweepOutput, hotmesh::landscape::LandscapeError> {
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

/// `Bounded<S>` for the f64 or MPFR type that [`Precision::dispatch_float`] picks.
struct InBounded<'a, 'b>(&'a SweepJob<'b>);

impl hotmesh::energy::AtFloatPrecision for InBounded<'_, '_> {
    type Output = Result<SweepOutput, hotmesh::landscape::LandscapeError>;
    fn run<S: hotmesh::energy::Rounding>(self) -> Self::Output {
        self.0.run::<Bounded<S>>()
    }
}

impl SweepOutput {
    fn evaluations(&mut self) -> (&mut Vec<Vec<Option<f64>>>, &mut Vec<Vec<Option<f64>>>) {
        match self {
            SweepOutput::Grid(s) => (&mut s.values, &mut s.bounds),
            SweepOutput::Line(s) => (&mut s.values, &mut s.bounds),
            SweepOutput::Approach(s) => (&mut s.values, &mut s.bounds),
        }
    }
    fn provenance(&mut self) -> &mut hotmesh::landscape::Provenance {
        match self {
            SweepOutput::Grid(s) => &mut s.provenance,
            SweepOutput::Line(s) => &mut s.provenance,
            SweepOutput::Approach(s) => &mut s.provenance,
        }
    }
    /// The position of point `i`, for messages.
    fn point(&self, i: usize) -> String {
        match self {
            SweepOutput::Grid(s) => format!("grid point ({}, {})", s.xs[i % s.grid.nx], s.ys[i / s.grid.nx]),
            SweepOutput::Line(s) => format!("point {i} of the segment, ({}, {})", s.points[i][0], s.points[i][1]),
            SweepOutput::Approach(s) => format!("step {i} of the approach, δ = {:e}", s.deltas[i]),
        }
    }
}

/// Runs the sweep at `precision`. At f64 and MPFR every value must be vouched for (its bound
/// within [`VOUCH_TARGET`] of it), or the sweep is refused (exit 3) naming the first point that
/// is not. `auto` evaluates every point in `Bounded<f64>`, the points it cannot vouch for within
/// [`AUTO_TARGET`] again in `Bounded<MPFR-256>`, and what is left exactly; `exact` is exact.
fn run_vouched(job: &SweepJob, precision: Precision) -> Result<SweepOutput> {
    use hotmesh::landscape::Evaluations;
    let mut out = match precision {
        Precision::F64 | Precision::Mpfr(_) => precision.dispatch_float(InBounded(job))?,
        Precision::Exact => job.run::<Exact>()?,
        Precision::Auto => {
            let mut out = job.run::<Bounded<f64>>()?;
            let total = out.evaluations().0.first().map_or(0, Vec::len);
            // How many points each rung was asked to re-evaluate (each a subset of the last).
            let mut climbed = Vec::new();
            for rung in [Precision::Mpfr(256), Precision::Exact] {
                let (values, bounds) = out.evaluations();
                let mask = Evaluations::unvouched_points(values, bounds, AUTO_TARGET);
                let count = mask.iter().filter(|&&m| m).count();
                if count == 0 {
                    break;
                }
                let again = SweepJob { opts: SweepOptions { only: Some(std::sync::Arc::new(mask.clone())), ..job.opts.clone() }, grid: job.grid.clone(), ..*job };
                let mut higher = match rung {
                    Precision::Exact => again.run::<Exact>()?,
                    _ => again.run::<Bounded<hotmesh::scalar::Mpfr256>>()?,
                };
                let (hv, hb) = higher.evaluations();
                let (values, bounds) = out.evaluations();
                Evaluations::take_from(values, bounds, hv, hb, &mask);
                climbed.push(count);
            }
            let at = |k: usize| climbed.get(k).copied().unwrap_or(0);
            let finals = [("f64", total - at(0)), ("mpfr:256", at(0) - at(1)), ("exact", at(1))];
            let summary: Vec<String> = finals.iter().filter(|f| f.1 > 0).map(|(p, c)| format!("{p} at {c} points")).collect();
            out.provenance().precision = format!("auto ({})", summary.join(", "));
            out
        }
    };
    // The verdict rests on the values finally kept.
    if let SweepOutput::Approach(s) = &mut out {
        s.verdicts = s.values.iter().zip(&s.bounds).map(|(v, b)| hotmesh::landscape::classify_approach(&s.deltas, v, Some(b))).collect();
    }
    // At f64 and MPFR a value must be vouched for to 1e-6; exactly (and at auto's last rung) a
    // value is always known, but one beyond f64's range cannot be written.
    let (target, advice) = match precision {
        Precision::F64 | Precision::Mpfr(_) => (VOUCH_TARGET, "rerun with --precision auto or exact"),
        Precision::Auto | Precision::Exact => (f64::INFINITY, "the exact value is beyond f64's range: rescale the mesh towards unit size"),
    };
    {
        let (values, bounds) = out.evaluations();
        if let Some((sp, i)) = Evaluations::first_unvouched(values, bounds, target) {
            let (value, bound) = (values[sp][i].unwrap_or(f64::NAN), bounds[sp][i].unwrap_or(f64::INFINITY));
            return Err(anyhow::Error::new(Unvouched {
                spec: job.spec.to_string(),
                precision: precision.to_string(),
                value,
                bound,
                relative: if bound == 0.0 { 0.0 } else { bound / value.abs() },
                target: VOUCH_TARGET,
                worst: format!(", at {}", out.point(i)),
                advice: advice.into(),
            }));
        }
    }
    Ok(out)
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
    use hotmesh::landscape::{csv, GridSpec};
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
    // A picture whose axes cannot be drawn is refused before the sweep is computed.
    if let Some(p) = plot {
        super::output::picture_extension(p)?;
        if let Some(g) = &grid {
            hotmesh::plot::check_contour_axes(p, g)?;
        }
    }
    let spec = args.spec();
    let opts = SweepOptions { connectivity, parallel: true, progress: crate::progress::terminal(), input: loaded.source.clone(), only: None };
    let job = SweepJob { mesh: &loaded.mesh, vertex: vid, shape: &shape, grid, n, spec, opts };
    let result = run_vouched(&job, args.precision).with_context(|| vertex_at(&loaded, v))?;
    let text = match &result {
        SweepOutput::Grid(s) => csv::grid_csv(s),
        SweepOutput::Line(s) => csv::line_csv(s),
        SweepOutput::Approach(s) => csv::approach_csv(s),
    };
    super::output::write_text(output, &text)?;
    eprintln!("wrote {} ({} precision)", output.display(), args.precision);
    if let SweepOutput::Approach(s) = &result {
        println!("{spec} toward ({}, {}): {}", s.target[0], s.target[1], s.verdicts[0].short());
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
