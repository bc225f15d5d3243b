//! Energy evaluation throughput: f64 on 10k/100k/1M triangles, one star vs all stars plus t in
//! one pass, single-threaded vs parallel, and the MPFR-256 and exact cost per triangle.
//!
//! Run: `cargo bench --bench energy`. Criterion prints triangles/s (throughput) per case;
//! ratios are read off the same run.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use hotmesh::energy::{totals_with, EnergySpec, Star};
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

criterion_group!(benches, f64_throughput, precision_cost);
criterion_main!(benches);
