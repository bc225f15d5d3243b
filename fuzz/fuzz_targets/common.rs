//! Turns fuzz bytes into a small labeled abstract triangulation: coordinates on a coarse integer
//! lattice (so duplicates, collinear and cocircular points are common) or arbitrary f64 bit
//! patterns, weights likewise, and triangles as byte triples.

use hotmesh::mesh::LabeledMesh;

pub fn mesh_from_bytes(data: &[u8]) -> Option<LabeledMesh> {
    let (&header, rest) = data.split_first()?;
    let n = 3 + (header as usize & 7);
    let lattice = header & 0x80 == 0;
    let mut bytes = rest.iter().copied();
    let num = |bytes: &mut dyn Iterator<Item = u8>| -> Option<f64> {
        if lattice {
            Some((bytes.next()? as i8) as f64 / 4.0)
        } else {
            let mut b = [0u8; 8];
            for x in b.iter_mut() {
                *x = bytes.next()?;
            }
            let v = f64::from_le_bytes(b);
            // Keep magnitudes where the energies (degree-8 polynomials over area²) stay finite.
            (v.is_finite() && v.abs() < 1e30 && (v == 0.0 || v.abs() > 1e-30)).then_some(v)
        }
    };
    let mut points = Vec::with_capacity(n);
    let mut weights = Vec::with_capacity(n);
    for _ in 0..n {
        points.push([num(&mut bytes)?, num(&mut bytes)?]);
        weights.push(num(&mut bytes)? / 8.0);
    }
    let mut triangles = Vec::new();
    while let (Some(a), Some(b), Some(c)) = (bytes.next(), bytes.next(), bytes.next()) {
        triangles.push([a as usize % n, b as usize % n, c as usize % n]);
        if triangles.len() >= 12 {
            break;
        }
    }
    let mesh = LabeledMesh::from_arrays(&points, Some(&weights), &triangles).ok()?;
    mesh.require_nondegenerate().ok()?;
    Some(mesh)
}
