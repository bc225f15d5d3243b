//! One DEC Poisson solve at scale, timed by phase: Delaunay mesh of N uniform random points in
//! the unit square (in the random order they were drawn, and renumbered along a Z-order
//! curve), then Hodge stars, assembly, the solver's stages (nested-dissection order, symbolic analysis,
//! numeric Cholesky, solve, residual check), AMD's analysis beside it; the process's peak resident memory at the end.
//!
//!     cargo run --release --example dec_scale -- 1000000 [SEED]
//!
//! `HOTMESH_DEC_EXPORT=DIR` also writes the random-order system as `DIR/poisson_N.mtx` and
//! `DIR/poisson_N_rhs.txt`, for `scripts/cholmod_compare.sh`.
//!
//! The criterion bench (`crates/hotmesh-bench/benches/dec.rs`) runs the same pipeline at 10k and 100k; at 1M a
//! single run is what a 2-core machine can afford.

#[path = "../crates/hotmesh-bench/benches/support/dec_pipeline.rs"]
mod dec_pipeline;

use hotmesh::dec::{random_square, spatially_sorted, Backend};
use std::time::Instant;

fn peak_rss_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(1_000_000);
    let seed: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(13);
    let t = Instant::now();
    let random = random_square(n, seed);
    let sorted = spatially_sorted(&random);
    println!("n={n} seed={seed}: meshes built in {:.2}s ({} vertices)", t.elapsed().as_secs_f64(), random.n_vertices());
    for (name, m) in [("random order", &random), ("Z-order", &sorted)] {
        let t = Instant::now();
        let (residual, fill) = dec_pipeline::pipeline(m, Backend::FaerLlt);
        let total = t.elapsed().as_secs_f64();
        println!("{name}: stars+assembly+solve+residual {total:.3}s, nnz(L) {}, residual {residual:.1e}", fill.unwrap_or(0));
        println!("{name}: {}", dec_pipeline::phases(m));
        let sys = dec_pipeline::system(m, &hotmesh::dec::hodge_stars::<f64>(m).unwrap());
        println!("{name}: {}", dec_pipeline::orderings(&sys, 2));
        // The matrix and right-hand side for scripts/cholmod_compare.sh.
        if let (Ok(dir), "random order") = (std::env::var("HOTMESH_DEC_EXPORT"), name) {
            std::fs::create_dir_all(&dir).unwrap();
            let mut w = std::io::BufWriter::new(std::fs::File::create(format!("{dir}/poisson_{n}.mtx")).unwrap());
            sys.matrix.write_matrix_market(&mut w).unwrap();
            let rhs: String = sys.rhs.iter().map(|v| format!("{v:e}\n")).collect();
            std::fs::write(format!("{dir}/poisson_{n}_rhs.txt"), rhs).unwrap();
            println!("wrote {dir}/poisson_{n}.mtx and its right-hand side");
        }
    }
    if let Some(mb) = peak_rss_mb() {
        println!("peak resident memory of the whole process (both meshes included): {mb:.0} MB");
    }
}
