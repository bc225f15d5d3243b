//! A persistent constrained regular triangulation that lives through many small moves.
//!
//! # The domain and the triangulation
//!
//! The domain is bounded by *constraint edges*: the boundary cycles of a mesh (outer boundary
//! and holes, re-entrant corners allowed), or edges given with the points. The handle holds
//! the **constrained regular triangulation** of the weighted points inside it: every boundary
//! edge is present and never flipped, every interior edge is locally regular (exact, with the
//! symbolic perturbation of [`crate::predicates`], so ties are broken as in [`super::build`]),
//! and a non-boundary vertex whose lifted point is above the lifted triangulation is *hidden*
//! (in no triangle). Boundary vertices are never hidden. At zero weights it is the constrained
//! Delaunay triangulation (spade's CDT of the same points and edges, up to cocircular ties).
//!
//! # Moves
//!
//! [`Handle::set_labels`] / [`Handle::move_vertices`] change positions and weights and repair
//! the triangulation in time proportional to the moved vertices' stars plus the flips: the
//! adjacency is kept between calls (no conversion from and to a mesh). Each moved vertex's
//! star is tested exactly (orientation, power test), folded triangles are untangled, non-regular
//! edges flipped (2-2, or 3-1 hiding a vertex), hidden vertices re-tested. The result equals a
//! fresh build from the new labels ([`Handle::from_points`]).
//!
//! A move whose new labels have a constrained regular triangulation is never refused. Flips
//! from the moved stars repair almost every move; where they cannot (untangling a fold the move
//! made has no guarantee in general), the triangulation is built afresh from the new labels and
//! [`MoveReport::path`] says [`RepairPath::Rebuilt`]. Only a move whose labels have no
//! triangulation in the domain — a vertex outside it, a boundary vertex moved so that the
//! boundary crosses itself, non-finite labels, an unknown vertex — returns a [`RepairFailure`],
//! and leaves the handle exactly as before the call (restored by a rebuild; an optimizer's line
//! search treats it as a rejected trial).
//!
//! # Views
//!
//! - [`Handle::mesh`]: the current triangulation as a [`LabeledMesh`]. Its topology is rebuilt
//!   only when flips happened since the last call; otherwise the same `Arc<Topology>` is kept
//!   and only the labels are current, so a trial step that crosses no flip costs one pass over
//!   the moved stars plus the energy evaluation itself.
//! - [`Handle::triangles`], [`Handle::hidden`], [`Handle::labels`], [`Handle::flips`] (flips
//!   done since construction), [`Handle::constraints`], [`Handle::is_boundary`].
//!
//! Vertex numbering is the input's throughout.

use super::failure::RepairFailure;
use super::import::{import, spatially_sorted};
use super::tds::{FaceHandle, Insertion, Tds, VertexHandle, INF, NIL};
use super::{topology_from_tds, RegularTriangulation};
use crate::mesh::{LabeledMesh, Labels, VertexId};
use crate::predicates::{orient2d, WPoint};
use std::cmp::Ordering;
use std::sync::Arc;

/// One vertex's new position and weight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VertexMove {
    /// The vertex moved.
    pub vertex: VertexId,
    /// Its new position.
    pub point: [f64; 2],
    /// Its new weight.
    pub weight: f64,
}

/// What one repair did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct MoveReport {
    /// Vertices whose position or weight changed.
    pub moved: usize,
    /// 2-2 flips (including those that untangled folds).
    pub flips: usize,
    /// Vertices that became hidden (3-1 flips).
    pub hidden: usize,
    /// Hidden vertices that became visible again (inserted).
    pub revealed: usize,
    /// How the triangulation was brought up to date.
    pub path: RepairPath,
}

/// How a move was repaired.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RepairPath {
    /// By flips from the moved vertices' stars (and re-insertion of hidden vertices): the
    /// fast path, taken by every move that folds no triangle.
    #[default]
    Flips,
    /// The move folded a triangle: each moved vertex was hidden where it was (its weight
    /// lowered until flips took it out, which always succeeds on a regular triangulation) and
    /// inserted where it goes. Local, like the flips, and with no untangling to fail.
    Reinserted,
    /// The flips could not undo a fold the move made (untangling has no guarantee), so the
    /// triangulation was built afresh from the new labels: the same result, at the cost of a
    /// build. [`MoveReport::flips`] etc. then count nothing.
    Rebuilt,
}

impl MoveReport {
    /// Whether the triangulation changed.
    pub fn changed(&self) -> bool {
        self.flips + self.hidden + self.revealed > 0
    }
}

/// A constrained regular triangulation kept between moves (module docs).
///
/// ```
/// use hotmesh::mesh::VertexId;
/// use hotmesh::regular::{Handle, VertexMove};
/// let mesh = hotmesh::testmeshes::random_delaunay(5, 200, 0.0)?;
/// let mut handle = Handle::from_mesh(&mesh)?;
/// let v = (0..mesh.n_vertices()).find(|&v| !mesh.topology.boundary_vertex_mask()[v]).unwrap();
/// let p = mesh.labels.points[v];
/// let report = handle.move_vertices(&[VertexMove { vertex: VertexId::new(v), point: [p[0] + 0.01, p[1]], weight: 0.0 }])?;
/// assert_eq!(report.moved, 1);
/// assert!(hotmesh::regular::check(handle.mesh()).regular);
/// println!("{} flips, by {:?}", report.flips, report.path);
/// # Ok::<(), hotmesh::Error>(())
/// ```
#[derive(Clone)]
pub struct Handle {
    tds: Tds,
    constraints: Vec<[usize; 2]>,
    /// For each boundary vertex, its two boundary neighbours (previous, next); `None` inside.
    ring: Vec<Option<[VertexHandle; 2]>>,
    mesh: LabeledMesh,
    topology_stale: bool,
    hidden: Vec<usize>,
    flips: usize,
}

/// Above this fraction of moved vertices, a repair sweeps every edge instead of the stars.
const SWEEP_FRACTION: usize = 4;

impl Handle {
    /// The constrained regular triangulation of `mesh`'s labels inside its boundary: the
    /// mesh's boundary edges are the constraints; its interior connectivity is not used.
    pub fn from_mesh(mesh: &LabeledMesh) -> Result<Self, RepairFailure> {
        let constraints = mesh.topology.boundary_vertex_pairs();
        Self::from_points(&mesh.labels.points, &mesh.labels.weights, &constraints)
    }

    /// The constrained regular triangulation of weighted points inside the domain bounded by
    /// `constraints` (closed cycles of edges: outer boundary and holes). Every point that is
    /// not a constraint endpoint must lie strictly inside the domain.
    pub fn from_points(points: &[[f64; 2]], weights: &[f64], constraints: &[[usize; 2]]) -> Result<Self, RepairFailure> {
        validate_labels(points, weights)?;
        let n = points.len();
        let ring = rings_of(n, constraints)?;
        // spade's CDT of the boundary vertices alone, restricted to the domain.
        let bverts: Vec<usize> = (0..n).filter(|&v| ring[v].is_some()).collect();
        let mut local = vec![usize::MAX; n];
        for (i, &v) in bverts.iter().enumerate() {
            local[v] = i;
        }
        let bpts: Vec<[f64; 2]> = bverts.iter().map(|&v| points[v]).collect();
        let bcons: Vec<[usize; 2]> = constraints.iter().map(|e| e.map(|v| local[v])).collect();
        let tris: Vec<[usize; 3]> = super::cdt::constrained_delaunay(&bpts, &bcons)?
            .into_iter()
            .map(|t| t.map(|i| bverts[i]))
            .collect();
        let skeleton = LabeledMesh::from_arrays(points, Some(weights), &tris)
            .map_err(|_| RepairFailure::Boundary("the boundary cannot be triangulated"))?;
        let mut tds = import(&skeleton, true)?;
        // The boundary vertices' own constrained regular triangulation first.
        tds.flip_all(None)?;
        let interior: Vec<VertexHandle> = (0..n).filter(|&v| ring[v].is_none()).map(VertexHandle::new).collect();
        let ipts: Vec<[f64; 2]> = interior.iter().map(|&v| points[v.ix()]).collect();
        for i in super::spatial::brio_order(&ipts) {
            let v = interior[i as usize];
            match tds.insert_checked(v) {
                Insertion::Inserted | Insertion::Hidden => {}
                Insertion::Outside => return Err(RepairFailure::OutsideDomain { vertex: v.ix() }),
                Insertion::NotStarShaped => return Err(RepairFailure::Insertion { vertex: v.ix() }),
            }
        }
        // A last exact sweep: interior edges regular (it flips nothing after a clean insertion).
        tds.flip_all(None)?;
        let topology = Arc::new(topology_from_tds(&tds, n));
        let labels = Labels { points: points.to_vec(), weights: weights.to_vec() };
        let mesh = LabeledMesh { topology, labels };
        let hidden = (0..n).filter(|&v| tds.vt[v] == NIL).collect();
        Ok(Handle { tds, constraints: constraints.to_vec(), ring, mesh, topology_stale: false, hidden, flips: 0 })
    }

    /// Sets every vertex's position and weight; only the vertices that changed are repaired.
    pub fn set_labels(&mut self, labels: &Labels) -> Result<MoveReport, RepairFailure> {
        let n = self.n_vertices();
        if labels.points.len() != n || labels.weights.len() != n {
            let got = if labels.points.len() != n { labels.points.len() } else { labels.weights.len() };
            return Err(RepairFailure::Count { what: "labels", got, expected: n });
        }
        let cur = &self.mesh.labels;
        let moves: Vec<VertexMove> = (0..n)
            .filter(|&v| labels.points[v] != cur.points[v] || labels.weights[v].to_bits() != cur.weights[v].to_bits())
            .map(|v| VertexMove { vertex: VertexId::new(v), point: labels.points[v], weight: labels.weights[v] })
            .collect();
        self.move_vertices(&moves)
    }

    /// Moves vertices (new positions and weights) and repairs by flips.
    pub fn move_vertices(&mut self, moves: &[VertexMove]) -> Result<MoveReport, RepairFailure> {
        let n = self.n_vertices();
        for m in moves {
            if m.vertex.index() >= n {
                return Err(RepairFailure::NoSuchVertex { vertex: m.vertex.index(), n });
            }
            for value in m.point {
                if !value.is_finite() {
                    return Err(RepairFailure::NotFinite { vertex: m.vertex.index(), what: "a coordinate", value });
                }
            }
            if !m.weight.is_finite() {
                return Err(RepairFailure::NotFinite { vertex: m.vertex.index(), what: "the weight", value: m.weight });
            }
        }
        if moves.is_empty() {
            return Ok(MoveReport::default());
        }
        let old: Vec<VertexMove> = moves
            .iter()
            .map(|m| VertexMove { vertex: m.vertex, point: self.mesh.labels.points[m.vertex.index()], weight: self.mesh.labels.weights[m.vertex.index()] })
            .collect();
        for m in moves {
            self.mesh.labels.points[m.vertex.index()] = m.point;
            self.mesh.labels.weights[m.vertex.index()] = m.weight;
            self.tds.pts[m.vertex.index()] = WPoint::new(m.point, m.weight);
        }
        match self.repair(moves, &old) {
            Ok(report) => {
                if report.changed() {
                    self.topology_stale = true;
                }
                self.flips += report.flips;
                Ok(report)
            }
            Err(_) => {
                // The repair may have failed on a fold it could not untangle while the new labels
                // have a triangulation all the same: the fresh build decides.
                let flips = self.flips;
                let labels = &self.mesh.labels;
                match Self::from_points(&labels.points, &labels.weights, &self.constraints) {
                    Ok(mut fresh) => {
                        fresh.flips = flips;
                        *self = fresh;
                        Ok(MoveReport { moved: moves.len(), path: RepairPath::Rebuilt, ..MoveReport::default() })
                    }
                    Err(e) => {
                        for m in &old {
                            self.mesh.labels.points[m.vertex.index()] = m.point;
                            self.mesh.labels.weights[m.vertex.index()] = m.weight;
                        }
                        let labels = &self.mesh.labels;
                        let mut back = Self::from_points(&labels.points, &labels.weights, &self.constraints)?;
                        back.flips = flips;
                        *self = back;
                        Err(e)
                    }
                }
            }
        }
    }

    fn repair(&mut self, moves: &[VertexMove], old: &[VertexMove]) -> Result<MoveReport, RepairFailure> {
        let n = self.n_vertices();
        for m in moves {
            if self.ring[m.vertex.index()].is_some() {
                self.check_boundary_move(VertexHandle::new(m.vertex.index()))?;
            }
        }
        let sweep = moves.len() * SWEEP_FRACTION > n;
        let mut seeds: Vec<FaceHandle> = Vec::new();
        let mut any_bad = false;
        if sweep {
            for t in 0..self.tds.tv.len() {
                if !self.tds.dead[t] {
                    any_bad |= self.mark_orientation(FaceHandle::new(t));
                }
            }
        } else {
            for m in moves {
                let v = VertexHandle::new(m.vertex.index());
                if self.tds.vt[m.vertex.index()] == NIL {
                    continue;
                }
                let start = seeds.len();
                self.tds.star(v, &mut seeds);
                for i in start..seeds.len() {
                    any_bad |= self.mark_orientation(seeds[i]);
                }
            }
        }
        // A fold among interior vertices: nothing was flipped yet, so the triangulation is still
        // the regular one of the old labels, from which each moved vertex is taken out and put
        // back (untangling, the alternative, can fail on folds that a valid move makes).
        if any_bad && moves.iter().all(|m| self.ring[m.vertex.index()].is_none()) {
            return self.reinsert(moves, old);
        }
        let (mut untangle_flips, mut pending) = (0, Vec::new());
        if any_bad {
            (untangle_flips, pending) = self.tds.untangle()?;
        }
        // Untangling flips and re-triangulates outside the stars without queueing what it
        // changed, so after a fold every edge is tested.
        let (flips, removed) = self.tds.flip_all(if sweep || any_bad { None } else { Some(&seeds) })?;
        for v in spatially_sorted(&self.tds, &pending) {
            self.insert_or_fail(v)?;
        }
        let (hidden, revealed) = self.retest_hidden(removed > 0 || !pending.is_empty())?;
        Ok(MoveReport { moved: moves.len(), flips: flips + untangle_flips, hidden, revealed, path: RepairPath::Flips })
    }

    /// Re-tests the vertices hidden before the move (a move can uncover them) and updates the
    /// hidden list when anything changed (`changed`: the repair hid or inserted vertices).
    /// Returns (newly hidden, revealed).
    fn retest_hidden(&mut self, changed: bool) -> Result<(usize, usize), RepairFailure> {
        let n = self.n_vertices();
        let previously_hidden: Vec<VertexHandle> = self.hidden.iter().map(|&v| VertexHandle::new(v)).collect();
        let mut revealed = 0;
        for v in spatially_sorted(&self.tds, &previously_hidden) {
            if self.insert_or_fail(v)? {
                revealed += 1;
            }
        }
        if changed || revealed > 0 {
            self.hidden = (0..n).filter(|&v| self.tds.vt[v] == NIL).collect();
        }
        Ok(((self.hidden.len() + revealed).saturating_sub(previously_hidden.len()), revealed))
    }

    /// The move of interior vertices as removal and insertion ([`RepairPath::Reinserted`]):
    /// with the old labels back in place (the connectivity is still theirs), each moved vertex
    /// that is visible gets a weight so low that its lifted point is above every neighbour's,
    /// and the flips from its star hide it (on a regular triangulation a vertex whose lift is
    /// above the lower hull is always taken out by 2-2 and 3-1 flips); then the new labels are
    /// set and the moved vertices inserted, in spatial order.
    fn reinsert(&mut self, moves: &[VertexMove], old: &[VertexMove]) -> Result<MoveReport, RepairFailure> {
        for m in old {
            self.tds.pts[m.vertex.index()] = WPoint::new(m.point, m.weight);
        }
        self.tds.bad.iter_mut().for_each(|b| *b = false);
        let mut flips = 0;
        let mut star = Vec::new();
        // The moved vertices that were hidden stay so here: the re-test of the hidden ones
        // (below) inserts them where they now are, if they show.
        let mut visible = Vec::new();
        for m in old {
            let v = VertexHandle::new(m.vertex.index());
            star.clear();
            self.tds.star(v, &mut star);
            if star.is_empty() {
                continue;
            }
            visible.push(v);
            // Above the lifted link: |p|² − w_hide ≥ 2 max over the star's vertices of (|q|² + |w_q|) + 1,
            // more than any of their lifted heights |q|² − w_q, so more than the lower hull at p.
            let mut top: f64 = 0.0;
            for &t in &star {
                for u in self.tds.tv[t.ix()] {
                    if u != INF {
                        let q = self.tds.pts[u.ix()];
                        top = top.max(q.p[0] * q.p[0] + q.p[1] * q.p[1] + q.w.abs());
                    }
                }
            }
            self.tds.pts[m.vertex.index()] = WPoint::new(m.point, -(2.0 * top + 1.0) * 2.0);
            let (f, _) = self.tds.flip_with(Some(&star), false)?;
            flips += f;
            if self.tds.vt[m.vertex.index()] != NIL {
                return Err(RepairFailure::untangle([v; 3]));
            }
        }
        for m in moves {
            self.tds.pts[m.vertex.index()] = WPoint::new(m.point, m.weight);
        }
        for v in spatially_sorted(&self.tds, &visible) {
            self.insert_or_fail(v)?;
        }
        let (hidden, revealed) = self.retest_hidden(true)?;
        self.topology_stale = true;
        Ok(MoveReport { moved: moves.len(), flips, hidden, revealed, path: RepairPath::Reinserted })
    }

    /// Marks finite triangle `t` inverted when it is not counter-clockwise; returns whether.
    fn mark_orientation(&mut self, t: FaceHandle) -> bool {
        let v = self.tds.tv[t.ix()];
        if v.contains(&INF) {
            return false;
        }
        let bad = self.tds.orient(v[0], v[1], v[2]) != Ordering::Greater;
        if bad {
            if self.tds.bad.len() < self.tds.tv.len() {
                self.tds.bad.resize(self.tds.tv.len(), false);
            }
            self.tds.bad[t.ix()] = true;
        }
        bad
    }

    /// Inserts vertex `v` when it is visible; `Ok(false)` when it stays hidden.
    fn insert_or_fail(&mut self, v: VertexHandle) -> Result<bool, RepairFailure> {
        match self.tds.insert_checked(v) {
            Insertion::Inserted => Ok(true),
            Insertion::Hidden => Ok(false),
            Insertion::Outside => Err(RepairFailure::OutsideDomain { vertex: v.ix() }),
            Insertion::NotStarShaped => Err(RepairFailure::Insertion { vertex: v.ix() }),
        }
    }

    /// A moved boundary vertex keeps the boundary simple: exactly on the line between its
    /// boundary neighbours and between them (a slide), or its two boundary edges cross no
    /// other boundary edge.
    fn check_boundary_move(&self, v: VertexHandle) -> Result<(), RepairFailure> {
        let Some([a, b]) = self.ring[v.ix()] else { return Ok(()) };
        let p = |x: VertexHandle| self.tds.pts[x.ix()].p;
        let (pa, pv, pb) = (p(a), p(v), p(b));
        let slide = orient2d(pa, pv, pb) == Ordering::Equal
            && (pv[0] - pa[0]) * (pb[0] - pv[0]) + (pv[1] - pa[1]) * (pb[1] - pv[1]) > 0.0;
        if slide {
            return Ok(());
        }
        for &[c, d] in &self.constraints {
            let (c, d) = (VertexHandle::new(c), VertexHandle::new(d));
            for (x, y) in [(a, v), (v, b)] {
                if [c, d].contains(&x) || [c, d].contains(&y) {
                    continue;
                }
                if super::cdt::segments_meet(p(x), p(y), p(c), p(d)) {
                    return Err(RepairFailure::BoundaryCrossing { vertex: v.ix() });
                }
            }
        }
        Ok(())
    }

    /// The current triangulation as a labeled mesh; the topology is rebuilt only when the
    /// triangulation changed since the last call.
    pub fn mesh(&mut self) -> &LabeledMesh {
        if self.topology_stale {
            self.mesh.topology = Arc::new(topology_from_tds(&self.tds, self.n_vertices()));
            self.topology_stale = false;
        }
        &self.mesh
    }

    /// [`Handle::mesh`] with the hidden vertices, as [`super::build`] returns it.
    pub fn triangulation(&mut self) -> RegularTriangulation {
        let mesh = self.mesh().clone();
        RegularTriangulation { mesh, hidden: self.hidden.clone() }
    }

    /// The current triangles (counter-clockwise, input numbering), in storage order.
    pub fn triangles(&self) -> impl Iterator<Item = [usize; 3]> + '_ {
        self.tds.finite_triangles().map(|(_, t)| t.map(VertexHandle::ix))
    }

    /// Hidden vertices, ascending.
    pub fn hidden(&self) -> &[usize] {
        &self.hidden
    }

    /// The current positions and weights.
    pub fn labels(&self) -> &Labels {
        &self.mesh.labels
    }

    /// 2-2 flips done by all repairs since construction.
    pub fn flips(&self) -> usize {
        self.flips
    }

    /// The constraint (boundary) edges.
    pub fn constraints(&self) -> &[[usize; 2]] {
        &self.constraints
    }

    /// Whether `v` is a boundary vertex (an endpoint of a constraint edge).
    pub fn is_boundary(&self, v: usize) -> bool {
        self.ring.get(v).is_some_and(|r| r.is_some())
    }

    /// The number of vertices (hidden ones included).
    pub fn n_vertices(&self) -> usize {
        self.mesh.labels.points.len()
    }
}

fn validate_labels(points: &[[f64; 2]], weights: &[f64]) -> Result<(), RepairFailure> {
    if weights.len() != points.len() {
        return Err(RepairFailure::Count { what: "weights", got: weights.len(), expected: points.len() });
    }
    if points.len() >= u32::MAX as usize - 1 {
        return Err(RepairFailure::Count { what: "points (at most 2^32 - 2)", got: points.len(), expected: u32::MAX as usize - 2 });
    }
    for (v, p) in points.iter().enumerate() {
        for &value in p {
            if !value.is_finite() {
                return Err(RepairFailure::NotFinite { vertex: v, what: "a coordinate", value });
            }
        }
        if !weights[v].is_finite() {
            return Err(RepairFailure::NotFinite { vertex: v, what: "the weight", value: weights[v] });
        }
    }
    Ok(())
}

/// Each constraint endpoint's (previous, next) along the boundary cycles; every endpoint must
/// have exactly one incoming and one outgoing edge (edges may be given in either direction
/// per cycle, but consistently).
fn rings_of(n: usize, constraints: &[[usize; 2]]) -> Result<Vec<Option<[VertexHandle; 2]>>, RepairFailure> {
    if constraints.len() < 3 {
        return Err(RepairFailure::Boundary("fewer than three boundary edges"));
    }
    let mut next: Vec<Option<VertexHandle>> = vec![None; n];
    let mut prev: Vec<Option<VertexHandle>> = vec![None; n];
    for &[a, b] in constraints {
        if a >= n || b >= n {
            return Err(RepairFailure::NoSuchVertex { vertex: a.max(b), n });
        }
        if a == b || next[a].is_some() || prev[b].is_some() {
            return Err(RepairFailure::Boundary("a boundary vertex has two outgoing or incoming boundary edges"));
        }
        next[a] = Some(VertexHandle::new(b));
        prev[b] = Some(VertexHandle::new(a));
    }
    (0..n)
        .map(|v| match (prev[v], next[v]) {
            (None, None) => Ok(None),
            (Some(p), Some(q)) => Ok(Some([p, q])),
            _ => Err(RepairFailure::Boundary("the boundary is not closed")),
        })
        .collect()
}
