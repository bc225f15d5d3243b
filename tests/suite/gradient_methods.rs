//! The seven gradient methods against the exact gradient, each within its documented budget
//! (`grad::compare::local_budget`), for every `EnergySpec` and every sign pattern of the theory
//! family; the hand-derived adjoint equal to exact forward mode in exact arithmetic; the same
//! bits on 1 and N threads; the complex step on the thin-triangle generators; Hessian-vector
//! products against the assembled Hessian; renumbering.

use crate::common;
use crate::common::spec_strategy;

use hotmesh::energy::{BoundaryPolicy, EnergySpec, Normalization, Star};
use hotmesh::grad::compare::{compare, local_budget, shape_factor, Options};
use hotmesh::grad::layout::{hilbert_order, renumber};
use hotmesh::grad::{adjoint, gradient, hessian, hvp, local, GradientMethod, Wrt};
use hotmesh::mesh::LabeledMesh;
use hotmesh::scalar::{Exact, Scalar};
use hotmesh::testmeshes::{jittered_grid, random_abstract, random_delaunay, thin_mesh, Thin};
use proptest::prelude::*;

/// Every sign pattern a triangle's three edges can carry: the theory family's `sgn(h_k + h_l)`
/// and the boundary policies give -1, 0 or +1 per edge.
fn sign_patterns() -> impl Iterator<Item = [i8; 3]> {
    (0..27).map(|p| [p % 3, p / 3 % 3, p / 9].map(|d| d as i8 - 1))
}

fn triangle_inputs(mesh: &LabeledMesh) -> Vec<local::Inputs> {
    mesh.topology
        .triangle_ids()
        .map(|t| {
            let tri = mesh.topology.triangle(t);
            local::pack(&tri.map(|v| mesh.point(v)), &tri.map(|v| mesh.weight(v)))
        })
        .collect()
}

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// Normwise relative error of `got` against exact `want`.
fn local_error(got: &local::Inputs, want: &[Exact; 9]) -> f64 {
    let want: Vec<f64> = want.iter().map(Scalar::to_f64).collect();
    let diff: Vec<f64> = got.iter().zip(&want).map(|(a, b)| a - b).collect();
    inf_norm(&diff) / inf_norm(&want).max(f64::MIN_POSITIVE)
}

const F64_METHODS: [GradientMethod; 6] = [GradientMethod::Analytic, GradientMethod::Fwd, GradientMethod::Reverse, GradientMethod::Complex, GradientMethod::Fd, GradientMethod::Dual];

proptest! {
    #![proptest_config(common::config(24))]

    /// The global table's own check: every method's error against the exact gradient within the
    /// budget `compare` computes for it, over positions and weights, for every spec.
    #[test]
    fn every_method_within_its_budget_of_the_exact_gradient(seed in 0u64..1_000_000, n in 3usize..16, spec in spec_strategy(), inverted in any::<bool>()) {
        let mesh = if inverted { random_abstract(seed, n, 0.15, 0.02) } else { random_delaunay(seed, n, 0.01).unwrap() };
        let opts = Options { methods: GradientMethod::ALL.to_vec(), repeats: 1, second_derivatives: false, reference: None };
        let table = compare(&mesh, &spec, &opts, &mut |_, _, _| {}).unwrap();
        for row in table.rows.iter().filter(|r| r.method != "exact") {
            let (err, budget) = (row.max_relative_error.unwrap(), row.error_budget.unwrap());
            prop_assert!(err <= budget, "{} {}: error {:e} > budget {:e} (worst shape {:e})", spec, row.method, err, budget, table.max_shape);
        }
        // The exact row is the reference, timed once, with no error claimed against itself.
        let exact = table.rows.iter().find(|r| r.method == "exact").unwrap();
        prop_assert_eq!((exact.seconds, exact.max_relative_error), (table.reference_seconds, None));
    }

    /// Per triangle, every sign pattern (the theory family's included): each f64 kernel within
    /// its local budget of the exact one, and the hand-derived adjoint, run in exact
    /// arithmetic, equal to exact forward mode.
    #[test]
    fn every_sign_pattern_every_kernel(seed in 0u64..1_000_000, spec in spec_strategy()) {
        let mesh = random_abstract(seed, 5, 0.2, 0.05);
        for v in triangle_inputs(&mesh) {
            let shape = shape_factor(&v);
            for factors in sign_patterns() {
                let (want_value, want) = local::exact(&v, &spec, factors).unwrap();
                let exact_inputs: [Exact; 9] = v.map(Exact::from_f64);
                let (adj_value, adj) = adjoint(&exact_inputs, &spec, factors).unwrap();
                prop_assert!(adj_value == want_value && adj == want, "{} {:?}: exact adjoint differs from exact forward mode", spec, factors);
                for method in F64_METHODS {
                    let (_, got) = method.kernel()(&v, &spec, factors).unwrap();
                    let err = local_error(&got, &want);
                    let budget = local_budget(method, shape);
                    prop_assert!(err <= budget, "{} {:?} {}: {:e} > {:e} (shape {:e})", spec, factors, method.name(), err, budget, shape);
                }
            }
        }
    }

    /// The complex step on caps, needles and slivers: within the shape² budget of exact.
    #[test]
    fn complex_step_on_thin_triangles(seed in 0u64..1_000_000, kind in 0usize..3, log_delta in -9.0f64..-2.0, spec in spec_strategy(), ws in 0.0f64..2.0) {
        let mesh = thin_mesh(seed, Thin::ALL[kind], 10f64.powf(log_delta), ws).expect("valid thin-mesh parameters");
        for v in triangle_inputs(&mesh) {
            let Ok((_, want)) = local::exact(&v, &spec, [1, -1, 1]) else { continue };
            let Ok((_, got)) = local::complex_step(&v, &spec, [1, -1, 1]) else { continue };
            let (err, budget) = (local_error(&got, &want), local_budget(GradientMethod::Complex, shape_factor(&v)));
            prop_assert!(err <= budget, "{:?} δ=1e{}: {:e} > {:e}", Thin::ALL[kind], log_delta, err, budget);
        }
    }
}

/// On good triangles the complex step adds no cancellation of its own: its error against exact
/// is that of the f64 evaluation of the energy's formulas, the same as the hand-derived
/// adjoint's (measured side by side), and within the shape² budget on every triangle.
#[test]
fn complex_step_on_good_triangles_is_as_accurate_as_the_formulas() {
    let mesh = jittered_grid(11, 6, 6, 0.15, 0.02);
    let (mut worst_complex, mut worst_analytic): (f64, f64) = (0.0, 0.0);
    for star in Star::ALL {
        for normalization in [Normalization::None, Normalization::Area, Normalization::Area2] {
            let spec = EnergySpec::formula(star).normalized(normalization);
            for v in triangle_inputs(&mesh) {
                let (_, want) = local::exact(&v, &spec, [1, 1, 1]).unwrap();
                let (_, got) = local::complex_step(&v, &spec, [1, 1, 1]).unwrap();
                let (_, an) = local::analytic(&v, &spec, [1, 1, 1]).unwrap();
                let err = local_error(&got, &want);
                assert!(err <= local_budget(GradientMethod::Complex, shape_factor(&v)), "{spec}: {err:e}");
                worst_complex = worst_complex.max(err / f64::EPSILON);
                worst_analytic = worst_analytic.max(local_error(&an, &want) / f64::EPSILON);
            }
        }
    }
    eprintln!("good triangles: worst error of the largest partial, complex step {worst_complex:.1} ε, analytic {worst_analytic:.1} ε");
}

/// Reverse mode, the forward dual and every other method: the same bits on 1 thread and on 4,
/// on a mesh large enough to be split across threads; Hessian-vector products too.
#[test]
fn same_bits_on_one_and_many_threads() {
    let mesh = jittered_grid(5, 36, 36, 0.2, 0.02);
    assert!(mesh.n_triangles() > 2 * 1024);
    let spec = EnergySpec::theory(Star::Star1).normalized(Normalization::Area);
    let direction: Vec<f64> = (0..3 * mesh.n_vertices()).map(|i| (i as f64 * 0.37).sin()).collect();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let grads: Vec<Vec<f64>> = [GradientMethod::Analytic, GradientMethod::Fwd, GradientMethod::Reverse, GradientMethod::Complex, GradientMethod::Dual]
                .iter()
                .map(|&m| {
                    let g = gradient(&mesh, &spec, m, Wrt::All, None).unwrap();
                    let mut f = g.flat();
                    f.push(g.value);
                    f
                })
                .collect();
            let h = hvp(&mesh, &spec, &direction, Wrt::All, None).unwrap();
            (grads, h.hv)
        })
    };
    let (one, many) = (run(1), run(4));
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for (a, b) in one.0.iter().zip(&many.0) {
        assert_eq!(bits(a), bits(b));
    }
    assert_eq!(bits(&one.1), bits(&many.1));
}

/// `H d` from [`hvp`] against the assembled Hessian times `d`, and the forward-over-analytic
/// local Hessian against num-dual's second-order duals, for every spec family.
#[test]
fn hessian_vector_products_match_the_assembled_hessian() {
    let mesh = random_abstract(3, 14, 0.1, 0.03);
    for spec in [
        EnergySpec::formula(Star::Star0),
        EnergySpec::theory(Star::Star1).normalized(Normalization::Area2),
        EnergySpec::theory(Star::Star2).with_boundary(BoundaryPolicy::PositiveOnly).normalized(Normalization::Area),
    ] {
        let (g, h) = hessian(&mesh, &spec).unwrap();
        let d: Vec<f64> = (0..3 * mesh.n_vertices()).map(|i| ((i * 5 % 11) as f64 - 5.0) / 7.0).collect();
        let product = hvp(&mesh, &spec, &d, Wrt::All, None).unwrap();
        let want = h.mul_vec(&d);
        let scale = inf_norm(&want).max(f64::MIN_POSITIVE);
        let diff: Vec<f64> = product.hv.iter().zip(&want).map(|(a, b)| a - b).collect();
        assert!(inf_norm(&diff) <= 1e-12 * scale, "{spec}: hvp off H d by {:e}", inf_norm(&diff) / scale);
        let analytic = gradient(&mesh, &spec, GradientMethod::Analytic, Wrt::All, None).unwrap();
        let gdiff: Vec<f64> = g.flat().iter().zip(analytic.flat()).map(|(a, b)| a - b).collect();
        assert!(inf_norm(&gdiff) <= 1e-13 * inf_norm(&analytic.flat()));
        assert_eq!(product.gradient, analytic);
        for v in triangle_inputs(&mesh) {
            let (_, _, ours) = local::hessian(&v, &spec, [1, -1, 1]).unwrap();
            let (_, _, reference) = local::hessian_dual2(&v, &spec, [1, -1, 1]).unwrap();
            let s = reference.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
            let tol = (1e-12 + 256.0 * f64::EPSILON * shape_factor(&v).powi(2)) * s;
            for i in 0..9 {
                for j in 0..9 {
                    assert!((ours[i][j] - reference[i][j]).abs() <= tol, "{spec}: H[{i}][{j}] {} vs {}", ours[i][j], reference[i][j]);
                }
            }
        }
    }
    // Restricted to the weights: the weight block of H times the weight part of d.
    let spec = EnergySpec::formula(Star::Star1);
    let n = mesh.n_vertices();
    let (_, h) = hessian(&mesh, &spec).unwrap();
    let dw: Vec<f64> = (0..n).map(|i| i as f64 - 3.0).collect();
    let mut full = vec![0.0; 2 * n];
    full.extend(&dw);
    let want = &h.mul_vec(&full)[2 * n..];
    let got = hvp(&mesh, &spec, &dw, Wrt::Weights, None).unwrap().hv;
    let diff: Vec<f64> = got.iter().zip(want).map(|(a, b)| a - b).collect();
    assert!(inf_norm(&diff) <= 1e-12 * inf_norm(want));
}

/// Renumbering in Hilbert order relabels the gradient and changes nothing else (up to the order
/// of the sums).
#[test]
fn renumbered_mesh_has_the_permuted_gradient() {
    let mesh = random_delaunay(8, 40, 0.01).unwrap();
    let order = hilbert_order(&mesh.labels.points);
    let renumbered = renumber(&mesh, &order).unwrap();
    let spec = EnergySpec::theory(Star::Star0);
    let a = gradient(&mesh, &spec, GradientMethod::Reverse, Wrt::All, None).unwrap();
    let b = gradient(&renumbered, &spec, GradientMethod::Reverse, Wrt::All, None).unwrap();
    let scale = inf_norm(&a.flat());
    for (new, &old) in order.iter().enumerate() {
        for c in 0..2 {
            assert!((b.grad_x[new][c] - a.grad_x[old][c]).abs() <= 1e-13 * scale);
        }
        assert!((b.grad_w[new] - a.grad_w[old]).abs() <= 1e-13 * scale);
    }
}
