//! Value plus full gradient by each method, against energy-only in the same run; Hessian
//! assembly; and the reference program's "global finite differences" baseline.
//!
//! Run: `cargo bench --bench gradient_methods`. The closing summary prints each method's time
//! over energy-only at the same size, computed from the same run's estimates.

use criterion::{criterion_group, BenchmarkId, Criterion, Throughput};
use hotmesh::energy::{energy_par, EnergySpec, Star};
use hotmesh::grad::{global_finite_difference, gradient, hessian, Method, Wrt};
use hotmesh::testmeshes::jittered_grid;
use std::hint::black_box;

fn methods(c: &mut Criterion) {
    let spec = EnergySpec::formula(Star::Star1);
    let mut g = c.benchmark_group("gradient_methods");
    g.sample_size(10)
        .warm_up_time(std::time::Duration::from_millis(300));
    for &side in &[22usize, 224, 708] {
        // 2·side² triangles: ~1k, 100k, 1M.
        let mesh = jittered_grid(3, side, side, 0.25, 0.01);
        let n = mesh.n_triangles();
        g.throughput(Throughput::Elements(n as u64));
        g.bench_with_input(BenchmarkId::new("energy_only", n), &mesh, |b, m| {
            b.iter(|| energy_par::<f64>(m, black_box(&spec)).unwrap())
        });
        for method in [Method::Analytic, Method::Dual, Method::Fd] {
            if method == Method::Fd && n > 200_000 {
                continue;
            }
            g.bench_with_input(
                BenchmarkId::new(format!("{method:?}").to_lowercase(), n),
                &mesh,
                |b, m| b.iter(|| gradient(m, black_box(&spec), method, Wrt::All, None).unwrap()),
            );
        }
        if n <= 200_000 {
            g.bench_with_input(BenchmarkId::new("global_fd_baseline", n), &mesh, |b, m| {
                b.iter(|| global_finite_difference(m, black_box(&spec)).unwrap())
            });
            g.bench_with_input(BenchmarkId::new("hessian_assembly", n), &mesh, |b, m| {
                b.iter(|| hessian(m, black_box(&spec)).unwrap())
            });
        }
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
        if !head.ends_with("energy_only") {
            pairs.push((id.clone(), format!("gradient_methods/energy_only/{n}")));
        }
    }
    ratios::print_ratios("time relative to energy-only at the same size (goals: analytic ≤ 3, dual ≤ 8)", &times, &pairs);
}
