#!/usr/bin/env python3
"""C3: |sigma| |*sigma| W2^2(mu_sigma, mu_*sigma) equals the theory-based edge term
sgn(h_k+h_l)/3 (d_ij^3 h_k + d_ij h_k^3 + d_ji^3 h_k + d_ji h_k^3 + same with h_l).
Symbolic proof of the identity, the readings of *sigma, the folded case, the boundary
case, and an exact discrete-transport check on real 2D geometry.  Prints PASS/FAIL.
Run: python3 scripts/c3_transport.py
"""
import sys, os, itertools
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from hot_sym import *

ck = Checker("c3_transport")
L, dij, hk, hl, S, T = sp.symbols("L d_ij h_k h_l s t", real=True)
dji = L - dij
formula = (dij**3 * hk + dij * hk**3 + dji**3 * hk + dji * hk**3
           + dij**3 * hl + dij * hl**3 + dji**3 * hl + dji * hl**3) / 3
int_sigma = sp.integrate(S**2, (S, -dij, dji))  # sigma = [-d_ij, d_ji] around x0=w(sigma)
ck.zero("int_sigma s^2 ds = (d_ij^3 + d_ji^3)/3 for any signs of d (needs only L>0)",
        int_sigma - (dij**3 + dji**3) / 3)

# set reading: *sigma = segment between c_k (t=h_k) and c_l (t=-h_l)
def transport_set(hk_, hl_, sgn):
    lo, hi = (-hl_, hk_) if sgn > 0 else (hk_, -hl_)
    length = hi - lo
    return length * int_sigma + L * sp.integrate(T**2, (T, lo, hi))

ck.zero("set reading, h_k+h_l > 0: |s||*s|W2^2 = +formula", transport_set(hk, hl, +1) - formula)
ck.zero("set reading, h_k+h_l < 0: |s||*s|W2^2 = -formula", transport_set(hk, hl, -1) + formula)
ck.zero("formula = (L/3)(h_k+h_l)[d_ij^2 - d_ij d_ji + d_ji^2 + h_k^2 - h_k h_l + h_l^2]",
        formula - L / 3 * (hk + hl) * (dij**2 - dij * dji + dji**2 + hk**2 - hk * hl + hl**2))
# boundary edge: *sigma = [w(sigma), c], t in [0,h] or [h,0]
hb = sp.Symbol("h", real=True)
fb = (dij**3 * hb + dij * hb**3 + dji**3 * hb + dji * hb**3) / 3
for sg in (1, -1):
    lo, hi = (0, hb) if sg > 0 else (hb, 0)
    val = (hi - lo) * int_sigma + L * sp.integrate(T**2, (T, lo, hi))
    ck.zero(f"boundary edge, sgn(h)={sg:+d}: |s||*s|W2^2 = sgn(h)*formula", val - sg * fb)

# concatenation-as-measure reading (lengths add, overlaps counted twice)
def transport_concat(hk_, hl_):
    return (abs(hk_) + abs(hl_)) * int_sigma + L * (abs(hk_)**3 + abs(hl_)**3) / 3

num = {L: 2, dij: R(1, 2)}
for (a, b) in [(3, 1), (-3, -1), (3, -1), (-1, 3), (R(1, 2), -R(1, 2))]:
    f_ = (sp.sign(a + b) * formula).subs(num).subs({hk: a, hl: b})
    cc = transport_concat(R(a), R(b)).subs(num)
    same = sp.simplify(f_ - cc) == 0
    expect = (a * b >= 0)
    ck.check(f"concatenation reading agrees iff h_k h_l >= 0: (h_k,h_l)=({a},{b})", same == expect,
             f"formula*sgn={f_}, concat={cc}")

# ---------------------------------------------------------------- real 2D geometry
def quad_edge(P, W, i, j, k, l):
    """returns dict with circumcenters, d_ij, h_k, h_l (SPEC conventions) and whether the
    pair is folded (x_k, x_l on the same side of the line of sigma)."""
    ck_ = weighted_circumcenter(P[i], P[j], P[k], W[i], W[j], W[k])
    cl_ = weighted_circumcenter(P[i], P[j], P[l], W[i], W[j], W[l])
    d1, h_k, Ls, _ = geo_d_h(P[i], P[j], P[k], W[i], W[j], W[k], c=ck_)
    d2, h_l, _, _ = geo_d_h(P[i], P[j], P[l], W[i], W[j], W[l], c=cl_)
    u = sub(P[j], P[i])
    folded = sgn_num(cross(u, sub(P[k], P[i]))) == sgn_num(cross(u, sub(P[l], P[i])))
    return dict(ck=ck_, cl=cl_, d_ij=d1, d_ij2=d2, hk=h_k, hl=h_l, L=Ls, folded=folded)

def discrete_W2sq_all_perms(X, Y):
    """exact costs (1/n) sum |x_a - y_pi(a)|^2 over all permutations pi"""
    n = len(X)
    costs = set()
    for perm in itertools.permutations(range(n)):
        costs.add(sp.nsimplify(sum(dot(sub(X[a], Y[perm[a]]), sub(X[a], Y[perm[a]])) for a in range(n)) / n))
    return costs

def midpoints(p, q, n):
    return [(p[0] + (q[0] - p[0]) * R(2 * m + 1, 2 * n), p[1] + (q[1] - p[1]) * R(2 * m + 1, 2 * n)) for m in range(n)]

def edge_formula(dd, L_, hs, sgn_):
    return sgn_ * sum((dd**3 * h_ + dd * h_**3 + (L_ - dd)**3 * h_ + (L_ - dd) * h_**3) for h_ in hs) / 3

cases = [
    ("regular (Delaunay) quad", [(0, 0), (2, 0), (R(1, 2), 1), (R(3, 2), -R(3, 2))], [0, 0, 0, 0]),
    ("non-regular quad, h_k+h_l<0", [(0, 0), (2, 0), (1, R(1, 3)), (R(6, 5), -R(1, 4))], [0, 0, 0, 0]),
    ("weights, w(sigma) outside sigma (d_ij<0)", [(0, 0), (1, 0), (R(1, 3), 1), (R(2, 3), -1)], [0, 3, 1, R(1, 2)]),
    ("weights, h_k, h_l opposite signs", [(0, 0), (2, 0), (R(1, 2), R(1, 5)), (R(3, 2), -2)], [0, 0, R(1, 2), 0]),
]
n = 6
for name, P, W in cases:
    P = [(R(a), R(b)) for a, b in P]
    W = [R(w) for w in W]
    q = quad_edge(P, W, 0, 1, 2, 3)
    ck.check(f"C2 on '{name}': both circumcenters project to the same w(sigma)",
             sp.simplify(q["d_ij"] - q["d_ij2"]) == 0)
    X = midpoints(P[0], P[1], n)
    Y = midpoints(q["ck"], q["cl"], n)  # *sigma as the segment between the circumcenters
    costs = discrete_W2sq_all_perms(X, Y)
    ck.check(f"'{name}': all {len(list(itertools.permutations(range(n))))} couplings of the "
             f"n={n} discretization have the same cost", len(costs) == 1, str(costs))
    W2d = costs.pop()
    len_star = sp.sqrt(dot(sub(q["ck"], q["cl"]), sub(q["ck"], q["cl"])))
    Ls = q["L"]
    # midpoint rule on a quadratic: discrete mean = continuous mean - len^2/(12 n^2)
    W2c = W2d + (Ls**2 + len_star**2) / (12 * n**2)
    lhs = sp.radsimp(Ls * len_star * W2c)
    sg = sgn_num(q["hk"] + q["hl"])
    rhs = edge_formula(q["d_ij"], Ls, [q["hk"], q["hl"]], sg)
    ck.check(f"'{name}': |s||*s|W2^2 from discrete transport = sgn(h_k+h_l)*formula "
             f"(d_ij={sp.nsimplify(sp.radsimp(q['d_ij']))}, h_k={sp.nsimplify(sp.radsimp(q['hk']))}, "
             f"h_l={sp.nsimplify(sp.radsimp(q['hl']))})",
             sp.simplify(lhs - rhs) == 0, f"{sp.N(lhs)} vs {sp.N(rhs)}")

# folded pair: x_k and x_l on the same side of sigma
P = [(R(0), R(0)), (R(2), R(0)), (R(1, 2), R(1)), (R(3, 2), R(1, 3))]
W = [0, 0, 0, 0]
q = quad_edge(P, W, 0, 1, 2, 3)
ck.check("folded example is folded", q["folded"])
len_star = sp.sqrt(dot(sub(q["ck"], q["cl"]), sub(q["ck"], q["cl"])))
Ls = q["L"]
X = midpoints(P[0], P[1], n); Y = midpoints(q["ck"], q["cl"], n)
costs = discrete_W2sq_all_perms(X, Y)
W2c = costs.pop() + (Ls**2 + len_star**2) / (12 * n**2)
geo = sp.radsimp(Ls * len_star * W2c)
f_sgn = edge_formula(q["d_ij"], Ls, [q["hk"], q["hl"]], sgn_num(q["hk"] + q["hl"]))
f_flip = edge_formula(q["d_ij"], Ls, [q["hk"], -q["hl"]], sgn_num(q["hk"] - q["hl"]))
ck.check("folded pair: geometric |s||*s|W2^2 != sgn(h_k+h_l)*formula (C3 needs 'not folded')",
         sp.simplify(geo - f_sgn) != 0, f"geo={sp.N(geo)}, t-term={sp.N(f_sgn)}")
ck.check("folded pair: geometric value = formula with h_l -> -h_l (heights w.r.t. one normal)",
         sp.simplify(geo - f_flip) == 0, f"{sp.N(geo)} vs {sp.N(f_flip)}")

# boundary edge, real geometry (one triangle, *sigma = [w(sigma), c])
for name, P, W in [("boundary h>0", [(0, 0), (2, 0), (R(1, 2), 1)], [0, 0, 0]),
                   ("boundary h<0", [(0, 0), (2, 0), (R(1, 2), R(1, 4))], [0, 0, 0]),
                   ("boundary h<0 with weights", [(0, 0), (1, 0), (R(1, 3), 1)], [0, 1, 3])]:
    P = [(R(a), R(b)) for a, b in P]
    W = [R(w) for w in W]
    c = weighted_circumcenter(P[0], P[1], P[2], *W)
    d_, h_, Ls, _ = geo_d_h(P[0], P[1], P[2], *W, c=c)
    wsig = (P[0][0] + d_ * (P[1][0] - P[0][0]) / Ls, P[0][1] + d_ * (P[1][1] - P[0][1]) / Ls)
    X = midpoints(P[0], P[1], n); Y = midpoints(wsig, c, n)
    costs = discrete_W2sq_all_perms(X, Y)
    len_star = sp.Abs(h_)
    W2c = costs.pop() + (Ls**2 + len_star**2) / (12 * n**2)
    lhs = sp.radsimp(Ls * len_star * W2c)
    rhs = edge_formula(d_, Ls, [h_], sgn_num(h_))
    ck.check(f"'{name}' (h={sp.nsimplify(h_)}): |s||*s|W2^2 = sgn(h)*formula", sp.simplify(lhs - rhs) == 0,
             f"{sp.N(lhs)} vs {sp.N(rhs)}")

sys.exit(ck.done())
