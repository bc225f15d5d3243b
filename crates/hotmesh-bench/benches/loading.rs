//! Loading a mesh file against the energy pass the file is loaded for: JSON, Gmsh 4.1 binary
//! and Gmsh ASCII at 100k and 1M triangles, each through `hotmesh::io::load` (reading,
//! validation, topology, orientation: everything before a command's kernel), and the f64
//! energy pass with its rigorous bound that `hotmesh energy` runs after it.
//!
//! Run: `cargo bench -p hotmesh-bench --bench loading`. The closing summary prints each
//! format's load time over the energy pass (the goal is `energy` end to end at most
//! 3× loading plus pass) and each format against JSON, from the same run's estimates. The
//! rayon pool is set to one thread, since the loading goals are on one core.

use criterion::{criterion_group, BenchmarkId, Criterion, Throughput};
use hotmesh::energy::{evaluate, EnergySpec, Precision, Star};
use hotmesh::io::{load, save, write_msh41_binary, LoadOptions};
use hotmesh::testmeshes::jittered_grid;
use std::hint::black_box;
use std::path::PathBuf;

const FORMATS: [&str; 3] = ["json", "msh_binary", "msh_ascii"];

/// The mesh of `side` written in each format, in a temporary folder.
fn files(side: usize) -> (hotmesh::mesh::LabeledMesh, Vec<(&'static str, PathBuf)>) {
    let mesh = jittered_grid(1, side, side, 0.25, 0.01);
    let dir = std::env::temp_dir().join(format!("hotmesh-bench-loading-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let paths = FORMATS
        .iter()
        .map(|&f| {
            let path = dir.join(format!("{f}-{side}.{}", if f == "json" { "json" } else { "msh" }));
            match f {
                "msh_binary" => write_msh41_binary(&path, &mesh, &[]),
                _ => save(&path, &mesh, &[]),
            }
            .expect("the mesh is written");
            (f, path)
        })
        .collect();
    (mesh, paths)
}

fn loading(c: &mut Criterion) {
    let mut g = c.benchmark_group("loading");
    g.sample_size(10).warm_up_time(std::time::Duration::from_millis(500));
    let options = LoadOptions::default();
    for side in [224usize, 708] {
        // 2·side² triangles: 100k, 1M.
        let (mesh, paths) = files(side);
        let n = mesh.n_triangles();
        g.throughput(Throughput::Elements(n as u64));
        for (format, path) in &paths {
            let loaded = load(path, &options).expect("the file loads");
            assert_eq!(loaded.mesh.topology.triangles(), mesh.topology.triangles(), "{format} reads back the mesh written");
            g.bench_with_input(BenchmarkId::new(*format, n), path, |b, p| b.iter(|| load(black_box(p), &options).unwrap()));
        }
        let spec = EnergySpec::formula(Star::Star1);
        g.bench_with_input(BenchmarkId::new("energy_pass", n), &mesh, |b, m| b.iter(|| evaluate(black_box(m), &spec, Precision::F64).unwrap()));
        for (_, path) in paths {
            let _ = std::fs::remove_file(path);
        }
    }
    g.finish();
}

#[path = "support/ratios.rs"]
mod ratios;

criterion_group!(benches, loading);

fn main() {
    let _ = rayon::ThreadPoolBuilder::new().num_threads(1).build_global();
    benches();
    Criterion::default().configure_from_args().final_summary();
    let times = ratios::mean_times("loading");
    let mut pairs = Vec::new();
    for n in [100_352, 1_002_528] {
        for f in FORMATS {
            pairs.push((format!("loading/{f}/{n}"), format!("loading/energy_pass/{n}")));
        }
        for f in &FORMATS[1..] {
            pairs.push((format!("loading/{f}/{n}"), format!("loading/json/{n}")));
        }
    }
    ratios::print_ratios("loading over the energy pass, and each format over JSON (this run)", &times, &pairs);
}
