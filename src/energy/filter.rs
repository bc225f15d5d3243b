//! A static error filter for the f64 kernel: the idea of Shewchuk's and CGAL's filtered
//! predicates, applied to the energy's local terms.
//!
//! [`super::Bounded`] carries a running error bound through every operation, which costs several
//! times the kernel. Here the kernel runs in plain f64 (the same generic code, so the same bits)
//! and each edge gets its error bound from a handful of magnitudes: the largest coordinate
//! difference `m`, the largest weight `ω`, the doubled area `a`, the size of the circumcenter
//! from `x_0`, and the edge's `L²`, `D` and `H`. [`proofs/static_filter.md`](crate::docs::proofs::static_filter) derives every
//! constant below from the standard model of floating-point arithmetic, operation by operation in
//! the order the kernel computes; the bounds hold for the values the kernel returns, whatever the
//! inputs, as long as the triangle passes the guards of [`Scales::of`].
//!
//! The visit reads these bounds per term ([`StaticFilter`]). Under a spec that counts every term
//! (\[H\]'s signed formula, the CLI's default) nothing reads a single term's bound or sign, so
//! [`signed_formula_parts`] runs the pass itself and bounds each triangle once, a [`Block`] of
//! triangles at a time: the bound's arithmetic has no branch, so the compiler runs it on several
//! triangles per instruction.
//!
//! A triangle outside the guards is evaluated in `Bounded<f64>` instead: a needle beyond
//! `m²/a = 2³⁰`, an edge `2¹³·⁵` times shorter than `m`, weights more than `2²⁰ m²`, coordinates
//! differing by less than `2⁻³²` or more than `2³²`, a triangle far from the origin for its size,
//! anything not finite. So is one whose static bound is loose against its own terms. The filter
//! can only make the evaluation faster: it never changes a value, and it never vouches for more
//! than its proof covers.

use super::assemble::{triangle_inputs, EnergyError, LocalKernel, TermSum, TriangleTerms};
use super::bounded::{Bounded, BoundedParts};
use super::spec::{EnergySpec, Normalization, Star};
use super::terms::{EdgeMoments, LocalTerms};
use crate::geometry::{triangle_geometry, TriangleGeometry};
use crate::mesh::{Labels, Topology, TriangleId};

/// The unit roundoff of f64.
const U: f64 = f64::EPSILON / 2.0;

/// The computed bound is doubled before use. The proof's bounds already hold; the factor covers,
/// with a wide margin, the `(1 + u)^k` factors the proof folds into its constants (the bound's own
/// arithmetic, the majorants' roundings, the guards' lower bounds), each under `1 + 2⁻¹⁸`.
const SAFETY: f64 = 2.0;

/// A triangle whose static bounds exceed this fraction of its terms' majorants (summed over its
/// edges) is evaluated in `Bounded<f64>` instead: the running bound is then much tighter than
/// the static one, and the static one could cost a mesh its vouching.
const LOOSE: f64 = 1.0 / (1u64 << 40) as f64;

/// The filter: the f64 kernel with static bounds, the running bound where the guards fail.
pub(crate) struct StaticFilter;

/// One triangle's terms, statically bounded or from the running-bound kernel.
pub(crate) enum FilteredTerms {
    Static(StaticTerms),
    // Boxed: the rare fallback is twice the size of the common case, and every triangle's terms
    // are moved at the size of the larger variant.
    Running(Box<LocalTerms<Bounded<f64>>>),
}

/// What the visit reads of a statically bounded triangle: the f64 kernel's heights, moments and
/// doubled area (the edge values come from them through the kernel's own functions), and their
/// bounds. Only these, so that moving it costs little.
pub(crate) struct StaticTerms {
    heights: [f64; 3],
    moments: [EdgeMoments<f64>; 3],
    doubled_signed_area: f64,
    bounds: MomentBounds,
}

impl TriangleTerms<Bounded<f64>> for FilteredTerms {
    #[inline(always)]
    fn height(&self, k: usize) -> Bounded<f64> {
        match self {
            FilteredTerms::Static(t) => Bounded { value: t.heights[k], bound: t.bounds.scales.eps_h[k] * SAFETY },
            FilteredTerms::Running(local) => local.height(k),
        }
    }
    #[inline(always)]
    fn edge_values(&self, spec: &EnergySpec) -> [Bounded<f64>; 3] {
        match self {
            FilteredTerms::Static(t) => {
                let bound = t.bounds.edge_bounds(spec);
                let normalizer = spec.normalization.factor(&t.doubled_signed_area);
                std::array::from_fn(|k| Bounded { value: t.moments[k].edge_value(spec, normalizer.as_ref()), bound: bound[k] })
            }
            FilteredTerms::Running(local) => local.edge_values(spec),
        }
    }
}

impl LocalKernel<Bounded<f64>, Labels> for StaticFilter {
    type Terms = FilteredTerms;
    type Sum = BoundedSum;

    fn terms(&self, topo: &Topology, labels: &Labels, t: TriangleId) -> Result<FilteredTerms, EnergyError> {
        let (x, w) = triangle_inputs::<f64, _>(topo, labels, t);
        if let Some((local, bounds)) = filtered(&x, &w) {
            let g = &local.geometry;
            return Ok(FilteredTerms::Static(StaticTerms {
                heights: [g.edges[0].h_num, g.edges[1].h_num, g.edges[2].h_num],
                moments: local.moments,
                doubled_signed_area: g.doubled_signed_area,
                bounds,
            }));
        }
        // Outside the guards, or a computed zero area (which only the exact orientation can
        // confirm as an error): the running bound decides, as without the filter.
        let local = super::assemble::Generic.terms(topo, labels, t)?;
        Ok(FilteredTerms::Running(Box::new(local)))
    }

    fn heights(&self, topo: &Topology, labels: &Labels, t: TriangleId) -> Result<[Bounded<f64>; 3], EnergyError> {
        let (x, w) = triangle_inputs::<f64, _>(topo, labels, t);
        if let Ok(g) = triangle_geometry(&x, &w) {
            let scales = Scales::of(&x, &w, &g);
            if scales.inside {
                return Ok(std::array::from_fn(|k| Bounded { value: g.edges[k].h_num, bound: scales.eps_h[k] * SAFETY }));
            }
        }
        super::assemble::Generic.heights(topo, labels, t)
    }
}

/// The f64 kernel's terms of one triangle and their static bounds, or `None` where the guards
/// (or a computed zero area) send it to the running bound.
#[inline(always)]
fn filtered(x: &[[f64; 2]; 3], w: &[f64; 3]) -> Option<(LocalTerms<f64>, MomentBounds)> {
    let local = LocalTerms::new(x, w).ok()?;
    let bounds = MomentBounds::accepted(x, w, &local.geometry)?;
    Some((local, bounds))
}

/// The f64 pass of a spec under which every term counts (\[H\]'s signed formula, the CLI's
/// default): the total, the triangle whose part carries the largest bound, and each triangle's
/// part when `keep_per_triangle`, all with static bounds, on rayon's pool when `parallel`.
///
/// The same values, bit for bit, as the visit of [`StaticFilter`] (and of the generic kernel):
/// each triangle's three edge values are added to the chunk's sum in edge order, the chunks in
/// chunk order. What it saves is the visit's per-term machinery: under such a spec nothing reads
/// a sign or a single edge's bound, so each triangle's bound is formed once, from its edges'
/// moment bounds summed ([`MomentBounds::triangle_bound`]), and nothing is stored per triangle
/// unless asked. Triangles outside the guards take the running bound, term by term.
///
/// Per [`Block`] of triangles: the kernel's loop adds the values to the chunk's sum; one vector
/// loop forms the bounds; a short vector loop sums them and finds the largest part
/// ([`BlockBounds::sums`]). Nothing runs per triangle after the kernel unless a triangle falls
/// back to the running bound ([`Block::take_fallbacks`]). The vector loop's time follows the
/// length of one triangle's chain of dependent operations, and how it loads its inputs, more
/// than its count of operations: fewer divisions alone did not make it faster; shorter chains
/// and field-by-field loads did.
pub(crate) fn signed_formula_parts(
    topo: &Topology,
    labels: &Labels,
    spec: &EnergySpec,
    parallel: bool,
    keep_per_triangle: bool,
) -> Result<BoundedParts<f64>, EnergyError> {
    debug_assert!(spec.every_term_counts());
    let one_chunk = |range: std::ops::Range<usize>| -> Result<ChunkParts, EnergyError> {
        let mut chunk = BoundedSum::new();
        let mut per_triangle = Vec::with_capacity(if keep_per_triangle { range.len() } else { 0 });
        let mut worst: Option<(usize, f64)> = None;
        let mut block = Block::new();
        for first in range.clone().step_by(BLOCK) {
            let triangles = first..(first + BLOCK).min(range.end);
            let n = triangles.len();
            let summed = block.fill(topo, labels, spec, triangles.clone(), &mut chunk);
            let mut sums = block.out.sums(n);
            if summed < n || !sums.bound.is_finite() {
                block.take_fallbacks(topo, labels, spec, triangles, summed, &mut chunk)?;
                sums = block.out.sums(n);
            }
            chunk.add_bound(sums.bound);
            // The first largest wins, as in the reports built from per-triangle parts.
            if worst.is_none_or(|(_, b)| sums.largest_part > b) {
                let i = block.out.part_bound[..n].iter().position(|&b| b == sums.largest_part).unwrap_or(0);
                worst = Some((first + i, sums.largest_part));
            }
            if keep_per_triangle {
                per_triangle.extend((0..n).map(|i| Bounded { value: block.out.part_value[i], bound: block.out.part_bound[i] }));
            }
        }
        Ok(ChunkParts { total: chunk.total(), per_triangle, worst })
    };
    let mut joined = BoundedParts { total: Bounded { value: 0.0, bound: 0.0 }, per_triangle: Vec::new(), worst_triangle: None };
    let mut worst_bound = None;
    // Chunk totals in chunk order, as the deterministic reduction adds them; the first largest
    // bound over all chunks.
    for chunk in super::assemble::map_chunks(topo.n_triangles(), parallel, one_chunk) {
        let c = chunk?;
        joined.total = joined.total + c.total;
        if let Some((t, b)) = c.worst {
            if worst_bound.is_none_or(|w| b > w) {
                (joined.worst_triangle, worst_bound) = (Some(t), Some(b));
            }
        }
        joined.per_triangle.extend(c.per_triangle);
    }
    Ok(joined)
}

/// Triangles per block of [`signed_formula_parts`].
const BLOCK: usize = 64;

/// A block of triangles on their way through [`signed_formula_parts`]: the f64 kernel fills in
/// each triangle's inputs, geometry and edge values one at a time; then one loop without
/// branches forms every triangle's static bound, which the compiler turns into vector code
/// (several triangles per instruction). Field by field (a struct of arrays), so that the loop
/// reads each quantity of consecutive triangles from consecutive memory.
struct Block {
    x: [[[f64; BLOCK]; 2]; 3],
    w: [[f64; BLOCK]; 3],
    area: [f64; BLOCK],
    centre: [[f64; BLOCK]; 2],
    len2: [[f64; BLOCK]; 3],
    d_num: [[[f64; BLOCK]; 2]; 3],
    h_num: [[f64; BLOCK]; 3],
    /// The three edge values under the spec, in edge order.
    values: [[f64; BLOCK]; 3],
    /// The bounds and the triangles' parts.
    out: BlockBounds,
}

/// Lanes of the sums over a block ([`BlockBounds::sums`]).
const LANES: usize = 4;

/// A block's bounds summed, and the largest bound of a triangle's part.
struct BlockSums {
    bound: f64,
    largest_part: f64,
}

/// What the vector loop of a [`Block`] forms for each of its triangles.
#[derive(Clone, Copy)]
struct BlockBounds {
    /// The bound on the errors of the three edge values, or infinity for a triangle the filter
    /// leaves to the running bound (outside the guards, loose, or of computed zero area).
    bound: [f64; BLOCK],
    /// The triangle's part, as the visit's per-triangle parts add it: the three values summed
    /// in order, and `bound` plus that sum's rounding.
    part_value: [f64; BLOCK],
    part_bound: [f64; BLOCK],
}

impl BlockBounds {
    /// Over the block's first `n` slots: the bounds summed and the largest bound of a part.
    /// The sum runs in [`LANES`] lanes, so in vector code: its order does not matter to the
    /// proof (a sum of non-negative numbers, whose rounding [`SUM_SLACK`] covers in any order),
    /// and it is the same for any number of threads (blocks never straddle chunks).
    #[inline(always)]
    fn sums(&self, n: usize) -> BlockSums {
        let (mut sum, mut largest) = ([0.0; LANES], [0.0; LANES]);
        for first in (0..BLOCK).step_by(LANES) {
            for lane in 0..LANES {
                let i = first + lane;
                let (bound, part) = if i < n { (self.bound[i], self.part_bound[i]) } else { (0.0, 0.0) };
                sum[lane] += bound;
                largest[lane] = larger(largest[lane], part);
            }
        }
        BlockSums {
            bound: (sum[0] + sum[1]) + (sum[2] + sum[3]),
            largest_part: larger(larger(largest[0], largest[1]), larger(largest[2], largest[3])),
        }
    }
}

impl Block {
    fn new() -> Box<Block> {
        let z = [0.0; BLOCK];
        Box::new(Block {
            x: [[z; 2]; 3],
            w: [z; 3],
            area: z,
            centre: [z; 2],
            len2: [z; 3],
            d_num: [[z; 2]; 3],
            h_num: [z; 3],
            values: [z; 3],
            out: BlockBounds { bound: z, part_value: z, part_bound: z },
        })
    }

    /// Runs the kernel on `triangles` (at most [`BLOCK`]) and adds their values to `chunk`'s sum,
    /// in order, up to the first triangle the f64 kernel fails on (a computed zero area); then
    /// bounds them. Returns how many triangles' values it added.
    ///
    /// The values are added here, not after the bounds: the sum is a chain of dependent
    /// additions, which the kernel's own work hides (as in the bare kernel) and which would stall
    /// a loop of its own.
    fn fill(&mut self, topo: &Topology, labels: &Labels, spec: &EnergySpec, triangles: std::ops::Range<usize>, chunk: &mut BoundedSum) -> usize {
        // With `n ≤ BLOCK` known, the slots' indices need no bounds checks.
        let n = triangles.len().min(BLOCK);
        let mut summed = n;
        for i in 0..n {
            let t = triangles.start + i;
            let (x, w) = triangle_inputs::<f64, _>(topo, labels, TriangleId::new(t));
            for (v, p) in x.iter().enumerate() {
                self.x[v][0][i] = p[0];
                self.x[v][1][i] = p[1];
                self.w[v][i] = w[v];
            }
            match LocalTerms::new(&x, &w) {
                Ok(local) => {
                    let g = &local.geometry;
                    self.area[i] = g.doubled_signed_area;
                    self.centre[0][i] = g.circumcenter[0];
                    self.centre[1][i] = g.circumcenter[1];
                    for (k, e) in g.edges.iter().enumerate() {
                        self.len2[k][i] = e.len2;
                        self.d_num[k][0][i] = e.d_num[0];
                        self.d_num[k][1][i] = e.d_num[1];
                        self.h_num[k][i] = e.h_num;
                    }
                    let normalizer = spec.normalization.factor(&g.doubled_signed_area);
                    for (k, moments) in local.moments.iter().enumerate() {
                        self.values[k][i] = moments.edge_value(spec, normalizer.as_ref());
                    }
                    if i < summed {
                        for k in 0..3 {
                            chunk.add_value(self.values[k][i]);
                        }
                    }
                }
                // A zero area fails the guards (`a ≥ 2⁻³⁰ m²`, or `m ≥ 2⁻³²` for a point). The
                // running bound gives this triangle's values, so the sum waits for it.
                Err(_) => {
                    self.area[i] = 0.0;
                    summed = summed.min(i);
                }
            }
        }
        self.out = self.bounds(spec);
        summed
    }

    /// The block's triangles that the filter leaves to the running bound, in order: their
    /// bounds (their terms' bounds summed) and parts in `out`; and the values of the triangles
    /// from `summed` on, which [`Block::fill`] did not add to `chunk`. Rare, so out of the
    /// common path's way.
    #[cold]
    #[inline(never)]
    fn take_fallbacks(
        &mut self,
        topo: &Topology,
        labels: &Labels,
        spec: &EnergySpec,
        triangles: std::ops::Range<usize>,
        summed: usize,
        chunk: &mut BoundedSum,
    ) -> Result<(), EnergyError> {
        for (i, t) in triangles.enumerate() {
            if self.out.bound[i] < f64::INFINITY {
                if i >= summed {
                    for k in 0..3 {
                        chunk.add_value(self.values[k][i]);
                    }
                }
                continue;
            }
            let local: LocalTerms<Bounded<f64>> = super::assemble::Generic.terms(topo, labels, TriangleId::new(t))?;
            let (mut part, mut bound) = (BoundedSum::new(), 0.0);
            for (k, term) in local.edge_values(spec).into_iter().enumerate() {
                // The running bound's values are the f64 kernel's bits (an overflow's NaN may
                // differ in its sign or payload: any NaN bounds nothing either way).
                debug_assert!(i >= summed || self.values[k][i].to_bits() == term.value.to_bits() || (self.values[k][i].is_nan() && term.value.is_nan()));
                if i >= summed {
                    chunk.add_value(term.value);
                }
                bound += term.bound;
                part.add(term);
            }
            let part = part.total();
            (self.out.bound[i], self.out.part_value[i], self.out.part_bound[i]) = (bound, part.value, part.bound);
        }
        Ok(())
    }

    /// Every slot's bound (the slots past the block's triangles hold whatever an earlier block
    /// left there, and nobody reads their bounds): on x86-64 with AVX2, detected at run time, in
    /// four-lane vector code, else in the baseline's two lanes. The same operations in the same
    /// order either way, so the same bits (and no fused multiply-add: Rust never contracts
    /// `a * b + c`); a test checks it.
    fn bounds(&self, spec: &EnergySpec) -> BlockBounds {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: `bounds_avx2` needs only AVX2, which the CPU has (checked just above).
            return unsafe { self.bounds_avx2(spec) };
        }
        self.bounds_baseline(spec)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn bounds_avx2(&self, spec: &EnergySpec) -> BlockBounds {
        self.bounds_baseline(spec)
    }

    /// One loop per normalization, so that none branches inside; each over the whole block (a
    /// fixed trip count, no bounds checks).
    #[inline(always)]
    fn bounds_baseline(&self, spec: &EnergySpec) -> BlockBounds {
        let z = [0.0; BLOCK];
        let mut out = BlockBounds { bound: z, part_value: z, part_bound: z };
        match spec.normalization {
            Normalization::None => self.bound_each(spec.star, Normalization::None, &mut out),
            Normalization::Area => self.bound_each(spec.star, Normalization::Area, &mut out),
            Normalization::Area2 => self.bound_each(spec.star, Normalization::Area2, &mut out),
        }
        out
    }

    #[inline(always)]
    fn bound_each(&self, star: Star, normalization: Normalization, out: &mut BlockBounds) {
        // The star's coefficients as numbers, read before the loop: a `match` on the star inside
        // it kept the compiler from vectorizing it.
        let weights = star_weights(star);
        for i in 0..BLOCK {
            let (x, w, g) = self.triangle(i);
            let moments = MomentBounds::of(Scales::of(&x, &w, &g), &g);
            let bound = moments.triangle_bound(weights, normalization);
            let mut part = BoundedSum::new();
            for k in 0..3 {
                let value = self.values[k][i];
                part.add_value(value);
            }
            part.add_bound(bound);
            let part = part.total();
            out.bound[i] = if moments.accepted { bound } else { f64::INFINITY };
            (out.part_value[i], out.part_bound[i]) = (part.value, part.bound);
        }
    }

    /// Triangle `i`'s inputs and geometry, as the kernel computed them.
    #[inline(always)]
    fn triangle(&self, i: usize) -> ([[f64; 2]; 3], [f64; 3], TriangleGeometry<f64>) {
        let x = std::array::from_fn(|v| [self.x[v][0][i], self.x[v][1][i]]);
        let w = std::array::from_fn(|v| self.w[v][i]);
        let edges = std::array::from_fn(|k| crate::geometry::EdgeData {
            len2: self.len2[k][i],
            d_num: [self.d_num[k][0][i], self.d_num[k][1][i]],
            h_num: self.h_num[k][i],
        });
        (x, w, TriangleGeometry { doubled_signed_area: self.area[i], circumcenter: [self.centre[0][i], self.centre[1][i]], edges })
    }
}

/// What one chunk of [`signed_formula_parts`] contributes: its sum, each triangle's part when
/// kept, and its worst triangle (by mesh index) with that triangle's bound.
struct ChunkParts {
    total: Bounded<f64>,
    per_triangle: Vec<Bounded<f64>>,
    worst: Option<(usize, f64)>,
}

/// Bounded f64 terms added in order: the same value bits as `Bounded`'s own `+`, with the
/// additions' rounding bounded beside the value (each addition errs by at most `u` times the
/// partial sum it produces; sums do not underflow) instead of after it, which took the bound off
/// the sum's dependency chain.
pub(crate) struct BoundedSum {
    value: f64,
    /// `Σ` of the terms' bounds.
    bounds: f64,
    /// `Σ |partial sum|`.
    partials: f64,
}

/// The rounding of `bounds` and `partials` themselves: at most `3 CHUNK + 2` additions of
/// non-negative numbers, so a relative error under `2⁻³⁸`; inflating by `2⁻³⁰` covers it.
const SUM_SLACK: f64 = 1.0 + 1.0 / (1u64 << 30) as f64;
const _: () = assert!(3 * super::assemble::CHUNK < 1 << 14);

impl BoundedSum {
    /// A term's value alone (its bound is added with [`BoundedSum::add_bound`]).
    #[inline(always)]
    fn add_value(&mut self, value: f64) {
        self.value += value;
        self.partials += self.value.abs();
    }
    /// A bound on the errors of terms added by value.
    #[inline(always)]
    fn add_bound(&mut self, bound: f64) {
        self.bounds += bound;
    }
}

impl TermSum<Bounded<f64>> for BoundedSum {
    #[inline(always)]
    fn new() -> Self {
        // The sums of non-negative numbers start at −0, which the compiler can drop from the
        // first addition (`−0 + x` is `x` for every `x`); the value starts at +0, as `Scalar::zero`.
        BoundedSum { value: 0.0, bounds: -0.0, partials: -0.0 }
    }
    #[inline(always)]
    fn add(&mut self, term: Bounded<f64>) {
        self.add_value(term.value);
        self.add_bound(term.bound);
    }
    #[inline(always)]
    fn total(&self) -> Bounded<f64> {
        Bounded { value: self.value, bound: (self.bounds + U * self.partials) * SUM_SLACK }
    }
}

/// `max` and `min` as one instruction each: `f64::max` spends several more on NaN, which the
/// guards reject on their own (the finite-sum test), so nothing here depends on it.
#[inline(always)]
fn larger(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}
#[inline(always)]
fn smaller(a: f64, b: f64) -> f64 {
    if a < b { a } else { b }
}

/// The magnitudes of one triangle and the error bounds of its geometry ([proofs/static_filter.md](crate::docs::proofs::static_filter),
/// §2–§3). Every bound is on `|computed − exact|`, exact meaning the same expression evaluated
/// exactly on the same f64 inputs.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Scales {
    /// `|A|`, the computed doubled area, and the bound on its error.
    a: f64,
    eps_a: f64,
    /// The bounds on the `H_k`'s errors.
    eps_h: [f64; 3],
    /// Bounds on every `L²_k`'s and every `D`'s error.
    eps_l: f64,
    eps_d: f64,
    /// Upper bounds of `1/b_A` and of each edge's `1/b_L` (`b_A = a − ε_A`, `b_L = L̂²_k − ε_L`),
    /// which is all the bounds need of them ([`GUARDED_DIVISOR`]).
    inv_ba: f64,
    inv_bl: [f64; 3],
    /// Whether the triangle is inside the guards. Outside them the fields are computed all the
    /// same and mean nothing.
    inside: bool,
}

impl Scales {
    /// The scales of the triangle `x`, `w` whose geometry the kernel computed as `g`, and
    /// whether it is inside the guards that keep the proof's ranges (no overflow; every rounding
    /// term large enough to absorb underflow; the divisors' errors under `2⁻²⁰` of their values).
    ///
    /// Without a branch (the guards combine with `&`, not `&&`), so that a loop over a block of
    /// triangles compiles to vector code ([`signed_formula_parts`]).
    #[inline(always)]
    pub(crate) fn of(x: &[[f64; 2]; 3], w: &[f64; 3], g: &TriangleGeometry<f64>) -> Scales {
        // The kernel's own edge vectors from x_0 (the same subtractions, so the same bits).
        let e = [x[1][0] - x[0][0], x[1][1] - x[0][1], x[2][0] - x[0][0], x[2][1] - x[0][1]];
        let m = larger(larger(e[0].abs(), e[1].abs()), larger(e[2].abs(), e[3].abs()));
        let omega = larger(larger(w[0].abs(), w[1].abs()), w[2].abs());
        let a = g.doubled_signed_area.abs();
        let m2 = m * m;
        let [l0, l1, l2] = [g.edges[0].len2, g.edges[1].len2, g.edges[2].len2];
        let len2_min = smaller(smaller(l0, l1), l2);
        // The maxima pass over a NaN, so finiteness is checked on its own: a sum of the inputs
        // is finite only if each is (an overflowing sum only sends a finite triangle to the
        // running bound).
        let sum = x[0][0] + x[0][1] + x[1][0] + x[1][1] + x[2][0] + x[2][1] + w[0] + w[1] + w[2];
        let guards = sum.is_finite()
            & (m >= 2f64.powi(-32))
            & (m <= 2f64.powi(32))
            & (omega <= 2f64.powi(20) * m2)
            & (a >= 2f64.powi(-30) * m2)
            & (len2_min >= 2f64.powi(-27) * m2);
        let s = m2 + omega;
        let eps_a = 8.0 * U * m2;
        let eps_l = 48.0 * U * m2;
        // The divisions read only the kernel's `a` and `L̂²_k`, so they start at once instead of
        // waiting for `m` (one triangle's bound is a long chain of dependent operations, and its
        // length is what the vector loop's time follows).
        let inv_a = 1.0 / a;
        let inv_ba = inv_a * GUARDED_DIVISOR;
        let inv_bl = [l0, l1, l2].map(|l| GUARDED_DIVISOR / l);
        // The circumcenter from x_0, r = N / A (§3.5): N's error is of the order of S m, the
        // division's of the area's relative error. The kernel keeps only w(Δ) = fl(r + x_0), so
        // r's size is taken back from it, with the two roundings between.
        let c = g.circumcenter;
        let back = larger((c[0] - x[0][0]).abs(), (c[1] - x[0][1]).abs());
        // Computed with 4u where the exact majorant needs u and u/(1 − u): the two roundings of
        // this expression can take off 2u of it, and the slack covers them (§3.5, Lemma R).
        let r = back * (1.0 + 4.0 * U) + 4.0 * U * larger(c[0].abs(), c[1].abs());
        // |r| ≤ 2 S m / a always (§3.5); past twice that, the roundings of w(Δ) dominate (a small
        // triangle far from the origin) and the proof's ranges (§6) need r's natural size.
        let inside = guards & (r <= 4.0 * s * m * inv_a);
        let eps_r = (18.01 * U * m * s + r * eps_a) * inv_a + 2.0 * U * r;
        // s = r − rel_i (§3.6), and edge k's vector: ê₂ − ê₁ for k = 0, a copy of ±ê for k = 1, 2.
        let eps_s = eps_r + (2.0 * U * m + U * r);
        let maj_s = r + m + eps_r;
        // ε_H,k = 2(M_u ε_s + M_s ε_u + u M_u M_s) + u|Ĥ_k| (§3.7), with (M_u, ε_u) = (2m, 4um)
        // for k = 0 and (m, um) otherwise: 4c + 12d and 2c + 4d, where c = m ε_s and d = u m M_s.
        let (c, d) = (m * eps_s, U * m * maj_s);
        let shared = [4.0 * c + 12.0 * d, 2.0 * c + 4.0 * d];
        let eps_h = std::array::from_fn(|k| shared[(k != 0) as usize] + U * g.edges[k].h_num.abs());
        Scales { a, eps_a, eps_h, eps_l, eps_d: 56.0 * U * s, inv_ba, inv_bl, inside }
    }
}

/// Majorants and error bounds of one triangle's moments `Σ d³h` and `Σ d h³`, edge by edge
/// ([proofs/static_filter.md](crate::docs::proofs::static_filter), §4): from them [`MomentBounds::edge_bounds`] bounds the edge values
/// under any star and normalization.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MomentBounds {
    scales: Scales,
    /// Per edge, `(majorant, error bound)` of `d3h = H (D_ij³ + D_ji³) / (8 L⁴)`.
    d3h: [(f64, f64); 3],
    /// Per edge, `(majorant, error bound)` of `dh3 = H³ / L²`.
    dh3: [(f64, f64); 3],
    /// The same, summed over the edges: what a triangle's bound under a spec that counts every
    /// term needs (§5: the bound is linear in them).
    d3h_sum: (f64, f64),
    dh3_sum: (f64, f64),
    /// Whether the static bounds stand in for the running ones: the triangle is inside the
    /// guards and its bounds are not loose ([`LOOSE`]).
    accepted: bool,
}

impl MomentBounds {
    /// The moment bounds from the triangle's scales, without a branch (as [`Scales::of`]).
    #[inline(always)]
    fn of(scales: Scales, g: &TriangleGeometry<f64>) -> MomentBounds {
        let Scales { eps_h, eps_l, eps_d, inv_bl, .. } = scales;
        let mut d3h = [(0.0, 0.0); 3];
        let mut dh3 = [(0.0, 0.0); 3];
        // Compared over the whole triangle: an edge whose H is near 0 has a bound near its own
        // (tiny) size, and that costs nothing against the triangle's other terms.
        // From −0, as the sums of `BoundedSum`.
        let (mut d3h_sum, mut dh3_sum) = ((-0.0, -0.0), (-0.0, -0.0));
        for (k, edge) in g.edges.iter().enumerate() {
            let eps_h = eps_h[k];
            let inv_l = inv_bl[k];
            let rho_l = eps_l * inv_l;
            let m_d = larger(edge.d_num[0].abs(), edge.d_num[1].abs()) + eps_d;
            let m_h = edge.h_num.abs() + eps_h;
            // d3h = H (D_ij³ + D_ji³) / (8 L⁴): majorant M_H M_D³ / (4 b_L²), relative error
            // 2ρ_L + ρ_H + 3ρ_D + 6u (§4), written without dividing by M_H or M_D.
            // Factored to share `ρ_L + 3u` and save multiplications (the same bound up to its
            // own rounding, inside the proof's margin).
            let rho = rho_l + 3.0 * U;
            let half_d = 0.5 * m_d * inv_l;
            let p = half_d * half_d;
            let maj_d3h = p * m_h * m_d;
            let eps_d3h = p * (m_h * (2.0 * rho * m_d + 3.0 * eps_d) + m_d * eps_h);
            // dh3 = H³ / L²: majorant M_H³ / b_L, relative error ρ_L + 3ρ_H + 3u.
            let q = m_h * m_h * inv_l;
            let maj_dh3 = q * m_h;
            let eps_dh3 = q * (m_h * rho + 3.0 * eps_h);
            d3h_sum = (d3h_sum.0 + maj_d3h, d3h_sum.1 + eps_d3h);
            dh3_sum = (dh3_sum.0 + maj_dh3, dh3_sum.1 + eps_dh3);
            d3h[k] = (maj_d3h, eps_d3h);
            dh3[k] = (maj_dh3, eps_dh3);
        }
        let accepted = scales.inside & (d3h_sum.1 + dh3_sum.1 <= LOOSE * (d3h_sum.0 + dh3_sum.0));
        MomentBounds { scales, d3h, dh3, d3h_sum, dh3_sum, accepted }
    }

    /// The bounds of a triangle the filter takes, `None` for one it leaves to the running bound.
    #[inline(always)]
    fn accepted(x: &[[f64; 2]; 3], w: &[f64; 3], g: &TriangleGeometry<f64>) -> Option<MomentBounds> {
        let bounds = MomentBounds::of(Scales::of(x, w, g), g);
        bounds.accepted.then_some(bounds)
    }

    /// Bounds on the errors of this triangle's three edge values under `spec`: the star's
    /// combination `(c_p d3h + c_q dh3) / 12`, times the normalizer (§5), doubled ([`SAFETY`]).
    #[inline(always)]
    fn edge_bounds(&self, spec: &EnergySpec) -> [f64; 3] {
        let normalizer = self.normalizer(spec.normalization);
        let weights = star_weights(spec.star);
        std::array::from_fn(|k| star_bound(weights, self.d3h[k], self.dh3[k], normalizer))
    }

    /// A bound on the error of the sum of this triangle's three edge values under `spec`: the
    /// edges' bounds of [`MomentBounds::edge_bounds`] summed, formed once from the edges' summed
    /// moment bounds (§5: every step is linear in them, with non-negative coefficients).
    #[inline(always)]
    fn triangle_bound(&self, weights: (f64, f64), normalization: Normalization) -> f64 {
        star_bound(weights, self.d3h_sum, self.dh3_sum, self.normalizer(normalization))
    }

    /// The normalizer's (majorant, error bound), if `normalization` has one (§5).
    #[inline(always)]
    fn normalizer(&self, normalization: Normalization) -> Option<(f64, f64)> {
        let Scales { a, eps_a, inv_ba, .. } = self.scales;
        match normalization {
            Normalization::None => None,
            Normalization::Area => {
                let maj_n = 2.0 * inv_ba;
                Some((maj_n, maj_n * (eps_a * inv_ba + U)))
            }
            Normalization::Area2 => {
                let m_a = a + eps_a;
                let eps_a2 = 2.0 * m_a * eps_a + U * m_a * m_a;
                // `1/(1 − 2u) < 1 + 4u`, and a product where a division was.
                let inv_ba2 = inv_ba * inv_ba * (1.0 + 4.0 * U);
                let maj_n = 4.0 * inv_ba2;
                Some((maj_n, maj_n * (eps_a2 * inv_ba2 + U)))
            }
        }
    }
}

/// `1 + 2⁻¹⁹`: inside the guards, `ε_A ≤ 2⁻²⁰ a` and `ε_L ≤ 2⁻²⁰ L̂²_k`, so
/// `fl(fl(1/a)·(1 + 2⁻¹⁹)) ≥ 1/(a − ε_A) = 1/b_A` and likewise `fl((1 + 2⁻¹⁹)/L̂²_k) ≥ 1/b_L`:
/// the bounds need only these upper bounds of the reciprocals, and dividing by the kernel's own
/// `a` and `L̂²_k` starts each division as soon as they are loaded.
const GUARDED_DIVISOR: f64 = 1.0 + 1.0 / (1u64 << 19) as f64;

/// The star's `(c_p, c_q)` (`Star::twelfths`) times `SAFETY / 12`: [`star_bound`]'s weights,
/// with the division by 12 and the doubling folded in (their roundings are the bound's own
/// arithmetic, inside the proof's margin), which takes two operations off each bound's chain.
#[inline(always)]
fn star_weights(star: Star) -> (f64, f64) {
    let (cp, cq) = star.twelfths();
    (cp as f64 * (SAFETY / 12.0), cq as f64 * (SAFETY / 12.0))
}

/// The bound on `(c_p d3h + c_q dh3) / 12` times the normalizer, doubled ([`SAFETY`]), from the
/// star's weights ([`star_weights`]) and the `(majorant, error bound)` of `d3h` and of `dh3`
/// (§5). `M_T` and `ε_T` come out doubled, and `ε_V` is linear in them, so it does too.
#[inline(always)]
fn star_bound((wp, wq): (f64, f64), d3h: (f64, f64), dh3: (f64, f64), normalizer: Option<(f64, f64)>) -> f64 {
    let maj_t = wp * d3h.0 + wq * dh3.0;
    let eps_t = (wp * d3h.1 + wq * dh3.1) + 3.0 * U * maj_t;
    match normalizer {
        None => eps_t,
        Some((maj_n, eps_n)) => maj_t * eps_n + maj_n * eps_t + U * maj_t * maj_n,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::energy::{BoundaryPolicy, Family, Star};
    use crate::scalar::{Exact, Scalar};
    use rand::rngs::ChaCha8Rng;
    use rand::{RngExt, SeedableRng};

    /// Every star under every normalization (the family and boundary policy do not change an
    /// edge value, only its sign).
    fn specs() -> Vec<EnergySpec> {
        let mut out = Vec::new();
        for star in Star::ALL {
            for n in Normalization::ALL {
                out.push(EnergySpec { star, family: Family::Formula, boundary: BoundaryPolicy::Signed, normalization: n });
            }
        }
        out
    }

    /// Triangles of every kind the guards are meant for and a few beyond: random shapes,
    /// near-caps and near-needles, scaled by powers of two from 2⁻²⁰ to 2²⁰, moved far from the
    /// origin, with weights from zero to far beyond `m²` and offset by a common constant.
    fn triangles(seed: u64, n: usize) -> Vec<([[f64; 2]; 3], [f64; 3])> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|i| {
                let scale = 2f64.powi(rng.random_range(-20..=20));
                let offset = [rng.random_range(-1.0..1.0) * 2f64.powi(rng.random_range(0..30)) * scale, rng.random_range(-1.0..1.0) * scale];
                let mut p: [[f64; 2]; 3] = std::array::from_fn(|_| [rng.random_range(0.0..1.0), rng.random_range(0.0..1.0)]);
                match i % 4 {
                    // A cap: the third vertex close to the middle of the first edge.
                    1 => p[2] = [(p[0][0] + p[1][0]) / 2.0 + rng.random_range(-1e-4..1e-4), (p[0][1] + p[1][1]) / 2.0 + rng.random_range(-1e-4..1e-4)],
                    // A needle: the second vertex close to the first.
                    2 => p[1] = [p[0][0] + rng.random_range(-1e-3..1e-3), p[0][1] + rng.random_range(-1e-3..1e-3)],
                    _ => {}
                }
                let x = p.map(|q| [q[0] * scale + offset[0], q[1] * scale + offset[1]]);
                let wscale = scale * scale * 2f64.powi(rng.random_range(-10..=12));
                let common = if i % 3 == 0 { rng.random_range(-1.0..1.0) * wscale * 64.0 } else { 0.0 };
                let w = std::array::from_fn(|_| if i % 5 == 0 { 0.0 } else { rng.random_range(-1.0..1.0) * wscale + common });
                (x, w)
            })
            .collect()
    }

    fn exact_error(computed: f64, exact: &Exact) -> f64 {
        // Rounded up: the comparison below must not be decided by this conversion.
        let e = (Exact::from_f64(computed) - exact.clone()).abs_value().to_f64();
        e * (1.0 + f64::EPSILON) + f64::from_bits(1)
    }

    /// The proof's bounds, without the code's doubling, hold for `H_k` and for every edge value
    /// against the exact kernel on the same inputs; and the filter accepts most triangles.
    #[test]
    fn the_static_bounds_hold_against_the_exact_kernel() {
        let (mut accepted, mut worst) = (0, 0f64);
        let all = triangles(7, 3000);
        for (x, w) in &all {
            let Ok(local) = LocalTerms::new(x, w) else { continue };
            let Some(bounds) = MomentBounds::accepted(x, w, &local.geometry) else { continue };
            accepted += 1;
            let exact = LocalTerms::new(&x.map(|p| p.map(Exact::from_f64)), &w.map(Exact::from_f64)).unwrap();
            for k in 0..3 {
                let err = exact_error(*local.h_num(k), exact.h_num(k));
                let bound = bounds.scales.eps_h[k];
                assert!(err <= bound, "{x:?} {w:?}: H_{k} errs by {err:e} > {bound:e}");
                worst = worst.max(err / bound);
            }
            for spec in specs() {
                let bounds = bounds.edge_bounds(&spec);
                let (values, exact_values) = (local.edge_values(&spec), exact.edge_values(&spec));
                for k in 0..3 {
                    let bound = bounds[k] / SAFETY;
                    let err = exact_error(values[k], &exact_values[k]);
                    assert!(err <= bound, "{x:?} {w:?} {spec}: edge {k} errs by {err:e} > {bound:e}");
                    worst = worst.max(err / bound);
                }
            }
        }
        // A third of the draws are beyond the guards on purpose (scales, weights, needles).
        assert!(accepted * 3 > all.len(), "the filter took {accepted} of {} triangles", all.len());
        eprintln!("static filter: {accepted} of {} triangles accepted; the largest error was {worst:.2e} of its bound", all.len());
    }

    /// Triangles inside the guards but near their edges (κ = m²/a up to 2³⁰, ℓ down to
    /// 2⁻²⁷ m², ω up to 2²⁰ m²), where [`LOOSE`] sends them to the running bound: the guards,
    /// not LOOSE, are what the proof assumes, so its bounds must hold there too.
    #[test]
    fn the_bounds_hold_at_the_guards_where_loose_rejects() {
        let mut rng = ChaCha8Rng::seed_from_u64(30);
        let (mut near, mut loose, mut kinds) = (0, 0, [0usize; 3]);
        for i in 0..600 {
            let kind = i % 3;
            // Just inside each guard, by a random factor in [1, 2): κ ∈ (2²⁹, 2³⁰], ℓ ∈ [2⁻²⁷, 2⁻²⁶) m²,
            // ω ∈ (2¹⁹, 2²⁰] m² (with an ordinary shape).
            let f = rng.random_range(1.0..2.0);
            let (p, wf) = match kind {
                0 => ([[0.0, 0.0], [1.0, 0.0], [rng.random_range(0.1..0.9), f * 2f64.powi(-30)]], 0.0),
                1 => {
                    let s = (f * 2f64.powi(-27)).sqrt();
                    ([[0.0, 0.0], [1.0, 0.0], [1.0 + s * rng.random_range(-0.5..0.5), s]], 0.0)
                }
                _ => ([[0.0, 0.0], [1.0, 0.0], [rng.random_range(0.2..0.8), rng.random_range(0.3..1.0)]], 2f64.powi(20) / f),
            };
            let scale = 2f64.powi(rng.random_range(-12..=12));
            let offset = [rng.random_range(-4.0..4.0) * scale, rng.random_range(-4.0..4.0) * scale];
            let x = p.map(|q| [q[0] * scale + offset[0], q[1] * scale + offset[1]]);
            let w: [f64; 3] = std::array::from_fn(|k| if k == 0 || wf == 0.0 { rng.random_range(-0.5..0.5) * scale * scale } else { rng.random_range(-1.0..1.0) * wf * scale * scale });
            let Ok(local) = LocalTerms::new(&x, &w) else { continue };
            let scales = Scales::of(&x, &w, &local.geometry);
            if !scales.inside {
                continue;
            }
            near += 1;
            kinds[kind] += 1;
            let bounds = MomentBounds::of(scales, &local.geometry);
            loose += !bounds.accepted as usize;
            let exact = LocalTerms::new(&x.map(|p| p.map(Exact::from_f64)), &w.map(Exact::from_f64)).unwrap();
            for k in 0..3 {
                let err = exact_error(*local.h_num(k), exact.h_num(k));
                assert!(err <= scales.eps_h[k], "{x:?} {w:?}: H_{k} errs by {err:e} > {:e}", scales.eps_h[k]);
            }
            for spec in specs() {
                let b = bounds.edge_bounds(&spec);
                let (values, exact_values) = (local.edge_values(&spec), exact.edge_values(&spec));
                for k in 0..3 {
                    let err = exact_error(values[k], &exact_values[k]);
                    assert!(err <= b[k] / SAFETY, "{x:?} {w:?} {spec}: edge {k} errs by {err:e} > {:e}", b[k] / SAFETY);
                }
            }
        }
        eprintln!("at the guards: {near} triangles inside ({kinds:?} by κ, ℓ, ω), {loose} of them rejected by LOOSE");
        // Most of them are inside (the factor f keeps them there up to rounding), and LOOSE takes
        // the κ and ℓ ones to the running bound: the guards do not decide on their own.
        assert!(kinds.iter().all(|&k| k >= 150), "{kinds:?}");
        assert!(loose >= kinds[0] + kinds[1], "LOOSE rejected {loose} of {near}");
    }

    #[test]
    fn triangles_outside_the_guards_take_the_running_bound() {
        let inside = |x: &[[f64; 2]; 3], w: &[f64; 3]| Scales::of(x, w, &triangle_geometry(x, w).unwrap()).inside;
        let ok = [[0.0, 0.0], [1.0, 0.0], [0.3, 0.8]];
        assert!(inside(&ok, &[0.0; 3]));
        // A needle past m²/a = 2³⁰, weights past 2²⁰ m², a triangle 2⁻⁴⁰ across, a NaN.
        assert!(!inside(&[[0.0, 0.0], [1.0, 0.0], [0.5, 1e-10]], &[0.0; 3]));
        assert!(!inside(&ok, &[0.0, 0.0, 1e7]));
        assert!(!inside(&ok.map(|p| p.map(|c| c * 2f64.powi(-40))), &[0.0; 3]));
        assert!(!inside(&ok, &[0.0, f64::NAN, 0.0]));
    }

    /// On an ordinary mesh the filter takes every triangle, changes no value bit, and its total
    /// bound is within a small factor of the running bound's.
    #[test]
    fn an_ordinary_mesh_is_filtered_throughout_with_a_useful_bound() {
        let mesh = crate::testmeshes::jittered_grid(3, 20, 20, 0.25, 0.01);
        let (topo, labels) = (&mesh.topology, &mesh.labels);
        let running = (0..mesh.n_triangles())
            .filter(|&t| matches!(StaticFilter.terms(topo, labels, TriangleId::new(t)).unwrap(), FilteredTerms::Running(_)))
            .count();
        assert_eq!(running, 0, "{running} triangles fell back");
        for spec in specs() {
            let (fast, _) = super::super::breakdown::triangle_parts(&StaticFilter, topo, labels, &spec, false).unwrap();
            let (slow, _) = super::super::breakdown::triangle_parts(&super::super::assemble::Generic, topo, labels, &spec, false).unwrap();
            let slow: Bounded<f64> = slow;
            assert_eq!(fast.value.to_bits(), slow.value.to_bits(), "{spec}: the filter changed the value");
            eprintln!("{spec}: static {:.2e} running {:.2e} ratio {:.1}", fast.bound / fast.value.abs(), slow.bound / slow.value.abs(), fast.bound / slow.bound);
            // Measured 2.6-3.3 times on this mesh: 8 leaves room without hiding a regression.
            assert!(fast.bound <= 8.0 * slow.bound && fast.bound / fast.value.abs() < 1e-11, "{spec}: static {:e} against running {:e}", fast.bound, slow.bound);
        }
    }

    /// The signed formula's own pass gives the visit's values, bit for bit, and its bound (the
    /// edges' bounds summed per triangle instead of per term: the same up to the bound's own
    /// rounding); per-triangle parts and the worst triangle do not depend on whether the parts
    /// are kept or on the threads. The meshes include triangles beyond the guards, so the
    /// running-bound branch is taken too.
    #[test]
    fn the_signed_formula_pass_matches_the_visit() {
        let thin = crate::testmeshes::thin_mesh(5, crate::testmeshes::Thin::Needle, 1e-10, 0.0).unwrap();
        let meshes = [crate::testmeshes::jittered_grid(4, 90, 50, 0.25, 0.01), thin];
        let mut fallbacks = 0;
        for mesh in &meshes {
            let (topo, labels) = (&mesh.topology, &mesh.labels);
            fallbacks += (0..mesh.n_triangles())
                .filter(|&t| matches!(StaticFilter.terms(topo, labels, TriangleId::new(t)), Ok(FilteredTerms::Running(_))))
                .count();
            for spec in specs() {
                let (total, per_triangle) = super::super::breakdown::triangle_parts(&StaticFilter, topo, labels, &spec, false).unwrap();
                let kept = signed_formula_parts(topo, labels, &spec, true, true).unwrap();
                let lean = signed_formula_parts(topo, labels, &spec, false, false).unwrap();
                assert_eq!(kept.total.value.to_bits(), total.value.to_bits(), "{spec}: the value changed");
                assert_eq!(lean.total, kept.total, "{spec}: keeping the parts or the threads changed the total");
                assert!(lean.per_triangle.is_empty());
                assert_eq!(lean.worst_triangle, kept.worst_triangle, "{spec}");
                assert_eq!(kept.worst_triangle, BoundedParts::of((kept.total.clone(), kept.per_triangle.clone())).worst_triangle);
                let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.max(b);
                assert!(close(kept.total.bound, total.bound), "{spec}: bound {:e} against the visit's {:e}", kept.total.bound, total.bound);
                for (t, (k, v)) in kept.per_triangle.iter().zip(&per_triangle).enumerate() {
                    assert_eq!(k.value.to_bits(), v.value.to_bits(), "{spec}: triangle {t}");
                    assert!(close(k.bound, v.bound), "{spec}: triangle {t}: bound {:e} against {:e}", k.bound, v.bound);
                }
            }
        }
        assert!(fallbacks > 0, "no triangle took the running bound");
    }

    /// The block's bounds in AVX2 code are the baseline's, bit for bit (where the CPU has AVX2).
    #[test]
    fn vector_widths_give_the_same_bound_bits() {
        let mesh = crate::testmeshes::jittered_grid(6, 12, 12, 0.25, 0.01);
        let mut block = Block::new();
        block.fill(&mesh.topology, &mesh.labels, &specs()[0], 0..BLOCK, &mut BoundedSum::new());
        let bits = |b: BlockBounds| [b.bound, b.part_value, b.part_bound].map(|a| a.map(f64::to_bits));
        for spec in specs() {
            let baseline = block.bounds_baseline(&spec);
            assert!(baseline.bound.iter().all(|b| b.is_finite() && *b > 0.0), "{spec}: a triangle fell back");
            assert_eq!(bits(block.bounds(&spec)), bits(baseline), "{spec}");
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU has AVX2.
                assert_eq!(bits(unsafe { block.bounds_avx2(&spec) }), bits(baseline), "{spec}");
            }
        }
    }
}
