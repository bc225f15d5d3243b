//! Flips to regularity: every edge that the exact, perturbed power test finds non-regular is
//! flipped, 2-2 when its quadrilateral is convex, 3-1 when the reflex vertex has degree 3 and
//! is above its neighbours' plane (it becomes hidden). Unconstrained, hull vertices are handled
//! by the same flips through the infinite triangles; constrained, boundary edges are never
//! flipped. Edges that cannot be flipped yet are retried while progress is made.

use super::failure::RepairFailure;
use super::tds::{nx, pv, FaceHandle, Tds, VertexHandle, INF, NIL};
use std::cmp::Ordering;

pub(crate) enum FlipOutcome {
    Regular,
    Flipped,
    Removed,
    Stuck,
}

impl Tds {
    /// The hull cycle (around the infinite vertex) has exactly one lexicographic (y, x) local
    /// minimum. With every triangle counter-clockwise and every hull vertex convex, this makes
    /// the boundary a simple convex polygon, so by a degree argument the triangles cover its
    /// inside exactly once: no overlaps.
    fn hull_winds_once(&self) -> bool {
        let Some(t0) = FaceHandle::all(self.tv.len()).find(|&t| !self.dead[t.ix()] && self.inf_edge(t).is_some()) else {
            return false;
        };
        let mut seq = Vec::new();
        let mut t = t0;
        loop {
            let Some((a, _, s)) = self.inf_edge(t) else { return false };
            seq.push(a);
            t = self.tn[t.ix()][nx(s)];
            if t == t0 {
                break;
            }
            if seq.len() > self.tv.len() {
                return false;
            }
        }
        let key = |v: VertexHandle| {
            let p = self.pts[v.ix()].p;
            (p[1], p[0])
        };
        let m = seq.len();
        let minima = (0..m)
            .filter(|&i| {
                let (k, kp, kn) = (key(seq[i]), key(seq[(i + m - 1) % m]), key(seq[(i + 1) % m]));
                k < kp && k < kn
            })
            .count();
        let distinct = (0..m).all(|i| key(seq[i]) != key(seq[(i + 1) % m]));
        minima == 1 && distinct
    }

    /// Flips until every edge is regular. Returns (2-2 flips, 3-1 removals). With `seeds`,
    /// only the edges of those triangles are tested at first (the edges a move can have made
    /// non-regular); every edge a flip changes is tested in turn.
    pub(crate) fn flip_all(&mut self, seeds: Option<&[FaceHandle]>) -> Result<(usize, usize), RepairFailure> {
        let any_bad = self.bad.iter().any(|&b| b);
        self.flip_with(seeds, any_bad)
    }

    /// [`Tds::flip_all`], told whether any triangle is marked inverted: a caller that knows
    /// none is (a vertex being hidden on a valid triangulation) saves the scan of every mark,
    /// which would make a repair of many small stars quadratic.
    pub(crate) fn flip_with(&mut self, seeds: Option<&[FaceHandle]>, any_bad: bool) -> Result<(usize, usize), RepairFailure> {
        let mut queue: Vec<(FaceHandle, VertexHandle, VertexHandle)> = Vec::new();
        let budget = 20 * self.tv.len() + 1000;
        let (mut flips, mut removed) = (0usize, 0usize);
        let mut stuck: Vec<(FaceHandle, VertexHandle, VertexHandle)> = Vec::new();
        // First a sweep over every edge in memory order (no queue), or over the seeds' edges.
        // Every edge that a flip changes is queued, so an edge the sweep misses because its
        // triangle was rewritten is tested from the queue.
        let all: Vec<FaceHandle>;
        let sweep: &[FaceHandle] = match seeds {
            Some(s) => s,
            None => {
                all = FaceHandle::all(self.tv.len()).collect();
                &all
            }
        };
        for &t in sweep {
            for k in 0..3 {
                if self.dead[t.ix()] || (seeds.is_none() && t > self.tn[t.ix()][k]) {
                    continue;
                }
                let v = self.tv[t.ix()];
                match self.try_flip(t, k, &mut queue) {
                    FlipOutcome::Regular => {}
                    FlipOutcome::Flipped => flips += 1,
                    FlipOutcome::Removed => removed += 1,
                    FlipOutcome::Stuck => stuck.push((t, v[nx(k)], v[pv(k)])),
                }
            }
        }
        // Edges of inverted triangles go last, so they are popped (untangled) first.
        if any_bad {
            for t in FaceHandle::all(self.tv.len()) {
                if self.is_bad(t) {
                    let v = self.tv[t.ix()];
                    for k in 0..3 {
                        queue.push((t, v[nx(k)], v[pv(k)]));
                    }
                }
            }
        }
        // Progress count at the last retry of the stuck edges (none yet).
        let mut at_last_retry = usize::MAX;
        loop {
            while let Some((t, a, b)) = queue.pop() {
                if self.dead[t.ix()] {
                    continue;
                }
                let v = self.tv[t.ix()];
                let Some(k) = (0..3).find(|&k| {
                    let (x, y) = (v[nx(k)], v[pv(k)]);
                    (x == a && y == b) || (x == b && y == a)
                }) else {
                    continue;
                };
                match self.try_flip(t, k, &mut queue) {
                    FlipOutcome::Regular => {}
                    FlipOutcome::Flipped => flips += 1,
                    FlipOutcome::Removed => removed += 1,
                    FlipOutcome::Stuck => stuck.push((t, a, b)),
                }
                if flips + removed > budget {
                    return Err(RepairFailure::FlipBudget);
                }
            }
            if stuck.is_empty() {
                if any_bad {
                    if let Some(t) = FaceHandle::all(self.tv.len()).find(|&t| self.is_bad(t)) {
                        return Err(RepairFailure::untangle(self.tv[t.ix()]));
                    }
                }
                // Constrained, the boundary is fixed (its edges are never flipped), so the
                // triangles cover the domain once when all are counter-clockwise.
                if !self.constrained && !self.hull_winds_once() {
                    return Err(RepairFailure::Winding);
                }
                return Ok((flips, removed));
            }
            if flips + removed == at_last_retry {
                return Err(RepairFailure::Unflippable(stuck.len()));
            }
            at_last_retry = flips + removed;
            queue.append(&mut stuck);
        }
    }

    /// Tests the edge opposite slot `k` of `t` and flips it when it is not regular.
    fn try_flip(&mut self, t: FaceHandle, k: usize, queue: &mut Vec<(FaceHandle, VertexHandle, VertexHandle)>) -> FlipOutcome {
        let n = self.tn[t.ix()][k];
        let v = self.tv[t.ix()];
        let (c, a, b) = (v[k], v[nx(k)], v[pv(k)]);
        let j = self.slot_not_in(n, a, b);
        let d = self.tv[n.ix()][j];
        if c == INF {
            if d == INF {
                return FlipOutcome::Regular;
            }
            // Look at the hull edge from its finite side.
            return self.try_flip(n, j, queue);
        }
        let t_bad = self.is_bad(t);
        if self.constrained && (d == INF || a == INF || b == INF) {
            // A boundary edge (a constraint) or an edge between ghosts: never flipped. An
            // inverted triangle on the boundary cannot be untangled by flips.
            return if t_bad { FlipOutcome::Stuck } else { FlipOutcome::Regular };
        }
        if d == INF {
            // A hull edge: regular as long as the finite triangle is counter-clockwise. An
            // inverted one whose apex crossed the hull edge is flipped out: the apex becomes a
            // hull vertex.
            if t_bad && self.longest_edge(t) == k && self.orient(c, a, b) == Ordering::Less && !self.has_edge(c, d) {
                self.flip22(t, k, n, j);
                for x in [t, n] {
                    let w = self.tv[x.ix()];
                    queue.extend([(x, w[0], w[1]), (x, w[1], w[2]), (x, w[2], w[0])]);
                }
                return FlipOutcome::Flipped;
            }
            return if t_bad { FlipOutcome::Stuck } else { FlipOutcome::Regular };
        }
        let n_bad = self.is_bad(n);
        if t_bad || n_bad {
            // Untangling: the power test means nothing on an inverted triangle. The vertex of a
            // folded triangle that crossed an edge is the middle one, so only the longest edge
            // of an inverted triangle is flipped, and only when both new triangles are
            // counter-clockwise. (A heuristic: the end result is verified exactly.)
            let crossed = (t_bad && self.longest_edge(t) == k) || (n_bad && self.longest_edge(n) == j);
            if !crossed {
                return FlipOutcome::Stuck;
            }
            let oa = if a == INF { Ordering::Greater } else { self.orient(c, a, d) };
            let ob = if b == INF { Ordering::Greater } else { self.orient(d, b, c) };
            if oa == Ordering::Greater && ob == Ordering::Greater && !self.has_edge(c, d) {
                return self.flip_and_queue(t, k, n, j, [a, b, c, d], queue);
            }
            return FlipOutcome::Stuck;
        }
        if !self.conflict(t, d) {
            return FlipOutcome::Regular;
        }
        let oa = if a == INF { Ordering::Greater } else { self.orient(c, a, d) };
        let ob = if b == INF { Ordering::Greater } else { self.orient(d, b, c) };
        if oa == Ordering::Greater && ob == Ordering::Greater {
            return self.flip_and_queue(t, k, n, j, [a, b, c, d], queue);
        }
        let reflex = if oa == Ordering::Less { a } else if ob == Ordering::Less { b } else { return FlipOutcome::Stuck };
        if reflex == INF {
            return FlipOutcome::Stuck;
        }
        match self.remove_deg3(reflex) {
            Some(nt) => {
                let w = self.tv[nt.ix()];
                queue.push((nt, w[0], w[1]));
                queue.push((nt, w[1], w[2]));
                queue.push((nt, w[2], w[0]));
                FlipOutcome::Removed
            }
            None => FlipOutcome::Stuck,
        }
    }

    /// Flips the edge shared by `t` (local edge `k`) and `n` (local edge `j`), whose quad is
    /// `c, a, d, b` in order, and queues the four outer edges for re-examination.
    fn flip_and_queue(&mut self, t: FaceHandle, k: usize, n: FaceHandle, j: usize, [a, b, c, d]: [VertexHandle; 4], queue: &mut Vec<(FaceHandle, VertexHandle, VertexHandle)>) -> FlipOutcome {
        self.flip22(t, k, n, j);
        queue.extend([(t, c, a), (t, a, d), (n, d, b), (n, b, c)]);
        FlipOutcome::Flipped
    }

    /// 2-2 flip of the edge between `t = [c, a, b]` (c at slot k) and `n = [d, b, a]` (d at
    /// slot j): afterwards `t = [c, a, d]` and `n = [d, b, c]`.
    pub(crate) fn flip22(&mut self, t: FaceHandle, k: usize, n: FaceHandle, j: usize) {
        let vt = self.tv[t.ix()];
        let (c, a, b) = (vt[k], vt[nx(k)], vt[pv(k)]);
        let d = self.tv[n.ix()][j];
        let x1 = self.tn[t.ix()][pv(k)];
        let x2 = self.tn[t.ix()][nx(k)];
        let y1 = self.tn[n.ix()][nx(j)];
        let y2 = self.tn[n.ix()][pv(j)];
        self.tv[t.ix()] = [c, a, d];
        self.tn[t.ix()] = [y1, n, x1];
        self.tv[n.ix()] = [d, b, c];
        self.tn[n.ix()] = [x2, t, y2];
        let s = self.slot_not_in(y1, a, d);
        self.tn[y1.ix()][s] = t;
        let s = self.slot_not_in(x2, b, c);
        self.tn[x2.ix()][s] = n;
        for x in [t, n] {
            if let Some(f) = self.bad.get_mut(x.ix()) {
                *f = false;
            }
        }
        self.set_vt(a, t);
        self.set_vt(c, t);
        self.set_vt(d, t);
        self.set_vt(b, n);
    }

    /// Removes vertex `v` when it has degree 3, its link is finite, and its lifted point is
    /// not below the plane of its three neighbours (3-1 flip). Returns the new triangle.
    fn remove_deg3(&mut self, v: VertexHandle) -> Option<FaceHandle> {
        let t1 = self.vt[v.ix()];
        if t1 == NIL {
            return None;
        }
        let mut ts = [NIL; 3];
        let mut t = t1;
        for slot in ts.iter_mut() {
            *slot = t;
            let w = self.tv[t.ix()];
            let s = (0..3).find(|&s| w[s] == v)?;
            // [v, x, y]: the next triangle counter-clockwise around v shares (v, y), opposite x.
            t = self.tn[t.ix()][nx(s)];
        }
        if t != t1 || ts[0] == ts[1] || ts[1] == ts[2] || ts[0] == ts[2] || ts.iter().any(|&t| self.is_bad(t)) {
            return None;
        }
        let mut link = [INF; 3];
        let mut outer = [NIL; 3];
        for i in 0..3 {
            let w = self.tv[ts[i].ix()];
            let s = (0..3).find(|&s| w[s] == v)?;
            link[i] = w[nx(s)];
            outer[i] = self.tn[ts[i].ix()][s];
        }
        if link.contains(&INF) {
            return None;
        }
        let [x, y, z] = link;
        if self.orient(x, y, z) != Ordering::Greater || self.power_sos(x, y, z, v) != Ordering::Less {
            return None;
        }
        // ts[0] = [v,x,y], ts[1] = [v,y,z], ts[2] = [v,z,x]; new [x, y, z].
        let nt = ts[0];
        self.tv[nt.ix()] = [x, y, z];
        self.tn[nt.ix()] = [outer[1], outer[2], outer[0]];
        for (o, (p, q)) in [(outer[1], (y, z)), (outer[2], (z, x))] {
            let s = self.slot_not_in(o, p, q);
            self.tn[o.ix()][s] = nt;
        }
        self.kill_pub(ts[1]);
        self.kill_pub(ts[2]);
        self.vt[v.ix()] = NIL;
        for w in [x, y, z] {
            self.vt[w.ix()] = nt;
        }
        self.last = nt;
        Some(nt)
    }
}
