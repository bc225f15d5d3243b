//! Regular triangulation speed (issue 4): build on 10k / 100k / 1M points uniform in the unit
//! square with weights uniform in [0, 0.1/N]; spade's bulk_load Delaunay on the same points
//! (zero weights) in the same run; and repair after a typical optimizer step (every vertex
//! moved by 1% of the mean spacing), both on those uniform points (which have near-coincident
//! pairs that such a move folds) and on a jittered grid (well spaced, like an optimized mesh).
//!
//! Run: `cargo bench -p hotmesh-bench --bench regular`. The ratio build / spade is printed per size.
//!
//! Recorded on the 2-core dev machine, quiet (2026-12-15), criterion medians:
//!
//! | n | triangulate | build (with LabeledMesh) | spade bulk_load | repair 1% (uniform) | repair 1% (jittered grid) |
//! |---|---|---|---|---|---|
//! | 10k | 6.3 ms | 7.6 ms | 4.9 ms | 4.5 ms (flips) | 3.6 ms (flips) |
//! | 100k | 84 ms | 117 ms | 77 ms | 82 ms (flips) | 53 ms (flips) |
//! | 1M | 0.87 s | 1.08 s | 0.74 s | 1.13 s (flips) | 0.87 s (flips) |
//!
//! Repair costs about a build: per 1M-point repair, `import` (Topology → adjacency) is about
//! 0.33 s and `mesh_from_tds` about 0.2 s (perf), which a handle kept between optimizer steps
//! would remove.

use criterion::measurement::WallTime;
use criterion::{criterion_main, BatchSize, BenchmarkGroup, BenchmarkId, Criterion};
use hotmesh::mesh::LabeledMesh;
use hotmesh::regular;
use std::time::{Duration, Instant};

fn lcg(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn input(n: usize) -> (Vec<[f64; 2]>, Vec<f64>) {
    let mut r = lcg(n as u64);
    let p = (0..n).map(|_| [r(), r()]).collect();
    let w = (0..n).map(|_| r() * 0.1 / n as f64).collect();
    (p, w)
}

/// About `n` points on a jittered grid (±30% of the spacing), weights uniform in [0, 0.1/N].
fn jittered_grid(n: usize) -> (Vec<[f64; 2]>, Vec<f64>) {
    let m = (n as f64).sqrt().round() as usize;
    let h = 1.0 / m as f64;
    let mut r = lcg(7 + n as u64);
    let mut p = Vec::with_capacity(m * m);
    for i in 0..m {
        for j in 0..m {
            p.push([(i as f64 + 0.5 + 0.6 * (r() - 0.5)) * h, (j as f64 + 0.5 + 0.6 * (r() - 0.5)) * h]);
        }
    }
    let w = (0..p.len()).map(|_| r() * 0.1 / n as f64).collect();
    (p, w)
}

fn spade(points: &[[f64; 2]]) -> usize {
    use spade::{DelaunayTriangulation, Point2, Triangulation};
    let d: DelaunayTriangulation<Point2<f64>> =
        DelaunayTriangulation::bulk_load(points.iter().map(|p| Point2::new(p[0], p[1])).collect()).unwrap();
    d.num_inner_faces()
}

fn time_it<F: FnMut()>(reps: usize, mut f: F) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..reps {
        let t = Instant::now();
        f();
        best = best.min(t.elapsed().as_secs_f64());
    }
    best
}

/// Every vertex of `mesh` moved by up to 1 % of `spacing` in each coordinate (offsets from `r`),
/// then repaired: once for the report, under criterion as `id`, and timed (best of `reps`).
fn repair_after_one_percent_move(
    g: &mut BenchmarkGroup<'_, WallTime>,
    id: &str,
    n: usize,
    reps: usize,
    mesh: &LabeledMesh,
    spacing: f64,
    r: &mut impl FnMut() -> f64,
) -> (regular::RepairReport, f64) {
    let mut moved = mesh.clone();
    for x in moved.labels.points.iter_mut() {
        x[0] += (r() - 0.5) * 2.0 * 0.01 * spacing;
        x[1] += (r() - 0.5) * 2.0 * 0.01 * spacing;
    }
    let (_, report) = regular::repair(&moved).unwrap();
    g.bench_with_input(BenchmarkId::new(id, n), &n, |b, _| {
        b.iter_batched(|| moved.clone(), |m| regular::repair(&m).unwrap(), BatchSize::LargeInput)
    });
    let t = time_it(reps, || {
        regular::repair(&moved).unwrap();
    });
    (report, t)
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("regular");
    g.sample_size(10).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(3));
    for n in [10_000usize, 100_000, 1_000_000] {
        let (p, w) = input(n);
        if n == 1_000_000 {
            g.sample_size(10).measurement_time(Duration::from_secs(12));
        }
        g.bench_with_input(BenchmarkId::new("triangulate", n), &n, |b, _| {
            b.iter(|| regular::triangulate(&p, &w).unwrap())
        });
        g.bench_with_input(BenchmarkId::new("build_mesh", n), &n, |b, _| b.iter(|| regular::build(&p, &w).unwrap()));
        g.bench_with_input(BenchmarkId::new("spade_bulk_load", n), &n, |b, _| b.iter(|| spade(&p)));

        // A direct ratio, best of a few runs.
        let reps = if n >= 1_000_000 { 3 } else { 5 };
        let t_tri = time_it(reps, || {
            regular::triangulate(&p, &w).unwrap();
        });
        let t_build = time_it(reps, || {
            regular::build(&p, &w).unwrap();
        });
        let t_spade = time_it(reps, || {
            spade(&p);
        });

        // Repair after every vertex moved by 1% of the mean spacing.
        let built = regular::build(&p, &w).unwrap();
        let spacing = 1.0 / (n as f64).sqrt();
        let mut r = lcg(99);
        let (report, t_repair) = repair_after_one_percent_move(&mut g, "repair_1pct", n, reps, &built.mesh, spacing, &mut r);
        // The same step on a well-spaced mesh (a jittered grid, as an optimized mesh would be):
        // no near-coincident pairs, so no folds.
        let (gp, gw) = jittered_grid(n);
        let gbuilt = regular::build(&gp, &gw).unwrap();
        let gspacing = 1.0 / (gp.len() as f64).sqrt();
        let (greport, t_grid_repair) =
            repair_after_one_percent_move(&mut g, "repair_1pct_jittered_grid", n, reps, &gbuilt.mesh, gspacing, &mut r);
        let t_grid_build = time_it(reps, || {
            regular::build(&gp, &gw).unwrap();
        });
        eprintln!(
            "REGULAR n={n} jittered grid: build {:.4}s; repair after 1% move {:.4}s ({:?}, {} flips, reason {:?})",
            t_grid_build, t_grid_repair, greport.method, greport.flips, greport.reason
        );
        eprintln!(
            "REGULAR n={n}: triangulate {:.4}s, build (with LabeledMesh) {:.4}s, spade bulk_load {:.4}s, \
             ratio triangulate/spade {:.2}, build/spade {:.2}; repair after 1% move {:.4}s \
             ({:?}, {} flips, reason {:?})",
            t_tri,
            t_build,
            t_spade,
            t_tri / t_spade,
            t_build / t_spade,
            t_repair,
            report.method,
            report.flips,
            report.reason
        );
    }
    g.finish();
}

/// About `n` points on a grid of the unit square, interior ones jittered by ±30% of the
/// spacing, boundary ones exactly on the sides; weights uniform in [0, 0.1/N] inside, 0 on the
/// boundary; the boundary cycle (counter-clockwise) as constraints.
fn square_domain(n: usize) -> (Vec<[f64; 2]>, Vec<f64>, Vec<[usize; 2]>) {
    let m = (n as f64).sqrt().round() as usize;
    let h = 1.0 / (m - 1) as f64;
    let mut r = lcg(11 + n as u64);
    let mut p = Vec::with_capacity(m * m);
    let mut w = Vec::with_capacity(m * m);
    for j in 0..m {
        for i in 0..m {
            let edge = i == 0 || j == 0 || i == m - 1 || j == m - 1;
            let jit = if edge { 0.0 } else { 0.6 };
            p.push([(i as f64 + jit * (r() - 0.5)) * h, (j as f64 + jit * (r() - 0.5)) * h]);
            w.push(if edge { 0.0 } else { r() * 0.1 / n as f64 });
        }
    }
    let id = |i: usize, j: usize| j * m + i;
    let mut ring = Vec::new();
    ring.extend((0..m - 1).map(|i| id(i, 0)));
    ring.extend((0..m - 1).map(|j| id(m - 1, j)));
    ring.extend((1..m).rev().map(|i| id(i, m - 1)));
    ring.extend((1..m).rev().map(|j| id(0, j)));
    let cons = (0..ring.len()).map(|k| [ring[k], ring[(k + 1) % ring.len()]]).collect();
    (p, w, cons)
}

/// The persistent handle (issue 10): repair after a 1% move (every interior vertex by up to 1%
/// of the spacing; and 1% of the vertices by up to 30%) against a build, at 100k and 1M, in one
/// run; and a trial evaluation that crosses no flip against a plain energy evaluation.
fn bench_handle(c: &mut Criterion) {
    use hotmesh::energy::{energy, EnergySpec, Star};
    use hotmesh::regular::Handle;
    let mut g = c.benchmark_group("regular_handle");
    g.sample_size(10).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(3));
    for n in [100_000usize, 1_000_000] {
        let (p, w, cons) = square_domain(n);
        let spacing = 1.0 / (n as f64).sqrt();
        let reps = if n >= 1_000_000 { 3 } else { 5 };
        let t_build = time_it(reps, || {
            regular::build(&p, &w).unwrap();
        });
        let t_handle_build = time_it(reps, || {
            Handle::from_points(&p, &w, &cons).unwrap();
        });
        let mut h = Handle::from_points(&p, &w, &cons).unwrap();
        let base = h.labels().clone();
        let moved = |frac: f64, amount: f64, seed: u64| {
            let mut r = lcg(seed);
            let mut l = base.clone();
            for (v, x) in l.points.iter_mut().enumerate() {
                if !h.is_boundary(v) && r() < frac {
                    x[0] += (r() - 0.5) * 2.0 * amount * spacing;
                    x[1] += (r() - 0.5) * 2.0 * amount * spacing;
                }
            }
            l
        };
        let all_1pct = moved(1.0, 0.01, 99);
        let some_30pct = moved(0.01, 0.3, 98);
        // 1% of the vertices by up to a full spacing, kept inside the square: these fold
        // triangles, which the re-insertion path repairs (issue 28: the flips alone refused some).
        let mut some_full = moved(0.01, 1.0, 96);
        for (v, x) in some_full.points.iter_mut().enumerate() {
            if !h.is_boundary(v) {
                *x = x.map(|c| c.clamp(0.5 * spacing, 1.0 - 0.5 * spacing));
            }
        }
        let tiny = moved(1.0, 1e-7, 97);
        let report = |name: &str, target: &hotmesh::mesh::Labels, h: &mut Handle| {
            // Alternate between the base and the moved labels: every call is one repair.
            let mut flips = 0;
            let mut path = Default::default();
            let t = time_it(reps, || {
                let r = h.set_labels(target).unwrap();
                (flips, path) = (r.flips, r.path);
                h.set_labels(&base).unwrap();
            }) / 2.0;
            eprintln!(
                "HANDLE n={n} {name}: repair {t:.4}s ({flips} flips, {path:?}) = {:.3}x build ({t_build:.4}s), \
                 {:.3}x handle build ({t_handle_build:.4}s)",
                t / t_build,
                t / t_handle_build
            );
        };
        report("every vertex moved 1% of spacing", &all_1pct, &mut h);
        report("1% of vertices moved 30% of spacing", &some_30pct, &mut h);
        report("1% of vertices moved up to a full spacing", &some_full, &mut h);
        g.bench_with_input(BenchmarkId::new("repair_1pct_all", n), &n, |b, _| {
            b.iter(|| {
                h.set_labels(&all_1pct).unwrap();
                h.set_labels(&base).unwrap();
            })
        });
        // A trial evaluation that crosses no flip, against a plain energy evaluation.
        let spec = EnergySpec::formula(Star::Star1);
        let plain = h.mesh().clone();
        let t_energy = time_it(reps, || {
            energy::<f64>(&plain, &spec).unwrap();
        });
        let t_trial = time_it(reps, || {
            let rep = h.set_labels(&tiny).unwrap();
            assert!(!rep.changed());
            energy::<f64>(h.mesh(), &spec).unwrap();
            h.set_labels(&base).unwrap();
            energy::<f64>(h.mesh(), &spec).unwrap();
        }) / 2.0;
        eprintln!(
            "HANDLE n={n} trial without flips (set_labels + energy): {t_trial:.4}s = {:.3}x a plain energy evaluation ({t_energy:.4}s)",
            t_trial / t_energy
        );
    }
    g.finish();
}

fn benches() {
    let mut c = Criterion::default().configure_from_args();
    // HOTMESH_BENCH_GROUP=handle runs only the handle's group (the build group takes minutes).
    if std::env::var("HOTMESH_BENCH_GROUP").map_or(true, |g| g != "handle") {
        bench(&mut c);
    }
    bench_handle(&mut c);
}

criterion_main!(benches);
