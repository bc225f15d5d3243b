//! The computational claims of SPEC §4, each as a function that *computes* its evidence and
//! returns it as data. The claim tests (`tests/claims_c*.rs`) assert on these results and the
//! `paper` command writes them into its report: one code path for both.

use crate::energy::{
    breakdown, energy, BoundaryPolicy, EnergySpec, HeightCache, Normalization, Star,
};
use crate::landscape::{
    barrier_analysis, convexity_probe, kernel_report, BarrierOptions, BarrierReport, Connectivity, ConvexityOptions,
    ConvexityReport, Lines,
};
use crate::mesh::{LabeledMesh, VertexId};
use crate::scalar::{Exact, Scalar};
use crate::testmeshes::{delaunay, fig51, random_abstract, random_delaunay, FIG51_FREE};
use crate::barrier_search::SearchReport;
use serde::Serialize;

/// `f_{1,2}` with the signed boundary: [H]'s formulas, what [M] calls ★1-HOT on a regular mesh.
pub const F1: EnergySpec = EnergySpec::formula(Star::Star1);
/// `t_{1,2}` with the theory boundary.
pub const T1: EnergySpec = EnergySpec::theory(Star::Star1);

/// HOT-bar (formula family, divided by `a²`) of each star.
pub fn hot_bar(star: Star) -> EnergySpec {
    EnergySpec::formula(star).normalized(Normalization::Area2)
}

// ---------------------------------------------------------------- C4

#[derive(Clone, Debug, Serialize)]
pub struct C4Result {
    pub meshes: usize,
    pub seeds: std::ops::Range<u64>,
    /// The smallest exact `t_{1,2}` seen (as f64) and its seed.
    pub min_value: f64,
    pub min_seed: u64,
    pub negatives: usize,
}

/// `t_{1,2} ≥ 0`, exactly, on seeded random labeled abstract triangulations (inverted triangles,
/// weights of both signs).
pub fn c4(seeds: std::ops::Range<u64>) -> C4Result {
    let mut min_value = f64::INFINITY;
    let mut min_seed = seeds.start;
    let mut negatives = 0;
    for seed in seeds.clone() {
        let m = random_abstract(seed, 7, 0.35, 0.05);
        let t: Exact = energy(&m, &T1).expect("nondegenerate");
        if t.sign() == std::cmp::Ordering::Less {
            negatives += 1;
        }
        if t.to_f64() < min_value {
            min_value = t.to_f64();
            min_seed = seed;
        }
    }
    C4Result { meshes: (seeds.end - seeds.start) as usize, seeds, min_value, min_seed, negatives }
}

// ---------------------------------------------------------------- C5

#[derive(Clone, Debug, Serialize)]
pub struct C5Result {
    pub f1_fig51: String,
    pub t1_fig51: String,
    /// Boundary edges of the Figure 5.1 mesh where `f` and `t` differ, and whether each has `h < 0`.
    pub fig51_boundary_disagreements: Vec<(usize, usize, bool)>,
    pub fig51_interior_disagreements: usize,
    /// Over random Delaunay meshes (weights 0): interior edges where f ≠ t; boundary edges where
    /// (f = t) ≠ (h ≥ 0).
    pub random_meshes: usize,
    pub random_interior_disagreements: usize,
    pub random_boundary_mismatches: usize,
}

fn edge_agreement(m: &LabeledMesh) -> (usize, Vec<(usize, usize, bool)>, usize) {
    let f = breakdown::<Exact>(m, &F1).expect("nondegenerate");
    let t = breakdown::<Exact>(m, &T1).expect("nondegenerate");
    let topo = &m.topology;
    let heights = HeightCache::<Exact>::build(topo, &m.labels, false).expect("nondegenerate");
    let mut interior = 0;
    let mut boundary = Vec::new();
    let mut mismatches = 0;
    for e in topo.edge_ids() {
        let agree = f.per_edge[e.index()] == t.per_edge[e.index()];
        let sides = topo.edge_sides(e);
        if sides[1].is_some() {
            interior += usize::from(!agree);
        } else {
            let s = sides[0].expect("an edge has a side");
            let h_neg = heights.get(s.triangle, s.opposite as usize).sign() == std::cmp::Ordering::Less;
            let [a, b] = topo.edge(e);
            if !agree {
                boundary.push((a.index(), b.index(), h_neg));
            }
            // Agreement iff h ≥ 0, unless the term itself vanishes.
            if agree == h_neg && !f.per_edge[e.index()].is_zero() {
                mismatches += 1;
            }
        }
    }
    (interior, boundary, mismatches)
}

/// Edge-by-edge agreement of `f` and `t` on regular (Delaunay, weights 0) meshes.
pub fn c5(random: u64) -> C5Result {
    let m = fig51();
    let f1: Exact = energy(&m, &F1).expect("ok");
    let t1: Exact = energy(&m, &T1).expect("ok");
    let (fi, fb, _) = edge_agreement(&m);
    let mut ri = 0;
    let mut rb = 0;
    for seed in 0..random {
        let m = random_delaunay(seed, 12, 0.0);
        let (i, _, mm) = edge_agreement(&m);
        ri += i;
        rb += mm;
    }
    C5Result {
        f1_fig51: f1.to_fraction_string(),
        t1_fig51: t1.to_fraction_string(),
        fig51_boundary_disagreements: fb,
        fig51_interior_disagreements: fi,
        random_meshes: random as usize,
        random_interior_disagreements: ri,
        random_boundary_mismatches: rb,
    }
}

// ---------------------------------------------------------------- C6

#[derive(Clone, Debug, Serialize)]
pub struct C6Result {
    pub searched: usize,
    pub found: usize,
    /// The first witness: its seed, its exact `f_{1,2}`, and its points and triangles.
    pub seed: Option<u64>,
    pub f1_exact: Option<String>,
    pub f1: Option<f64>,
    pub points: Vec<[f64; 2]>,
    pub triangles: Vec<[usize; 3]>,
    pub weights: Vec<f64>,
    /// Whether the witness is a regular triangulation (it must not be: `f = t ≥ 0` there).
    pub locally_regular: bool,
}

/// Searches seeded random labeled abstract triangulations for `f_{1,2} < 0`, confirming each hit
/// exactly. With all weights equal every triangle's `E_1(Δ)` is a positive integral, so the
/// total cannot be negative (only an edge's share can, [M] Fig. 3.1): the search draws weights
/// in `±weight_scale`.
pub fn c6(seeds: std::ops::Range<u64>, weight_scale: f64) -> C6Result {
    let mut res =
        C6Result { searched: 0, found: 0, seed: None, f1_exact: None, f1: None, points: vec![], triangles: vec![], weights: vec![], locally_regular: false };
    for seed in seeds {
        res.searched += 1;
        let m = random_abstract(seed, 6, 0.45, weight_scale);
        let f: f64 = energy(&m, &F1).expect("ok");
        if f < 0.0 {
            let e: Exact = energy(&m, &F1).expect("ok");
            if e.sign() == std::cmp::Ordering::Less {
                res.found += 1;
                if res.seed.is_none() {
                    res.seed = Some(seed);
                    res.f1_exact = Some(e.to_fraction_string());
                    res.f1 = Some(e.to_f64());
                    res.points = m.labels.points.clone();
                    res.triangles = m.topology.triangles().iter().map(|t| t.map(|v| v.index())).collect();
                    res.weights = m.labels.weights.clone();
                    res.locally_regular = locally_regular(&m);
                }
            }
        }
    }
    res
}

// ---------------------------------------------------------------- C7

/// The witness for `h ↦ ★1-HOT(M_D(h, 0))` on `h ∈ (4, 8)`, and one for `f_{1,2}(M(x, y))`
/// inside the kernel.
pub fn c7_md_line(samples: usize) -> ConvexityReport {
    let m = fig51();
    let opts = ConvexityOptions {
        lines: Lines::Directions(vec![[1.0, 0.0]]),
        half_length: 2.0 - 1.0 / 64.0,
        samples,
        connectivity: Connectivity::Delaunay,
        parallel: true,
        input: "[M] Figure 5.1 mesh".into(),
        domain: None,
    };
    convexity_probe(&m, FIG51_FREE, [6.0, 0.0], &F1, &opts).expect("probe runs")
}

/// The convexity probe of `f_{1,2}(M(x, y))` through `center`, restricted to the kernel.
pub fn c7_keep(center: [f64; 2], lines: usize, samples: usize) -> ConvexityReport {
    let m = fig51();
    let kernel = crate::landscape::kernel::<f64>(&m, FIG51_FREE).expect("kernel").vertices;
    let opts = ConvexityOptions {
        lines: Lines::Uniform(lines),
        half_length: 2.0,
        samples,
        connectivity: Connectivity::Keep,
        parallel: true,
        input: "[M] Figure 5.1 mesh".into(),
        domain: Some(kernel),
    };
    convexity_probe(&m, FIG51_FREE, center, &F1, &opts).expect("probe runs")
}

// ---------------------------------------------------------------- C8

#[derive(Clone, Debug, Serialize)]
pub struct C8Result {
    pub kernel_exact: Vec<[String; 2]>,
    pub expected: Vec<[String; 2]>,
    /// Equal as cyclic sequences of exact points.
    pub equal: bool,
}

pub fn c8() -> C8Result {
    let (exact, _) = kernel_report(&fig51(), FIG51_FREE).expect("kernel");
    let expected: Vec<[String; 2]> =
        [("4", "0"), ("16/3", "-1/3"), ("8", "0"), ("16/3", "1/3")].iter().map(|(a, b)| [a.to_string(), b.to_string()]).collect();
    let n = exact.len();
    let equal = n == expected.len() && (0..n).any(|s| (0..n).all(|i| exact[(i + s) % n] == expected[i]));
    C8Result { kernel_exact: exact, expected, equal }
}

// ---------------------------------------------------------------- C9, C11

/// Barrier analysis of the Figure 5.1 free vertex for `f_{1,2}`, `t_{1,2}` and HOT-bar ★0, ★1, ★2.
pub fn fig51_barriers(steps: usize) -> BarrierReport {
    let specs = [F1, T1, hot_bar(Star::Star0), hot_bar(Star::Star1), hot_bar(Star::Star2)];
    let opts = BarrierOptions { steps, input: "[M] Figure 5.1 mesh".into(), ..BarrierOptions::default() };
    barrier_analysis(&fig51(), FIG51_FREE, &specs, &opts).expect("interior vertex")
}

// ---------------------------------------------------------------- C10

/// A hexagonal fan (centre (-1/4, 9/8), locally regular) with unequal weights whose link edge `(-1,0)–(1,0)` lies on the x-axis. For
/// that edge `L² = 4`, `w_i = 1`, `w_j = 1/2`, `w_k = 1/8`, so `q(τ) = 4τ² - 9/2 τ + 7/8` with
/// roots `τ = 1/4, 7/8`: the points `(-1/2, 0)` and `(3/4, 0)` (computed by the code, not typed in
/// anywhere it is checked).
pub fn c10_mesh() -> LabeledMesh {
    let points = [[-1.0, 0.0], [1.0, 0.0], [2.0, 1.0], [1.0, 2.5], [-1.0, 2.5], [-2.0, 1.0], [-0.25, 1.125]];
    let weights = [1.0, 0.5, 0.25, 0.0, 0.125, 0.375, 0.125];
    let tris = [[6, 0, 1], [6, 1, 2], [6, 2, 3], [6, 3, 4], [6, 4, 5], [6, 5, 0]];
    let mut m = LabeledMesh::from_arrays(&points, Some(&weights), &tris).expect("valid");
    m.normalize_orientation().expect("orientable");
    m
}
pub const C10_FREE: VertexId = VertexId(6);

pub use crate::barrier_search::locally_regular;

/// Barrier analysis of [`c10_mesh`] for `t_{1,2}` (the theorem's energy) and `f_{1,2}`.
pub fn c10(steps: usize) -> BarrierReport {
    let opts = BarrierOptions { steps, input: "C10 hexagon fan, unequal weights".into(), ..BarrierOptions::default() };
    barrier_analysis(&c10_mesh(), C10_FREE, &[T1, F1], &opts).expect("interior vertex")
}

/// The same hexagon with all weights 0, for HOT-bar (C11 on a second mesh).
pub fn c11_hexagon(steps: usize) -> BarrierReport {
    let mut m = c10_mesh();
    m.labels.weights.iter_mut().for_each(|w| *w = 0.0);
    let specs = [hot_bar(Star::Star0), hot_bar(Star::Star1), hot_bar(Star::Star2)];
    let opts = BarrierOptions { steps, input: "C10 hexagon fan, weights 0".into(), ..BarrierOptions::default() };
    barrier_analysis(&m, C10_FREE, &specs, &opts).expect("interior vertex")
}

// ---------------------------------------------------------------- C13

/// The C13 searches: ★1-bar by random targets, ★2-bar by random targets and at the roots of
/// `p_ij` (the case the asymptotics leave open), on the hexagon fan and on seeded convex fans.
#[derive(Clone, Debug, Serialize)]
pub struct C13Result {
    pub star1: SearchReport,
    pub star2: Vec<SearchReport>,
}

pub fn c13() -> C13Result {
    use crate::barrier_search::{convex_fan, hexagon_fan, search, search_p_roots};
    let hexagon = hexagon_fan();
    let mut star2 = vec![
        search(&hexagon, VertexId(0), Star::Star2, 30, 6, 0.5, 17),
        search_p_roots(&hexagon, VertexId(0), Star::Star2, 40, 0.5, 19),
    ];
    for seed in 0..3 {
        star2.push(search_p_roots(&convex_fan(seed), VertexId(0), Star::Star2, 20, 0.5, 23 + seed));
    }
    C13Result { star1: search(&hexagon, VertexId(0), Star::Star1, 40, 6, 1.0, 13), star2 }
}

// ---------------------------------------------------------------- C12

#[derive(Clone, Debug, Serialize)]
pub struct C12Result {
    pub meshes: usize,
    pub scale: String,
    /// Every HOT-bar energy unchanged, exactly.
    pub bar_invariant: bool,
    /// Every HOT energy times `s⁴`, exactly.
    pub hot_scales_s4: bool,
}

/// The labels of a mesh scaled exactly: `x → s x`, `w → s² w`, in exact arithmetic.
struct Scaled<'a> {
    base: &'a crate::mesh::Labels,
    s: Exact,
}

impl crate::energy::VertexLabels<Exact> for Scaled<'_> {
    fn point(&self, v: VertexId) -> [Exact; 2] {
        self.base.points[v.index()].map(|c| Exact::from_f64(c) * self.s.clone())
    }
    fn weight(&self, v: VertexId) -> Exact {
        Exact::from_f64(self.base.weights[v.index()]) * self.s.square()
    }
}

/// Exact scaling by the rational `num/den`.
pub fn c12(seeds: std::ops::Range<u64>, num: i64, den: i64) -> C12Result {
    let mut bar_ok = true;
    let mut hot_ok = true;
    let mut meshes = 0;
    let se = Exact::ratio(num, den);
    for seed in seeds {
        meshes += 1;
        let m = random_abstract(seed, 7, 0.3, 0.1);
        let scaled = Scaled { base: &m.labels, s: se.clone() };
        let mut specs = Vec::new();
        for star in Star::ALL {
            for fam in [EnergySpec::formula(star), EnergySpec::theory(star)] {
                specs.push(fam);
                specs.push(fam.normalized(Normalization::Area2));
            }
        }
        let a = crate::energy::totals_with::<Exact, _>(&m.topology, &m.labels, &specs, false).expect("ok");
        let b = crate::energy::totals_with::<Exact, _>(&m.topology, &scaled, &specs, false).expect("ok");
        for (k, spec) in specs.iter().enumerate() {
            if spec.normalization == Normalization::Area2 {
                bar_ok &= a[k] == b[k];
            } else {
                hot_ok &= b[k] == a[k].clone() * se.powi_scalar(4);
            }
        }
    }
    C12Result { meshes, scale: format!("{num}/{den}"), bar_invariant: bar_ok, hot_scales_s4: hot_ok }
}

// ---------------------------------------------------------------- C14

/// [M] Fig. 4.1, example 1 (SPEC §9 "DT vs non-DT"): `x_i = (-1,0)`, `x_j = (1,0)`,
/// `x_l = (0,-1)` fixed, `x_k = (0,h)`, weights 0. `M'` keeps the triangles `ijk, jil` (regular
/// for `h ≥ 1`); `M''` is the Delaunay triangulation (edge `kl`) for `h < 1`; `M` is `M'` at the
/// start of the step, `h = 1` (where both triangulations are Delaunay).
#[derive(Clone, Debug, Serialize)]
pub struct C14Result {
    pub h: Vec<f64>,
    /// `[star][h]`: `f_p(M')`, `★p-HOT(M'')`.
    pub f_m_prime: Vec<Vec<f64>>,
    pub hot_m_second: Vec<Vec<f64>>,
    /// `★p-HOT(M)` at `h = 1`.
    pub hot_m: Vec<f64>,
    /// Per star: at how many `h` `★p-HOT(M'') < f_p(M')`.
    pub retriangulation_lowers: Vec<usize>,
    /// Per star: at how many `h` `f_p(M') < ★p-HOT(M'') < ★p-HOT(M)`.
    pub chain_below_start: Vec<usize>,
    /// Whether `M''` was Delaunay with the edge `kl` at every `h` (checked).
    pub m_second_has_kl: bool,
}

pub fn four_point(h: f64, flipped: bool) -> LabeledMesh {
    let points = [[-1.0, 0.0], [1.0, 0.0], [0.0, h], [0.0, -1.0]];
    let tris: &[[usize; 3]] = if flipped { &[[0, 1, 2], [1, 0, 3]] } else { &[[0, 3, 2], [2, 3, 1]] };
    let mut m = LabeledMesh::from_arrays(&points, None, tris).expect("valid");
    m.normalize_orientation().expect("orientable");
    m
}

pub fn c14(n: usize) -> C14Result {
    let hs: Vec<f64> = (1..=n).map(|i| i as f64 / (n + 1) as f64).collect();
    let mut f_mp = vec![vec![]; 3];
    let mut hot_ms = vec![vec![]; 3];
    let mut kl = true;
    let start = four_point(1.0, true);
    let hot_m: Vec<f64> = Star::ALL.iter().map(|&s| energy::<f64>(&start, &EnergySpec::formula(s)).expect("ok")).collect();
    for &h in &hs {
        let mp = four_point(h, true);
        let md = delaunay(&mp.labels.points, None).expect("4 points in convex position");
        kl &= md.topology.edges().iter().any(|e| e[0].index() == 2 && e[1].index() == 3);
        for s in Star::ALL {
            f_mp[s.index()].push(energy::<f64>(&mp, &EnergySpec::formula(s)).expect("ok"));
            hot_ms[s.index()].push(energy::<f64>(&md, &EnergySpec::formula(s)).expect("ok"));
        }
    }
    let lowers = (0..3).map(|s| (0..n).filter(|&i| hot_ms[s][i] < f_mp[s][i]).count()).collect();
    let chain = (0..3).map(|s| (0..n).filter(|&i| f_mp[s][i] < hot_ms[s][i] && hot_ms[s][i] < hot_m[s]).count()).collect();
    C14Result {
        h: hs,
        f_m_prime: f_mp,
        hot_m_second: hot_ms,
        hot_m,
        retriangulation_lowers: lowers,
        chain_below_start: chain,
        m_second_has_kl: kl,
    }
}

/// The boundary policy the study uses for ★-HOT of regular meshes: [H]'s signed formulas.
pub const HOT_BOUNDARY: BoundaryPolicy = BoundaryPolicy::Signed;
