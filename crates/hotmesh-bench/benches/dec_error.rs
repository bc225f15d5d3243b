//! The DEC error's adjoint gradient against one Poisson solve (issue 25's goal: the gradient
//! ≤ 3× the solve at 100k vertices), on spade-refined meshes of the unit square with about 10k
//! and 100k vertices (`HOTMESH_DEC_ERROR_BENCH_MAX=10000` skips 100k), problem sin-sin:
//!
//! - `solve`: stars, assembly, factorization, solve, residual check (`dec::manufactured_error`,
//!   with its norms);
//! - `value`: the same plus the field error `J` (`dec::dec_error`, default norm);
//! - `gradient`: `J` and its adjoint gradient (`dec::dec_error_gradient`: the adjoint solve with
//!   the same factor, the dual-number pass over the triangles, the data terms).
//!
//! Run: `cargo bench -p hotmesh-bench --bench dec_error`. Each size prints a `DEC-error n=...`
//! line with the ratios of the same run (best of 5).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use hotmesh::dec::{dec_error, dec_error_gradient, manufactured_error, refined_domain, DecErrorGoal, Domain, ErrorNorm, Manufactured, Problem};
use std::time::Duration;

#[path = "support/best_of.rs"]
mod best_of;
use best_of::best_of;

fn bench(c: &mut Criterion) {
    let max: usize = std::env::var("HOTMESH_DEC_ERROR_BENCH_MAX").ok().and_then(|s| s.parse().ok()).unwrap_or(100_000);
    let goal = DecErrorGoal { problem: Problem::Builtin(Manufactured::SinSin), norm: ErrorNorm::Field };
    let mut g = c.benchmark_group("dec_error");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    for n in [10_000usize, 100_000].into_iter().filter(|&n| n <= max) {
        let m = refined_domain(Domain::Square, n, 1);
        let fixed = m.topology.boundary_vertex_mask();
        let solve = || {
            manufactured_error(&m, &goal.problem).unwrap();
        };
        let value = || {
            dec_error(&m, &goal).unwrap();
        };
        let gradient = || {
            dec_error_gradient(&m, &goal, Some(&fixed)).unwrap();
        };
        let (ts, tv, tg) = (best_of(5, solve), best_of(5, value), best_of(5, gradient));
        println!(
            "DEC-error n={} ({} triangles): solve {ts:.4} s, value {tv:.4} s ({:.2}x), gradient {tg:.4} s ({:.2}x the solve)",
            m.n_vertices(),
            m.n_triangles(),
            tv / ts,
            tg / ts
        );
        g.bench_with_input(BenchmarkId::new("solve", n), &n, |b, _| b.iter(solve));
        g.bench_with_input(BenchmarkId::new("value", n), &n, |b, _| b.iter(value));
        g.bench_with_input(BenchmarkId::new("gradient", n), &n, |b, _| b.iter(gradient));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
