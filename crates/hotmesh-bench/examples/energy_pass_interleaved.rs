//! The kernel and `hotmesh energy`'s pass timed in alternation, for comparing two builds on a
//! shared machine: `scripts/compare_energy_pass.sh` builds two revisions and runs this from each
//! in turn. The criterion bench (`cargo bench -p hotmesh-bench --bench energy -- energy_bounded`)
//! gives the figures to report; this gives a fair A/B when the machine's speed drifts for minutes
//! at a time, which on a 2-core VM it does: the minimum over many short passes, each pass of the
//! kernel beside one of the pass with its bound, in the same process.
//!
//! `energy_pass_interleaved ROUNDS [parallel]`: on the energy bench's 100,352-triangle jittered
//! grid, ROUNDS times one pass of `totals_with::<f64>` (the bare kernel) and one of
//! `evaluate_with` at f64 without per-triangle parts; prints the minimum, 10th percentile and
//! median of each in ms, and their ratios. With `parallel` the kernel runs on rayon's pool too
//! (`evaluate_with` always does; set `RAYON_NUM_THREADS`). ★1-HOT, [H]'s signed formula.

use hotmesh::energy::{evaluate_with, totals_with, EnergySpec, Parts, Precision, Star};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (rounds, parallel) = match args.as_slice() {
        [_, rounds] => (rounds.parse::<usize>().ok(), false),
        [_, rounds, p] if p == "parallel" => (rounds.parse::<usize>().ok(), true),
        _ => (None, false),
    };
    let Some(rounds) = rounds.filter(|&r| r > 0) else {
        eprintln!("usage: energy_pass_interleaved ROUNDS [parallel]   (ROUNDS: a whole number above 0)");
        std::process::exit(2);
    };
    let mesh = hotmesh::testmeshes::jittered_grid(3, 224, 224, 0.25, 0.01);
    let spec = EnergySpec::formula(Star::Star1);
    let (mut kernel, mut evaluate) = (Vec::with_capacity(rounds), Vec::with_capacity(rounds));
    let ms = |start: Instant| start.elapsed().as_secs_f64() * 1e3;
    for _ in 0..rounds {
        let start = Instant::now();
        std::hint::black_box(totals_with::<f64, _>(&mesh.topology, &mesh.labels, std::slice::from_ref(&spec), parallel).unwrap());
        kernel.push(ms(start));
        let start = Instant::now();
        std::hint::black_box(evaluate_with(&mesh, &spec, Precision::F64, Parts::Total).unwrap());
        evaluate.push(ms(start));
    }
    let quantiles = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        [0.0, 0.1, 0.5].map(|q| v[((v.len() - 1) as f64 * q) as usize])
    };
    let (k, e) = (quantiles(kernel), quantiles(evaluate));
    println!("triangles {}  rounds {rounds}  kernel {}", mesh.n_triangles(), if parallel { "parallel" } else { "single" });
    println!("              min     p10  median");
    println!("kernel    {:7.3} {:7.3} {:7.3}", k[0], k[1], k[2]);
    println!("evaluate  {:7.3} {:7.3} {:7.3}", e[0], e[1], e[2]);
    println!("ratio     {:7.3} {:7.3} {:7.3}", e[0] / k[0], e[1] / k[1], e[2] / k[2]);
}
