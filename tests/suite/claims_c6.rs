//! C6: f_{1,2} is negative on some non-regular labeled triangulations ([M] Fig. 3.1); witnesses
//! are found by search. With the qualifier of proofs/C6.md: with equal weights every triangle's
//! ★1 energy is positive (E_1 = (abc)²/(24a)), so negative *totals* need unequal weights, while a
//! single edge's f_1(σ) can go negative with equal weights (the Fig. 3.1 picture).

use crate::common;

use hotmesh::energy::{breakdown, energy, EnergySpec, HeightCache, Star};
use hotmesh::study::claims::{c6, locally_regular};
use hotmesh::scalar::{Exact, Scalar};
use hotmesh::testmeshes::random_abstract;
use proptest::prelude::*;
use std::cmp::Ordering;

/// The report's search (fewer seeds), judged by the report's verdict.
#[test]
fn verdict_passes_on_the_report_search() {
    let e = c6::search(0..32, 0.3);
    let v = c6::verdict(&e);
    assert!(v.pass, "{:#?}", v.reasons);
    assert!(!locally_regular(&random_abstract(e.seed.unwrap(), 6, 0.45, 0.3)), "the witness is the mesh of its seed");
}

#[test]
fn negative_f1_witnesses_are_found() {
    let spec = EnergySpec::formula(Star::Star1);
    // A negative total: unequal weights on an abstract mesh.
    // SPEC asks for a *non-regular* witness: a regular single triangle can also have f_1 < 0
    // under the signed boundary (proofs/C6.md (b)), so non-regularity is checked, exactly.
    let total = (0..500u64).find_map(|seed| {
        let m = random_abstract(seed, 8, 0.2, 0.3);
        let v = energy::<Exact>(&m, &spec).ok()?;
        (v.sign() == Ordering::Less && !locally_regular(&m)).then_some((seed, v.to_f64()))
    });
    let (seed, v) = total.expect("no non-regular negative f_1 total found");
    let m = random_abstract(seed, 8, 0.2, 0.3);
    let h = HeightCache::<Exact>::build(&m.topology, &m.labels, false).expect("nondegenerate witness");
    let bad = m.topology.edge_ids().find(|&e| match m.topology.edge_sides(e) {
        [Some(a), Some(b)] => {
            (h.get(a.triangle, a.opposite as usize).clone() + h.get(b.triangle, b.opposite as usize).clone()).sign() == Ordering::Less
        }
        _ => false,
    });
    assert!(bad.is_some(), "the witness must have an interior edge with h_k + h_l < 0 (non-regular)");
    eprintln!("f_1 < 0: random_abstract({seed}, 8, 0.2, 0.3) has f_1 = {v:e}; non-locally-regular edge {bad:?}");
    // A negative edge with equal (zero) weights: an inverted or folded patch.
    let edge = (0..500u64).find_map(|seed| {
        let m = random_abstract(seed, 8, 0.3, 0.0);
        let b = breakdown::<Exact>(&m, &spec).ok()?;
        b.per_edge.iter().position(|x| x.sign() == Ordering::Less).map(|e| (seed, e, b.per_edge[e].to_f64()))
    });
    let (seed, e, v) = edge.expect("no negative f_1(σ) with equal weights found");
    eprintln!("f_1(σ) < 0 with zero weights: random_abstract({seed}, 8, 0.3, 0), edge {e}, value {v:e}");
}

proptest! {
    #![proptest_config(common::config(32))]

    /// With equal weights the total f_{1,2} is positive on every labeled abstract triangulation.
    #[test]
    fn equal_weights_f1_total_is_positive(seed in 0u64..1_000_000, n in 3usize..20, jitter in 0.0f64..0.5) {
        let m = random_abstract(seed, n, jitter, 0.0);
        let per_triangle = breakdown::<Exact>(&m, &EnergySpec::formula(Star::Star1)).unwrap().per_triangle;
        prop_assert!(per_triangle.iter().all(|t| t.sign() == Ordering::Greater));
    }
}
