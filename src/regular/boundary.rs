//! Boundary rules as data: each boundary vertex is `fixed` or `slide`s along the straight
//! boundary segment between its two nearest corners, and a projection keeps a sliding vertex on
//! that segment. Corners (where the boundary turns) are always fixed. Boundary weights are
//! fixed in both modes ([`BoundaryRules::weight_free`]).
//!
//! A boundary vertex is *straight* when it lies on the line through its two boundary
//! neighbours, exactly or within a relative `1e-12` of the neighbours' distance squared (so the
//! points that split a slanted edge in floating point count as straight); every other boundary
//! vertex is a corner.

use crate::mesh::LabeledMesh;
use std::collections::HashMap;

/// How boundary vertices may move.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BoundaryMode {
    /// Every boundary vertex stays where it is (the default).
    #[default]
    Fixed,
    /// Boundary vertices slide along straight boundary segments; corners stay.
    Slide,
}

/// What one vertex may do.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BoundaryRule {
    /// Not on the boundary: free.
    Interior,
    /// Stays at `at`.
    Fixed {
        /// Its position.
        at: [f64; 2],
    },
    /// Moves along the segment `from`–`to` (two corners).
    Slide {
        /// One end.
        from: [f64; 2],
        /// The other.
        to: [f64; 2],
    },
}

/// The rule of every vertex of a mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundaryRules {
    rules: Vec<BoundaryRule>,
}

const STRAIGHT_TOLERANCE: f64 = 1e-12;

impl BoundaryRules {
    /// Rules for `mesh`, whose boundary edges form the boundary cycles.
    pub fn classify(mesh: &LabeledMesh, mode: BoundaryMode) -> Self {
        let edges = mesh.topology.boundary_vertex_pairs();
        Self::from_constraints(&mesh.labels.points, &edges, mode)
    }

    /// Rules for points whose boundary cycles are the directed `edges` (as a
    /// [`super::Handle`]'s constraints). A vertex with other than one incoming and one
    /// outgoing edge is fixed.
    pub fn from_constraints(points: &[[f64; 2]], edges: &[[usize; 2]], mode: BoundaryMode) -> Self {
        let n = points.len();
        let mut rules = vec![BoundaryRule::Interior; n];
        let mut next: HashMap<usize, usize> = HashMap::new();
        let mut prev: HashMap<usize, usize> = HashMap::new();
        let mut simple = vec![true; n];
        for &[a, b] in edges {
            if a >= n || b >= n {
                continue;
            }
            rules[a] = BoundaryRule::Fixed { at: points[a] };
            rules[b] = BoundaryRule::Fixed { at: points[b] };
            simple[a] &= next.insert(a, b).is_none();
            simple[b] &= prev.insert(b, a).is_none();
        }
        if mode == BoundaryMode::Fixed {
            return BoundaryRules { rules };
        }
        let straight = |v: usize| -> bool {
            let (Some(&a), Some(&b)) = (prev.get(&v), next.get(&v)) else { return false };
            if !simple[v] {
                return false;
            }
            let (p, q, r) = (points[a], points[v], points[b]);
            let cross = (r[0] - p[0]) * (q[1] - p[1]) - (r[1] - p[1]) * (q[0] - p[0]);
            let len2 = (r[0] - p[0]).powi(2) + (r[1] - p[1]).powi(2);
            let between = (q[0] - p[0]) * (r[0] - q[0]) + (q[1] - p[1]) * (r[1] - q[1]) > 0.0;
            between && cross.abs() <= STRAIGHT_TOLERANCE * len2
        };
        for v in 0..n {
            if !matches!(rules[v], BoundaryRule::Fixed { .. }) || !straight(v) {
                continue;
            }
            // Walk both ways to the nearest corners (bounded by the cycle length).
            let walk = |map: &HashMap<usize, usize>| -> Option<usize> {
                let mut w = v;
                for _ in 0..n {
                    w = *map.get(&w)?;
                    if w == v {
                        return None; // no corner on this cycle
                    }
                    if !straight(w) {
                        return Some(w);
                    }
                }
                None
            };
            if let (Some(a), Some(b)) = (walk(&prev), walk(&next)) {
                rules[v] = BoundaryRule::Slide { from: points[a], to: points[b] };
            }
        }
        BoundaryRules { rules }
    }

    /// Vertex `v`'s rule.
    pub fn rule(&self, v: usize) -> BoundaryRule {
        self.rules[v]
    }

    /// Every vertex's rule, by vertex.
    pub fn rules(&self) -> &[BoundaryRule] {
        &self.rules
    }

    /// Whether vertex `v`'s weight may change: only interior weights do (boundary weights
    /// are fixed by default; that is what keeps hull triangles from collapsing).
    pub fn weight_free(&self, v: usize) -> bool {
        matches!(self.rules[v], BoundaryRule::Interior)
    }

    /// Whether vertex `v` may move at all.
    pub fn position_free(&self, v: usize) -> bool {
        !matches!(self.rules[v], BoundaryRule::Fixed { .. })
    }

    /// The admissible position nearest `p` for vertex `v`: `p` inside, the fixed position,
    /// or the orthogonal projection onto the sliding segment, clamped to it. Axis-parallel
    /// segments keep their constant coordinate exactly.
    pub fn project(&self, v: usize, p: [f64; 2]) -> [f64; 2] {
        match self.rules[v] {
            BoundaryRule::Interior => p,
            BoundaryRule::Fixed { at } => at,
            BoundaryRule::Slide { from, to } => {
                let d = [to[0] - from[0], to[1] - from[1]];
                let t = ((p[0] - from[0]) * d[0] + (p[1] - from[1]) * d[1]) / (d[0] * d[0] + d[1] * d[1]);
                let t = t.clamp(0.0, 1.0);
                [from[0] + t * d[0], from[1] + t * d[1]]
            }
        }
    }

    /// Projects a direction (a gradient or step) at vertex `v` onto what the rule allows: zero
    /// for fixed vertices, the component along the segment for sliding ones.
    pub fn project_direction(&self, v: usize, g: [f64; 2]) -> [f64; 2] {
        match self.rules[v] {
            BoundaryRule::Interior => g,
            BoundaryRule::Fixed { .. } => [0.0, 0.0],
            BoundaryRule::Slide { from, to } => {
                let d = [to[0] - from[0], to[1] - from[1]];
                let s = (g[0] * d[0] + g[1] * d[1]) / (d[0] * d[0] + d[1] * d[1]);
                [s * d[0], s * d[1]]
            }
        }
    }

    /// [`BoundaryRules::project`] on every vertex.
    pub fn project_all(&self, points: &mut [[f64; 2]]) {
        for (v, p) in points.iter_mut().enumerate() {
            *p = self.project(v, *p);
        }
    }
}
