#!/usr/bin/env python3
"""Blow-up exponents for C9, C10, C11, C13 (proofs/C9.md ... C13.md).
Exact series of one triangle's energies as its apex (c, y) approaches the line of the
edge (0,0)-(L,0), general weights; plus a concrete C13 counterexample (regular
hexagon fan, centre weight 0, ring weights 1/2).  Prints PASS/FAIL.
"""
import sys, os
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from hot_sym import *
ck = Checker("asymptotics")
c, y, L = sp.symbols("c y L", positive=True)
w0, w1, w2 = sp.symbols("w0 w1 w2", real=True)

def edge_terms(star, pts, ws):
    a_, b_ = STAR[star]; out = []
    for (i, j, k) in [(0, 1, 2), (1, 2, 0), (2, 0, 1)]:
        u, v = sub(pts[j], pts[i]), sub(pts[k], pts[i]); m = dot(u, u)
        al = (m + ws[i] - ws[j]) / 2; be = (dot(v, v) + ws[i] - ws[k]) / 2
        H = (be * m - al * dot(u, v)) / sp.Abs(cross(u, v)); dl = ws[i] - ws[j]
        out.append(a_ * H * (m**2 + 3 * dl**2) / (4 * m) + b_ * H**3 / m)
    return out

pts = [(0, 0), (L, 0), (c, y)]
p = L * c * (c - L) - w0 * (c - L) + w1 * c - w2 * L      # [M] Thm 6.2, s_i=0, s_j=L
q = c * (c - L)
E = {st: sp.cancel(sum(edge_terms(st, pts, [w0, w1, w2]))) for st in (0, 1, 2)}
for st in (0, 1, 2):
    ck.check(f"star{st}: triangle energy has only a simple pole in y (|A|^-3, |A|^-2 cancel)",
             sp.limit(E[st] * y**2, y, 0) == 0)
ck.zero("f_1(Delta) ~ p^3 / (12 L^2 q y)", sp.limit(E[1] * y, y, 0) - p**3 / (12 * L**2 * q))
ck.zero("f_2(Delta) ~ p^2 / (8 L y)", sp.limit(E[2] * y, y, 0) - p**2 / (8 * L))
ck.zero("f_0(Delta) ~ p^2 (2p - 3 L q) / (24 L^2 q y)", sp.limit(E[0] * y, y, 0) - p**2 * (2 * p - 3 * L * q) / (24 * L**2 * q))
et = [sp.cancel(e) for e in edge_terms(1, pts, [w0, w1, w2])]
for e, ell, name in zip(et, [L, (c - L), -c], ["axis edge", "edge (L,0)-(c,y)", "edge (c,y)-(0,0)"]):
    ck.zero(f"star1 edge term of {name} ~ (+-ell) p^3/(24 L^3 y^3)", sp.limit(e * y**3, y, 0) - ell * p**3 / (24 * L**3))
# h over the axis edge: (p(x) + L y^2)/(2 L y)
xx = sp.Symbol("x", real=True)
_, hgeo, _, _ = geo_d_h((0, 0), (L, 0), (xx, y), w0, w1, w2, orient=1)
ck.zero("h_k over the axis edge = (p_ij(x) + L y^2)/(2 L y)", hgeo - (p.subs(c, xx) + L * y**2) / (2 * L * y))

# ---- C13 counterexample: hexagon fan, centre weight 0, ring weights 1/2 (a regular mesh)
# evaluated with the (verified) rational form in 60-digit mpmath arithmetic for speed
import mpmath as mp
mp.mp.dps = 60
def tri_E(pts, ws, star, norm):
    a_, b_ = (float(STAR[star][0]), float(STAR[star][1]))
    a_, b_ = mp.mpf(STAR[star][0].p) / STAR[star][0].q, mp.mpf(STAR[star][1].p) / STAR[star][1].q
    tot = 0; hs = {}
    for (i, j, k) in [(0, 1, 2), (1, 2, 0), (2, 0, 1)]:
        u, v = sub(pts[j], pts[i]), sub(pts[k], pts[i]); m = dot(u, u)
        al = (m + ws[i] - ws[j]) / 2; be = (dot(v, v) + ws[i] - ws[k]) / 2
        Hh = (be * m - al * dot(u, v)) / abs(cross(u, v)); dl = ws[i] - ws[j]
        tot += a_ * Hh * (m**2 + 3 * dl**2) / (4 * m) + b_ * Hh**3 / m
        hs[frozenset((i, j))] = Hh / mp.sqrt(m)
    ar = abs(cross(sub(pts[1], pts[0]), sub(pts[2], pts[0]))) / 2
    return (tot / ar**2 if norm else tot), hs
ring = [(mp.cos(mp.pi * k / 3), mp.sin(mp.pi * k / 3)) for k in range(6)]
Ws = [mp.mpf(0)] + [mp.mpf(1) / 2] * 6
Tri = [(0, 1 + k, 1 + (k + 1) % 6) for k in range(6)]
def mesh(P, star, norm):
    tot = 0; hsum = {}
    for t in Tri:
        E_, hs = tri_E([P[q] for q in t], [Ws[q] for q in t], star, norm)
        tot += E_
        for e, hv in hs.items():
            ge = frozenset(t[q] for q in e)
            hsum[ge] = hsum.get(ge, 0) + hv
    return tot, hsum
P0 = [(mp.mpf(0), mp.mpf(0))] + ring
_, hsum = mesh(P0, 1, False)
interior = [e for e in hsum if 0 in e]
ck.check("hexagon fan (centre w=0, ring w=1/2): every interior edge has h_k+h_l > 0 "
         "(locally regular, C5 lemma; boundary = hull => regular)", all(hsum[e] > 0 for e in interior))
mid = ((ring[0][0] + ring[1][0]) / 2, (ring[0][1] + ring[1][1]) / 2)
vals = []
for e10 in (2, 3, 4, 5):
    delta = mp.mpf(10)**(-e10)
    lam = 1 - delta / (mp.sqrt(3) / 2)
    P2 = [(mid[0] * lam, mid[1] * lam)] + ring
    fb1, _ = mesh(P2, 1, True); fb2, _ = mesh(P2, 2, True)
    vals.append((delta, fb1, fb2))
    print(f"INFO delta=1e-{e10}: HOT-bar f_1 = {mp.nstr(fb1, 10)}, HOT-bar f_2 = {mp.nstr(fb2, 10)}")
sl1 = mp.log(abs(vals[-1][1] / vals[-2][1])) / mp.log(vals[-1][0] / vals[-2][0])
sl2 = mp.log(abs(vals[-1][2] / vals[-2][2])) / mp.log(vals[-1][0] / vals[-2][0])
# predicted leading coefficient p^3/(3 L^4 q) at c=1/2, L=1: p=1/4, q=-1/4 -> -1/48
ck.check("C13 counterexample: HOT-bar star1 -> -infinity toward a link-edge midpoint (slope -3)",
         vals[-1][1] < 0 and abs(sl1 + 3) < 0.01, f"log-log slope {mp.nstr(sl1, 6)}; delta^3*f = {mp.nstr(vals[-1][1]*vals[-1][0]**3, 8)} (predicted -1/48 = -0.0208333)")
ck.check("same approach: HOT-bar star2 -> +infinity (slope -3)", vals[-1][2] > 0 and abs(sl2 + 3) < 0.01,
         f"log-log slope {mp.nstr(sl2, 6)}; delta^3*f = {mp.nstr(vals[-1][2]*vals[-1][0]**3, 8)} (predicted p^2/(2L^3) = 1/32)")
# C6 witness: single triangle (a regular triangulation), weights (1,1,0), apex near (1/2, 0)
Et, _ = tri_E([(mp.mpf(0), mp.mpf(0)), (mp.mpf(1), mp.mpf(0)), (mp.mpf(1) / 2, mp.mpf(10)**-3)],
              [mp.mpf(1), mp.mpf(1), mp.mpf(0)], 1, False)
ck.check("C6 witness: single weighted triangle (w=1,1,0, apex (1/2,1e-3)) has f_1 < 0", Et < 0,
         f"f_1 = {mp.nstr(Et, 8)}, predicted p^3/(12 L^2 q y) = {mp.nstr(mp.mpf(27)/64/(12*(-0.25)*1e-3), 8)}")
sys.exit(ck.done())
