//! DEC Poisson solve at scale (issue 13): Hodge stars + assembly + factorization + solve +
//! residual check, on Delaunay meshes of uniform random points in the unit square, in the
//! random order the points were drawn and renumbered along a Z-order curve, at 10k, 100k and
//! 1M vertices; the back ends compared on small meshes; the peak heap of one solve per size
//! (a counting allocator: bytes held at once, above what was held before the solve).
//!
//! Run: `cargo bench -p hotmesh-bench --bench dec` (`HOTMESH_DEC_BENCH_MAX=100000` skips 1M;
//! `HOTMESH_DEC_EXPORT=DIR` also writes each size's matrix and right-hand side as MatrixMarket
//! for `scripts/scipy_spsolve.py`). Each size prints a `DEC n=...` line with the ratios of the
//! same run.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use hotmesh::dec::{hodge_stars, random_square, spatially_sorted, Backend};
use hotmesh::mesh::LabeledMesh;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
use std::time::{Duration, Instant};

/// Counts live heap bytes and their high-water mark.
struct Counting;
static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let p = System.alloc(l);
        if !p.is_null() {
            let now = LIVE.fetch_add(l.size(), Relaxed) + l.size();
            PEAK.fetch_max(now, Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        System.dealloc(p, l);
        LIVE.fetch_sub(l.size(), Relaxed);
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, new: usize) -> *mut u8 {
        let q = System.realloc(p, l, new);
        if !q.is_null() {
            if new >= l.size() {
                let now = LIVE.fetch_add(new - l.size(), Relaxed) + new - l.size();
                PEAK.fetch_max(now, Relaxed);
            } else {
                LIVE.fetch_sub(l.size() - new, Relaxed);
            }
        }
        q
    }
}

#[global_allocator]
static ALLOC: Counting = Counting;

#[path = "support/dec_pipeline.rs"]
mod dec_pipeline;
use dec_pipeline::{orderings, phases, pipeline, system};

/// Seconds and peak extra heap bytes of one run.
fn measure<T>(f: impl FnOnce() -> T) -> (f64, usize, T) {
    let base = LIVE.load(Relaxed);
    PEAK.store(base, Relaxed);
    let t = Instant::now();
    let out = f();
    let secs = t.elapsed().as_secs_f64();
    (secs, PEAK.load(Relaxed) - base, out)
}

fn best_of(reps: usize, mut f: impl FnMut() -> f64) -> f64 {
    (0..reps).map(|_| f()).fold(f64::INFINITY, f64::min)
}

fn export(dir: &str, m: &LabeledMesh, name: &str) {
    let sys = system(m, &hodge_stars::<f64>(m).unwrap());
    std::fs::create_dir_all(dir).unwrap();
    let mut w = std::io::BufWriter::new(std::fs::File::create(format!("{dir}/{name}.mtx")).unwrap());
    sys.matrix.write_matrix_market(&mut w).unwrap();
    let rhs: String = sys.rhs.iter().map(|v| format!("{v:e}\n")).collect();
    std::fs::write(format!("{dir}/{name}_rhs.txt"), rhs).unwrap();
}

fn sizes() -> Vec<usize> {
    let max: usize = std::env::var("HOTMESH_DEC_BENCH_MAX").ok().and_then(|v| v.parse().ok()).unwrap_or(1_000_000);
    [10_000usize, 100_000, 1_000_000].into_iter().filter(|&n| n <= max).collect()
}

fn bench_scale(c: &mut Criterion) {
    let mut g = c.benchmark_group("dec_poisson");
    g.sample_size(10).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(3));
    for n in sizes() {
        let random = random_square(n, 13);
        let sorted = spatially_sorted(&random);
        if let Ok(dir) = std::env::var("HOTMESH_DEC_EXPORT") {
            // Relative to the repository root, where the command was typed (a bench runs in its
            // package's folder).
            let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(dir);
            export(&dir.display().to_string(), &random, &format!("poisson_random_{n}"));
        }
        // At 1M one run takes seconds: the one-shot timings below (best of 2) say enough, and
        // criterion's ten samples would take many minutes on a loaded 2-core machine.
        if n < 1_000_000 {
            g.bench_with_input(BenchmarkId::new("random_order", n), &n, |b, _| b.iter(|| pipeline(&random, Backend::FaerLlt)));
            g.bench_with_input(BenchmarkId::new("z_order", n), &n, |b, _| b.iter(|| pipeline(&sorted, Backend::FaerLlt)));
        }
        eprintln!("DEC n={n} orderings, random order: {}", orderings(&system(&random, &hodge_stars::<f64>(&random).unwrap()), 3));
        eprintln!("DEC n={n} phases, random order: {}", phases(&random));
        eprintln!("DEC n={n} phases, Z-order:      {}", phases(&sorted));

        let (t_random, peak, (res, fill)) = measure(|| pipeline(&random, Backend::FaerLlt));
        let reps = if n >= 1_000_000 { 2 } else { 5 };
        let t_random = best_of(reps, || measure(|| pipeline(&random, Backend::FaerLlt)).0).min(t_random);
        let t_sorted = best_of(reps, || measure(|| pipeline(&sorted, Backend::FaerLlt)).0);
        let (_, _, (_, fill_sorted)) = measure(|| pipeline(&sorted, Backend::FaerLlt));
        eprintln!(
            "DEC n={n} ({} unknowns' system): faer LLT (nested dissection), stars+assembly+solve+residual: random order {t_random:.3}s, \
             Z-order {t_sorted:.3}s, ratio random/Z {:.2}; peak heap {:.1} MB; nnz(L) {} (random) vs {} (Z); residual {res:.1e}",
            random.n_vertices(),
            t_random / t_sorted,
            peak as f64 / 1e6,
            fill.unwrap_or(0),
            fill_sorted.unwrap_or(0),
        );
    }
    g.finish();
}

/// The back ends on meshes small enough for nalgebra-sparse's unordered Cholesky.
fn bench_backends(c: &mut Criterion) {
    let mut g = c.benchmark_group("dec_backends");
    g.sample_size(10).warm_up_time(Duration::from_millis(300)).measurement_time(Duration::from_secs(2));
    for n in [4_000usize, 16_000] {
        let random = random_square(n, 17);
        let sorted = spatially_sorted(&random);
        let mut line = format!("DEC backends n={n}:");
        for (name, m) in [("random", &random), ("z-order", &sorted)] {
            for be in [Backend::FaerLlt, Backend::NalgebraCholesky, Backend::JacobiCg] {
                // The natural-order Cholesky on a random numbering is the 391 s at 17k.
                if be == Backend::NalgebraCholesky && name == "random" && n > 4_000 {
                    continue;
                }
                g.bench_with_input(BenchmarkId::new(format!("{be:?}_{name}"), n), &n, |b, _| b.iter(|| pipeline(m, be)));
                let (t, peak, (_, extra)) = measure(|| pipeline(m, be));
                let t = best_of(2, || measure(|| pipeline(m, be)).0).min(t);
                let what = if be == Backend::JacobiCg { "iterations" } else { "nnz(L)" };
                line += &format!(
                    " {be:?}/{name} {t:.4}s ({what} {}, peak {:.1} MB);",
                    extra.unwrap_or(0),
                    peak as f64 / 1e6
                );
            }
        }
        eprintln!("{line}");
    }
    g.finish();
}

criterion_group!(benches, bench_backends, bench_scale);
criterion_main!(benches);
