//! Properties of the energy kernel over generated meshes: the precision ladder, determinism,
//! scaling (C12), non-negativity of t (C4) and the precise agreement statement (C5).

use crate::common;

use hotmesh::energy::{
    breakdown, breakdown_with, energy, energy_par, evaluate, totals_with, BoundaryPolicy, EnergySpec, Family,
    Normalization, Precision, Star,
};
use hotmesh::mesh::VertexId;
use hotmesh::scalar::{Exact, Mpfr256, Scalar};
use hotmesh::testmeshes::{random_abstract, random_delaunay};
use proptest::prelude::*;
use std::cmp::Ordering;

fn all_specs() -> Vec<EnergySpec> {
    let mut v = Vec::new();
    for star in Star::ALL {
        for family in Family::ALL {
            for boundary in BoundaryPolicy::ALL {
                for normalization in Normalization::ALL {
                    v.push(EnergySpec {
                        star,
                        family,
                        boundary,
                        normalization,
                    });
                }
            }
        }
    }
    v
}

fn rel_err(approx: f64, exact: &Exact) -> f64 {
    let e = exact.to_f64();
    if e == 0.0 {
        approx.abs()
    } else {
        ((approx - e) / e).abs()
    }
}

/// The ladder on 200 seeded meshes (a quarter with inverted or overlapping triangles), for a
/// spread of energies: MPFR-256 within 1e-60 of exact; f64 within 1e-11 of exact unless the
/// evaluation's own rigorous bound says it cannot be.
#[test]
fn precision_ladder_on_200_meshes() {
    let specs = all_specs();
    let (mut ill_conditioned, mut with_inverted) = (0, 0);
    let meshes = common::scaled(200);
    for seed in 0..meshes {
        let n = 4 + (seed as usize % 20);
        let mesh = if seed % 4 == 0 {
            random_abstract(seed, n, 0.3, 0.05)
        } else {
            random_delaunay(seed, n, 0.02).unwrap()
        };
        if mesh.topology.triangle_ids().any(|t| mesh.doubled_signed_area(t) < 0.0) {
            with_inverted += 1;
        }
        let spec = specs[(seed as usize * 7) % specs.len()];
        let exact = energy::<Exact>(&mesh, &spec).unwrap();
        let mpfr = energy::<Mpfr256>(&mesh, &spec).unwrap();
        let b = breakdown::<f64>(&mesh, &spec).unwrap();
        let mpfr_err = {
            let d = (mpfr.0.clone() - rug::Float::with_val(256, exact.as_rational())).abs();
            let scale = rug::Float::with_val(256, exact.as_rational())
                .abs()
                .max(&rug::Float::with_val(256, 1e-300));
            (d / scale).to_f64()
        };
        assert!(
            mpfr_err <= 1e-60,
            "seed {seed} {spec}: MPFR rel err {mpfr_err:e}"
        );
        let err = rel_err(b.total, &exact);
        let claimed = evaluate(&mesh, &spec, Precision::F64).unwrap().relative_error_bound;
        // The bound must cover the actual error.
        assert!(
            err <= claimed.max(1e-15),
            "seed {seed} {spec}: err {err:e} > estimate {claimed:e}"
        );
        if claimed > 1e-11 {
            ill_conditioned += 1;
        } else {
            assert!(err <= 1e-11, "seed {seed} {spec}: f64 err {err:e}");
        }
        assert_eq!(
            b.total,
            energy::<f64>(&mesh, &spec).unwrap(),
            "breakdown and total disagree"
        );
    }
    // Most random meshes are well conditioned; if not, the estimate is too pessimistic to use.
    assert!(
        ill_conditioned < meshes / 5,
        "{ill_conditioned} of {meshes} reported ill-conditioned"
    );
    // The jittered quarter must really exercise inverted triangles.
    assert!(
        with_inverted >= meshes / 8,
        "only {with_inverted} of {meshes} meshes have an inverted triangle"
    );
}

#[test]
fn f64_error_on_a_sliver_is_flagged() {
    // A needle whose height is 1e-9 of its length: f64 loses digits in H and in the area.
    let m = hotmesh::mesh::LabeledMesh::from_arrays(
        &[[0.0, 0.0], [1.0, 0.0], [0.5 + 1e-7, 1e-9]],
        Some(&[0.01, 0.0, 0.003]),
        &[[0, 1, 2]],
    )
    .unwrap();
    let spec = EnergySpec::formula(Star::Star1);
    let exact = energy::<Exact>(&m, &spec).unwrap();
    let b = evaluate(&m, &spec, Precision::F64).unwrap();
    let err = rel_err(b.value, &exact);
    assert!(
        err <= b.relative_error_bound,
        "err {err:e}, bound {:e}",
        b.relative_error_bound
    );
    assert!(
        b.relative_error_bound > 1e-11,
        "a sliver must be reported ill-conditioned"
    );
}

#[test]
fn one_thread_and_many_give_the_same_bits() {
    let mesh = hotmesh::testmeshes::jittered_grid(7, 80, 80, 0.3, 0.01); // 12800 triangles > 3 chunks
    for spec in [
        EnergySpec::formula(Star::Star1),
        EnergySpec::theory(Star::Star1).normalized(Normalization::Area2),
    ] {
        let seq = energy::<f64>(&mesh, &spec).unwrap();
        for threads in [1, 2, 5] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let par = pool.install(|| energy_par::<f64>(&mesh, &spec).unwrap());
            assert_eq!(seq.to_bits(), par.to_bits(), "{threads} threads");
        }
    }
}

#[test]
fn many_specs_in_one_pass_match_one_at_a_time() {
    let mesh = random_abstract(3, 30, 0.2, 0.05);
    let specs = all_specs();
    let together = totals_with::<f64, _>(&mesh.topology, &mesh.labels, &specs, false).unwrap();
    for (spec, v) in specs.iter().zip(together) {
        assert_eq!(
            v.to_bits(),
            energy::<f64>(&mesh, spec).unwrap().to_bits(),
            "{spec}"
        );
    }
}

use hotmesh::study::claims::c12::Scaled;

proptest! {
    #![proptest_config(common::config(24))]

    /// C12: HOT-bar is invariant and HOT scales by s⁴ under x → s x, w → s² w, exactly.
    #[test]
    fn c12_scaling(seed in 0u64..1_000_000, n in 3usize..25, num in 1i64..50, den in 1i64..50, inverted in any::<bool>()) {
        let mesh = if inverted { random_abstract(seed, n, 0.2, 0.05) } else { random_delaunay(seed, n, 0.03).unwrap() };
        let s = Exact::ratio(num, den);
        let scaled = Scaled { base: &mesh.labels, s: s.clone() };
        for star in Star::ALL {
            for family in [Family::Formula, Family::Theory] {
                let spec = EnergySpec { star, family, boundary: BoundaryPolicy::Signed, normalization: Normalization::None };
                let base = totals_with::<Exact, _>(&mesh.topology, &mesh.labels, &[spec, spec.normalized(Normalization::Area2)], false).unwrap();
                let big = totals_with::<Exact, _>(&mesh.topology, &scaled, &[spec, spec.normalized(Normalization::Area2)], false).unwrap();
                prop_assert_eq!(&big[0], &(base[0].clone() * s.powi_scalar(4)));
                prop_assert_eq!(&big[1], &base[1]);
            }
        }
    }

    /// C4: t_{1,2} ≥ 0 on every labeled abstract triangulation, exactly (also per edge).
    #[test]
    fn c4_theory_energy_is_nonnegative(seed in 0u64..1_000_000, n in 3usize..25, jitter in 0.0f64..0.5, ws in 0.0f64..0.2) {
        let mesh = random_abstract(seed, n, jitter, ws);
        let b = breakdown::<Exact>(&mesh, &EnergySpec::theory(Star::Star1)).unwrap();
        for (e, v) in b.per_edge.iter().enumerate() {
            prop_assert!(v.sign() != Ordering::Less, "edge {} has t = {:?}", e, v);
        }
    }

    /// C5: on a Delaunay (= regular, zero weights) mesh, f_{1,2} and t_{1,2} agree on every
    /// interior edge; on a boundary edge they agree iff h ≥ 0.
    #[test]
    fn c5_agreement_on_delaunay(seed in 0u64..1_000_000, n in 3usize..40) {
        let mesh = random_delaunay(seed, n, 0.0).unwrap();
        let f = breakdown::<Exact>(&mesh, &EnergySpec::formula(Star::Star1)).unwrap();
        let t = breakdown::<Exact>(&mesh, &EnergySpec::theory(Star::Star1)).unwrap();
        let h = hotmesh::energy::HeightCache::<Exact>::build(&mesh.topology, &mesh.labels, false).unwrap();
        for e in mesh.topology.edge_ids() {
            let (fe, te) = (&f.per_edge[e.index()], &t.per_edge[e.index()]);
            if mesh.topology.is_boundary_edge(e) {
                let side = mesh.topology.edge_sides(e)[0].unwrap();
                let hk = h.get(side.triangle, side.opposite as usize);
                // Agreement iff h ≥ 0, unless the term itself is zero (then t = -f = f).
                prop_assert_eq!(fe == te, hk.sign() != Ordering::Less || fe.is_zero());
            } else {
                prop_assert_eq!(fe, te);
            }
        }
        // and the breakdown over the f64 labels agrees with the exact one
        let b64 = breakdown_with::<f64, _>(&mesh.topology, &mesh.labels, &EnergySpec::theory(Star::Star1)).unwrap();
        let bound = evaluate(&mesh, &EnergySpec::theory(Star::Star1), Precision::F64).unwrap().relative_error_bound;
        prop_assert!(rel_err(b64.total, &t.total) <= bound.max(1e-15));
    }
}

/// C4 does not extend to the normalized theory family: dividing each (σ, Δ) term by a(Δ)² before
/// the edge's sign is applied (SPEC §3) breaks the factorization `(h_k + h_l)·(…)`, so an edge
/// whose smaller triangle has the "wrong" height goes negative. The search below finds a witness.
#[test]
fn c4_fails_for_normalized_theory_energy_witness() {
    let spec = EnergySpec::theory(Star::Star1).normalized(Normalization::Area2);
    let witness = (0..2000u64).find_map(|seed| {
        let mesh = random_abstract(seed, 6 + (seed as usize % 6), 0.3, 0.1);
        let b = breakdown::<Exact>(&mesh, &spec).ok()?;
        b.per_edge
            .iter()
            .position(|v| v.sign() == Ordering::Less)
            .map(|e| (seed, e, b.per_edge[e].to_f64()))
    });
    let (seed, edge, value) = witness.expect("no negative normalized-t edge found in 2000 meshes");
    eprintln!("normalized t_1 negative: random_abstract seed {seed}, edge {edge}, value {value:e}");
    assert!(value < 0.0);
}

/// The interior edge's term of `spec` on two triangles (0,0),(1,0),(0,1) and (1,0),(0,0),x_l,
/// with x_l moved off the first triangle's circumcircle by `eta` along the radius (outward > 0),
/// exactly.
fn edge_term_off_the_circle(spec: &EnergySpec, eta: &Exact) -> Exact {
    // x_l = (3/5, -1/5) is on the circumcircle of (0,0),(1,0),(0,1) (centre (1/2,1/2)), so
    // h_k + h_l = 0 there (proofs/theory_family.md).
    let radial = [Exact::ratio(1, 10), Exact::ratio(-7, 10)];
    let xl = [Exact::ratio(3, 5) + eta.clone() * radial[0].clone(), Exact::ratio(-1, 5) + eta.clone() * radial[1].clone()];
    let points = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.6, -0.2]];
    let mesh = hotmesh::mesh::LabeledMesh::from_arrays(&points, None, &[[0, 1, 2], [1, 0, 3]]).unwrap();
    let labels = hotmesh::energy::MovedVertex { base: &mesh.labels, vertex: VertexId(3), point: xl, weight: Exact::from_i64(0) };
    let b = breakdown_with::<Exact, _>(&mesh.topology, &labels, spec).unwrap();
    let interior = mesh.topology.edge_ids().find(|&e| !mesh.topology.is_boundary_edge(e)).unwrap();
    b.per_edge[interior.index()].clone()
}

/// proofs/theory_family.md: across h_k + h_l = 0 the theory edge term is continuous (it is
/// |f(σ)|, which vanishes there), while the normalized t̄ jumps by an amount that does not shrink
/// with the distance to the switch, and is negative just on the Delaunay side.
#[test]
fn normalized_theory_term_jumps_across_the_switch() {
    let t = EnergySpec::theory(Star::Star1);
    let t_bar = t.normalized(Normalization::Area2);
    let (near, nearer) = (Exact::ratio(1, 1_000_000), Exact::ratio(1, 1_000_000_000));
    let gap = |spec: &EnergySpec, eta: &Exact| {
        (edge_term_off_the_circle(spec, eta) - edge_term_off_the_circle(spec, &-eta.clone())).to_f64().abs()
    };
    // Continuous: the one-sided difference shrinks with η (like η).
    let (c1, c2) = (gap(&t, &near), gap(&t, &nearer));
    assert!(c2 < c1 * 1e-2, "t: gaps {c1:e} → {c2:e} do not shrink");
    // A jump: the gap stays (to 1e-3) as η → 0, and is not small against the term.
    let (j1, j2) = (gap(&t_bar, &near), gap(&t_bar, &nearer));
    assert!((j1 - j2).abs() <= 1e-3 * j1 && j1 > 0.1, "t̄: gaps {j1:e}, {j2:e}");
    // Negative just outside the circle (the Delaunay side, h_k + h_l > 0).
    assert!(edge_term_off_the_circle(&t_bar, &nearer).sign() == Ordering::Less);
}

/// The `interior` boundary policy drops exactly the boundary edges' terms: in exact arithmetic,
/// edge by edge, its parts vanish on the boundary and equal the `signed` (formula) or `theory`
/// (theory family) policy's parts inside, so its total is theirs minus their boundary parts.
/// The difference must be non-zero on some mesh, or the test would not see the policy at all.
#[test]
fn the_interior_policy_drops_exactly_the_boundary_terms() {
    use hotmesh::energy::breakdown;
    let mut differs = 0;
    for seed in 0..common::scaled(30) {
        let mesh = random_abstract(seed, 6 + seed as usize % 8, 0.3, 0.1);
        let topo = &mesh.topology;
        for star in Star::ALL {
            for with in [EnergySpec::formula(star), EnergySpec::theory(star).normalized(Normalization::Area)] {
                let without = with.with_boundary(BoundaryPolicy::Interior);
                let (Ok(a), Ok(b)) = (breakdown::<Exact>(&mesh, &with), breakdown::<Exact>(&mesh, &without)) else { continue };
                let mut boundary_part = Exact::zero();
                for e in topo.edge_ids() {
                    let on_boundary = topo.edge_sides(e)[1].is_none();
                    if on_boundary {
                        assert!(b.per_edge[e.index()].is_zero(), "seed {seed}, {without}: boundary edge {} counts", e.index());
                        boundary_part = boundary_part + a.per_edge[e.index()].clone();
                    } else {
                        assert_eq!(b.per_edge[e.index()], a.per_edge[e.index()], "seed {seed}, {without}: interior edge {}", e.index());
                    }
                }
                assert_eq!(b.total.clone(), a.total.clone() - boundary_part.clone(), "seed {seed}, {without}");
                differs += usize::from(!boundary_part.is_zero());
                // The bounded f64 evaluation of the new policy vouches for its value too.
                let ev = evaluate(&mesh, &without, Precision::F64).unwrap();
                assert!((ev.value - b.total.to_f64()).abs() <= ev.error_bound, "seed {seed}, {without}");
            }
        }
    }
    assert!(differs > 0, "no mesh had a non-zero boundary part");
}

/// \[H\]'s signed formula counts every term whatever the neighbours, so in exact arithmetic a
/// mesh's energy is the sum of its triangles' one-triangle energies, for every star and
/// normalization; the theory family, which reads the neighbours' signs, is not (on some mesh).
#[test]
fn a_mesh_energy_is_the_sum_of_its_triangle_energies_under_the_signed_formula() {
    use hotmesh::energy::triangle_energy;
    let mut theory_differs = false;
    for seed in 0..common::scaled(20) {
        let mesh = random_abstract(seed, 5 + seed as usize % 8, 0.3, 0.1);
        let one = |t: hotmesh::mesh::TriangleId, spec: &EnergySpec| {
            let v = mesh.topology.triangle(t);
            triangle_energy::<Exact>(v.map(|v| mesh.point(v)), v.map(|v| mesh.weight(v)), spec).unwrap()
        };
        for star in Star::ALL {
            for normalization in Normalization::ALL {
                let spec = EnergySpec::formula(star).normalized(normalization);
                let sum = mesh.topology.triangle_ids().fold(Exact::zero(), |s, t| s + one(t, &spec));
                assert_eq!(energy::<Exact>(&mesh, &spec).unwrap(), sum, "seed {seed}, {spec}");
            }
            let theory = EnergySpec::theory(star);
            let sum = mesh.topology.triangle_ids().fold(Exact::zero(), |s, t| s + one(t, &theory));
            theory_differs |= energy::<Exact>(&mesh, &theory).unwrap() != sum;
        }
    }
    assert!(theory_differs, "the theory family never depended on the neighbours");
}
