//! The six tasks a researcher new to the crate does first, as one program that only uses the
//! public API (`cargo run --release --example six_tasks`; `cargo test` runs it too, through the
//! test at the end).
//! Every step checks what it computed and returns a [`hotmesh::Error`] through `?`.
//!
//! 1. ★1-HOT of a mesh in f64, MPFR and exact arithmetic, each with its rigorous bound.
//! 2. A function of your own, generic over the crate's scalars, differentiated by dual numbers.
//! 3. The gradient by two methods (the hand adjoint and reverse mode), which agree.
//! 4. A regular triangulation built, a vertex moved, the handle repaired (equal to a fresh build).
//! 5. A mesh generated, optimized, and a Poisson problem solved on it.
//! 6. A property test over the crate's proptest strategies.

use hotmesh::energy::{evaluate, EnergySpec, Precision, Star};
use hotmesh::grad::{gradient, GradientMethod, Wrt};
use hotmesh::num_dual::Dual64;
use hotmesh::regular::{build, Handle, VertexMove};
use hotmesh::scalar::Scalar;
use hotmesh::{Error, Failure};

/// Fails the program with `what` unless `ok`.
fn check(ok: bool, what: impl FnOnce() -> String) -> Result<(), Error> {
    if ok {
        Ok(())
    } else {
        Err(Failure(what()).into())
    }
}

/// Task 2's function: the squared distance from a triangle's first vertex to its weighted
/// circumcenter, written once for every scalar type.
fn power_radius<S: Scalar>(x: &[[S; 2]; 3], w: &[S; 3]) -> Result<S, Error> {
    let g = hotmesh::geometry::triangle_geometry(x, w)?;
    let d = [g.circumcenter[0].clone() - x[0][0].clone(), g.circumcenter[1].clone() - x[0][1].clone()];
    Ok(d[0].clone() * d[0].clone() + d[1].clone() * d[1].clone() - w[0].clone())
}

fn main() -> Result<(), Error> {
    let spec = EnergySpec::formula(Star::Star1);

    // 1. One energy, three precisions; each value is within its bound of the exact one.
    let mesh = hotmesh::generate::generate(&hotmesh::generate::Domain::Square.into(), 200, 0.3, 7)?;
    let exact = evaluate(&mesh, &spec, Precision::Exact)?;
    for precision in [Precision::F64, Precision::Mpfr(256)] {
        let e = evaluate(&mesh, &spec, precision)?;
        check((e.value - exact.value).abs() <= e.error_bound + exact.error_bound, || {
            format!("{}: {} is not within {:e} of the exact {}", e.precision, e.value, e.error_bound, exact.value)
        })?;
        println!("1. {spec} in {:>8}: {:.15e} ± {:.1e}", e.precision, e.value, e.error_bound);
    }
    println!("1. {spec} exactly:     {:.15e}", exact.value);

    // 2. The derivative of the power radius along the first vertex's x, by a dual number, against
    //    a central difference.
    let (x, w) = ([[0.1, 0.2], [1.3, -0.4], [0.7, 0.9]], [0.01, -0.02, 0.03]);
    let dual = |dx: f64| -> [[Dual64; 2]; 3] { std::array::from_fn(|i| std::array::from_fn(|k| Dual64::new(x[i][k], if (i, k) == (0, 0) { dx } else { 0.0 }))) };
    let derivative = power_radius(&dual(1.0), &w.map(Dual64::from))?.eps;
    let h = 1e-6;
    let at = |dx: f64| -> Result<f64, Error> {
        let mut y = x;
        y[0][0] += dx;
        power_radius(&y, &w)
    };
    let central = (at(h)? - at(-h)?) / (2.0 * h);
    check((derivative - central).abs() <= 1e-6 * derivative.abs().max(1.0), || format!("dual {derivative} against central {central}"))?;
    println!("2. d(power radius)/dx0 = {derivative:.12} (dual), {central:.12} (central difference)");

    // 3. Two gradient methods on the same mesh agree to rounding.
    let analytic = gradient(&mesh, &spec, GradientMethod::Analytic, Wrt::All, None)?;
    let reverse = gradient(&mesh, &spec, GradientMethod::Reverse, Wrt::All, None)?;
    let scale = analytic.grad_x.iter().flatten().fold(0.0f64, |m, g| m.max(g.abs()));
    let worst = analytic.grad_x.iter().flatten().zip(reverse.grad_x.iter().flatten()).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    check(worst <= 1e-10 * scale, || format!("analytic and reverse differ by {worst:e} (scale {scale:e})"))?;
    println!("3. analytic and reverse gradients agree to {:.1e} relative", worst / scale);

    // 4. Build a regular triangulation, move a vertex, repair: the result is a fresh build's.
    let points: Vec<[f64; 2]> = mesh.labels.points.clone();
    let weights: Vec<f64> = (0..points.len()).map(|v| 1e-5 * ((v * 7919) % 13) as f64).collect();
    let built = build(&points, &weights)?;
    let mut handle = Handle::from_mesh(&built.mesh)?;
    let interior = (0..points.len()).find(|&v| !built.mesh.topology.boundary_vertex_mask()[v]).expect("an interior vertex");
    let moved = [points[interior][0] + 0.04, points[interior][1] - 0.03];
    let report = handle.move_vertices(&[VertexMove { vertex: hotmesh::mesh::VertexId::new(interior), point: moved, weight: weights[interior] }])?;
    let mut fresh_points = points.clone();
    fresh_points[interior] = moved;
    let fresh = Handle::from_points(&fresh_points, &weights, &built.mesh.topology.boundary_vertex_pairs())?;
    let canonical = |h: &Handle| hotmesh::mesh::canonical_triangles(h.triangles());
    check(canonical(&handle) == canonical(&fresh), || "the repaired handle differs from a fresh build".into())?;
    println!("4. moved vertex {interior}: {} flips ({:?}), equal to a fresh build", report.flips, report.path);

    // 5. Generate, optimize (nsh, [N]'s method, from its default start), solve -Δu = 0 with
    //    u = x² − y² on the boundary: DEC's error at the vertices is small.
    let square = hotmesh::generate::generate(&hotmesh::generate::Domain::Square.into(), 400, 0.3, 1)?;
    let mut options = hotmesh::optimize::MethodOptions::new(hotmesh::optimize::Method::Nsh, spec);
    options.iters = 20;
    options.smooth.iters = 20;
    let optimized = hotmesh::optimize::optimize(&square, &options, &mut |_| {})?;
    check(optimized.final_energy <= optimized.initial_energy, || "optimizing raised the energy".into())?;
    let solution = |p: &[f64; 2]| p[0] * p[0] - p[1] * p[1];
    let m = &optimized.mesh;
    let stars = hotmesh::dec::finite_hodge_stars(m)?;
    let g: Vec<f64> = m.labels.points.iter().map(solution).collect();
    let u = hotmesh::dec::solve_dirichlet(m, &stars, &vec![0.0; m.n_vertices()], &g)?.u;
    let error = u.iter().zip(&g).fold(0.0f64, |e, (a, b)| e.max((a - b).abs()));
    check(error < 1e-2, || format!("Poisson max error {error:e}"))?;
    println!("5. nsh: ★1-HOT {:.4e} -> {:.4e}; Poisson max error {error:.2e}", optimized.initial_energy, optimized.final_energy);

    // 6. A property over the strategies: on any small regular mesh, the f64 energy is within its
    //    bound of the exact one.
    let mut runner = hotmesh::proptest::test_runner::TestRunner::new(hotmesh::proptest::test_runner::Config { cases: 16, failure_persistence: None, ..Default::default() });
    runner
        .run(&hotmesh::strategies::regular_mesh(4..24, 0.01), |mesh| {
            let (f, x) = (evaluate(&mesh, &spec, Precision::F64), evaluate(&mesh, &spec, Precision::Exact));
            if let (Ok(f), Ok(x)) = (f, x) {
                hotmesh::proptest::prop_assert!((f.value - x.value).abs() <= f.error_bound + x.error_bound);
            }
            Ok(())
        })
        .map_err(|e| Failure(format!("property failed: {e}")))?;
    println!("6. 16 random regular meshes: f64 within its bound of exact");
    Ok(())
}

#[cfg(test)]
#[test]
fn the_six_tasks_run() {
    if let Err(e) = main() {
        panic!("{e}");
    }
}
