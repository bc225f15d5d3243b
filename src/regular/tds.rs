//! A compact triangle-adjacency structure with an infinite vertex, for incremental
//! (Bowyer–Watson) insertion and flips.
//!
//! Every hull edge `a → b` (interior on its left) carries an *infinite* triangle `[b, a, INF]`,
//! so the structure is a triangulated sphere and walks, cavities and flips never special-case
//! the boundary. Triangle `t` has vertices `tv[t]` counter-clockwise and `tn[t][k]` is the
//! neighbour across the edge opposite `tv[t][k]`.

use crate::predicates::{self, WPoint};
use std::cmp::Ordering;

/// A vertex of the structure: an input point's index, or the infinite vertex [`INF`].
///
/// Vertices and triangles are different types so that the infinite vertex and the missing
/// triangle ([`NIL`]) cannot be mistaken for each other, though both are stored as
/// `u32::MAX` (four bytes a handle keeps the arrays small).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) struct VertexHandle(u32);

/// A triangle slot of the structure (finite or infinite, live or dead), or [`NIL`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) struct FaceHandle(u32);

/// The infinite vertex: the apex of every triangle outside the hull.
pub(crate) const INF: VertexHandle = VertexHandle(u32::MAX);
/// No triangle.
pub(crate) const NIL: FaceHandle = FaceHandle(u32::MAX);

impl VertexHandle {
    /// The vertex of input point `i` (callers keep `i` below `u32::MAX`: the builds check).
    #[inline(always)]
    pub fn new(i: usize) -> Self {
        debug_assert!(i < u32::MAX as usize);
        VertexHandle(i as u32)
    }
    /// The input index, for indexing per-vertex arrays (never call it on [`INF`]).
    #[inline(always)]
    pub fn ix(self) -> usize {
        self.0 as usize
    }
}

impl FaceHandle {
    #[inline(always)]
    pub fn new(i: usize) -> Self {
        debug_assert!(i < u32::MAX as usize);
        FaceHandle(i as u32)
    }
    /// The slot, for indexing per-triangle arrays (never call it on [`NIL`]).
    #[inline(always)]
    pub fn ix(self) -> usize {
        self.0 as usize
    }
    /// Every slot of a structure with `n` of them.
    pub fn all(n: usize) -> impl Iterator<Item = FaceHandle> {
        (0..n).map(FaceHandle::new)
    }
}

#[inline(always)]
pub(crate) fn nx(k: usize) -> usize {
    if k == 2 {
        0
    } else {
        k + 1
    }
}
#[inline(always)]
pub(crate) fn pv(k: usize) -> usize {
    if k == 0 {
        2
    } else {
        k - 1
    }
}

/// What [`Tds::insert_checked`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Insertion {
    Inserted,
    /// Above the lifted triangulation: not inserted, nothing changed.
    Hidden,
    /// Constrained: not inside any triangle of the domain.
    Outside,
    /// Constrained: the conflict region is not star-shaped from the point (nothing changed).
    NotStarShaped,
}

#[derive(Clone)]
pub(crate) struct Tds {
    pub pts: Vec<WPoint>,
    /// Constrained mode: the ghost (infinite) triangles only mark boundary edges as
    /// constraints; they are never in conflict, never flipped, and the boundary may have
    /// several cycles (holes). Unconstrained, they triangulate the outside of the convex hull.
    pub constrained: bool,
    /// Perturbation index of each vertex (its input index).
    pub prio: Vec<u32>,
    pub tv: Vec<[VertexHandle; 3]>,
    pub tn: Vec<[FaceHandle; 3]>,
    pub dead: Vec<bool>,
    /// Inverted or degenerate finite triangles (only after importing a moved mesh; empty
    /// otherwise). Flips only ever create counter-clockwise triangles.
    pub bad: Vec<bool>,
    free: Vec<FaceHandle>,
    /// Some live triangle incident to each vertex; `NIL` when the vertex is not in the
    /// triangulation (hidden, or not inserted yet).
    pub vt: Vec<FaceHandle>,
    tmark: Vec<u32>,
    vmark: Vec<u32>,
    stamp: u32,
    pub last: FaceHandle,
    rng: u64,
    /// The new triangle that starts at each vertex (index `n` for [`INF`]) during an insertion.
    start_of: Vec<FaceHandle>,
    stack: Vec<FaceHandle>,
    cavity: Vec<FaceHandle>,
    boundary: Vec<(VertexHandle, VertexHandle, FaceHandle)>,
}

impl Tds {
    pub fn new(pts: Vec<WPoint>, prio: Vec<u32>, capacity: usize) -> Self {
        let n = pts.len();
        Tds {
            pts,
            constrained: false,
            prio,
            tv: Vec::with_capacity(capacity),
            tn: Vec::with_capacity(capacity),
            dead: Vec::with_capacity(capacity),
            bad: Vec::new(),
            free: Vec::new(),
            vt: vec![NIL; n],
            tmark: Vec::with_capacity(capacity),
            vmark: vec![0; n],
            stamp: 0,
            last: NIL,
            rng: 0x9E37_79B9_7F4A_7C15,
            start_of: vec![NIL; n + 1],
            stack: Vec::new(),
            cavity: Vec::new(),
            boundary: Vec::new(),
        }
    }

    #[inline(always)]
    fn rand3(&mut self) -> usize {
        // xorshift64*
        self.rng ^= self.rng >> 12;
        self.rng ^= self.rng << 25;
        self.rng ^= self.rng >> 27;
        ((self.rng.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 33) % 3) as usize
    }

    #[inline(always)]
    pub fn orient(&self, a: VertexHandle, b: VertexHandle, c: VertexHandle) -> Ordering {
        predicates::orient2d(self.pts[a.ix()].p, self.pts[b.ix()].p, self.pts[c.ix()].p)
    }

    #[inline(always)]
    pub fn power_sos(&self, a: VertexHandle, b: VertexHandle, c: VertexHandle, d: VertexHandle) -> Ordering {
        let p = |v: VertexHandle| self.pts[v.ix()];
        let i = |v: VertexHandle| self.prio[v.ix()] as usize;
        predicates::power_test_sos(p(a), i(a), p(b), i(b), p(c), i(c), p(d), i(d))
    }

    pub fn below_1d_sos(&self, a: VertexHandle, b: VertexHandle, p: VertexHandle) -> Ordering {
        let q = |v: VertexHandle| self.pts[v.ix()];
        let i = |v: VertexHandle| self.prio[v.ix()] as usize;
        predicates::lifted_below_1d_sos(q(a), i(a), q(b), i(b), q(p), i(p))
    }

    /// The finite edge `(a, b)` of an infinite triangle (outside on the left of `a → b`), or
    /// `None` for a finite triangle.
    #[inline(always)]
    pub fn inf_edge(&self, t: FaceHandle) -> Option<(VertexHandle, VertexHandle, usize)> {
        let [v0, v1, v2] = self.tv[t.ix()];
        if v2 == INF {
            Some((v0, v1, 2))
        } else if v0 == INF {
            Some((v1, v2, 0))
        } else if v1 == INF {
            Some((v2, v0, 1))
        } else {
            None
        }
    }

    /// Does inserting `p` destroy triangle `t` (is `p` inside its perturbed power circle)?
    #[inline]
    pub fn conflict(&self, t: FaceHandle, p: VertexHandle) -> bool {
        match self.inf_edge(t) {
            Some(_) if self.constrained => false,
            Some((a, b, _)) => match self.orient(a, b, p) {
                Ordering::Greater => true,
                Ordering::Less => false,
                // Collinear with the hull edge: the one-dimensional power test against the
                // lifted line through a and b (beyond the segment too: a point beyond b that
                // is below that line hides b). Consistent with the finite triangle on the
                // other side, whose plane restricted to the line is the same lifted line.
                Ordering::Equal => self.below_1d_sos(a, b, p) == Ordering::Greater,
            },
            None => {
                let [a, b, c] = self.tv[t.ix()];
                self.power_sos(a, b, c, p) == Ordering::Greater
            }
        }
    }

    fn alloc(&mut self) -> FaceHandle {
        if let Some(t) = self.free.pop() {
            self.dead[t.ix()] = false;
            if let Some(b) = self.bad.get_mut(t.ix()) {
                *b = false;
            }
            t
        } else {
            self.tv.push([INF; 3]);
            self.tn.push([NIL; 3]);
            self.dead.push(false);
            self.tmark.push(0);
            FaceHandle::new(self.tv.len() - 1)
        }
    }

    /// The local slot of `t`'s vertex that is neither `a` nor `b`.
    #[inline]
    pub(crate) fn slot_not_in(&self, t: FaceHandle, a: VertexHandle, b: VertexHandle) -> usize {
        let v = self.tv[t.ix()];
        (0..3).find(|&j| v[j] != a && v[j] != b).unwrap_or(0)
    }

    pub(crate) fn push_triangle(&mut self, v: [VertexHandle; 3]) -> FaceHandle {
        let t = self.alloc();
        self.tv[t.ix()] = v;
        t
    }

    pub(crate) fn kill_pub(&mut self, t: FaceHandle) {
        self.kill(t);
    }

    fn kill(&mut self, t: FaceHandle) {
        self.dead[t.ix()] = true;
        self.free.push(t);
    }

    /// Creates infinite triangles on the given boundary edges (finite triangle, local slot of
    /// the vertex opposite the edge) and links them. Fails when the boundary is not one
    /// simple cycle.
    pub fn attach_hull(&mut self, boundary: &[(FaceHandle, usize)]) -> Result<(), &'static str> {
        let mut infs = Vec::with_capacity(boundary.len());
        for &(t, k) in boundary {
            let a = self.tv[t.ix()][nx(k)];
            let b = self.tv[t.ix()][pv(k)];
            let i = self.alloc();
            self.tv[i.ix()] = [b, a, INF];
            self.tn[i.ix()] = [NIL, NIL, t];
            self.tn[t.ix()][k] = i;
            if self.start_of[b.ix()] != NIL {
                return Err("a boundary vertex has two outgoing boundary edges");
            }
            self.start_of[b.ix()] = i;
            infs.push(i);
        }
        for &i in &infs {
            let a = self.tv[i.ix()][1];
            let j = self.start_of[a.ix()];
            if j == NIL {
                return Err("the boundary is not closed");
            }
            self.tn[i.ix()][0] = j;
            self.tn[j.ix()][1] = i;
        }
        // One cycle around the infinite vertex (constrained: any number, one per ring).
        if let Some(&i0) = infs.first().filter(|_| !self.constrained) {
            let mut i = i0;
            let mut steps = 0;
            loop {
                i = self.tn[i.ix()][0];
                steps += 1;
                if i == i0 || steps > infs.len() {
                    break;
                }
            }
            if i != i0 || steps != infs.len() {
                return Err("the boundary has several components");
            }
        }
        for &i in &infs {
            let b = self.tv[i.ix()][0];
            self.start_of[b.ix()] = NIL;
        }
        Ok(())
    }

    /// Starts with one counter-clockwise triangle `a, b, c`.
    pub fn init(&mut self, a: VertexHandle, b: VertexHandle, c: VertexHandle) {
        let t = self.alloc();
        self.tv[t.ix()] = [a, b, c];
        self.attach_hull(&[(t, 0), (t, 1), (t, 2)]).expect("a triangle has a simple boundary");
        for v in [a, b, c] {
            self.vt[v.ix()] = t;
        }
        self.last = t;
    }

    /// Some triangle containing `p` (closed), or an infinite triangle whose edge has `p`
    /// strictly outside. A remembering stochastic walk from the last triangle created.
    pub fn locate(&mut self, p: VertexHandle) -> FaceHandle {
        let mut t = self.last;
        if t == NIL || self.dead[t.ix()] {
            t = FaceHandle::all(self.tv.len()).find(|&t| !self.dead[t.ix()]).unwrap_or(FaceHandle::new(0));
        }
        let mut prev = NIL;
        let limit = 4 * self.tv.len() + 64;
        for _ in 0..limit {
            if self.constrained && self.inf_edge(t).is_some() {
                // The straight walk left the domain: the point is outside, or the domain is
                // not convex between here and there.
                return self.locate_brute(p);
            }
            if let Some((a, b, k)) = self.inf_edge(t) {
                if self.orient(a, b, p) == Ordering::Greater {
                    return t;
                }
                prev = t;
                t = self.tn[t.ix()][k];
                continue;
            }
            let v = self.tv[t.ix()];
            let r = self.rand3();
            let mut moved = false;
            for i in 0..3 {
                let k = (r + i) % 3;
                let n = self.tn[t.ix()][k];
                if n == prev {
                    continue;
                }
                if self.orient(v[nx(k)], v[pv(k)], p) == Ordering::Less {
                    prev = t;
                    t = n;
                    moved = true;
                    break;
                }
            }
            if !moved {
                return t;
            }
        }
        self.locate_brute(p)
    }

    fn locate_brute(&self, p: VertexHandle) -> FaceHandle {
        let mut outside = NIL;
        for t in FaceHandle::all(self.tv.len()) {
            if self.dead[t.ix()] {
                continue;
            }
            match self.inf_edge(t) {
                Some(_) if self.constrained => {}
                Some((a, b, _)) => {
                    if self.orient(a, b, p) == Ordering::Greater {
                        outside = t;
                    }
                }
                None => {
                    let [a, b, c] = self.tv[t.ix()];
                    if self.orient(a, b, p) != Ordering::Less
                        && self.orient(b, c, p) != Ordering::Less
                        && self.orient(c, a, p) != Ordering::Less
                    {
                        return t;
                    }
                }
            }
        }
        outside
    }

    /// Inserts vertex `p`. Returns `false` (and changes nothing) when `p` is hidden. Vertices
    /// that the insertion hides get `vt = NIL`.
    pub fn insert(&mut self, p: VertexHandle) -> bool {
        self.insert_checked(p) == Insertion::Inserted
    }

    /// [`Tds::insert`], saying why a point was not inserted.
    pub fn insert_checked(&mut self, p: VertexHandle) -> Insertion {
        let t0 = self.locate(p);
        if t0 == NIL {
            return if self.constrained { Insertion::Outside } else { Insertion::Hidden };
        }
        if self.constrained && self.inf_edge(t0).is_some() {
            return Insertion::Outside;
        }
        if !self.conflict(t0, p) {
            return Insertion::Hidden;
        }
        self.insert_from(p, t0)
    }

    fn insert_from(&mut self, p: VertexHandle, t0: FaceHandle) -> Insertion {
        self.stamp = self.stamp.wrapping_add(2);
        if self.stamp < 2 {
            self.tmark.iter_mut().for_each(|m| *m = 0);
            self.vmark.iter_mut().for_each(|m| *m = 0);
            self.stamp = 2;
        }
        let cav = self.stamp;
        let rej = cav + 1;
        let mut stack = std::mem::take(&mut self.stack);
        let mut cavity = std::mem::take(&mut self.cavity);
        let mut boundary = std::mem::take(&mut self.boundary);
        stack.clear();
        cavity.clear();
        boundary.clear();
        self.tmark[t0.ix()] = cav;
        stack.push(t0);
        while let Some(t) = stack.pop() {
            cavity.push(t);
            for k in 0..3 {
                let n = self.tn[t.ix()][k];
                let m = self.tmark[n.ix()];
                if m == cav {
                    continue;
                }
                if m != rej && self.conflict(n, p) {
                    self.tmark[n.ix()] = cav;
                    stack.push(n);
                } else {
                    self.tmark[n.ix()] = rej;
                    let v = self.tv[t.ix()];
                    boundary.push((v[nx(k)], v[pv(k)], n));
                }
            }
        }
        // Constrained, the cavity stops at the boundary; it must still be star-shaped from p
        // (checked before anything changes).
        if self.constrained && boundary.iter().any(|&(a, b, _)| self.orient(p, a, b) != Ordering::Greater) {
            self.stack = stack;
            self.cavity = cavity;
            self.boundary = boundary;
            return Insertion::NotStarShaped;
        }
        // Vertices of the cavity that are not on its boundary become hidden.
        for &(a, _, _) in &boundary {
            if a != INF {
                self.vmark[a.ix()] = cav;
            }
        }
        for &t in &cavity {
            for v in self.tv[t.ix()] {
                if v != INF && self.vmark[v.ix()] != cav {
                    self.vt[v.ix()] = NIL;
                }
            }
        }
        for &t in &cavity {
            self.kill(t);
        }
        let ninf = self.pts.len();
        let mut last_finite = NIL;
        let mut any = NIL;
        for &(a, b, n) in &boundary {
            let t = self.alloc();
            self.tv[t.ix()] = [p, a, b];
            self.tn[t.ix()] = [n, NIL, NIL];
            // The outer triangle's slot facing the edge is the one holding neither a nor b.
            let nv = self.tv[n.ix()];
            let j = (0..3).find(|&j| nv[j] != a && nv[j] != b).unwrap_or(0);
            self.tn[n.ix()][j] = t;
            let ia = if a == INF { ninf } else { a.ix() };
            self.start_of[ia] = t;
            if a != INF {
                self.vt[a.ix()] = t;
            }
            if a != INF && b != INF {
                last_finite = t;
            }
            any = t;
        }
        // Link consecutive new triangles: t = [p, a, b] and m = [p, b, c] share edge (p, b),
        // opposite a in t (slot 1) and opposite c in m (slot 2).
        for &(a, _, _) in &boundary {
            let ia = if a == INF { ninf } else { a.ix() };
            let t = self.start_of[ia];
            let b = self.tv[t.ix()][2];
            let ib = if b == INF { ninf } else { b.ix() };
            let m = self.start_of[ib];
            self.tn[t.ix()][1] = m;
            self.tn[m.ix()][2] = t;
        }
        self.vt[p.ix()] = any;
        self.last = if last_finite != NIL { last_finite } else { any };
        self.stack = stack;
        self.cavity = cavity;
        self.boundary = boundary;
        Insertion::Inserted
    }

    /// Appends the triangles around finite vertex `v` (counter-clockwise, ghosts included) to
    /// `out`. Nothing for a vertex not in the triangulation.
    pub fn star(&self, v: VertexHandle, out: &mut Vec<FaceHandle>) {
        let t0 = self.vt[v.ix()];
        if t0 == NIL {
            return;
        }
        let mut t = t0;
        // The bound only guards against a corrupted structure.
        for _ in 0..self.tv.len() {
            out.push(t);
            let w = self.tv[t.ix()];
            let Some(s) = (0..3).find(|&s| w[s] == v) else { return };
            t = self.tn[t.ix()][nx(s)];
            if t == t0 {
                return;
            }
        }
    }

    /// Live finite triangles.
    pub fn finite_triangles(&self) -> impl Iterator<Item = (FaceHandle, [VertexHandle; 3])> + '_ {
        self.tv
            .iter()
            .enumerate()
            .filter(move |(t, v)| !self.dead[*t] && !v.contains(&INF))
            .map(|(t, v)| (FaceHandle::new(t), *v))
    }
}
