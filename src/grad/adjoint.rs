//! The hand-derived gradient of one triangle's contribution: the forward computation of
//! [`crate::geometry::triangle_geometry`] and [`crate::energy::LocalTerms::new`], then its adjoint
//! written out step by step ([proofs/gradient.md](crate::docs::proofs::gradient)).
//!
//! Generic over [`Scalar`], once: in `f64` it is the analytic method; in [`crate::scalar::Exact`]
//! it must equal the exact forward-mode gradient to the last bit (tests/suite/gradient_methods.rs);
//! differentiated once more by forward duals it gives Hessian-vector products (`Fwd<f64, 1>`)
//! and the full local Hessian (`Fwd<f64, 9>`), "forward over analytic".

use super::local::unpack;
use crate::energy::EnergySpec;
use crate::geometry::{cross, ZeroArea};
use crate::scalar::Scalar;
use std::cmp::Ordering;

#[inline(always)]
fn inc<S: Scalar>(acc: &mut S, v: S) {
    *acc = acc.clone() + v;
}

#[inline(always)]
fn dec<S: Scalar>(acc: &mut S, v: S) {
    *acc = acc.clone() - v;
}

/// `x` or `-x`: multiplying by a sign factor, without a multiplication.
#[inline(always)]
fn signed<S: Scalar>(negative: bool, x: S) -> S {
    if negative {
        -x
    } else {
        x
    }
}

/// Value and the 9 partials of `N · Σ_k f_k E_p(σ_k, Δ)` (see [`super::local::local_value`]).
#[inline(always)]
pub fn adjoint<S: Scalar>(
    v: &[S; 9],
    spec: &EnergySpec,
    factors: [i8; 3],
) -> Result<(S, [S; 9]), ZeroArea> {
    let k = |x: f64| S::from_f64(x);
    let (x, w) = unpack(v);
    let (cp, cq) = spec.star.twelfths();
    let (cp, cq) = (S::from_i64(cp) / S::from_i64(12), S::from_i64(cq) / S::from_i64(12));
    // Forward.
    let e1 = [x[1][0].clone() - x[0][0].clone(), x[1][1].clone() - x[0][1].clone()];
    let e2 = [x[2][0].clone() - x[0][0].clone(), x[2][1].clone() - x[0][1].clone()];
    let a = cross(&e1, &e2);
    let orientation = a.sign();
    if orientation == Ordering::Equal {
        return Err(ZeroArea);
    }
    let clockwise = orientation == Ordering::Less;
    let half = k(0.5);
    let alpha = half.clone()
        * (e1[0].clone() * e1[0].clone() + e1[1].clone() * e1[1].clone() + w[0].clone()
            - w[1].clone());
    let beta = half.clone()
        * (e2[0].clone() * e2[0].clone() + e2[1].clone() * e2[1].clone() + w[0].clone()
            - w[2].clone());
    let ia = S::one() / a.clone();
    let num = [
        alpha.clone() * e2[1].clone() - beta.clone() * e1[1].clone(),
        beta.clone() * e1[0].clone() - alpha.clone() * e2[0].clone(),
    ];
    let r = [num[0].clone() * ia.clone(), num[1].clone() * ia.clone()];
    let rel = [[S::zero(), S::zero()], e1.clone(), e2.clone()];
    let norm = spec.normalization.factor(&a).unwrap_or_else(S::one);
    let mut sum = S::zero(); // Σ f_k v_k, before normalization
    let mut dr = [S::zero(), S::zero()];
    let mut drel: [[S; 2]; 3] = std::array::from_fn(|_| [S::zero(), S::zero()]);
    let mut dw = [S::zero(), S::zero(), S::zero()];
    // Per edge, forward then backward; the edges only meet again in r, rel and w.
    for (edge, &f) in factors.iter().enumerate() {
        if f == 0 {
            continue;
        }
        let minus = f < 0;
        let (i, j) = ((edge + 1) % 3, (edge + 2) % 3);
        let u = [rel[j][0].clone() - rel[i][0].clone(), rel[j][1].clone() - rel[i][1].clone()];
        let s = [r[0].clone() - rel[i][0].clone(), r[1].clone() - rel[i][1].clone()];
        let h = signed(clockwise, u[0].clone() * s[1].clone() - u[1].clone() * s[0].clone());
        let l2 = u[0].clone() * u[0].clone() + u[1].clone() * u[1].clone();
        let dwij = w[i].clone() - w[j].clone();
        let (dp, dm) = (l2.clone() + dwij.clone(), l2.clone() - dwij);
        let (dp2, dm2) = (dp.clone() * dp.clone(), dm.clone() * dm.clone());
        let c = dp2.clone() * dp + dm2.clone() * dm;
        let inv8l4 = S::one() / (k(8.0) * l2.clone() * l2.clone());
        let p = h.clone() * c.clone() * inv8l4.clone();
        let q = h.clone() * h.clone() * h.clone() / l2.clone();
        inc(&mut sum, signed(minus, cp.clone() * p.clone() + cq.clone() * q.clone()));
        // Backward: ∂total/∂v_k = N f.
        let dv = signed(minus, norm.clone());
        let (dp_, dq_) = (dv.clone() * cp.clone(), dv * cq.clone());
        let dh = dp_.clone() * c * inv8l4.clone()
            + dq_.clone() * k(3.0) * h.clone() * h.clone() / l2.clone();
        let dc = dp_.clone() * h * inv8l4;
        let dl2 = dp_ * (-(k(2.0) * p) / l2.clone())
            + dq_ * (-q / l2)
            + dc.clone() * k(3.0) * (dp2.clone() + dm2.clone());
        let ddw = dc * k(3.0) * (dp2 - dm2);
        inc(&mut dw[i], ddw.clone());
        dec(&mut dw[j], ddw);
        let dhs = signed(clockwise, dh);
        let two = k(2.0);
        let du = [
            s[1].clone() * dhs.clone() + two.clone() * u[0].clone() * dl2.clone(),
            -(s[0].clone() * dhs.clone()) + two * u[1].clone() * dl2,
        ];
        let ds = [-(u[1].clone() * dhs.clone()), u[0].clone() * dhs];
        for c in 0..2 {
            inc(&mut dr[c], ds[c].clone());
            dec(&mut drel[i][c], ds[c].clone() + du[c].clone());
            inc(&mut drel[j][c], du[c].clone());
        }
    }
    let value = norm.clone() * sum.clone();
    // Normalization N = c/A^p (p = 0, 1, 2) gives dN/dA = -p N/A.
    let mut da = match spec.normalization.area_power() {
        0 => S::zero(),
        p => -(S::from_i64(p as i64) * norm / a.clone() * sum),
    };
    // r = num / A.
    let dnum = [dr[0].clone() * ia.clone(), dr[1].clone() * ia.clone()];
    dec(
        &mut da,
        (dr[0].clone() * num[0].clone() + dr[1].clone() * num[1].clone()) * ia.clone() * ia,
    );
    let dalpha = dnum[0].clone() * e2[1].clone() - dnum[1].clone() * e2[0].clone();
    let dbeta = dnum[1].clone() * e1[0].clone() - dnum[0].clone() * e1[1].clone();
    let [_, [d1x, d1y], [d2x, d2y]] = drel;
    let mut de1 = [d1x + dnum[1].clone() * beta.clone(), d1y - dnum[0].clone() * beta];
    let mut de2 = [d2x - dnum[1].clone() * alpha.clone(), d2y + dnum[0].clone() * alpha];
    // α = (|e1|² + w0 - w1)/2, β = (|e2|² + w0 - w2)/2.
    let [mut dw0, mut dw1, mut dw2] = dw;
    inc(&mut dw0, half.clone() * (dalpha.clone() + dbeta.clone()));
    dec(&mut dw1, half.clone() * dalpha.clone());
    dec(&mut dw2, half * dbeta.clone());
    for c in 0..2 {
        inc(&mut de1[c], dalpha.clone() * e1[c].clone());
        inc(&mut de2[c], dbeta.clone() * e2[c].clone());
    }
    // A = e1x e2y - e1y e2x.
    inc(&mut de1[0], da.clone() * e2[1].clone());
    dec(&mut de1[1], da.clone() * e2[0].clone());
    dec(&mut de2[0], da.clone() * e1[1].clone());
    inc(&mut de2[1], da * e1[0].clone());
    let [de1x, de1y] = de1;
    let [de2x, de2y] = de2;
    let g = [
        -(de1x.clone() + de2x.clone()),
        -(de1y.clone() + de2y.clone()),
        de1x,
        de1y,
        de2x,
        de2y,
        dw0,
        dw1,
        dw2,
    ];
    Ok((value, g))
}
