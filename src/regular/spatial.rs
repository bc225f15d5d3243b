//! Insertion order: BRIO (biased randomized insertion order) with each round sorted along the
//! crate's Hilbert curve ([`hilbert_keys`]). Deterministic (fixed seed), so a build is
//! reproducible.

use crate::mesh::hilbert_keys;

/// A BRIO order of `0..points.len()`: a random subset of about half the points goes last,
/// half of the rest before it, and so on; each round is sorted along the Hilbert curve.
pub fn brio_order(points: &[[f64; 2]]) -> Vec<u32> {
    let n = points.len();
    let keys = hilbert_keys(points);
    let mut idx: Vec<u32> = (0..n as u32).collect();
    // Fisher–Yates with splitmix64.
    let mut state: u64 = 0x0123_4567_89AB_CDEF;
    let mut next = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    for i in (1..n).rev() {
        let j = (next() % (i as u64 + 1)) as usize;
        idx.swap(i, j);
    }
    // Rounds: [0, n/2^k), ..., [n/4, n/2), [n/2, n); tiny rounds are merged into the first.
    let mut bounds = vec![n];
    let mut m = n;
    while m > 1000 {
        m /= 2;
        bounds.push(m);
    }
    bounds.push(0);
    bounds.reverse();
    for w in bounds.windows(2) {
        idx[w[0]..w[1]].sort_unstable_by_key(|&i| keys[i as usize]);
    }
    idx
}

#[cfg(test)]
mod tests {
    #[test]
    fn brio_is_a_permutation() {
        let pts: Vec<[f64; 2]> = (0..5000).map(|i| [(i as f64 * 0.37).sin(), (i as f64 * 0.11).cos()]).collect();
        let mut o = super::brio_order(&pts);
        o.sort_unstable();
        assert!(o.iter().enumerate().all(|(i, &v)| i as u32 == v));
        let huge = [[1e300, -1e300], [-1e300, 1e300], [0.0, 0.0]];
        assert_eq!(super::brio_order(&huge).len(), 3);
    }
}
