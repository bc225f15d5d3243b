//! `paper --out DIR`: every computational claim of SPEC §4 (C4–C12, and C14's example),
//! recomputed into `DIR/report.md` (statement, what was computed, PASS/FAIL), `DIR/report.json`,
//! CSVs and pictures, including the \[M\] Figure 5.1 set.

use super::claims::{self, F1, T1};
use crate::energy::{breakdown_with, EnergySpec, MovedVertex, Star};
use crate::landscape::csv as lcsv;
use crate::landscape::plot::{contour_map, curve_plot, ContourOptions, CurveOptions, Overlay, Series};
use crate::landscape::{
    line_sweep, sweep_grid, BarrierReport, Connectivity, GridSpec, GridSweep, Limit, Provenance, SweepOptions,
};
use crate::mesh::{LabeledMesh, VertexId};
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
    /// Steps of each barrier approach sequence (δ halves each step).
    pub approach_steps: usize,
    /// `png` or `svg`.
    pub image_ext: String,
    /// Told how far each sweep is (silent by default).
    pub progress: crate::progress::Progress,
    /// Random meshes for C4/C5/C12 and seeds searched for C6.
    pub random_meshes: u64,
}

impl Default for PaperOptions {
    fn default() -> Self {
        PaperOptions { grid: 201, approach_steps: 36, image_ext: "png".into(), progress: Default::default(), random_meshes: 60 }
    }
}

impl PaperOptions {
    /// Small sizes for tests.
    pub fn quick() -> Self {
        PaperOptions { grid: 41, approach_steps: 24, image_ext: "png".into(), progress: Default::default(), random_meshes: 8 }
    }
}

/// One claim's outcome.
#[derive(Clone, Debug, Serialize)]
pub struct ClaimOutcome {
    pub id: String,
    pub statement: String,
    /// Markdown: what was computed.
    pub computed: String,
    pub pass: bool,
    pub files: Vec<String>,
}

#[derive(Clone, Debug, Serialize)]
pub struct PaperReport {
    pub out: PathBuf,
    pub claims: Vec<ClaimOutcome>,
    pub seconds: f64,
    pub hotmesh_version: String,
}

impl PaperReport {
    pub fn all_pass(&self) -> bool {
        self.claims.iter().all(|c| c.pass)
    }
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
    fn sweep_opts(&self, connectivity: Connectivity, input: &str) -> SweepOptions {
        SweepOptions { connectivity, parallel: true, progress: self.opts.progress.clone(), input: input.into() }
    }
}

fn grid_for(x: [f64; 2], y: [f64; 2], nx: usize) -> GridSpec {
    let ny = (((y[1] - y[0]) / (x[1] - x[0])) * (nx as f64)).round().max(9.0) as usize;
    GridSpec { x, y, nx, ny }
}

fn barrier_table(r: &BarrierReport) -> String {
    r.to_markdown()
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

/// A grid sweep of one edge's per-edge contribution (for Figure 3.1): `f` and `t` on edge `e`.
pub(crate) fn edge_grid(mesh: &LabeledMesh, v: VertexId, edge: [usize; 2], grid: &GridSpec, specs: &[EnergySpec], input: &str) -> GridSweep {
    use rayon::prelude::*;
    let xs = crate::landscape::linspace(grid.x[0], grid.x[1], grid.nx);
    let ys = crate::landscape::linspace(grid.y[0], grid.y[1], grid.ny);
    let e = mesh
        .topology
        .edge_ids()
        .find(|&e| {
            let [a, b] = mesh.topology.edge(e);
            (a.index(), b.index()) == (edge[0].min(edge[1]), edge[0].max(edge[1]))
        })
        .expect("edge exists");
    let pts: Vec<[f64; 2]> = ys.iter().flat_map(|&y| xs.iter().map(move |&x| [x, y])).collect();
    let rows: Vec<Vec<Option<f64>>> = pts
        .par_iter()
        .map(|p| {
            let labels = MovedVertex { base: &mesh.labels, vertex: v, point: *p, weight: mesh.weight(v) };
            specs
                .iter()
                .map(|s| breakdown_with::<f64, _, _>(&mesh.topology, &labels, &labels, s).ok().map(|b| b.per_edge[e.index()]))
                .collect()
        })
        .collect();
    let values = (0..specs.len()).map(|s| rows.iter().map(|r| r[s]).collect()).collect();
    let mut provenance = Provenance::new::<f64>(input, v, specs, Connectivity::Keep);
    provenance.notes.push(format!("per-edge contribution of edge {}–{}", edge[0], edge[1]));
    GridSweep { provenance, grid: grid.clone(), xs, ys, values }
}

fn verdict_all(r: &BarrierReport, spec: usize, pred: impl Fn(&crate::landscape::BarrierProbe, &Limit) -> bool) -> bool {
    r.probes.iter().all(|p| pred(p, &p.approach.verdicts[spec].limit))
}

fn rates(r: &BarrierReport, spec: usize) -> String {
    let v: std::collections::BTreeSet<String> = r
        .probes
        .iter()
        .filter_map(|p| match p.approach.verdicts[spec].limit {
            Limit::PlusInfinity { rate } | Limit::MinusInfinity { rate } => Some(format!("{rate:.3}")),
            _ => None,
        })
        .collect();
    v.into_iter().collect::<Vec<_>>().join(", ")
}

/// Runs every claim into `out`.
pub fn run_paper(out: &Path, opts: &PaperOptions) -> Result<PaperReport> {
    let t0 = Instant::now();
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let ctx = Ctx { out, opts };
    let mut claims_out = Vec::new();
    let n = opts.random_meshes;

    // C4.
    let c4 = claims::c4(0..n);
    claims_out.push(ClaimOutcome {
        id: "C4".into(),
        statement: "t_{1,2} ≥ 0 for every labeled abstract triangulation.".into(),
        computed: format!(
            "Exact t_{{1,2}} on {} seeded random labeled abstract triangulations (7 points, jitter 0.35 so triangles \
             invert, weights in ±0.05; seeds {:?}): {} negative; smallest value {:.6e} (seed {}). The proof is in proofs/.",
            c4.meshes, c4.seeds, c4.negatives, c4.min_value, c4.min_seed
        ),
        pass: c4.negatives == 0,
        files: vec![],
    });

    // C5.
    let c5 = claims::c5(n.min(30));
    claims_out.push(ClaimOutcome {
        id: "C5".into(),
        statement: "On a regular triangulation f_{1,2} and t_{1,2} agree edge by edge on interior edges; on a boundary \
                    edge iff its h ≥ 0. On the Figure 5.1 mesh f_1 = 8187/8, t_1 = 1258787/8."
            .into(),
        computed: format!(
            "Figure 5.1 mesh, exact: f_1 = {}, t_1 = {}; interior edges where they differ: {}; boundary edges where they \
             differ (a, b, h<0): {:?}. Over {} random Delaunay meshes (12 points, weights 0): interior disagreements {}, \
             boundary edges where (f = t) ≠ (h ≥ 0): {}.",
            c5.f1_fig51,
            c5.t1_fig51,
            c5.fig51_interior_disagreements,
            c5.fig51_boundary_disagreements,
            c5.random_meshes,
            c5.random_interior_disagreements,
            c5.random_boundary_mismatches
        ),
        pass: c5.f1_fig51 == "8187/8"
            && c5.t1_fig51 == "1258787/8"
            && c5.fig51_interior_disagreements == 0
            && c5.fig51_boundary_disagreements.len() == 2
            && c5.fig51_boundary_disagreements.iter().all(|d| d.2)
            && c5.random_interior_disagreements == 0
            && c5.random_boundary_mismatches == 0,
        files: vec![],
    });

    // C6.
    let c6 = claims::c6(0..(n * 4), 0.3);
    let c6_file = ctx.write("c6_witness.json", &serde_json::to_string_pretty(&c6)?)?;
    claims_out.push(ClaimOutcome {
        id: "C6".into(),
        statement: "f_{1,2} is negative on some non-regular labeled triangulations ([M] Fig. 3.1).".into(),
        computed: format!(
            "With equal weights each triangle's E_1(Δ) is a positive integral, so a negative *total* needs unequal \
             weights (a negative *edge* term is the Fig 3.1 picture below). Searched {} seeded random labeled abstract \
             triangulations (6 points, jitter 0.45, weights in ±0.3): {} have f_{{1,2}} < 0, each confirmed in exact \
             arithmetic. First witness: seed {:?}, f_{{1,2}} = {} ≈ {:.6e}; locally regular: {} (c6_witness.json has \
             its points, weights and triangles).",
            c6.searched,
            c6.found,
            c6.seed,
            c6.f1_exact.clone().unwrap_or_default(),
            c6.f1.unwrap_or(f64::NAN),
            c6.locally_regular
        ),
        pass: c6.found > 0 && !c6.locally_regular,
        files: vec![c6_file],
    });

    // Figure 3.1-like: f(σ) and t(σ) of the shared edge as the free vertex moves above it.
    {
        let s3 = 3f64.sqrt();
        let mesh = LabeledMesh::from_arrays(&[[-1.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, -s3]], None, &[[0, 1, 2], [1, 0, 3]])
            .expect("valid");
        let grid = grid_for([-2.0, 2.0], [0.02, 2.0], opts.grid);
        let sw = edge_grid(&mesh, VertexId(2), [0, 1], &grid, &[F1, T1], "Fig 3.1-like: edge (-1,0)-(1,0), fixed apex (0,-√3)");
        let ov = Overlay { edges: vec![([-1.0, 0.0], [1.0, 0.0])], kernel: vec![], vertex: Some([0.0, 1.0]), marks: vec![] };
        let mut files = contour(&ctx, &sw, 0, &ov, "fig31_f_edge", "Fig 3.1-like: f_{1,2}(σ), σ = (-1,0)–(1,0)")?;
        files.extend(contour(&ctx, &sw, 1, &ov, "fig31_t_edge", "Fig 3.1-like: t_{1,2}(σ)")?);
        // The curve along x = 0.
        let line = edge_grid(&mesh, VertexId(2), [0, 1], &GridSpec { x: [0.0, 0.0], y: [2.0, 0.005], nx: 1, ny: 400 }, &[F1, T1], "");
        let (path, file) = ctx.img("fig31_curve");
        curve_plot(
            &path,
            &[
                Series { label: "f_{1,2}(σ)".into(), x: line.ys.clone(), y: line.values[0].clone() },
                Series { label: "t_{1,2}(σ)".into(), x: line.ys.clone(), y: line.values[1].clone() },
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
        let last = line.values[0].iter().rev().flatten().next().copied().unwrap_or(f64::NAN);
        let last_t = line.values[1].iter().rev().flatten().next().copied().unwrap_or(f64::NAN);
        claims_out.push(ClaimOutcome {
            id: "Fig 3.1".into(),
            statement: "(Picture.) The formula-based f_{1,2}(σ) → −∞ as the free vertex moves toward σ, while the \
                        theory-based t_{1,2}(σ) → +∞."
                .into(),
            computed: format!("At (0, 0.005): f(σ) = {last:.4e}, t(σ) = {last_t:.4e}."),
            pass: last < 0.0 && last_t > 0.0 && last_t.abs() > 1e3,
            files,
        });
    }

    // C7 and the Figure 5.1 set.
    {
        let m = fig51();
        let md = claims::c7_md_line(513);
        let keep = claims::c7_keep([5.75, 0.0], 24, 129);
        let mut files = vec![ctx.write("c7_convexity.json", &serde_json::to_string_pretty(&(&md.witness, &keep.witness))?)?];
        // Curve h ↦ ★1-HOT(M_D(h, 0)).
        let line = line_sweep::<f64>(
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
        let marks = md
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
        let grid = grid_for([3.8, 8.2], [-0.45, 0.45], opts.grid);
        let mut ov = Overlay::of_mesh(&m, FIG51_FREE, true);
        if let Some(w) = &keep.witness {
            ov.marks.push((w.points[1], "non-convexity witness".into()));
        }
        let sk = sweep_grid::<f64>(&m, FIG51_FREE, &grid, &[F1], &ctx.sweep_opts(Connectivity::Keep, "[M] Figure 5.1 mesh"))?;
        files.extend(contour(&ctx, &sk, 0, &ov, "fig51_f12_M", "[M] Fig 5.1 (top right): f_{1,2}(M(x,y))")?);
        let sd = sweep_grid::<f64>(&m, FIG51_FREE, &grid, &[F1], &ctx.sweep_opts(Connectivity::Delaunay, "[M] Figure 5.1 mesh"))?;
        let mut ov_d = Overlay::of_mesh(&m, FIG51_FREE, true);
        ov_d.marks.clear();
        files.extend(contour(&ctx, &sd, 0, &ov_d, "fig51_hot1_MD", "[M] Fig 5.1 (bottom right): ★1-HOT(M_D(x,y))")?);
        let describe = |r: &crate::landscape::ConvexityReport| match &r.witness {
            Some(w) => format!(
                "points ({}, {}), ({}, {}), ({}, {}) (step {} along {:?}); values {:.10}, {:.10}, {:.10}; second difference \
                 exact = {} ≈ {:.6e} (f64: {:.6e}); {} negative f64 candidates in all",
                w.points[0][0], w.points[0][1], w.points[1][0], w.points[1][1], w.points[2][0], w.points[2][1], w.step,
                w.direction, w.values_f64[0], w.values_f64[1], w.values_f64[2], w.second_difference_exact,
                w.second_difference_exact_f64, w.second_difference_f64, r.negative_candidates
            ),
            None => "no confirmed witness".into(),
        };
        claims_out.push(ClaimOutcome {
            id: "C7".into(),
            statement: "[M] Thm 5.1: on the Figure 5.1 mesh, h ↦ ★1-HOT(M_D(h, 0)) for h in (4, 8) is not convex (and \
                        f_{1,2}(M(x,y)) is not convex). ★1-HOT of a Delaunay mesh is evaluated with [H]'s signed formulas \
                        (f_{1,2}, boundary signed)."
                .into(),
            computed: format!(
                "Witness found by searching second differences on a dyadic grid of h in (4, 8), confirmed in exact \
                 arithmetic: {}.\n\nInside the kernel, f_{{1,2}}(M(x,y)) along 24 lines through (5.75, 0): {}.",
                describe(&md),
                describe(&keep)
            ),
            pass: md.witness.as_ref().is_some_and(|w| w.confirmed && w.points.iter().all(|p| p[0] > 4.0 && p[0] < 8.0 && p[1] == 0.0)),
            files,
        });
    }

    // C8.
    let c8 = claims::c8();
    claims_out.push(ClaimOutcome {
        id: "C8".into(),
        statement: "The kernel of vertex (6,0) in the Figure 5.1 mesh is (4,0), (16/3,-1/3), (8,0), (16/3,1/3).".into(),
        computed: format!(
            "Exact kernel (rational clipping of the patch by its link half-planes): {}.",
            c8.kernel_exact.iter().map(|p| format!("({}, {})", p[0], p[1])).collect::<Vec<_>>().join(", ")
        ),
        pass: c8.equal,
        files: vec![],
    });

    // C9 and C11 on Figure 5.1.
    let fb = claims::fig51_barriers(opts.approach_steps);
    let mut files = vec![ctx.write("fig51_barriers.json", &serde_json::to_string_pretty(&fb)?)?];
    files.push(approach_plot(&ctx, &fb, 0, "c9_f12_approach", "C9: f_{1,2}(M(x,y)) along approaches to the kernel boundary")?);
    let link = |p: &crate::landscape::BarrierProbe| {
        p.target_exact.as_ref().is_some_and(|e| (e[0] == "4" || e[0] == "8") && e[1] == "0")
    };
    // As strict as tests/claims_c9.rs: six finite limits (two link vertices, three directions
    // each), +∞ with rate > 0.9 everywhere else; no probes is a failure, not a pass.
    let c9_finite = fb.probes.iter().filter(|p| p.approach.verdicts[0].limit.is_finite()).count();
    let c9_pass = c9_finite == 6
        && fb.probes.len() > 6
        && verdict_all(&fb, 0, |p, l| match l {
            Limit::PlusInfinity { rate } => !link(p) && *rate > 0.9,
            Limit::Finite { .. } => link(p),
            _ => false,
        });
    claims_out.push(ClaimOutcome {
        id: "C9".into(),
        statement: "[M] Thm 6.1: from inside the kernel, f_{1,2}(M(x,y)) tends to a finite value toward (4,0) or (8,0), \
                    and to +∞ toward every other boundary point of the kernel."
            .into(),
        computed: format!(
            "Approach sequences in MPFR-256, δ halving {} times, toward every kernel vertex, kernel-edge midpoint and root \
             of p_ij on the kernel boundary (columns: f_{{1,2}}, t_{{1,2}}, HOT-bar ★0, ★1, ★2). Blow-up rates of f_{{1,2}}: \
             {}.\n\n{}",
            opts.approach_steps,
            rates(&fb, 0),
            barrier_table(&fb)
        ),
        pass: c9_pass,
        files: files.clone(),
    });

    // C10.
    let c10 = claims::c10(opts.approach_steps);
    let regular = claims::locally_regular(&claims::c10_mesh());
    let mut c10_files = vec![
        ctx.write("c10_barriers.json", &serde_json::to_string_pretty(&c10)?)?,
        approach_plot(&ctx, &c10, 0, "c10_t12_approach", "C10: t_{1,2}, unequal weights, approaches to the kernel boundary")?,
    ];
    let hexagon_pass = regular && verdict_all(&c10, 0, |p, l| p.theorem_finite == l.is_finite() && (l.is_finite() || l.is_plus_infinity()));
    // The corner search (exact rationals): [M]'s statement looks at one axis; at a kernel corner
    // two link lines meet and both triangles flatten.
    let corners = crate::landscape::barrier::corner_search(&fig51(), FIG51_FREE, &T1).context("C10 corner search")?;
    let corrected_all = !corners.is_empty() && corners.iter().all(|c| c.corrected_holds());
    let counter: Vec<&crate::landscape::barrier::CornerCase> = corners.iter().filter(|c| c.refutes_statement() && c.regular).collect();
    let c10_pass = hexagon_pass && corrected_all && !counter.is_empty();
    c10_files.push(ctx.write("c10_corners.json", &serde_json::to_string_pretty(&corners)?)?);
    let witness10 = counter.first().map_or("none found".to_string(), |c| {
        let rate = match c.limit {
            Limit::PlusInfinity { rate } | Limit::MinusInfinity { rate } => format!("{rate:.3}"),
            _ => "—".into(),
        };
        format!(
            "Figure 5.1 mesh with weights ({}), corner b = ({}, {}) of the kernel, axis = link edge {}–{} (p_axis(b) = 0, \
             so the statement predicts a finite limit), approach b + δ({}, {}); the line of link edge(s) {} also holds b, \
             with q = {}. Exact t_{{1,2}} at δ = {}: {}; t → +∞ like δ^-{rate}. Regular (exactly): {}",
            c.weights.join(", "),
            c.corner[0],
            c.corner[1],
            c.axis.0,
            c.axis.1,
            c.normal[0],
            c.normal[1],
            c.lines.iter().filter(|&&e| e != c.axis).map(|e| format!("{}–{}", e.0, e.1)).collect::<Vec<_>>().join(", "),
            c.q_values.join(", "),
            c.samples.iter().map(|s| format!("{:.0e}", s.0)).collect::<Vec<_>>().join(", "),
            c.samples.iter().map(|s| format!("{:.4e}", s.1)).collect::<Vec<_>>().join(", "),
            c.regular
        )
    });
    let corner_rows = corners
        .iter()
        .map(|c| {
            format!(
                "| ({}, {}) | {}–{} | {} | {} | {} | {} | {} |",
                c.corner[0],
                c.corner[1],
                c.axis.0,
                c.axis.1,
                c.weighting,
                c.regular,
                if c.stated_finite { "finite" } else { "∞" },
                if c.corrected_finite { "finite" } else { "∞" },
                c.limit.short()
            )
        })
        .collect::<Vec<_>>()
        .join("\n");
    let roots_on_axis: Vec<String> = c10
        .probes
        .iter()
        .filter(|p| p.kind == "root of p_ij")
        .map(|p| p.target_exact.as_ref().map_or(format!("({:.6}, {:.6})", p.target[0], p.target[1]), |e| format!("({}, {})", e[0], e[1])))
        .collect();
    claims_out.push(ClaimOutcome {
        id: "C10".into(),
        statement: "[M] Thm 6.2 with unequal weights: as y → 0, t(M(c,y)) → ∞ iff p_ij(c) ≠ 0 for some opposite edge on \
                    the axis; report the blow-up rate. **Correction to [M]:** false as stated at kernel corners; the limit \
                    is finite iff p_e(c) = 0 for *every* link edge e whose line contains c (c not a link vertex, \
                    non-tangential straight approach; proofs/C10.md). PASS means: the measured verdict equals the corrected \
                    prediction at every probe of the hexagon fan and at every case of the corner search, and the corner \
                    search finds a regular counterexample to the statement as written."
            .into(),
        computed: format!(
            "Hexagonal fan around (1/4, 9/8) with weights 1, 1/2, 1/4, 0, 1/8, 3/8 on the link and 1/8 at the centre; \
             locally regular (every interior h_k + h_l > 0, exactly): {regular}. Roots of p_ij on the kernel boundary \
             (found by the code): {}. Measured verdict equals Thm 6.2's prediction at every probe: {}. Blow-up rates of \
             t_{{1,2}} (E ~ δ^-rate): {}.\n\n{}\n\n**Corner search** (`landscape::barrier::corner_search`, Figure 5.1 \
             mesh, exact rationals): every kernel corner that is not a link vertex, every link line through it as the \
             axis, three weightings (the mesh's own; the free weight solved so that p_axis = 0; also one weight of the \
             other line solved). {} cases; the corrected condition predicts every one: {}; regular counterexamples to the \
             statement as written: {}.\n\n**Counterexample (found by the code).** {}.\n\n| corner | axis | weighting | \
             regular | [M] as stated | corrected | measured t_{{1,2}} |\n|---|---|---|---|---|---|---|\n{}",
            roots_on_axis.join(", "),
            hexagon_pass,
            rates(&c10, 0),
            barrier_table(&c10),
            corners.len(),
            corrected_all,
            counter.len(),
            witness10,
            corner_rows
        ),
        pass: c10_pass,
        files: c10_files,
    });

    // C11.
    let hex = claims::c11_hexagon(opts.approach_steps);
    let edge_point = |p: &crate::landscape::BarrierProbe| !p.kind.starts_with("kernel vertex");
    let c11_pass = verdict_all(&fb, 3, |_, l| l.is_plus_infinity())
        && verdict_all(&fb, 4, |_, l| l.is_plus_infinity())
        && verdict_all(&hex, 1, |_, l| l.is_plus_infinity())
        && verdict_all(&hex, 2, |_, l| l.is_plus_infinity())
        && verdict_all(&fb, 2, |p, l| !edge_point(p) || l.is_minus_infinity())
        && verdict_all(&hex, 0, |p, l| !edge_point(p) || l.is_minus_infinity())
        && hex.probes.iter().chain(&fb.probes).any(|p| !edge_point(p) && p.approach.verdicts.len() == 3 && p.approach.verdicts[0].limit.is_plus_infinity());
    let corner_plus: Vec<String> = hex
        .probes
        .iter()
        .chain(fb.probes.iter())
        .filter(|p| !edge_point(p) && p.approach.verdicts.len() == 3 && p.approach.verdicts[0].limit.is_plus_infinity())
        .map(|p| format!("({}, {}) along ({:.3}, {:.3})", p.target[0], p.target[1], p.approach.direction[0], p.approach.direction[1]))
        .collect();
    let mut c11_files = vec![ctx.write("c11_hexagon_barriers.json", &serde_json::to_string_pretty(&hex)?)?];
    c11_files.push(approach_plot(&ctx, &fb, 3, "c11_bar1_approach", "C11: HOT-bar ★1 along approaches (Figure 5.1 mesh)")?);
    c11_files.push(approach_plot(&ctx, &fb, 2, "c11_bar0_approach", "C11: HOT-bar ★0 along approaches (Figure 5.1 mesh)")?);
    claims_out.push(ClaimOutcome {
        id: "C11".into(),
        statement: "[M] §7: with equal weights, HOT-bar ★1 and ★2 have barriers (→ +∞ everywhere on the kernel boundary); \
                    ★0-bar tends to −∞ there. **Correction to [M]:** the ★0-bar half is false at convex corners of the \
                    kernel (proved inside kernel edges, proofs/C11.md). PASS means: ★1-bar, ★2-bar → +∞ at every probe, \
                    ★0-bar → −∞ at every kernel-edge probe, and a corner where ★0-bar → +∞ is found."
            .into(),
        computed: format!(
            "Figure 5.1 mesh (table under C9, columns 3–5) and the C10 hexagon with all weights 0 (below). HOT-bar ★1 and \
             ★2 → +∞ at every probe (edge points, corners, skewed corner approaches). ★0-bar → −∞ at every kernel-edge \
             point. **Counterexample to [M] (found by the code):** at a convex corner of the kernel ★0-bar → +∞ (rate 1) \
             along {} (C10 hexagon, weights 0); it → −∞ along directions close to the edges. So [M]'s \
             \"★0-bar → −∞ at the patch boundary\" holds on kernel edges and is refuted at convex corners. Rates on Figure 5.1: \
             ★0-bar {}, ★1-bar {}, ★2-bar {}.\n\n{}",
            corner_plus.join("; "),
            rates(&fb, 2),
            rates(&fb, 3),
            rates(&fb, 4),
            barrier_table(&hex)
        ),
        pass: c11_pass,
        files: c11_files,
    });

    // C12.
    let c12 = claims::c12(0..n.min(20), 3, 2);
    claims_out.push(ClaimOutcome {
        id: "C12".into(),
        statement: "HOT-bar is invariant under x → s·x, w → s²·w; HOT scales by s⁴.".into(),
        computed: format!(
            "Exact arithmetic, s = {}, {} random labeled abstract triangulations, all stars, formula and theory families: \
             HOT-bar unchanged: {}; HOT × s⁴: {}.",
            c12.scale, c12.meshes, c12.bar_invariant, c12.hot_scales_s4
        ),
        pass: c12.bar_invariant && c12.hot_scales_s4,
        files: vec![],
    });

    // C13: the adversarial searches of barrier_search (the conjecture of [M] §7).
    let c13 = claims::c13();
    let line = |r: &crate::barrier_search::SearchReport| {
        let rates = r.barrier_rates.map_or(String::new(), |(lo, hi)| format!(" (rates {lo:.2}–{hi:.2})"));
        format!(
            "{} [{}]: {} weightings drawn, {} regular, {} approaches in MPFR-256 (δ = 1e-2 … 1e-11 of the patch size): \
             {} barrier{rates}, {} → −∞, {} bounded, {} unclear",
            r.spec, r.strategy, r.drawn, r.regular, r.approaches, r.barrier, r.negative_blowup, r.bounded, r.unclear
        )
    };
    let witness = c13.star1.worst.as_ref().map_or("none".to_string(), |w| {
        format!("weights {:?}, target ({:.4}, {:.4}), slope {:.3}, E = {:.3e} at δ = {:.0e}", w.weights, w.target[0], w.target[1], w.slope, w.samples[w.samples.len() - 1].1, w.samples[w.samples.len() - 1].0)
    });
    let star2_counter: usize = c13.star2.iter().map(|r| r.counterexamples()).sum();
    let star2_searched: usize = c13.star2.iter().map(|r| r.approaches).sum();
    let c13_file = ctx.write("c13_search.json", &serde_json::to_string_pretty(&c13)?)?;
    claims_out.push(ClaimOutcome {
        id: "C13".into(),
        statement: "[M] §7 conjecture: formula-based HOT-bar ★1 and ★2 keep a barrier with unequal weights. \
                    Settled here: refuted for ★1 (the search finds regular weightings where ★1-bar → −∞); proved for ★2 \
                    (proofs/C13.md: ★2-bar ≥ L²/(36a) for any weights). PASS means the ★1 counterexample is found and \
                    the ★2 searches, including exactly at the roots of p_ij where the δ⁻³ term vanishes, find no \
                    counterexample to the proof."
            .into(),
        computed: format!(
            "Regular weightings only (every interior edge locally regular, exactly).\n\n{}\n\n★1-bar counterexample (E → −∞ like δ⁻³): {}. \
             ★2-bar: {} approaches, {}.",
            std::iter::once(&c13.star1).chain(&c13.star2).map(|r| format!("- {}", line(r))).collect::<Vec<_>>().join("\n"),
            witness,
            star2_searched,
            if star2_counter == 0 { "every approach → +∞, as proved (rate 3 where p ≠ 0, 1 at the roots of p)".to_string() } else { format!("{star2_counter} COUNTEREXAMPLES to the proof (see c13_search.json)") }
        ),
        // As strict as tests/claims_c13.rs: an "unclear" ★2 approach is a failure, and the ★1
        // witness must blow up to −∞ at least like δ⁻³ in a large family.
        pass: c13.star1.worst.as_ref().is_some_and(|w| w.verdict == crate::barrier_search::Verdict::NegativeBlowup && w.slope < -2.9)
            && c13.star1.negative_blowup >= 10
            && star2_searched > 0
            && star2_counter == 0
            && c13.star2.iter().all(|r| r.approaches > 0 && r.barrier == r.approaches),
        files: vec![c13_file],
    });

    // C14.
    let c14 = claims::c14(99);
    let (path, file) = ctx.img("c14_four_point");
    let mut series = Vec::new();
    for s in Star::ALL {
        let i = s.index();
        series.push(Series { label: format!("f_{i}(M') (kept ijk, jil)"), x: c14.h.clone(), y: c14.f_m_prime[i].iter().map(|&v| Some(v)).collect() });
        series.push(Series { label: format!("★{i}-HOT(M'') (Delaunay)"), x: c14.h.clone(), y: c14.hot_m_second[i].iter().map(|&v| Some(v)).collect() });
    }
    curve_plot(
        &path,
        &series,
        &CurveOptions {
            title: "C14 / [M] Fig 4.2: x_k = (0,h), x_i,x_j,x_l = (-1,0),(1,0),(0,-1)".into(),
            x_label: "h".into(),
            y_label: "energy".into(),
            caption: format!("★p-HOT(M) at h = 1: {:?} | f64, [H] signed formulas", c14.hot_m),
            ..Default::default()
        },
    )?;
    let n14 = c14.h.len();
    let c14_pass = c14.m_second_has_kl
        && c14.retriangulation_lowers[1] == n14
        && c14.retriangulation_lowers[2] == n14
        && c14.chain_below_start[0] == n14;
    claims_out.push(ClaimOutcome {
        id: "C14".into(),
        statement: "[M] §4, example 1 of Fig. 4.1: for i = 1, 2, ★i-HOT(M'') < f_{i,2}(M'); for i = 0, f_0(M') < \
                    ★0-HOT(M'') < ★0-HOT(M). (The statistical part over optimizer runs is not computed here.)"
            .into(),
        computed: format!(
            "x_i = (-1,0), x_j = (1,0), x_l = (0,-1) fixed, x_k = (0,h), weights 0, h on {n14} points of (0,1). M' keeps \
             the triangles ijk, jil; M'' = Delaunay (edge kl at every h: {}); M = M' at h = 1 with ★p-HOT(M) = {:?}. \
             ★p-HOT(M'') < f_p(M') holds at {:?} of {n14} heights (p = 0, 1, 2); f_p(M') < ★p-HOT(M'') < ★p-HOT(M) at \
             {:?}.",
            c14.m_second_has_kl, c14.hot_m, c14.retriangulation_lowers, c14.chain_below_start
        ),
        pass: c14_pass,
        files: vec![file, ctx.write("c14_four_point.json", &serde_json::to_string_pretty(&c14)?)?],
    });

    // Figure 5.2-like: per-triangle contours f_j(x, y) = ★-HOT(Δ(v_j, v_{j+1}, (x, y))).
    {
        let tri = LabeledMesh::from_arrays(&[[-1.0, 0.0], [1.0, 0.0], [0.0, 1.0]], None, &[[0, 1, 2]]).expect("valid");
        let grid = grid_for([-2.0, 2.0], [0.02, 2.0], opts.grid);
        let specs: Vec<EnergySpec> = Star::ALL.iter().map(|&s| EnergySpec::formula(s)).collect();
        let sw = sweep_grid::<f64>(&tri, VertexId(2), &grid, &specs, &ctx.sweep_opts(Connectivity::Keep, "Fig 5.2-like: one triangle on (-1,0)-(1,0)"))?;
        let ov = Overlay { edges: vec![([-1.0, 0.0], [1.0, 0.0])], kernel: vec![], vertex: Some([0.0, 1.0]), marks: vec![] };
        let mut files = Vec::new();
        for s in Star::ALL {
            files.extend(contour(&ctx, &sw, s.index(), &ov, &format!("fig52_star{}", s.index()), &format!("Fig 5.2-like: f_j = ★{}-HOT(Δ((-1,0),(1,0),(x,y)))", s.index()))?);
        }
        // Per-triangle contours of the Figure 5.1 patch.
        let m = fig51();
        let patch = m.patch(FIG51_FREE);
        for (j, &(a, b)) in patch.link_edges.iter().enumerate() {
            let t = LabeledMesh::from_arrays(&[m.point(a), m.point(b), m.point(FIG51_FREE)], None, &[[0, 1, 2]]).expect("valid");
            let g = grid_for([3.8, 8.2], [-0.45, 0.45], opts.grid / 2);
            let sw = sweep_grid::<f64>(&t, VertexId(2), &g, &[F1], &ctx.sweep_opts(Connectivity::Keep, "Fig 5.1 patch triangle"))?;
            let mut ov = Overlay::of_mesh(&m, FIG51_FREE, true);
            ov.marks.clear();
            files.extend(contour(&ctx, &sw, 0, &ov, &format!("fig52_fig51_triangle{j}"), &format!("f_{j}(x,y) = ★1-HOT(Δ(v{a}, v{b}, (x,y)))"))?);
        }
        // The pictures' claim, computed: with the apex at (x, y), |f_j| blows up as y → 0 over the
        // base's midpoint (the circumcenter leaves to infinity) and does not grow over an endpoint
        // (the circumcenter tends to the base's midpoint and the energy to 0).
        let at = |x: f64, y: f64, s: Star| -> Result<f64> {
            Ok(crate::energy::energy::<f64>(&tri.with_vertex_moved(VertexId(2), [x, y]), &EnergySpec::formula(s))?)
        };
        let mut fig52 = Vec::new();
        for s in Star::ALL {
            let middle = (at(0.0, 1e-6, s)? / at(0.0, 1e-2, s)?).abs();
            let end = (at(1.0, 1e-6, s)? / at(1.0, 1e-2, s)?).abs();
            fig52.push((s, middle, end));
        }
        let fig52_pass = fig52.iter().all(|&(_, middle, end)| middle > 1e3 && end <= 1.0);
        let computed = fig52
            .iter()
            .map(|(s, middle, end)| {
                format!("★{}: |f(0,1e-6)| / |f(0,1e-2)| = {middle:.3e}, |f(1,1e-6)| / |f(1,1e-2)| = {end:.3e}", s.index())
            })
            .collect::<Vec<_>>()
            .join("; ");
        claims_out.push(ClaimOutcome {
            id: "Fig 5.2".into(),
            statement: "Per-triangle energies f_j have non-convex contours (pictures); on a single triangle over \
                        (-1,0)-(1,0) the energy blows up toward the x-axis except at (±1, 0)."
                .into(),
            computed: format!("{computed}. Contour maps below (quantile color scale)."),
            pass: fig52_pass,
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
