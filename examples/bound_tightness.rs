//! How tight the f64 error bounds are: on meshes of 6 to 10⁶ triangles, the error actually made
//! by f64 (against MPFR-256, whose own bound is below 1e-60 relative), the static filter's
//! bound, the running bound, what `evaluate` reports (the tighter of the two where it computes
//! both), and their ratios. `cargo run --release --example
//! bound_tightness [MAX_TRIANGLES]` prints the table the notes quote.

use hotmesh::energy::{Bounded, EnergySpec, Parts, Precision, Rounding, Star};
use hotmesh::generate::{generate, Domain};
use hotmesh::mesh::LabeledMesh;
use hotmesh::scalar::{Mpfr256, Scalar};

fn row(name: &str, mesh: &LabeledMesh, spec: &EnergySpec) -> Result<(), hotmesh::Error> {
    let reference: Bounded<Mpfr256> = hotmesh::energy::energy(mesh, spec)?;
    let truth = reference.value.to_f64();
    let running: Bounded<f64> = hotmesh::energy::energy(mesh, spec)?;
    let fast = <f64 as Rounding>::bounded_parts(mesh, spec, false)?;
    let error = (running.value - truth).abs().max((fast.total.value - truth).abs());
    // What `evaluate` (and so the CLI's `energy` and its `condition`) reports.
    let reported = hotmesh::energy::evaluate_with(mesh, spec, Precision::F64, Parts::Total)?.error_bound;
    let (r, s) = (running.f64_error_bound(), fast.total.f64_error_bound());
    let rel = |x: f64| x / truth.abs();
    println!(
        "| {name} | {} | {:.2e} | {:.2e} | {:.2e} | {:.1} | {:.2} | {:.1} |",
        mesh.n_triangles(),
        rel(error),
        rel(r),
        rel(s),
        s / r,
        reported / r,
        if error > 0.0 { r / error } else { f64::INFINITY },
    );
    Ok(())
}

fn main() -> Result<(), hotmesh::Error> {
    let max: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(1_000_000);
    let spec = EnergySpec::formula(Star::Star1);
    println!("| mesh | triangles | error (rel) | running bound (rel) | static bound (rel) | static / running | evaluate / running | running / error |");
    println!("|---|---:|---:|---:|---:|---:|---:|---:|");
    row("Fig 5.1", &hotmesh::testmeshes::fig51(), &spec)?;
    for n in [100usize, 1_000, 10_000, 100_000, 500_000] {
        if 2 * n > max {
            break;
        }
        let square = generate(&Domain::Square.into(), n, 0.3, 1)?;
        row("square, jitter 0.3", &square, &spec)?;
        let weighted = hotmesh::testmeshes::random_delaunay(n as u64, n, 1e-2 / n as f64)?;
        row("random weighted", &weighted, &spec)?;
    }
    Ok(())
}
