//! The four gradient methods agree (SPEC §5), on random meshes with weights and inverted
//! triangles, for every family, boundary policy and normalization.

mod common;

use hotmesh::energy::{
    totals_with, BoundaryPolicy, EnergySpec, Family, Normalization, Star, VertexLabels,
};
use hotmesh::grad::{global_finite_difference, gradient, hessian, local, Method, Wrt};
use hotmesh::mesh::{Labels, VertexId};
use hotmesh::scalar::{Exact, Fwd, Mpfr256, Scalar};
use hotmesh::testmeshes::{random_abstract, random_delaunay};
use proptest::prelude::*;

fn spec_strategy() -> impl Strategy<Value = EnergySpec> {
    (0usize..3, any::<bool>(), 0usize..3, 0usize..3).prop_map(|(s, theory, b, n)| EnergySpec {
        star: Star::ALL[s],
        family: if theory {
            Family::Theory
        } else {
            Family::Formula
        },
        boundary: [
            BoundaryPolicy::Signed,
            BoundaryPolicy::Theory,
            BoundaryPolicy::PositiveOnly,
        ][b],
        normalization: [
            Normalization::None,
            Normalization::Area,
            Normalization::Area2,
        ][n],
    })
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn norm(a: &[f64]) -> f64 {
    a.iter().map(|x| x * x).sum::<f64>().sqrt()
}

proptest! {
    #![proptest_config(common::config(48))]

    #[test]
    fn analytic_dual_and_fd_agree(seed in 0u64..1_000_000, n in 3usize..20, spec in spec_strategy(), inverted in any::<bool>()) {
        let mesh = if inverted { random_abstract(seed, n, 0.15, 0.02) } else { random_delaunay(seed, n, 0.01) };
        let dual = gradient(&mesh, &spec, Method::Dual, Wrt::All, None).unwrap();
        let analytic = gradient(&mesh, &spec, Method::Analytic, Wrt::All, None).unwrap();
        let fd = gradient(&mesh, &spec, Method::Fd, Wrt::All, None).unwrap();
        let scale = norm(&dual.flat()).max(1e-300);
        let e_an = max_abs_diff(&analytic.flat(), &dual.flat()) / scale;
        let e_fd = max_abs_diff(&fd.flat(), &dual.flat()) / scale;
        prop_assert!(e_an <= 1e-10, "{}: analytic vs dual {:e}", spec, e_an);
        prop_assert!(e_fd <= 1e-6, "{}: fd vs dual {:e}", spec, e_fd);
        let value = hotmesh::energy::energy::<f64>(&mesh, &spec).unwrap();
        prop_assert!((dual.value - value).abs() <= 1e-12 * value.abs().max(1.0));
    }

    #[test]
    fn hessian_is_symmetric_and_matches_fd_of_the_gradient(seed in 0u64..1_000_000, n in 3usize..12, spec in spec_strategy()) {
        let mesh = random_abstract(seed, n, 0.1, 0.02);
        let (g, h) = hessian(&mesh, &spec).unwrap();
        let nv = mesh.n_vertices();
        let dual = gradient(&mesh, &spec, Method::Dual, Wrt::All, None).unwrap();
        prop_assert!(max_abs_diff(&g.flat(), &dual.flat()) <= 1e-10 * norm(&dual.flat()).max(1e-300));
        let hmax = h.values.iter().fold(0.0f64, |a, v| a.max(v.abs())).max(1e-300);
        for r in 0..3 * nv {
            for c in 0..3 * nv {
                prop_assert!((h.get(r, c) - h.get(c, r)).abs() <= 1e-10 * hmax);
            }
        }
        // Column c of H against central differences of the dual gradient along input c.
        let step = 1e-6;
        for c in [0, 1, 2 * nv] {
            let mut plus = mesh.clone();
            let mut minus = mesh.clone();
            if c < 2 * nv {
                plus.labels.points[c / 2][c % 2] += step;
                minus.labels.points[c / 2][c % 2] -= step;
            } else {
                plus.labels.weights[c - 2 * nv] += step;
                minus.labels.weights[c - 2 * nv] -= step;
            }
            let (Ok(gp), Ok(gm)) = (gradient(&plus, &spec, Method::Dual, Wrt::All, None), gradient(&minus, &spec, Method::Dual, Wrt::All, None)) else { continue };
            let col: Vec<f64> = gp.flat().iter().zip(gm.flat()).map(|(a, b)| (a - b) / (2.0 * step)).collect();
            for r in 0..3 * nv {
                prop_assert!((h.get(r, c) - col[r]).abs() <= 1e-4 * hmax, "H[{}][{}] {} vs fd {}", r, c, h.get(r, c), col[r]);
            }
        }
    }
}

#[test]
fn fixed_vertices_get_zero_gradient_and_wrt_selects_blocks() {
    let mesh = random_delaunay(5, 12, 0.01);
    let spec = EnergySpec::formula(Star::Star1);
    let mut fixed = vec![false; mesh.n_vertices()];
    fixed[0] = true;
    fixed[3] = true;
    let g = gradient(&mesh, &spec, Method::Analytic, Wrt::All, Some(&fixed)).unwrap();
    assert_eq!(g.grad_x[0], [0.0, 0.0]);
    assert_eq!(g.grad_w[3], 0.0);
    assert!(g.grad_x[1] != [0.0, 0.0]);
    let p = gradient(&mesh, &spec, Method::Analytic, Wrt::Positions, None).unwrap();
    assert!(p.grad_w.is_empty() && p.grad_x.len() == mesh.n_vertices());
    let w = gradient(&mesh, &spec, Method::Analytic, Wrt::Weights, None).unwrap();
    assert!(w.grad_x.is_empty() && w.grad_w.len() == mesh.n_vertices());
}

#[test]
fn global_fd_baseline_agrees_with_dual() {
    let mesh = random_abstract(9, 15, 0.1, 0.02);
    for spec in [
        EnergySpec::formula(Star::Star0),
        EnergySpec::theory(Star::Star1).normalized(Normalization::Area2),
    ] {
        let dual = gradient(&mesh, &spec, Method::Dual, Wrt::All, None).unwrap();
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
    for seed in 0..24u64 {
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
                if (k - i) % 2 == 0 {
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
    for &height in &[1e-3, 1e-6, 1e-9] {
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
        // The f64 error grows like ε / height² (the area and H both lose digits), and no faster.
        let bound = 100.0 * f64::EPSILON / (height * height);
        assert!(e_an <= bound && e_du <= bound, "beyond {bound:e}");
    }
}
