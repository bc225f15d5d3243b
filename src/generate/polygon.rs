//! Polygonal domains: an outer ring and holes, the polygon file format, and validation
//! (every ring simple, holes inside the outer ring and apart from each other).
//!
//! # File format
//!
//! Plain text, one vertex per line as two numbers `x y` (separated by spaces, tabs or a comma).
//! The first ring is the outer boundary. A line `hole` starts a new ring, a hole. Blank lines
//! and everything after `#` are ignored. Rings may be given in either orientation and may
//! repeat their first vertex at the end. Example (a square with a square hole):
//!
//! ```text
//! # outer
//! 0 0
//! 4 0
//! 4 4
//! 0 4
//! hole
//! 1 1
//! 1 3
//! 3 3
//! 3 1
//! ```

use crate::predicates::orient2d;
use crate::regular::cdt::segments_meet;
use std::cmp::Ordering;
use std::path::Path;

/// A polygon with holes. Build it with [`PolygonDomain::new`] (which validates) or
/// [`PolygonDomain::read`].
#[derive(Clone, Debug, PartialEq)]
pub struct PolygonDomain {
    /// The outer ring, counter-clockwise.
    pub outer: Vec<[f64; 2]>,
    /// The holes, each clockwise.
    pub holes: Vec<Vec<[f64; 2]>>,
}

/// Why a polygon is not a valid domain. `line` is the 1-based line of the file (0 when the
/// polygon was not read from a file).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PolygonError {
    /// A line that is not a vertex, a `hole` marker or a comment.
    #[error("{file}:{line}: {what}")]
    Parse {
        /// The file.
        file: String,
        /// The 1-based line.
        line: usize,
        /// What is wrong (quoted to 200 characters).
        what: String,
    },
    /// A ring that is not a simple polygon, or a hole outside the outer ring or touching another.
    #[error("{file}:{line}: ring {ring} {what}")]
    Ring {
        /// The file.
        file: String,
        /// The line where the ring starts.
        line: usize,
        /// The ring (0: the outer boundary).
        ring: usize,
        /// What is wrong with it.
        what: String,
    },
    /// The file could not be read.
    #[error("{file}: cannot read: {what}")]
    Read {
        /// The file.
        file: String,
        /// The operating system's error.
        what: String,
    },
}

/// At most the first 200 characters of `text`, with "…" when cut: a message quotes the
/// offending text, not a 3 MB line.
fn first_chars(text: &str) -> String {
    match text.char_indices().nth(200) {
        Some((cut, _)) => format!("{}…", &text[..cut]),
        None => text.to_string(),
    }
}

impl PolygonDomain {
    /// Validates and orients the rings (outer counter-clockwise, holes clockwise).
    pub fn new(outer: Vec<[f64; 2]>, holes: Vec<Vec<[f64; 2]>>) -> Result<Self, PolygonError> {
        let mut rings = vec![outer];
        rings.extend(holes);
        let lines = vec![0; rings.len()];
        Self::from_rings(rings, &lines, "<polygon>")
    }

    /// Reads the file format of the module docs.
    pub fn read(path: &Path) -> Result<Self, PolygonError> {
        let file = path.display().to_string();
        // The mesh readers' reading: the input size limit, a byte-order mark dropped.
        let text = crate::io::read_file(path).map_err(|e| {
            let message = e.to_string();
            let what = message.strip_prefix(&format!("{file}: ")).unwrap_or(&message).to_string();
            PolygonError::Read { file: file.clone(), what }
        })?;
        Self::parse(&text, &file)
    }

    /// Parses the file format of the module docs; `file` names the source in errors.
    pub fn parse(text: &str, file: &str) -> Result<Self, PolygonError> {
        let mut rings: Vec<Vec<[f64; 2]>> = vec![Vec::new()];
        let mut lines = vec![1usize];
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let body = raw.split('#').next().unwrap_or("").trim();
            if body.is_empty() {
                continue;
            }
            if body.eq_ignore_ascii_case("hole") {
                rings.push(Vec::new());
                lines.push(line);
                continue;
            }
            let parse_err = |what: String| PolygonError::Parse { file: file.to_string(), line, what };
            let fields: Vec<&str> = body.split(|c: char| c.is_whitespace() || c == ',').filter(|s| !s.is_empty()).collect();
            if fields.len() != 2 {
                return Err(parse_err(format!("expected `x y` or `hole`, found {:?}", first_chars(body))));
            }
            let mut p = [0.0; 2];
            for (k, f) in fields.iter().enumerate() {
                let v: f64 = f.parse().map_err(|_| parse_err(format!("{:?} is not a number", first_chars(f))))?;
                if !v.is_finite() {
                    return Err(parse_err(format!("{:?} is not finite", first_chars(f))));
                }
                p[k] = v;
            }
            // A hole is named by its `hole` line, the outer ring by its first vertex.
            if rings.len() == 1 && rings[0].is_empty() {
                lines[0] = line;
            }
            if let Some(r) = rings.last_mut() {
                r.push(p);
            }
        }
        Self::from_rings(rings, &lines, file)
    }

    fn from_rings(mut rings: Vec<Vec<[f64; 2]>>, lines: &[usize], file: &str) -> Result<Self, PolygonError> {
        let err = |ring: usize, what: String| PolygonError::Ring { file: file.to_string(), line: lines[ring], ring, what };
        for (r, ring) in rings.iter_mut().enumerate() {
            if ring.len() > 1 && ring.first() == ring.last() {
                ring.pop();
            }
            if ring.len() < 3 {
                return Err(err(r, format!("has {} vertices; a ring needs at least 3", ring.len())));
            }
            if let Some(i) = (0..ring.len()).find(|&i| ring[i] == ring[(i + 1) % ring.len()]) {
                return Err(err(r, format!("repeats vertex {} {:?}", i + 1, ring[i])));
            }
            let a = signed_area(ring);
            if a == 0.0 {
                return Err(err(r, "has zero area".into()));
            }
            // Outer counter-clockwise, holes clockwise.
            if (a > 0.0) != (r == 0) {
                ring.reverse();
            }
        }
        // Every pair of edges (within a ring and across rings) meets only at shared endpoints
        // of consecutive edges of one ring.
        let edges: Vec<(usize, usize, [f64; 2], [f64; 2])> = rings
            .iter()
            .enumerate()
            .flat_map(|(r, ring)| (0..ring.len()).map(move |i| (r, i, ring[i], ring[(i + 1) % ring.len()])))
            .collect();
        for (x, y) in candidate_pairs(&edges) {
            let ((r1, i1, a, b), (r2, i2, c, d)) = (edges[x], edges[y]);
            {
                let m = rings[r1].len();
                let adjacent = r1 == r2 && (i2 == (i1 + 1) % m || i1 == (i2 + 1) % m);
                let bad = if adjacent {
                    // Consecutive edges share one vertex; they must not fold back onto each other.
                    let (p, q, s) = if i2 == (i1 + 1) % m { (a, b, d) } else { (c, d, b) };
                    orient2d(p, q, s) == Ordering::Equal && dot(sub(p, q), sub(s, q)) > 0.0
                } else {
                    segments_meet(a, b, c, d)
                };
                if bad {
                    let what = if r1 == r2 {
                        format!("is not simple: edges {} and {} meet", i1 + 1, i2 + 1)
                    } else {
                        format!("meets ring {r2} (edge {} of ring {r1}, edge {} of ring {r2})", i1 + 1, i2 + 1)
                    };
                    return Err(err(r1.max(r2), what));
                }
            }
        }
        // With no crossings, a ring is inside another iff one of its vertices is.
        for h in 1..rings.len() {
            if !point_in_ring(rings[h][0], &rings[0]) {
                return Err(err(h, "is a hole outside the outer ring".into()));
            }
            if let Some(g) = (1..rings.len()).find(|&g| g != h && point_in_ring(rings[h][0], &rings[g])) {
                return Err(err(h, format!("is a hole inside hole {g}")));
            }
        }
        let outer = rings.remove(0);
        Ok(PolygonDomain { outer, holes: rings })
    }

    /// All rings, outer first.
    pub fn rings(&self) -> impl Iterator<Item = &Vec<[f64; 2]>> {
        std::iter::once(&self.outer).chain(self.holes.iter())
    }

    /// Area of the domain (outer minus holes).
    pub fn area(&self) -> f64 {
        signed_area(&self.outer) + self.holes.iter().map(|h| signed_area(h)).sum::<f64>()
    }

    /// Whether `p` is strictly inside the domain (even-odd rule over all rings).
    pub fn contains(&self, p: [f64; 2]) -> bool {
        self.rings().filter(|r| point_in_ring(p, r)).count() % 2 == 1
    }
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// The pairs `(x, y)`, `x < y`, of edges whose bounding boxes share a cell of a uniform grid over
/// the polygon (about one edge per cell), in increasing order: every pair that can meet is among
/// them (two segments that meet share the cell of a common point; the cell of a coordinate is
/// monotone in it), so checking these in order finds the first bad pair the all-pairs loop
/// would, in about linear time instead of quadratic (6.3 s at 20k ring vertices).
fn candidate_pairs(edges: &[(usize, usize, [f64; 2], [f64; 2])]) -> Vec<(usize, usize)> {
    let n = edges.len();
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for &(_, _, a, b) in edges {
        for k in 0..2 {
            lo[k] = lo[k].min(a[k]).min(b[k]);
            hi[k] = hi[k].max(a[k]).max(b[k]);
        }
    }
    let side = ((n as f64).sqrt().ceil() as usize).clamp(1, 4096);
    let size = [(hi[0] - lo[0]) / side as f64, (hi[1] - lo[1]) / side as f64];
    let cell = |v: f64, k: usize| {
        if !(size[k] > 0.0) {
            return 0;
        }
        (((v - lo[k]) / size[k]).floor().max(0.0) as usize).min(side - 1)
    };
    let mut in_cell: Vec<Vec<u32>> = vec![Vec::new(); side * side];
    for (e, &(_, _, a, b)) in edges.iter().enumerate() {
        let (x0, x1) = (cell(a[0].min(b[0]), 0), cell(a[0].max(b[0]), 0));
        let (y0, y1) = (cell(a[1].min(b[1]), 1), cell(a[1].max(b[1]), 1));
        for cy in y0..=y1 {
            for cx in x0..=x1 {
                in_cell[cy * side + cx].push(e as u32);
            }
        }
    }
    let mut pairs: Vec<(usize, usize)> = Vec::new();
    for members in &in_cell {
        for (k, &x) in members.iter().enumerate() {
            pairs.extend(members[k + 1..].iter().map(|&y| (x.min(y) as usize, x.max(y) as usize)));
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    pairs
}

/// Shoelace area, positive for counter-clockwise rings.
pub(crate) fn signed_area(ring: &[[f64; 2]]) -> f64 {
    let m = ring.len();
    0.5 * (0..m).map(|i| {
        let (p, q) = (ring[i], ring[(i + 1) % m]);
        p[0] * q[1] - q[0] * p[1]
    }).sum::<f64>()
}

/// Even-odd point-in-polygon test (crossing number of a rightward ray; exact orientation).
pub(crate) fn point_in_ring(p: [f64; 2], ring: &[[f64; 2]]) -> bool {
    let m = ring.len();
    let mut inside = false;
    for i in 0..m {
        let (a, b) = (ring[i], ring[(i + 1) % m]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            // The ray crosses edge ab iff p is left of the upward-directed edge.
            let (lo, hi) = if a[1] < b[1] { (a, b) } else { (b, a) };
            if orient2d(lo, hi, p) == Ordering::Greater {
                inside = !inside;
            }
        }
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_finds_every_pair_of_segments_that_meet() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(11);
        for trial in 0..40 {
            // Short and long segments, some axis-aligned, some sharing endpoints.
            let n = 5 + trial * 5;
            let mut pt = || [rng.random_range(0.0..1.0f64), rng.random_range(0.0..1.0f64)];
            let mut edges = Vec::new();
            for i in 0..n {
                let a = pt();
                let b = match i % 4 {
                    0 => [a[0], a[1] + 0.1],
                    1 => [a[0] + 0.02, a[1] + 0.01],
                    2 => pt(),
                    _ => edges.last().map_or(pt(), |e: &(usize, usize, [f64; 2], [f64; 2])| e.2),
                };
                edges.push((0, i, a, b));
            }
            let candidates: std::collections::HashSet<(usize, usize)> = candidate_pairs(&edges).into_iter().collect();
            for x in 0..n {
                for y in x + 1..n {
                    let ((_, _, a, b), (_, _, c, d)) = (edges[x], edges[y]);
                    if segments_meet(a, b, c, d) {
                        assert!(candidates.contains(&(x, y)), "trial {trial}: segments {x} and {y} meet but were not paired");
                    }
                }
            }
        }
    }

    #[test]
    fn parses_square_with_hole_and_orients_rings() {
        let d = PolygonDomain::parse("# s\n0 0\n0 4\n4 4\n4 0\n0 0\nhole\n1 1\n3 1\n3 3\n1 3\n", "t").unwrap();
        assert!(signed_area(&d.outer) > 0.0);
        assert!(signed_area(&d.holes[0]) < 0.0);
        assert_eq!(d.outer.len(), 4);
        assert_eq!(d.area(), 12.0);
        assert!(d.contains([0.5, 0.5]) && !d.contains([2.0, 2.0]) && !d.contains([5.0, 1.0]));
    }

    #[test]
    fn bad_polygons_name_the_line() {
        let e = PolygonDomain::parse("0 0\n1 0\nx 1\n", "f.poly").unwrap_err();
        assert!(e.to_string().starts_with("f.poly:3:"), "{e}");
        // Asymmetric, so its signed area is not zero and the simplicity check is what fires.
        let bowtie = PolygonDomain::parse("0 0\n2 2\n2 0\n0 1\n", "b").unwrap_err();
        assert!(bowtie.to_string().contains("not simple"), "{bowtie}");
        let out = PolygonDomain::parse("0 0\n1 0\n1 1\nhole\n5 5\n6 5\n6 6\n", "h").unwrap_err();
        assert!(out.to_string().starts_with("h:4:") && out.to_string().contains("outside"), "{out}");
        let two = PolygonDomain::parse("0 0\n1 0\n", "t").unwrap_err();
        assert!(two.to_string().contains("at least 3"), "{two}");
    }
}
