//! Local kernels: a triangle's 9 inputs `[x0, y0, x1, y1, x2, y2, w0, w1, w2]` to its value and
//! 9 partial derivatives, by each method.
//!
//! A triangle's contribution is `N · Σ_k f_k E_p(σ_k, Δ)` where the sign factors `f_k` come from
//! the assembly (they are locally constant: the theory family's `sgn(h_k + h_l)` only changes
//! where the edge term vanishes, so the total is continuous there, with a kink).
//!
//! ```
//! use hotmesh::energy::{EnergySpec, Star};
//! use hotmesh::grad::local::{analytic, pack, reverse};
//! // One triangle's 9 inputs (x0, y0, x1, y1, x2, y2, w0, w1, w2) and two of the local kernels.
//! let v = pack(&[[0.0, 0.0], [1.0, 0.0], [0.2, 0.9]], &[0.01, 0.0, -0.02]);
//! let spec = EnergySpec::formula(Star::Star2);
//! let (e, g) = analytic(&v, &spec, [1, 1, 1])?;
//! let (e_rev, g_rev) = reverse(&v, &spec, [1, 1, 1])?;
//! assert!((e - e_rev).abs() <= 1e-14 * e.abs());
//! assert!(g.iter().zip(&g_rev).all(|(a, b)| (a - b).abs() <= 1e-12 * (1.0 + a.abs())));
//! # Ok::<(), hotmesh::geometry::ZeroArea>(())
//! ```

use crate::avx2::with_avx2;
use crate::energy::{apply_sign, EnergySpec, LocalTerms};
use crate::geometry::ZeroArea;
use crate::scalar::{Complex, ComplexLanes, Exact, Fwd, Lanes, Rev, Scalar};
use num_dual::{Dual2SVec64, DualSVec64};

/// The triangle's inputs packed as 9 numbers.
pub type Inputs = [f64; 9];

/// A gradient method on one triangle: inputs and sign factors to value and 9 partials.
pub type Kernel = fn(&Inputs, &EnergySpec, [i8; 3]) -> Result<(f64, Inputs), ZeroArea>;

/// A local kernel's 9 inputs as 3 positions and 3 weights.
pub fn unpack<S: Scalar>(v: &[S; 9]) -> ([[S; 2]; 3], [S; 3]) {
    (
        [
            [v[0].clone(), v[1].clone()],
            [v[2].clone(), v[3].clone()],
            [v[4].clone(), v[5].clone()],
        ],
        [v[6].clone(), v[7].clone(), v[8].clone()],
    )
}

/// 3 positions and 3 weights as a local kernel's 9 inputs (the order of `unpack`).
pub fn pack(x: &[[f64; 2]; 3], w: &[f64; 3]) -> Inputs {
    [
        x[0][0], x[0][1], x[1][0], x[1][1], x[2][0], x[2][1], w[0], w[1], w[2],
    ]
}

/// The value of one triangle's contribution, generic: every method below is this function
/// evaluated in another number type (or differentiated by hand, for `analytic`). Inlined, so
/// that a caller compiled for wider vectors (AVX2) runs all of it that wide.
#[inline(always)]
pub fn local_value<S: Scalar>(
    v: &[S; 9],
    spec: &EnergySpec,
    factors: [i8; 3],
) -> Result<S, ZeroArea> {
    let (x, w) = unpack(v);
    let lt = LocalTerms::new(&x, &w)?;
    let n = lt.normalizer(spec.normalization);
    let mut total = S::zero();
    for (k, &f) in factors.iter().enumerate() {
        // An edge that does not count is not evaluated at all.
        if f != 0 {
            if let Some(term) = apply_sign(f, lt.edge_value(k, spec, n.as_ref())) {
                total = total + term;
            }
        }
    }
    Ok(total)
}

/// Value and gradient through num-dual's `DualSVec64<9>`: one forward pass carries all 9
/// partials. Kept as the independent reference for [`fwd`].
pub fn dual(v: &Inputs, spec: &EnergySpec, factors: [i8; 3]) -> Result<(f64, Inputs), ZeroArea> {
    let d: [DualSVec64<9>; 9] = std::array::from_fn(|i| DualSVec64::from_re(v[i]).derivative(i));
    let r = local_value(&d, spec, factors)?;
    let g = r.eps.unwrap_generic(nalgebra::Const::<9>, nalgebra::U1);
    Ok((r.re, std::array::from_fn(|i| g[i])))
}

/// Value, gradient and 9×9 Hessian through num-dual's second-order duals (the reference for
/// [`hessian`]).
pub fn hessian_dual2(
    v: &Inputs,
    spec: &EnergySpec,
    factors: [i8; 3],
) -> Result<(f64, Inputs, [[f64; 9]; 9]), ZeroArea> {
    let (value, grad, hess) = num_dual::hessian(
        |d: nalgebra::SVector<Dual2SVec64<9>, 9>| {
            let arr: [Dual2SVec64<9>; 9] = std::array::from_fn(|i| d[i]);
            // A zero-area triangle has no Hessian; NaN propagates to the caller's check below.
            local_value(&arr, spec, factors).unwrap_or(Dual2SVec64::from_re(f64::NAN))
        },
        &nalgebra::SVector::<f64, 9>::from_column_slice(v),
    );
    if !value.is_finite() {
        return Err(ZeroArea);
    }
    Ok((
        value,
        std::array::from_fn(|i| grad[i]),
        std::array::from_fn(|i| std::array::from_fn(|j| hess[(i, j)])),
    ))
}

/// The step of a finite difference of order `order` for input `i`, scaled to the triangle:
/// `ε^{1/(order+1)} t` for a coordinate and `ε^{1/(order+1)} t ℓ` for a weight (weights have
/// units of length²). `ℓ` is the longest edge and `t = |A|/ℓ` the smallest altitude: the energy
/// is rational with a pole where the area vanishes, at a distance of about `t` in input space,
/// so the step must be small against `t`, not just `ℓ`. The power of ε balances the O(h^order)
/// truncation error against the O(ε/h) rounding.
pub fn fd_step(v: &Inputs, i: usize, order: i32) -> f64 {
    fd_steps(v, order)[i]
}

/// A triangle's smallest altitude `t = 2|A|/ℓ` and its longest edge `ℓ`: the scales its
/// inputs are moved against (a coordinate by a fraction of `t`, a weight of `t ℓ`).
#[inline(always)]
fn triangle_scale(v: &Inputs) -> (f64, f64) {
    let (x, _) = unpack(v);
    let len =
        |a: usize, b: usize| ((x[a][0] - x[b][0]).powi(2) + (x[a][1] - x[b][1]).powi(2)).sqrt();
    let ell = len(0, 1).max(len(1, 2)).max(len(2, 0));
    let twice_area = ((x[1][0] - x[0][0]) * (x[2][1] - x[0][1])
        - (x[1][1] - x[0][1]) * (x[2][0] - x[0][0]))
        .abs();
    (twice_area / ell, ell)
}

/// [`fd_step`] for all 9 inputs, the triangle's size measured once.
#[inline(always)]
pub fn fd_steps(v: &Inputs, order: i32) -> Inputs {
    let (altitude, ell) = triangle_scale(v);
    let base = match order {
        // The step of the kernels below, without a `powf` per triangle.
        4 => *FOURTH_ORDER_BASE,
        _ => f64::EPSILON.powf(1.0 / (order as f64 + 1.0)),
    };
    std::array::from_fn(|i| if i < 6 { base * altitude } else { base * altitude * ell })
}

/// The complex step of each input ([`Complex::step`] of its scale: `t` for a coordinate,
/// `t ℓ` for a weight, as in [`fd_step`]).
#[inline(always)]
pub fn complex_steps(v: &Inputs) -> Inputs {
    let (altitude, ell) = triangle_scale(v);
    std::array::from_fn(|i| Complex::step(if i < 6 { altitude } else { altitude * ell }))
}

/// `ε^{1/5}`, the base step of fourth-order differences, computed once (by the runtime `powf`:
/// a literal `powf` may be folded at compile time to a value one ulp away).
static FOURTH_ORDER_BASE: std::sync::LazyLock<f64> = std::sync::LazyLock::new(|| f64::EPSILON.powf(1.0 / 5.0));

/// The offsets of the fourth-order central difference, in units of the step.
const FD_OFFSETS: [f64; 4] = [-2.0, -1.0, 1.0, 2.0];

/// [`local_value`] with input `i` moved by each of [`FD_OFFSETS`] times `h`: the four
/// evaluations in four lanes, or one at a time where the lanes diverge (a shift that crosses a
/// sign the code branches on) or fail (then the failure is the scalar code's).
#[inline(always)]
fn shifted_values(v: &Inputs, i: usize, h: f64, spec: &EnergySpec, factors: [i8; 3]) -> Result<[f64; 4], ZeroArea> {
    let x: [Lanes<4>; 9] = std::array::from_fn(|k| {
        if k == i { Lanes(FD_OFFSETS.map(|m| v[k] + m * h)) } else { Lanes::from_f64(v[k]) }
    });
    let watch = Lanes::<4>::watch();
    let r = local_value(&x, spec, factors);
    if let (false, Ok(r)) = (watch.diverged(), &r) {
        return Ok(r.0);
    }
    let mut out = [0.0; 4];
    for (o, m) in out.iter_mut().zip(FD_OFFSETS) {
        let mut p = *v;
        p[i] += m * h;
        *o = local_value(&p, spec, factors)?;
    }
    Ok(out)
}

with_avx2! {
    /// Central finite differences of [`local_value`] in f64, fourth order:
    /// `f' ≈ (f(x-2h) - 8 f(x-h) + 8 f(x+h) - f(x+2h)) / 12h`. An input's four shifted
    /// evaluations run in lanes, each with the bits of its own scalar evaluation.
    pub fn finite_difference(v: &Inputs, spec: &EnergySpec, factors: [i8; 3]) -> Result<(f64, Inputs), ZeroArea> {
        let value = local_value(v, spec, factors)?;
        let steps = fd_steps(v, 4);
        let mut g = [0.0; 9];
        for (i, gi) in g.iter_mut().enumerate() {
            let h = steps[i];
            let f = shifted_values(v, i, h, spec, factors)?;
            *gi = (f[0] - 8.0 * f[1] + 8.0 * f[2] - f[3]) / (12.0 * h);
        }
        Ok((value, g))
    }
}

/// The hand-derived gradient in f64 ([`super::adjoint::adjoint`]).
pub fn analytic(
    v: &Inputs,
    spec: &EnergySpec,
    factors: [i8; 3],
) -> Result<(f64, Inputs), ZeroArea> {
    super::adjoint::adjoint(v, spec, factors)
}


with_avx2! {
    /// Value and gradient through the project's own forward dual `Fwd<f64, 9>`, its 9 tangents
    /// four lanes wide where the CPU has AVX2 (`crate::avx2`).
    pub fn fwd(v: &Inputs, spec: &EnergySpec, factors: [i8; 3]) -> Result<(f64, Inputs), ZeroArea> {
        let d: [Fwd<f64, 9>; 9] = std::array::from_fn(|i| Fwd::variable(v[i], i));
        let r = local_value(&d, spec, factors)?;
        Ok((r.re, r.eps))
    }
}

/// Value and gradient by reverse mode: one recording of [`local_value`] on the tape, one
/// backward sweep.
pub fn reverse(v: &Inputs, spec: &EnergySpec, factors: [i8; 3]) -> Result<(f64, Inputs), ZeroArea> {
    Rev::gradient(v, |x| local_value(x, spec, factors))
}

/// The complex step's lanes per evaluation: 9 directions in three evaluations of four.
const COMPLEX_LANES: usize = 4;

with_avx2! {
    /// Value and gradient by the complex step: [`local_value`] with input `i` moved by `i·h_i`,
    /// `∂_i ≈ Im / h_i` with `h_i` from [`complex_steps`]. The 9 directions run four at a time as
    /// the lanes of [`ComplexLanes`], each with the bits of its own [`Complex`] evaluation.
    pub fn complex_step(v: &Inputs, spec: &EnergySpec, factors: [i8; 3]) -> Result<(f64, Inputs), ZeroArea> {
        let h = complex_steps(v);
        let mut value = 0.0;
        let mut g = [0.0; 9];
        let watch = Lanes::<4>::watch();
        let mut failed = false;
        for first in (0..9).step_by(COMPLEX_LANES) {
            // Lane `l` moves input `first + l` (past the last input, a spare lane moves none).
            let z: [ComplexLanes<COMPLEX_LANES>; 9] = std::array::from_fn(|k| ComplexLanes {
                re: [v[k]; COMPLEX_LANES],
                im: std::array::from_fn(|l| if first + l == k { h[k] } else { 0.0 }),
            });
            let Ok(r) = local_value(&z, spec, factors) else {
                failed = true;
                break;
            };
            for l in 0..COMPLEX_LANES.min(9 - first) {
                g[first + l] = r.im[l] / h[first + l];
                value = r.re[l];
            }
        }
        // Where the lanes split or failed, the scalar code decides (and names the failure).
        if watch.diverged() || failed {
            return complex_step_one_at_a_time(v, spec, factors);
        }
        Ok((value, g))
    }
}

/// [`complex_step`] as 9 scalar [`Complex`] evaluations: the fallback where lanes diverge, and
/// the reference its lanes are tested against.
pub fn complex_step_one_at_a_time(
    v: &Inputs,
    spec: &EnergySpec,
    factors: [i8; 3],
) -> Result<(f64, Inputs), ZeroArea> {
    let h = complex_steps(v);
    let mut value = 0.0;
    let mut g = [0.0; 9];
    for (i, gi) in g.iter_mut().enumerate() {
        let z: [Complex; 9] = std::array::from_fn(|k| {
            Complex::new(v[k], if k == i { h[k] } else { 0.0 })
        });
        let r = local_value(&z, spec, factors)?;
        value = r.re;
        *gi = r.im / h[i];
    }
    Ok((value, g))
}

/// The exact value and gradient, by exact forward duals `Fwd<Exact, 9>`.
pub fn exact(
    v: &Inputs,
    spec: &EnergySpec,
    factors: [i8; 3],
) -> Result<(Exact, [Exact; 9]), ZeroArea> {
    let d: [Fwd<Exact, 9>; 9] = std::array::from_fn(|i| Fwd::variable(Exact::from_f64(v[i]), i));
    let r = local_value(&d, spec, factors)?;
    Ok((r.re, r.eps))
}

/// [`exact`], each number rounded to the nearest f64.
pub fn exact_rounded(
    v: &Inputs,
    spec: &EnergySpec,
    factors: [i8; 3],
) -> Result<(f64, Inputs), ZeroArea> {
    let (value, g) = exact(v, spec, factors)?;
    Ok((value.to_f64(), g.each_ref().map(Scalar::to_f64)))
}

/// Value, gradient and the Hessian-vector product `H d` of one triangle: the analytic adjoint
/// evaluated in `Fwd<f64, 1>` along `d` (forward over analytic).
pub fn hvp(
    v: &Inputs,
    d: &Inputs,
    spec: &EnergySpec,
    factors: [i8; 3],
) -> Result<(f64, Inputs, Inputs), ZeroArea> {
    let x: [Fwd<f64, 1>; 9] = std::array::from_fn(|i| Fwd { re: v[i], eps: [d[i]] });
    let (value, g) = super::adjoint::adjoint(&x, spec, factors)?;
    Ok((value.re, g.map(|gi| gi.re), g.map(|gi| gi.eps[0])))
}

/// Value, gradient and 9×9 Hessian (`[i][j] = ∂²/∂v_i∂v_j`): the analytic adjoint evaluated in
/// `Fwd<f64, 9>` (forward over analytic). The reference is [`hessian_dual2`].
pub fn hessian(
    v: &Inputs,
    spec: &EnergySpec,
    factors: [i8; 3],
) -> Result<(f64, Inputs, [[f64; 9]; 9]), ZeroArea> {
    let x: [Fwd<f64, 9>; 9] = std::array::from_fn(|i| Fwd::variable(v[i], i));
    let (value, g) = super::adjoint::adjoint(&x, spec, factors)?;
    Ok((value.re, g.map(|gi| gi.re), g.map(|gi| gi.eps)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::energy::{Family, Normalization, Star};

    /// The fourth-order difference one evaluation at a time, as written before the lanes.
    fn finite_difference_one_at_a_time(v: &Inputs, spec: &EnergySpec, factors: [i8; 3]) -> Result<(f64, Inputs), ZeroArea> {
        let value = local_value(v, spec, factors)?;
        let mut g = [0.0; 9];
        for (i, gi) in g.iter_mut().enumerate() {
            let h = fd_step(v, i, 4);
            let at = |m: f64| {
                let mut p = *v;
                p[i] += m * h;
                local_value(&p, spec, factors)
            };
            *gi = (at(-2.0)? - 8.0 * at(-1.0)? + 8.0 * at(1.0)? - at(2.0)?) / (12.0 * h);
        }
        Ok((value, g))
    }

    #[test]
    fn lane_kernels_have_the_bits_of_one_evaluation_at_a_time() {
        let spec_theory = EnergySpec { normalization: Normalization::Area2, family: Family::Theory, ..EnergySpec::formula(Star::Star0) };
        let mut failures = 0;
        for spec in [EnergySpec::formula(Star::Star1), EnergySpec::formula(Star::Star2), spec_theory] {
            for (k, (f, v)) in crate::grad::mixed_problems(17, 300, 23).iter().enumerate() {
                let pairs = [
                    (complex_step(v, &spec, *f), complex_step_one_at_a_time(v, &spec, *f)),
                    (finite_difference(v, &spec, *f), finite_difference_one_at_a_time(v, &spec, *f)),
                ];
                for (lanes, one) in pairs {
                    match (lanes, one) {
                        (Ok((a, ga)), Ok((b, gb))) => {
                            assert_eq!(a.to_bits(), b.to_bits(), "{spec} triangle {k}: value");
                            assert_eq!(ga.map(f64::to_bits), gb.map(f64::to_bits), "{spec} triangle {k}: gradient");
                        }
                        (Err(_), Err(_)) => failures += 1,
                        (a, b) => panic!("{spec} triangle {k}: {a:?} against {b:?}"),
                    }
                }
            }
        }
        assert!(failures >= 10, "zero-area triangles were exercised ({failures})");
    }
}
