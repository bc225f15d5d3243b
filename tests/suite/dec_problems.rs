//! DEC at scale (issue 13): the solver's answer does not depend on the vertex numbering; known
//! solutions on generated random-order meshes of the square, the L-shape (corner singularity)
//! and a square with a hole converge at their theoretical orders; weighted stars against an
//! independent assembly, and how much weights perturb the quadratic problem's exactness.

use crate::common;

use hotmesh::dec::{
    hodge_stars, random_square, refined_domain, renumbered, shuffled, solve_manufactured, spatially_sorted, Domain,
    Manufactured, StarSummary,
};
use hotmesh::study::{refinement_study, Producer, RefinementOptions, WeightUse};
use hotmesh::mesh::LabeledMesh;
use rand::rngs::ChaCha8Rng;
use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};

/// Where each vertex of `a` went in `b` (by position: the renumberings keep points exact).
fn position_map(a: &LabeledMesh, b: &LabeledMesh) -> Vec<usize> {
    let key = |p: [f64; 2]| (p[0].to_bits(), p[1].to_bits());
    let index: std::collections::HashMap<_, _> = b.labels.points.iter().enumerate().map(|(i, p)| (key(*p), i)).collect();
    a.labels.points.iter().map(|p| index[&key(*p)]).collect()
}

#[test]
fn solution_does_not_depend_on_vertex_order() {
    let base = random_square(3000, 5);
    let sol = |m: &LabeledMesh| {
        let s = hodge_stars::<f64>(m).unwrap();
        solve_manufactured(m, &s, Manufactured::SinSin).unwrap()
    };
    let u0 = sol(&base);
    for (name, other) in [("shuffled", shuffled(&base, 99)), ("z-order", spatially_sorted(&base))] {
        let map = position_map(&base, &other);
        // A renumbering, not the identity (else the test proves nothing).
        assert!(map.iter().enumerate().filter(|(i, j)| i != *j).count() > 2900, "{name}");
        let u1 = sol(&other);
        let diff = (0..base.n_vertices()).map(|v| (u0.u[v] - u1.u[map[v]]).abs()).fold(0.0, f64::max);
        println!("{name}: max |u - u_renumbered| = {diff:e}, fill {:?} vs {:?}", u0.factor_nnz, u1.factor_nnz);
        assert!(diff < 1e-10, "{name}: {diff:e}");
    }
}

#[test]
fn renumbering_is_a_permutation_of_the_same_mesh() {
    let m = random_square(200, 1);
    let mut perm: Vec<usize> = (0..m.n_vertices()).collect();
    perm.shuffle(&mut ChaCha8Rng::seed_from_u64(3));
    let r = renumbered(&m, &perm);
    let mut a: Vec<[usize; 3]> = m.topology.triangles().iter().map(|t| {
        let mut x = t.map(|v| perm[v.index()]);
        x.sort();
        x
    }).collect();
    let mut b: Vec<[usize; 3]> = r.topology.triangles().iter().map(|t| {
        let mut x = t.map(|v| v.index());
        x.sort();
        x
    }).collect();
    a.sort();
    b.sort();
    assert_eq!(a, b);
}

fn study(domain: Domain, problem: Manufactured, levels: Vec<usize>) -> hotmesh::study::RefinementReport {
    let opts = RefinementOptions { domain, problem, levels, seed: 7, weights: vec![WeightUse::Weighted] };
    let r = refinement_study(&opts, &Producer::input(), &mut |_, _| {}).remove(0);
    for row in &r.rows {
        let n = row.norms.unwrap_or_else(|| panic!("{domain:?} {problem:?} level {}: {:?}", row.level, row.error));
        println!(
            "{domain:?} {problem:?}: V={:>6} h={:.4} l2={:.3e} max={:.3e} ⋆1≤0: {} Σ|⋆0|/area {:.6}",
            row.vertices, row.h, n.l2_abs, n.max, row.nonpositive_star1, row.star0_abs_over_area
        );
    }
    println!("{domain:?} {problem:?}: order l2 {:?}, max {:?} (theory l2 {:.3})", r.order_l2, r.order_max, r.expected_l2_order);
    r
}

fn levels(base: usize, k: usize) -> Vec<usize> {
    let scale = common::scale().min(4) as usize;
    (0..k + scale - 1).map(|i| base << (2 * i)).collect()
}

#[test]
fn sin_sin_is_second_order_on_generated_random_order_meshes() {
    let r = study(Domain::Square, Manufactured::SinSin, levels(400, 3));
    let o = r.order_l2.unwrap();
    assert!(o >= 1.8, "order {o}");
}

#[test]
fn lshape_corner_singularity_converges_at_its_reduced_order() {
    let r = study(Domain::LShape, Manufactured::LShapeCorner, levels(400, 3));
    let o = r.order_l2.unwrap();
    assert!((o - 4.0 / 3.0).abs() <= 0.15, "order {o}, theory 4/3");
    // The max error sits at the corner and converges more slowly still (about h^{2/3}).
    assert!(r.order_max.unwrap() < o);
}

#[test]
fn domain_with_a_hole_converges_at_second_order() {
    let m = refined_domain(Domain::Holed, 2000, 1);
    // Not simply connected: Euler characteristic V - E + F = 0.
    assert_eq!(m.topology.euler_characteristic(), 0);
    let r = study(Domain::Holed, Manufactured::LogRadius, levels(500, 3));
    let o = r.order_l2.unwrap();
    assert!(o >= 1.8, "order {o}");
}

/// The weighted stars from the weighted circumcenter computed directly (a 2×2 linear solve),
/// then distances: `⋆1(e) = Σ h/L` with `h` the signed distance of the center from the edge's
/// line, `⋆0(i) += ½ d_ij h` with `d_ij` the signed distance from `x_i` to the foot of the
/// center on the edge. No shared code with `hodge_stars`.
fn independent_stars(m: &LabeledMesh) -> (Vec<f64>, Vec<f64>) {
    let topo = &m.topology;
    let mut s0 = vec![0.0; m.n_vertices()];
    let mut s1 = vec![0.0; topo.n_edges()];
    for t in topo.triangle_ids() {
        let v = topo.triangle(t);
        let x = v.map(|v| m.point(v));
        let w = v.map(|v| m.weight(v));
        // 2 (x_b - x_a) · c = |x_b|² - |x_a|² - (w_b - w_a), for b = 1, 2 against a = 0.
        let row = |b: usize| {
            let (a0, a1) = (2.0 * (x[b][0] - x[0][0]), 2.0 * (x[b][1] - x[0][1]));
            let r = (x[b][0].powi(2) + x[b][1].powi(2)) - (x[0][0].powi(2) + x[0][1].powi(2)) - (w[b] - w[0]);
            (a0, a1, r)
        };
        let ((a, b, e), (c, d, f)) = (row(1), row(2));
        let det = a * d - b * c;
        let cc = [(e * d - b * f) / det, (a * f - e * c) / det];
        let edges = topo.triangle_edges(t);
        for k in 0..3 {
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            let (p, q, o) = (x[i], x[j], x[k]);
            let len = ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt();
            let tdir = [(q[0] - p[0]) / len, (q[1] - p[1]) / len];
            let mut nrm = [-tdir[1], tdir[0]];
            // Orient the normal towards the opposite vertex.
            if (o[0] - p[0]) * nrm[0] + (o[1] - p[1]) * nrm[1] < 0.0 {
                nrm = [-nrm[0], -nrm[1]];
            }
            let h = (cc[0] - p[0]) * nrm[0] + (cc[1] - p[1]) * nrm[1];
            let d_i = (cc[0] - p[0]) * tdir[0] + (cc[1] - p[1]) * tdir[1];
            s1[edges[k].index()] += h / len;
            s0[v[i].index()] += 0.5 * d_i * h;
            s0[v[j].index()] += 0.5 * (len - d_i) * h;
        }
    }
    (s0, s1)
}

fn with_weights(m: &LabeledMesh, scale: f64, seed: u64) -> LabeledMesh {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut w = m.clone();
    for x in w.labels.weights.iter_mut() {
        *x = rng.random_range(0.0..1.0) * scale;
    }
    w
}

#[test]
fn weighted_stars_match_an_independent_assembly() {
    let m = refined_domain(Domain::Square, 600, 3);
    let h2 = 1.0 / m.n_vertices() as f64; // squared mean spacing
    for scale in [0.0, 0.01 * h2, 0.1 * h2] {
        let mw = with_weights(&m, scale, 11);
        let s = hodge_stars::<f64>(&mw).unwrap();
        let (s0, s1) = independent_stars(&mw);
        let d0 = s.star0.iter().zip(&s0).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        let d1 = s.star1.iter().zip(&s1).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        let max0 = s0.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        println!("weights up to {scale:.2e}: max |Δ⋆0| = {d0:.2e} (of {max0:.2e}), max |Δ⋆1| = {d1:.2e}");
        assert!(d0 < 1e-12 * (1.0 + max0) * 100.0 && d1 < 1e-9, "{d0:e} {d1:e}");
    }
}

#[test]
fn weights_perturb_the_quadratic_problems_exactness_linearly() {
    // Unweighted, x² + y² is reproduced exactly (the dual edge crosses the primal edge at its
    // midpoint). With weights the crossing moves by (w_i - w_j)/(2L), and the error follows.
    let m = refined_domain(Domain::Square, 800, 4);
    let h2 = 1.0 / m.n_vertices() as f64;
    let mut errs = Vec::new();
    for scale in [0.0, 0.01 * h2, 0.02 * h2, 0.04 * h2] {
        let mw = with_weights(&m, scale, 21);
        let s = hodge_stars::<f64>(&mw).unwrap();
        let sol = solve_manufactured(&mw, &s, Manufactured::Quadratic).unwrap();
        let e = hotmesh::dec::error_norms(&mw, &s, &sol.u, Manufactured::Quadratic);
        println!("x²+y², weights uniform in [0, {:.3}·h²): max error {:.3e}, L2 {:.3e}", scale / h2, e.max, e.l2_abs);
        errs.push(e.max);
    }
    assert!(errs[0] < 1e-11, "unweighted must be exact: {}", errs[0]);
    assert!(errs[1] > 1e3 * errs[0].max(1e-15), "weights must show: {errs:?}");
    for k in 1..3 {
        let ratio = errs[k + 1] / errs[k];
        assert!((1.7..2.3).contains(&ratio), "doubling the weights should double the error: {errs:?}");
    }
}

#[test]
fn hull_slivers_are_explained() {
    // Uniform random points: thin triangles along the convex hull put circumcenters outside.
    let m = random_square(2000, 8);
    let s = hodge_stars::<f64>(&m).unwrap();
    let sum = StarSummary::new(&m, &s);
    for n in &sum.notes {
        println!("{n}");
    }
    assert!((sum.star0_sum - sum.mesh_area).abs() < 1e-12);
    assert!(sum.nonpositive_star1_boundary > 0 && sum.max_outside_distance > 0.0);
    assert!(sum.star0_abs_sum > sum.mesh_area);
    assert!(sum.notes.iter().any(|n| n.contains("outside the mesh")));
    // A refined quality mesh of the square has no circumcenter outside.
    let q = refined_domain(Domain::Square, 2000, 8);
    let sq = StarSummary::new(&q, &hodge_stars::<f64>(&q).unwrap());
    println!("refined square: {} boundary ⋆1 ≤ 0, Σ|⋆0|/area = {}", sq.nonpositive_star1_boundary, sq.star0_abs_sum / sq.mesh_area);
    assert_eq!(sq.max_outside_distance, 0.0);
}

/// The built-in problems written in the expression language give the same `u` and the same
/// `f = −Δu` (both from dual numbers, one through the parser): the expression path computes what
/// the named problems do.
#[test]
fn builtin_problems_written_as_expressions_agree() {
    use hotmesh::dec::expr::Expr;
    use hotmesh::dec::{Manufactured, Solution};
    let cases = [
        (Manufactured::Quadratic, "x^2 + y^2"),
        (Manufactured::SinSin, "sin(pi*x) * sin(pi*y)"),
        (Manufactured::Harmonic, "sin(pi*x) * sinh(pi*y) / sinh(pi)"),
        (Manufactured::LShapeCorner, "r^(2/3) * sin(2*theta/3)"),
        (Manufactured::LogRadius, "log(r)"),
    ];
    for (m, text) in cases {
        let e: Expr = text.parse().unwrap();
        for p in [[0.3, 0.7], [-0.45, 0.2], [-0.6, -0.35], [0.8, 0.05]] {
            let (u0, u1) = (Solution::u(&m, p), e.u(p));
            let (f0, f1) = (Solution::f(&m, p), e.f(p));
            assert!((u0 - u1).abs() <= 1e-14 * (1.0 + u0.abs()), "{text} at {p:?}: u {u0} vs {u1}");
            assert!((f0 - f1).abs() <= 1e-11 * (1.0 + f0.abs()), "{text} at {p:?}: f {f0} vs {f1}");
        }
    }
}

/// `Solution::hessian_norm` from second-order jets against Hessians derived by hand (ln r:
/// `|∇²u|_F = √2/r²`; `x²y`: `√(4y² + 8x²)`), and `hessian_graded_spacing` grading as
/// `|∇²u|^{-γ}` between its clamps: for ln r around the holed square's hole, `h ∝ r^{2γ}`.
#[test]
fn hessian_norms_and_the_graded_spacing_follow_the_solution() {
    use hotmesh::dec::{hessian_graded_spacing, Problem, Solution};
    let polynomial = Problem::Expr("x^2*y".parse().unwrap());
    for p in [[0.3, 0.4], [-0.7, 0.2], [0.5, -0.9], [1.1, 0.05]] {
        let r2 = p[0] * p[0] + p[1] * p[1];
        let ln_r = Manufactured::LogRadius.hessian_norm(p);
        assert!((ln_r - 2f64.sqrt() / r2).abs() <= 1e-12 * ln_r, "{p:?}: {ln_r}");
        let want = (4.0 * p[1] * p[1] + 8.0 * p[0] * p[0]).sqrt();
        assert!((polynomial.hessian_norm(p) - want).abs() <= 1e-12 * want, "{p:?}");
    }
    let mesh = hotmesh::dec::refined_domain(Domain::Holed, 600, 2);
    let r: Vec<f64> = mesh.labels.points.iter().map(|p| p[0].hypot(p[1])).collect();
    let (a, b) = (r.iter().cloned().fold(f64::INFINITY, f64::min), r.iter().cloned().fold(0.0, f64::max));
    assert!(b / a > 4.0, "the mesh spans radii {a} to {b}");
    for gamma in [1.0 / 3.0, 0.5] {
        let h = hessian_graded_spacing(&mesh, &Manufactured::LogRadius, gamma);
        let expected = |v: usize| (2f64.sqrt() / (r[v] * r[v])).powf(-gamma);
        let mut order: Vec<usize> = (0..h.len()).collect();
        order.sort_by(|&i, &j| h[i].total_cmp(&h[j]));
        // The median vertex is inside the clamps by construction: it fixes the scale.
        let k = order[h.len() / 2];
        let (median, scale) = (h[k], h[k] / expected(k));
        let mut graded = 0;
        for (v, &hv) in h.iter().enumerate() {
            assert!(hv >= median / 4.0 && hv <= 4.0 * median);
            if hv > median / 4.0 && hv < 4.0 * median {
                assert!((hv - scale * expected(v)).abs() <= 1e-9 * hv, "γ {gamma}, vertex {v}: {hv} against {}", scale * expected(v));
                graded += 1;
            }
        }
        assert!(graded > h.len() / 2, "only {graded} of {} vertices inside the clamps", h.len());
    }
}
