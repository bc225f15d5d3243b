//! `regular::Handle::move_vertices` never refuses a move whose labels have a regular
//! triangulation (issue 28): on 20,000 random weighted points, random moves of 1% of the
//! vertices by up to a full spacing, each result equal to a fresh build, and the move that the
//! flips alone refused (`Untangle([10344, 10159, 4395])`) repaired.

use crate::common;
use hotmesh::regular::{build, Handle, RepairPath, VertexMove};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use std::collections::BTreeSet;

fn tri_set(tris: impl Iterator<Item = [usize; 3]>) -> BTreeSet<[usize; 3]> {
    tris
        .map(|t| {
            // Rotated to start at the smallest index (the orientation is kept).
            let k = (0..3).min_by_key(|&i| t[i]).unwrap();
            [t[k], t[(k + 1) % 3], t[(k + 2) % 3]]
        })
        .collect()
}

fn random_points(n: usize, seed: u64) -> (Vec<[f64; 2]>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let points: Vec<[f64; 2]> = (0..n).map(|_| [rng.random::<f64>(), rng.random::<f64>()]).collect();
    let weights: Vec<f64> = (0..n).map(|_| 1e-4 * (100.0 / n as f64) * rng.random::<f64>()).collect();
    (points, weights)
}

fn equals_a_fresh_build(h: &mut Handle, what: &str) {
    let labels = h.labels().clone();
    let fresh = Handle::from_points(&labels.points, &labels.weights, h.constraints()).expect("the labels have a triangulation");
    assert_eq!(tri_set(h.triangles()), tri_set(fresh.triangles()), "{what}: not the fresh build's triangles");
    assert_eq!(h.hidden(), fresh.hidden(), "{what}: not the fresh build's hidden vertices");
}

#[test]
fn the_move_the_flips_refused_is_repaired() {
    let n = 20_000;
    let (points, weights) = random_points(n, 42);
    let mut h = Handle::from_mesh(&build(&points, &weights).unwrap().mesh).unwrap();
    let mv = VertexMove { vertex: hotmesh::mesh::VertexId::new(10159), point: [0.3282757967541819, 0.11913102877990363], weight: weights[10159] };
    let report = h.move_vertices(&[mv]).expect("a valid move is repaired");
    println!("the issue's move: {report:?}");
    equals_a_fresh_build(&mut h, "the issue's move");
}

#[test]
fn random_moves_up_to_a_spacing_are_never_refused() {
    let n = 20_000;
    let (points, weights) = random_points(n, 7);
    let mut h = Handle::from_mesh(&build(&points, &weights).unwrap().mesh).unwrap();
    let spacing = (1.0 / n as f64).sqrt();
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let rounds = common::scaled(8) as usize;
    let (mut rebuilt, mut reinserted) = (0, 0);
    for round in 0..rounds {
        let labels = h.labels().clone();
        let chosen: Vec<usize> = (0..n).filter(|&v| !h.is_boundary(v) && rng.random_range(0.0..1.0) < 0.01).collect();
        let moves: Vec<VertexMove> = chosen
            .into_iter()
            .map(|v| {
                let p = labels.points[v];
                let r = spacing * rng.random_range(0.1..1.0);
                let a = rng.random_range(0.0..std::f64::consts::TAU);
                // Kept inside the unit square's hull (the domain), a margin of a spacing.
                let q = [(p[0] + r * a.cos()).clamp(spacing, 1.0 - spacing), (p[1] + r * a.sin()).clamp(spacing, 1.0 - spacing)];
                VertexMove { vertex: hotmesh::mesh::VertexId::new(v), point: q, weight: labels.weights[v] }
            })
            .collect();
        let report = h.move_vertices(&moves).unwrap_or_else(|e| panic!("round {round}: a valid move of {} vertices was refused: {e}", moves.len()));
        rebuilt += (report.path == RepairPath::Rebuilt) as usize;
        reinserted += (report.path == RepairPath::Reinserted) as usize;
        equals_a_fresh_build(&mut h, &format!("round {round}"));
    }
    println!("{rounds} rounds of 1% moves at 20k vertices: {reinserted} by re-insertion, {rebuilt} rebuilt, the rest by flips");
    // Moves this large fold triangles: the re-insertion path is what is tested here.
    assert!(reinserted > 0, "no move took the re-insertion path");
}
