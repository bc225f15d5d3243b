//! Memory layout for the passes over a mesh: vertices in Hilbert-curve order, triangles in the
//! order of their vertices, so that each triangle's 9 inputs are gathered from nearby cache
//! lines and the scatter writes where the last triangle wrote ([`renumber`]); or, where every
//! sum must keep its order, the vertices alone renumbered in the order the triangles use them
//! ([`by_first_use`]).
//!
//! The mesh readers keep the file's numbering; a caller that meets a scrambled one (a mesh
//! generator's hash order, a shuffled file) renumbers with [`renumber_if_scrambled`] and reports
//! the [`Renumbering`] it returns. Renumbering is a relabelling: every energy and gradient is the
//! same up to the order of the sums.
//!
//! ```
//! use hotmesh::grad::layout::{index_spread, renumber_if_scrambled};
//! // A mesh numbered at random is renumbered along a Hilbert curve; the spread of a triangle's
//! // indices drops, and so does the kernels' cache traffic.
//! let mesh = hotmesh::dec::shuffled(&hotmesh::dec::unit_square_mesh(40, 0.2, 1), 7);
//! let (renumbered, how) = renumber_if_scrambled(&mesh)?;
//! assert!(how.applied && index_spread(&renumbered) < index_spread(&mesh));
//! # Ok::<(), hotmesh::mesh::MeshError>(())
//! ```

use crate::mesh::{LabeledMesh, Labels, MeshError, Topology};
use serde::Serialize;

/// The vertices in Hilbert order of their positions (the crate's one spatial sort):
/// `order[new] = old`.
pub use crate::mesh::hilbert_order;

/// How far apart, in vertex numbers, a triangle's vertices lie on average (the mean over
/// triangles of max - min index), over the number of vertices: about 1/2 for a random
/// numbering, about `1/√n` for a row-by-row grid, less for a Hilbert order.
pub fn index_spread(mesh: &LabeledMesh) -> f64 {
    let tris = mesh.topology.triangles();
    if tris.is_empty() {
        return 0.0;
    }
    let total: f64 = tris
        .iter()
        .map(|t| {
            let i = t.map(|v| v.index());
            (i.iter().max().unwrap_or(&0) - i.iter().min().unwrap_or(&0)) as f64
        })
        .sum();
    total / tris.len() as f64 / mesh.n_vertices().max(1) as f64
}

/// What [`renumber_if_scrambled`] did.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Renumbering {
    /// Whether the mesh was renumbered.
    pub applied: bool,
    /// [`index_spread`] of the input and of the result.
    pub spread_before: f64,
    /// See `spread_before`.
    pub spread_after: f64,
    /// `order[new] = old` when applied (new vertex `i` is input vertex `order[i]`).
    #[serde(skip)]
    pub order: Vec<usize>,
}

/// The spread above which a numbering counts as scrambled: a random numbering has about 1/2, a
/// row-by-row grid of 100 vertices about 1/10 and of more vertices less.
pub const SCRAMBLED_SPREAD: f64 = 0.125;

/// The mesh with vertices in Hilbert order and triangles sorted by their smallest new vertex
/// (each triangle keeps its vertices' cyclic order, hence its orientation).
pub fn renumber(mesh: &LabeledMesh, order: &[usize]) -> Result<LabeledMesh, MeshError> {
    let mut new_of = vec![0usize; order.len()];
    for (new, &old) in order.iter().enumerate() {
        new_of[old] = new;
    }
    let mut tris: Vec<[usize; 3]> = mesh
        .topology
        .triangles()
        .iter()
        .map(|t| t.map(|v| new_of[v.index()]))
        .collect();
    tris.sort_by_key(|t| {
        let mut s = *t;
        s.sort_unstable();
        s
    });
    let labels = Labels::new(
        order.iter().map(|&old| mesh.labels.points[old]).collect(),
        order.iter().map(|&old| mesh.labels.weights[old]).collect(),
    )?;
    LabeledMesh::new(Topology::from_indices(order.len(), &tris)?, labels)
}

/// The mesh with its vertices renumbered in the order the triangle list first uses them
/// (vertices no triangle uses last, in their order), and `order[new] = old`. The triangles keep
/// their order and each its vertices' order, so every per-triangle quantity is computed from the
/// same numbers in the same order and every sum over the triangles is the same, bit for bit; a
/// pass over the triangles then reads its vertices as locally as the triangle order allows.
/// `None` when the numbering is already local (spread at most [`SCRAMBLED_SPREAD`]).
pub fn by_first_use(mesh: &LabeledMesh) -> Result<Option<(LabeledMesh, Vec<usize>)>, MeshError> {
    if index_spread(mesh) <= SCRAMBLED_SPREAD {
        return Ok(None);
    }
    let n = mesh.n_vertices();
    const UNSEEN: usize = usize::MAX;
    let mut new_of = vec![UNSEEN; n];
    let mut order = Vec::with_capacity(n);
    for t in mesh.topology.triangles() {
        for v in t {
            if new_of[v.index()] == UNSEEN {
                new_of[v.index()] = order.len();
                order.push(v.index());
            }
        }
    }
    for v in 0..n {
        if new_of[v] == UNSEEN {
            new_of[v] = order.len();
            order.push(v);
        }
    }
    // A relabelling of a valid mesh is valid: nothing to check again.
    let labels = Labels {
        points: order.iter().map(|&old| mesh.labels.points[old]).collect(),
        weights: order.iter().map(|&old| mesh.labels.weights[old]).collect(),
    };
    Ok(Some((LabeledMesh { topology: mesh.topology.relabeled(&new_of).into(), labels }, order)))
}

/// Renumbers in Hilbert order when the input numbering is scrambled ([`SCRAMBLED_SPREAD`]),
/// and says so; otherwise returns the mesh as it is.
pub fn renumber_if_scrambled(mesh: &LabeledMesh) -> Result<(LabeledMesh, Renumbering), MeshError> {
    let before = index_spread(mesh);
    if before <= SCRAMBLED_SPREAD {
        return Ok((
            mesh.clone(),
            Renumbering { applied: false, spread_before: before, spread_after: before, order: Vec::new() },
        ));
    }
    let order = hilbert_order(&mesh.labels.points);
    let renumbered = renumber(mesh, &order)?;
    let after = index_spread(&renumbered);
    Ok((renumbered, Renumbering { applied: true, spread_before: before, spread_after: after, order }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::energy::{energy, EnergySpec, Star};
    use crate::scalar::Exact;

    #[test]
    fn renumbering_a_shuffled_grid_restores_locality_and_keeps_the_energy() {
        let mesh = crate::testmeshes::jittered_grid(1, 20, 20, 0.2, 0.05);
        // Scramble: a fixed permutation of the vertices.
        let n = mesh.n_vertices();
        let scramble: Vec<usize> = (0..n).map(|i| (i * 7919) % n).collect();
        let shuffled = renumber(&mesh, &scramble).unwrap();
        assert!(index_spread(&shuffled) > SCRAMBLED_SPREAD);
        let (fixed, report) = renumber_if_scrambled(&shuffled).unwrap();
        assert!(report.applied && report.spread_after < index_spread(&mesh) * 2.0, "{report:?}");
        let spec = EnergySpec::theory(Star::Star1);
        assert_eq!(energy::<Exact>(&fixed, &spec).unwrap(), energy::<Exact>(&mesh, &spec).unwrap());
        let (same, report) = renumber_if_scrambled(&mesh).unwrap();
        assert!(!report.applied && same == mesh);
    }

    #[test]
    fn first_use_renumbering_keeps_every_f64_bit_of_the_energy() {
        use crate::energy::{evaluate_with, Parts, Precision};
        let mesh = crate::testmeshes::jittered_grid(3, 30, 30, 0.3, 0.02);
        let n = mesh.n_vertices();
        let scramble: Vec<usize> = (0..n).map(|i| (i * 7919) % n).collect();
        // Scrambled vertices, triangles in the grid's order: what a file from an unsorted
        // generator looks like.
        let shuffled = {
            let mut new_of = vec![0; n];
            for (new, &old) in scramble.iter().enumerate() {
                new_of[old] = new;
            }
            let tris: Vec<[usize; 3]> = mesh.topology.triangles().iter().map(|t| t.map(|v| new_of[v.index()])).collect();
            let labels = Labels::new(scramble.iter().map(|&o| mesh.labels.points[o]).collect(), scramble.iter().map(|&o| mesh.labels.weights[o]).collect()).unwrap();
            LabeledMesh::new(Topology::from_indices(n, &tris).unwrap(), labels).unwrap()
        };
        let (local, order) = by_first_use(&shuffled).unwrap().expect("a scrambled numbering is renumbered");
        assert!(index_spread(&local) < index_spread(&shuffled) / 4.0);
        for (new, &old) in order.iter().enumerate() {
            assert_eq!(local.labels.points[new], shuffled.labels.points[old]);
        }
        for star in [Star::Star0, Star::Star1, Star::Star2] {
            let spec = EnergySpec::theory(star);
            let a = evaluate_with(&shuffled, &spec, Precision::F64, Parts::PerTriangle).unwrap();
            let b = evaluate_with(&local, &spec, Precision::F64, Parts::PerTriangle).unwrap();
            assert_eq!(a.value.to_bits(), b.value.to_bits(), "{spec}");
            assert_eq!(a.error_bound.to_bits(), b.error_bound.to_bits(), "{spec}");
            assert_eq!(a.per_triangle, b.per_triangle, "{spec}");
        }
        assert!(by_first_use(&local).unwrap().is_none(), "a local numbering is left alone");
    }
}
