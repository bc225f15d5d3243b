//! The energy pass in a form callgrind can count: `scripts/count_energy_pass.sh` runs it under
//! `valgrind --tool=callgrind` in each mode and prints instructions per triangle. Instruction
//! counts repeat for the same binary and input whatever else the machine is doing, so they compare
//! two versions where wall-clock benches on a shared 2-core machine cannot.
//!
//! `energy_pass_count MODE PASSES`: builds the energy bench's 100,352-triangle jittered grid,
//! then runs `PASSES` single-threaded passes of MODE: `setup` (none: the cost of the mesh, to
//! subtract), `kernel` (`totals_with::<f64>`, the bare f64 kernel) or `evaluate`
//! (`energy::evaluate_with` at f64 without per-triangle parts: `hotmesh energy`'s pass with its
//! bound). ★1-HOT, [H]'s signed formula.

use hotmesh::energy::{evaluate_with, totals_with, EnergySpec, Parts, Precision, Star};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (mode, passes) = match args.as_slice() {
        [_, mode, passes] => (mode.as_str(), passes.parse::<usize>().expect("PASSES: a whole number")),
        _ => {
            eprintln!("usage: energy_pass_count setup|kernel|evaluate PASSES");
            std::process::exit(2);
        }
    };
    let mesh = hotmesh::testmeshes::jittered_grid(3, 224, 224, 0.25, 0.01);
    let spec = EnergySpec::formula(Star::Star1);
    for _ in 0..passes {
        match mode {
            "setup" => {}
            "kernel" => {
                std::hint::black_box(totals_with::<f64, _>(&mesh.topology, &mesh.labels, std::slice::from_ref(&spec), false).unwrap());
            }
            "evaluate" => {
                std::hint::black_box(evaluate_with(&mesh, &spec, Precision::F64, Parts::Total).unwrap());
            }
            other => {
                eprintln!("unknown mode {other:?}: setup, kernel or evaluate");
                std::process::exit(2);
            }
        }
    }
    println!("triangles {}", mesh.n_triangles());
}
