//! The reference program's experiments ([SPEC §9](crate::docs::spec)) as bundled JSON specs
//! (`examples/experiments/*.json`, compiled in), run by `experiment NAME` or from a file.
//!
//! Each run writes `OUT/summary.md` (what was computed, the spec, and what differs from the
//! original program), CSVs with provenance headers, and pictures.
//!
//! ```
//! use hotmesh::study::{list_experiments, load_experiment};
//! let bundled = list_experiments();
//! assert!(!bundled.is_empty());
//! let (name, _title) = &bundled[0];
//! let spec = load_experiment(name)?;
//! assert_eq!(&spec.name, name);
//! # Ok::<(), hotmesh::study::StudyError>(())
//! ```

use super::claims::fig31::edge_grid;
use crate::energy::{energies, EnergySpec};
use crate::landscape::csv as lcsv;
use crate::plot::{contour_map, curve_plot, ContourOptions, CurveOptions, Overlay, Series};
use crate::landscape::{linspace, sweep_grid, Connectivity, GridSpec, GridSweep, SweepOptions};
use crate::mesh::{LabeledMesh, VertexId};
use crate::testmeshes::delaunay;
use super::error::{Context, Result, StudyError};
use crate::progress::Progress;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;

/// What an experiment varies.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Setup {
    /// Move one vertex of a mesh over a grid.
    VertexGrid {
        /// The mesh's points.
        points: Vec<[f64; 2]>,
        /// Its weights (all 0 when absent).
        #[serde(default)]
        weights: Option<Vec<f64>>,
        /// Its triangles.
        triangles: Vec<[usize; 3]>,
        /// The vertex that moves.
        vertex: usize,
        /// The grid's `x` range.
        x: [f64; 2],
        /// The grid's `y` range.
        y: [f64; 2],
        /// Grid points along `x`.
        nx: usize,
        /// Grid points along `y`.
        ny: usize,
        /// The connectivities evaluated at each grid point (the mesh's own, or the regular one of the moved points).
        connectivity: Vec<Connectivity>,
        /// Report this edge's contribution instead of the total.
        #[serde(default)]
        edge: Option<[usize; 2]>,
        /// Only evaluate inside this polygon.
        #[serde(default)]
        domain: Option<Vec<[f64; 2]>>,
    },
    /// Apex angle θ of an isosceles triangle inscribed in the unit circle.
    IsoscelesCollapse {
        /// The first value of the parameter.
        from: f64,
        /// The last value.
        to: f64,
        /// Values, evenly spaced from `from` to `to`.
        n: usize,
    },
    /// Half-length of the inner edge of a six-triangle patch.
    EdgeCollapse {
        /// The first value of the parameter.
        from: f64,
        /// The last value.
        to: f64,
        /// Values, evenly spaced from `from` to `to`.
        n: usize,
    },
    /// Height h of the free vertex, Delaunay pair vs flipped pair.
    DtVsFlipped {
        /// The first value of the parameter.
        from: f64,
        /// The last value.
        to: f64,
        /// Values, evenly spaced from `from` to `to`.
        n: usize,
    },
    /// Random 4-point configurations: how often the Delaunay energy exceeds the flipped one.
    DtCount {
        /// Configurations drawn.
        samples: usize,
        /// The seed of the draw.
        seed: u64,
    },
}

/// A bundled or user experiment, as read from its JSON file.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ExperimentSpec {
    /// Its name (the output files are named after it).
    pub name: String,
    /// Its title, for the summary.
    pub title: String,
    /// What it shows.
    pub description: String,
    /// The energies evaluated.
    pub specs: Vec<EnergySpec>,
    /// What it varies.
    pub setup: Setup,
    /// What differs from the original program's run, and why.
    #[serde(default)]
    pub differences: Vec<String>,
}

/// What [`run_experiment`] wrote.
#[derive(Clone, Debug, Serialize)]
pub struct ExperimentOutcome {
    /// The experiment's name.
    pub name: String,
    /// The files written.
    pub files: Vec<String>,
    /// Markdown.
    pub summary: String,
}

const BUNDLED: &[(&str, &str)] = &[
    ("isosceles-collapse", include_str!("../../examples/experiments/isosceles-collapse.json")),
    ("vertex-over-edge", include_str!("../../examples/experiments/vertex-over-edge.json")),
    ("appendix-vs-corrected", include_str!("../../examples/experiments/appendix-vs-corrected.json")),
    ("collapse-no-large-angles", include_str!("../../examples/experiments/collapse-no-large-angles.json")),
    ("hexagon", include_str!("../../examples/experiments/hexagon.json")),
    ("horse-v", include_str!("../../examples/experiments/horse-v.json")),
    ("rectangle", include_str!("../../examples/experiments/rectangle.json")),
    ("dt-vs-ndt", include_str!("../../examples/experiments/dt-vs-ndt.json")),
    ("dt-vs-ndt-3", include_str!("../../examples/experiments/dt-vs-ndt-3.json")),
];

/// The bundled experiments: `(name, title)`.
pub fn list_experiments() -> Vec<(String, String)> {
    BUNDLED
        .iter()
        .map(|(n, text)| {
            let title = serde_json::from_str::<ExperimentSpec>(text).map(|s| s.title).unwrap_or_else(|e| format!("(invalid: {e})"));
            (n.to_string(), title)
        })
        .collect()
}

/// A bundled spec by name, or a spec file by path.
pub fn load_experiment(name_or_path: &str) -> Result<ExperimentSpec> {
    if let Some((_, text)) = BUNDLED.iter().find(|(n, _)| *n == name_or_path) {
        return serde_json::from_str(text).with_context(|| format!("bundled experiment {name_or_path}"));
    }
    let p = Path::new(name_or_path);
    if p.exists() {
        // The mesh readers' reading: the input size limit, a byte-order mark dropped.
        let text = crate::io::read_file(p)?;
        return serde_json::from_str(&text).with_context(|| format!("parsing {}", p.display()));
    }
    Err(StudyError::UnknownExperiment { name: name_or_path.into(), bundled: BUNDLED.iter().map(|(n, _)| n.to_string()).collect() })
}

fn inside_polygon(poly: &[[f64; 2]], p: [f64; 2]) -> bool {
    let mut inside = false;
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

fn mask(sweep: &mut GridSweep, domain: &[[f64; 2]]) {
    let nx = sweep.xs.len();
    for vals in sweep.values.iter_mut() {
        for (k, v) in vals.iter_mut().enumerate() {
            let p = [sweep.xs[k % nx], sweep.ys[k / nx]];
            if !inside_polygon(domain, p) {
                *v = None;
            }
        }
    }
}

fn series_of(specs: &[EnergySpec], x: &[f64], rows: &[Vec<Option<f64>>], prefix: &str) -> Vec<Series> {
    specs
        .iter()
        .enumerate()
        .map(|(s, sp)| Series { label: format!("{prefix}{sp}"), x: x.to_vec(), y: rows.iter().map(|r| r[s]).collect() })
        .collect()
}

fn table_csv(header: &str, provenance: &str, x: &[f64], cols: &[Vec<Option<f64>>]) -> String {
    let mut s = provenance.to_string();
    let _ = writeln!(s, "{header}");
    for (i, xv) in x.iter().enumerate() {
        let _ = write!(s, "{xv:.17e}");
        for c in cols {
            let _ = write!(s, ",{}", c[i].map_or(String::new(), |v| format!("{v:.17e}")));
        }
        s.push('\n');
    }
    s
}

fn eval(m: &LabeledMesh, specs: &[EnergySpec]) -> Vec<Option<f64>> {
    match energies::<f64>(m, specs, false) {
        Ok(v) => v.into_iter().map(Some).collect(),
        Err(_) => vec![None; specs.len()],
    }
}

fn mesh(points: &[[f64; 2]], tris: &[[usize; 3]]) -> Option<LabeledMesh> {
    let mut m = LabeledMesh::from_arrays(points, None, tris).ok()?;
    m.normalize_orientation().ok()?;
    Some(m)
}

/// Runs an experiment into `out`, telling `progress` how far each sweep is.
pub fn run_experiment(name_or_path: &str, out: &Path, progress: &Progress) -> Result<ExperimentOutcome> {
    let spec = load_experiment(name_or_path)?;
    // The name becomes file names inside `out`: a path there would write elsewhere.
    let plain = !spec.name.is_empty() && spec.name != "." && spec.name != ".." && !spec.name.contains(['/', '\\', '\0']);
    if !plain {
        return Err(StudyError::Spec(format!("{name_or_path}: experiment name {:?} must be a plain file name (no '/', '\\', '..')", spec.name)));
    }
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let mut files = Vec::new();
    let mut computed = String::new();
    let prov = |extra: &str| {
        let mut s = format!("# hotmesh {}\n# experiment: {}\n", env!("CARGO_PKG_VERSION"), spec.name);
        for (i, sp) in spec.specs.iter().enumerate() {
            s += &format!("# energy {i}: {sp}\n");
        }
        s += "# precision: f64\n";
        s += extra;
        s
    };
    let img = |name: &str| (out.join(format!("{name}.png")), format!("{name}.png"));
    match &spec.setup {
        Setup::VertexGrid { points, weights, triangles, vertex, x, y, nx, ny, connectivity, edge, domain } => {
            let mut m = LabeledMesh::from_arrays(points, weights.as_deref(), triangles)?;
            m.normalize_orientation()?;
            if !(*vertex < m.n_vertices() && m.topology.triangles().iter().flatten().any(|u| u.index() == *vertex)) {
                return Err(StudyError::Spec(format!(
                    "{name_or_path}: \"vertex\": {vertex} is not a vertex of the experiment's triangles ({} points)",
                    m.n_vertices()
                )));
            }
            if let Some([a, b]) = edge {
                let (a, b) = ((*a).min(*b), (*a).max(*b));
                if !m.topology.edges().iter().any(|e| (e[0].index(), e[1].index()) == (a, b)) {
                    return Err(StudyError::Spec(format!("{name_or_path}: \"edge\": [{a}, {b}] is not an edge of the experiment's triangles")));
                }
            }
            let v = VertexId::new(*vertex);
            let grid = GridSpec { x: *x, y: *y, nx: *nx, ny: *ny };
            for &conn in connectivity {
                let mut sw = match edge {
                    Some(e) => edge_grid(&m, v, *e, &grid, &spec.specs, &spec.name),
                    None => sweep_grid::<crate::energy::Bounded<f64>>(
                        &m,
                        v,
                        &grid,
                        &spec.specs,
                        &SweepOptions { connectivity: conn, parallel: true, progress: progress.clone(), input: spec.name.clone(), only: None },
                    )?,
                };
                if let Some(d) = domain {
                    mask(&mut sw, d);
                    sw.provenance.notes.push("points outside the domain polygon are left empty".into());
                }
                let tag = match conn {
                    Connectivity::Keep => "keep",
                    Connectivity::Delaunay => "delaunay",
                };
                let csv = format!("{}_{tag}.csv", spec.name);
                lcsv::write(&out.join(&csv), &lcsv::grid_csv(&sw))?;
                files.push(csv);
                let ov = Overlay::of_mesh(&m, v, m.patch(v).interior);
                for (s, sp) in spec.specs.iter().enumerate() {
                    let (path, file) = img(&format!("{}_{tag}_{s}", spec.name));
                    contour_map(&path, &sw, s, &ov, &ContourOptions { title: format!("{}: {sp} ({conn})", spec.title), ..Default::default() })?;
                    files.push(file);
                    let vals: Vec<f64> = sw.values[s].iter().flatten().copied().collect();
                    let (lo, hi) = vals.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, &v| (a.0.min(v), a.1.max(v)));
                    let argmin = sw.values[s]
                        .iter()
                        .enumerate()
                        .filter_map(|(k, v)| v.map(|v| (k, v)))
                        .min_by(|a, b| a.1.total_cmp(&b.1))
                        .map(|(k, _)| [sw.xs[k % sw.xs.len()], sw.ys[k / sw.xs.len()]]);
                    let _ = writeln!(
                        computed,
                        "- {sp}, {conn}: {} points evaluated, range [{lo:.6e}, {hi:.6e}], minimum at {argmin:?}",
                        vals.len()
                    );
                }
            }
        }
        Setup::IsoscelesCollapse { from, to, n } => {
            let th = linspace(*from, *to, *n);
            let rows: Vec<Vec<Option<f64>>> = th
                .iter()
                .map(|&t| {
                    let pts = [[0.0, 1.0], [-t.sin(), -t.cos()], [t.sin(), -t.cos()]];
                    mesh(&pts, &[[0, 1, 2]]).map_or(vec![None; spec.specs.len()], |m| eval(&m, &spec.specs))
                })
                .collect();
            let cols: Vec<Vec<Option<f64>>> = (0..spec.specs.len()).map(|s| rows.iter().map(|r| r[s]).collect()).collect();
            let csv = format!("{}.csv", spec.name);
            lcsv::write(&out.join(&csv), &table_csv(&format!("theta{}", (0..cols.len()).map(|i| format!(",energy_{i}")).collect::<String>()), &prov(""), &th, &cols))?;
            let (path, file) = img(&spec.name);
            curve_plot(&path, &series_of(&spec.specs, &th, &rows, ""), &CurveOptions { title: spec.title.clone(), x_label: "apex angle θ".into(), log_abs_y: true, caption: format!("{} | f64", spec.name), ..Default::default() })?;
            files.extend([csv, file]);
            let _ = writeln!(computed, "- θ from {from} to {to} ({n} values); at θ = {to}: {:?}", rows.last());
        }
        Setup::EdgeCollapse { from, to, n } => {
            let a = linspace(*from, *to, *n);
            let tris = [[0, 1, 2], [1, 0, 3], [0, 2, 4], [0, 4, 3], [1, 5, 2], [1, 3, 5]];
            let rows: Vec<Vec<Option<f64>>> = a
                .iter()
                .map(|&a| {
                    let pts = [[-a, 0.0], [a, 0.0], [0.0, 1.0], [0.0, -1.0], [-2.0, 0.0], [2.0, 0.0]];
                    mesh(&pts, &tris).map_or(vec![None; spec.specs.len()], |m| eval(&m, &spec.specs))
                })
                .collect();
            let cols: Vec<Vec<Option<f64>>> = (0..spec.specs.len()).map(|s| rows.iter().map(|r| r[s]).collect()).collect();
            let csv = format!("{}.csv", spec.name);
            lcsv::write(&out.join(&csv), &table_csv(&format!("half_length{}", (0..cols.len()).map(|i| format!(",energy_{i}")).collect::<String>()), &prov(""), &a, &cols))?;
            let (path, file) = img(&spec.name);
            curve_plot(&path, &series_of(&spec.specs, &a, &rows, ""), &CurveOptions { title: spec.title.clone(), x_label: "inner edge half-length a".into(), caption: format!("{} | f64", spec.name), ..Default::default() })?;
            files.extend([csv, file]);
            let _ = writeln!(computed, "- a from {from} to {to} ({n} values); at a = {to}: {:?}", rows.last());
        }
        Setup::DtVsFlipped { from, to, n } => {
            let hs = linspace(*from, *to, *n);
            let mut dt = Vec::new();
            let mut fl = Vec::new();
            for &h in &hs {
                let pts = [[-1.0, 0.0], [1.0, 0.0], [0.0, h], [0.0, -1.0]];
                dt.push(mesh(&pts, &[[0, 3, 2], [2, 1, 3]]).map_or(vec![None; spec.specs.len()], |m| eval(&m, &spec.specs)));
                fl.push(mesh(&pts, &[[0, 1, 2], [1, 0, 3]]).map_or(vec![None; spec.specs.len()], |m| eval(&m, &spec.specs)));
            }
            let mut cols: Vec<Vec<Option<f64>>> = (0..spec.specs.len()).map(|s| dt.iter().map(|r| r[s]).collect()).collect();
            cols.extend((0..spec.specs.len()).map(|s| fl.iter().map(|r| r[s]).collect::<Vec<_>>()));
            let header = format!(
                "h{}{}",
                (0..spec.specs.len()).map(|i| format!(",delaunay_energy_{i}")).collect::<String>(),
                (0..spec.specs.len()).map(|i| format!(",flipped_energy_{i}")).collect::<String>()
            );
            let csv = format!("{}.csv", spec.name);
            lcsv::write(&out.join(&csv), &table_csv(&header, &prov("# delaunay: (-1,0),(0,-1),(0,h) + (0,h),(1,0),(0,-1); flipped: (-1,0),(1,0),(0,h) + (-1,0),(1,0),(0,-1)\n"), &hs, &cols))?;
            let mut series = series_of(&spec.specs, &hs, &dt, "Delaunay ");
            series.extend(series_of(&spec.specs, &hs, &fl, "flipped "));
            let (path, file) = img(&spec.name);
            curve_plot(&path, &series, &CurveOptions { title: spec.title.clone(), x_label: "h".into(), caption: format!("{} | f64, [H] signed formulas", spec.name), ..Default::default() })?;
            files.extend([csv, file]);
            for (s, sp) in spec.specs.iter().enumerate() {
                let lower = (0..hs.len()).filter(|&i| matches!((dt[i][s], fl[i][s]), (Some(a), Some(b)) if a < b)).count();
                let _ = writeln!(computed, "- {sp}: Delaunay pair lower than the flipped pair at {lower} of {} heights", hs.len());
            }
        }
        Setup::DtCount { samples, seed } => {
            let mut rng = ChaCha8Rng::seed_from_u64(*seed);
            let (mut tried, mut convex, mut dt_higher) = (0usize, 0usize, vec![0usize; spec.specs.len()]);
            while convex < *samples && tried < samples * 20 {
                tried += 1;
                let pts: Vec<[f64; 2]> = (0..4).map(|_| [rng.random_range(0.0..1.0), rng.random_range(0.0..1.0)]).collect();
                let Some(d) = delaunay(&pts, None) else { continue };
                if d.n_triangles() != 2 {
                    continue; // not in convex position
                }
                convex += 1;
                // The other diagonal: the two vertices not on the Delaunay diagonal.
                let diag = d.topology.edge_ids().find(|&e| !d.topology.is_boundary_edge(e)).expect("one interior edge");
                let [a, b] = d.topology.edge(diag).map(|v| v.index());
                let others: Vec<usize> = (0..4).filter(|&i| i != a && i != b).collect();
                let Some(flip) = mesh(&pts, &[[others[0], others[1], a], [others[1], others[0], b]]) else { continue };
                let (ed, ef) = (eval(&d, &spec.specs), eval(&flip, &spec.specs));
                for s in 0..spec.specs.len() {
                    if let (Some(x), Some(y)) = (ed[s], ef[s]) {
                        dt_higher[s] += usize::from(x > y);
                    }
                }
            }
            for (s, sp) in spec.specs.iter().enumerate() {
                let _ = writeln!(
                    computed,
                    "- {sp}: of {convex} random 4-point configurations in convex position (seed {seed}, uniform in the unit \
                     square), the Delaunay energy exceeds the flipped one in {}",
                    dt_higher[s]
                );
            }
            let json = format!("{}.json", spec.name);
            lcsv::write(&out.join(&json), &serde_json::to_string_pretty(&serde_json::json!({
                "hotmesh": env!("CARGO_PKG_VERSION"), "seed": seed, "configurations": convex, "specs": spec.specs, "delaunay_higher": dt_higher
            }))?)?;
            files.push(json);
        }
    }
    let mut summary = format!("# {}\n\n{}\n\n## Computed\n\n{computed}\n", spec.title, spec.description);
    summary += "## Differences from the original program\n\n";
    if spec.differences.is_empty() {
        summary += "None known.\n";
    }
    for d in &spec.differences {
        let _ = writeln!(summary, "- {d}");
    }
    let _ = write!(summary, "\n## Spec\n\n```json\n{}\n```\n\n## Files\n\n", serde_json::to_string_pretty(&spec)?);
    for f in &files {
        let _ = writeln!(summary, "- [{f}]({f})");
    }
    lcsv::write(&out.join("summary.md"), &summary)?;
    files.push("summary.md".into());
    Ok(ExperimentOutcome { name: spec.name, files, summary })
}
