//! The reference program's "Sb" energy: `Σ_Δ a(Δ)^pa · |c - centroid|^pd`.

use super::assemble::{triangle_inputs, EnergyError};
use super::spec::SbSpec;
use crate::geometry::triangle_geometry;
use crate::mesh::LabeledMesh;
use crate::scalar::Scalar;

/// The Sb energy. `dist_power` must be even (the energy is then rational, exact in
/// [`crate::scalar::Exact`]); an odd one is an error.
pub fn sb_energy<S: Scalar>(mesh: &LabeledMesh, spec: &SbSpec) -> Result<S, EnergyError> {
    if spec.dist_power % 2 == 1 {
        return Err(EnergyError::OddSbPower(spec.dist_power));
    }
    let mut total = S::zero();
    for t in mesh.topology.triangle_ids() {
        let (x, w) = triangle_inputs::<S, _>(&mesh.topology, &mesh.labels, t);
        let g = triangle_geometry(&x, &w).map_err(|_| EnergyError::ZeroArea {
            triangle: t.index(),
        })?;
        let third = S::one() / S::from_i64(3);
        let centroid: [S; 2] = std::array::from_fn(|c| {
            (x[0][c].clone() + x[1][c].clone() + x[2][c].clone()) * third.clone()
        });
        let dist2 = (g.circumcenter[0].clone() - centroid[0].clone()).square()
            + (g.circumcenter[1].clone() - centroid[1].clone()).square();
        let term =
            g.area().powi_scalar(spec.area_power) * dist2.powi_scalar((spec.dist_power / 2) as i32);
        total = total + term;
    }
    Ok(total)
}
