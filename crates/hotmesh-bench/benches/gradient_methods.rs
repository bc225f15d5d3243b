//! Every gradient method, value plus full gradient, against energy-only in the same run, at
//! ~1k, ~100k and ~1M triangles; Hessian-vector products and Hessian assembly (fresh, and with its
//! workspace reused as a Newton iteration would); the reference
//! program's "global finite differences" baseline; sliver meshes (every triangle flattened by
//! δ = 1e-3, 1e-5, 1e-7); and a scrambled 1M mesh before and after Hilbert renumbering.
//!
//! Run: `cargo bench -p hotmesh-bench --bench gradient_methods -- --warm-up-time 1 --measurement-time 3`.
//! The closing summary prints each method's time over energy-only at the same size, computed
//! from the same run's estimates, then the accuracy-and-cost table of `grad::compare` (the same
//! table `hotmesh grad MESH --compare` prints) on the 1k mesh and the sliver meshes.
//! `HOTMESH_BENCH_MAX_TRIANGLES=N` skips the sizes above N (e.g. 200000 for a quick run).

use criterion::{criterion_group, BenchmarkId, Criterion, Throughput};
use hotmesh::energy::{energy_par, EnergySpec, Star};
use hotmesh::grad::layout::{hilbert_order, renumber};
use hotmesh::grad::{compare, global_finite_difference, gradient, hessian, hessian_with, hvp, GradientMethod, HessianWorkspace, Wrt};
use hotmesh::mesh::LabeledMesh;
use hotmesh::scalar::Complex;
use hotmesh::testmeshes::jittered_grid;
use std::hint::black_box;

fn spec() -> EnergySpec {
    EnergySpec::formula(Star::Star1)
}

fn max_triangles() -> usize {
    std::env::var("HOTMESH_BENCH_MAX_TRIANGLES").ok().and_then(|s| s.parse().ok()).unwrap_or(usize::MAX)
}

/// A jittered grid with `y` scaled by `delta`: every triangle a sliver of shape ~1/δ.
fn sliver_grid(side: usize, delta: f64) -> LabeledMesh {
    let mut m = jittered_grid(7, side, side, 0.25, 0.0);
    for p in m.labels.points.iter_mut() {
        p[1] *= delta;
    }
    m
}

/// The same mesh with its vertices in a fixed scrambled order.
fn scrambled(mesh: &LabeledMesh) -> LabeledMesh {
    let n = mesh.n_vertices();
    let step = (0..).map(|k| 1_000_003 + 2 * k).find(|s| gcd(*s, n) == 1).expect("a step coprime to n");
    renumber(mesh, &(0..n).map(|i| (i * step) % n).collect::<Vec<_>>()).expect("a permutation")
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 { a } else { gcd(b, a % b) }
}

/// energy-only, every method, hvp and (below 200k triangles) the Hessian, under `label`.
fn bench_mesh(g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>, label: &str, mesh: &LabeledMesh, full: bool) {
    let spec = spec();
    let n = mesh.n_triangles();
    let id = |what: &str| BenchmarkId::new(format!("{label}{what}"), n);
    g.throughput(Throughput::Elements(n as u64));
    g.bench_with_input(id("energy_only"), mesh, |b, m| b.iter(|| energy_par::<f64>(m, black_box(&spec)).unwrap()));
    if full {
        // The complex step's own limit is 9 of these (one per input direction).
        g.bench_with_input(id("complex_energy_only"), mesh, |b, m| b.iter(|| energy_par::<Complex>(m, black_box(&spec)).unwrap()));
    }
    let methods: &[GradientMethod] = if full { &GradientMethod::ALL } else { &[GradientMethod::Analytic, GradientMethod::Fwd, GradientMethod::Reverse] };
    for &method in methods {
        let skip = (method == GradientMethod::Fd && n > 200_000) || (method == GradientMethod::Exact && n > 2_000);
        if skip {
            continue;
        }
        g.bench_with_input(id(method.name()), mesh, |b, m| {
            b.iter(|| gradient(m, black_box(&spec), method, Wrt::All, None).unwrap())
        });
    }
    if !full {
        return;
    }
    let direction: Vec<f64> = (0..3 * mesh.n_vertices()).map(|i| ((i % 7) as f64 - 3.0) / 3.0).collect();
    g.bench_with_input(id("hvp"), mesh, |b, m| b.iter(|| hvp(m, black_box(&spec), &direction, Wrt::All, None).unwrap()));
    if n <= 200_000 {
        g.bench_with_input(id("hessian"), mesh, |b, m| b.iter(|| hessian(m, black_box(&spec)).unwrap()));
        // As a Newton iteration calls it: the pattern and buffers kept from the last call.
        let mut workspace = HessianWorkspace::default();
        g.bench_with_input(id("hessian_reused"), mesh, |b, m| b.iter(|| hessian_with(&mut workspace, m, black_box(&spec)).unwrap()));
        g.bench_with_input(id("global_fd_baseline"), mesh, |b, m| b.iter(|| global_finite_difference(m, black_box(&spec)).unwrap()));
    }
}

fn methods(c: &mut Criterion) {
    let mut g = c.benchmark_group("gradient_methods");
    g.sample_size(10).warm_up_time(std::time::Duration::from_millis(300));
    for &side in &[22usize, 224, 708] {
        // 2·side² triangles: ~1k, 100k, 1M.
        if 2 * side * side > max_triangles() {
            continue;
        }
        let mesh = jittered_grid(3, side, side, 0.25, 0.01);
        bench_mesh(&mut g, "", &mesh, true);
        if side == 708 {
            // The memory layout: a scrambled numbering, and the same after Hilbert renumbering.
            let bad = scrambled(&mesh);
            let fixed = renumber(&bad, &hilbert_order(&bad.labels.points)).expect("a permutation");
            bench_mesh(&mut g, "scrambled_", &bad, false);
            bench_mesh(&mut g, "hilbert_", &fixed, false);
        }
    }
    for delta in [1e-3, 1e-5, 1e-7] {
        bench_mesh(&mut g, &format!("sliver{delta:e}_"), &sliver_grid(22, delta), true);
    }
    g.finish();
}

#[path = "support/ratios.rs"]
mod ratios;

criterion_group!(benches, methods);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    let times = ratios::mean_times("gradient_methods");
    let mut pairs = Vec::new();
    for id in times.keys() {
        let mut parts = id.rsplitn(2, '/');
        let (n, head) = (parts.next().unwrap_or(""), parts.next().unwrap_or(""));
        if let Some(function) = head.strip_prefix("gradient_methods/") {
            if !function.ends_with("energy_only") {
                let label = function.split_once('_').map_or("", |(l, _)| l);
                let prefix = if ["scrambled", "hilbert"].contains(&label) || label.starts_with("sliver") { format!("{label}_") } else { String::new() };
                pairs.push((id.clone(), format!("gradient_methods/{prefix}energy_only/{n}")));
            }
        }
    }
    ratios::print_ratios(
        "time relative to energy-only at the same size (goals at 100k and 1M: analytic ≤ 3, fwd ≤ 8, reverse ≤ 5, hvp ≤ 6, hessian ≤ 60)",
        &times,
        &pairs,
    );
    // The two methods judged against their own limits: complex step against 9 complex energy
    // evaluations, fourth-order differences against 36 f64 ones (4 per input; the value itself is
    // one more), goal within 1.2 of each.
    println!("\nagainst their own limits (goal ≤ 1.2)");
    for id in times.keys().filter(|id| id.starts_with("gradient_methods/complex/") || id.starts_with("gradient_methods/fd/")) {
        let n = id.rsplit('/').next().unwrap_or("");
        let (base, k) = if id.contains("/complex/") { ("complex_energy_only", 9.0) } else { ("energy_only", 37.0) };
        if let (Some(t), Some(b)) = (times.get(id), times.get(&format!("gradient_methods/{base}/{n}"))) {
            println!("  {id:<44} / ({k} × {base}) = {:>6.2}", t / (k * b));
        }
    }
    // The accuracy table, where the exact gradient is affordable.
    let opts = compare::Options { repeats: 3, ..compare::Options::default() };
    let mut quiet = |_: &str, _: usize, _: usize| {};
    let mut tables = vec![("jittered grid, ~1k triangles".to_string(), jittered_grid(3, 22, 22, 0.25, 0.01))];
    for delta in [1e-3, 1e-5, 1e-7] {
        tables.push((format!("sliver grid δ = {delta:e}"), sliver_grid(22, delta)));
    }
    for (name, mesh) in tables {
        match compare::compare(&mesh, &spec(), &opts, &mut quiet) {
            Ok(t) => println!("\n{name}\n{}", t.to_text()),
            Err(e) => println!("\n{name}: {e}"),
        }
    }
}
