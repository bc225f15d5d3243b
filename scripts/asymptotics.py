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
r3 = sp.sqrt(3)
ring = [(sp.cos(sp.pi * k / 3), sp.sin(sp.pi * k / 3)) for k in range(6)]
Pts = [(sp.Integer(0), sp.Integer(0))] + [(sp.nsimplify(a), sp.nsimplify(b)) for a, b in ring]
Ws = [0] + [R(1, 2)] * 6
Tri = [(0, 1 + k, 1 + (k + 1) % 6) for k in range(6)]
_, _, edges = energies(Pts, Ws, Tri, 1)
loc = all(sgn_num(sum(h for _, h in lst)) >= 0 for e, lst in edges.items() if len(lst) == 2)
ck.check("hexagon fan (centre w=0, ring w=1/2) is locally regular at every interior edge "
         "(h_k+h_l >= 0; convex hull boundary => regular)", loc)
mid = ((Pts[1][0] + Pts[2][0]) / 2, (Pts[1][1] + Pts[2][1]) / 2)  # midpoint of link edge 1-2
vals = []
for e10 in (1, 2, 3, 4):
    delta = R(1, 10**e10)
    lam = 1 - delta / (r3 / 2)   # move centre toward the midpoint; distance to the edge = delta
    P2 = [(mid[0] * lam, mid[1] * lam)] + Pts[1:]
    fb, _, _ = energies(P2, Ws, Tri, 1, normalize="a2")
    fb2, _, _ = energies(P2, Ws, Tri, 2, normalize="a2")
    vals.append((delta, sp.N(fb), sp.N(fb2)))
    print(f"INFO delta={delta}: HOT-bar f_1 = {sp.N(fb, 8)}, HOT-bar f_2 = {sp.N(fb2, 8)}")
import math
sl1 = math.log(abs(vals[-1][1]) / abs(vals[-2][1])) / math.log(float(vals[-1][0] / vals[-2][0]))
sl2 = math.log(abs(vals[-1][2]) / abs(vals[-2][2])) / math.log(float(vals[-1][0] / vals[-2][0]))
ck.check("C13 counterexample: HOT-bar star1 -> -infinity toward a link-edge midpoint (slope -3)",
         vals[-1][1] < 0 and abs(sl1 + 3) < 0.05, f"log-log slope {sl1:.4f}")
ck.check("same approach: HOT-bar star2 -> +infinity (slope -3)", vals[-1][2] > 0 and abs(sl2 + 3) < 0.05,
         f"log-log slope {sl2:.4f}")
sys.exit(ck.done())
