//! DEC (SPEC §7): Hodge stars, Laplacian, Dirichlet Poisson solve, convergence, and the
//! [M] §8 Q4 study.

use hotmesh::dec::{
    apply_laplacian, convergence, d0, error_norms, hodge_stars, laplacian,
    solve_dirichlet, solve_manufactured, unit_square_mesh, DecError, Manufactured, SolverMethod,
};
use hotmesh::mesh::LabeledMesh;
use hotmesh::scalar::{Exact, Mpfr256, Scalar};
use hotmesh::testmeshes::{delaunay, random_points};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

fn total_area(m: &LabeledMesh) -> f64 {
    m.topology
        .triangle_ids()
        .map(|t| m.doubled_signed_area(t).abs() / 2.0)
        .sum()
}

/// Delaunay of seeded random points with the four corners added, so the domain is the square.
fn square_delaunay(seed: u64, n: usize) -> LabeledMesh {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut pts = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    pts.extend(random_points(&mut rng, n));
    delaunay(&pts, None).unwrap()
}

fn seeded_weights(seed: u64, n: usize, scale: f64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xDEC);
    (0..n).map(|_| rng.random_range(0.0..scale)).collect()
}

#[test]
fn reference_triangle_stars() {
    // Unit right triangle, exactly: ⋆0 sums to the area 1/2, ⋆2 = 2, ⋆1 = cot/2.
    let m = hotmesh::testmeshes::unit_right_triangle();
    let s = hodge_stars::<Exact>(&m).unwrap();
    let sum = s.star0.iter().cloned().fold(Exact::zero(), |a, b| a + b);
    assert_eq!(sum, Exact::from_f64(0.5));
    assert_eq!(s.star2[0], Exact::from_f64(2.0));
    // Right angle at (0,0): the hypotenuse has cot(90°)/2 = 0, each leg cot(45°)/2 = 1/2.
    for (e, [i, j]) in m.topology.edges().iter().enumerate() {
        let hyp = i.index() != 0 && j.index() != 0;
        assert_eq!(s.star1[e], Exact::from_f64(if hyp { 0.0 } else { 0.5 }), "edge {e}");
    }
}

#[test]
fn star0_sums_to_area_exactly_unweighted_and_weighted() {
    for seed in 0..5u64 {
        let m = square_delaunay(seed, 40);
        let exact_area = m
            .topology
            .triangle_ids()
            .map(|t| {
                let [a, b, c] = m.topology.triangle(t).map(|v| m.point(v));
                let q = |x: f64| Exact::from_f64(x);
                ((q(b[0]) - q(a[0])) * (q(c[1]) - q(a[1])) - (q(b[1]) - q(a[1])) * (q(c[0]) - q(a[0])))
                    .abs_value()
                    / q(2.0)
            })
            .fold(Exact::zero(), |a, b| a + b);
        let s = hodge_stars::<Exact>(&m).unwrap();
        let sum = s.star0.iter().cloned().fold(Exact::zero(), |a, b| a + b);
        assert_eq!(sum, exact_area, "seed {seed}: unweighted ⋆0 tiles exactly");
        let f = hodge_stars::<f64>(&m).unwrap();
        assert!((f.star0.iter().sum::<f64>() - 1.0).abs() < 1e-12);

        // Weighted (uniform in [0, 0.002), about 0.1 squared spacings; the mesh is then not the
        // regular triangulation in general):
        // the signed cells still tile, exactly.
        let mut mw = m.clone();
        mw.labels.weights = seeded_weights(seed + 100, m.n_vertices(), 0.002);
        let sw = hodge_stars::<Exact>(&mw).unwrap();
        let sum = sw.star0.iter().cloned().fold(Exact::zero(), |a, b| a + b);
        assert_eq!(sum, exact_area, "seed {seed}: weighted ⋆0 tiles exactly");
        let bd = m.topology.boundary_vertex_mask();
        let neg = |st: &[Exact]| {
            let v: Vec<usize> = (0..st.len()).filter(|&v| st[v].sign().is_lt()).collect();
            let on_boundary = v.iter().filter(|&&v| bd[v]).count();
            (v.len(), on_boundary)
        };
        println!(
            "seed {seed}: (⋆0 < 0, of which on the boundary): unweighted {:?}, weighted {:?}; sums exact",
            neg(&s.star0),
            neg(&sw.star0)
        );
        assert!((total_area(&mw) - 1.0).abs() < 1e-12);
    }
}

#[test]
fn star0_sum_in_mpfr_matches() {
    let m = square_delaunay(7, 30);
    let s = hodge_stars::<Mpfr256>(&m).unwrap();
    let sum = s.star0.iter().cloned().fold(Mpfr256::zero(), |a, b| a + b);
    assert!((sum.to_f64() - 1.0).abs() < 1e-15);
}

#[test]
fn star1_is_the_cotan_formula_with_zero_weights() {
    let m = square_delaunay(3, 60);
    let s = hodge_stars::<f64>(&m).unwrap();
    let topo = &m.topology;
    let cot = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        // cotangent of the angle at c in triangle (a, b, c)
        let (u, v) = ([a[0] - c[0], a[1] - c[1]], [b[0] - c[0], b[1] - c[1]]);
        (u[0] * v[0] + u[1] * v[1]) / (u[0] * v[1] - u[1] * v[0]).abs()
    };
    for e in topo.edge_ids() {
        let [i, j] = topo.edge(e).map(|v| m.point(v));
        let mut expect = 0.0;
        for side in topo.edge_sides(e).into_iter().flatten() {
            let k = topo.triangle(side.triangle)[side.opposite as usize];
            expect += cot(i, j, m.point(k)) / 2.0;
        }
        assert!((s.star1[e.index()] - expect).abs() < 1e-10 * (1.0 + expect.abs()), "edge {e:?}");
    }
}

#[test]
fn laplacian_kills_constants_and_reproduces_linear_functions() {
    for (seed, weighted) in [(1u64, false), (2, false), (3, true), (4, true)] {
        let mut m = square_delaunay(seed, 50);
        if weighted {
            m.labels.weights = seeded_weights(seed, m.n_vertices(), 0.003);
        }
        let s = hodge_stars::<f64>(&m).unwrap();
        let topo = &m.topology;
        let bd = topo.boundary_vertex_mask();
        let ones = vec![1.0; m.n_vertices()];
        let lap = laplacian(topo, &s.star1);
        // L = d0ᵀ ⋆1 d0, and the matrix agrees with the matrix-free form.
        let d = d0(topo);
        let lin: Vec<f64> = m.labels.points.iter().map(|p| 0.3 + 2.0 * p[0] - 1.5 * p[1]).collect();
        let l_lin = apply_laplacian(topo, &s.star1, &lin);
        let l_one = apply_laplacian(topo, &s.star1, &ones);
        let dense = nalgebra::DMatrix::from(&lap);
        let dl = nalgebra::DMatrix::from(&d);
        let star1 = nalgebra::DMatrix::from_diagonal(&nalgebra::DVector::from_vec(s.star1.clone()));
        let composed = dl.transpose() * star1 * &dl;
        assert!((&composed - &dense).amax() < 1e-12);
        let l_lin_mat = &dense * nalgebra::DVector::from_vec(lin.clone());
        for v in 0..m.n_vertices() {
            assert!(l_one[v].abs() < 1e-12);
            assert!((l_lin_mat[v] - l_lin[v]).abs() < 1e-10);
            if !bd[v] {
                assert!(l_lin[v].abs() < 1e-11, "seed {seed} weighted {weighted}: (L x)_{v} = {}", l_lin[v]);
            }
        }
    }
}

#[test]
fn solver_recovers_a_discrete_solution() {
    let m = square_delaunay(11, 200);
    let s = hodge_stars::<f64>(&m).unwrap();
    let topo = &m.topology;
    let bd = topo.boundary_vertex_mask();
    // Pick u*, set f = (L u*)/⋆0 inside, g = u* on the boundary: the solve must give u* back.
    let ustar: Vec<f64> = m.labels.points.iter().map(|p| (3.0 * p[0]).cos() + p[1] * p[1] * p[0]).collect();
    let lu = apply_laplacian(topo, &s.star1, &ustar);
    let f: Vec<f64> = (0..m.n_vertices()).map(|v| if bd[v] { 0.0 } else { lu[v] / s.star0[v] }).collect();
    let sol = solve_dirichlet(&m, &s, &f, &ustar).unwrap();
    assert_eq!(sol.method, SolverMethod::Cholesky);
    assert!(sol.residual < 1e-10, "residual {}", sol.residual);
    let err = sol.u.iter().zip(&ustar).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    println!("discrete recovery: residual {:e}, max error {:e}", sol.residual, err);
    assert!(err < 1e-10);
}

#[test]
fn quadratic_is_exact_on_unweighted_delaunay() {
    let m = square_delaunay(5, 120);
    let s = hodge_stars::<f64>(&m).unwrap();
    let sol = solve_manufactured(&m, &s, Manufactured::Quadratic).unwrap();
    let e = error_norms(&m, &s, &sol.u, Manufactured::Quadratic);
    println!("x²+y² on Delaunay: {e:?}");
    assert!(e.max < 1e-11);
}

#[test]
fn convergence_order_is_two_on_jittered_grids() {
    for problem in [Manufactured::SinSin, Manufactured::Harmonic] {
        let r = convergence(&[8, 16, 32, 64], 0.1, 42, problem).unwrap();
        for row in &r.rows {
            println!(
                "{problem:?} n={:>3} verts={:>5} l2={:.3e} max={:.3e}",
                row.n, row.n_vertices, row.norms.l2.unwrap(), row.norms.max
            );
        }
        println!("{problem:?} order l2 {:.3}, max {:.3}", r.order_l2, r.order_max);
        assert!(r.order_l2 > 1.7 && r.order_max > 1.7, "{r:?}");
    }
}

#[test]
fn negative_star1_is_detected_not_hidden() {
    // A jittered grid with its fixed diagonals is not Delaunay: some ⋆1 < 0.
    let mut m = hotmesh::testmeshes::jittered_grid(9, 12, 12, 0.3, 0.0);
    for p in m.labels.points.iter_mut() {
        p[0] /= 12.0;
        p[1] /= 12.0;
    }
    m.normalize_orientation().unwrap();
    let s = hodge_stars::<f64>(&m).unwrap();
    let neg = s.nonpositive_star1().len();
    assert!(neg > 0);
    match solve_manufactured(&m, &s, Manufactured::SinSin) {
        Ok(sol) => {
            println!("non-Delaunay: {neg} ⋆1 ≤ 0, solved by {:?}, residual {:e}", sol.method, sol.residual);
            assert_eq!(sol.nonpositive_star1, neg);
            assert!(sol.residual < 1e-10);
        }
        Err(e) => {
            println!("non-Delaunay: {e}");
            assert!(matches!(e, DecError::NotPositiveDefinite { .. }));
        }
    }
    let _ = unit_square_mesh(4, 0.0, 0);
}

#[test]
fn indefinite_laplacian_is_a_typed_error() {
    // The square with its center: a center weight of -1 hides the center (its power cell is
    // empty), every spoke gets ⋆1 < 0, and the one-unknown system is negative.
    let pts = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
    let tris = [[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]];
    let m = LabeledMesh::from_arrays(&pts, Some(&[0.0, 0.0, 0.0, 0.0, -1.0]), &tris).unwrap();
    let s = hodge_stars::<f64>(&m).unwrap();
    assert_eq!(s.nonpositive_star1().len(), 4);
    let e = solve_manufactured(&m, &s, Manufactured::SinSin).unwrap_err();
    println!("{e}");
    assert!(matches!(e, DecError::NotPositiveDefinite { nonpositive_star1: 4, .. }));
}

#[test]
fn q4_study_runs_and_is_finite() {
    let start = std::time::Instant::now();
    let report = hotmesh::study::run_q4_study(&hotmesh::study::Q4Options::default());
    println!("{}", report.to_markdown());
    println!("Q4 study: {:.1} s", start.elapsed().as_secs_f64());
    assert_eq!(report.rows.len(), 12);
    for r in &report.rows {
        assert!(r.error.is_none(), "{r:?}");
        assert!(r.hot1.is_finite() && r.hotbar1.is_finite(), "{r:?}");
        assert!(r.norms.l2_abs.is_finite() && r.norms.max.is_finite(), "{r:?}");
    }
    serde_json::to_string(&report).unwrap();
}

/// Issue 27: `dec`'s counts of ⋆ ≤ 0 are decided with certainty. A square's diagonal has ⋆1 = 0
/// exactly (its two circumcenters coincide), whatever f64 computes for it; over many scalings
/// of the square the summary counts the diagonal every time, and its sums carry bounds that
/// contain the exact area.
#[test]
fn star_signs_in_the_summary_are_exact() {
    use hotmesh::dec::{hodge_stars, StarSummary};
    use hotmesh::mesh::LabeledMesh;
    let mut f64_wrong = 0;
    for k in 1..40 {
        let s = 0.37 * k as f64 + 0.01;
        let pts = [[0.0, 0.0], [s, 0.0], [s, s], [0.0, s]];
        // Rotated by a non-trivial angle, so the coordinates round.
        let (c, sn) = (0.6f64, 0.8f64);
        let pts: Vec<[f64; 2]> = pts.iter().map(|p| [c * p[0] - sn * p[1] + 0.1, sn * p[0] + c * p[1] + 0.3]).collect();
        let m = LabeledMesh::from_arrays(&pts, None, &[[0, 1, 2], [0, 2, 3]]).unwrap();
        let exact = hodge_stars::<hotmesh::scalar::Exact>(&m).unwrap();
        let stars = hodge_stars::<f64>(&m).unwrap();
        let summary = StarSummary::new(&m, &stars);
        for e in 0..m.topology.n_edges() {
            let exactly = exact.star1[e].sign() != std::cmp::Ordering::Greater;
            assert_eq!(summary.nonpositive_star1.contains(&e), exactly, "scale {s}: edge {e}");
            f64_wrong += ((stars.star1[e] <= 0.0) != exactly) as usize;
        }
        let area = hotmesh::scalar::Exact::from_f64(0.0); // the exact doubled areas, summed
        let area = (0..2).fold(area, |acc, t| {
            let [a, b, c] = m.topology.triangle(hotmesh::mesh::TriangleId::new(t)).map(|v| m.point(v).map(hotmesh::scalar::Exact::from_f64));
            acc + ((b[0].clone() - a[0].clone()) * (c[1].clone() - a[1].clone()) - (b[1].clone() - a[1].clone()) * (c[0].clone() - a[0].clone())).abs_value() / hotmesh::scalar::Exact::from_f64(2.0)
        });
        let err = (hotmesh::scalar::Exact::from_f64(summary.mesh_area) - area).abs_value().to_f64();
        assert!(err <= summary.mesh_area_bound, "scale {s}: area error {err:e} > bound {:e}", summary.mesh_area_bound);
    }
    println!("f64 alone got the diagonal's sign wrong at {f64_wrong} of 39 scales");
}
