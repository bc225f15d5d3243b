//! Choosing the number type at run time, and the precision ladder (`auto`).

use super::assemble::EnergyError;
use super::breakdown::{breakdown, Breakdown};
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
    F64,
    Mpfr(u32),
    Exact,
    /// f64, escalating to MPFR-256 and then exact until the estimated relative error is below
    /// [`AUTO_TARGET`].
    Auto,
}

/// The relative accuracy `auto` guarantees (by its error estimate).
pub const AUTO_TARGET: f64 = 1e-12;

impl FromStr for Precision {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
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
                let max = MPFR_BITS[MPFR_BITS.len() - 1];
                MPFR_BITS
                    .iter()
                    .find(|&&b| b >= bits)
                    .map(|&b| Precision::Mpfr(b))
                    .ok_or_else(|| format!("mpfr:{bits}: at most {max} bits are supported"))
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

/// An energy evaluated at a run-time precision, reduced to what reports need.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Evaluated {
    /// The value, rounded to f64.
    pub value: f64,
    /// `"p/q"`, when evaluated exactly.
    pub exact: Option<String>,
    /// The precision actually used (for `auto`, the rung it stopped at).
    pub precision: String,
    /// The f64 condition estimate (see [`Breakdown::condition`]).
    pub condition: f64,
    /// The estimated relative error of `value` at the precision used (0 when exact).
    pub relative_error_estimate: f64,
    #[serde(skip)]
    pub per_triangle: Vec<f64>,
    #[serde(skip)]
    pub per_edge: Vec<f64>,
}

fn reduce<S: Scalar>(
    b: Breakdown<S>,
    precision: String,
    unit_roundoff: f64,
    condition: f64,
) -> Evaluated {
    Evaluated {
        value: b.total.to_f64(),
        exact: None,
        precision,
        condition,
        relative_error_estimate: condition * unit_roundoff,
        per_triangle: b.per_triangle.iter().map(Scalar::to_f64).collect(),
        per_edge: b.per_edge.iter().map(Scalar::to_f64).collect(),
    }
}

/// A computation to run in the number type of a [`Precision`] chosen at run time: implement
/// `run` once, generically, and [`Precision::dispatch`] picks the type.
pub trait AtPrecision {
    type Output;
    fn run<S: Scalar>(self) -> Self::Output;
}

impl Precision {
    /// Runs `job` in this precision's number type. An MPFR request between two compiled-in
    /// precisions ([`MPFR_BITS`]) is rounded up; `auto` runs in MPFR-256 (a job of many
    /// evaluations cannot escalate each one separately).
    pub fn dispatch<J: AtPrecision>(self, job: J) -> J::Output {
        match self {
            Precision::F64 => job.run::<f64>(),
            Precision::Exact => job.run::<Exact>(),
            Precision::Auto => job.run::<Mpfr<256>>(),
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

fn mpfr_dispatch(
    bits: u32,
    mesh: &LabeledMesh,
    spec: &EnergySpec,
    condition: f64,
) -> Result<Evaluated, EnergyError> {
    struct Job<'a> {
        bits: u32,
        mesh: &'a LabeledMesh,
        spec: &'a EnergySpec,
        condition: f64,
    }
    impl AtPrecision for Job<'_> {
        type Output = Result<Evaluated, EnergyError>;
        fn run<S: Scalar>(self) -> Self::Output {
            let b = breakdown::<S>(self.mesh, self.spec)?;
            Ok(reduce(b, format!("mpfr:{}", self.bits), 2f64.powi(-(self.bits as i32)), self.condition))
        }
    }
    let bits = MPFR_BITS.into_iter().find(|&b| b >= bits).unwrap_or(4096);
    Precision::Mpfr(bits).dispatch(Job { bits, mesh, spec, condition })
}

fn exact(mesh: &LabeledMesh, spec: &EnergySpec, condition: f64) -> Result<Evaluated, EnergyError> {
    let b = breakdown::<Exact>(mesh, spec)?;
    let fraction = b.total.to_fraction_string();
    let mut e = reduce(b, "exact".into(), 0.0, condition);
    e.exact = Some(fraction);
    Ok(e)
}

/// Evaluates `spec` on `mesh` at `precision`, with per-triangle and per-edge parts.
pub fn evaluate(
    mesh: &LabeledMesh,
    spec: &EnergySpec,
    precision: Precision,
) -> Result<Evaluated, EnergyError> {
    let f64_run = breakdown::<f64>(mesh, spec)?;
    let condition = f64_run.condition;
    match precision {
        Precision::F64 => Ok(reduce(f64_run, "f64".into(), f64::EPSILON, condition)),
        Precision::Mpfr(bits) => mpfr_dispatch(bits, mesh, spec, condition),
        Precision::Exact => exact(mesh, spec, condition),
        Precision::Auto => {
            if condition * f64::EPSILON <= AUTO_TARGET {
                return Ok(reduce(f64_run, "f64".into(), f64::EPSILON, condition));
            }
            let m = mpfr_dispatch(256, mesh, spec, condition)?;
            if m.relative_error_estimate <= AUTO_TARGET {
                return Ok(m);
            }
            exact(mesh, spec, condition)
        }
    }
}
