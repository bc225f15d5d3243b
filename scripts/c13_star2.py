#!/usr/bin/env python3
"""Symbolic check of the star2 identity behind C13 (proofs/C13.md, half_edge_integrals.md):
the chain argument step by step and E_2 = a sum(l^2)/36 + a|g-c|^2, any weights, both
orientations; and the degree <= 2 in the weights. Prints PASS/FAIL lines, exit 1 on any FAIL.
Slow (minutes): not among the fast CAS checks that scripts/test.sh runs.
Run: python3 scripts/c13_star2.py   (sympy >= 1.12)
"""
import sys, os
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from hot_sym import *

ck = Checker("c13_star2")
qq, rr = sp.symbols("q r", real=True)
wi, wj, wk = sp.symbols("w_i w_j w_k", real=True)

# ---------------------------------------------------------------- C13: the star2 identity
# E_2(Delta) = a sum(l^2)/36 + a |g - c|^2 for any weights and both orientations, by the chain
# argument of proofs/half_edge_integrals.md: (i) each local piece integral d^3h/12 + dh^3/4 is
# the orientation sign times the integral of |x-c|^2 over the oriented global triangle
# (x_a, w(e_ab), c); (ii) an edge's two pieces make the oriented triangle (x_a, x_b, c), since
# w(e_ab) lies on the edge's line, so the edge's two star2 terms are sign x that integral;
# (iii) the three make the oriented triangle (x_i, x_j, x_k); (iv) the parallel-axis theorem.
# WLOG x_i = (0,0), x_j = (1,0), x_k = (q,r): the definitions are Euclidean invariants and scale
# as C12 (x -> s x, w -> s^2 w); the weights stay symbolic. d = D/L and h = Hc/L with D, Hc
# rational, so every expression is rational (no square roots), and each check involves one edge
# at a time (one denominator L^2), which keeps sympy fast.
def oriented_int_sq(P0, P1, P2, cc):
    """integral of |x - cc|^2 over the oriented triangle (P0, P1, P2): signed area times the
    mean over the edge midpoints (exact for quadratics)"""
    mids = [((Pa[0] + Pb[0]) / 2, (Pa[1] + Pb[1]) / 2) for Pa, Pb in ((P0, P1), (P1, P2), (P2, P0))]
    f = lambda m: dot(sub(m, cc), sub(m, cc))
    return cross(sub(P1, P0), sub(P2, P0)) / 2 * sum(f(m) for m in mids) / 3

is_zero = lambda e: sp.expand(sp.numer(sp.together(e))) == 0  # a rational function is 0 iff its numerator is
Tp = ((0, 0), (1, 0), (qq, rr))
Wt = (wi, wj, wk)
c2 = weighted_circumcenter(*Tp, *Wt)
star2_dh = lambda D, Hc, L2_: (D**3 * Hc / 12 + D * Hc**3 / 4) / L2_**2  # d^3h/12 + dh^3/4
g = (sum(P_[0] for P_ in Tp) / 3, sum(P_[1] for P_ in Tp) / 3)
sum_l2 = sum(dot(sub(Tp[x], Tp[y]), sub(Tp[x], Tp[y])) for x, y in ((0, 1), (1, 2), (2, 0)))
for sv in (1, -1):
    A_ = cross(sub(Tp[1], Tp[0]), sub(Tp[2], Tp[0]))
    a_ = sv * A_ / 2
    ok_piece, ok_edge, edge_chain = True, True, 0
    for (ia, ib) in ((0, 1), (1, 2), (2, 0)):
        Pa_, Pb_ = Tp[ia], Tp[ib]
        uu = sub(Pb_, Pa_)
        L2_ = dot(uu, uu)
        D = dot(sub(c2, Pa_), uu)          # d_ab = D / L
        Hc = sv * cross(uu, sub(c2, Pa_))  # h = Hc / L, + toward the third vertex
        wpt = (Pa_[0] + D * uu[0] / L2_, Pa_[1] + D * uu[1] / L2_)  # w(e_ab)
        ok_piece &= is_zero(sv * oriented_int_sq(Pa_, wpt, c2, c2) - star2_dh(D, Hc, L2_))
        ok_piece &= is_zero(sv * oriented_int_sq(wpt, Pb_, c2, c2) - star2_dh(L2_ - D, Hc, L2_))
        edge_int = oriented_int_sq(Pa_, Pb_, c2, c2)
        ok_edge &= is_zero(star2_dh(D, Hc, L2_) + star2_dh(L2_ - D, Hc, L2_) - sv * edge_int)
        edge_chain += edge_int
    ck.check(f"C13 chain (i): each star2 piece term = orientation x integral over (x_a, w(e_ab), c)  [{sv:+d}]", ok_piece)
    ck.check(f"C13 chain (ii): an edge's two star2 terms = orientation x integral over (x_a, x_b, c)  [{sv:+d}]", ok_edge)
    ck.check(f"C13 chain (iii): the three (x_a, x_b, c) make the oriented triangle (x_i, x_j, x_k)  [{sv:+d}]",
             is_zero(edge_chain - oriented_int_sq(*Tp, c2)))
    rhs = a_ * sum_l2 / 36 + a_ * dot(sub(g, c2), sub(g, c2))
    ck.check(f"C13 star2 (iv): E_2 = orientation x integral over (x_i,x_j,x_k) = a sum(l^2)/36 + a|g-c|^2  [{sv:+d}]",
             is_zero(sv * edge_chain - rhs))
# degree <= 2 in the weights: c is affine in w, so |g - c|^2 is quadratic
ck.check("C13 degree: the weighted circumcenter is affine in the weights",
         all(is_zero(sp.diff(cc_, x_, y_)) for cc_ in c2 for x_ in Wt for y_ in Wt))
E2w = sp.together(a_ * sum_l2 / 36 + a_ * dot(sub(g, c2), sub(g, c2)))
ck.check("C13 degree: a sum(l^2)/36 + a|g-c|^2 (= E_2) is a polynomial of degree 2 in the weights",
         not (set(Wt) & sp.denom(E2w).free_symbols) and sp.Poly(sp.numer(E2w), *Wt).total_degree() == 2)

sys.exit(ck.done())
