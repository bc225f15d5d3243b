#!/usr/bin/env python3
"""Checks the hand-derived gradient of proofs/gradient.md against sympy's diff.
Energy of one triangle (9 inputs: x_0,y_0,x_1,y_1,x_2,y_2,w_0,w_1,w_2), stars 0,1,2,
unnormalized, HOT-bar (/a^2) and /a.  Positions exact random rationals (both
orientations), weights SYMBOLIC: every check is an exact identity of rational
functions in the weights.  Prints PASS/FAIL.   Run: python3 scripts/gradient_check.py
"""
import sys, os, random
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from hot_sym import *

ck = Checker("gradient_check")
X = sp.symbols("x0 y0 x1 y1 x2 y2", real=True)
Wsym = sp.symbols("w0 w1 w2", real=True)
INPUTS = list(X) + list(Wsym)


def energy_sym(star, norm, sv):
    """the energy as a sympy expression (rational form, SPEC §2), for diff()"""
    a_, b_ = STAR[star]
    pts = [(X[0], X[1]), (X[2], X[3]), (X[4], X[5])]
    E = 0
    for (i, j, k) in [(0, 1, 2), (1, 2, 0), (2, 0, 1)]:
        u, v = sub(pts[j], pts[i]), sub(pts[k], pts[i])
        m = dot(u, u)
        al = (m + Wsym[i] - Wsym[j]) / 2
        be = (dot(v, v) + Wsym[i] - Wsym[k]) / 2
        H = (be * m - al * dot(u, v)) / (sv * cross(u, v))
        dl = Wsym[i] - Wsym[j]
        E += a_ * H * (m**2 + 3 * dl**2) / (4 * m) + b_ * H**3 / m
    area = sv * cross(sub(pts[1], pts[0]), sub(pts[2], pts[0])) / 2
    return {None: E, "a2": E / area**2, "a1": E / area}[norm]


def energy_grad_hand(star, norm, x, w):
    """gradient.md, implemented literally (no sympy calculus): returns (E, grad[9])."""
    a_, b_ = STAR[star]
    pts = [(x[0], x[1]), (x[2], x[3]), (x[4], x[5])]
    A = cross(sub(pts[1], pts[0]), sub(pts[2], pts[0]))
    s = 1 if A > 0 else -1
    absA = s * A
    E = 0
    g = [0] * 9  # (x0,y0,x1,y1,x2,y2,w0,w1,w2)
    for (i, j, k) in [(0, 1, 2), (1, 2, 0), (2, 0, 1)]:
        u, v = sub(pts[j], pts[i]), sub(pts[k], pts[i])
        m = dot(u, u); uv = dot(u, v); vv = dot(v, v)
        dl = w[i] - w[j]
        al = (m + dl) / 2
        be = (vv + w[i] - w[k]) / 2
        N = be * m - al * uv
        H = N / absA
        E += a_ * H * (m**2 + 3 * dl**2) / (4 * m) + b_ * H**3 / m
        # partials of the edge energy e(H, m, delta)
        eH = a_ * (m**2 + 3 * dl**2) / (4 * m) + 3 * b_ * H**2 / m
        em = a_ * H * (R(1, 4) - 3 * dl**2 / (4 * m**2)) - b_ * H**3 / m**2
        ed = 3 * a_ * H * dl / (2 * m)
        # dN/du, dN/dv, dA/du, dA/dv
        Nu = ((2 * be - uv) * u[0] - al * v[0], (2 * be - uv) * u[1] - al * v[1])
        Nv = (m * v[0] - al * u[0], m * v[1] - al * u[1])
        Au = (v[1], -v[0])
        Av = (-u[1], u[0])
        # dH = dN/|A| - (H/A) dA ; de = eH dH + em dm + ed ddelta ; dm/du = 2u
        gu = [eH * (Nu[c] / absA - H / A * Au[c]) + em * 2 * u[c] for c in (0, 1)]
        gv = [eH * (Nv[c] / absA - H / A * Av[c]) for c in (0, 1)]
        for c in (0, 1):
            g[2 * j + c] += gu[c]
            g[2 * k + c] += gv[c]
            g[2 * i + c] -= gu[c] + gv[c]
        g[6 + i] += eH * (m - uv) / (2 * absA) + ed
        g[6 + j] += eH * uv / (2 * absA) - ed
        g[6 + k] += -eH * m / (2 * absA)
    if norm is None:
        return E, g
    # area normalization: a = |A|/2, grad a = (s/2) grad A
    Ax = [0] * 9
    # A = (x1-x0)(y2-y0) - (y1-y0)(x2-x0)
    Ax[0] = -(x[5] - x[1]) + (x[3] - x[1])
    Ax[1] = -(x[2] - x[0]) + (x[4] - x[0])
    Ax[2] = x[5] - x[1]
    Ax[3] = -(x[4] - x[0])
    Ax[4] = -(x[3] - x[1])
    Ax[5] = x[2] - x[0]
    a = absA / 2
    ga = [s * Ax[q] / 2 for q in range(9)]
    if norm == "a2":
        return E / a**2, [g[q] / a**2 - 2 * E * ga[q] / a**3 for q in range(9)]
    return E / a, [g[q] / a - E * ga[q] / a**2 for q in range(9)]


random.seed(11)
cnt = 0
while cnt < 4:
    xs = [R(random.randint(-20, 20), random.randint(1, 5)) for _ in range(6)]
    A = (xs[2] - xs[0]) * (xs[5] - xs[1]) - (xs[3] - xs[1]) * (xs[4] - xs[0])
    if A == 0:
        continue
    if (cnt % 2 == 0) != (A > 0):  # alternate orientations
        continue
    cnt += 1
    sv = 1 if A > 0 else -1
    sub_x = dict(zip(X, xs))
    for star in (0, 1, 2):
        for norm in (None, "a2", "a1"):
            Esym = energy_sym(star, norm, sv)
            Eh, gh = energy_grad_hand(star, norm, xs, list(Wsym))
            okE = sp.cancel(Esym.subs(sub_x) - Eh) == 0
            bad = []
            for q, var in enumerate(INPUTS):
                dsym = sp.diff(Esym, var).subs(sub_x)
                if sp.cancel(sp.together(dsym - gh[q])) != 0:
                    bad.append(str(var))
            ck.check(f"pt{cnt} (orient {sv:+d}) star{star} norm={norm}: energy and all 9 partials "
                     f"(weights symbolic) match sympy diff", okE and not bad,
                     "mismatch in " + ",".join(bad) if bad else "")

# weights enter affinely into d, h => at fixed positions E is a polynomial of degree <= 4 in w
xs = [R(0), R(0), R(3), R(1), R(1), R(2)]
E = sp.expand(sp.cancel(energy_sym(1, None, 1).subs(dict(zip(X, xs)))))
deg = sp.Poly(E, *Wsym).total_degree()
ck.check("at fixed positions the star1 triangle energy is a polynomial in the weights of degree <= 4",
         sp.denom(sp.together(E)).free_symbols == set() and deg <= 4, f"degree {deg}")
sys.exit(ck.done())
