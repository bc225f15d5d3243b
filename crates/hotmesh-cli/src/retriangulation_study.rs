//! `retriangulation-study`: [M] §8 questions 1-3 at scale (every method, study meshes of 1k-10k
//! vertices), or with `--c14` the 40-point C14 study over seeds.

use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use hotmesh::optimize::study_meshes::StudyMesh;
use hotmesh::optimize::Method;
use hotmesh::study::retriangulation::{run_retriangulation_study, RetriangulationOptions, RetriangulationReport};
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub struct RetriangulationStudyArgs {
    /// The 40-point C14 study over `--seeds` random meshes instead (hot's loop, f vs t).
    #[arg(long)]
    pub c14: bool,
    /// Seeds of the C14 study (1..=N; N from 1 to 100,000).
    #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    pub seeds: u64,
    /// Vertex counts, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "1000,4000,10000")]
    pub sizes: Vec<usize>,
    /// Study meshes, comma-separated (default: all three).
    #[arg(long, value_enum, value_delimiter = ',')]
    pub meshes: Vec<StudyMesh>,
    /// Methods, comma-separated (default: all four).
    #[arg(long, value_enum, value_delimiter = ',')]
    pub methods: Vec<Method>,
    /// Iterations of every method.
    #[arg(long, default_value_t = 20)]
    pub iters: usize,
    /// Perturbed starts per (mesh, size, method), for Q3.
    #[arg(long, default_value_t = 3)]
    pub perturbations: usize,
    /// How far each free vertex is moved in a perturbed start, in mean edge lengths.
    #[arg(long, default_value_t = 0.1)]
    pub magnitude: f64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output folder: report.md, report.json, q3.png.
    #[arg(long, default_value = "out/retriangulation-study")]
    pub out: PathBuf,
    #[arg(long)]
    pub json: bool,
}

pub fn cmd_retriangulation_study(a: &RetriangulationStudyArgs) -> Result<()> {
    if a.c14 {
        let opts = hotmesh::study::C14StudyOptions { seeds: (1..=a.seeds).collect(), ..Default::default() };
        let report = hotmesh::study::run_c14_study(&opts);
        if a.json {
            println!("{}", serde_json::to_string_pretty(&report)?);
        } else {
            println!("{}", report.to_markdown());
        }
        return Ok(());
    }
    if a.sizes.is_empty() || a.sizes.iter().any(|&n| n < 50) {
        bail!("--sizes: every size must be at least 50 vertices (got {:?})", a.sizes);
    }
    if !(a.magnitude >= 0.0 && a.magnitude <= 0.5) {
        bail!("--magnitude must be in [0, 0.5] mean edge lengths (got {})", a.magnitude);
    }
    let mut o = RetriangulationOptions { sizes: a.sizes.clone(), iters: a.iters, perturbations: a.perturbations, magnitude: a.magnitude, seed: a.seed, ..Default::default() };
    if !a.meshes.is_empty() {
        o.meshes = a.meshes.clone();
    }
    if !a.methods.is_empty() {
        o.methods = a.methods.clone();
    }
    o.progress = super::progress::terminal();
    let report = run_retriangulation_study(&o).map_err(anyhow::Error::msg)?;
    let join = |v: Vec<String>| v.join(",");
    let command = format!(
        "hotmesh retriangulation-study --sizes {} --meshes {} --methods {} --iters {} --perturbations {} --magnitude {} --seed {}",
        join(o.sizes.iter().map(|n| n.to_string()).collect()),
        join(o.meshes.iter().filter_map(|m| m.to_possible_value()).map(|v| v.get_name().to_string()).collect()),
        join(o.methods.iter().map(|m| m.name().to_string()).collect()),
        o.iters, o.perturbations, o.magnitude, o.seed
    );
    std::fs::create_dir_all(&a.out).with_context(|| format!("{}: cannot create", a.out.display()))?;
    let png = a.out.join("q3.png");
    super::output::write_atomic(&png, |tmp| spread_plot(tmp, &report, &command))?;
    let md = format!("{}\n![Q3: spread of the final ★1-HOT over the starts](q3.png)\n", report.to_markdown(&command));
    super::output::write_atomic(&a.out.join("report.md"), |tmp| Ok(std::fs::write(tmp, &md)?))?;
    let json = serde_json::to_string_pretty(&serde_json::json!({"report": report, "command": command}))?;
    super::output::write_atomic(&a.out.join("report.json"), |tmp| Ok(std::fs::write(tmp, &json)?))?;
    if a.json {
        println!("{json}");
    } else {
        println!("{md}");
        eprintln!("wrote {}/report.md, report.json, q3.png", a.out.display());
    }
    Ok(())
}

/// Q3 as a picture: for each method, the relative spread of the final ★1-HOT over its starts
/// against the vertex count (the largest spread over the meshes at each size), log-log.
fn spread_plot(path: &std::path::Path, r: &RetriangulationReport, caption: &str) -> Result<()> {
    use hotmesh::plot::{curve_plot, CurveOptions, Series};
    let (sizes, methods) = (&r.options.sizes, &r.options.methods);
    let series = methods
        .iter()
        .enumerate()
        .map(|(k, m)| {
            // The rows come mesh by mesh, size by size, method by method.
            let y = (0..sizes.len())
                .map(|j| {
                    r.minima
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| i % methods.len() == k && (i / methods.len()) % sizes.len() == j)
                        .map(|(_, row)| row.hot1_spread())
                        .filter(|s| s.is_finite() && *s > 0.0)
                        .reduce(f64::max)
                })
                .collect();
            Series { label: m.name().to_string(), x: sizes.iter().map(|&n| n as f64).collect(), y }
        })
        .collect::<Vec<_>>();
    let opts = CurveOptions {
        title: "[M] §8 Q3: spread of the final ★1-HOT over perturbed starts".into(),
        x_label: "vertices".into(),
        y_label: "(max − min) / min".into(),
        log_x: true,
        log_abs_y: true,
        size: (900, 600),
        caption: caption.to_string(),
        ..Default::default()
    };
    Ok(curve_plot(path, &series, &opts)?)
}
