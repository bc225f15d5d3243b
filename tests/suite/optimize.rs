//! The optimization loop of SPEC §6: Wolfe decrease on M', regularity after every rebuild,
//! determinism, fixed vertices, descent on a jittered grid, and the C14 study's bookkeeping.

use crate::common;
use hotmesh::energy::{energy, EnergySpec, Normalization, Star};
use hotmesh::optimize::{hot_loop, Direction, HotLoopOptions, HotLoopResult, StepDirection};
use hotmesh::study::{run_c14_study, C14StudyOptions};
use hotmesh::regular::check;
use hotmesh::testmeshes::{jittered_grid, random_delaunay};

fn assert_wolfe_history(r: &HotLoopResult, opts: &HotLoopOptions) {
    let c1 = opts.wolfe.c1;
    let mut moved = 0;
    for it in &r.history {
        for s in &it.steps {
            // Sufficient decrease on M' (the labeled abstract triangulation), from the record.
            common::assert_sufficient_decrease(it.iter, s.energy_trial, s, c1);
            assert!(s.energy_trial <= s.energy_before);
            if s.direction != StepDirection::None {
                assert!(s.step > 0.0 && s.dir_deriv < 0.0);
                moved += 1;
            }
            if s.strong_wolfe {
                assert!(s.final_deriv.abs() <= opts.wolfe.c2 * s.dir_deriv.abs());
            }
        }
    }
    assert!(moved > 0, "no step was taken");
}

#[test]
fn wolfe_decrease_and_regular_after_every_rebuild() {
    for (seed, spec) in [(1u64, EnergySpec::formula(Star::Star1)), (2, EnergySpec::theory(Star::Star1))] {
        let mesh = random_delaunay(seed, 30, 0.0).unwrap();
        let mut opts = HotLoopOptions::new(spec);
        opts.max_iters = 15;
        // Check every intermediate mesh: run one iteration at a time from the last result.
        let mut current = mesh.clone();
        for _ in 0..opts.max_iters {
            let mut one = opts.clone();
            one.max_iters = 1;
            let r = hot_loop(&current, &one).unwrap();
            let rep = check(&r.mesh);
            assert!(rep.regular, "seed {seed}: not regular after rebuild: {rep:?}");
            current = r.mesh;
        }
        let r = hot_loop(&mesh, &opts).unwrap();
        assert_wolfe_history(&r, &opts);
        assert!(check(&r.mesh).regular);
        println!(
            "seed {seed} {}: {} -> {} in {} iterations ({:?})",
            spec,
            r.initial_energy,
            r.final_energy,
            r.history.len(),
            r.reason
        );
    }
}

#[test]
fn steepest_descent_and_no_rebuild_keep_wolfe() {
    let mesh = random_delaunay(3, 25, 0.0).unwrap();
    let mut opts = HotLoopOptions::new(EnergySpec::formula(Star::Star1));
    opts.direction = Direction::SteepestDescent;
    opts.max_iters = 10;
    let r = hot_loop(&mesh, &opts).unwrap();
    assert_wolfe_history(&r, &opts);
    opts.retriangulate = false;
    opts.direction = Direction::Lbfgs { memory: 5 };
    let r = hot_loop(&mesh, &opts).unwrap();
    assert_wolfe_history(&r, &opts);
    assert_eq!(r.mesh.topology.triangles(), mesh.topology.triangles(), "no-rebuild mode keeps connectivity");
    for it in &r.history {
        for s in &it.steps {
            assert!(s.repair.is_none());
            assert_eq!(s.energy_after.to_bits(), s.energy_trial.to_bits());
        }
    }
}

#[test]
fn deterministic_bits() {
    let mesh = random_delaunay(7, 30, 0.0).unwrap();
    let mut opts = HotLoopOptions::new(EnergySpec::formula(Star::Star1));
    opts.max_iters = 10;
    let a = hot_loop(&mesh, &opts).unwrap();
    let b = hot_loop(&mesh, &opts).unwrap();
    assert_eq!(a.mesh, b.mesh);
    let bits = |r: &HotLoopResult| -> Vec<u64> {
        r.mesh.labels.points.iter().flat_map(|p| p.map(f64::to_bits)).chain(r.mesh.labels.weights.iter().map(|w| w.to_bits())).collect()
    };
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(a.history, b.history);
    // And on a one-thread pool.
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let c = pool.install(|| hot_loop(&mesh, &opts).unwrap());
    assert_eq!(bits(&a), bits(&c));
}

#[test]
fn fixed_vertices_do_not_move() {
    let mesh = random_delaunay(11, 30, 0.0).unwrap();
    let mut opts = HotLoopOptions::new(EnergySpec::theory(Star::Star1));
    opts.max_iters = 10;
    let r = hot_loop(&mesh, &opts).unwrap();
    let mut n_fixed = 0;
    for e in mesh.topology.boundary_edges() {
        for v in mesh.topology.edge(e) {
            assert!(r.fixed[v.index()]);
        }
    }
    for (v, &f) in r.fixed.iter().enumerate() {
        if f {
            n_fixed += 1;
            assert_eq!(r.mesh.labels.points[v], mesh.labels.points[v], "fixed vertex {v} moved");
        }
    }
    assert!(n_fixed >= 3);
    assert!(r.fixed.iter().any(|&f| !f));
    // Something free did move.
    assert!((0..mesh.n_vertices()).any(|v| r.mesh.labels.points[v] != mesh.labels.points[v]));
}

#[test]
fn jittered_grid_energy_goes_down() {
    let mesh = jittered_grid(5, 6, 6, 0.3, 0.0);
    for spec in [EnergySpec::formula(Star::Star1), EnergySpec::formula(Star::Star1).normalized(Normalization::Area2)] {
        let mut opts = HotLoopOptions::new(spec);
        opts.max_iters = 30;
        let r = hot_loop(&mesh, &opts).unwrap();
        let start = energy::<f64>(&hotmesh::regular::repair(&mesh).unwrap().0.mesh, &spec).unwrap();
        println!("jittered grid {spec}: {start} -> {} ({:?}, {} iterations)", r.final_energy, r.reason, r.history.len());
        assert!(r.final_energy < start, "{spec}: {} !< {start}", r.final_energy);
        assert!(check(&r.mesh).regular);
    }
}

#[test]
fn c14_study_counts_are_consistent() {
    let opts = C14StudyOptions { seeds: vec![1, 2, 3], max_iters: 15, q3_seeds: 1, q3_perturbations: 3, ..C14StudyOptions::default() };
    let rep = run_c14_study(&opts);
    println!("{}", rep.to_markdown());
    assert_eq!(rep.seeds, vec![1, 2, 3]);
    for fam in [&rep.formula, &rep.theory] {
        for c in [&fam.vs_extrapolated, &fam.vs_previous, &fam.hot_vs_extrapolated, &fam.hot_vs_previous] {
            assert!(c.raised <= c.compared);
            assert_eq!(c.raised + c.not_raised, c.compared);
            assert!((0.0..=1.0).contains(&c.fraction()));
            assert!(c.max_relative_increase >= c.mean_relative_increase || c.raised == 0);
        }
        assert!(fam.vs_extrapolated.compared <= fam.steps);
        assert_eq!(fam.vs_extrapolated.compared, fam.nonregular_steps);
        assert_eq!(fam.runs.len(), 3);
    }
    assert_eq!(rep.comparison.f_better + rep.comparison.t_better + rep.comparison.ties, 3);
    for q in &rep.minima {
        assert_eq!(q.final_hot.len(), 3);
        assert!(q.distinct >= 1 && q.distinct <= 3);
    }
    let json = serde_json::to_string(&rep).unwrap();
    assert!(json.contains("\"seeds\""));
}

/// The full study (a measurement, not a check): `cargo test --release --test suite --
/// --ignored --nocapture optimize::full_c14_study`. `HOTMESH_C14_WEIGHTS=0`: positions only;
/// `HOTMESH_C14_FIX_BOUNDARY_WEIGHTS=0` frees the boundary weights; `HOTMESH_C14_ITERS=N`; `HOTMESH_C14_JSON=path`.
#[test]
#[ignore]
fn full_c14_study() {
    let weights = std::env::var("HOTMESH_C14_WEIGHTS").map_or(true, |v| v != "0");
    let fix_bw = std::env::var("HOTMESH_C14_FIX_BOUNDARY_WEIGHTS").map_or(true, |v| v != "0");
    let max_iters = std::env::var("HOTMESH_C14_ITERS").ok().and_then(|v| v.parse().ok()).unwrap_or(60);
    let opts = C14StudyOptions { optimize_weights: weights, fix_boundary_weights: fix_bw, max_iters, ..C14StudyOptions::default() };
    let t = std::time::Instant::now();
    let rep = run_c14_study(&opts);
    println!("{}", rep.to_markdown());
    println!("({:.1} s)", t.elapsed().as_secs_f64());
    if let Ok(path) = std::env::var("HOTMESH_C14_JSON") {
        std::fs::write(path, serde_json::to_string_pretty(&rep).unwrap()).unwrap();
    }
}
