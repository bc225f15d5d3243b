//! Restoring regularity after vertices moved: flips where flips suffice, a rebuild otherwise.
//!
//! 1. **Import** the mesh into the adjacency structure (infinite triangles on its boundary).
//!    It must be a disk: one boundary cycle, consistently oriented. Triangles that moved
//!    clockwise or flat are marked *inverted*.
//! 2. **Untangle** (only if some triangle is inverted): flip the longest edge of an inverted
//!    triangle when both new triangles are counter-clockwise (on the hull, the folded apex
//!    becomes a hull vertex); where that stalls, take a vertex of the inverted triangle out
//!    (delete its star, ear-clip the link polygon with exact orientation) and re-insert it at
//!    the end.
//! 3. **Flip** every edge that the exact, perturbed power test finds non-regular: a 2-2 flip
//!    when its quadrilateral is convex, a 3-1 flip when the reflex vertex has degree 3 and is
//!    above its neighbours' plane (it becomes hidden). Hull vertices are handled by the same
//!    flips through the infinite triangles. Edges that cannot be flipped yet are retried
//!    while progress is made.
//! 4. **Re-insert** the vertices taken out in step 2 and the previously hidden vertices (they
//!    may have become visible), by the same Bowyer–Watson insertion as `build`.
//! 5. The result is accepted only when no inverted triangle remains, every edge is regular
//!    and the hull cycle winds exactly once (so nothing overlaps). Anything else (a non-disk
//!    mesh, a fold that untangling cannot resolve, an unflippable configuration, a collinear
//!    hull vertex that should be hidden) leads to a rebuild, and the report says why.
//!
//! The perturbed regular triangulation is unique, so both paths give exactly the result of
//! [`super::build`] on the moved points. Cost: one filtered power test per edge plus the
//! flips, i.e. linear with a small constant, when few edges changed.

use super::tds::{nx, pv, Tds, INF, NIL};
use super::{build, mesh_from_tds, validate, RegularError, RegularTriangulation};
use crate::mesh::LabeledMesh;
use crate::predicates::WPoint;
use std::cmp::Ordering;

/// Which path [`repair`] took.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RepairMethod {
    /// The mesh was already regular; its topology is shared, not copied.
    Unchanged,
    /// Flips (and re-insertion of hidden points) sufficed.
    Flips,
    /// Rebuilt from scratch; `reason` says why.
    Rebuild,
}

#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct RepairReport {
    pub method: RepairMethod,
    /// 2-2 flips done (0 for a rebuild).
    pub flips: usize,
    /// Vertices removed by 3-1 flips (they became hidden).
    pub removed: usize,
    /// Previously hidden vertices that became visible and were inserted.
    pub inserted: usize,
    /// Why flips did not suffice, for a rebuild.
    pub reason: Option<String>,
}

/// Imports a mesh whose triangles are all counter-clockwise and whose boundary is one
/// simple cycle.
pub(crate) fn import(mesh: &LabeledMesh) -> Result<Tds, String> {
    let topo = &mesh.topology;
    let n = mesh.n_vertices();
    let nt = topo.n_triangles();
    if nt == 0 {
        return Err("no triangles".into());
    }
    let pts: Vec<WPoint> =
        (0..n).map(|v| WPoint::new(mesh.labels.points[v], mesh.labels.weights[v])).collect();
    let mut tds = Tds::new(pts, (0..n as u32).collect(), nt + nt / 8 + 16);
    for (t, tri) in topo.triangles().iter().enumerate() {
        let v = tri.map(|x| x.0);
        let id = tds.push_triangle(v);
        debug_assert_eq!(id as usize, t);
        tds.bad.push(tds.orient(v[0], v[1], v[2]) != Ordering::Greater);
        for x in v {
            tds.vt[x as usize] = t as u32;
        }
    }
    let mut boundary = Vec::new();
    for t in topo.triangle_ids() {
        let v = tds.tv[t.index()];
        for k in 0..3 {
            match topo.twin(t, k) {
                Some(side) => {
                    // A consistently oriented neighbour traverses the edge the other way.
                    let o = side.opposite as usize;
                    let w = tds.tv[side.triangle.index()];
                    if w[nx(o)] != v[pv(k)] || w[pv(o)] != v[nx(k)] {
                        return Err(format!("triangles {} and {} overlap", t.index(), side.triangle.index()));
                    }
                    tds.tn[t.index()][k] = side.triangle.0;
                }
                None => boundary.push((t.0, k)),
            }
        }
    }
    tds.attach_hull(&boundary).map_err(str::to_string)?;
    let len = tds.tv.len();
    tds.bad.resize(len, false);
    tds.last = 0;
    Ok(tds)
}

/// Restores regularity of `mesh` (typically: a regular triangulation whose vertices moved a
/// little). Cheap when few edges changed: one filtered test per edge plus the flips.
pub fn repair(mesh: &LabeledMesh) -> Result<(RegularTriangulation, RepairReport), RegularError> {
    let points = &mesh.labels.points;
    let weights = &mesh.labels.weights;
    validate(points, weights)?;
    let rebuild = |reason: String| -> Result<(RegularTriangulation, RepairReport), RegularError> {
        let r = build(points, weights)?;
        Ok((r, RepairReport { method: RepairMethod::Rebuild, flips: 0, removed: 0, inserted: 0, reason: Some(reason) }))
    };
    let mut tds = match import(mesh) {
        Ok(t) => t,
        Err(e) => return rebuild(e),
    };
    let previously_hidden: Vec<u32> = (0..tds.pts.len() as u32).filter(|&v| tds.vt[v as usize] == NIL).collect();
    let (mut untangle_flips, mut pending) = (0, Vec::new());
    if tds.bad.iter().any(|&b| b) {
        match tds.untangle() {
            Ok((f, p)) => (untangle_flips, pending) = (f, p),
            Err(e) => return rebuild(e),
        }
    }
    let (flips, removed) = match tds.flip_all() {
        Ok((f, r)) => (f + untangle_flips, r),
        Err(e) => return rebuild(e),
    };
    // Vertices taken out while untangling go back in like hidden ones (they may stay hidden).
    // Both lists are inserted in spatial order, so each walk is short.
    for v in spatially_sorted(&tds, &pending) {
        tds.insert(v);
    }
    let mut inserted = 0;
    for v in spatially_sorted(&tds, &previously_hidden) {
        if tds.insert(v) {
            inserted += 1;
        }
    }
    if flips == 0 && removed == 0 && inserted == 0 && pending.is_empty() {
        let hidden = previously_hidden.iter().map(|&v| v as usize).collect();
        return Ok((
            RegularTriangulation { mesh: mesh.clone(), hidden },
            RepairReport { method: RepairMethod::Unchanged, flips, removed, inserted, reason: None },
        ));
    }
    let r = mesh_from_tds(&tds, points, weights)?;
    Ok((r, RepairReport { method: RepairMethod::Flips, flips, removed, inserted, reason: None }))
}

/// `vs` in Hilbert order of their positions.
pub(crate) fn spatially_sorted(tds: &Tds, vs: &[u32]) -> Vec<u32> {
    let pts: Vec<[f64; 2]> = vs.iter().map(|&v| tds.pts[v as usize].p).collect();
    super::spatial::hilbert_order(&pts).into_iter().map(|i| vs[i as usize]).collect()
}

enum FlipOutcome {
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
        let Some(t0) = (0..self.tv.len() as u32).find(|&t| !self.dead[t as usize] && self.inf_edge(t).is_some()) else {
            return false;
        };
        let mut seq = Vec::new();
        let mut t = t0;
        loop {
            let Some((a, _, s)) = self.inf_edge(t) else { return false };
            seq.push(a);
            t = self.tn[t as usize][nx(s)];
            if t == t0 {
                break;
            }
            if seq.len() > self.tv.len() {
                return false;
            }
        }
        let key = |v: u32| {
            let p = self.pts[v as usize].p;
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

    /// The slot opposite the longest edge of finite triangle `t` (float lengths).
    fn longest_edge(&self, t: u32) -> usize {
        let v = self.tv[t as usize];
        let len = |k: usize| {
            let (p, q) = (self.pts[v[nx(k)] as usize].p, self.pts[v[pv(k)] as usize].p);
            (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)
        };
        (0..3).max_by(|&i, &j| len(i).total_cmp(&len(j))).unwrap_or(0)
    }

    #[inline]
    fn is_bad(&self, t: u32) -> bool {
        self.bad.get(t as usize).copied().unwrap_or(false) && !self.dead[t as usize]
    }

    fn set_vt(&mut self, v: u32, t: u32) {
        if v != INF {
            self.vt[v as usize] = t;
        }
    }

    /// Removes inverted triangles: flips of their longest edge while both new triangles are
    /// counter-clockwise (or, on the hull, the folded apex becomes a hull vertex); where that
    /// does not suffice, takes a vertex of the inverted triangle out (its star is deleted and
    /// its link polygon ear-clipped) to be re-inserted after the flips. Returns the flips done
    /// and the vertices taken out.
    pub(crate) fn untangle(&mut self) -> Result<(usize, Vec<u32>), String> {
        let mut flips = 0;
        let mut pending = Vec::new();
        // Flags are only ever cleared (new triangles are counter-clockwise), so the list of
        // inverted triangles only shrinks.
        let mut bad_list: Vec<u32> = (0..self.tv.len() as u32).filter(|&t| self.is_bad(t)).collect();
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
                for x in self.tv[t as usize] {
                    if self.remove_by_ear_clipping(x) {
                        pending.push(x);
                        break;
                    }
                }
            }
        }
        match live_bad(self).first() {
            None => Ok((flips, pending)),
            Some(&t) => Err(format!("inverted triangle with vertices {:?} could not be untangled", self.tv[t as usize])),
        }
    }

    /// Whether edge `(c, d)` exists (rotation around `c`; conservatively `true` when the
    /// rotation does not close within 64 steps). Folded meshes can have a flippable-looking
    /// quadrilateral whose new diagonal already exists; flipping it would glue two triangles
    /// along two edges.
    fn has_edge(&self, c: u32, d: u32) -> bool {
        if c == INF {
            return d == INF || self.vt[d as usize] == NIL || self.has_edge(d, c);
        }
        let t0 = self.vt[c as usize];
        if t0 == NIL {
            return true;
        }
        let mut t = t0;
        for _ in 0..64 {
            let w = self.tv[t as usize];
            if w.contains(&d) {
                return true;
            }
            let Some(s) = (0..3).find(|&s| w[s] == c) else { return true };
            t = self.tn[t as usize][nx(s)];
            if t == t0 {
                return false;
            }
        }
        true
    }

    fn untangle_flip(&mut self, t: u32) -> bool {
        let k = self.longest_edge(t);
        let n = self.tn[t as usize][k];
        let v = self.tv[t as usize];
        let (c, a, b) = (v[k], v[nx(k)], v[pv(k)]);
        let j = self.slot_not_in(n, a, b);
        let d = self.tv[n as usize][j];
        let ok = if d == INF {
            self.orient(c, a, b) == Ordering::Less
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
    fn ear_clip(&self, poly: &[u32]) -> Option<Vec<[u32; 3]>> {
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
    fn remove_by_ear_clipping(&mut self, v: u32) -> bool {
        let t1 = self.vt[v as usize];
        if v == INF || t1 == NIL {
            return false;
        }
        // The star, counter-clockwise: star[i] = [v, poly[i], poly[i + 1]], outer[i] across.
        let mut star = Vec::new();
        let mut poly = Vec::new();
        let mut outer = Vec::new();
        let mut t = t1;
        loop {
            let w = self.tv[t as usize];
            if star.len() > 64 {
                return false;
            }
            let Some(s) = (0..3).find(|&s| w[s] == v) else { return false };
            star.push(t);
            poly.push(w[nx(s)]);
            outer.push(self.tn[t as usize][s]);
            t = self.tn[t as usize][nx(s)];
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
        let tris: Vec<[u32; 3]> = match poly.iter().position(|&x| x == INF) {
            None => match self.ear_clip(&poly) {
                Some(t) => t,
                None => return false,
            },
            Some(z) => {
                // chain = poly[z+1], …, poly[z-1]: from the hull successor x_1 to the hull
                // predecessor x_m of v; the hull runs x_m → v → x_1.
                let chain: Vec<u32> = (1..k).map(|i| poly[(z + i) % k]).collect();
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
        let ids: Vec<u32> = star[..k - 2].to_vec();
        for &x in &star[k - 2..] {
            self.kill_pub(x);
        }
        for (i, &id) in ids.iter().enumerate() {
            self.tv[id as usize] = tris[i];
            if let Some(f) = self.bad.get_mut(id as usize) {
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
                        self.tn[o as usize][so] = id;
                        o
                    }
                    (false, m2) => ids[m2],
                };
                self.tn[id as usize][s] = nb;
            }
            for x in w {
                self.set_vt(x, id);
            }
        }
        self.vt[v as usize] = NIL;
        self.last = ids[0];
        true
    }

    /// Flips until every edge is regular. Returns (2-2 flips, 3-1 removals).
    pub(crate) fn flip_all(&mut self) -> Result<(usize, usize), String> {
        let mut queue: Vec<(u32, u32, u32)> = Vec::new();
        let budget = 20 * self.tv.len() + 1000;
        let (mut flips, mut removed) = (0usize, 0usize);
        let mut stuck: Vec<(u32, u32, u32)> = Vec::new();
        // First a sweep over every edge in memory order (no queue). Every edge that a flip
        // changes is queued, so an edge the sweep misses because its triangle was rewritten
        // is tested from the queue.
        for t in 0..self.tv.len() as u32 {
            for k in 0..3 {
                if self.dead[t as usize] || t > self.tn[t as usize][k] {
                    continue;
                }
                let v = self.tv[t as usize];
                match self.try_flip(t, k, &mut queue) {
                    FlipOutcome::Regular => {}
                    FlipOutcome::Flipped => flips += 1,
                    FlipOutcome::Removed => removed += 1,
                    FlipOutcome::Stuck => stuck.push((t, v[nx(k)], v[pv(k)])),
                }
            }
        }
        // Edges of inverted triangles go last, so they are popped (untangled) first.
        let any_bad = self.bad.iter().any(|&b| b);
        if any_bad {
            for t in 0..self.tv.len() as u32 {
                if self.is_bad(t) {
                    let v = self.tv[t as usize];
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
                if self.dead[t as usize] {
                    continue;
                }
                let v = self.tv[t as usize];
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
                    return Err("flip budget exceeded".into());
                }
            }
            if stuck.is_empty() {
                if any_bad {
                    if let Some(t) = (0..self.tv.len() as u32).find(|&t| self.is_bad(t)) {
                        return Err(format!("inverted triangle with vertices {:?} could not be untangled", self.tv[t as usize]));
                    }
                }
                if !self.hull_winds_once() {
                    return Err("the boundary does not wind once around the mesh".into());
                }
                return Ok((flips, removed));
            }
            if flips + removed == at_last_retry {
                return Err(format!("{} non-regular edges cannot be flipped", stuck.len()));
            }
            at_last_retry = flips + removed;
            queue.append(&mut stuck);
        }
    }

    /// Tests the edge opposite slot `k` of `t` and flips it when it is not regular.
    fn try_flip(&mut self, t: u32, k: usize, queue: &mut Vec<(u32, u32, u32)>) -> FlipOutcome {
        let n = self.tn[t as usize][k];
        let v = self.tv[t as usize];
        let (c, a, b) = (v[k], v[nx(k)], v[pv(k)]);
        let j = self.slot_not_in(n, a, b);
        let d = self.tv[n as usize][j];
        if c == INF {
            if d == INF {
                return FlipOutcome::Regular;
            }
            // Look at the hull edge from its finite side.
            return self.try_flip(n, j, queue);
        }
        let t_bad = self.is_bad(t);
        if d == INF {
            // A hull edge: regular as long as the finite triangle is counter-clockwise. An
            // inverted one whose apex crossed the hull edge is flipped out: the apex becomes a
            // hull vertex.
            if t_bad && self.longest_edge(t) == k && self.orient(c, a, b) == Ordering::Less && !self.has_edge(c, d) {
                self.flip22(t, k, n, j);
                for x in [t, n] {
                    let w = self.tv[x as usize];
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
                let w = self.tv[nt as usize];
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
    fn flip_and_queue(&mut self, t: u32, k: usize, n: u32, j: usize, [a, b, c, d]: [u32; 4], queue: &mut Vec<(u32, u32, u32)>) -> FlipOutcome {
        self.flip22(t, k, n, j);
        queue.extend([(t, c, a), (t, a, d), (n, d, b), (n, b, c)]);
        FlipOutcome::Flipped
    }

    /// 2-2 flip of the edge between `t = [c, a, b]` (c at slot k) and `n = [d, b, a]` (d at
    /// slot j): afterwards `t = [c, a, d]` and `n = [d, b, c]`.
    fn flip22(&mut self, t: u32, k: usize, n: u32, j: usize) {
        let vt = self.tv[t as usize];
        let (c, a, b) = (vt[k], vt[nx(k)], vt[pv(k)]);
        let d = self.tv[n as usize][j];
        let x1 = self.tn[t as usize][pv(k)];
        let x2 = self.tn[t as usize][nx(k)];
        let y1 = self.tn[n as usize][nx(j)];
        let y2 = self.tn[n as usize][pv(j)];
        self.tv[t as usize] = [c, a, d];
        self.tn[t as usize] = [y1, n, x1];
        self.tv[n as usize] = [d, b, c];
        self.tn[n as usize] = [x2, t, y2];
        let s = self.slot_not_in(y1, a, d);
        self.tn[y1 as usize][s] = t;
        let s = self.slot_not_in(x2, b, c);
        self.tn[x2 as usize][s] = n;
        for x in [t, n] {
            if let Some(f) = self.bad.get_mut(x as usize) {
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
    fn remove_deg3(&mut self, v: u32) -> Option<u32> {
        let t1 = self.vt[v as usize];
        if t1 == NIL {
            return None;
        }
        let mut ts = [NIL; 3];
        let mut t = t1;
        for slot in ts.iter_mut() {
            *slot = t;
            let w = self.tv[t as usize];
            let s = (0..3).find(|&s| w[s] == v)?;
            // [v, x, y]: the next triangle counter-clockwise around v shares (v, y), opposite x.
            t = self.tn[t as usize][nx(s)];
        }
        if t != t1 || ts[0] == ts[1] || ts[1] == ts[2] || ts[0] == ts[2] || ts.iter().any(|&t| self.is_bad(t)) {
            return None;
        }
        let mut link = [NIL; 3];
        let mut outer = [NIL; 3];
        for i in 0..3 {
            let w = self.tv[ts[i] as usize];
            let s = (0..3).find(|&s| w[s] == v)?;
            link[i] = w[nx(s)];
            outer[i] = self.tn[ts[i] as usize][s];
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
        self.tv[nt as usize] = [x, y, z];
        self.tn[nt as usize] = [outer[1], outer[2], outer[0]];
        for (o, (p, q)) in [(outer[1], (y, z)), (outer[2], (z, x))] {
            let s = self.slot_not_in(o, p, q);
            self.tn[o as usize][s] = nt;
        }
        self.kill_pub(ts[1]);
        self.kill_pub(ts[2]);
        self.vt[v as usize] = NIL;
        for w in [x, y, z] {
            self.vt[w as usize] = nt;
        }
        self.last = nt;
        Some(nt)
    }
}
