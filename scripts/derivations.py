#!/usr/bin/env python3
"""Symbolic verification of proofs/: C1, C2, rational form, half-edge integrals,
star identities, SPEC §3 reference values, Fig 5.1 values.  Prints PASS/FAIL lines.
Run: python3 scripts/derivations.py   (sympy >= 1.12; no other dependency)
"""
import sys, os
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from hot_sym import *

ck = Checker("derivations")

# ---------------------------------------------------------------- generic triangle
xi, yi, xj, yj, xk, yk = sp.symbols("x_i y_i x_j y_j x_k y_k", real=True)
wi, wj, wk = sp.symbols("w_i w_j w_k", real=True)
s = sp.Symbol("s")  # orientation sign: |A| = s*A, s = +-1
Pi, Pj, Pk = (xi, yi), (xj, yj), (xk, yk)
u, v = sub(Pj, Pi), sub(Pk, Pi)
A = cross(u, v)
L2 = dot(u, u)
L = sp.sqrt(L2)
c = weighted_circumcenter(Pi, Pj, Pk, wi, wj, wk)

for sv in (1, -1):
    absA = sv * A
    d_geo, h_geo, _, _ = geo_d_h(Pi, Pj, Pk, wi, wj, wk, c=c, orient=sv)
    # ---- C2 / (2.1): projection of c on the edge line depends on edge data only
    ck.zero(f"C2/(2.1) d_ij geometric = (L^2+w_i-w_j)/(2L)  [orientation {sv:+d}]",
            d_geo - (L2 + wi - wj) / (2 * L))
    # ---- C1: (2.2) equals geometric h_k
    a = absA / 2
    cot = lambda P0, P1, P2: dot(sub(P1, P0), sub(P2, P0)) / absA  # cot of angle at P0
    h22 = (L * cot(Pk, Pi, Pj) / 2 + (wj * cot(Pi, Pj, Pk) + wi * cot(Pj, Pi, Pk)) / (2 * L)
           - wk * L / (4 * a))
    ck.zero(f"C1 (2.2) = geometric h_k  [orientation {sv:+d}]", h_geo - h22)
    # ---- rational form
    alpha = (L2 + wi - wj) / 2
    beta = (dot(v, v) + wi - wk) / 2
    H = (beta * L2 - alpha * dot(u, v)) / absA
    ck.zero(f"rational form h_k = H_k/L  [orientation {sv:+d}]", h_geo - H / L)
    # h is independent of orientation: reflecting y -> -y flips A but not h
ck.check("C2 d_ij does not involve x_k, y_k, w_k",
         not ({xk, yk, wk} & sp.simplify((L2 + wi - wj) / (2 * L)).free_symbols))

# ---- per-edge sums P, Q (both directions of one edge, same triangle)
Dij, Dji, Hs, Ls, dl = sp.symbols("D_ij D_ji H L delta", positive=True)
dij, dji, hh = Dij / (2 * Ls), Dji / (2 * Ls), Hs / Ls
Pexpr = dij**3 * hh + dji**3 * hh
Qexpr = dij * hh**3 + dji * hh**3
subsD = {Dij: Ls**2 + dl, Dji: Ls**2 - dl}
ck.zero("P = sum d^3 h = H (D_ij^3 + D_ji^3)/(8 L^4)", Pexpr - Hs * (Dij**3 + Dji**3) / (8 * Ls**4))
ck.zero("P = H (L^4 + 3 delta^2)/(4 L^2), delta = w_i - w_j",
        (Pexpr - Hs * (Ls**4 + 3 * dl**2) / (4 * Ls**2)).subs(subsD))
ck.zero("Q = sum d h^3 = H^3/L^2", (Qexpr - Hs**3 / Ls**2).subs(subsD))
ck.zero("d^3 h = D^3 H/(8 L^4)", dij**3 * hh - Dij**3 * Hs / (8 * Ls**4))
ck.zero("d h^3 = D H^3/(2 L^4)", dij * hh**3 - Dij * Hs**3 / (2 * Ls**4))

# ---------------------------------------------------------------- half-edge integrals
d, h, S, T = sp.symbols("d h s t", real=True)
# right-triangle piece (x_i, w(e_ij), c) in coords x_i=(0,0), w(e_ij)=(d,0), c=(d,h);
# oriented iterated integral = sgn(d h) * (integral over the set)
piece = lambda f: sp.integrate(sp.integrate(f, (T, 0, h * S / d)), (S, 0, d))
ck.zero("star0 half-edge: int |x-x_i|^2 over piece = d^3h/4 + dh^3/12",
        piece(S**2 + T**2) - (d**3 * h / 4 + d * h**3 / 12))
ck.zero("star2 half-edge: int |x-c|^2 over piece = d^3h/12 + dh^3/4",
        piece((S - d)**2 + (T - h)**2) - (d**3 * h / 12 + d * h**3 / 4))
ck.zero("piece signed area = d h / 2", piece(1) - d * h / 2)
# star1: sub-segments [x_i, w(sigma)] (length d) and [w(sigma), c] (length h) are
# perpendicular and meet at w(sigma): |.||.| W2^2 = h * int_0^d s^2 + d * int_0^h t^2
ck.zero("star1 half-edge share: h*int_0^d s^2 ds + d*int_0^h t^2 dt = (d^3h + dh^3)/3",
        h * sp.integrate(S**2, (S, 0, d)) + d * sp.integrate(T**2, (T, 0, h))
        - (d**3 * h + d * h**3) / 3)
ck.zero("identity star0 + star2 = star1 (per half-edge)",
        half_edge_term(d, h, 0) + half_edge_term(d, h, 2) - half_edge_term(d, h, 1))

# ---------------------------------------------------------------- edge factorization
hk, hl, dI, dJ = sp.symbols("h_k h_l d_ij d_ji", real=True)
for p in (0, 1, 2):
    Ee = sum(half_edge_term(dd, hv, p) for dd in (dI, dJ) for hv in (hk, hl))
    q = sp.cancel(Ee / (hk + hl))
    ck.check(f"star{p} edge sum factors as (h_k+h_l)*(...)", sp.denom(q) == 1,
             f"cofactor {sp.factor(q)}")
    a_, b_ = STAR[p]
    cof = a_ * (dI**3 + dJ**3) + b_ * (dI + dJ) * (hk**2 - hk * hl + hl**2)
    ck.zero(f"star{p} cofactor = a_p(d_ij^3+d_ji^3) + b_p L (h_k^2-h_k h_l+h_l^2)", q - cof)

# ---------------------------------------------------------------- equal-weight closed forms
# rational-form triangle energies, zero weights, orientation s: E = sum_e aP+bQ
def tri_energy_rational(Pts, Ws, star, sv):
    a_, b_ = STAR[star]
    tot = 0
    (P0, P1, P2), (w0, w1, w2) = Pts, Ws
    for (Pa, Pb, Po, wa, wb, wo) in [(P0, P1, P2, w0, w1, w2), (P1, P2, P0, w1, w2, w0),
                                     (P2, P0, P1, w2, w0, w1)]:
        uu, vv = sub(Pb, Pa), sub(Po, Pa)
        m = dot(uu, uu)
        al = (m + wa - wb) / 2
        be = (dot(vv, vv) + wa - wo) / 2
        Hh = (be * m - al * dot(uu, vv)) / (sv * cross(uu, vv))
        de = wa - wb
        Pp = Hh * (m**2 + 3 * de**2) / (4 * m)
        Qq = Hh**3 / m
        tot += a_ * Pp + b_ * Qq
    return tot

# WLOG (translation + rotation invariance of the geometric definitions): x_i=(0,0),
# x_j=(p,0), x_k=(q,r); this keeps sympy fast.
pp, qq, rr = sp.symbols("p q r", real=True)
Pi, Pj, Pk = (0, 0), (pp, 0), (qq, rr)
A = cross(sub(Pj, Pi), sub(Pk, Pi))
L2 = pp**2
for sv in (1, -1):
    absA = sv * A
    l2 = [dot(sub(Pj, Pk), sub(Pj, Pk)), dot(sub(Pk, Pi), sub(Pk, Pi)), L2]
    abc2 = l2[0] * l2[1] * l2[2]
    cosprod = (dot(sub(Pj, Pi), sub(Pk, Pi)) * dot(sub(Pi, Pj), sub(Pk, Pj))
               * dot(sub(Pi, Pk), sub(Pj, Pk))) / abc2
    E1 = tri_energy_rational((Pi, Pj, Pk), (0, 0, 0), 1, sv)
    E0 = tri_energy_rational((Pi, Pj, Pk), (0, 0, 0), 0, sv)
    E2 = tri_energy_rational((Pi, Pj, Pk), (0, 0, 0), 2, sv)
    ck.zero(f"equal weights: star1 E(Delta) = (abc)^2/(24 a)  [orientation {sv:+d}]",
            sp.cancel(E1 - abc2 / (12 * absA)))
    ck.zero(f"equal weights: star0 E(Delta) = (abc)^2 (1+2 cosA cosB cosC)/(48 a)  [{sv:+d}]",
            sp.cancel(E0 - abc2 * (1 + 2 * cosprod) / (24 * absA)))
    ck.zero(f"equal weights: star2 E(Delta) = (abc)^2 (1-2 cosA cosB cosC)/(48 a)  [{sv:+d}]",
            sp.cancel(E2 - abc2 * (1 - 2 * cosprod) / (24 * absA)))
# a common weight changes nothing
wc = sp.Symbol("w")
ck.zero("equal (nonzero) weights give the same star1 triangle energy",
        sp.cancel(tri_energy_rational((Pi, Pj, Pk), (wc, wc, wc), 1, 1)
                  - tri_energy_rational((Pi, Pj, Pk), (0, 0, 0), 1, 1)))
# rational form vs geometric definition, generic weights, at rational points
import random
random.seed(5)
for trial in range(3):
    pts = [(R(random.randint(-9, 9), random.randint(1, 4)), R(random.randint(-9, 9), random.randint(1, 4)))
           for _ in range(3)]
    if cross(sub(pts[1], pts[0]), sub(pts[2], pts[0])) == 0:
        continue
    ws = [R(random.randint(-5, 5), random.randint(1, 3)) for _ in range(3)]
    sv = sgn_num(cross(sub(pts[1], pts[0]), sub(pts[2], pts[0])))
    for p in (0, 1, 2):
        geo = sum(E for E, _, _ in tri_edge_terms(pts, ws, (0, 1, 2), p).values())
        rat = tri_energy_rational(pts, ws, p, sv)
        ck.zero(f"star{p} triangle energy: geometric definition = rational form (trial {trial})",
                sp.radsimp(geo - rat))

# ---------------------------------------------------------------- reference values
def tri_vals(pts):
    return [sp.nsimplify(sp.radsimp(sp.simplify(
        sum(E for E, _, _ in tri_edge_terms(pts, [0, 0, 0], (0, 1, 2), p).values()))))
        for p in (0, 1, 2)]

rv = tri_vals([(0, 0), (1, 0), (0, 1)])
ck.check("unit right triangle star0,1,2 = 1/12, 1/6, 1/12", rv == [R(1, 12), R(1, 6), R(1, 12)], str(rv))
r3 = sp.sqrt(3)
ev = tri_vals([(0, 0), (1, 0), (R(1, 2), r3 / 2)])
ck.check("equilateral side 1 star0,1,2 = 5sqrt3/144, sqrt3/18, sqrt3/48",
         all(sp.simplify(a - b) == 0 for a, b in zip(ev, [5 * r3 / 144, r3 / 18, r3 / 48])), str(ev))

# Fig 5.1 mesh
P = [(0, -1), (0, 1), (4, 0), (8, 0), (6, 0)]
P = [(R(a), R(b)) for a, b in P]
W = [0] * 5
T = [(0, 1, 2), (1, 2, 4), (0, 2, 4), (1, 4, 3), (0, 4, 3)]
fv, tv = {}, {}
for p in (0, 1, 2):
    fv[p], tv[p], edges = energies(P, W, T, p, boundary="theory")
ck.check("Fig5.1 signed f_0 = -7547/16", fv[0] == R(-7547, 16), str(fv[0]))
ck.check("Fig5.1 signed f_1 = 8187/8", fv[1] == R(8187, 8), str(fv[1]))
ck.check("Fig5.1 signed f_2 = 23921/16", fv[2] == R(23921, 16), str(fv[2]))
ck.check("Fig5.1 t_1 (boundary policy theory) = 1258787/8", tv[1] == R(1258787, 8), str(tv[1]))
_, t1_signed, _ = energies(P, W, T, 1, boundary="signed")
_, t1_pos, _ = energies(P, W, T, 1, boundary="positive-only")
print(f"INFO Fig5.1 t_1 with boundary 'signed' = {t1_signed}, 'positive-only' = {t1_pos};"
      f" t_0(theory) = {tv[0]}, t_2(theory) = {tv[2]}")
fbar, tbar, _ = energies(P, W, T, 1, normalize="a2", boundary="theory")
ck.check("Fig5.1 HOT-bar f_1 = 1012.0859375 (= 129547/128)", fbar == R(1012.0859375), f"{fbar} = {float(fbar)}")
print(f"INFO Fig5.1 HOT-bar t_1 (theory) = {tbar} = {float(tbar)}")
neg = []
_, _, edges1 = energies(P, W, T, 1, boundary="theory")
for e, lst in edges1.items():
    H = sum(hv for _, hv in lst)
    S_ = sum(E for E, _ in lst)
    tag = "boundary" if len(lst) == 1 else "interior"
    print(f"INFO Fig5.1 edge {sorted(e)} ({tag}): sum h = {sp.nsimplify(sp.radsimp(H))}, "
          f"edge E_1 = {sp.nsimplify(sp.radsimp(S_))}")
    if sgn_num(H) < 0:
        neg.append((sorted(e), tag))
ck.check("Fig5.1: exactly two edges with negative h, both on the hull (C5 witness)",
         len(neg) == 2 and all(t_ == "boundary" for _, t_ in neg), str(neg))
ck.check("Fig5.1: f_0 + f_2 = f_1", fv[0] + fv[2] == fv[1])

sys.exit(ck.done())
