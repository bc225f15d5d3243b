//! The cost of vouching for a Poisson problem's data (issue 27): each built-in solution `u` at a
//! point in f64 (libm) against `u_bounded` (libm's value with a rigorous bound from
//! `scalar::Interval`), and one `Interval` sine against MPFR's correctly rounded 53-bit sine
//! (what a per-point MPFR evaluation would cost instead). Ratios of the same run.
//!
//! Run: `cargo bench -p hotmesh-bench --bench rigorous_data`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use hotmesh::dec::{Manufactured, Solution};
use hotmesh::scalar::Interval;
use std::time::{Duration, Instant};

/// The points every measurement runs over: a 100×100 grid of the square `(-1, 1)²` away from
/// the origin and the L-shape's cut (so every problem is defined there).
fn points() -> Vec<[f64; 2]> {
    (0..100).flat_map(|i| (0..100).map(move |j| [-0.99 + 0.0199 * i as f64, 0.005 + 0.0099 * j as f64])).collect()
}

/// Mean seconds per point of `f` over `points`, the fastest of five passes.
fn per_point(points: &[[f64; 2]], mut f: impl FnMut([f64; 2]) -> f64) -> f64 {
    (0..5)
        .map(|_| {
            let t = Instant::now();
            let mut s = 0.0;
            for &p in points {
                s += f(p);
            }
            black_box(s);
            t.elapsed().as_secs_f64() / points.len() as f64
        })
        .fold(f64::INFINITY, f64::min)
}

fn bench(c: &mut Criterion) {
    let pts = points();
    let mut g = c.benchmark_group("rigorous_data");
    g.measurement_time(Duration::from_secs(3)).sample_size(10);
    for problem in [Manufactured::SinSin, Manufactured::Harmonic, Manufactured::LShapeCorner, Manufactured::LogRadius] {
        let name = Solution::describe(&problem);
        g.bench_function(format!("{name}/u f64"), |b| b.iter(|| pts.iter().map(|&p| problem.u(p)).sum::<f64>()));
        g.bench_function(format!("{name}/u bounded"), |b| b.iter(|| pts.iter().map(|&p| problem.u_bounded(p).bound).sum::<f64>()));
        g.bench_function(format!("{name}/f bounded"), |b| b.iter(|| pts.iter().map(|&p| problem.f_bounded(p).bound).sum::<f64>()));
        let (plain, bounded, f_bounded) = (
            per_point(&pts, |p| problem.u(p)),
            per_point(&pts, |p| problem.u_bounded(p).bound),
            per_point(&pts, |p| problem.f_bounded(p).bound),
        );
        println!(
            "DATA {name}: u {:.0} ns, u_bounded {:.0} ns ({:.1}×), f_bounded {:.0} ns",
            plain * 1e9,
            bounded * 1e9,
            bounded / plain,
            f_bounded * 1e9
        );
    }
    let xs: Vec<f64> = pts.iter().map(|p| 3.0 * p[0]).collect();
    let interval = per_point(&pts, |p| Interval::point(3.0 * p[0]).sin().hi);
    let mpfr = {
        use hotmesh::rug::float::Round;
        let mut f = hotmesh::rug::Float::new(53);
        per_point(&pts, move |p| {
            use hotmesh::rug::Assign;
            f.assign(3.0 * p[0]);
            f.sin_round(Round::Up);
            f.to_f64()
        })
    };
    g.bench_function("sin/interval", |b| b.iter(|| xs.iter().map(|&x| Interval::point(x).sin().hi).sum::<f64>()));
    println!("DATA sin: Interval {:.0} ns, MPFR 53-bit {:.0} ns (Interval/MPFR {:.2})", interval * 1e9, mpfr * 1e9, interval / mpfr);
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
