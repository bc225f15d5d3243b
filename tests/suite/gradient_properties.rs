//! The four gradient methods agree (SPEC §5), on random meshes with weights and inverted
//! triangles, for every family, boundary policy and normalization.

use crate::common;

use hotmesh::energy::{
    totals_with, BoundaryPolicy, EnergySpec, Family, Normalization, Star, VertexLabels,
};
use hotmesh::grad::{global_finite_difference, gradient, hessian, local, GradientMethod, Wrt};
use hotmesh::mesh::{Labels, VertexId};
use hotmesh::scalar::{Exact, Fwd, Mpfr256, Scalar};
use hotmesh::testmeshes::{random_abstract, random_delaunay};
use proptest::prelude::*;

use crate::common::spec_strategy;

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn norm(a: &[f64]) -> f64 {
    a.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Each triangle's local inputs, in triangle order.
fn local_inputs(mesh: &hotmesh::mesh::LabeledMesh) -> Vec<local::Inputs> {
    mesh.topology
        .triangle_ids()
        .map(|t| {
            let v = mesh.topology.triangle(t);
            local::pack(&v.map(|v| mesh.labels.points[v.index()]), &v.map(|v| mesh.labels.weights[v.index()]))
        })
        .collect()
}

/// `ℓ² / 2|A|` (longest edge squared over twice the area): about the reciprocal of the smallest
/// angle, 1 to 2 for a good triangle.
fn shape(v: &local::Inputs) -> f64 {
    let len = |a: usize, b: usize| (v[2 * a] - v[2 * b]).hypot(v[2 * a + 1] - v[2 * b + 1]);
    let longest = len(0, 1).max(len(1, 2)).max(len(2, 0));
    let twice_area = ((v[2] - v[0]) * (v[5] - v[1]) - (v[3] - v[1]) * (v[4] - v[0])).abs();
    longest * longest / twice_area
}

/// The disagreement between two f64 gradient methods that the mesh's shape explains: a triangle
/// loses about `shape²` in relative accuracy (measured in tests/suite/thin_triangles.rs), so two
/// methods may differ by `Σ_t 256 ε shape_t² |∇E_t|`. On a mesh of good triangles this is far
/// below the 1e-10 the suite asks for; it matters only where a random mesh has a sliver.
fn conditioning_budget(mesh: &hotmesh::mesh::LabeledMesh, spec: &EnergySpec) -> f64 {
    local_inputs(mesh)
        .iter()
        .map(|v| {
            let g = local::dual(v, spec, [1, 1, 1]).map_or(0.0, |(_, g)| norm(&g));
            256.0 * f64::EPSILON * shape(v).powi(2) * g
        })
        .sum()
}

proptest! {
    #![proptest_config(common::config(48))]

    #[test]
    fn analytic_dual_and_fd_agree(seed in 0u64..1_000_000, n in 3usize..20, spec in spec_strategy(), inverted in any::<bool>()) {
        let mesh = if inverted { random_abstract(seed, n, 0.15, 0.02) } else { random_delaunay(seed, n, 0.01).unwrap() };
        let dual = gradient(&mesh, &spec, GradientMethod::Dual, Wrt::All, None).unwrap();
        let analytic = gradient(&mesh, &spec, GradientMethod::Analytic, Wrt::All, None).unwrap();
        let fd = gradient(&mesh, &spec, GradientMethod::Fd, Wrt::All, None).unwrap();
        let scale = norm(&dual.flat()).max(1e-300);
        let budget = conditioning_budget(&mesh, &spec);
        let e_an = max_abs_diff(&analytic.flat(), &dual.flat());
        let e_fd = max_abs_diff(&fd.flat(), &dual.flat());
        prop_assert!(e_an <= 1e-10 * scale + budget, "{}: analytic vs dual {:e} (relative {:e}, explained {:e})", spec, e_an, e_an / scale, budget);
        // The fd step is ε^{1/5}·altitude, so the f64 rounding of the values (the same shape²
        // budget) is divided by a step ε^{1/5} times smaller than the altitude.
        prop_assert!(e_fd <= 1e-6 * scale + budget / f64::EPSILON.powf(0.2), "{}: fd vs dual {:e} (relative {:e})", spec, e_fd, e_fd / scale);
        // The value, against the plain evaluation and its own error estimate.
        let b = hotmesh::energy::evaluate(&mesh, &spec, hotmesh::energy::Precision::F64).unwrap();
        prop_assert!((dual.value - b.value).abs() <= 1e-12 * b.value.abs().max(1.0) + b.error_bound);
    }

    #[test]
    fn hessian_is_symmetric_and_matches_fd_of_the_gradient(seed in 0u64..1_000_000, n in 3usize..12, spec in spec_strategy()) {
        let mesh = random_abstract(seed, n, 0.1, 0.02);
        let (g, h) = hessian(&mesh, &spec).unwrap();
        let nv = mesh.n_vertices();
        let dual = gradient(&mesh, &spec, GradientMethod::Dual, Wrt::All, None).unwrap();
        prop_assert!(max_abs_diff(&g.flat(), &dual.flat()) <= 1e-10 * norm(&dual.flat()).max(1e-300) + conditioning_budget(&mesh, &spec));
        let hmax = h.values.iter().fold(0.0f64, |a, v| a.max(v.abs())).max(1e-300);
        // Symmetric to rounding, which a sliver amplifies by its shape² (as for the gradient).
        let worst_shape = local_inputs(&mesh).iter().map(shape).fold(1.0, f64::max);
        let symmetry_tol = (1e-10 + 256.0 * f64::EPSILON * worst_shape.powi(2)) * hmax;
        for r in 0..3 * nv {
            for c in 0..3 * nv {
                prop_assert!((h.get(r, c) - h.get(c, r)).abs() <= symmetry_tol, "H[{}][{}] asymmetric, shape {}", r, c, worst_shape);
            }
        }
        // Each triangle's 9×9 Hessian against central differences of its *exact* gradient (exact
        // forward duals, step 2⁻⁴⁰, so the reference has no rounding and O(step²) truncation),
        // within the shape² rounding of f64 (measured in tests/suite/thin_triangles.rs).
        let inputs = local_inputs(&mesh);
        let step = Exact::ratio(1, 1 << 40);
        for v in &inputs {
            let (_, _, local_h) = local::hessian(v, &spec, [1, 1, 1]).unwrap();
            let exact_gradient = |i: usize, sign: i64| -> Vec<Exact> {
                let x: [Fwd<Exact, 9>; 9] = std::array::from_fn(|k| {
                    let shift = if k == i { step.clone() * Exact::from_i64(sign) } else { Exact::from_i64(0) };
                    Fwd::variable(Exact::from_f64(v[k]) + shift, k)
                });
                local::local_value(&x, &spec, [1, 1, 1]).unwrap().eps.to_vec()
            };
            let mut reference = [[0.0; 9]; 9];
            for (i, column) in reference.iter_mut().enumerate() {
                let (plus, minus) = (exact_gradient(i, 1), exact_gradient(i, -1));
                for (j, r) in column.iter_mut().enumerate() {
                    *r = ((plus[j].clone() - minus[j].clone()) / (Exact::from_i64(2) * step.clone())).to_f64();
                }
            }
            let scale = reference.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
            let tol = (1e-12 + 256.0 * f64::EPSILON * shape(v).powi(2)) * scale;
            for i in 0..9 {
                for j in 0..9 {
                    prop_assert!((local_h[j][i] - reference[i][j]).abs() <= tol, "local H[{}][{}] {} vs exact {}", j, i, local_h[j][i], reference[i][j]);
                }
            }
        }
        // The assembly, where finite differences can judge it (`fd_columns_of_the_hessian`).
        if let Err(msg) = fd_columns_of_the_hessian(&mesh, &spec, &h) {
            prop_assert!(false, "{}", msg);
        }
    }
}

/// Every column c of the assembled Hessian against central differences of the global dual
/// gradient along input c, with the fd method's step rule (scaled to the thinnest incident
/// triangle). Where an incident triangle is a sliver (shape > 100), finite differences of f64
/// gradients are themselves unreliable, so that column is skipped (the exact local check covers
/// it). Returns how many columns were compared.
fn fd_columns_of_the_hessian(mesh: &hotmesh::mesh::LabeledMesh, spec: &EnergySpec, h: &hotmesh::grad::CsrMatrix) -> Result<usize, String> {
    let nv = mesh.n_vertices();
    let inputs = local_inputs(mesh);
    let hmax = h.values.iter().fold(0.0f64, |a, v| a.max(v.abs())).max(1e-300);
    let mut compared = 0;
    for c in 0..3 * nv {
        let (vertex, local_input) = if c < 2 * nv { (c / 2, c % 2) } else { (c - 2 * nv, 6) };
        let incident: Vec<(usize, usize)> = mesh
            .topology
            .triangle_ids()
            .filter_map(|t| {
                let slot = mesh.topology.triangle(t).iter().position(|v| v.index() == vertex)?;
                Some((t.index(), if local_input < 6 { 2 * slot + local_input } else { 6 + slot }))
            })
            .collect();
        if incident.is_empty() || incident.iter().any(|&(t, _)| shape(&inputs[t]) > 100.0) {
            continue;
        }
        let step = incident.iter().map(|&(t, i)| local::fd_step(&inputs[t], i, 2)).fold(f64::INFINITY, f64::min);
        let (mut plus, mut minus) = (mesh.clone(), mesh.clone());
        if c < 2 * nv {
            plus.labels.points[c / 2][c % 2] += step;
            minus.labels.points[c / 2][c % 2] -= step;
        } else {
            plus.labels.weights[c - 2 * nv] += step;
            minus.labels.weights[c - 2 * nv] -= step;
        }
        let (Ok(gp), Ok(gm)) = (gradient(&plus, spec, GradientMethod::Dual, Wrt::All, None), gradient(&minus, spec, GradientMethod::Dual, Wrt::All, None)) else {
            continue;
        };
        for (r, (a, b)) in gp.flat().iter().zip(gm.flat()).enumerate() {
            let fd = (a - b) / (2.0 * step);
            if (h.get(r, c) - fd).abs() > 1e-4 * hmax {
                return Err(format!("{spec}: H[{r}][{c}] {} vs fd {fd}", h.get(r, c)));
            }
        }
        compared += 1;
    }
    Ok(compared)
}

/// The assembly check on meshes without slivers (jittered grids with weights), where every
/// column is compared, for every star, family, boundary policy and normalization.
#[test]
fn hessian_assembly_on_good_triangles() {
    for seed in 0..common::scaled(4) {
        let mesh = hotmesh::testmeshes::jittered_grid(seed, 3, 3, 0.2, 0.05);
        for star in Star::ALL {
            for family in [Family::Formula, Family::Theory] {
                for (boundary, normalization) in [(BoundaryPolicy::Signed, Normalization::None), (BoundaryPolicy::Theory, Normalization::Area), (BoundaryPolicy::PositiveOnly, Normalization::Area2), (BoundaryPolicy::Interior, Normalization::Area)] {
                    let spec = EnergySpec { star, family, boundary, normalization };
                    let (_, h) = hessian(&mesh, &spec).unwrap();
                    let compared = fd_columns_of_the_hessian(&mesh, &spec, &h).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
                    assert_eq!(compared, 3 * mesh.n_vertices(), "seed {seed} {spec}: a column was skipped");
                }
            }
        }
    }
}

#[test]
fn fixed_vertices_get_zero_gradient_and_wrt_selects_blocks() {
    let mesh = random_delaunay(5, 12, 0.01).unwrap();
    let spec = EnergySpec::formula(Star::Star1);
    let mut fixed = vec![false; mesh.n_vertices()];
    fixed[0] = true;
    fixed[3] = true;
    let g = gradient(&mesh, &spec, GradientMethod::Analytic, Wrt::All, Some(&fixed)).unwrap();
    assert_eq!(g.grad_x[0], [0.0, 0.0]);
    assert_eq!(g.grad_w[3], 0.0);
    assert!(g.grad_x[1] != [0.0, 0.0]);
    let p = gradient(&mesh, &spec, GradientMethod::Analytic, Wrt::Positions, None).unwrap();
    assert!(p.grad_w.is_empty() && p.grad_x.len() == mesh.n_vertices());
    let w = gradient(&mesh, &spec, GradientMethod::Analytic, Wrt::Weights, None).unwrap();
    assert!(w.grad_x.is_empty() && w.grad_w.len() == mesh.n_vertices());
}

#[test]
fn global_fd_baseline_agrees_with_dual() {
    let mesh = random_abstract(9, 15, 0.1, 0.02);
    for spec in [
        EnergySpec::formula(Star::Star0),
        EnergySpec::theory(Star::Star1).normalized(Normalization::Area2),
    ] {
        let dual = gradient(&mesh, &spec, GradientMethod::Dual, Wrt::All, None).unwrap();
        let gfd = global_finite_difference(&mesh, &spec).unwrap();
        assert!(max_abs_diff(&gfd.flat(), &dual.flat()) <= 1e-6 * norm(&dual.flat()));
    }
}

/// Labels with every weight moved along `dir` by `t`, exactly.
struct WeightLine<'a> {
    base: &'a Labels,
    dir: Vec<Exact>,
    t: Exact,
}

impl VertexLabels<Exact> for WeightLine<'_> {
    fn point(&self, v: VertexId) -> [Exact; 2] {
        self.base.points[v.index()].map(Exact::from_f64)
    }
    fn weight(&self, v: VertexId) -> Exact {
        Exact::from_f64(self.base.weights[v.index()]) + self.dir[v.index()].clone() * self.t.clone()
    }
}

/// SPEC §5: at fixed positions a triangle's energy is a polynomial of degree ≤ 4 in the weights,
/// so fifth differences along any line in weight space vanish exactly. The truth is sharper:
///
/// - ★0, ★1: degree ≤ 3. Summed over both directions of an edge, `D_ij³ + D_ji³ =
///   2L⁶ + 6L²(w_i - w_j)²` is quadratic (the odd parts cancel because `D_ij + D_ji = 2L²`), so
///   `Σ d³h` and `Σ d h³ = L h³` are cubic.
/// - ★2: degree ≤ 2. A triangle's ★2 energy is `∫_Δ |x - c|² = ∫_Δ |x - g|² + a |g - c|²`
///   (g the centroid), and `c` is affine in the weights.
///
/// Each degree is checked to be attained (the next-lower difference does not vanish), so the test
/// could fail. Unnormalized and normalized alike: the normalization depends on positions only.
#[test]
fn energy_is_polynomial_in_the_weights_exactly() {
    for seed in 0..common::scaled(24) {
        let mesh = random_abstract(seed, 8, 0.1, 0.05);
        let dir: Vec<Exact> = (0..mesh.n_vertices())
            .map(|v| Exact::ratio((v as i64 * 7 + seed as i64) % 11 - 5, 13))
            .collect();
        let star = Star::ALL[seed as usize % 3];
        let spec = EnergySpec::formula(star).normalized(if seed % 2 == 0 {
            Normalization::None
        } else {
            Normalization::Area2
        });
        let values: Vec<Exact> = (0..6)
            .map(|t| {
                let labels = WeightLine {
                    base: &mesh.labels,
                    dir: dir.clone(),
                    t: Exact::from_i64(t),
                };
                totals_with::<Exact, _>(&mesh.topology, &labels, &[spec], false)
                    .unwrap()
                    .remove(0)
            })
            .collect();
        let diff = |k: usize| -> Exact {
            // k-th forward difference at 0: Σ (-1)^(k-i) C(k,i) E(i).
            (0..=k).fold(Exact::zero(), |acc, i| {
                let c = (1..=i).fold(1i64, |c, m| c * (k - m + 1) as i64 / m as i64);
                let term = values[i].clone() * Exact::from_i64(c);
                if (k - i).is_multiple_of(2) {
                    acc + term
                } else {
                    acc - term
                }
            })
        };
        assert!(
            diff(5).is_zero(),
            "seed {seed}: fifth difference {:?}",
            diff(5)
        );
        let degree = if star == Star::Star2 { 2 } else { 3 };
        assert!(
            diff(degree + 1).is_zero(),
            "seed {seed} {star:?}: difference {} is {:?}",
            degree + 1,
            diff(degree + 1)
        );
        assert!(
            !diff(degree).is_zero(),
            "seed {seed} {star:?}: degree {degree} not attained"
        );
    }
}

/// On slivers the f64 gradients lose digits; a gradient computed in MPFR through the generic
/// forward dual `Fwd<Mpfr256, 9>` (checked against exact rationals) is the reference.
#[test]
fn sliver_gradients_against_the_mpfr_reference() {
    let spec = EnergySpec::formula(Star::Star1);
    for &height in &[1e-3, 1e-5, 1e-7] {
        let v: local::Inputs = [0.0, 0.0, 1.0, 0.0, 0.5 + 1e-3, height, 0.01, 0.0, 0.003];
        let reference = |inputs: &local::Inputs| -> Vec<f64> {
            let m: [Fwd<Mpfr256, 9>; 9] =
                std::array::from_fn(|i| Fwd::variable(Mpfr256::from_f64(inputs[i]), i));
            let e: [Fwd<Exact, 9>; 9] =
                std::array::from_fn(|i| Fwd::variable(Exact::from_f64(inputs[i]), i));
            let rm = local::local_value(&m, &spec, [1, 1, 1]).unwrap();
            let re = local::local_value(&e, &spec, [1, 1, 1]).unwrap();
            for i in 0..9 {
                let exact = rug::Float::with_val(256, re.eps[i].as_rational());
                let diff = (rm.eps[i].inner().clone() - &exact).abs();
                // MPFR-256 (~77 digits) loses about 2·log10(1/height) of them on the sliver.
                assert!(
                    diff <= exact.abs() * 1e-50_f64 + 1e-300_f64,
                    "MPFR gradient off the exact one"
                );
            }
            rm.eps.iter().map(Scalar::to_f64).collect()
        };
        let want = reference(&v);
        let scale = norm(&want);
        let (_, an) = local::analytic(&v, &spec, [1, 1, 1]).unwrap();
        let (_, du) = local::dual(&v, &spec, [1, 1, 1]).unwrap();
        let (e_an, e_du) = (
            max_abs_diff(&an, &want) / scale,
            max_abs_diff(&du, &want) / scale,
        );
        eprintln!("sliver height {height:e}: f64 gradient rel. error analytic {e_an:.2e}, dual {e_du:.2e}");
        // The f64 error grows like ε / height² (the area and H both lose digits), and no faster:
        // the bound stays below 1 (2e-2 at the thinnest), so it is a real constraint.
        let bound = f64::EPSILON / (height * height);
        assert!(e_an <= bound && e_du <= bound, "beyond {bound:e}");
    }
}
