//! Local kernels: a triangle's 9 inputs `[x0, y0, x1, y1, x2, y2, w0, w1, w2]` to its value and
//! 9 partial derivatives, by each method.
//!
//! A triangle's contribution is `N · Σ_k f_k E_p(σ_k, Δ)` where the sign factors `f_k` come from
//! the assembly (they are locally constant: the theory family's `sgn(h_k + h_l)` only changes
//! where the edge term vanishes, so the total is continuous there, with a kink).

use crate::energy::{EnergySpec, LocalTerms, Normalization};
use crate::geometry::ZeroArea;
use crate::scalar::Scalar;
use num_dual::{Dual2SVec64, DualSVec64};

/// The triangle's inputs packed as 9 numbers.
pub type Inputs = [f64; 9];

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

pub fn pack(x: &[[f64; 2]; 3], w: &[f64; 3]) -> Inputs {
    [
        x[0][0], x[0][1], x[1][0], x[1][1], x[2][0], x[2][1], w[0], w[1], w[2],
    ]
}

/// The value of one triangle's contribution, generic: every method below is this function
/// evaluated in another number type (or differentiated by hand, for `analytic`).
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
        match f {
            1 => total = total + lt.edge_value(k, spec, n.as_ref()),
            -1 => total = total - lt.edge_value(k, spec, n.as_ref()),
            _ => {}
        }
    }
    Ok(total)
}

/// Value and gradient through `DualSVec64<9>`: one forward pass carries all 9 partials.
pub fn dual(v: &Inputs, spec: &EnergySpec, factors: [i8; 3]) -> Result<(f64, Inputs), ZeroArea> {
    let d: [DualSVec64<9>; 9] = std::array::from_fn(|i| DualSVec64::from_re(v[i]).derivative(i));
    let r = local_value(&d, spec, factors)?;
    let g = r.eps.unwrap_generic(nalgebra::Const::<9>, nalgebra::U1);
    Ok((r.re, std::array::from_fn(|i| g[i])))
}

/// Value, gradient and 9×9 Hessian through second-order duals.
pub fn hessian(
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
    let (x, _) = unpack(v);
    let len =
        |a: usize, b: usize| ((x[a][0] - x[b][0]).powi(2) + (x[a][1] - x[b][1]).powi(2)).sqrt();
    let ell = len(0, 1).max(len(1, 2)).max(len(2, 0));
    let twice_area = ((x[1][0] - x[0][0]) * (x[2][1] - x[0][1])
        - (x[1][1] - x[0][1]) * (x[2][0] - x[0][0]))
        .abs();
    let altitude = twice_area / ell;
    let base = f64::EPSILON.powf(1.0 / (order as f64 + 1.0));
    if i < 6 {
        base * altitude
    } else {
        base * altitude * ell
    }
}

/// Central finite differences of [`local_value`] in f64, fourth order:
/// `f' ≈ (f(x-2h) - 8 f(x-h) + 8 f(x+h) - f(x+2h)) / 12h`.
pub fn finite_difference(
    v: &Inputs,
    spec: &EnergySpec,
    factors: [i8; 3],
) -> Result<(f64, Inputs), ZeroArea> {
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

/// The hand-derived gradient: the forward computation of [`crate::geometry::triangle_geometry`]
/// and [`LocalTerms::new`], then its adjoint written out step by step (proofs/gradient.md).
pub fn analytic(
    v: &Inputs,
    spec: &EnergySpec,
    factors: [i8; 3],
) -> Result<(f64, Inputs), ZeroArea> {
    let (x, w) = unpack(v);
    let (cp, cq) = spec.star.twelfths();
    let (cp, cq) = (cp as f64 / 12.0, cq as f64 / 12.0);
    // Forward.
    let e1 = [x[1][0] - x[0][0], x[1][1] - x[0][1]];
    let e2 = [x[2][0] - x[0][0], x[2][1] - x[0][1]];
    let a = e1[0] * e2[1] - e1[1] * e2[0];
    if a == 0.0 {
        return Err(ZeroArea);
    }
    let sa = a.signum();
    let alpha = 0.5 * (e1[0] * e1[0] + e1[1] * e1[1] + w[0] - w[1]);
    let beta = 0.5 * (e2[0] * e2[0] + e2[1] * e2[1] + w[0] - w[2]);
    let ia = 1.0 / a;
    let num = [alpha * e2[1] - beta * e1[1], beta * e1[0] - alpha * e2[0]];
    let r = [num[0] * ia, num[1] * ia];
    let rel = [[0.0, 0.0], e1, e2];
    let norm = match spec.normalization {
        Normalization::None => 1.0,
        Normalization::Area => 2.0 / a.abs(),
        Normalization::Area2 => 4.0 / (a * a),
    };
    let mut sum = 0.0; // Σ f_k v_k, before normalization
    let mut dr = [0.0; 2];
    let mut drel = [[0.0; 2]; 3];
    let mut dw = [0.0; 3];
    // Per edge, forward then backward; the edges only meet again in r, rel and w.
    for k in 0..3 {
        let f = factors[k] as f64;
        if f == 0.0 {
            continue;
        }
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let u = [rel[j][0] - rel[i][0], rel[j][1] - rel[i][1]];
        let s = [r[0] - rel[i][0], r[1] - rel[i][1]];
        let h = sa * (u[0] * s[1] - u[1] * s[0]);
        let l2 = u[0] * u[0] + u[1] * u[1];
        let dwij = w[i] - w[j];
        let (dp, dm) = (l2 + dwij, l2 - dwij);
        let c = dp * dp * dp + dm * dm * dm;
        let inv8l4 = 1.0 / (8.0 * l2 * l2);
        let p = h * c * inv8l4;
        let q = h * h * h / l2;
        sum += f * (cp * p + cq * q);
        // Backward: ∂total/∂v_k = N f.
        let dv = norm * f;
        let (dp_, dq_) = (dv * cp, dv * cq);
        let dh = dp_ * c * inv8l4 + dq_ * 3.0 * h * h / l2;
        let dc = dp_ * h * inv8l4;
        let dl2 = dp_ * (-2.0 * p / l2) + dq_ * (-q / l2) + dc * 3.0 * (dp * dp + dm * dm);
        let ddw = dc * 3.0 * (dp * dp - dm * dm);
        dw[i] += ddw;
        dw[j] -= ddw;
        let dhs = sa * dh;
        let du = [
            s[1] * dhs + 2.0 * u[0] * dl2,
            -s[0] * dhs + 2.0 * u[1] * dl2,
        ];
        let ds = [-u[1] * dhs, u[0] * dhs];
        dr[0] += ds[0];
        dr[1] += ds[1];
        for c in 0..2 {
            drel[i][c] -= ds[c] + du[c];
            drel[j][c] += du[c];
        }
    }
    let value = norm * sum;
    // Normalization: N = 2/|A| gives dN/dA = -N/A; N = 4/A² gives -2N/A.
    let mut da = match spec.normalization {
        Normalization::None => 0.0,
        Normalization::Area => -norm / a * sum,
        Normalization::Area2 => -2.0 * norm / a * sum,
    };
    // r = num / A.
    let dnum = [dr[0] * ia, dr[1] * ia];
    da -= (dr[0] * num[0] + dr[1] * num[1]) * ia * ia;
    let dalpha = dnum[0] * e2[1] - dnum[1] * e2[0];
    let dbeta = -dnum[0] * e1[1] + dnum[1] * e1[0];
    let mut de1 = [drel[1][0] + dnum[1] * beta, drel[1][1] - dnum[0] * beta];
    let mut de2 = [drel[2][0] - dnum[1] * alpha, drel[2][1] + dnum[0] * alpha];
    // α = (|e1|² + w0 - w1)/2, β = (|e2|² + w0 - w2)/2.
    dw[0] += 0.5 * (dalpha + dbeta);
    dw[1] -= 0.5 * dalpha;
    dw[2] -= 0.5 * dbeta;
    for c in 0..2 {
        de1[c] += dalpha * e1[c];
        de2[c] += dbeta * e2[c];
    }
    // A = e1x e2y - e1y e2x.
    de1[0] += da * e2[1];
    de1[1] -= da * e2[0];
    de2[0] -= da * e1[1];
    de2[1] += da * e1[0];
    let g = [
        -de1[0] - de2[0],
        -de1[1] - de2[1],
        de1[0],
        de1[1],
        de2[0],
        de2[1],
        dw[0],
        dw[1],
        dw[2],
    ];
    Ok((value, g))
}
