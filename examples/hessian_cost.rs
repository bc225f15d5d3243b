//! Where the Hessian's time goes at 100k triangles: the whole of `grad::hessian` (fresh, and with
//! its workspace kept, as in a Newton iteration), the sparsity
//! pattern alone, and the pattern with values from stored local blocks, against one energy
//! evaluation; min over repeated runs (the machine is noisy).
//!
//! Run: `cargo run --release --example hessian_cost [-- SIDE]` (2·SIDE² triangles; 224 by default).

use hotmesh::energy::{energy_par, EnergySpec, Star};
use hotmesh::grad::{hessian, hessian_with, CsrMatrix, HessianWorkspace};

#[path = "../crates/hotmesh-bench/benches/support/best_of.rs"]
mod best_of;
use best_of::best_of as min_time;

fn main() {
    let side: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(224);
    let mesh = hotmesh::testmeshes::jittered_grid(3, side, side, 0.25, 0.01);
    let spec = EnergySpec::formula(Star::Star1);
    let tris = mesh.topology.triangles();
    let blocks: Vec<[[f64; 9]; 9]> = (0..tris.len()).map(|t| std::array::from_fn(|i| std::array::from_fn(|j| (t + i + j) as f64))).collect();
    let reps = 15;
    let energy = min_time(reps, || {
        std::hint::black_box(energy_par::<f64>(&mesh, &spec).unwrap());
    });
    let whole = min_time(reps, || drop(hessian(&mesh, &spec).unwrap()));
    let mut workspace = HessianWorkspace::default();
    let reused = min_time(reps, || drop(hessian_with(&mut workspace, &mesh, &spec).unwrap()));
    let pattern = min_time(reps, || drop(CsrMatrix::vertex_pattern(mesh.n_vertices(), tris)));
    let assembled = min_time(reps, || drop(CsrMatrix::from_triangle_blocks(mesh.n_vertices(), tris, |t| &blocks[t])));
    let two_passes = min_time(reps, || {
        let mut h = CsrMatrix::vertex_pattern(mesh.n_vertices(), tris);
        h.add_triangle_blocks(tris, |t| &blocks[t]);
        drop(h)
    });
    println!("{} triangles: energy {:.3} ms", tris.len(), energy * 1e3);
    for (what, t) in [("hessian", whole), ("hessian_with, its workspace reused", reused), ("pattern only", pattern), ("pattern + values from stored blocks", assembled), ("pattern, then add_triangle_blocks", two_passes)] {
        println!("  {what:40} {:8.3} ms  {:6.1} × energy", t * 1e3, t / energy);
    }
}
