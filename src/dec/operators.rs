//! The incidence matrix `d0` and the weighted (cotan) Laplacian `L = d0ᵀ ⋆1 d0`, in f64.
//!
//! ```
//! use hotmesh::dec::{apply_laplacian, finite_hodge_stars, laplacian};
//! let mesh = hotmesh::dec::unit_square_mesh(4, 0.0, 1);
//! let stars = finite_hodge_stars(&mesh)?;
//! // Constants are in the Laplacian's kernel: L·1 = 0.
//! let ones = vec![1.0; mesh.n_vertices()];
//! assert!(apply_laplacian(&mesh.topology, &stars.star1, &ones).iter().all(|x| x.abs() < 1e-12));
//! let l = laplacian(&mesh.topology, &stars.star1);
//! assert_eq!(l.nrows(), mesh.n_vertices());
//! # Ok::<(), hotmesh::dec::DecError>(())
//! ```

use crate::mesh::{Topology, VertexId};
use nalgebra_sparse::{CooMatrix, CscMatrix};

/// `d0`: edges × vertices, row `e = (i, j)` (with `i < j`) is `-1` at `i` and `+1` at `j`.
pub fn d0(topo: &Topology) -> CscMatrix<f64> {
    let mut coo = CooMatrix::new(topo.n_edges(), topo.n_vertices());
    for (e, [i, j]) in topo.edges().iter().enumerate() {
        coo.push(e, i.index(), -1.0);
        coo.push(e, j.index(), 1.0);
    }
    CscMatrix::from(&coo)
}

/// `d0ᵀ diag(star1) d0`, assembled directly: `L_ii = Σ_{e ∋ i} ⋆1(e)`, `L_ij = -⋆1(ij)`.
/// Positive semi-definite (kernel: the constants) when every `⋆1 ≥ 0`.
pub fn laplacian(topo: &Topology, star1: &[f64]) -> CscMatrix<f64> {
    assert_eq!(star1.len(), topo.n_edges(), "one ⋆1 per edge");
    let mut coo = CooMatrix::new(topo.n_vertices(), topo.n_vertices());
    for (e, [i, j]) in topo.edges().iter().enumerate() {
        let (i, j, s) = (i.index(), j.index(), star1[e]);
        coo.push(i, i, s);
        coo.push(j, j, s);
        coo.push(i, j, -s);
        coo.push(j, i, -s);
    }
    CscMatrix::from(&coo) // duplicates are summed
}

/// `L u` for a vertex function `u`, without building the matrix (the form tests check).
pub fn apply_laplacian(topo: &Topology, star1: &[f64], u: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; topo.n_vertices()];
    for (e, [i, j]) in topo.edges().iter().enumerate() {
        let flux = star1[e] * (u[i.index()] - u[j.index()]);
        out[i.index()] += flux;
        out[j.index()] -= flux;
    }
    out
}

/// The vertices not on the boundary, in increasing order.
pub fn interior_vertices(topo: &Topology) -> Vec<VertexId> {
    topo.boundary_vertex_mask()
        .iter()
        .enumerate()
        .filter(|(_, &b)| !b)
        .map(|(v, _)| VertexId::new(v))
        .collect()
}
