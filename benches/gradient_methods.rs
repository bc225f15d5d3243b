//! Value plus full gradient by each method, against energy-only in the same run; Hessian
//! assembly; and the reference program's "global finite differences" baseline.
//!
//! Run: `cargo bench --bench gradient_methods`. Ratios (method time / energy-only time) are read
//! off the same run's lines.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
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

criterion_group!(benches, methods);
criterion_main!(benches);
