//! The methods of `optimize --method`: nsh's line search on E_RT, its connectivity moves,
//! the smoothers, the domain rules (boundary fixed, L-shape kept), determinism.

use crate::common;

use hotmesh::energy::{energy, EnergySpec, Star};
use hotmesh::mesh::LabeledMesh;
use hotmesh::optimize::line_search::SearchRule;
use hotmesh::optimize::study_meshes::{study_mesh, StudyMesh};
use hotmesh::optimize::{hot_loop, optimize, optimize_until, Method, MethodOptions, NshStart, Objective, StepDirection, StopReason};
use hotmesh::regular::check;
use hotmesh::testmeshes::random_delaunay;

fn small(method: Method) -> MethodOptions {
    let mut o = MethodOptions::new(method, EnergySpec::formula(Star::Star1));
    o.iters = common::scaled(12) as usize;
    o.smooth.iters = common::scaled(40) as usize;
    o
}

fn constrained_regular(m: &LabeledMesh) -> bool {
    let r = check(m);
    r.non_regular_edges.is_empty() && r.inverted_triangles.is_empty()
}

fn boundary_area(m: &LabeledMesh) -> f64 {
    m.topology.triangle_ids().map(|t| 0.5 * m.doubled_signed_area(t)).sum()
}

#[test]
fn every_accepted_nsh_step_satisfies_its_logged_line_search_conditions() {
    let mesh = study_mesh(StudyMesh::RandomSquare, 150, 3).unwrap();
    let mut o = small(Method::Nsh);
    o.nsh_start = NshStart::Input;
    let lo = o.loop_options();
    let r = hot_loop(&mesh, &lo).unwrap();
    let (c1, c2) = (lo.wolfe.c1, lo.wolfe.c2);
    let mut moved = 0;
    let mut crossed = 0;
    for it in &r.history {
        for s in &it.steps {
            assert_eq!(s.objective, Objective::Regular);
            if s.direction == StepDirection::None {
                continue;
            }
            moved += 1;
            assert!(s.step > 0.0 && s.dir_deriv < 0.0);
            // Sufficient decrease of E_RT, the function the search evaluated.
            common::assert_sufficient_decrease(it.iter, s.energy_after, s, c1);
            match s.rule {
                SearchRule::StrongWolfe => assert!(s.strong_wolfe && s.final_deriv.abs() <= c2 * s.dir_deriv.abs()),
                SearchRule::SufficientDecrease | SearchRule::Armijo => assert!(!s.strong_wolfe),
                SearchRule::None => panic!("a step without a rule"),
            }
            if s.topology_changed {
                crossed += 1;
            }
        }
        // The row of the iteration reports what the steps did.
        assert_eq!(it.row.flips, it.steps.iter().map(|s| s.flips).sum::<usize>());
        assert_eq!(it.row.inverted, 0);
    }
    assert!(moved > 0, "no step taken");
    println!("{moved} steps, {crossed} crossed a flip");
    assert!(constrained_regular(&r.mesh));
}

#[test]
fn moves_are_accepted_only_when_e_rt_drops_and_keep_the_vertex_count() {
    let mesh = study_mesh(StudyMesh::RandomSquare, 200, 5).unwrap();
    let spec = EnergySpec::formula(Star::Star1);
    let fixed = mesh.topology.boundary_vertex_mask();
    // Generous thresholds so that there are candidates on a random mesh.
    let mo = hotmesh::optimize::MoveOptions { collapse_ratio: 0.5, hidden_ratio: 0.4, max_per_iter: 12, ..Default::default() };
    let start = hotmesh::optimize::Retriangulator::Domain.apply(&mesh, &mesh.labels).unwrap().0;
    let (out, rep) = hotmesh::optimize::moves::apply_moves(&start, &fixed, &spec, hotmesh::optimize::Retriangulator::Domain, &mo).unwrap();
    assert!(!rep.attempts.is_empty(), "no candidate");
    for a in &rep.attempts {
        if a.accepted {
            assert!(a.energy_after < a.energy_before, "{a:?}");
        }
        assert!(a.reinserted);
    }
    let accepted = rep.attempts.iter().filter(|a| a.accepted).count();
    assert_eq!(accepted, rep.accepted());
    assert_eq!(rep.insertions, rep.accepted());
    assert_eq!(out.n_vertices(), mesh.n_vertices());
    assert!(out.topology.unreferenced_vertices().is_empty(), "vertex count kept: nothing hidden");
    assert_eq!(out.n_triangles(), start.n_triangles());
    assert!(constrained_regular(&out));
    let e0 = energy::<f64>(&start, &spec).unwrap();
    let e1 = energy::<f64>(&out, &spec).unwrap();
    assert!(e1 <= e0);
    if accepted > 0 {
        assert!(e1 < e0);
    }
    println!("{} attempts, {accepted} accepted: {e0} -> {e1}", rep.attempts.len());
    // Fixed vertices are never moved.
    for (v, &f) in fixed.iter().enumerate() {
        if f {
            assert_eq!(out.labels.points[v], mesh.labels.points[v]);
        }
    }
}

#[test]
fn nsh_defaults_on_uniform_random_points_end_positive_with_nothing_hidden() {
    // The Delaunay mesh of uniform random points has sliver hull triangles; with free boundary
    // weights the old loop ran to a negative energy with hidden vertices.
    let mesh = random_delaunay(2, 300, 0.0).unwrap();
    let r = optimize(&mesh, &small(Method::Nsh), &mut |_| {}).unwrap();
    // The objective (★1) and ★2 end positive. ★0 is not asserted: it is printed for the input
    // and the result, since the fixed hull vertices keep the input's sliver hull triangles.
    for star in Star::ALL {
        let e = energy::<f64>(&r.mesh, &EnergySpec::formula(star)).unwrap();
        let e_in = energy::<f64>(&mesh, &EnergySpec::formula(star)).unwrap();
        println!("★{star:?}-HOT: input {e_in:e}, nsh {e:e}");
        if star != Star::Star0 {
            assert!(e > 0.0, "★{star:?}-HOT = {e}");
        }
    }
    assert_eq!(r.hidden, 0);
    assert!(constrained_regular(&r.mesh));
    assert!(check(&r.mesh).regular, "the domain is convex: regular outright");
    assert!(r.final_energy < r.initial_energy);
}

#[test]
fn every_method_keeps_the_domain_and_the_boundary_and_never_folds() {
    for kind in [StudyMesh::UnitLShape, StudyMesh::JitteredGrid] {
        let mesh = study_mesh(kind, 200, 7).unwrap();
        let area = boundary_area(&mesh);
        let boundary = mesh.topology.boundary_vertex_mask();
        let spec = EnergySpec::formula(Star::Star1);
        let e_in = energy::<f64>(&mesh, &spec).unwrap();
        for method in Method::ALL {
            let r = optimize(&mesh, &small(method), &mut |_| {}).unwrap();
            let m = &r.mesh;
            assert!((boundary_area(m) - area).abs() < 1e-12, "{kind:?} {method:?}: the domain changed");
            assert!(constrained_regular(m), "{kind:?} {method:?}");
            assert_eq!(m.n_vertices(), mesh.n_vertices());
            assert!(m.topology.unreferenced_vertices().is_empty());
            for (v, &b) in boundary.iter().enumerate() {
                if b {
                    assert_eq!(m.labels.points[v], mesh.labels.points[v], "{kind:?} {method:?}: boundary vertex {v} moved");
                    assert_eq!(m.labels.weights[v], mesh.labels.weights[v], "{kind:?} {method:?}: boundary weight {v} changed");
                }
            }
            assert!(r.rows.iter().all(|row| row.inverted == 0));
            // The result's topology is the one its arrays give when read back (the smoothers
            // number edges by history inside the run and restore this numbering at the end),
            // so ⋆1 and every per-edge array come out in the order of a reloaded mesh.
            let triangles: Vec<[usize; 3]> = m.topology.triangles().iter().map(|t| t.map(|v| v.index())).collect();
            let reread = LabeledMesh::from_arrays(&m.labels.points, Some(&m.labels.weights), &triangles).unwrap();
            assert!(*reread.topology == *m.topology, "{kind:?} {method:?}: the topology is not the one its arrays give");
            println!("{kind:?} {method:?}: {e_in:.6e} -> {:.6e} ({} rows)", r.final_energy, r.rows.len());
            if matches!(method, Method::Hot | Method::Nsh) {
                assert!(r.final_energy < e_in, "{kind:?} {method:?}");
            }
        }
    }
}

#[test]
fn nsh_with_the_best_start_is_at_most_every_start() {
    let mesh = study_mesh(StudyMesh::JitteredGrid, 150, 9).unwrap();
    let r = optimize(&mesh, &small(Method::Nsh), &mut |_| {}).unwrap();
    // The input, its ★0 descent (nsh's cold start), Lloyd's and ODT's results.
    assert_eq!(r.start_energies.len(), 4);
    let fin = r.final_objective.unwrap();
    for (name, e) in &r.start_energies {
        assert!(fin <= *e, "final {fin} above the {name} start {e}");
    }
    let best = r.start_energies.iter().map(|s| s.1).fold(f64::INFINITY, f64::min);
    let chosen = r.start_energies.iter().find(|s| Some(&s.0) == r.start.as_ref()).unwrap().1;
    assert_eq!(chosen, best);
}

#[test]
fn methods_are_deterministic_on_any_thread_count() {
    let mesh = study_mesh(StudyMesh::RandomSquare, 120, 4).unwrap();
    let bits = |m: &LabeledMesh| -> Vec<u64> { m.labels.points.iter().flat_map(|p| p.map(f64::to_bits)).chain(m.labels.weights.iter().map(|w| w.to_bits())).collect() };
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    for method in [Method::Nsh, Method::Lloyd] {
        let o = small(method);
        let a = optimize(&mesh, &o, &mut |_| {}).unwrap();
        let b = pool.install(|| optimize(&mesh, &o, &mut |_| {}).unwrap());
        assert_eq!(bits(&a.mesh), bits(&b.mesh), "{method:?}");
        assert_eq!(a.mesh.topology.triangles(), b.mesh.topology.triangles());
    }
}

#[test]
fn the_retriangulation_study_counts_what_the_logs_say() {
    use hotmesh::study::retriangulation::{run_retriangulation_study, RetriangulationOptions};
    let o = RetriangulationOptions {
        meshes: vec![StudyMesh::UnitLShape],
        sizes: vec![150],
        methods: vec![Method::Hot, Method::Lloyd],
        iters: 4,
        perturbations: 2,
        ..Default::default()
    };
    let r = run_retriangulation_study(&o).unwrap();
    // hot: f- and t-driven from the input, then the perturbed starts; lloyd: one run per start.
    assert_eq!(r.runs.iter().filter(|x| x.method == "hot").count(), 2 + 2);
    assert_eq!(r.runs.iter().filter(|x| x.method == "lloyd").count(), 1 + 2);
    for run in &r.runs {
        assert!(run.raised + run.lowered <= run.flipping_iterations, "{run:?}");
        assert!(run.judged.hot1.is_finite() && run.judged.hot1 > 0.0);
        assert_eq!(run.judged.inverted, 0);
        if run.method == "lloyd" {
            assert_eq!(run.flipping_iterations, 0, "the smoothers take no line search");
        }
    }
    for m in &r.minima {
        assert_eq!(m.starts, 1 + 2);
        assert!(m.distinct >= 1 && m.distinct <= m.starts);
        assert!(m.hot1_min <= m.hot1_max && m.l2_min <= m.l2_max);
    }
    // Same options, same report (seeded perturbations, deterministic methods).
    let again = run_retriangulation_study(&o).unwrap();
    let finals = |r: &hotmesh::study::retriangulation::RetriangulationReport| r.runs.iter().map(|x| x.judged.hot1.to_bits()).collect::<Vec<_>>();
    assert_eq!(finals(&r), finals(&again));
    let md = r.to_markdown("test");
    assert!(md.contains("## Q1") && md.contains("## Q2") && md.contains("## Q3"));
}

/// Laplacian smoothing's fixed point: once the smoother stops (no vertex moves more than its
/// tolerance), every free vertex sits at the mean of its neighbours in the final mesh, up to a
/// small multiple of the stopping tolerance, and the mesh is smoother than the input.
#[test]
fn laplacian_smoothing_ends_with_every_free_vertex_at_its_neighbours_mean() {
    let mesh = study_mesh(StudyMesh::JitteredGrid, 200, 3).unwrap();
    let mut o = MethodOptions::new(Method::Laplacian, EnergySpec::formula(Star::Star1));
    o.smooth.iters = 2000;
    let r = optimize(&mesh, &o, &mut |_| {}).unwrap();
    let m = &r.mesh;
    let h = m.topology.edge_ids().map(|e| {
        let [a, b] = m.topology.edge(e).map(|x| m.point(x));
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
    }).sum::<f64>() / m.topology.n_edges() as f64;
    let fixed = m.topology.boundary_vertex_mask();
    let mut worst = 0.0f64;
    for v in (0..m.n_vertices()).filter(|&v| !fixed[v]) {
        let mut nb: Vec<usize> = m.topology.triangles().iter().filter(|t| t.iter().any(|x| x.index() == v)).flat_map(|t| t.map(|x| x.index())).filter(|&u| u != v).collect();
        nb.sort_unstable();
        nb.dedup();
        let mean = nb.iter().fold([0.0, 0.0], |s, &u| [s[0] + m.labels.points[u][0], s[1] + m.labels.points[u][1]]).map(|c| c / nb.len() as f64);
        let p = m.labels.points[v];
        worst = worst.max(((p[0] - mean[0]).powi(2) + (p[1] - mean[1]).powi(2)).sqrt() / h);
    }
    println!("laplacian: {} rows, worst distance to the neighbours' mean {worst:.2e} mean edge lengths", r.rows.len());
    assert!(r.rows.len() < 2000, "the smoother did not converge in 2000 iterations");
    assert!(worst < 1e-3, "a free vertex is {worst:.2e} mean edge lengths from its neighbours' mean");
    assert!(r.final_energy < r.initial_energy);
}

/// An observer that returns `Break` stops every method after that iteration (the Python
/// package's Ctrl-C): nsh in its warm start and in its descent, hot, and a smoother, each with
/// `StopReason::Interrupted`, exactly as many rows as the observer saw, and a valid mesh.
#[test]
fn an_observer_can_stop_every_method_between_iterations() {
    let mesh = study_mesh(StudyMesh::RandomSquare, 150, 3).unwrap();
    for (method, after) in [(Method::Nsh, 2), (Method::Nsh, 7), (Method::Hot, 2), (Method::Lloyd, 3)] {
        let mut o = small(method);
        o.nsh_start = NshStart::Lloyd;
        o.smooth.iters = 5;
        let mut seen = 0;
        let r = optimize_until(&mesh, &o, &mut |_: &hotmesh::optimize::IterRow| {
            seen += 1;
            if seen >= after { std::ops::ControlFlow::Break(()) } else { std::ops::ControlFlow::Continue(()) }
        })
        .unwrap();
        assert_eq!(r.reason, Some(StopReason::Interrupted), "{method:?} after {after}");
        assert_eq!((seen, r.rows.len()), (after, after), "{method:?}: the run went on after Break");
        assert!(check(&r.mesh).constrained_regular || method == Method::Hot, "{method:?}: {:?}", check(&r.mesh));
    }
}

/// `log_every` changes only which rows a smoother makes: for Lloyd and ODT, uniform and input
/// sizing, the mesh is the same bits, and the rows are those of `log_every = 1` at every 4th
/// iteration and the last, field for field (the wall time aside, `E(M)` included, measured
/// afresh where the row before was not made). `iterations_run` counts all 11 iterations.
#[test]
fn logging_every_kth_iteration_changes_only_the_rows() {
    use hotmesh::optimize::log::iterations_run;
    use hotmesh::optimize::sizing::Sizing;
    let mesh = study_mesh(StudyMesh::RandomSquare, 300, 5).unwrap();
    let fields = |r: &hotmesh::optimize::IterRow| {
        let mut v = serde_json::to_value(r).unwrap();
        v.as_object_mut().unwrap().remove("wall_s");
        v
    };
    for method in [Method::Lloyd, Method::Odt] {
        for sizing in [Sizing::Uniform, Sizing::Input] {
            let mut o = small(method);
            (o.smooth.iters, o.smooth.tol, o.smooth.sizing) = (11, 0.0, sizing.clone());
            let every = optimize(&mesh, &o, &mut |_| {}).unwrap();
            o.smooth.log_every = 4;
            let sparse = optimize(&mesh, &o, &mut |_| {}).unwrap();
            let what = format!("{method:?}, {sizing:?}");
            assert!(every.rows.iter().any(|r| r.flips > 0), "{what}: no flips, so the patched topology went untested");
            assert_eq!(sparse.mesh.labels, every.mesh.labels, "{what}");
            assert_eq!(sparse.mesh.topology.triangles(), every.mesh.topology.triangles(), "{what}");
            assert_eq!(sparse.rows.iter().map(|r| r.iter).collect::<Vec<_>>(), [3, 7, 10], "{what}");
            for r in &sparse.rows {
                assert_eq!(fields(r), fields(&every.rows[r.iter]), "{what}, iteration {}", r.iter);
            }
            assert_eq!((iterations_run(&sparse.rows), iterations_run(&every.rows), every.rows.len()), (11, 11, 11), "{what}");
        }
    }
}

/// `StepLimit::HalfInradius` (optimesh's safeguard): in one step of Lloyd and ODT no vertex
/// moves further than half the smallest inradius of its triangles, some vertex is held back
/// by it (the unlimited step moves further), and the result is a valid regular mesh.
#[test]
fn a_half_inradius_step_limit_caps_every_move() {
    use hotmesh::optimize::cells::inradius;
    use hotmesh::optimize::smooth::StepLimit;
    let mesh = study_mesh(StudyMesh::RandomSquare, 400, 7).unwrap();
    let cap: Vec<f64> = {
        let mut cap = vec![f64::INFINITY; mesh.n_vertices()];
        for (t, tri) in mesh.topology.triangles().iter().enumerate() {
            for v in tri {
                cap[v.index()] = cap[v.index()].min(0.5 * inradius(&mesh, t));
            }
        }
        cap
    };
    let moves = |m: &LabeledMesh| -> Vec<f64> {
        (0..m.n_vertices()).map(|v| (m.labels.points[v][0] - mesh.labels.points[v][0]).hypot(m.labels.points[v][1] - mesh.labels.points[v][1])).collect()
    };
    for method in [Method::Lloyd, Method::Odt] {
        let mut o = small(method);
        (o.smooth.iters, o.smooth.tol) = (1, 0.0);
        let free = optimize(&mesh, &o, &mut |_| {}).unwrap();
        o.smooth.step_limit = StepLimit::HalfInradius;
        let limited = optimize(&mesh, &o, &mut |_| {}).unwrap();
        let (free_moves, limited_moves) = (moves(&free.mesh), moves(&limited.mesh));
        for v in 0..mesh.n_vertices() {
            assert!(limited_moves[v] <= cap[v] * (1.0 + 1e-12), "{method:?}: vertex {v} moved {:e} > cap {:e}", limited_moves[v], cap[v]);
        }
        assert!((0..mesh.n_vertices()).any(|v| free_moves[v] > cap[v] * 1.01), "{method:?}: no step reached the cap, so it went untested");
        assert!(constrained_regular(&limited.mesh), "{method:?}");
    }
}

/// An observer can stop a smoother at an iteration that makes no row (`log_every` above 1:
/// the Python package's Ctrl-C without a callback). That iteration is then logged after all,
/// as the run's last row, and the run says it was interrupted.
#[test]
fn an_observer_can_stop_a_smoother_between_logged_rows() {
    use std::ops::ControlFlow;
    struct StopAtSecondUnlogged {
        unlogged: usize,
        rows: usize,
    }
    impl hotmesh::optimize::Observe for StopAtSecondUnlogged {
        fn row(&mut self, _: &hotmesh::optimize::IterRow) -> ControlFlow<()> {
            self.rows += 1;
            ControlFlow::Continue(())
        }
        fn unlogged(&mut self) -> ControlFlow<()> {
            self.unlogged += 1;
            if self.unlogged == 2 { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
        }
    }
    let mesh = study_mesh(StudyMesh::RandomSquare, 150, 3).unwrap();
    let mut o = small(Method::Lloyd);
    (o.smooth.iters, o.smooth.tol, o.smooth.log_every) = (50, 0.0, 100);
    let mut observer = StopAtSecondUnlogged { unlogged: 0, rows: 0 };
    let r = optimize_until(&mesh, &o, &mut observer).unwrap();
    assert_eq!(r.reason, Some(StopReason::Interrupted));
    assert_eq!((observer.unlogged, observer.rows), (2, 1));
    assert_eq!(r.rows.iter().map(|row| row.iter).collect::<Vec<_>>(), [1]);
    assert!(r.rows[0].after.is_finite() && r.rows[0].energy.is_finite());
    assert!(check(&r.mesh).constrained_regular, "{:?}", check(&r.mesh));
}

/// `--direction newton-cg` (issue 31): on a cold-started `hot` loop with the plain energy (exact
/// Hessian-vector products), truncated Newton reaches in 12 iterations an energy at least as
/// low as L-BFGS's after 40, its steps are Newton steps, and the result is a valid constrained
/// regular mesh. (One mesh: the energy is not convex, and over 27 generated meshes of 300 to
/// 20,000 vertices Newton ended lower than L-BFGS on 25; on two 300-vertex meshes it found a
/// minimum up to 0.3% higher.)
#[test]
fn newton_cg_converges_in_fewer_iterations_than_lbfgs() {
    use hotmesh::optimize::Direction;
    let mesh = hotmesh::generate::generate(&hotmesh::generate::Domain::Disk.into(), 300, 0.3, 2).unwrap();
    let run = |direction: Direction, iters: usize| {
        let mut o = MethodOptions::new(Method::Hot, EnergySpec::formula(Star::Star1));
        o.iters = iters;
        o.direction = direction;
        hot_loop(&mesh, &o.loop_options()).unwrap()
    };
    let lbfgs = run(Direction::Lbfgs { memory: 7 }, 40);
    let newton = run(Direction::NewtonCg { max_cg: 20 }, 12);
    assert!(newton.final_energy <= lbfgs.final_energy, "newton {} > lbfgs {}", newton.final_energy, lbfgs.final_energy);
    assert!(constrained_regular(&newton.mesh));
    let kinds: Vec<StepDirection> = newton.history.iter().flat_map(|it| it.steps.iter().map(|s| s.direction)).collect();
    assert!(kinds.iter().filter(|&&k| k == StepDirection::NewtonCg).count() * 2 >= kinds.len(), "{kinds:?}");
}

/// With a sizing field the products are differences of gradients; the descent still descends,
/// keeps the vertex count and the boundary.
#[test]
fn newton_cg_with_a_sizing_field_descends() {
    use hotmesh::optimize::Direction;
    let mesh = study_mesh(StudyMesh::JitteredGrid, 200, 4).unwrap();
    let mut o = small(Method::Nsh);
    o.nsh_start = NshStart::Input;
    o.direction = Direction::NewtonCg { max_cg: 10 };
    let r = optimize(&mesh, &o, &mut |_| {}).unwrap();
    assert!(r.final_energy < r.initial_energy);
    assert_eq!(r.mesh.n_vertices(), mesh.n_vertices());
    let fixed = mesh.topology.boundary_vertex_mask();
    assert!((0..mesh.n_vertices()).filter(|&v| fixed[v]).all(|v| r.mesh.labels.points[v] == mesh.labels.points[v]));
}

/// `dec-error` with an angle floor (`optimize --min-angle`): without one, the DEC error
/// accepts slivers; with a floor between the input's smallest angle and that run's, the descent
/// still lowers the error and every angle of its result is certainly at or above the floor.
/// Methods whose descent does not evaluate every trial mesh refuse a floor.
#[test]
fn dec_error_with_an_angle_floor_lowers_the_error_and_keeps_every_angle_above_the_floor() {
    use hotmesh::dec::{dec_error, unit_square_mesh, DecErrorGoal, ErrorNorm, Manufactured, Problem};
    use hotmesh::optimize::{log::angles, Goal, OptimizeError};
    let mesh = unit_square_mesh(12, 0.25, 2);
    let goal = DecErrorGoal { problem: Problem::Builtin(Manufactured::SinSin), norm: ErrorNorm::Field };
    let mut o = small(Method::DecError);
    o.iters = common::scaled(40) as usize;
    o.goal = Goal::DecError(goal.clone());
    o.nsh_start = NshStart::Input;
    let free = optimize(&mesh, &o, &mut |_| {}).unwrap();
    let (input_min, free_min) = (angles(&mesh).min_deg, angles(&free.mesh).min_deg);
    assert!(free_min < input_min - 2.0, "the floor would not bind: input {input_min}°, free run {free_min}°");
    let floor = 0.5 * (input_min + free_min);
    o.angle_floor_deg = Some(floor);
    let floored = optimize(&mesh, &o, &mut |_| {}).unwrap();
    let a = angles(&floored.mesh);
    assert!(a.inverted == 0 && a.min_deg - a.min_bound >= floor, "{}° ±{} below the floor {floor}°", a.min_deg, a.min_bound);
    let (j0, j) = (dec_error(&mesh, &goal).unwrap(), dec_error(&floored.mesh, &goal).unwrap());
    assert!(j < 0.9 * j0, "J {j0:e} -> {j:e}");
    let mut hot = small(Method::Hot);
    hot.angle_floor_deg = Some(20.0);
    assert!(matches!(optimize(&mesh, &hot, &mut |_| {}), Err(OptimizeError::Options(m)) if m.contains("nsh and dec-error")));
}
