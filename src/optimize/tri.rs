//! A small flip structure for the optimizer: triangles with their neighbours, the input's
//! boundary edges as constraints (never flipped), and the three local operations the loops
//! need — Lawson flips to regularity, vertex removal (flips down to degree 3, then a 3→1
//! merge) and vertex insertion (1→3 split, then flips).
//!
//! Why here and not in `regular`: the optimizer's domain is the input mesh's boundary, which
//! need not be convex (an L-shape); `regular::repair` triangulates the convex hull. This is the
//! internal seam ([`super::retri`]) until the constrained handle of `regular` lands.
//!
//! Every predicate is exact ([`crate::predicates`]). A flip is done only when its quadrilateral
//! is strictly convex, so no operation creates an inverted triangle from a valid one.
//!
//! ```
//! use hotmesh::optimize::tri::FlipMesh;
//! // A mesh whose labels moved: flips make it regular again, in place.
//! let mesh = hotmesh::dec::unit_square_mesh(6, 0.0, 1);
//! let mut labels = mesh.labels.clone();
//! let v = (0..mesh.n_vertices()).find(|&v| !mesh.topology.boundary_vertex_mask()[v]).unwrap();
//! labels.points[v][1] += 0.08;
//! let mut flips = FlipMesh::from_topology(&mesh.topology);
//! let made = flips.make_regular(&labels, None).expect("no fold");
//! let regular = flips.to_mesh(&labels);
//! assert!(made > 0 && hotmesh::regular::check(&regular).regular);
//! ```

use crate::mesh::{LabeledMesh, Labels, Topology, VertexId};
use crate::predicates::{orient2d, power_test, WPoint};
use rayon::prelude::*;
use std::cmp::Ordering;

const NONE: u32 = u32::MAX;

/// Why the structure cannot be made regular (the caller rejects the trial point).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stuck {
    /// A triangle is clockwise or flat: the labels folded the mesh.
    Inverted,
    /// A non-regular interior edge whose quadrilateral is not convex remains (a vertex would
    /// have to become hidden, which the count-keeping loops do not allow).
    Unflippable,
    /// The local operation has no valid configuration (e.g. removal of a boundary vertex).
    Invalid,
}

/// A triangulation that edge flips edit in place: triangles with their neighbours across each edge, and a live triangle per vertex. The smoothers and the flip repair work on it between conversions to and from [`Topology`].
#[derive(Clone, Debug)]
pub struct FlipMesh {
    /// `tri[t]`: triangle `t`'s vertices, counter-clockwise (a flipped-away slot stays, marked dead).
    pub tri: Vec<[u32; 3]>,
    /// `nb[t][k]`: the triangle across the edge opposite local vertex `k`, or `NONE` (boundary).
    nb: Vec<[u32; 3]>,
    dead: Vec<bool>,
    /// `vt[v]`: a live triangle that has `v`, or `NONE` (so a vertex's star is found without
    /// scanning every triangle).
    vt: Vec<u32>,
    /// Slots written since the last [`FlipMesh::take_touched`] (may repeat): the region a local
    /// operation changed, for evaluating its energy change on a patch.
    touched: Vec<u32>,
    n_vertices: usize,
}

/// What [`FlipMesh::remove`] did.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Removed {
    /// The triangle that replaced the last three around the vertex.
    pub merged: u32,
    /// The two slots the merge freed (for a later [`FlipMesh::insert`]).
    pub free: [u32; 2],
    /// The live slots of the removed vertex's former star: the only triangles the removal
    /// changed, so the only ones whose edges may have become non-regular.
    pub region: Vec<u32>,
}

fn wp(l: &Labels, v: u32) -> WPoint {
    WPoint::new(l.points[v as usize], l.weights[v as usize])
}

/// The vertex of the neighbour `across` (vertices) across the edge opposite corner `k` of
/// `tri`: the one not on that edge. The neighbour holds the edge's two ends and it, so the
/// exclusive or of all five is it (no search, no branch).
#[inline]
fn opposite_across(across: [u32; 3], tri: [u32; 3], k: usize) -> u32 {
    across[0] ^ across[1] ^ across[2] ^ tri[(k + 1) % 3] ^ tri[(k + 2) % 3]
}

fn orient(l: &Labels, a: u32, b: u32, c: u32) -> Ordering {
    orient2d(l.points[a as usize], l.points[b as usize], l.points[c as usize])
}

impl FlipMesh {
    /// The flip mesh of `topo`'s triangles, with neighbours found from its edges.
    pub fn from_topology(topo: &Topology) -> Self {
        let tri: Vec<[u32; 3]> = topo.triangles().iter().map(|t| t.map(|v| v.0)).collect();
        let nb = (0..topo.n_triangles())
            .into_par_iter()
            .with_min_len(4096)
            .map(|t| std::array::from_fn(|k| topo.twin(crate::mesh::TriangleId::new(t), k).map_or(NONE, |s| s.triangle.0)))
            .collect();
        let mut vt = vec![NONE; topo.n_vertices()];
        for (t, tv) in tri.iter().enumerate() {
            for &v in tv {
                vt[v as usize] = t as u32;
            }
        }
        FlipMesh { dead: vec![false; tri.len()], tri, nb, vt, touched: Vec::new(), n_vertices: topo.n_vertices() }
    }

    /// Writes triangle `t` (and records it as touched and as a triangle of its vertices).
    fn set(&mut self, t: u32, verts: [u32; 3], nb: [u32; 3]) {
        self.tri[t as usize] = verts;
        self.nb[t as usize] = nb;
        for v in verts {
            self.vt[v as usize] = t;
        }
        self.touched.push(t);
    }

    /// The slots written since the last call, each once, in increasing order.
    pub fn take_touched(&mut self) -> Vec<u32> {
        let mut t = std::mem::take(&mut self.touched);
        t.sort_unstable();
        t.dedup();
        t
    }

    /// The live triangle in slot `t`, if any.
    pub fn live_triangle(&self, t: u32) -> Option<[u32; 3]> {
        (!self.dead[t as usize]).then(|| self.tri[t as usize])
    }

    /// The live triangles across the edges of `t` (none for a dead slot).
    pub fn neighbours(&self, t: u32) -> impl Iterator<Item = u32> + '_ {
        let live = !self.dead[t as usize];
        self.nb[t as usize].into_iter().filter(move |&u| live && u != NONE)
    }

    /// Triangle slots, dead ones included.
    pub fn n_slots(&self) -> usize {
        self.tri.len()
    }

    /// The live triangles as a topology, built from the kept adjacency (no hashing: at 100k
    /// vertices the hashed `Topology::from_indices` was most of a line-search trial's cost).
    /// Edge numbering is exactly what `from_indices` gives for the same triangle list.
    pub fn topology(&self) -> Topology {
        // Live slots are renumbered in order; with none dead (flips only) that is the identity
        // and no renumbering table is made.
        let compact = self.dead.iter().any(|&d| d);
        let (live, newid): (Vec<u32>, Vec<u32>) = if compact {
            let mut newid = vec![NONE; self.tri.len()];
            let live: Vec<u32> = self.live().collect();
            for (i, &t) in live.iter().enumerate() {
                newid[t as usize] = i as u32;
            }
            (live, newid)
        } else {
            (Vec::new(), Vec::new())
        };
        let slot_of = |i: usize| if compact { live[i] } else { i as u32 };
        let new_of = |t: u32| if compact { newid[t as usize] } else { t };
        let n_live = if compact { live.len() } else { self.tri.len() };
        let twins: Vec<[crate::mesh::topology::HalfEdge; 3]> = (0..n_live)
            .into_par_iter()
            .with_min_len(4096)
            .map(|i| {
                let t = slot_of(i);
                std::array::from_fn(|k| {
                    let u = self.nb[t as usize][k];
                    if u == NONE {
                        crate::mesh::topology::NO_HALF_EDGE
                    } else {
                        crate::mesh::topology::half_edge(new_of(u) as usize, self.slot_of_nb(u, t))
                    }
                })
            })
            .collect();
        let triangles = (0..n_live).map(|i| self.tri[slot_of(i) as usize].map(VertexId)).collect();
        // The structure is a valid manifold triangulation by construction.
        Topology::from_adjacency_unchecked(self.n_vertices, triangles, twins)
    }

    /// The live triangles and `labels` as a mesh.
    pub fn to_mesh(&self, labels: &Labels) -> LabeledMesh {
        self.to_mesh_of(labels.clone())
    }

    /// [`FlipMesh::to_mesh`], taking the labels it is given.
    pub fn to_mesh_of(&self, labels: Labels) -> LabeledMesh {
        LabeledMesh { topology: std::sync::Arc::new(self.topology()), labels }
    }

    /// The other side of the edge opposite `k` in slot `t`: the neighbouring slot and the
    /// edge's local index there (`None` on the boundary).
    pub fn across(&self, t: usize, k: usize) -> Option<(usize, usize)> {
        let u = self.nb[t][k];
        (u != NONE).then(|| (u as usize, self.slot_of_nb(u, t as u32)))
    }

    /// Slot `t`'s triangle (live or not).
    pub fn slot_triangle(&self, t: usize) -> [VertexId; 3] {
        self.tri[t].map(VertexId)
    }

    fn slot(&self, t: u32, v: u32) -> usize {
        self.tri[t as usize].iter().position(|&x| x == v).expect("vertex in triangle")
    }
    fn slot_of_nb(&self, t: u32, u: u32) -> usize {
        self.nb[t as usize].iter().position(|&x| x == u).expect("neighbour")
    }

    fn live(&self) -> impl Iterator<Item = u32> + '_ {
        (0..self.tri.len() as u32).filter(|&t| !self.dead[t as usize])
    }

    /// Whether some live triangle is clockwise or flat under `l`.
    pub fn any_inverted(&self, l: &Labels) -> bool {
        self.live().any(|t| {
            let [a, b, c] = self.tri[t as usize];
            orient(l, a, b, c) != Ordering::Greater
        })
    }

    /// Is the edge opposite `k` in `t` interior and not locally regular?
    fn non_regular(&self, l: &Labels, t: u32, k: usize) -> bool {
        let u = self.nb[t as usize][k];
        if u == NONE {
            return false;
        }
        let tv = self.tri[t as usize];
        let [a, b, c] = tv;
        let d = opposite_across(self.tri[u as usize], tv, k);
        power_test(wp(l, a), wp(l, b), wp(l, c), wp(l, d)) == Ordering::Greater
    }

    /// Flips the edge opposite `k` in `t` if its quadrilateral is strictly convex. Returns the
    /// two triangles, which now hold the four outer edges.
    fn flip(&mut self, l: &Labels, t: u32, k: usize) -> Option<(u32, u32)> {
        let u = self.nb[t as usize][k];
        let tv = self.tri[t as usize];
        let (p, q, r) = (tv[k], tv[(k + 1) % 3], tv[(k + 2) % 3]);
        let ku = self.slot_of_nb(u, t);
        let d = self.tri[u as usize][ku];
        if orient(l, p, q, d) != Ordering::Greater || orient(l, p, d, r) != Ordering::Greater {
            return None;
        }
        let a_nb = self.nb[t as usize][(k + 1) % 3]; // across r–p (opposite q)
        let b_nb = self.nb[t as usize][(k + 2) % 3]; // across p–q (opposite r)
        let uv = self.tri[u as usize];
        let (sr, sq) = (uv.iter().position(|&x| x == r).unwrap(), uv.iter().position(|&x| x == q).unwrap());
        let c_nb = self.nb[u as usize][sr]; // across q–d (opposite r)
        let d_nb = self.nb[u as usize][sq]; // across d–r (opposite q)
        self.set(u, [p, d, r], [d_nb, a_nb, t]);
        self.set(t, [p, q, d], [c_nb, u, b_nb]);
        if c_nb != NONE {
            let s = self.slot_of_nb(c_nb, u);
            self.nb[c_nb as usize][s] = t;
        }
        if a_nb != NONE {
            let s = self.slot_of_nb(a_nb, t);
            self.nb[a_nb as usize][s] = u;
        }
        Some((t, u))
    }

    /// Lawson flips until every interior edge is locally regular. Returns the number of flips.
    /// `seeds`: the triangles whose edges may be non-regular and which alone may be inverted
    /// (all live triangles when `None`): a local operation passes the region it changed.
    pub fn make_regular(&mut self, l: &Labels, seeds: Option<&[u32]>) -> Result<usize, Stuck> {
        self.lawson(l, seeds, true)
    }

    /// [`FlipMesh::make_regular`] of the whole mesh, for a caller that has just tested every
    /// live triangle strictly counter-clockwise under `l` with the exact predicate (a
    /// smoother's fold test): the sweep then skips that test, a third of its predicates.
    pub fn make_regular_unfolded(&mut self, l: &Labels) -> Result<usize, Stuck> {
        self.lawson(l, None, false)
    }

    /// Lawson's flips from the seeds' edges (every edge when `None`); `test_folds`: refuse an
    /// inverted seed first.
    fn lawson(&mut self, l: &Labels, seeds: Option<&[u32]>, test_folds: bool) -> Result<usize, Stuck> {
        let inverted = |t: u32| {
            let [a, b, c] = self.tri[t as usize];
            orient(l, a, b, c) != Ordering::Greater
        };
        // The whole-mesh scans run in parallel: their results (a flag, and edges collected in
        // order) do not depend on the thread count.
        let (folded, mut stack): (bool, Vec<(u32, usize)>) = match seeds {
            Some(s) => (test_folds && s.iter().any(|&t| !self.dead[t as usize] && inverted(t)), s.iter().flat_map(|&t| (0..3).map(move |k| (t, k))).collect()),
            // One sweep over the triangles finds a fold and every interior edge that fails the
            // test (once, from its lower-numbered side; a nearly regular mesh pushes almost
            // nothing). Each triangle's three labels are read once for its orientation and its
            // edges' tests. Edges come out in (triangle, edge) order on any thread count.
            None => (0..self.tri.len() as u32)
                .into_par_iter()
                .with_min_len(4096)
                .filter(|&t| !self.dead[t as usize])
                .fold(
                    || (false, Vec::new()),
                    |(mut folded, mut edges), t| {
                        let tv = self.tri[t as usize];
                        let [a, b, c] = tv;
                        folded |= test_folds && orient(l, a, b, c) != Ordering::Greater;
                        let (pa, pb, pc) = (wp(l, a), wp(l, b), wp(l, c));
                        for (k, &u) in self.nb[t as usize].iter().enumerate() {
                            // `NONE` is above every slot: the boundary is skipped here too.
                            if u > t && u != NONE {
                                let d = opposite_across(self.tri[u as usize], tv, k);
                                if power_test(pa, pb, pc, wp(l, d)) == Ordering::Greater {
                                    edges.push((t, k));
                                }
                            }
                        }
                        (folded, edges)
                    },
                )
                .reduce(
                    || (false, Vec::new()),
                    |(f, mut x), (g, y)| {
                        x.extend(y);
                        (f | g, x)
                    },
                ),
        };
        if folded {
            return Err(Stuck::Inverted);
        }
        let mut flips = 0usize;
        // Flips lower the lifted surface, so the loop ends; the bound is a guard against a bug.
        let budget = 64 * self.tri.len() + 1024;
        loop {
            let mut deferred = Vec::new();
            let mut progress = false;
            while let Some((t, k)) = stack.pop() {
                if self.dead[t as usize] || !self.non_regular(l, t, k) {
                    continue;
                }
                match self.flip(l, t, k) {
                    Some((a, b)) => {
                        flips += 1;
                        progress = true;
                        if flips > budget {
                            return Err(Stuck::Unflippable);
                        }
                        stack.extend((0..3).map(|k| (a, k)));
                        stack.extend((0..3).map(|k| (b, k)));
                    }
                    None => deferred.push((t, k)),
                }
            }
            if deferred.is_empty() {
                return Ok(flips);
            }
            if !progress {
                return Err(Stuck::Unflippable);
            }
            stack = deferred;
        }
    }

    /// The live triangles around `v`, or `None` when `v` is on the boundary or unused.
    fn interior_star(&self, v: u32) -> Option<Vec<u32>> {
        let start = self.vt[v as usize];
        if start == NONE {
            return None;
        }
        let mut star = vec![start];
        let mut t = start;
        loop {
            // Turn counter-clockwise around v: in t = [v, a, b] (counter-clockwise) the next
            // triangle shares the edge (v, b), which is opposite a, the local slot s + 1. (The
            // degree-3 merge below relies on this order: each outer edge starts where the
            // previous one ended.)
            let s = self.slot(t, v);
            let n = self.nb[t as usize][(s + 1) % 3];
            if n == NONE {
                return None;
            }
            if n == start {
                return Some(star);
            }
            star.push(n);
            t = n;
        }
    }

    /// Removes interior vertex `v` (it becomes unreferenced): flips its edges away until it has
    /// degree 3, then merges its three triangles. The caller re-regularizes the returned region.
    pub fn remove(&mut self, l: &Labels, v: u32) -> Result<Removed, Stuck> {
        // Ear flips replace two triangles of v's star by two in the same slots, and the merge
        // writes one of the last three: every changed slot is a slot of the first star.
        let first_star = self.interior_star(v).ok_or(Stuck::Invalid)?;
        loop {
            let star = self.interior_star(v).ok_or(Stuck::Invalid)?;
            if star.len() == 3 {
                let [t0, t1, t2] = [star[0], star[1], star[2]];
                // Each triangle's edge opposite v is a link edge; the merged triangle is the link.
                let outer = |fm: &Self, t: u32| {
                    let s = fm.slot(t, v);
                    let tv = fm.tri[t as usize];
                    (tv[(s + 1) % 3], tv[(s + 2) % 3], fm.nb[t as usize][s])
                };
                let (a, b, na) = outer(self, t0);
                let (b2, c, nb_) = outer(self, t1);
                let (c2, a2, nc) = outer(self, t2);
                if b2 != b || c2 != c || a2 != a {
                    return Err(Stuck::Invalid);
                }
                if orient(l, a, b, c) != Ordering::Greater {
                    return Err(Stuck::Invalid);
                }
                // New triangle [a, b, c] in slot t0: opposite a = b–c (nb_), b = c–a (nc), c = a–b (na).
                self.set(t0, [a, b, c], [nb_, nc, na]);
                for (n, old) in [(nb_, t1), (nc, t2)] {
                    if n != NONE {
                        let s = self.slot_of_nb(n, old);
                        self.nb[n as usize][s] = t0;
                    }
                }
                self.dead[t1 as usize] = true;
                self.dead[t2 as usize] = true;
                self.touched.extend([t1, t2]);
                self.vt[v as usize] = NONE;
                let region = first_star.into_iter().filter(|&t| !self.dead[t as usize]).collect();
                return Ok(Removed { merged: t0, free: [t1, t2], region });
            }
            // Flip an incident edge whose quadrilateral is convex (an ear of the link).
            let mut flipped = false;
            for &t in &star {
                let s = self.slot(t, v);
                // The edge (v, next) is opposite local vertex s+2.
                let k = (s + 2) % 3;
                if self.nb[t as usize][k] != NONE && self.flip(l, t, k).is_some() {
                    flipped = true;
                    break;
                }
            }
            if !flipped {
                return Err(Stuck::Invalid);
            }
        }
    }

    /// The live triangle that has `v`'s point strictly inside, found by walking from `hint`
    /// towards the point (every step crosses an edge that separates the triangle from it; on a
    /// regular triangulation such a walk cannot cycle), with a scan of every triangle when the
    /// walk leaves the domain or runs past its budget (a non-convex domain).
    fn locate(&self, l: &Labels, v: u32, hint: Option<u32>) -> Option<u32> {
        let inside = |t: u32| {
            let [a, b, c] = self.tri[t as usize];
            [(a, b), (b, c), (c, a)].map(|(p, q)| orient(l, p, q, v))
        };
        let mut t = hint.filter(|&t| !self.dead[t as usize]);
        let mut budget = 4 * (self.tri.len() as f64).sqrt() as usize + 64;
        while let Some(cur) = t {
            let o = inside(cur);
            // Edge (a, b) is opposite local vertex 2, (b, c) opposite 0, (c, a) opposite 1.
            match [2, 0, 1].into_iter().zip(o).find(|&(_, s)| s == Ordering::Less) {
                None if o.iter().all(|&s| s == Ordering::Greater) => return Some(cur),
                None => break, // on an edge: not strictly inside any triangle near here
                Some((k, _)) => {
                    let u = self.nb[cur as usize][k];
                    budget = budget.saturating_sub(1);
                    t = (u != NONE && budget > 0).then_some(u);
                }
            }
        }
        self.live().find(|&t| inside(t).iter().all(|&s| s == Ordering::Greater))
    }

    /// Inserts vertex `v` (currently unreferenced) at `labels.points[v]`, strictly inside some
    /// live triangle (searched from `hint`), reusing the two `free` slots. Returns the three
    /// new triangles.
    pub fn insert(&mut self, l: &Labels, v: u32, free: [u32; 2], hint: Option<u32>) -> Result<[u32; 3], Stuck> {
        let t = self.locate(l, v, hint).ok_or(Stuck::Invalid)?;
        let [a, b, c] = self.tri[t as usize];
        let [n0, n1, n2] = self.nb[t as usize];
        let (t1, t2) = (free[0], free[1]);
        self.dead[t1 as usize] = false;
        self.dead[t2 as usize] = false;
        // t = [a, b, v], t1 = [b, c, v], t2 = [c, a, v].
        self.set(t, [a, b, v], [t1, t2, n2]);
        self.set(t1, [b, c, v], [t2, t, n0]);
        self.set(t2, [c, a, v], [t, t1, n1]);
        for (n, new) in [(n0, t1), (n1, t2)] {
            if n != NONE {
                let s = self.slot_of_nb(n, t);
                self.nb[n as usize][s] = new;
            }
        }
        Ok([t, t1, t2])
    }

    /// Moves interior vertex `v` to `labels.points[v]` (already set there) by removal and
    /// re-insertion, then restores regularity. `before` are the labels the structure is
    /// regular for (the removal's flips are tested against them); `hint` is a triangle near
    /// the new position. Every step is local to the old and the new star.
    pub fn relocate(&mut self, before: &Labels, after: &Labels, v: u32, hint: Option<u32>) -> Result<usize, Stuck> {
        let removed = self.remove(before, v)?;
        let mut flips = self.make_regular(before, Some(&removed.region))?;
        let new = self.insert(after, v, removed.free, hint)?;
        flips += self.make_regular(after, Some(&new[..]))?;
        Ok(flips)
    }

    /// Whether some live triangle uses `v`.
    pub fn vertex_used(&self, v: VertexId) -> bool {
        self.vt[v.index()] != NONE
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testmeshes::random_delaunay_unweighted;

    #[test]
    fn regular_input_needs_no_flip_and_a_moved_one_is_repaired() {
        let mesh = random_delaunay_unweighted(3, 60);
        let mut fm = FlipMesh::from_topology(&mesh.topology);
        assert_eq!(fm.make_regular(&mesh.labels, None), Ok(0));
        // Swap the connectivity of a convex quad away from Delaunay, then repair.
        let t = (0..fm.tri.len() as u32).find(|&t| (0..3).any(|k| fm.nb[t as usize][k] != NONE && {
            let mut g = fm.clone();
            g.flip(&mesh.labels, t, k).is_some()
        })).unwrap();
        let k = (0..3).find(|&k| fm.nb[t as usize][k] != NONE && fm.clone().flip(&mesh.labels, t, k).is_some()).unwrap();
        fm.flip(&mesh.labels, t, k).unwrap();
        let flips = fm.make_regular(&mesh.labels, None).unwrap();
        assert!(flips >= 1);
        let out = fm.to_mesh(&mesh.labels);
        assert!(crate::regular::check(&out).regular);
    }

    /// Patching a topology where flips changed it gives the topology of the flipped
    /// triangles: the same triangles, the same neighbours across every edge, the same edges
    /// (numbered differently), sides in increasing order; over several rounds of moves.
    #[test]
    fn a_topology_patched_after_flips_is_the_flipped_topology() {
        let mesh = crate::dec::unit_square_mesh(14, 0.3, 9);
        let mut fm = FlipMesh::from_topology(&mesh.topology);
        let mut patched = (*mesh.topology).clone();
        let mut labels = mesh.labels.clone();
        let fixed = mesh.topology.boundary_vertex_mask();
        let mut total = 0;
        for round in 0..4 {
            // Move interior vertices a little (a fraction of the spacing), so that flips are needed
            // and no triangle folds.
            for v in 0..labels.points.len() {
                if !fixed[v] {
                    let s = 0.012 * (((v * 7 + round * 13) % 11) as f64 / 10.0 - 0.5);
                    labels.points[v][(v + round) % 2] += s;
                }
            }
            let flips = fm.make_regular(&labels, None).unwrap();
            total += flips;
            let touched: Vec<usize> = fm.take_touched().into_iter().map(|t| t as usize).collect();
            patched.reconnect(&touched, |t| fm.slot_triangle(t), |t, k| fm.across(t, k));
            let fresh = fm.topology();
            assert_eq!(patched.triangles(), fresh.triangles());
            assert_eq!(patched.n_edges(), fresh.n_edges());
            let mut a: Vec<_> = patched.edges().to_vec();
            let mut b: Vec<_> = fresh.edges().to_vec();
            a.sort();
            b.sort();
            assert_eq!(a, b, "round {round}: the same edges");
            for t in patched.triangle_ids() {
                let te = patched.triangle_edges(t);
                for k in 0..3 {
                    assert_eq!(patched.twin(t, k), fresh.twin(t, k), "round {round}: across edge {k} of {t:?}");
                    let (i, j) = crate::mesh::topology::edge_endpoints(k);
                    let tri = patched.triangle(t);
                    let [x, y] = patched.edges()[te[k].index()];
                    assert_eq!([x, y], [tri[i].min(tri[j]), tri[i].max(tri[j])], "round {round}: edge {k} of {t:?}");
                }
            }
            for e in patched.edge_ids() {
                let key = |s: crate::mesh::EdgeSide| (s.triangle, s.opposite);
                match patched.edge_sides(e) {
                    [Some(a), Some(b)] => assert!(key(a) < key(b), "{e:?}: sides in order"),
                    [Some(_), None] => {}
                    sides => panic!("{e:?}: sides {sides:?}"),
                }
            }
        }
        assert!(total >= 10, "the moves needed flips: {total}");
    }

    #[test]
    fn relocation_keeps_every_vertex_and_regularity() {
        let mesh = random_delaunay_unweighted(5, 80);
        let mut fm = FlipMesh::from_topology(&mesh.topology);
        let boundary = mesh.topology.boundary_vertex_mask();
        let v = (0..mesh.n_vertices()).find(|&v| !boundary[v]).unwrap() as u32;
        let mut after = mesh.labels.clone();
        // Move it to the centroid of some far triangle.
        let far = mesh.topology.triangles().iter().rev().find(|t| !t.iter().any(|x| x.0 == v)).unwrap();
        let c = far.iter().fold([0.0, 0.0], |s, x| [s[0] + mesh.point(*x)[0] / 3.0, s[1] + mesh.point(*x)[1] / 3.0]);
        after.points[v as usize] = c;
        fm.relocate(&mesh.labels, &after, v, None).unwrap();
        let out = fm.to_mesh(&after);
        assert!(out.topology.unreferenced_vertices().is_empty());
        assert_eq!(out.n_triangles(), mesh.n_triangles());
        assert!(crate::regular::check(&out).regular);
    }
}
