//! Energy evaluation throughput: f64 on 10k/100k/1M triangles, one star vs all stars plus t in
//! one pass, single-threaded vs parallel, the MPFR-256 and exact cost per triangle, and the
//! bounded f64 evaluation `hotmesh energy` runs against the bare kernel.
//!
//! Run: `cargo bench -p hotmesh-bench --bench energy`. Criterion prints triangles/s (throughput) per case; the
//! closing summary prints millions of triangles per second and the ratios (parallel speed-up,
//! all-stars cost, MPFR-256 / f64, exact / f64) computed from the same run's estimates.

use criterion::{criterion_group, BenchmarkId, Criterion, Throughput};
use hotmesh::energy::{evaluate_with, totals_with, EnergySpec, Parts, Precision, Star};
use hotmesh::scalar::{Exact, Mpfr256};
use hotmesh::testmeshes::jittered_grid;
use std::hint::black_box;

fn one_star() -> Vec<EnergySpec> {
    vec![EnergySpec::formula(Star::Star1)]
}

fn all_stars_and_t() -> Vec<EnergySpec> {
    let mut v: Vec<EnergySpec> = Star::ALL.into_iter().map(EnergySpec::formula).collect();
    v.push(EnergySpec::theory(Star::Star1));
    v
}

fn f64_throughput(c: &mut Criterion) {
    let mut g = c.benchmark_group("energy_f64");
    g.sample_size(10)
        .warm_up_time(std::time::Duration::from_millis(500));
    for &side in &[71usize, 224, 708] {
        // 2·side² triangles: 10k, 100k, 1M.
        let mesh = jittered_grid(1, side, side, 0.25, 0.01);
        let n = mesh.n_triangles();
        g.throughput(Throughput::Elements(n as u64));
        for (name, specs) in [
            ("one_star", one_star()),
            ("all_stars_plus_t", all_stars_and_t()),
        ] {
            for parallel in [false, true] {
                let id = format!("{name}/{}", if parallel { "parallel" } else { "single" });
                g.bench_with_input(BenchmarkId::new(id, n), &mesh, |b, m| {
                    b.iter(|| {
                        totals_with::<f64, _>(&m.topology, &m.labels, black_box(&specs), parallel)
                            .unwrap()
                    })
                });
            }
        }
    }
    g.finish();
}

fn precision_cost(c: &mut Criterion) {
    let mut g = c.benchmark_group("energy_precision");
    g.sample_size(10)
        .warm_up_time(std::time::Duration::from_millis(300));
    let mesh = jittered_grid(2, 20, 20, 0.25, 0.01); // 800 triangles
    let n = mesh.n_triangles();
    let specs = one_star();
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function(BenchmarkId::new("f64", n), |b| {
        b.iter(|| totals_with::<f64, _>(&mesh.topology, &mesh.labels, &specs, false).unwrap())
    });
    g.bench_function(BenchmarkId::new("mpfr256", n), |b| {
        b.iter(|| totals_with::<Mpfr256, _>(&mesh.topology, &mesh.labels, &specs, false).unwrap())
    });
    g.bench_function(BenchmarkId::new("exact", n), |b| {
        b.iter(|| totals_with::<Exact, _>(&mesh.topology, &mesh.labels, &specs, false).unwrap())
    });
    g.finish();
}

/// What `hotmesh energy` runs (the f64 value with its rigorous bound, `evaluate`) against the
/// bare kernel on the same mesh, single-threaded and parallel (issue 16: the pass with its
/// bound at most 1.5× the kernel).
fn bounded_pass(c: &mut Criterion) {
    let mut g = c.benchmark_group("energy_bounded");
    g.sample_size(10).warm_up_time(std::time::Duration::from_millis(500));
    let mesh = jittered_grid(3, 224, 224, 0.25, 0.01); // 100k triangles
    let n = mesh.n_triangles();
    let specs = one_star();
    g.throughput(Throughput::Elements(n as u64));
    for parallel in [false, true] {
        let id = if parallel { "kernel/parallel" } else { "kernel/single" };
        g.bench_function(BenchmarkId::new(id, n), |b| {
            b.iter(|| totals_with::<f64, _>(&mesh.topology, &mesh.labels, black_box(&specs), parallel).unwrap())
        });
    }
    // `hotmesh energy` asks for no per-triangle parts unless `--per-triangle` is given.
    for (name, parts) in [("evaluate", Parts::Total), ("evaluate_per_triangle", Parts::PerTriangle)] {
        g.bench_function(BenchmarkId::new(name, n), |b| {
            b.iter(|| evaluate_with(&mesh, black_box(&specs[0]), Precision::F64, parts).unwrap())
        });
    }
    g.finish();
}

#[path = "support/ratios.rs"]
mod ratios;

criterion_group!(benches, f64_throughput, precision_cost, bounded_pass);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    let f64_times = ratios::mean_times("energy_f64");
    println!("\nmillions of triangles per second (this run)");
    for (id, ns) in &f64_times {
        let n: f64 = id.rsplit('/').next().and_then(|n| n.parse().ok()).unwrap_or(f64::NAN);
        println!("  {id:<52} {:>8.2}", n / ns * 1e3);
    }
    let sizes: Vec<String> = f64_times.keys().filter_map(|k| k.rsplit('/').next().map(String::from)).collect();
    let mut pairs = Vec::new();
    for n in sizes.iter().collect::<std::collections::BTreeSet<_>>() {
        for name in ["one_star", "all_stars_plus_t"] {
            pairs.push((format!("energy_f64/{name}/single/{n}"), format!("energy_f64/{name}/parallel/{n}")));
        }
        pairs.push((format!("energy_f64/all_stars_plus_t/single/{n}"), format!("energy_f64/one_star/single/{n}")));
    }
    ratios::print_ratios("ratios (single/parallel = speed-up; all/one = cost of all stars plus t)", &f64_times, &pairs);
    let p = ratios::mean_times("energy_precision");
    let pairs: Vec<(String, String)> = ["mpfr256", "exact"]
        .iter()
        .map(|b| (format!("energy_precision/{b}/800"), "energy_precision/f64/800".to_string()))
        .collect();
    ratios::print_ratios("cost per triangle relative to f64 (800 triangles)", &p, &pairs);
    let bnd = ratios::mean_times("energy_bounded");
    let pairs: Vec<(String, String)> = ["single", "parallel"]
        .iter()
        .map(|k| ("energy_bounded/evaluate/100352".to_string(), format!("energy_bounded/kernel/{k}/100352")))
        .collect();
    ratios::print_ratios("the CLI's pass with its bound (evaluate, f64) over the kernel (goal <= 1.5)", &bnd, &pairs);
}
