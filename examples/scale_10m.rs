//! Issue 26's 10M-triangle run: energy, gradient, regular triangulation and the DEC Poisson
//! solve on a 1M- and a 10M-triangle mesh, each timed and with its peak resident memory. A
//! bench, not a test (a 2-core machine affords one run):
//!
//!     cargo run --release --example scale_10m -- [TRIANGLES...]   # default 1000000 10000000
//!
//! Each mesh is the Delaunay triangulation of uniform random points in the unit square, about
//! two triangles per vertex, Z-ordered as `generate` and the Hilbert renumbering leave a mesh
//! (`dec::spatially_sorted`). Weights are small and random for the regular triangulation; the
//! energy and gradient are ★1-HOT's (formula family, signed boundary). The peak memory of a
//! stage is measured by resetting the kernel's high-water mark (`/proc/self/clear_refs`, 5)
//! before it, so it includes what the earlier stages still hold (the mesh itself).

// The pipeline the dec bench times; this run uses only its `pipeline`.
#[allow(dead_code)]
#[path = "../crates/hotmesh-bench/benches/support/dec_pipeline.rs"]
mod dec_pipeline;

use hotmesh::energy::{evaluate_with, EnergySpec, Parts, Precision, Star};
use hotmesh::grad::{gradient, GradientMethod, Wrt};
use std::time::Instant;

/// The process's peak resident memory since the last reset, in MB.
fn peak_mb() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let kb = status.lines().find(|l| l.starts_with("VmHWM:")).and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok());
    kb.unwrap_or(f64::NAN) / 1024.0
}

fn reset_peak() {
    // Linux: writing 5 resets VmHWM to the current resident size.
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// Runs `f`, printing its wall time and the peak memory while it ran.
fn stage<T>(label: &str, f: impl FnOnce() -> T) -> (T, f64) {
    reset_peak();
    let t = Instant::now();
    let out = f();
    let s = t.elapsed().as_secs_f64();
    println!("  {label:<36} {s:>8.2} s   peak {:>7.0} MB", peak_mb());
    (out, s)
}

fn main() {
    let sizes: Vec<usize> = std::env::args().skip(1).filter_map(|a| a.parse().ok()).collect();
    let sizes = if sizes.is_empty() { vec![1_000_000, 10_000_000] } else { sizes };
    let spec = EnergySpec::formula(Star::Star1);
    let mut times: Vec<(usize, Vec<f64>)> = Vec::new();
    for triangles in sizes {
        let n = triangles / 2;
        println!("{triangles} triangles requested: {n} random points");
        let (mesh, _) = stage("mesh (Delaunay + Z-order)", || hotmesh::dec::spatially_sorted(&hotmesh::dec::random_square(n, 5)));
        println!("  {} vertices, {} triangles", mesh.n_vertices(), mesh.n_triangles());
        let mut t = Vec::new();
        let (e, s) = stage("energy, f64 with its bound", || evaluate_with(&mesh, &spec, Precision::F64, Parts::Total).unwrap());
        println!("    ★1-HOT {:.6e} ± {:.1e}", e.value, e.error_bound);
        t.push(s);
        let (_, s) = stage("gradient (analytic, positions+weights)", || gradient(&mesh, &spec, GradientMethod::Analytic, Wrt::All, None).unwrap());
        t.push(s);
        let weights: Vec<f64> = (0..mesh.n_vertices()).map(|v| 1e-3 / n as f64 * ((v * 7919) % 101) as f64 / 101.0).collect();
        let (rt, s) = stage("regular triangulation", || hotmesh::regular::build(&mesh.labels.points, &weights).unwrap());
        println!("    {} triangles, {} hidden", rt.mesh.n_triangles(), rt.hidden.len());
        drop(rt);
        t.push(s);
        let ((residual, nnz), s) = stage("DEC Poisson (stars, assembly, solve)", || dec_pipeline::pipeline(&mesh, hotmesh::dec::Backend::FaerLlt));
        println!("    residual {residual:.1e}, nnz(L) {}", nnz.unwrap_or(0));
        t.push(s);
        times.push((mesh.n_triangles(), t));
    }
    if let [(n1, a), (n2, b)] = times.as_slice() {
        let names = ["energy", "gradient", "regular", "poisson"];
        let ratios: Vec<String> = names.iter().zip(a.iter().zip(b)).map(|(name, (x, y))| format!("{name} {:.1}×", y / x)).collect();
        println!("time at {n2} triangles over time at {n1} ({:.1}× the triangles): {}", *n2 as f64 / *n1 as f64, ratios.join(", "));
    }
}
