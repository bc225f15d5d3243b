//! One full `nsh` iteration at 10k and 100k vertices (issue 11's speed goal: < 0.5 s at 100k),
//! and its parts: the gradient, the domain re-triangulation of a trial point (after a 1%
//! move), one E_RT trial evaluation (re-triangulation + gradient, what each line-search step
//! costs), and the connectivity moves.
//!
//! Mesh: a jittered grid of the unit square (`optimize::study_meshes`), weights zero.
//! Run: `cargo bench -p hotmesh-bench --bench optimize -- --warm-up-time 1 --measurement-time 3`;
//! `HOTMESH_BENCH_SIZES=10000` limits the sizes. The summary prints each part over the
//! iteration, from the same run.

#[path = "support/ratios.rs"]
mod ratios;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use hotmesh::energy::{EnergySpec, Star};
use hotmesh::grad::{gradient, GradientMethod, Wrt};
use hotmesh::mesh::Labels;
use hotmesh::optimize::study_meshes::{study_mesh, StudyMesh};
use hotmesh::optimize::{moves, hot_loop, Method, MethodOptions, Retriangulator};
use std::time::Duration;

fn sizes() -> Vec<usize> {
    std::env::var("HOTMESH_BENCH_SIZES")
        .ok()
        .map(|s| s.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![10_000, 100_000])
}

fn bench(c: &mut Criterion) {
    let spec = EnergySpec::formula(Star::Star1);
    let mut g = c.benchmark_group("optimize_iteration");
    g.sample_size(10).measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1));
    for n in sizes() {
        let mesh = study_mesh(StudyMesh::JitteredGrid, n, 1).expect("study mesh");
        let fixed = mesh.topology.boundary_vertex_mask();
        let h = 1.0 / (n as f64).sqrt();
        // A 1% move of every free vertex (a typical late line-search trial).
        let mut moved = mesh.labels.clone();
        for (v, p) in moved.points.iter_mut().enumerate() {
            if !fixed[v] {
                let s = ((v * 2654435761) % 1000) as f64 / 1000.0 - 0.5;
                p[0] += 0.02 * s * h;
                p[1] -= 0.02 * s * h;
            }
        }
        let moved = Labels { points: moved.points, weights: moved.weights };
        g.bench_with_input(BenchmarkId::new("gradient", n), &n, |b, _| {
            b.iter(|| gradient(&mesh, &spec, GradientMethod::Analytic, Wrt::Positions, Some(&fixed)).unwrap())
        });
        g.bench_with_input(BenchmarkId::new("retriangulate", n), &n, |b, _| b.iter(|| Retriangulator::Domain.apply(&mesh, &moved).unwrap()));
        g.bench_with_input(BenchmarkId::new("trial", n), &n, |b, _| {
            b.iter(|| {
                let (m, _) = Retriangulator::Domain.apply(&mesh, &moved).unwrap();
                gradient(&m, &spec, GradientMethod::Analytic, Wrt::Positions, Some(&fixed)).unwrap()
            })
        });
        let mo = moves::MoveOptions::default();
        g.bench_with_input(BenchmarkId::new("moves", n), &n, |b, _| {
            b.iter(|| moves::apply_moves(&mesh, &fixed, &spec, Retriangulator::Domain, &mo).unwrap())
        });
        let mut o = MethodOptions::new(Method::Nsh, spec).loop_options();
        o.max_iters = 1;
        g.bench_with_input(BenchmarkId::new("iteration", n), &n, |b, _| b.iter(|| hot_loop(&mesh, &o).unwrap()));
    }
    g.finish();
}

fn summary(_: &mut Criterion) {
    let t = ratios::mean_times("optimize_iteration");
    let mut pairs = Vec::new();
    for n in sizes() {
        for part in ["gradient", "retriangulate", "trial", "moves"] {
            pairs.push((format!("optimize_iteration/{part}/{n}"), format!("optimize_iteration/iteration/{n}")));
        }
    }
    ratios::print_ratios("part / one full nsh iteration (same run)", &t, &pairs);
    for n in sizes() {
        if let Some(ns) = t.get(&format!("optimize_iteration/iteration/{n}")) {
            println!("  one nsh iteration at {n}: {:.3} s (goal at 100k: < 0.5 s)", ns * 1e-9);
        }
    }
}

criterion_group!(benches, bench, summary);
criterion_main!(benches);
