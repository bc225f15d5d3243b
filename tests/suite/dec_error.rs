//! The adjoint gradient of the DEC error (`dec::dec_error`) against an independent derivative:
//! the whole pipeline (stars, dense assembly, Gaussian elimination, the error sum) run in
//! forward dual numbers along a direction, on small meshes, for positions (boundary vertices
//! included: their Dirichlet data moves with them) and weights; and against central
//! differences on a 2k-vertex mesh. The problems include a user's expression
//! (`optimize --exact`), whose `∇u` and `∇f` come from the expression's own dual numbers.

use hotmesh::dec::{
    dec_error, dec_error_gradient, refined_domain, triangle_stars, unit_square_mesh, DecErrorGoal, Domain, ErrorNorm,
    Manufactured, Problem, Solution,
};
use hotmesh::mesh::LabeledMesh;
use num_dual::{Dual64, DualNum};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

/// `J` at `(x + t dx, w + t dw)` with `t` a dual number: the derivative along `(dx, dw)`, from
/// a dense solve that shares nothing with the library's sparse one but the star kernel.
fn directional(mesh: &LabeledMesh, goal: &DecErrorGoal, dx: &[[f64; 2]], dw: &[f64]) -> Dual64 {
    let n = mesh.n_vertices();
    let t = Dual64::from_re(0.0).derivative();
    let p: Vec<[Dual64; 2]> = (0..n)
        .map(|v| {
            let q = mesh.labels.points[v];
            [t * dx[v][0] + q[0], t * dx[v][1] + q[1]]
        })
        .collect();
    let w: Vec<Dual64> = (0..n).map(|v| t * dw[v] + mesh.labels.weights[v]).collect();
    let topo = &mesh.topology;
    let mut star0 = vec![Dual64::from_re(0.0); n];
    let mut star1 = vec![Dual64::from_re(0.0); topo.n_edges()];
    for tid in topo.triangle_ids() {
        let tri = topo.triangle(tid);
        let ts = triangle_stars(&tri.map(|v| p[v.index()]), &tri.map(|v| w[v.index()])).unwrap();
        let edges = topo.triangle_edges(tid);
        for k in 0..3 {
            star1[edges[k].index()] += ts.star1[k];
            star0[tri[k].index()] += ts.star0[k];
        }
    }
    let boundary = topo.boundary_vertex_mask();
    let interior: Vec<usize> = (0..n).filter(|&v| !boundary[v]).collect();
    let mut index = vec![usize::MAX; n];
    for (k, &v) in interior.iter().enumerate() {
        index[v] = k;
    }
    let m = interior.len();
    let zero = Dual64::from_re(0.0);
    let mut a = vec![vec![zero; m]; m];
    let mut b: Vec<Dual64> = interior
        .iter()
        .map(|&v| star0[v] * goal.problem.f_at(p[v][0], p[v][1]))
        .collect();
    for (e, [i, j]) in topo.edges().iter().enumerate() {
        let (i, j, s) = (i.index(), j.index(), star1[e]);
        for (x, y) in [(i, j), (j, i)] {
            if index[x] == usize::MAX {
                continue;
            }
            a[index[x]][index[x]] += s;
            if index[y] == usize::MAX {
                b[index[x]] += s * goal.problem.u_at(p[y][0], p[y][1]);
            } else {
                a[index[x]][index[y]] -= s;
            }
        }
    }
    // Gaussian elimination without pivoting (the matrix is SPD).
    for c in 0..m {
        for r in c + 1..m {
            let f = a[r][c] / a[c][c];
            if f.re == 0.0 && f.eps == 0.0 {
                continue;
            }
            for k in c..m {
                let d = f * a[c][k];
                a[r][k] -= d;
            }
            let d = f * b[c];
            b[r] -= d;
        }
    }
    let mut u = vec![zero; m];
    for r in (0..m).rev() {
        let mut s = b[r];
        for k in r + 1..m {
            s -= a[r][k] * u[k];
        }
        u[r] = s / a[r][r];
    }
    let mut j = zero;
    if goal.norm == ErrorNorm::Field {
        // ∫ (Π u_h − u)² in duals.
        let mut nodal: Vec<Dual64> = (0..n).map(|v| goal.problem.u_at(p[v][0], p[v][1])).collect();
        for (k, &v) in interior.iter().enumerate() {
            nodal[v] = u[k];
        }
        // The library's degree-5 rule (the derivatives, not the rule, are under test).
        let rule = hotmesh::dec::norms::radon7();
        for tri in topo.triangles() {
            let [q0, q1, q2] = tri.map(|v| p[v.index()]);
            let area2 = (q1[0] - q0[0]) * (q2[1] - q0[1]) - (q1[1] - q0[1]) * (q2[0] - q0[0]);
            let area = if area2.re < 0.0 { -area2 } else { area2 } * 0.5;
            for (l, w) in rule {
                let y = [0, 1].map(|c| q0[c] * l[0] + q1[c] * l[1] + q2[c] * l[2]);
                let r = nodal[tri[0].index()] * l[0] + nodal[tri[1].index()] * l[1] + nodal[tri[2].index()] * l[2]
                    - goal.problem.u_at(y[0], y[1]);
                j += area * r * r * w;
            }
        }
        return j;
    }
    for (k, &v) in interior.iter().enumerate() {
        let e = u[k] - goal.problem.u_at(p[v][0], p[v][1]);
        let phi = match goal.norm {
            ErrorNorm::L2 => e * e,
            ErrorNorm::Power(q) => (if e.re < 0.0 { -e } else { e }).powi(q as i32),
            ErrorNorm::Field => unreachable!(),
        };
        j += star0[v] * phi;
    }
    j
}

fn with_weights(mesh: &LabeledMesh, scale: f64, seed: u64) -> LabeledMesh {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut m = mesh.clone();
    for w in &mut m.labels.weights {
        *w = scale * rng.random_range(-1.0..1.0);
    }
    m
}

#[test]
fn adjoint_gradient_equals_the_dual_number_derivative_of_a_dense_solve() {
    let h = 1.0 / 5.0;
    let meshes = [
        ("jittered square", unit_square_mesh(5, 0.3, 3)),
        ("weighted square", with_weights(&unit_square_mesh(5, 0.3, 4), 0.02 * h * h, 9)),
    ];
    let problems = [
        Problem::Builtin(Manufactured::SinSin),
        Problem::Builtin(Manufactured::Harmonic),
        Problem::Builtin(Manufactured::Quadratic),
        Problem::Expr("exp(x)*cos(2*y) + x*y^2".parse().unwrap()),
    ];
    for (name, mesh) in &meshes {
        let n = mesh.n_vertices();
        for problem in &problems {
            for norm in [ErrorNorm::L2, ErrorNorm::Power(4), ErrorNorm::Field] {
                let goal = DecErrorGoal { problem: problem.clone(), norm };
                let g = dec_error_gradient(mesh, &goal, None).unwrap();
                let scale = g.grad_x.iter().flatten().chain(&g.grad_w).fold(0.0f64, |a, b| a.max(b.abs()));
                // Every component: the unit directions, positions then weights.
                for v in 0..n {
                    for c in 0..3 {
                        let (mut dx, mut dw) = (vec![[0.0; 2]; n], vec![0.0; n]);
                        if c < 2 {
                            dx[v][c] = 1.0;
                        } else {
                            dw[v] = 1.0;
                        }
                        let d = directional(mesh, &goal, &dx, &dw);
                        let adjoint = if c < 2 { g.grad_x[v][c] } else { g.grad_w[v] };
                        assert!(
                            (d.eps - adjoint).abs() <= 1e-9 * scale + 1e-14,
                            "{name}, {problem:?}, {norm:?}, vertex {v} component {c}: dual {} adjoint {adjoint}",
                            d.eps
                        );
                        if v == 0 && c == 0 {
                            assert!(
                                (d.re - g.value).abs() <= 1e-10 * g.value.abs() + 1e-25,
                                "J: dense {} sparse {}",
                                d.re,
                                g.value
                            );
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn adjoint_gradient_agrees_with_central_differences_on_a_2k_mesh() {
    let mesh = refined_domain(Domain::LShape, 2000, 5);
    assert!(mesh.n_vertices() > 1500, "{}", mesh.n_vertices());
    for norm in [ErrorNorm::L2, ErrorNorm::Field] {
        let goal = DecErrorGoal {
            problem: Problem::Builtin(Manufactured::LShapeCorner),
            norm,
        };
        let fixed = mesh.topology.boundary_vertex_mask();
        let g = dec_error_gradient(&mesh, &goal, Some(&fixed)).unwrap();
        assert_eq!(g.value, dec_error(&mesh, &goal).unwrap());
        let free: Vec<usize> = (0..mesh.n_vertices()).filter(|&v| !fixed[v]).collect();
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let ell = (3.0 / mesh.n_vertices() as f64).sqrt();
        for _ in 0..12 {
            let v = free[rng.random_range(0..free.len())];
            for c in 0..3 {
                // Central differences in x, y (step 1e-6 ℓ) and in the weight (step 1e-6 ℓ²).
                let (step, adjoint) = if c < 2 {
                    (1e-6 * ell, g.grad_x[v][c])
                } else {
                    (1e-6 * ell * ell, g.grad_w[v])
                };
                let at = |s: f64| {
                    let mut m = mesh.clone();
                    if c < 2 {
                        m.labels.points[v][c] += s;
                    } else {
                        m.labels.weights[v] += s;
                    }
                    dec_error(&m, &goal).unwrap()
                };
                let fd = (at(step) - at(-step)) / (2.0 * step);
                let scale = if c < 2 {
                    &g.grad_x.iter().flatten().copied().collect::<Vec<_>>()
                } else {
                    &g.grad_w
                };
                let tol = 1e-5 * scale.iter().fold(0.0f64, |a, b| a.max(b.abs()));
                assert!(
                    (fd - adjoint).abs() <= tol,
                    "vertex {v} component {c}: fd {fd:e} adjoint {adjoint:e}"
                );
            }
        }
        // A fixed vertex has no position gradient; a free one usually does.
        assert!(fixed.iter().zip(&g.grad_x).all(|(f, d)| !f || *d == [0.0; 2]));
        assert!(g.grad_x.iter().any(|d| d[0] != 0.0));
    }
}
