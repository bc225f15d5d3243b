//! `paper --out DIR`: every computational claim of [SPEC §4](crate::docs::spec) (C4–C14, Figures 3.1 and 5.2),
//! recomputed into `DIR/report.md` (statement, what was computed, PASS/FAIL and why),
//! `DIR/report.json`, CSVs and pictures, including the \[M\] Figure 5.1 set.
//!
//! The claims and their verdicts are those of the registry [`super::claims::all`] (the tests judge
//! with the same verdicts); this module only loops over it and draws each claim's files.
//!
//! ```no_run
//! use hotmesh::study::{run_paper, PaperOptions};
//! // `hotmesh paper --quick --out out/paper`, as a library call.
//! let report = run_paper(std::path::Path::new("out/paper"), &PaperOptions::quick())?;
//! assert!(report.all_pass(), "{}", report.to_markdown());
//! # Ok::<(), hotmesh::study::StudyError>(())
//! ```

use super::claims::{self, c10, c11, c13, c14, c6, c7, c9, fig31, fig52, Judged, F1, T1};
use crate::energy::{EnergySpec, Star};
use crate::landscape::csv as lcsv;
use crate::plot::{contour_map, curve_plot, ContourOptions, CurveOptions, Overlay, Series};
use crate::landscape::{line_sweep, sweep_grid, BarrierReport, Connectivity, GridSpec, GridSweep, SweepOptions};
use crate::mesh::LabeledMesh;
use crate::testmeshes::{fig51, FIG51_FREE};
use super::error::{Context, Result};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Sizes of the run. The defaults finish in well under a minute in release on 2 cores.
#[derive(Clone, Debug)]
pub struct PaperOptions {
    /// Grid points along x of the contour maps (y follows the aspect ratio).
    pub grid: usize,
    /// The sizes the claims' evidence is computed at.
    pub claims: claims::Options,
    /// `png` or `svg`.
    pub image_ext: String,
    /// Told how far each sweep is (silent by default).
    pub progress: crate::progress::Progress,
}

impl Default for PaperOptions {
    fn default() -> Self {
        PaperOptions { grid: 201, claims: claims::Options::paper(), image_ext: "png".into(), progress: Default::default() }
    }
}

impl PaperOptions {
    /// Small sizes for tests.
    pub fn quick() -> Self {
        PaperOptions { grid: 41, claims: claims::Options::quick(), image_ext: "png".into(), progress: Default::default() }
    }
}

/// One claim's outcome.
#[derive(Clone, Debug, Serialize)]
pub struct ClaimOutcome {
    /// The claim's id.
    pub id: String,
    /// The claim as \[M\] states it.
    pub statement: String,
    /// Markdown: what was computed.
    pub computed: String,
    /// Whether the recomputation confirms it.
    pub pass: bool,
    /// What failed, when `pass` is false.
    pub reasons: Vec<String>,
    /// The files drawn for it, relative to the output folder.
    pub files: Vec<String>,
}

/// What [`run_paper`] did: every claim's outcome and where the files are.
#[derive(Clone, Debug, Serialize)]
pub struct PaperReport {
    /// The output folder.
    pub out: PathBuf,
    /// Every claim, in the report's order.
    pub claims: Vec<ClaimOutcome>,
    /// Wall time, in seconds.
    pub seconds: f64,
    /// The crate version that produced it.
    pub hotmesh_version: String,
}

impl PaperReport {
    /// Whether every claim passed.
    pub fn all_pass(&self) -> bool {
        self.claims.iter().all(|c| c.pass)
    }
    /// The report as Markdown: a summary table, then each claim's section.
    pub fn to_markdown(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "# [M]'s computational claims, recomputed\n");
        let _ = writeln!(
            s,
            "Produced by `hotmesh paper` (hotmesh {}), in {:.1} s. Claims are those of SPEC §4; \
             every witness, limit and rate below was found by the code.\n",
            self.hotmesh_version, self.seconds
        );
        let _ = writeln!(s, "| claim | result |\n|---|---|");
        for c in &self.claims {
            let _ = writeln!(s, "| {} | {} |", c.id, if c.pass { "PASS" } else { "FAIL" });
        }
        for c in &self.claims {
            let _ = writeln!(s, "\n## {} — {}\n", c.id, if c.pass { "PASS" } else { "FAIL" });
            let _ = writeln!(s, "**Statement.** {}\n", c.statement);
            if !c.pass {
                let _ = writeln!(s, "**Failed.**\n");
                for r in &c.reasons {
                    let _ = writeln!(s, "- {r}");
                }
                let _ = writeln!(s);
            }
            let _ = writeln!(s, "**Computed.**\n\n{}\n", c.computed);
            for f in &c.files {
                if f.ends_with(".png") || f.ends_with(".svg") {
                    let _ = writeln!(s, "![{f}]({f})\n");
                } else {
                    let _ = writeln!(s, "- [{f}]({f})");
                }
            }
        }
        s
    }
}

struct Ctx<'a> {
    out: &'a Path,
    opts: &'a PaperOptions,
}

impl Ctx<'_> {
    fn img(&self, name: &str) -> (PathBuf, String) {
        let f = format!("{name}.{}", self.opts.image_ext);
        (self.out.join(&f), f)
    }
    fn write(&self, name: &str, contents: &str) -> Result<String> {
        lcsv::write(&self.out.join(name), contents).with_context(|| format!("writing {name}"))?;
        Ok(name.to_string())
    }
    fn json(&self, name: &str, value: &impl Serialize) -> Result<String> {
        self.write(name, &serde_json::to_string_pretty(value)?)
    }
    fn sweep_opts(&self, connectivity: Connectivity, input: &str) -> SweepOptions {
        SweepOptions { connectivity, parallel: true, progress: self.opts.progress.clone(), input: input.into(), only: None }
    }
}


fn approach_plot(ctx: &Ctx, r: &BarrierReport, spec: usize, name: &str, title: &str) -> Result<String> {
    let (path, file) = ctx.img(name);
    let series: Vec<Series> = r
        .probes
        .iter()
        .map(|p| Series {
            label: format!(
                "{} ({})",
                p.kind,
                p.target_exact.as_ref().map_or(format!("{:.4}, {:.4}", p.target[0], p.target[1]), |e| format!("{}, {}", e[0], e[1]))
            ),
            x: p.approach.deltas.clone(),
            y: p.approach.values[spec].clone(),
        })
        .collect();
    curve_plot(
        &path,
        &series,
        &CurveOptions {
            title: title.into(),
            x_label: "δ (distance to the target)".into(),
            y_label: "E".into(),
            log_x: true,
            log_abs_y: true,
            caption: format!("{} | approach in {} | {}", r.provenance.specs[spec], r.provenance.precision, r.provenance.input),
            size: (1000, 650),
            ..Default::default()
        },
    )?;
    Ok(file)
}

fn contour(ctx: &Ctx, sweep: &GridSweep, spec: usize, overlay: &Overlay, name: &str, title: &str) -> Result<Vec<String>> {
    let (path, file) = ctx.img(name);
    contour_map(&path, sweep, spec, overlay, &ContourOptions { title: title.into(), ..Default::default() })?;
    let csv = ctx.write(&format!("{name}.csv"), &lcsv::grid_csv(sweep))?;
    Ok(vec![file, csv])
}

/// Runs every claim of the registry into `out`.
pub fn run_paper(out: &Path, opts: &PaperOptions) -> Result<PaperReport> {
    let t0 = Instant::now();
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let ctx = Ctx { out, opts };
    let mut claims_out = Vec::new();
    for claim in claims::all() {
        let judged = claim.judge(&opts.claims);
        let files = artifacts(&ctx, &judged).with_context(|| format!("files of {}", judged.id))?;
        claims_out.push(ClaimOutcome {
            id: judged.id.into(),
            statement: judged.statement.into(),
            computed: judged.markdown,
            pass: judged.verdict.pass,
            reasons: judged.verdict.reasons,
            files,
        });
    }
    let report = PaperReport {
        out: out.to_path_buf(),
        claims: claims_out,
        seconds: t0.elapsed().as_secs_f64(),
        hotmesh_version: env!("CARGO_PKG_VERSION").into(),
    };
    lcsv::write(&out.join("report.md"), &report.to_markdown())?;
    lcsv::write(&out.join("report.json"), &serde_json::to_string_pretty(&report)?)?;
    Ok(report)
}

/// The files (JSON of the evidence, pictures, CSVs) a claim's section links to, by the type of
/// its evidence.
fn artifacts(ctx: &Ctx, j: &Judged) -> Result<Vec<String>> {
    if let Some(e) = j.evidence::<c6::Evidence>() {
        return Ok(vec![ctx.json("c6_witness.json", e)?]);
    }
    if let Some(e) = j.evidence::<fig31::Evidence>() {
        return fig31_files(ctx, e);
    }
    if let Some(e) = j.evidence::<c7::Evidence>() {
        return c7_files(ctx, e);
    }
    if let Some(e) = j.evidence::<c9::Evidence>() {
        return Ok(vec![
            ctx.json("fig51_barriers.json", e)?,
            approach_plot(ctx, e, c9::F_COLUMN, "c9_f12_approach", "C9: f_{1,2}(M(x,y)) along approaches to the kernel boundary")?,
        ]);
    }
    if let Some(e) = j.evidence::<c10::Evidence>() {
        return Ok(vec![
            ctx.json("c10_barriers.json", &e.hexagon)?,
            approach_plot(ctx, &e.hexagon, c10::T_COLUMN, "c10_t12_approach", "C10: t_{1,2}, unequal weights, approaches to the kernel boundary")?,
            ctx.json("c10_corners.json", &e.corners)?,
        ]);
    }
    if let Some(e) = j.evidence::<c11::Evidence>() {
        let [bar0, bar1, _] = c11::FIG51_COLUMNS;
        return Ok(vec![
            ctx.json("c11_hexagon_barriers.json", &e.hexagon)?,
            approach_plot(ctx, &e.fig51, bar1, "c11_bar1_approach", "C11: HOT-bar ★1 along approaches (Figure 5.1 mesh)")?,
            approach_plot(ctx, &e.fig51, bar0, "c11_bar0_approach", "C11: HOT-bar ★0 along approaches (Figure 5.1 mesh)")?,
        ]);
    }
    if let Some(e) = j.evidence::<c13::Evidence>() {
        return Ok(vec![ctx.json("c13_search.json", e)?]);
    }
    if let Some(e) = j.evidence::<c14::Evidence>() {
        return c14_files(ctx, e);
    }
    if j.evidence::<fig52::Evidence>().is_some() {
        return fig52_files(ctx);
    }
    Ok(vec![])
}

/// Figure 3.1-like: contours of the edge terms `f(σ)`, `t(σ)` as the free vertex moves above σ,
/// and the judged curve along x = 0.
fn fig31_files(ctx: &Ctx, e: &fig31::Evidence) -> Result<Vec<String>> {
    let mesh = fig31::mesh();
    let grid = GridSpec::with_square_cells([-2.0, 2.0], [0.02, 2.0], ctx.opts.grid);
    let sw = fig31::edge_grid(&mesh, fig31::FREE, fig31::EDGE, &grid, &[F1, T1], "Fig 3.1-like: edge (-1,0)-(1,0), fixed apex (0,-√3)");
    let ov = Overlay { edges: vec![([-1.0, 0.0], [1.0, 0.0])], kernel: vec![], vertex: Some([0.0, 1.0]), marks: vec![] };
    let mut files = contour(ctx, &sw, 0, &ov, "fig31_f_edge", "Fig 3.1-like: f_{1,2}(σ), σ = (-1,0)–(1,0)")?;
    files.extend(contour(ctx, &sw, 1, &ov, "fig31_t_edge", "Fig 3.1-like: t_{1,2}(σ)")?);
    let (path, file) = ctx.img("fig31_curve");
    curve_plot(
        &path,
        &[
            Series { label: "f_{1,2}(σ)".into(), x: e.y.clone(), y: e.f.clone() },
            Series { label: "t_{1,2}(σ)".into(), x: e.y.clone(), y: e.t.clone() },
        ],
        &CurveOptions {
            title: "Fig 3.1-like: edge energy as the vertex (0, y) approaches σ".into(),
            x_label: "y".into(),
            y_label: "edge energy".into(),
            caption: "per-edge f_{1,2} vs t_{1,2}, f64, connectivity kept".into(),
            ..Default::default()
        },
    )?;
    files.push(file);
    Ok(files)
}

/// C7's witnesses and the \[M\] Figure 5.1 set: the curve `h ↦ ★1-HOT(M_D(h, 0))` and contours of
/// `f_{1,2}(M(x,y))` and `★1-HOT(M_D(x,y))` over the kernel.
fn c7_files(ctx: &Ctx, e: &c7::Evidence) -> Result<Vec<String>> {
    let m = fig51();
    let mut files = vec![ctx.json("c7_convexity.json", &(&e.md.witness, &e.keep.witness))?];
    let line = line_sweep::<crate::energy::Bounded<f64>>(
        &m,
        FIG51_FREE,
        [4.0 + 1.0 / 128.0, 0.0],
        [8.0 - 1.0 / 128.0, 0.0],
        1001,
        &[F1],
        &ctx.sweep_opts(Connectivity::Delaunay, "[M] Figure 5.1 mesh"),
    )?;
    files.push(ctx.write("fig51_curve_md.csv", &lcsv::line_csv(&line))?);
    let (path, file) = ctx.img("fig51_curve_md");
    let marks = e
        .md
        .witness
        .as_ref()
        .map(|w| vec![([w.points[1][0], w.values_f64[1]], format!("witness h = {}", w.points[1][0]))])
        .unwrap_or_default();
    curve_plot(
        &path,
        &[Series { label: "★1-HOT(M_D(h,0))".into(), x: line.points.iter().map(|p| p[0]).collect(), y: line.values[0].clone() }],
        &CurveOptions {
            title: "[M] Fig 5.1 (bottom left): h ↦ ★1-HOT(M_D(h, 0))".into(),
            x_label: "h".into(),
            y_label: "★1-HOT".into(),
            marks,
            caption: line.provenance.caption(),
            ..Default::default()
        },
    )?;
    files.push(file);
    // Contours over the kernel (padded).
    let grid = GridSpec::with_square_cells([3.8, 8.2], [-0.45, 0.45], ctx.opts.grid);
    let mut ov = Overlay::of_mesh(&m, FIG51_FREE, true);
    if let Some(w) = &e.keep.witness {
        ov.marks.push((w.points[1], "non-convexity witness".into()));
    }
    let sk = sweep_grid::<crate::energy::Bounded<f64>>(&m, FIG51_FREE, &grid, &[F1], &ctx.sweep_opts(Connectivity::Keep, "[M] Figure 5.1 mesh"))?;
    files.extend(contour(ctx, &sk, 0, &ov, "fig51_f12_M", "[M] Fig 5.1 (top right): f_{1,2}(M(x,y))")?);
    let sd = sweep_grid::<crate::energy::Bounded<f64>>(&m, FIG51_FREE, &grid, &[F1], &ctx.sweep_opts(Connectivity::Delaunay, "[M] Figure 5.1 mesh"))?;
    let mut ov_d = Overlay::of_mesh(&m, FIG51_FREE, true);
    ov_d.marks.clear();
    files.extend(contour(ctx, &sd, 0, &ov_d, "fig51_hot1_MD", "[M] Fig 5.1 (bottom right): ★1-HOT(M_D(x,y))")?);
    Ok(files)
}

fn c14_files(ctx: &Ctx, e: &c14::Evidence) -> Result<Vec<String>> {
    let (path, file) = ctx.img("c14_four_point");
    let mut series = Vec::new();
    for s in Star::ALL {
        let i = s.index();
        series.push(Series { label: format!("f_{i}(M') (kept ijk, jil)"), x: e.h.clone(), y: e.f_m_prime[i].iter().map(|&v| Some(v)).collect() });
        series.push(Series { label: format!("★{i}-HOT(M'') (Delaunay)"), x: e.h.clone(), y: e.hot_m_second[i].iter().map(|&v| Some(v)).collect() });
    }
    curve_plot(
        &path,
        &series,
        &CurveOptions {
            title: "C14 / [M] Fig 4.2: x_k = (0,h), x_i,x_j,x_l = (-1,0),(1,0),(0,-1)".into(),
            x_label: "h".into(),
            y_label: "energy".into(),
            caption: format!("★p-HOT(M) at h = 1: {:?} | f64, [H] signed formulas", e.hot_m),
            ..Default::default()
        },
    )?;
    Ok(vec![file, ctx.json("c14_four_point.json", e)?])
}

/// Figure 5.2-like: per-triangle contours `f_j(x, y) = ★-HOT(Δ(v_j, v_{j+1}, (x, y)))`, on one
/// triangle and on each triangle of the Figure 5.1 patch.
fn fig52_files(ctx: &Ctx) -> Result<Vec<String>> {
    let tri = fig52::triangle();
    let grid = GridSpec::with_square_cells([-2.0, 2.0], [0.02, 2.0], ctx.opts.grid);
    let specs: Vec<EnergySpec> = Star::ALL.iter().map(|&s| EnergySpec::formula(s)).collect();
    let sw = sweep_grid::<crate::energy::Bounded<f64>>(&tri, fig52::APEX, &grid, &specs, &ctx.sweep_opts(Connectivity::Keep, "Fig 5.2-like: one triangle on (-1,0)-(1,0)"))?;
    let ov = Overlay { edges: vec![([-1.0, 0.0], [1.0, 0.0])], kernel: vec![], vertex: Some([0.0, 1.0]), marks: vec![] };
    let mut files = Vec::new();
    for s in Star::ALL {
        files.extend(contour(ctx, &sw, s.index(), &ov, &format!("fig52_star{}", s.index()), &format!("Fig 5.2-like: f_j = ★{}-HOT(Δ((-1,0),(1,0),(x,y)))", s.index()))?);
    }
    let m = fig51();
    let patch = m.patch(FIG51_FREE);
    for (j, &(a, b)) in patch.link_edges.iter().enumerate() {
        let t = LabeledMesh::from_arrays(&[m.point(a), m.point(b), m.point(FIG51_FREE)], None, &[[0, 1, 2]]).expect("valid");
        let g = GridSpec::with_square_cells([3.8, 8.2], [-0.45, 0.45], ctx.opts.grid / 2);
        let sw = sweep_grid::<crate::energy::Bounded<f64>>(&t, fig52::APEX, &g, &[F1], &ctx.sweep_opts(Connectivity::Keep, "Fig 5.1 patch triangle"))?;
        let mut ov = Overlay::of_mesh(&m, FIG51_FREE, true);
        ov.marks.clear();
        files.extend(contour(ctx, &sw, 0, &ov, &format!("fig52_fig51_triangle{j}"), &format!("f_{j}(x,y) = ★1-HOT(Δ(v{a}, v{b}, (x,y)))"))?);
    }
    Ok(files)
}
