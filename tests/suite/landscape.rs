//! Sweeps, CSV, pictures and the approach classifier.

use hotmesh::energy::{Bounded, EnergySpec, Star};
use hotmesh::plot::{contour_map, curve_plot, ContourOptions, CurveOptions, Overlay, Series};
use hotmesh::landscape::*;
use hotmesh::scalar::{Exact, Mpfr256, Scalar};
use hotmesh::testmeshes::{fig51, FIG51_FREE};

const F1: EnergySpec = EnergySpec::formula(Star::Star1);

#[test]
fn linspace_hits_its_grid_values_exactly() {
    let xs = linspace(-2.0, 2.0, 41);
    assert_eq!(xs[20], 0.0);
    assert_eq!(xs[0], -2.0);
    assert_eq!(xs[40], 2.0);
}

#[test]
fn grid_sweep_is_deterministic_and_in_grid_order() {
    let m = fig51();
    let grid = GridSpec { x: [4.5, 7.5], y: [-0.2, 0.2], nx: 13, ny: 5 };
    let par = SweepOptions { parallel: true, ..Default::default() };
    let seq = SweepOptions { parallel: false, ..Default::default() };
    let a = sweep_grid::<Bounded<f64>>(&m, FIG51_FREE, &grid, &[F1], &par).unwrap();
    let b = sweep_grid::<Bounded<f64>>(&m, FIG51_FREE, &grid, &[F1], &seq).unwrap();
    assert_eq!(a.values, b.values);
    // Grid order: value(i, j) is the energy at (xs[i], ys[j]).
    let e: f64 = moved_energies(&m, FIG51_FREE, &[a.xs[3], a.ys[1]], &[F1], Connectivity::Keep).unwrap()[0];
    assert_eq!(a.value(0, 3, 1), Some(e));
    // At the original position the sweep gives the mesh's own energy, exactly.
    let c = sweep_grid::<Exact>(&m, FIG51_FREE, &GridSpec { x: [6.0, 6.0], y: [0.0, 0.0], nx: 1, ny: 1 }, &[F1], &seq).unwrap();
    assert_eq!(c.values[0][0], Some(8187.0 / 8.0));
    assert_eq!(c.provenance.precision, "exact");
}

#[test]
fn delaunay_sweep_retriangulates_and_agrees_inside_the_same_triangulation() {
    let m = fig51();
    let opts = SweepOptions { connectivity: Connectivity::Delaunay, ..Default::default() };
    let s = line_sweep::<Bounded<f64>>(&m, FIG51_FREE, [5.0, 0.05], [7.0, 0.05], 9, &[F1], &opts).unwrap();
    // Near (6, 0) the Delaunay triangulation is the original one.
    let keep: f64 = moved_energies(&m, FIG51_FREE, &[6.0, 0.05], &[F1], Connectivity::Keep).unwrap()[0];
    assert!((s.values[0][4].unwrap() - keep).abs() < 1e-9 * keep.abs());
    // Outside the kernel (6, 0.45) the connectivities differ (M is inverted there).
    let md: f64 = moved_energies(&m, FIG51_FREE, &[6.0, 0.45], &[F1], Connectivity::Delaunay).unwrap()[0];
    let mk: f64 = moved_energies(&m, FIG51_FREE, &[6.0, 0.45], &[F1], Connectivity::Keep).unwrap()[0];
    assert!((md - mk).abs() > 1.0);
}

#[test]
fn approach_sweep_in_mpfr_keeps_targets_that_f64_cannot_represent() {
    let m = fig51();
    let third = Mpfr256::from_f64(1.0) / Mpfr256::from_f64(3.0);
    // Toward (16/3, 1/3) from the kernel's centre (6, 0).
    let target = [Mpfr256::from_f64(16.0) * third.clone(), third];
    let dir = [Mpfr256::from_f64(6.0) - target[0].clone(), -target[1].clone()];
    let spec = ApproachSpec { target: target.map(Bounded::exact), direction: dir.map(Bounded::exact), start: 0.25, ratio: 0.5, steps: 30, weight: None };
    let a = approach_sweep(&m, FIG51_FREE, &spec, &[F1], &SweepOptions::default()).unwrap();
    assert!(a.verdicts[0].limit.is_plus_infinity(), "{:?}", a.verdicts[0]);
    let csv = csv::approach_csv(&a);
    assert!(csv.starts_with("# hotmesh "));
    assert!(csv.contains("precision: mpfr:256"));
    assert!(csv.contains("verdict energy_0: +∞"));
}

#[test]
fn classifier_on_synthetic_sequences() {
    let d: Vec<f64> = (0..30).map(|n| 0.5f64.powi(n)).collect();
    let blow: Vec<Option<f64>> = d.iter().map(|x| Some(2.0 / x.powi(3) + 5.0)).collect();
    match classify_approach(&d, &blow, None).limit {
        Limit::PlusInfinity { rate } => assert!((rate - 3.0).abs() < 1e-6),
        l => panic!("{l:?}"),
    }
    let neg: Vec<Option<f64>> = d.iter().map(|x| Some(-1.0 / x)).collect();
    assert!(classify_approach(&d, &neg, None).limit.is_minus_infinity());
    let conv: Vec<Option<f64>> = d.iter().map(|x| Some(7.0 + x * x)).collect();
    match classify_approach(&d, &conv, None).limit {
        Limit::Finite { value, tail } => {
            assert!((value - 7.0).abs() < 1e-15 + tail * 2.0);
            assert!(tail < 1e-15);
        }
        l => panic!("{l:?}"),
    }
    let log: Vec<Option<f64>> = d.iter().map(|x| Some(-x.ln())).collect();
    assert_eq!(classify_approach(&d, &log, None).limit, Limit::Unclear);
}

/// A verdict rests only on vouched values: a tail value whose bound is not within 1e-6 of it
/// makes the verdict "cannot tell", and differences within the values' bounds count as zero.
#[test]
fn classifier_needs_vouched_values_and_ignores_differences_below_their_bounds() {
    let d: Vec<f64> = (0..30).map(|n| 0.5f64.powi(n)).collect();
    let blow: Vec<Option<f64>> = d.iter().map(|x| Some(2.0 / x)).collect();
    let mut bounds: Vec<Option<f64>> = blow.iter().map(|v| Some(v.unwrap() * 1e-12)).collect();
    let v = classify_approach(&d, &blow, Some(&bounds));
    assert!(v.vouched && v.limit.is_plus_infinity(), "{v:?}");
    bounds[27] = Some(blow[27].unwrap() * 1e-3);
    let v = classify_approach(&d, &blow, Some(&bounds));
    assert!(!v.vouched && v.limit == Limit::Unclear && v.short().contains("cannot tell"), "{v:?}");
    // A value that could not be computed (no value, bound ∞) inside the tail: cannot tell either.
    let mut holed = blow.clone();
    holed[25] = None;
    bounds[27] = Some(0.0);
    bounds[25] = Some(f64::INFINITY);
    assert!(!classify_approach(&d, &holed, Some(&bounds)).vouched);
    // Converged to within the bounds: noise of 1e-13 on values bounded by 1e-12 is zero change.
    let noisy: Vec<Option<f64>> = d.iter().enumerate().map(|(i, x)| Some(3.0 + x.powi(2) + if i % 2 == 0 { 1e-13 } else { 0.0 })).collect();
    let wide: Vec<Option<f64>> = vec![Some(1e-12); d.len()];
    match classify_approach(&d, &noisy, Some(&wide)).limit {
        Limit::Finite { value, tail } => assert!((value - 3.0).abs() < 1e-12 && tail >= 1e-12, "{value} {tail}"),
        l => panic!("{l:?}"),
    }
}

/// Every value a sweep reports is within its bound of the exact energy at that point, on a
/// grid that runs through and next to degenerate positions (points within 1e-9 of a link line).
#[test]
fn sweep_values_are_within_their_bounds_of_exact() {
    let m = fig51();
    let grid = GridSpec { x: [4.0, 8.0], y: [-1e-9, 1e-9], nx: 9, ny: 5 };
    let opts = SweepOptions { parallel: false, ..Default::default() };
    let f = sweep_grid::<Bounded<f64>>(&m, FIG51_FREE, &grid, &[F1], &opts).unwrap();
    let x = sweep_grid::<Exact>(&m, FIG51_FREE, &grid, &[F1], &opts).unwrap();
    let mut checked = 0;
    for i in 0..f.values[0].len() {
        let (Some(v), Some(b)) = (f.values[0][i], f.bounds[0][i]) else { continue };
        let exact = moved_energies::<Exact>(&m, FIG51_FREE, &[f.xs[i % 9], f.ys[i / 9]].map(Exact::from_f64), &[F1], Connectivity::Keep).unwrap().remove(0);
        let err = (Exact::from_f64(v) - exact).abs_value().to_f64();
        assert!(err <= b, "point {i}: error {err:e} > bound {b:e}");
        assert!(x.values[0][i].is_some(), "point {i}: defined in f64 but not exactly");
        checked += 1;
    }
    assert!(checked >= 30, "{checked}");
    // An exact sweep's bounds are the final rounding to f64 only.
    for (v, b) in x.values[0].iter().zip(&x.bounds[0]) {
        if let (Some(v), Some(b)) = (v, b) {
            assert!(*b <= f64::EPSILON * v.abs(), "exact bound {b:e} on {v:e}");
        }
    }
}

#[test]
fn grid_csv_names_what_produced_it_and_leaves_undefined_values_empty() {
    let m = fig51();
    // The grid passes through (4, 0), where two triangles have zero area.
    let grid = GridSpec { x: [4.0, 5.0], y: [0.0, 0.1], nx: 3, ny: 2 };
    let s = sweep_grid::<Bounded<f64>>(&m, FIG51_FREE, &grid, &[F1], &SweepOptions { input: "fig51".into(), ..Default::default() }).unwrap();
    assert_eq!(s.value(0, 0, 0), None);
    let text = csv::grid_csv(&s);
    assert!(text.contains("# input: fig51"));
    assert!(text.contains("# energy 0: f_{1,2} [boundary signed]"));
    assert!(text.contains("connectivity: keep"));
    assert!(!text.to_lowercase().contains("nan"));
    let first_row = text.lines().find(|l| !l.starts_with('#') && !l.starts_with('x')).unwrap();
    assert!(first_row.ends_with(','), "{first_row}");
}

#[test]
fn pictures_are_written_as_png_and_svg() {
    let m = fig51();
    let dir = tempfile::tempdir().unwrap();
    let grid = GridSpec { x: [3.8, 8.2], y: [-0.45, 0.45], nx: 30, ny: 8 };
    let s = sweep_grid::<Bounded<f64>>(&m, FIG51_FREE, &grid, &[F1], &SweepOptions::default()).unwrap();
    let ov = Overlay::of_mesh(&m, FIG51_FREE, true);
    assert_eq!(ov.kernel.len(), 4);
    for ext in ["png", "svg"] {
        let p = dir.path().join(format!("c.{ext}"));
        contour_map(&p, &s, 0, &ov, &ContourOptions { title: "t".into(), ..Default::default() }).unwrap();
        assert!(std::fs::metadata(&p).unwrap().len() > 1000);
        let q = dir.path().join(format!("k.{ext}"));
        let series = [Series { label: "a".into(), x: vec![1.0, 2.0, 3.0], y: vec![Some(1.0), None, Some(3.0)] }];
        curve_plot(&q, &series, &CurveOptions::default()).unwrap();
        assert!(std::fs::metadata(&q).unwrap().len() > 1000);
    }
}

#[test]
fn kernel_and_barrier_errors_are_typed() {
    let m = fig51();
    // Vertex 0 = (0,-1) is on the boundary.
    assert!(matches!(
        barrier_analysis(&m, hotmesh::mesh::VertexId(0), &[F1], &BarrierOptions::default()),
        Err(LandscapeError::NotInterior(0))
    ));
    assert!(matches!(kernel::<f64>(&m, hotmesh::mesh::VertexId(9)), Err(LandscapeError::NoSuchVertex(9))));
}
