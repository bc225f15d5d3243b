//! `regular::build` on arbitrary bytes turned into weighted points: small integer lattices
//! (cocircular and collinear everywhere, with duplicates) or raw f64 bit patterns. The build must
//! not panic and must pass `regular::verify` (regular, hidden points truly hidden, hull covered).
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&header, rest)) = data.split_first() else { return };
    let mut points = Vec::new();
    let mut weights = Vec::new();
    if header & 1 == 0 {
        // Lattice: each point is 3 bytes (x, y on a 16×16 grid, weight in sixteenths).
        for c in rest.chunks_exact(3).take(64) {
            points.push([(c[0] % 16) as f64, (c[1] % 16) as f64]);
            weights.push(if header & 2 == 0 { 0.0 } else { (c[2] as i8) as f64 / 16.0 });
        }
    } else {
        for c in rest.chunks_exact(24).take(32) {
            let f = |i: usize| f64::from_le_bytes(c[8 * i..8 * i + 8].try_into().unwrap_or([0; 8]));
            points.push([f(0), f(1)]);
            weights.push(f(2));
        }
    }
    // Non-finite input is a typed error (fuzz_build accepts it); any violation is a bug.
    if let Err(e) = hotmesh::regular::fuzz_build(&points, &weights) {
        panic!("{e}\npoints: {points:?}\nweights: {weights:?}");
    }
});
