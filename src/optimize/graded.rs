//! Graded meshes of the DEC domains ([`Domain`]), the kind users bring from Gmsh: the spacing
//! grows linearly with the distance from the origin (the L-shape's re-entrant corner, the
//! holed square's centre), from `h₀` there to `ratio · h₀` at distance 1 and beyond.
//!
//! Construction, seeded (ChaCha8) and deterministic:
//! 1. each boundary loop is split with the local spacing;
//! 2. interior points by variable-radius dart throwing: a uniform random candidate `p` is kept
//!    when it is inside the domain and no kept point lies within `0.8·h(p)`;
//! 3. the constrained Delaunay triangulation of the points (spade), outer faces dropped;
//! 4. 20 iterations of density-weighted Lloyd ([`super::smooth`], `Sizing::Input`: the grading
//!    the darts made is the one kept), which turns the darts' random spacing into a quality mesh.
//!
//! `h₀` is calibrated (three passes) so that the mesh has about `n` vertices.
//!
//! ```
//! use hotmesh::generate::Domain;
//! use hotmesh::optimize::graded::graded_domain;
//! // An L-shape whose spacing grows 6-fold from the re-entrant corner to distance 1.
//! let mesh = graded_domain(Domain::LShape, 1500, 6.0, 1)?;
//! let near = mesh.labels.points.iter().filter(|p| p[0].hypot(p[1]) < 0.1).count() as f64;
//! let far = mesh.labels.points.iter().filter(|p| (p[0] + 0.7).hypot(p[1] - 0.7) < 0.1).count() as f64;
//! assert!(near > 4.0 * far.max(1.0));
//! # Ok::<(), hotmesh::Failure>(())
//! ```

use super::smooth::{smooth, SmoothOptions, Smoother};
use crate::dec::Domain;
use crate::energy::EnergySpec;
use crate::mesh::LabeledMesh;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

type P = [f64; 2];

/// Even-odd test against every loop (holes included).
fn inside(loops: &[Vec<P>], p: P) -> bool {
    let mut odd = false;
    for lp in loops {
        for i in 0..lp.len() {
            let (a, b) = (lp[i], lp[(i + 1) % lp.len()]);
            if (a[1] > p[1]) != (b[1] > p[1]) && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]) {
                odd = !odd;
            }
        }
    }
    odd
}

/// Points hashed in square cells of side `cell`.
struct Darts {
    cell: f64,
    lo: P,
    cols: usize,
    buckets: std::collections::HashMap<(usize, usize), Vec<P>>,
}

impl Darts {
    fn key(&self, p: P) -> (usize, usize) {
        (((p[0] - self.lo[0]) / self.cell) as usize, ((p[1] - self.lo[1]) / self.cell) as usize)
    }
    fn add(&mut self, p: P) {
        let k = self.key(p);
        self.buckets.entry(k).or_default().push(p);
    }
    /// Whether some point lies within `r` of `p`.
    fn near(&self, p: P, r: f64) -> bool {
        let (i, j) = self.key(p);
        let reach = (r / self.cell).ceil() as usize;
        for a in i.saturating_sub(reach)..=(i + reach).min(self.cols) {
            for b in j.saturating_sub(reach)..=(j + reach).min(self.cols) {
                if let Some(v) = self.buckets.get(&(a, b)) {
                    if v.iter().any(|q| (q[0] - p[0]).hypot(q[1] - p[1]) < r) {
                        return true;
                    }
                }
            }
        }
        false
    }
}

fn darted(domain: Domain, h0: f64, ratio: f64, seed: u64) -> Result<LabeledMesh, String> {
    use spade::{ConstrainedDelaunayTriangulation, Point2, RefinementParameters, Triangulation};
    let h = |p: P| h0 * (1.0 + (ratio - 1.0) * p[0].hypot(p[1]).min(1.0));
    let coarse = domain.study_rings(h0 * ratio);
    let mut loops = Vec::new();
    for lp in &coarse {
        let mut out = Vec::new();
        for i in 0..lp.len() {
            let (a, b) = (lp[i], lp[(i + 1) % lp.len()]);
            let len = (b[0] - a[0]).hypot(b[1] - a[1]);
            // Steps of the local spacing; the last one, past the edge's end, is kept or dropped
            // (whichever ends closer) and the steps are stretched to end exactly there.
            let at = |t: f64| [a[0] + (b[0] - a[0]) * t / len, a[1] + (b[1] - a[1]) * t / len];
            let mut ts = vec![0.0];
            while ts[ts.len() - 1] < len {
                let t = ts[ts.len() - 1];
                ts.push(t + h(at(t)));
            }
            let k = ts.len();
            if k > 2 && ts[k - 1] - len > len - ts[k - 2] {
                ts.pop();
            }
            let scale = len / ts[ts.len() - 1];
            out.extend(ts[..ts.len() - 1].iter().map(|&t| at(t * scale)));
        }
        loops.push(out);
    }
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in loops.iter().flatten() {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let cell = 0.8 * h0;
    let cols = (((hi[0] - lo[0]).max(hi[1] - lo[1])) / cell) as usize + 2;
    let mut darts = Darts { cell, lo, cols, buckets: Default::default() };
    for p in loops.iter().flatten() {
        darts.add(*p);
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut interior = Vec::new();
    // Enough candidates to fill the finest region: about 12 per finest cell of the box.
    let candidates = (12.0 * (hi[0] - lo[0]) * (hi[1] - lo[1]) / (h0 * h0)) as usize;
    for _ in 0..candidates {
        let p = [rng.random_range(lo[0]..hi[0]), rng.random_range(lo[1]..hi[1])];
        if inside(&loops, p) && !darts.near(p, 0.8 * h(p)) {
            darts.add(p);
            interior.push(p);
        }
    }
    let mut cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::new();
    for lp in &loops {
        for i in 0..lp.len() {
            let (a, b) = (lp[i], lp[(i + 1) % lp.len()]);
            cdt.add_constraint_edge(Point2::new(a[0], a[1]), Point2::new(b[0], b[1])).map_err(|e| format!("{e:?}"))?;
        }
    }
    for p in &interior {
        cdt.insert(Point2::new(p[0], p[1])).map_err(|e| format!("{e:?}"))?;
    }
    let res = cdt.refine(RefinementParameters::<f64>::new().exclude_outer_faces(true).with_max_additional_vertices(0));
    crate::dec::meshes::refined_mesh(&cdt, &res).map_err(|e| e.to_string())
}

/// A mesh of `domain` with about `n` vertices whose spacing grows `ratio`-fold from the origin
/// to distance 1 (see the module docs).
pub fn graded_domain(domain: Domain, n: usize, ratio: f64, seed: u64) -> Result<LabeledMesh, crate::Failure> {
    if !(ratio >= 1.0 && ratio.is_finite()) || n < 16 {
        return Err(format!("graded mesh: need ratio ≥ 1 and n ≥ 16 (got {ratio}, {n})").into());
    }
    let mut h0 = (domain.area() / n as f64).sqrt() / ratio.sqrt();
    let mut mesh = darted(domain, h0, ratio, seed)?;
    for _ in 0..3 {
        h0 *= (mesh.n_vertices() as f64 / n as f64).sqrt();
        mesh = darted(domain, h0, ratio, seed)?;
    }
    let fixed = mesh.topology.boundary_vertex_mask();
    let opts = SmoothOptions { iters: 20, tol: 1e-4, log_every: 20, ..SmoothOptions::default() };
    let spec = EnergySpec::formula(crate::energy::Star::Star1);
    let (out, _) = smooth(&mesh, Smoother::Lloyd, &fixed, &spec, &opts, &mut |_: &crate::optimize::IterRow| std::ops::ControlFlow::Continue(()))
        .map_err(|e| e.to_string())?;
    Ok(out)
}
