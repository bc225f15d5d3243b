//! Choosing the number type at run time, and the precision ladder (`auto`).

use super::assemble::{EnergyError, Generic};
use super::bounded::{Bounded, BoundedParts, Rounding};
use super::breakdown::triangle_parts;
use super::spec::EnergySpec;
use crate::mesh::LabeledMesh;
use crate::scalar::{Exact, Mpfr, Scalar};
use std::fmt;
use std::str::FromStr;

/// The MPFR precisions available at run time (the precision is a type parameter, so each one is
/// compiled in). A request between two of them is rounded up.
pub const MPFR_BITS: [u32; 9] = [64, 128, 192, 256, 384, 512, 1024, 2048, 4096];

/// The number type an evaluation runs in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Precision {
    /// IEEE double, with the static filter's bound (the running bound where it does not apply).
    F64,
    /// MPFR with this many bits (64..=4096), with the running bound.
    Mpfr(u32),
    /// Exact rationals: no error but the final rounding to f64.
    Exact,
    /// f64, escalating to MPFR-256 and then exact until the rigorous relative error bound is
    /// within [`AUTO_TARGET`].
    Auto,
}

/// The relative accuracy `auto` guarantees (by a rigorous bound; exact, its last rung, always
/// meets it).
pub const AUTO_TARGET: f64 = 1e-12;

impl FromStr for Precision {
    type Err = crate::Failure;
    fn from_str(s: &str) -> Result<Self, crate::Failure> {
        match s {
            "f64" => Ok(Precision::F64),
            "exact" => Ok(Precision::Exact),
            "auto" => Ok(Precision::Auto),
            _ => {
                let bits = s.strip_prefix("mpfr:").ok_or_else(|| {
                    format!("unknown precision {s:?}: expected f64, mpfr:BITS, exact or auto")
                })?;
                let bits: u32 = bits
                    .parse()
                    .map_err(|_| format!("mpfr:{bits}: BITS must be a positive integer"))?;
                let (min, max) = (MPFR_BITS[0], MPFR_BITS[MPFR_BITS.len() - 1]);
                if bits < min {
                    // Never silently wider than asked: below 64 bits MPFR would be no better
                    // than f64's 53, so the request is a mistake, not a precision.
                    return Err(crate::Failure(format!("mpfr:{bits}: at least {min} bits (use f64 for 53)")));
                }
                MPFR_BITS
                    .iter()
                    .find(|&&b| b >= bits)
                    .map(|&b| Precision::Mpfr(b))
                    .ok_or_else(|| crate::Failure(format!("mpfr:{bits}: at most {max} bits are supported")))
            }
        }
    }
}

impl fmt::Display for Precision {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Precision::F64 => write!(f, "f64"),
            Precision::Mpfr(b) => write!(f, "mpfr:{b}"),
            Precision::Exact => write!(f, "exact"),
            Precision::Auto => write!(f, "auto"),
        }
    }
}

/// An energy evaluated at a run-time precision, reduced to what reports need, with a rigorous
/// bound on the error of what is printed.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Evaluated {
    /// The value, rounded to f64 (correctly rounded from the rational when exact).
    pub value: f64,
    /// `"p/q"`, when evaluated exactly.
    pub exact: Option<String>,
    /// The exact value in decimal, 17 significant digits (within `1e-16` of it, relative), when
    /// evaluated exactly: it stays readable where `value` cannot hold it (an energy beyond f64's
    /// range is `value` = ±∞, printed as `null` in JSON; one below it is subnormal or 0).
    pub decimal: Option<String>,
    /// The precision actually used (for `auto`, the rung it stopped at).
    pub precision: String,
    /// A bound on `|value − E|`, `E` the exact energy of the input as read, plus the final
    /// rounding to f64: at `f64`, the tighter of the static filter's bound
    /// ([proofs/static_filter.md](crate::docs::proofs::static_filter), with the running bound of
    /// [`Bounded`] on the triangles the filter does not take) and the running bound, the latter
    /// computed on meshes of up to 16,384 triangles and where the static bound is above 1e-11
    /// relative (from 20,000 triangles up the two were measured within 1.3× of each other); at
    /// MPFR and at `auto`'s rungs, the running bound throughout. Infinite where the evaluation could not bound
    /// its error (overflow, a divisor or sign it cannot resolve).
    pub error_bound: f64,
    /// `error_bound / |value|` (0 when the bound is 0; infinite when only the value is 0).
    pub relative_error_bound: f64,
    /// The same as `relative_error_bound` (the name older scripts read).
    pub relative_error_estimate: f64,
    /// The f64 running bound, relative, in units of ε: how many digits f64 loses on this input
    /// at most (infinite where f64 cannot vouch for any). An `f64` run reports its own bound here
    /// (the static one where it kept that, at most 1.3× the running one where measured). Being a
    /// worst case over every rounding, it is far above the error f64 actually makes: 34–400×
    /// on ordinary meshes of 200 to 10⁶ triangles (`examples/bound_tightness.rs`), since the
    /// real per-operation errors partly cancel.
    pub condition: f64,
    /// The triangle whose contribution carries the largest error bound at the precision used.
    pub worst_triangle: Option<usize>,
    /// Each triangle's part, rounded to f64; empty when evaluated for [`Parts::Total`].
    #[serde(skip)]
    pub per_triangle: Vec<f64>,
    /// A bound on each per-triangle value's error, as `error_bound` is for the total.
    #[serde(skip)]
    pub per_triangle_bound: Vec<f64>,
}

/// The relative error bound a command needs before it prints a value computed at a precision
/// the user chose (f64 or MPFR): at least six correct significant digits. Above it the command
/// refuses with [`Unvouched`] (the CLI's exit code 3); `auto` escalates instead.
pub const VOUCH_TARGET: f64 = 1e-6;

/// `x` in scientific notation with `digits` digits after the point, rounded **up**: a bound
/// printed short must still bound (`format!("{:.1e}")` rounds to nearest, which can print a
/// bound smaller than the one computed).
pub fn rounded_up(x: f64, digits: usize) -> String {
    let mut s = format!("{x:.digits$e}");
    if !x.is_finite() || x <= 0.0 {
        return s;
    }
    // Each bump adds one unit of the last printed digit; the parse is exact enough to compare
    // (it is correctly rounded, and the comparison is against the f64 `x` itself).
    while s.parse::<f64>().is_ok_and(|p| p < x) {
        let (mantissa, exponent) = s.split_once('e').expect("scientific notation");
        let (m, e): (f64, i32) = (mantissa.parse().expect("mantissa"), exponent.parse().expect("exponent"));
        let bumped = (m + 10f64.powi(-(digits as i32))) * 10f64.powi(e);
        s = format!("{bumped:.digits$e}");
    }
    s
}

/// A value the evaluation cannot vouch for at the precision asked.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "{spec} at {precision}: the error bound {} is {} of the value {value:e} \
     (at most {target:.0e} is vouched for){worst}; {advice}",
    rounded_up(*.bound, 1),
    rounded_up(*.relative, 1)
)]
pub struct Unvouched {
    /// The energy, as its name prints.
    pub spec: String,
    /// The precision that could not vouch.
    pub precision: String,
    /// The value it computed.
    pub value: f64,
    /// Its absolute error bound.
    pub bound: f64,
    /// Its relative error bound.
    pub relative: f64,
    /// The relative bound a vouched value needs.
    pub target: f64,
    /// ", worst triangle N (vertices a b c)" or empty.
    pub worst: String,
    /// What to do: a higher precision, or (when the exact value itself is below f64's range or
    /// above it) rescaling the mesh.
    pub advice: String,
}

impl Evaluated {
    /// Whether the relative bound is within `target`.
    pub fn is_vouched(&self, target: f64) -> bool {
        self.relative_error_bound <= target
    }
    /// Whether the exact value is known (exact mode, or `auto` on its last rung).
    pub fn is_exact(&self) -> bool {
        self.exact.is_some()
    }
    /// `Ok` when the value is vouched for at [`VOUCH_TARGET`], else the reason, naming the
    /// worst triangle and its vertices.
    ///
    /// An exact evaluation always vouches: it prints the exact value (`exact`, `decimal`), and
    /// `value` with the true distance of its rounding (which is not small, relative, only where
    /// the value underflows f64; where it overflows, `value` is infinite and bounds nothing).
    pub fn vouch(&self, mesh: &LabeledMesh, spec: &EnergySpec) -> Result<(), Unvouched> {
        if self.is_vouched(VOUCH_TARGET) || self.is_exact() {
            return Ok(());
        }
        let worst = self.worst_triangle.map_or(String::new(), |t| {
            let v = mesh.topology.triangle(crate::mesh::TriangleId::new(t)).map(|v| v.index());
            format!(", worst triangle {t} (vertices {} {} {})", v[0], v[1], v[2])
        });
        Err(Unvouched {
            spec: spec.to_string(),
            precision: self.precision.clone(),
            value: self.value,
            bound: self.error_bound,
            relative: self.relative_error_bound,
            target: VOUCH_TARGET,
            worst,
            advice: "rerun with --precision auto or exact".into(),
        })
    }
}

fn relative(bound: f64, value: f64) -> f64 {
    if bound == 0.0 {
        0.0
    } else {
        bound / value.abs()
    }
}

fn worst(bounds: &[f64]) -> Option<usize> {
    // NaN never occurs (bounds are non-negative or +inf); the first maximum wins.
    bounds
        .iter()
        .enumerate()
        .fold(None, |best: Option<(usize, f64)>, (t, &b)| match best {
            Some((_, m)) if m >= b => best,
            _ => Some((t, b)),
        })
        .map(|(t, _)| t)
}

/// The report of a run from its total and per-triangle parts: their f64 values and error bounds
/// (`bound`), the worst triangle, and the exact value when there is one.
fn report<S: Scalar>(
    total: &S,
    per_triangle: &[S],
    bound: impl Fn(&S) -> f64,
    worst_triangle: Option<usize>,
    precision: String,
    exact: Option<String>,
) -> Evaluated {
    let value = total.to_f64();
    let error_bound = bound(total);
    let per_triangle_bound: Vec<f64> = per_triangle.iter().map(&bound).collect();
    let rel = relative(error_bound, value);
    Evaluated {
        value,
        exact,
        decimal: None,
        precision,
        error_bound,
        relative_error_bound: rel,
        relative_error_estimate: rel,
        condition: f64::NAN,
        worst_triangle,
        per_triangle: per_triangle.iter().map(Scalar::to_f64).collect(),
        per_triangle_bound,
    }
}

/// The report of a bounded run.
fn reduce<S: Rounding>(parts: BoundedParts<S>, precision: String) -> Evaluated {
    report(&parts.total, &parts.per_triangle, Bounded::f64_error_bound, parts.worst_triangle, precision, None)
}

impl super::bounded::Vouching for Exact {
    const EXACT: bool = true;
    fn vouched_f64(&self) -> (f64, f64) {
        (self.to_f64(), rounding_gap(self))
    }
    fn as_exact_f64(&self) -> Option<f64> {
        let f = self.to_f64();
        (f.is_finite() && Exact::from_f64(f) == *self).then_some(f)
    }
}

/// `|fl(q) − q|` for the correctly rounded `fl(q)`, rounded up.
fn rounding_gap(q: &Exact) -> f64 {
    let f = q.to_f64();
    if !f.is_finite() {
        return f64::INFINITY;
    }
    let gap = Exact::from_f64(f) - q.clone();
    // Compared exactly: a gap below f64's range (a value that underflows) rounds to 0 but is not
    // 0, and its bound is then the smallest subnormal, never 0.
    if gap == Exact::zero() {
        0.0
    } else {
        gap.abs_value().to_f64() * (1.0 + f64::EPSILON) + f64::from_bits(1)
    }
}

// The parts a report needs are computed on rayon's pool (the chunked reduction gives the same
// bits on any number of threads).
fn exact(mesh: &LabeledMesh, spec: &EnergySpec) -> Result<Evaluated, EnergyError> {
    let (total, per_triangle) = triangle_parts::<Exact, _, _>(&Generic, &mesh.topology, &mesh.labels, spec, true)?;
    let gaps: Vec<f64> = per_triangle.iter().map(rounding_gap).collect();
    let fraction = total.to_fraction_string();
    let decimal = rug::Float::with_val(256, total.as_rational()).to_string_radix(10, Some(17));
    let e = report(&total, &per_triangle, rounding_gap, worst(&gaps), "exact".into(), Some(fraction));
    Ok(Evaluated { decimal: Some(decimal), ..e })
}

/// A computation to run in the number type of a [`Precision`] chosen at run time: implement
/// `run` once, generically, and [`Precision::dispatch`] picks the type.
pub trait AtPrecision {
    /// What the computation returns.
    type Output;
    /// The computation in the scalar `S`.
    fn run<S: Scalar>(self) -> Self::Output;
}

/// A computation that needs a floating type whose rounding [`Bounded`] can bound (f64 or MPFR):
/// [`Precision::dispatch_float`] picks it.
pub trait AtFloatPrecision {
    /// What the computation returns.
    type Output;
    /// The computation in the floating type `S`.
    fn run<S: Rounding>(self) -> Self::Output;
}

/// Any job is a float job too: the one table of compiled-in precisions serves both dispatches.
struct AsFloat<J>(J);

impl<J: AtPrecision> AtFloatPrecision for AsFloat<J> {
    type Output = J::Output;
    fn run<S: Rounding>(self) -> J::Output {
        self.0.run::<S>()
    }
}

impl Precision {
    /// Runs `job` in this precision's number type. An MPFR request between two compiled-in
    /// precisions ([`MPFR_BITS`]) is rounded up; `auto` runs in MPFR-256 (a job of many
    /// evaluations cannot escalate each one separately).
    pub fn dispatch<J: AtPrecision>(self, job: J) -> J::Output {
        match self {
            Precision::Exact => job.run::<Exact>(),
            Precision::Auto => job.run::<Mpfr<256>>(),
            Precision::F64 | Precision::Mpfr(_) => self.dispatch_float(AsFloat(job)),
        }
    }

    /// Runs `job` in f64 or the MPFR type of this precision (`exact` and `auto` run in
    /// MPFR-256 here; callers that need the rational path take it themselves).
    pub fn dispatch_float<J: AtFloatPrecision>(self, job: J) -> J::Output {
        match self {
            Precision::F64 => job.run::<f64>(),
            Precision::Exact | Precision::Auto => job.run::<Mpfr<256>>(),
            Precision::Mpfr(bits) => match bits {
                0..=64 => job.run::<Mpfr<64>>(),
                65..=128 => job.run::<Mpfr<128>>(),
                129..=192 => job.run::<Mpfr<192>>(),
                193..=256 => job.run::<Mpfr<256>>(),
                257..=384 => job.run::<Mpfr<384>>(),
                385..=512 => job.run::<Mpfr<512>>(),
                513..=1024 => job.run::<Mpfr<1024>>(),
                1025..=2048 => job.run::<Mpfr<2048>>(),
                _ => job.run::<Mpfr<4096>>(),
            },
        }
    }
}

/// How tight a bounded run's bound must be.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Bound {
    /// The type's cheapest rigorous bound: for f64 the static filter (a few times looser than
    /// the running bound, at well under half its cost), enough to vouch at [`VOUCH_TARGET`].
    Fast,
    /// The running bound of every operation (`auto`'s rung, whose target is [`AUTO_TARGET`]).
    Tight,
}

/// One bounded run at a floating precision.
struct BoundedRun<'a> {
    mesh: &'a LabeledMesh,
    spec: &'a EnergySpec,
    name: String,
    bound: Bound,
    parts: Parts,
}

impl AtFloatPrecision for BoundedRun<'_> {
    type Output = Result<Evaluated, EnergyError>;
    fn run<S: Rounding>(self) -> Self::Output {
        let parts = match self.bound {
            Bound::Fast => S::bounded_parts(self.mesh, self.spec, self.parts == Parts::PerTriangle),
            Bound::Tight => triangle_parts(&Generic, &self.mesh.topology, &self.mesh.labels, self.spec, true).map(BoundedParts::of),
        };
        match parts {
            Ok(b) => Ok(reduce(b, self.name).with_parts(self.parts)),
            // A computed zero area may be rounding: only the exact orientation makes it an error.
            Err(EnergyError::ZeroArea { triangle }) if !exactly_degenerate(self.mesh, triangle) => {
                Ok(unbounded(self.mesh, self.name, triangle).with_parts(self.parts))
            }
            Err(e) => Err(e),
        }
    }
}

fn exactly_degenerate(mesh: &LabeledMesh, t: usize) -> bool {
    let [a, b, c] = mesh.topology.triangle(crate::mesh::TriangleId::new(t)).map(|v| mesh.point(v));
    crate::predicates::orient2d(a, b, c) == std::cmp::Ordering::Equal
}

/// A run that could not bound anything: triangle `t` defeated it.
fn unbounded(mesh: &LabeledMesh, precision: String, t: usize) -> Evaluated {
    let n = mesh.n_triangles();
    let mut per_triangle_bound = vec![0.0; n];
    per_triangle_bound[t] = f64::INFINITY;
    Evaluated {
        value: f64::NAN,
        exact: None,
        decimal: None,
        precision,
        error_bound: f64::INFINITY,
        relative_error_bound: f64::INFINITY,
        relative_error_estimate: f64::INFINITY,
        condition: f64::INFINITY,
        worst_triangle: Some(t),
        per_triangle: vec![f64::NAN; n],
        per_triangle_bound,
    }
}

fn bounded_at(mesh: &LabeledMesh, spec: &EnergySpec, precision: Precision, bound: Bound, parts: Parts) -> Result<Evaluated, EnergyError> {
    let name = match precision {
        Precision::Mpfr(bits) => format!("mpfr:{}", MPFR_BITS.into_iter().find(|&b| b >= bits).unwrap_or(4096)),
        p => p.to_string(),
    };
    precision.dispatch_float(BoundedRun { mesh, spec, name, bound, parts })
}

/// The rungs `auto` climbs: f64, MPFR-256, then exact (which always vouches).
const AUTO_LADDER: [Precision; 2] = [Precision::F64, Precision::Mpfr(256)];

/// What an evaluation reports besides its total.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parts {
    /// The total, its bound and the worst triangle; [`Evaluated::per_triangle`] and
    /// [`Evaluated::per_triangle_bound`] stay empty (what `hotmesh energy` needs, and faster: the
    /// f64 pass then stores nothing per triangle).
    Total,
    /// Every triangle's part and its bound as well.
    PerTriangle,
}

/// Evaluates `spec` on `mesh` at `precision`, with per-triangle parts and a rigorous error bound
/// ([`Evaluated::error_bound`]): [`evaluate_with`] and [`Parts::PerTriangle`].
///
/// `auto` climbs f64 → MPFR-256 → exact, with running bounds, until the relative bound is within
/// [`AUTO_TARGET`]; the other precisions report their bound (`f64` the tighter of the static
/// filter's and the running one, see [`Evaluated::error_bound`]), and [`Evaluated::vouch`] says whether it is tight enough to
/// print.
///
/// ```
/// use hotmesh::energy::{evaluate, EnergySpec, Precision, Star};
/// let mesh = hotmesh::testmeshes::random_delaunay(7, 50, 1e-3)?;
/// let spec = EnergySpec::formula(Star::Star1);
/// let e = evaluate(&mesh, &spec, Precision::Auto)?;
/// // `auto` stops at the first rung whose rigorous bound meets its target.
/// assert!(e.relative_error_bound <= hotmesh::energy::AUTO_TARGET);
/// assert_eq!(e.per_triangle.len(), mesh.n_triangles());
/// # Ok::<(), hotmesh::Error>(())
/// ```
pub fn evaluate(
    mesh: &LabeledMesh,
    spec: &EnergySpec,
    precision: Precision,
) -> Result<Evaluated, EnergyError> {
    evaluate_with(mesh, spec, precision, Parts::PerTriangle)
}

/// [`evaluate`], reporting the `parts` asked for. The total, its bound and the worst triangle do
/// not depend on `parts`.
pub fn evaluate_with(
    mesh: &LabeledMesh,
    spec: &EnergySpec,
    precision: Precision,
    parts: Parts,
) -> Result<Evaluated, EnergyError> {
    // As the parser says: a request outside the compiled-in range is refused, not rounded.
    if let Precision::Mpfr(bits) = precision {
        if !(MPFR_BITS[0]..=MPFR_BITS[MPFR_BITS.len() - 1]).contains(&bits) {
            return Err(EnergyError::UnsupportedPrecision { bits });
        }
    }
    let mut e = match precision {
        Precision::F64 => return f64_run(mesh, spec, parts).map(with_f64_condition).and_then(|e| zero_proved(mesh, spec, e, parts)),
        Precision::Mpfr(_) => zero_proved(mesh, spec, bounded_at(mesh, spec, precision, Bound::Fast, parts)?, parts)?,
        Precision::Exact => exact(mesh, spec)?,
        Precision::Auto => {
            let mut condition = f64::NAN;
            for rung in AUTO_LADDER {
                let e = bounded_at(mesh, spec, rung, Bound::Tight, parts)?;
                if rung == Precision::F64 {
                    condition = e.relative_error_bound / f64::EPSILON;
                }
                if e.is_vouched(AUTO_TARGET) {
                    return Ok(Evaluated { condition, ..e }.with_parts(parts));
                }
            }
            return Ok(Evaluated { condition, ..exact(mesh, spec)? }.with_parts(parts));
        }
    };
    // The condition describes f64 on this input whatever precision was asked.
    e.condition = bounded_at(mesh, spec, Precision::F64, Bound::Tight, Parts::Total)?.relative_error_bound / f64::EPSILON;
    Ok(e.with_parts(parts))
}

/// A computed 0 has no relative accuracy, so no rounded evaluation can vouch for it: where `e`
/// is 0 and unvouched, the exact evaluation decides, and an exact 0 is reported as such
/// (precision `exact`). Otherwise `e` stands, to be vouched for or refused.
fn zero_proved(mesh: &LabeledMesh, spec: &EnergySpec, e: Evaluated, parts: Parts) -> Result<Evaluated, EnergyError> {
    if e.value != 0.0 || e.is_vouched(VOUCH_TARGET) {
        return Ok(e);
    }
    let x = exact(mesh, spec)?;
    Ok(if x.error_bound == 0.0 && x.value == 0.0 { Evaluated { condition: e.condition, ..x }.with_parts(parts) } else { e })
}

impl Evaluated {
    /// Without its per-triangle parts unless `parts` asks for them.
    fn with_parts(self, parts: Parts) -> Evaluated {
        match parts {
            Parts::PerTriangle => self,
            Parts::Total => Evaluated { per_triangle: Vec::new(), per_triangle_bound: Vec::new(), ..self },
        }
    }
}

/// Above this relative bound, an `f64` run also computes the running bound and reports the
/// tighter of the two (the values are the same bits): on an ill-conditioned mesh the static
/// filter's bound can cost a vouching.
const TIGHTEN_ABOVE: f64 = 1e-11;

/// Up to this many triangles an `f64` run computes the running bound as well, whatever the static
/// one says: it costs a few milliseconds there, and on small meshes the static filter is loosest
/// (measured by `examples/bound_tightness.rs`: 36× the running bound on \[M\]'s Figure 5.1,
/// 6–160× at 160–2,000 triangles, 1.0–1.3× from 20,000 up).
const ALWAYS_TIGHTEN_UP_TO: usize = 4 * super::assemble::CHUNK;

/// The `f64` run: the static filter's bound, or the running bound where that is tighter, on a
/// small mesh ([`ALWAYS_TIGHTEN_UP_TO`]) or where the static one is loose ([`TIGHTEN_ABOVE`]).
fn f64_run(mesh: &LabeledMesh, spec: &EnergySpec, parts: Parts) -> Result<Evaluated, EnergyError> {
    let fast = bounded_at(mesh, spec, Precision::F64, Bound::Fast, parts)?;
    let small = mesh.n_triangles() <= ALWAYS_TIGHTEN_UP_TO;
    if (!small && fast.relative_error_bound <= TIGHTEN_ABOVE) || fast.value.is_nan() {
        return Ok(fast);
    }
    let tight = bounded_at(mesh, spec, Precision::F64, Bound::Tight, parts)?;
    debug_assert_eq!(fast.value.to_bits(), tight.value.to_bits());
    // Each report is rigorous throughout: the one with the smaller total bound is kept whole, its
    // per-triangle bounds and worst triangle with it.
    Ok(if tight.error_bound < fast.error_bound { tight } else { fast })
}

fn with_f64_condition(e: Evaluated) -> Evaluated {
    Evaluated { condition: e.relative_error_bound / f64::EPSILON, ..e }
}

#[cfg(test)]
mod rounded_up_tests {
    use super::rounded_up;

    /// A printed bound is never below the computed one, for values whose nearest 2-digit
    /// rendering rounds down, up, or carries into the exponent.
    #[test]
    fn a_short_bound_never_prints_below_the_bound() {
        for x in [1.94e-5, 1.96e-5, 9.96e-7, 9.94e-7, 3.504_000_1e-6, 1.0, 2.5e-300, 1e300, f64::MIN_POSITIVE, 4.9e-324] {
            for digits in [0, 1, 3] {
                let s = rounded_up(x, digits);
                assert!(s.parse::<f64>().unwrap() >= x, "{x:e} at {digits} digits printed {s}");
            }
        }
        assert_eq!(rounded_up(1.94e-5, 1), "2.0e-5");
        assert_eq!(rounded_up(9.96e-7, 1), "1.0e-6");
        assert_eq!(rounded_up(0.0, 1), "0.0e0");
        assert_eq!(rounded_up(f64::INFINITY, 1), "inf");
    }
}
