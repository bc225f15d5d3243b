//! Untangling: removing inverted triangles after vertices moved, by flips of the edge that a
//! folded vertex crossed (the longest edge of the inverted triangle) where both new triangles
//! are counter-clockwise, and otherwise by taking a vertex out (its star deleted, its link
//! polygon ear-clipped with exact orientation) to be re-inserted later. Constrained, boundary
//! edges are never flipped and boundary vertices never taken out.

use super::failure::RepairFailure;
use super::tds::{nx, pv, FaceHandle, Tds, VertexHandle, INF, NIL};
use std::cmp::Ordering;

impl Tds {
    /// The slot opposite the longest edge of finite triangle `t` (float lengths).
    pub(crate) fn longest_edge(&self, t: FaceHandle) -> usize {
        let v = self.tv[t.ix()];
        let len = |k: usize| {
            let (p, q) = (self.pts[v[nx(k)].ix()].p, self.pts[v[pv(k)].ix()].p);
            (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)
        };
        (0..3).max_by(|&i, &j| len(i).total_cmp(&len(j))).unwrap_or(0)
    }

    #[inline]
    pub(crate) fn is_bad(&self, t: FaceHandle) -> bool {
        self.bad.get(t.ix()).copied().unwrap_or(false) && !self.dead[t.ix()]
    }

    pub(crate) fn set_vt(&mut self, v: VertexHandle, t: FaceHandle) {
        if v != INF {
            self.vt[v.ix()] = t;
        }
    }

    /// Removes inverted triangles: flips of their longest edge while both new triangles are
    /// counter-clockwise (or, on the hull, the folded apex becomes a hull vertex); where that
    /// does not suffice, takes a vertex of the inverted triangle out (its star is deleted and
    /// its link polygon ear-clipped) to be re-inserted after the flips. Returns the flips done
    /// and the vertices taken out.
    pub(crate) fn untangle(&mut self) -> Result<(usize, Vec<VertexHandle>), RepairFailure> {
        let mut flips = 0;
        let mut pending = Vec::new();
        // Flags are only ever cleared (new triangles are counter-clockwise), so the list of
        // inverted triangles only shrinks.
        let mut bad_list: Vec<FaceHandle> = FaceHandle::all(self.tv.len()).filter(|&t| self.is_bad(t)).collect();
        let mut live_bad = |s: &Self| {
            bad_list.retain(|&t| s.is_bad(t));
            bad_list.clone()
        };
        for _round in 0..4 {
            loop {
                let bads = live_bad(self);
                if bads.is_empty() {
                    return Ok((flips, pending));
                }
                let mut progress = false;
                for t in bads {
                    if self.is_bad(t) && self.untangle_flip(t) {
                        flips += 1;
                        progress = true;
                    }
                }
                if !progress {
                    break;
                }
            }
            for t in live_bad(self) {
                if !self.is_bad(t) {
                    continue;
                }
                for x in self.tv[t.ix()] {
                    if self.remove_by_ear_clipping(x) {
                        pending.push(x);
                        break;
                    }
                }
            }
        }
        match live_bad(self).first() {
            None => Ok((flips, pending)),
            Some(&t) => Err(RepairFailure::untangle(self.tv[t.ix()])),
        }
    }

    /// Whether edge `(c, d)` exists (rotation around `c`; conservatively `true` when the
    /// rotation does not close within 64 steps). Folded meshes can have a flippable-looking
    /// quadrilateral whose new diagonal already exists; flipping it would glue two triangles
    /// along two edges.
    pub(crate) fn has_edge(&self, c: VertexHandle, d: VertexHandle) -> bool {
        if c == INF {
            return d == INF || self.vt[d.ix()] == NIL || self.has_edge(d, c);
        }
        let t0 = self.vt[c.ix()];
        if t0 == NIL {
            return true;
        }
        let mut t = t0;
        for _ in 0..64 {
            let w = self.tv[t.ix()];
            if w.contains(&d) {
                return true;
            }
            let Some(s) = (0..3).find(|&s| w[s] == c) else { return true };
            t = self.tn[t.ix()][nx(s)];
            if t == t0 {
                return false;
            }
        }
        true
    }

    fn untangle_flip(&mut self, t: FaceHandle) -> bool {
        let k = self.longest_edge(t);
        let n = self.tn[t.ix()][k];
        let v = self.tv[t.ix()];
        let (c, a, b) = (v[k], v[nx(k)], v[pv(k)]);
        let j = self.slot_not_in(n, a, b);
        let d = self.tv[n.ix()][j];
        let ok = if d == INF {
            // Constrained, a boundary edge is never flipped.
            !self.constrained && self.orient(c, a, b) == Ordering::Less
        } else {
            let oa = if a == INF { Ordering::Greater } else { self.orient(c, a, d) };
            let ob = if b == INF { Ordering::Greater } else { self.orient(d, b, c) };
            oa == Ordering::Greater && ob == Ordering::Greater
        };
        if ok && !self.has_edge(c, d) {
            self.flip22(t, k, n, j);
            return true;
        }
        false
    }

    /// Ear clipping of a polygon given counter-clockwise (exact orientation); `None` when no
    /// ear is found (the polygon is not simple, or is degenerate).
    fn ear_clip(&self, poly: &[VertexHandle]) -> Option<Vec<[VertexHandle; 3]>> {
        let mut idx: Vec<usize> = (0..poly.len()).collect();
        let mut tris = Vec::with_capacity(poly.len().saturating_sub(2));
        while idx.len() > 3 {
            let m = idx.len();
            let ear = (0..m).find(|&i| {
                let (p, c, n) = (poly[idx[(i + m - 1) % m]], poly[idx[i]], poly[idx[(i + 1) % m]]);
                self.orient(p, c, n) == Ordering::Greater
                    && idx.iter().all(|&q| {
                        let q = poly[q];
                        q == p
                            || q == c
                            || q == n
                            || self.orient(p, c, q) == Ordering::Less
                            || self.orient(c, n, q) == Ordering::Less
                            || self.orient(n, p, q) == Ordering::Less
                    })
            })?;
            tris.push([poly[idx[(ear + m - 1) % m]], poly[idx[ear]], poly[idx[(ear + 1) % m]]]);
            idx.remove(ear);
        }
        if idx.len() == 3 {
            let last = [poly[idx[0]], poly[idx[1]], poly[idx[2]]];
            if self.orient(last[0], last[1], last[2]) != Ordering::Greater {
                return None;
            }
            tris.push(last);
        }
        Some(tris)
    }

    /// Deletes the star of vertex `v` and re-triangulates the hole. For an interior vertex the
    /// link polygon is ear-clipped; for a hull vertex the link chain between its two hull
    /// neighbours gets its convex hull as the new hull, and the pockets between chain and hull
    /// are ear-clipped. Everything is computed and matched before anything is changed; on any
    /// failure nothing changes and `false` is returned.
    fn remove_by_ear_clipping(&mut self, v: VertexHandle) -> bool {
        let t1 = self.vt[v.ix()];
        if v == INF || t1 == NIL {
            return false;
        }
        // The star, counter-clockwise: star[i] = [v, poly[i], poly[i + 1]], outer[i] across.
        let mut star = Vec::new();
        let mut poly = Vec::new();
        let mut outer = Vec::new();
        let mut t = t1;
        loop {
            let w = self.tv[t.ix()];
            if star.len() > 64 {
                return false;
            }
            let Some(s) = (0..3).find(|&s| w[s] == v) else { return false };
            star.push(t);
            poly.push(w[nx(s)]);
            outer.push(self.tn[t.ix()][s]);
            t = self.tn[t.ix()][nx(s)];
            if t == t1 {
                break;
            }
        }
        let k = poly.len();
        let mut sorted = poly.clone();
        sorted.sort_unstable();
        sorted.dedup();
        if k < 3 || sorted.len() != k || outer.iter().any(|o| star.contains(o)) {
            return false;
        }
        let tris: Vec<[VertexHandle; 3]> = match poly.iter().position(|&x| x == INF) {
            None => match self.ear_clip(&poly) {
                Some(t) => t,
                None => return false,
            },
            // Constrained, a boundary vertex stays.
            Some(_) if self.constrained => return false,
            Some(z) => {
                // chain = poly[z+1], …, poly[z-1]: from the hull successor x_1 to the hull
                // predecessor x_m of v; the hull runs x_m → v → x_1.
                let chain: Vec<VertexHandle> = (1..k).map(|i| poly[(z + i) % k]).collect();
                let m = chain.len();
                // Convex hull of the chain, traversed x_m → … → x_1 with the inside on the left.
                let mut hull: Vec<usize> = Vec::with_capacity(m);
                for i in (0..m).rev() {
                    while hull.len() >= 2
                        && self.orient(chain[hull[hull.len() - 2]], chain[hull[hull.len() - 1]], chain[i])
                            != Ordering::Greater
                    {
                        hull.pop();
                    }
                    hull.push(i);
                }
                if hull.first() != Some(&(m - 1)) || hull.last() != Some(&0) {
                    return false;
                }
                let mut tris = Vec::new();
                for w in hull.windows(2) {
                    let (j, kk) = (w[0], w[1]); // chain[j] → chain[kk] is a new hull edge, j > kk
                    tris.push([chain[kk], chain[j], INF]);
                    if j > kk + 1 {
                        // Pocket: chain[j] → chain[kk] → chain[kk+1] → … → chain[j-1].
                        let mut pocket = vec![chain[j]];
                        pocket.extend((kk..j).map(|i| chain[i]));
                        match self.ear_clip(&pocket) {
                            Some(t) => tris.extend(t),
                            None => return false,
                        }
                    }
                }
                tris
            }
        };
        if tris.len() + 2 != k {
            return false;
        }
        // Match every new directed edge: with the hole boundary (poly[e] → poly[e+1], whose
        // outside neighbour is outer[e]) or with the reverse edge of another new triangle.
        let mut links = vec![[(false, 0usize); 3]; tris.len()];
        for (i, w) in tris.iter().enumerate() {
            for s in 0..3 {
                let (x, y) = (w[nx(s)], w[pv(s)]);
                if let Some(e) = (0..k).find(|&e| poly[e] == x && poly[(e + 1) % k] == y) {
                    links[i][s] = (true, e);
                } else if let Some(m2) =
                    (0..tris.len()).find(|&m2| m2 != i && (0..3).any(|r| tris[m2][nx(r)] == y && tris[m2][pv(r)] == x))
                {
                    links[i][s] = (false, m2);
                } else {
                    return false;
                }
            }
        }
        // Commit: reuse k − 2 star slots, kill the other two.
        let ids: Vec<FaceHandle> = star[..k - 2].to_vec();
        for &x in &star[k - 2..] {
            self.kill_pub(x);
        }
        for (i, &id) in ids.iter().enumerate() {
            self.tv[id.ix()] = tris[i];
            if let Some(f) = self.bad.get_mut(id.ix()) {
                *f = false;
            }
        }
        for (i, &id) in ids.iter().enumerate() {
            let w = tris[i];
            for s in 0..3 {
                let (x, y) = (w[nx(s)], w[pv(s)]);
                let nb = match links[i][s] {
                    (true, e) => {
                        let o = outer[e];
                        let so = self.slot_not_in(o, x, y);
                        self.tn[o.ix()][so] = id;
                        o
                    }
                    (false, m2) => ids[m2],
                };
                self.tn[id.ix()][s] = nb;
            }
            for x in w {
                self.set_vt(x, id);
            }
        }
        self.vt[v.ix()] = NIL;
        self.last = ids[0];
        true
    }
}
