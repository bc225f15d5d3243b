//! Exact-arithmetic checks of the identities behind C1, C2, C3 and the half-edge integrals,
//! at 1000 random rational inputs each (proofs/README.md says why that is convincing: these are
//! identities of rational functions of bounded degree, so a false one fails at a random point
//! with probability 1), and the numerical transport check of C3.

use crate::common;

use hotmesh::energy::{breakdown, EnergySpec, Star};
use hotmesh::geometry::{cross, triangle_geometry};
use hotmesh::scalar::{Exact, Scalar};
use hotmesh::testmeshes::random_abstract;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

/// A random rational k/64 with |k| ≤ 256: exact in f64 and in rationals.
fn q(rng: &mut ChaCha8Rng) -> Exact {
    Exact::ratio(rng.random_range(-256i64..=256), 64)
}

fn random_triangle(rng: &mut ChaCha8Rng) -> ([[Exact; 2]; 3], [Exact; 3]) {
    loop {
        let x: [[Exact; 2]; 3] = std::array::from_fn(|_| [q(rng), q(rng)]);
        let w: [Exact; 3] = std::array::from_fn(|_| q(rng));
        let e1 = [
            x[1][0].clone() - x[0][0].clone(),
            x[1][1].clone() - x[0][1].clone(),
        ];
        let e2 = [
            x[2][0].clone() - x[0][0].clone(),
            x[2][1].clone() - x[0][1].clone(),
        ];
        if !cross(&e1, &e2).is_zero() {
            return (x, w);
        }
    }
}

fn sub(a: &[Exact; 2], b: &[Exact; 2]) -> [Exact; 2] {
    [a[0].clone() - b[0].clone(), a[1].clone() - b[1].clone()]
}
fn dot(a: &[Exact; 2], b: &[Exact; 2]) -> Exact {
    a[0].clone() * b[0].clone() + a[1].clone() * b[1].clone()
}

/// C1: [M] (2.2), times L, equals `H_k`:
/// `L h_k = L² cot β_k / 2 + (w_j cot β_i + w_i cot β_j) / 2 - w_k L² / (4a)`.
#[test]
fn c1_formula_2_2_equals_the_geometric_height() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let two = Exact::from_i64(2);
    for _ in 0..common::scaled(1000) {
        let (x, w) = random_triangle(&mut rng);
        let g = triangle_geometry(&x, &w).unwrap();
        let twice_area = g.doubled_signed_area.abs_value();
        // cot of the angle at vertex v: (a·b) / |a × b| with a, b the edges leaving v.
        let cot = |v: usize| {
            let (a, b) = (sub(&x[(v + 1) % 3], &x[v]), sub(&x[(v + 2) % 3], &x[v]));
            dot(&a, &b) / twice_area.clone()
        };
        for k in 0..3 {
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            let l2 = g.edges[k].len2.clone();
            let formula = l2.clone() * cot(k) / two.clone()
                + (w[j].clone() * cot(i) + w[i].clone() * cot(j)) / two.clone()
                - w[k].clone() * l2 / (two.clone() * twice_area.clone());
            assert_eq!(formula, g.edges[k].h_num, "C1 fails");
        }
    }
}

/// C2: the weighted circumcenters of both triangles on an edge project onto the same point of
/// the edge's line, so `*σ ⊥ σ`, in every labeled abstract mesh. Its length is `|h_k + h_l|`
/// when the two triangles have the same orientation (x_k and x_l on opposite sides of σ), but
/// `|h_k - h_l|` on a fold (x_k and x_l on the same side): the premise of [M]'s
/// `|*σ| = |h_k + h_l|`, and so of C3's equality, is that the patch is not folded at σ.
#[test]
fn c2_dual_edge_is_orthogonal_in_abstract_meshes() {
    let (mut checked, mut folds) = (0, 0);
    for seed in 0..common::scaled(60) {
        let mesh = random_abstract(seed, 12, 0.3, 0.1);
        let topo = &mesh.topology;
        let geo = |t| {
            let tri = topo.triangle(t);
            triangle_geometry::<Exact>(
                &tri.map(|v| mesh.point(v).map(Exact::from_f64)),
                &tri.map(|v| Exact::from_f64(mesh.weight(v))),
            )
            .unwrap()
        };
        for e in topo.edge_ids() {
            let [Some(a), Some(b)] = topo.edge_sides(e) else {
                continue;
            };
            let [i, j] = topo.edge(e).map(|v| mesh.point(v).map(Exact::from_f64));
            let u = sub(&j, &i);
            let (ga, gb) = (geo(a.triangle), geo(b.triangle));
            let (ca, cb) = (&ga.circumcenter, &gb.circumcenter);
            assert_eq!(
                dot(&sub(ca, &i), &u),
                dot(&sub(cb, &i), &u),
                "C2: projections differ"
            );
            let (ha, hb) = (
                ga.edges[a.opposite as usize].h_num.clone(),
                gb.edges[b.opposite as usize].h_num.clone(),
            );
            let folded = ga.orientation() != gb.orientation();
            let hsum = if folded { ha - hb } else { ha + hb };
            let l2 = dot(&u, &u);
            assert_eq!(
                dot(&sub(ca, cb), &sub(ca, cb)) * l2,
                hsum.square(),
                "|*σ| (folded: {folded})"
            );
            checked += 1;
            folds += usize::from(folded);
        }
    }
    assert!(checked >= 1000, "only {checked} interior edges");
    assert!(folds > 0, "the generator should produce folds");
}

/// The half-edge integrals of SPEC §3, exactly: over the signed right triangle
/// `(x_i, w(e_ij), c)`, `∫|x - x_i|² = d³h/4 + dh³/12` (★0) and `∫|x - c|² = d³h/12 + dh³/4`
/// (★2), so ★1 = ★0 + ★2 term by term. Integrals of quadratics over a triangle are exact by the
/// edge-midpoint rule.
#[test]
fn half_edge_integrals_exactly() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let integral = |tri: [&[Exact; 2]; 3], f: &dyn Fn(&[Exact; 2]) -> Exact| {
        let mid = |a: &[Exact; 2], b: &[Exact; 2]| {
            [
                (a[0].clone() + b[0].clone()) / Exact::from_i64(2),
                (a[1].clone() + b[1].clone()) / Exact::from_i64(2),
            ]
        };
        let area = cross(&sub(tri[1], tri[0]), &sub(tri[2], tri[0])) / Exact::from_i64(2);
        area * (f(&mid(tri[0], tri[1])) + f(&mid(tri[1], tri[2])) + f(&mid(tri[2], tri[0])))
            / Exact::from_i64(3)
    };
    for _ in 0..common::scaled(1000) {
        let (x, w) = random_triangle(&mut rng);
        let g = triangle_geometry(&x, &w).unwrap();
        let sa = g.doubled_signed_area.signum_scalar();
        let c = &g.circumcenter;
        for k in 0..3 {
            let e = &g.edges[k];
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            for (from, dn) in [(i, &e.d_num[0]), (j, &e.d_num[1])] {
                let other = if from == i { j } else { i };
                let u = sub(&x[other], &x[from]);
                // w(e) = x_from + (D / 2L²) u.
                let s = dn.clone() / (Exact::from_i64(2) * e.len2.clone());
                let m = [
                    x[from][0].clone() + s.clone() * u[0].clone(),
                    x[from][1].clone() + s * u[1].clone(),
                ];
                let l4 = e.len2.square();
                let d3h = dn.cube() * e.h_num.clone() / (Exact::from_i64(8) * l4.clone());
                let dh3 = dn.clone() * e.h_num.cube() / (Exact::from_i64(2) * l4);
                // Orient the piece like (x_from, along the edge, toward x_k): sign of its area
                // relative to the triangle's is the sign of d·h.
                let orient = if from == i { sa.clone() } else { -sa.clone() };
                let xf = x[from].clone();
                let star0 = integral([&x[from], &m, c], &|p| dot(&sub(p, &xf), &sub(p, &xf)))
                    * orient.clone();
                let star2 = integral([&x[from], &m, c], &|p| dot(&sub(p, c), &sub(p, c))) * orient;
                assert_eq!(
                    star0,
                    d3h.clone() / Exact::from_i64(4) + dh3.clone() / Exact::from_i64(12),
                    "★0 integral"
                );
                assert_eq!(
                    star2,
                    d3h / Exact::from_i64(12) + dh3 / Exact::from_i64(4),
                    "★2 integral"
                );
            }
        }
    }
}

/// C3 numerically: an assignment between N equally spaced points on σ and on *σ converges to
/// the closed-form theory edge term as N grows (midpoint rule: error O(1/N²)), on every edge
/// that is not a fold; on folds it converges to something else (see C2 above), which the test
/// also finds.
#[test]
fn c3_transport_converges_to_the_theory_edge_term() {
    let mut checked = 0;
    let mut fold_mismatch = 0;
    for seed in [11u64, 12, 13] {
        let mesh = random_abstract(seed, 10, 0.2, 0.05);
        let t = breakdown::<f64>(&mesh, &EnergySpec::theory(Star::Star1)).unwrap();
        for e in mesh.topology.edge_ids() {
            let closed = t.per_edge[e.index()];
            if closed.abs() < 1e-9 {
                continue;
            }
            let sides: Vec<f64> = mesh
                .topology
                .edge_sides(e)
                .iter()
                .flatten()
                .map(|s| mesh.doubled_signed_area(s.triangle).signum())
                .collect();
            if sides.len() == 2 && sides[0] != sides[1] {
                let discrete = hotmesh::study::transport::edge_transport_energy(&mesh, e, 128).unwrap();
                fold_mismatch += usize::from(((discrete - closed) / closed).abs() > 1e-2);
                continue;
            }
            let errs: Vec<f64> = [8usize, 32, 128]
                .iter()
                .map(|&n| {
                    let discrete = hotmesh::study::transport::edge_transport_energy(&mesh, e, n).unwrap();
                    ((discrete - closed) / closed).abs()
                })
                .collect();
            assert!(errs[2] < 1e-3, "edge {e}: N=128 rel. error {:e}", errs[2]);
            assert!(
                errs[2] < errs[0] / 20.0 || errs[2] < 1e-9,
                "edge {e}: no convergence {errs:?}"
            );
            checked += 1;
        }
    }
    assert!(checked >= 20, "{checked}");
    assert!(
        fold_mismatch > 0,
        "on folds the theory term should differ from the transport value"
    );
}

/// ★1 = ★0 + ★2 half-edge by half-edge (proofs/half_edge_integrals.md), so f_1 = f_0 + f_2 on
/// every labeled abstract triangulation, for every boundary policy and normalization.
#[test]
fn f1_is_f0_plus_f2_on_every_mesh() {
    use hotmesh::energy::{BoundaryPolicy, Normalization};
    for seed in 0..common::scaled(1000) {
        let mesh = random_abstract(seed, 5 + seed as usize % 10, 0.3, 0.1);
        let boundary = BoundaryPolicy::ALL[seed as usize % BoundaryPolicy::ALL.len()];
        let norm = Normalization::ALL[(seed / 4) as usize % Normalization::ALL.len()];
        let e = |s: Star| hotmesh::energy::energy::<Exact>(&mesh, &EnergySpec::formula(s).with_boundary(boundary).normalized(norm)).unwrap();
        assert_eq!(e(Star::Star1), e(Star::Star0) + e(Star::Star2), "seed {seed}");
    }
}

/// C13 for ★2 (proofs/C13.md): on a counter-clockwise triangle, for any weights, the formula-based
/// ★2 energy is `∫_Δ |x − c|² = a·(ℓ₀² + ℓ₁² + ℓ₂²)/36 + a·|g − c|²` (g the centroid, c the
/// weighted circumcenter, solved here independently by Cramer's rule). Hence
/// `E₂(Δ)/a² ≥ Σℓ²/(36 a)`: HOT-bar ★2 blows up wherever a triangle flattens with its edges
/// bounded below, whatever the weights.
#[test]
fn c13_star2_energy_is_the_centroidal_moment_plus_the_offset() {
    use hotmesh::grad::local::local_value;
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let spec = EnergySpec::formula(Star::Star2);
    let (two, three, n36) = (Exact::from_i64(2), Exact::from_i64(3), Exact::from_i64(36));
    for _ in 0..common::scaled(1000) {
        let (mut x, mut w) = random_triangle(&mut rng);
        if cross(&sub(&x[1], &x[0]), &sub(&x[2], &x[0])).sign() == std::cmp::Ordering::Less {
            x.swap(1, 2);
            w.swap(1, 2);
        }
        let area = cross(&sub(&x[1], &x[0]), &sub(&x[2], &x[0])) / two.clone();
        // 2 (x_j − x_0)·c = |x_j|² − |x_0|² − w_j + w_0, j = 1, 2.
        let row = |j: usize| {
            let d = sub(&x[j], &x[0]);
            let rhs = dot(&x[j], &x[j]) - dot(&x[0], &x[0]) - w[j].clone() + w[0].clone();
            ([two.clone() * d[0].clone(), two.clone() * d[1].clone()], rhs)
        };
        let ((a1, r1), (a2, r2)) = (row(1), row(2));
        let det = a1[0].clone() * a2[1].clone() - a1[1].clone() * a2[0].clone();
        let c = [
            (r1.clone() * a2[1].clone() - a1[1].clone() * r2.clone()) / det.clone(),
            (a1[0].clone() * r2 - r1 * a2[0].clone()) / det,
        ];
        let g = [0, 1].map(|k| (x[0][k].clone() + x[1][k].clone() + x[2][k].clone()) / three.clone());
        let edges: Exact = (0..3).map(|k| { let e = sub(&x[(k + 1) % 3], &x[k]); dot(&e, &e) }).fold(Exact::from_i64(0), |s, v| s + v);
        let offset = sub(&g, &c);
        let want = area.clone() * edges / n36.clone() + area * dot(&offset, &offset);
        let inputs: [Exact; 9] = [
            x[0][0].clone(), x[0][1].clone(), x[1][0].clone(), x[1][1].clone(), x[2][0].clone(), x[2][1].clone(),
            w[0].clone(), w[1].clone(), w[2].clone(),
        ];
        assert_eq!(local_value(&inputs, &spec, [1, 1, 1]).unwrap(), want);
    }
}
