//! Fill-reducing orderings for the Cholesky factor of a mesh Laplacian, and the factor's exact
//! size under an ordering.
//!
//! [`nested_dissection`] is geometric: a part is split at the median of its longer extent, and
//! the separator is the smallest set of vertices within a few hops of that line whose removal
//! disconnects the two sides (a minimum vertex cut, `BAND`); each side is ordered the same way
//! before the separator, which comes last, down to parts of `LEAF` vertices, which faer's
//! minimum degree orders. On a planar mesh the separators are short (under √n vertices), and
//! letting them follow the mesh's longer edges rather than the straight line is what brings the
//! fill to a graph partitioner's: on the 1M-vertex DEC matrix of `examples/dec_scale.rs`,
//! nnz(L) 32.6M to 33.1M against METIS's 32.9M and AMD's 38.1M (CHOLMOD's own counts,
//! `scripts/cholmod_compare.sh`), for a fraction of either's analysis time. The two sides are
//! independent and run in parallel; the order is the same on any number of threads (each side's
//! result is concatenated in a fixed order, and a side only reads the labels of its own
//! vertices' neighbours, which no other side changes into its own label).
//!
//! [`factor_nnz`] counts the entries of `L` (diagonal included) for a given elimination order by
//! the elimination-tree walk: the solver's own buffer can hold more (faer's supernodes are
//! padded), and the entry count is what other solvers report.
//!
//! ```
//! use hotmesh::dec::ordering::{factor_nnz, nested_dissection, Graph};
//! // The path 0 – 1 – 2 – 3 – 4 as a lower-triangular pattern (diagonal and one entry below it).
//! let (col_ptr, row_idx) = (vec![0, 2, 4, 6, 8, 9], vec![0, 1, 1, 2, 2, 3, 3, 4, 4]);
//! let graph = Graph::from_lower(5, &col_ptr, &row_idx);
//! let points: Vec<[f64; 2]> = (0..5).map(|i| [i as f64, 0.0]).collect();
//! let order = nested_dissection(&points, &graph);
//! let mut sorted = order.clone();
//! sorted.sort();
//! assert_eq!(sorted, vec![0, 1, 2, 3, 4]); // a permutation
//! assert!(factor_nnz(&graph, &order) >= 9); // no order has fewer entries than the matrix
//! ```

use std::sync::atomic::{AtomicU32, AtomicU64, Ordering::Relaxed};

/// The symmetric adjacency of a sparse matrix (diagonal left out), in compressed rows.
#[derive(Clone, Debug)]
pub struct Graph {
    start: Vec<usize>,
    adjacent: Vec<u32>,
}

impl Graph {
    /// From the pattern of a lower triangle in compressed columns (rows of column `c` in
    /// `row_idx[col_ptr[c]..col_ptr[c + 1]]`, each `>= c`).
    pub fn from_lower(n: usize, col_ptr: &[usize], row_idx: &[usize]) -> Graph {
        let mut start = vec![0usize; n + 1];
        let off_diagonal = || (0..n).flat_map(move |c| row_idx[col_ptr[c]..col_ptr[c + 1]].iter().map(move |&r| (r, c))).filter(|&(r, c)| r != c);
        for (r, c) in off_diagonal() {
            start[r + 1] += 1;
            start[c + 1] += 1;
        }
        for v in 0..n {
            start[v + 1] += start[v];
        }
        let mut next = start.clone();
        let mut adjacent = vec![0u32; start[n]];
        for (r, c) in off_diagonal() {
            adjacent[next[r]] = c as u32;
            next[r] += 1;
            adjacent[next[c]] = r as u32;
            next[c] += 1;
        }
        Graph { start, adjacent }
    }

    /// The number of rows and columns.
    pub fn n(&self) -> usize {
        self.start.len() - 1
    }

    fn neighbors(&self, v: u32) -> &[u32] {
        &self.adjacent[self.start[v as usize]..self.start[v as usize + 1]]
    }
}

/// Parts of at most this many vertices are not split but ordered by minimum degree (faer's
/// AMD on the part's own edges): at 1M vertices, leaves of 1024 to 4096 gave the least fill
/// (32.6M to 33.2M, against 34M and more for leaves of 128) for 0.6 to 0.8 s of ordering on
/// two threads.
const LEAF: usize = 2048;

/// How far (in hops) from the median line a separator may wander to be shorter: at 1M
/// vertices, 0 hops (the crossing edges' minimum cover) gave nnz(L) 42.8M, 2 hops 34.2M, 3
/// hops 32.9M, 5 hops 32.6M for twice the time.
const BAND: usize = 3;

/// Marks a vertex of the band a part's separator is sought in (part ids stay below 2^62).
const IN_BAND: u64 = 1 << 63;

/// Parts at least this large split their halves on two threads.
const PARALLEL: usize = 20_000;

/// A geometric nested-dissection order of `graph`'s vertices, whose points are `points`:
/// `order[k]` is the vertex eliminated `k`-th.
pub fn nested_dissection(points: &[[f64; 2]], graph: &Graph) -> Vec<usize> {
    dissection(points, graph, LEAF, BAND)
}

/// [`nested_dissection`] with parts of at most `leaf` vertices left to minimum degree and
/// separators within `band` hops of the median cut.
fn dissection(points: &[[f64; 2]], graph: &Graph, leaf: usize, band: usize) -> Vec<usize> {
    let n = graph.n();
    assert_eq!(points.len(), n, "one point per vertex");
    assert!(n < u32::MAX as usize, "vertex ids fit in u32");
    // part[v]: the subproblem v belongs to, in heap numbering (root 1, children 2k and 2k+1);
    // 0 once v is in a separator. Depth stays below 64: every split halves the part.
    let part: Vec<AtomicU64> = (0..n).map(|_| AtomicU64::new(1)).collect();
    let slot: Vec<AtomicU32> = (0..n).map(|_| AtomicU32::new(0)).collect();
    let cx = Dissection { points, graph, part: &part, slot: &slot, leaf: leaf.max(1), band };
    let order = cx.dissect(1, (0..n as u32).collect());
    order.into_iter().map(|v| v as usize).collect()
}

struct Dissection<'a> {
    points: &'a [[f64; 2]],
    graph: &'a Graph,
    part: &'a [AtomicU64],
    /// A band vertex's place in its part's band (scratch, [`Dissection::minimum_separator`]).
    slot: &'a [AtomicU32],
    /// Parts of at most this many vertices are ordered by minimum degree ([`LEAF`]).
    leaf: usize,
    /// How many hops from the median cut a separator vertex may lie ([`BAND`]).
    band: usize,
}

impl Dissection<'_> {
    /// Orders `verts` (all labelled `id`): both halves first, then their separator.
    fn dissect(&self, id: u64, verts: Vec<u32>) -> Vec<u32> {
        if verts.len() <= self.leaf || id >= 1 << 62 {
            return self.minimum_degree(verts);
        }
        let (id_left, id_right) = (2 * id, 2 * id + 1);
        let (left, right, separator) = self.split(verts, id_left, id_right);
        let (mut first, second) = if left.len() + right.len() >= PARALLEL {
            rayon::join(|| self.dissect(id_left, left), || self.dissect(id_right, right))
        } else {
            (self.dissect(id_left, left), self.dissect(id_right, right))
        };
        first.extend(second);
        first.extend(separator);
        first
    }

    /// Splits a part at the median of its longer extent and separates the halves: (left, right,
    /// separator), labelled `id_left`, `id_right` and 0.
    fn split(&self, mut verts: Vec<u32>, id_left: u64, id_right: u64) -> (Vec<u32>, Vec<u32>, Vec<u32>) {
        let axis = self.longer_axis(&verts);
        let key = |v: &u32| (self.points[*v as usize][axis], *v);
        let mid = verts.len() / 2;
        verts.select_nth_unstable_by(mid, |a, b| {
            let (ka, kb) = (key(a), key(b));
            ka.0.total_cmp(&kb.0).then(ka.1.cmp(&kb.1))
        });
        let mut right = verts.split_off(mid);
        let mut left = verts;
        for &v in &left {
            self.part[v as usize].store(id_left, Relaxed);
        }
        for &v in &right {
            self.part[v as usize].store(id_right, Relaxed);
        }
        let separator = self.minimum_separator(&mut left, &mut right, id_left, id_right);
        for &v in &separator {
            self.part[v as usize].store(0, Relaxed);
        }
        (left, right, separator)
    }

    /// The fewest vertices within [`Dissection::band`] hops of the median cut whose removal
    /// leaves no edge between the two sides: a minimum vertex cut (unit vertex capacities, one
    /// side's far part the source, the other's the sink) by augmenting paths, in phases of
    /// depth-first searches that share one visited set. With no band this is a minimum vertex
    /// cover of the crossing edges (König). A wider band lets the separator leave the straight
    /// line for a path along the mesh's longer edges, with fewer vertices; the fill grows with
    /// the separators' size. The sides move with the cut: `left` and `right` are rewritten (and
    /// relabelled), and the separator returned.
    fn minimum_separator(&self, left: &mut Vec<u32>, right: &mut Vec<u32>, id_left: u64, id_right: u64) -> Vec<u32> {
        let label = |u: u32| self.part[u as usize].load(Relaxed);
        // A band vertex is labelled with its side's id and IN_BAND, and `slot` holds its place
        // in the band: both written only for this part's vertices, so no other part reads them
        // as its own.
        let local = |u: u32| {
            let l = label(u);
            (l == id_left | IN_BAND || l == id_right | IN_BAND).then(|| self.slot[u as usize].load(Relaxed))
        };
        // The band: layers from the crossing edges' ends, each side within itself.
        let mut band: Vec<u32> = Vec::new();
        let mut on_right: Vec<bool> = Vec::new();
        let mut outermost: Vec<bool> = Vec::new();
        for (list, own, other, is_right) in [(&*left, id_left, id_right, false), (&*right, id_right, id_left, true)] {
            let mut layer: Vec<u32> = list
                .iter()
                .copied()
                .filter(|&v| self.graph.neighbors(v).iter().any(|&u| label(u) & !IN_BAND == other))
                .collect();
            let mut depth_start = band.len();
            let add = |v: u32, band: &mut Vec<u32>, on_right: &mut Vec<bool>| {
                self.slot[v as usize].store(band.len() as u32, Relaxed);
                self.part[v as usize].store(own | IN_BAND, Relaxed);
                band.push(v);
                on_right.push(is_right);
            };
            // The first layer is found before any of it is marked (a mark would hide a vertex
            // from its neighbours' test).
            for &v in &layer {
                add(v, &mut band, &mut on_right);
            }
            for _ in 0..self.band {
                let mut next = Vec::new();
                for &v in &layer {
                    for &u in self.graph.neighbors(v) {
                        if label(u) == own {
                            add(u, &mut band, &mut on_right);
                            next.push(u);
                        }
                    }
                }
                if next.is_empty() {
                    break;
                }
                depth_start = band.len() - next.len();
                layer = next;
            }
            // The deepest layer touches the side's far part, or is all there is of the side:
            // either way the terminal reaches it.
            outermost.resize(band.len(), false);
            outermost[depth_start..].iter_mut().for_each(|o| *o = true);
        }
        let m = band.len();
        if m == 0 {
            return Vec::new();
        }
        // Each band vertex's band neighbours, and whether the source (left, beyond the band) or
        // the sink (right, beyond the band) is next to it.
        let mut start = Vec::with_capacity(m + 1);
        start.push(0usize);
        let mut adjacent: Vec<u32> = Vec::new();
        let (mut source_next, mut sink_next) = (vec![false; m], vec![false; m]);
        for (i, &v) in band.iter().enumerate() {
            for &u in self.graph.neighbors(v) {
                match local(u) {
                    Some(j) => adjacent.push(j),
                    None if label(u) == id_left => source_next[i] = true,
                    None if label(u) == id_right => sink_next[i] = true,
                    None => {}
                }
            }
            start.push(adjacent.len());
            if outermost[i] {
                if on_right[i] {
                    sink_next[i] = true;
                } else {
                    source_next[i] = true;
                }
            }
        }
        // Flow state: a vertex carries at most one unit, fed by `feeder` (a band vertex or the
        // source). Nodes: 2i = vertex i's entry, 2i + 1 its exit.
        const SOURCE: u32 = u32::MAX;
        const SINK: u32 = u32::MAX - 1;
        let mut carrying = vec![false; m];
        let mut feeder = vec![SOURCE; m];
        // The residual moves from `node`, the k-th of them.
        let step = |node: u32, k: usize, carrying: &[bool], feeder: &[u32]| -> Option<Option<u32>> {
            let i = (node / 2) as usize;
            if node % 2 == 0 {
                // Entry: through the vertex when it is free, else back to its feeder's exit.
                let moves = [(!carrying[i]).then_some(node + 1), (carrying[i] && feeder[i] != SOURCE).then(|| 2 * feeder[i] + 1)];
                return moves.get(k).map(|&mv| mv);
            }
            // Exit: to the sink, to any band neighbour's entry, back to its own entry.
            let neighbours = &adjacent[start[i]..start[i + 1]];
            match k {
                0 => Some(sink_next[i].then_some(SINK)),
                k if k <= neighbours.len() => Some(Some(2 * neighbours[k - 1])),
                k if k == neighbours.len() + 1 => Some(carrying[i].then_some(node - 1)),
                _ => None,
            }
        };
        // visited[node] == phase: reached in this phase (one array for all phases).
        let mut visited = vec![0u32; 2 * m];
        let mut phase = 0;
        loop {
            phase += 1;
            let mut augmented = false;
            for s in (0..m).filter(|&i| source_next[i]) {
                if visited[2 * s] == phase {
                    continue;
                }
                visited[2 * s] = phase;
                let mut stack: Vec<(u32, usize)> = vec![(2 * s as u32, 0)];
                while let Some(&mut (node, ref mut k)) = stack.last_mut() {
                    let Some(mv) = step(node, *k, &carrying, &feeder) else {
                        stack.pop();
                        continue;
                    };
                    *k += 1;
                    match mv {
                        None => {}
                        Some(SINK) => {
                            // Augment along the stack: S → entry, then each consecutive pair.
                            let path: Vec<u32> = stack.iter().map(|e| e.0).collect();
                            feeder[(path[0] / 2) as usize] = SOURCE;
                            for w in path.windows(2) {
                                let (a, b) = (w[0], w[1]);
                                let (va, vb) = ((a / 2) as usize, (b / 2) as usize);
                                if va == vb {
                                    carrying[va] = a % 2 == 0; // entry → exit takes it, exit → entry frees it
                                } else if a % 2 == 1 && b % 2 == 0 {
                                    feeder[vb] = va as u32; // a new unit from a into b
                                }
                                // entry → another's exit cancels that vertex's unit into this one:
                                // the path has already given this vertex its new feeder.
                            }
                            augmented = true;
                            break;
                        }
                        Some(next) if visited[next as usize] != phase => {
                            visited[next as usize] = phase;
                            stack.push((next, 0));
                        }
                        Some(_) => {}
                    }
                }
            }
            if !augmented {
                break;
            }
        }
        // The cut: entries the source reaches whose exits it does not.
        let cut = |i: usize| visited[2 * i] == phase && visited[2 * i + 1] != phase;
        let source_side = |i: usize| visited[2 * i + 1] == phase;
        let separator: Vec<u32> = (0..m).filter(|&i| cut(i)).map(|i| band[i]).collect();
        let side_of = |v: u32, was_right: bool| match local(v) {
            Some(i) if cut(i as usize) => None,
            Some(i) => Some(!source_side(i as usize)),
            None => Some(was_right),
        };
        let (mut new_left, mut new_right) = (Vec::with_capacity(left.len()), Vec::with_capacity(right.len()));
        for (list, was_right) in [(&*left, false), (&*right, true)] {
            for &v in list {
                match side_of(v, was_right) {
                    Some(false) => new_left.push(v),
                    Some(true) => new_right.push(v),
                    None => {}
                }
            }
        }
        let sides: Vec<Option<bool>> = band.iter().map(|&v| side_of(v, false)).collect();
        for (&v, side) in band.iter().zip(sides) {
            match side {
                Some(false) => self.part[v as usize].store(id_left, Relaxed),
                Some(true) => self.part[v as usize].store(id_right, Relaxed),
                None => {}
            }
        }
        *left = new_left;
        *right = new_right;
        separator
    }

    /// `verts` (one part, whose edges to other parts lead to separators ordered later) in faer's
    /// approximate minimum degree order of the part's own graph.
    fn minimum_degree(&self, mut verts: Vec<u32>) -> Vec<u32> {
        use faer::dyn_stack::{MemBuffer, MemStack};
        use faer::sparse::linalg::amd;
        let n = verts.len();
        if n <= 2 {
            return verts;
        }
        verts.sort_unstable();
        let mut col_ptr = Vec::with_capacity(n + 1);
        col_ptr.push(0usize);
        let mut row_idx = Vec::new();
        for &v in &verts {
            let start = row_idx.len();
            row_idx.extend(self.graph.neighbors(v).iter().filter_map(|u| verts.binary_search(u).ok()));
            row_idx[start..].sort_unstable();
            col_ptr.push(row_idx.len());
        }
        // Sorted, unique and in range by construction: the check cannot fail.
        let pattern = faer::sparse::SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx);
        let (mut forward, mut inverse) = (vec![0usize; n], vec![0usize; n]);
        let Ok(mut mem) = MemBuffer::try_new(amd::order_scratch::<usize>(n, row_idx.len())) else {
            return verts;
        };
        match amd::order(&mut forward, &mut inverse, pattern, amd::Control::default(), MemStack::new(&mut mem)) {
            Ok(_) => forward.iter().map(|&k| verts[k]).collect(),
            Err(_) => verts,
        }
    }

    fn longer_axis(&self, verts: &[u32]) -> usize {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for &v in verts {
            let p = self.points[v as usize];
            for a in 0..2 {
                lo[a] = lo[a].min(p[a]);
                hi[a] = hi[a].max(p[a]);
            }
        }
        usize::from(hi[1] - lo[1] > hi[0] - lo[0])
    }
}

/// Entries of the Cholesky factor `L` (diagonal included) of a matrix with `graph`'s pattern
/// when vertex `order[k]` is eliminated `k`-th: the column counts of the elimination tree,
/// found by walking each row's subtree (time proportional to the entries counted).
pub fn factor_nnz(graph: &Graph, order: &[usize]) -> u64 {
    let n = graph.n();
    assert_eq!(order.len(), n, "an order of every vertex");
    let mut position = vec![0u32; n];
    for (k, &v) in order.iter().enumerate() {
        position[v] = k as u32;
    }
    const NONE: u32 = u32::MAX;
    let mut parent = vec![NONE; n];
    let mut visited = vec![NONE; n];
    let mut entries = n as u64;
    for (j, &v) in order.iter().enumerate() {
        let j = j as u32;
        visited[j as usize] = j;
        for &u in graph.neighbors(v as u32) {
            let mut i = position[u as usize];
            if i >= j {
                continue;
            }
            // Up the tree from i to the first column this row has met: each step is an entry
            // L[j, i] of row j.
            while visited[i as usize] != j {
                visited[i as usize] = j;
                entries += 1;
                let up = parent[i as usize];
                if up == NONE {
                    parent[i as usize] = j;
                    break;
                }
                i = up;
            }
        }
    }
    entries
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 5-point grid Laplacian's pattern on a `k × k` grid, with its points.
    fn grid(k: usize) -> (Vec<[f64; 2]>, Graph) {
        let id = |i: usize, j: usize| i * k + j;
        let (mut col_ptr, mut row_idx) = (vec![0], Vec::new());
        for c in 0..k * k {
            let (i, j) = (c / k, c % k);
            row_idx.push(c);
            if j + 1 < k {
                row_idx.push(id(i, j + 1));
            }
            if i + 1 < k {
                row_idx.push(id(i + 1, j));
            }
            col_ptr.push(row_idx.len());
        }
        let points = (0..k * k).map(|c| [(c % k) as f64, (c / k) as f64]).collect();
        (points, Graph::from_lower(k * k, &col_ptr, &row_idx))
    }

    /// nnz(L) by dense symbolic elimination: the reference the tree walk must match.
    fn dense_fill(graph: &Graph, order: &[usize]) -> u64 {
        let n = graph.n();
        let mut pos = vec![0; n];
        for (k, &v) in order.iter().enumerate() {
            pos[v] = k;
        }
        let mut a = vec![vec![false; n]; n];
        for v in 0..n {
            for &u in graph.neighbors(v as u32) {
                a[pos[v]][pos[u as usize]] = true;
            }
        }
        let mut count = 0;
        for k in 0..n {
            let below: Vec<usize> = (k + 1..n).filter(|&i| a[i][k]).collect();
            count += 1 + below.len() as u64;
            for &i in &below {
                for &j in &below {
                    a[i][j] = true;
                }
            }
        }
        count
    }

    /// A triangulated `k × k` grid with every vertex moved at random (a fixed generator),
    /// diagonals chosen at random: an irregular planar mesh graph.
    fn irregular(k: usize, seed: u64) -> (Vec<[f64; 2]>, Graph) {
        let mut state = seed;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let id = |i: usize, j: usize| i * k + j;
        let points: Vec<[f64; 2]> = (0..k * k).map(|c| [(c % k) as f64 + 0.4 * (next() - 0.5), (c / k) as f64 + 0.4 * (next() - 0.5)]).collect();
        let mut lower: Vec<Vec<usize>> = (0..k * k).map(|c| vec![c]).collect();
        let mut edge = |a: usize, b: usize| lower[a.min(b)].push(a.max(b));
        for i in 0..k {
            for j in 0..k {
                if j + 1 < k {
                    edge(id(i, j), id(i, j + 1));
                }
                if i + 1 < k {
                    edge(id(i, j), id(i + 1, j));
                }
                if i + 1 < k && j + 1 < k {
                    if next() < 0.5 {
                        edge(id(i, j), id(i + 1, j + 1));
                    } else {
                        edge(id(i, j + 1), id(i + 1, j));
                    }
                }
            }
        }
        let (mut col_ptr, mut row_idx) = (vec![0], Vec::new());
        for mut rows in lower {
            rows.sort_unstable();
            row_idx.extend(rows);
            col_ptr.push(row_idx.len());
        }
        (points, Graph::from_lower(k * k, &col_ptr, &row_idx))
    }

    /// The Delaunay triangulation of `n` uniform random points in the unit square.
    fn delaunay(n: usize, seed: u64) -> (Vec<[f64; 2]>, Graph) {
        let m = crate::dec::random_square(n, seed);
        let k = m.n_vertices();
        let mut lower: Vec<Vec<usize>> = (0..k).map(|c| vec![c]).collect();
        for [a, b] in m.topology.edges() {
            let (a, b) = (a.index(), b.index());
            lower[a.min(b)].push(a.max(b));
        }
        let (mut col_ptr, mut row_idx) = (vec![0], Vec::new());
        for mut rows in lower {
            rows.sort_unstable();
            row_idx.extend(rows);
            col_ptr.push(row_idx.len());
        }
        (m.labels.points.clone(), Graph::from_lower(k, &col_ptr, &row_idx))
    }

    fn is_permutation(order: &[usize], n: usize) -> bool {
        let mut sorted = order.to_vec();
        sorted.sort_unstable();
        sorted == (0..n).collect::<Vec<_>>()
    }

    #[test]
    fn the_order_is_a_permutation_and_the_tree_walk_counts_the_fill() {
        for k in [1, 3, 7, 12, 20] {
            for (points, g) in [grid(k), irregular(k, k as u64)] {
                let natural: Vec<usize> = (0..k * k).collect();
                for band in [0, BAND] {
                    let order = dissection(&points, &g, 8, band);
                    assert!(is_permutation(&order, k * k), "{k}×{k}, band {band}");
                    assert_eq!(factor_nnz(&g, &order), dense_fill(&g, &order), "{k}×{k}, band {band}");
                }
                assert_eq!(factor_nnz(&g, &natural), dense_fill(&g, &natural), "{k}×{k}");
                assert!(is_permutation(&nested_dissection(&points, &g), k * k));
            }
        }
    }

    #[test]
    fn a_split_separates_and_a_band_shortens_the_separator() {
        for seed in 0..6 {
            let (points, g) = delaunay(4000, seed);
            let n = g.n();
            let mut sizes = Vec::new();
            for band in [0, 1, 3] {
                let part: Vec<AtomicU64> = (0..n).map(|_| AtomicU64::new(1)).collect();
                let slot: Vec<AtomicU32> = (0..n).map(|_| AtomicU32::new(0)).collect();
                let cx = Dissection { points: &points, graph: &g, part: &part, slot: &slot, leaf: 8, band };
                let (left, right, separator) = cx.split((0..n as u32).collect(), 2, 3);
                let mut all: Vec<u32> = left.iter().chain(&right).chain(&separator).copied().collect();
                all.sort_unstable();
                assert_eq!(all, (0..n as u32).collect::<Vec<_>>(), "band {band}: the three sets partition the part");
                let side = |v: u32| part[v as usize].load(Relaxed);
                for &v in &left {
                    assert_eq!(side(v), 2);
                    assert!(g.neighbors(v).iter().all(|&u| side(u) != 3), "band {band}: an edge from left to right");
                }
                assert!(right.iter().all(|&v| side(v) == 3) && separator.iter().all(|&v| side(v) == 0));
                // Both sides keep most of the part.
                assert!(left.len().min(right.len()) * 3 > n, "band {band}: {} | {}", left.len(), right.len());
                sizes.push(separator.len());
            }
            // A wider band can only find a cut at least as small (the narrower band's cut is
            // one of its candidates), and on a Delaunay mesh it finds a smaller one: the
            // straight line's crossing edges are not the mesh's narrowest barrier.
            assert!(sizes[2] <= sizes[1] && sizes[1] <= sizes[0], "seed {seed}: {sizes:?}");
            assert!(sizes[2] < sizes[0], "seed {seed}: {sizes:?}");
        }
    }

    #[test]
    fn dissection_beats_the_banded_order_on_a_large_grid() {
        // The natural order of a k × k grid fills the band: about k³ entries. Nested dissection
        // is O(k² log k).
        let k = 120;
        let (points, g) = grid(k);
        let natural: Vec<usize> = (0..k * k).collect();
        let banded = factor_nnz(&g, &natural);
        for leaf in [8, LEAF] {
            let nd = factor_nnz(&g, &dissection(&points, &g, leaf, BAND));
            assert!(2 * nd < banded, "nested dissection (leaves of {leaf}) {nd}, banded {banded}");
        }
    }

    #[test]
    fn the_order_does_not_depend_on_the_thread_count() {
        let (points, g) = irregular(300, 7);
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(|| (nested_dissection(&points, &g), dissection(&points, &g, 8, BAND)))
        };
        assert_eq!(run(1), run(4));
    }
}
