//! The one spatial sort of the crate: points in the order of a Hilbert curve over their bounding
//! box. The regular builds insert in it (each BRIO round sorted along it), the repair re-inserts
//! in it, and the gradient pass and the DEC solves renumber by it, so that neighbours in the
//! plane are neighbours in memory.

/// The Hilbert curve's cells per side: 2^16, finer than any vertex spacing that matters for a
/// cache line or a walk.
const ORDER: u32 = 16;
const CELLS: f64 = ((1u32 << ORDER) - 1) as f64;

/// The position of cell `(x, y)` along the Hilbert curve over a `2^ORDER`-sided grid.
fn hilbert_key(mut x: u32, mut y: u32) -> u64 {
    let mut d: u64 = 0;
    let mut s = 1u32 << (ORDER - 1);
    while s > 0 {
        let rx = u32::from(x & s > 0);
        let ry = u32::from(y & s > 0);
        d += u64::from(s) * u64::from(s) * u64::from((3 * rx) ^ ry);
        // Rotate the quadrant so the curve stays continuous.
        if ry == 0 {
            if rx == 1 {
                // Reflect: only the bits below `s` matter from here on.
                x = !x & ((1 << ORDER) - 1);
                y = !y & ((1 << ORDER) - 1);
            }
            std::mem::swap(&mut x, &mut y);
        }
        s >>= 1;
    }
    d
}

/// Each point's Hilbert key, on a grid stretched over the bounding box axis by axis. Extents
/// that overflow f64 (points near ±1.8e308) are halved before they are measured, so huge
/// coordinates still sort; a flat axis maps to cell 0.
pub fn hilbert_keys(points: &[[f64; 2]]) -> Vec<u64> {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in points {
        for c in 0..2 {
            lo[c] = lo[c].min(p[c]);
            hi[c] = hi[c].max(p[c]);
        }
    }
    // Cells per half unit of the halved coordinates: (p/2 − lo/2) · scale ∈ [0, CELLS / 2].
    let scale: [f64; 2] = std::array::from_fn(|c| {
        let half_extent = hi[c] * 0.5 - lo[c] * 0.5;
        if half_extent > 0.0 { CELLS / half_extent } else { 0.0 }
    });
    points
        .iter()
        .map(|p| {
            let cell = |c: usize| ((p[c] * 0.5 - lo[c] * 0.5) * scale[c]).clamp(0.0, CELLS) as u32;
            hilbert_key(cell(0), cell(1))
        })
        .collect()
}

/// `0..points.len()` in Hilbert order of the points: `order[new] = old`. Points in one cell
/// keep their input order, so the result is deterministic.
pub fn hilbert_order(points: &[[f64; 2]]) -> Vec<usize> {
    let keys = hilbert_keys(points);
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by_key(|&v| keys[v]);
    order
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hilbert_keys_visit_every_cell_of_a_small_grid_once_and_adjacently() {
        // On the coarsest 2×2 level the curve visits (0,0), (0,1), (1,1), (1,0).
        let s = 1u32 << (ORDER - 1);
        let keys = [hilbert_key(0, 0), hilbert_key(0, s), hilbert_key(s, s), hilbert_key(s, 0)];
        assert!(keys.windows(2).all(|w| w[0] < w[1]), "{keys:?}");
    }

    #[test]
    fn the_order_is_a_permutation_that_keeps_neighbours_close() {
        // A 64 × 64 grid given row by row: along the curve, consecutive points are neighbours
        // (one cell apart) far more often than a random order would make them.
        let pts: Vec<[f64; 2]> = (0..4096).map(|i| [(i % 64) as f64, (i / 64) as f64]).collect();
        let order = hilbert_order(&pts);
        let mut sorted = order.clone();
        sorted.sort_unstable();
        assert!(sorted.iter().enumerate().all(|(i, &v)| i == v));
        let adjacent = order.windows(2).filter(|w| {
            let (a, b) = (pts[w[0]], pts[w[1]]);
            (a[0] - b[0]).abs() + (a[1] - b[1]).abs() == 1.0
        });
        assert_eq!(adjacent.count(), 4095, "a Hilbert curve visits a 2^k grid cell by cell");
    }

    #[test]
    fn huge_and_flat_inputs_still_sort() {
        let huge = [[1e308, -1.7e308], [-1.7e308, 1e308], [0.0, 0.0]];
        assert_eq!(hilbert_order(&huge).len(), 3);
        let flat = [[1.0, 5.0], [0.0, 5.0], [2.0, 5.0]];
        assert_eq!(hilbert_order(&flat), vec![1, 0, 2]);
    }
}
