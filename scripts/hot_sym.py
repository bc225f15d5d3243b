"""Shared exact definitions for the proofs/ scripts (SPEC §2-3), written from the
*geometric* definitions (solve for the weighted circumcenter, measure signed distances),
not from the rational form, so that the scripts can check one against the other.

Pure sympy; no numpy/scipy needed.  Import with `from hot_sym import *`.
"""
import sympy as sp

R = sp.Rational

# coefficients (a_p, b_p) of a half-edge term a_p d^3 h + b_p d h^3 for star p
STAR = {0: (R(1, 4), R(1, 12)), 1: (R(1, 3), R(1, 3)), 2: (R(1, 12), R(1, 4))}


def cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1]


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1])


def weighted_circumcenter(xi, xj, xk, wi, wj, wk):
    """Solve 2c.(xj-xi) = |xj|^2-|xi|^2-wj+wi and the same with k (SPEC §2)."""
    cx, cy = sp.symbols("c_x c_y")
    eqs = [
        sp.Eq(2 * (cx * (xj[0] - xi[0]) + cy * (xj[1] - xi[1])),
              dot(xj, xj) - dot(xi, xi) - wj + wi),
        sp.Eq(2 * (cx * (xk[0] - xi[0]) + cy * (xk[1] - xi[1])),
              dot(xk, xk) - dot(xi, xi) - wk + wi),
    ]
    s = sp.solve(eqs, [cx, cy], dict=True)[0]
    return (sp.cancel(s[cx]), sp.cancel(s[cy]))


def sgn_num(x):
    """sign of a number that sympy can decide"""
    return sp.sign(sp.nsimplify(x))


def geo_d_h(xi, xj, xk, wi, wj, wk, c=None, orient=None):
    """Geometric d_ij (signed, along x_i -> x_j) and h_k (signed distance from the line
    of e_ij to c, positive iff c is on x_k's side).  `orient` = sign of cross(u, v); if
    None it is computed numerically (needs numeric positions)."""
    if c is None:
        c = weighted_circumcenter(xi, xj, xk, wi, wj, wk)
    u = sub(xj, xi)
    v = sub(xk, xi)
    L = sp.sqrt(dot(u, u))
    p = sub(c, xi)
    d = dot(p, u) / L  # projection of c - x_i on e_hat
    if orient is None:
        orient = sgn_num(cross(u, v))
    h = orient * cross(u, p) / L  # + toward x_k
    return d, h, L, c


def half_edge_term(d, h, star):
    a, b = STAR[star]
    return a * d**3 * h + b * d * h**3


def tri_edge_terms(P, W, tri, star, orient=None):
    """Returns {frozenset(edge): (E_p(sigma, Delta), h, L)} for the three edges of a
    triangle; E_p(sigma,Delta) = sum of the two half-edge terms of sigma in Delta."""
    out = {}
    i, j, k = tri
    c = weighted_circumcenter(P[i], P[j], P[k], W[i], W[j], W[k])
    for (a, b, o) in [(i, j, k), (j, k, i), (k, i, j)]:
        d_ab, h, L, _ = geo_d_h(P[a], P[b], P[o], W[a], W[b], W[o], c=c, orient=orient)
        d_ba = L - d_ab
        # consistency: the reverse half-edge computed from (2.1) directly
        E = half_edge_term(d_ab, h, star) + half_edge_term(d_ba, h, star)
        out[frozenset((a, b))] = (E, h, L)
    return out


def area(P, tri):
    i, j, k = tri
    return sp.Abs(cross(sub(P[j], P[i]), sub(P[k], P[i]))) / 2


def energies(P, W, T, star, normalize=None, boundary="signed"):
    """f_{p,2} and t_{p,2} (SPEC §3) on a labeled abstract triangulation.
    normalize: None, 'a2' (HOT-bar) or 'a1'.  boundary policy for t: 'theory',
    'signed', 'positive-only'; f always uses 'signed' unless told otherwise."""
    edges = {}
    f = 0
    for tri in T:
        a = area(P, tri)
        nf = {None: 1, "a2": 1 / a**2, "a1": 1 / a}[normalize]
        for e, (E, h, L) in tri_edge_terms(P, W, tri, star).items():
            edges.setdefault(e, []).append((E * nf, h))
            f += E * nf
    t = 0
    for e, lst in edges.items():
        S = sum(E for E, _ in lst)
        H = sum(h for _, h in lst)
        sg = sgn_num(H)
        if len(lst) == 1:
            if boundary == "signed":
                sg = 1
            elif boundary == "positive-only":
                sg = 1 if sg > 0 else 0
        t += sg * S
    return sp.nsimplify(sp.radsimp(sp.simplify(f))), sp.nsimplify(sp.radsimp(sp.simplify(t))), edges


class Checker:
    def __init__(self, name):
        self.name = name
        self.fails = 0
        self.n = 0

    def check(self, label, ok, detail=""):
        self.n += 1
        if ok:
            print(f"PASS {label}" + (f"  [{detail}]" if detail else ""))
        else:
            self.fails += 1
            print(f"FAIL {label}" + (f"  [{detail}]" if detail else ""))

    def zero(self, label, expr, detail=""):
        r = sp.cancel(sp.together(sp.expand(expr)))
        if r != 0 and not r.free_symbols:
            r = sp.nsimplify(sp.radsimp(sp.simplify(r)))
        z = r == 0
        self.check(label, z, detail if z else f"residual {r}")

    def done(self):
        print(f"--- {self.name}: {self.n - self.fails}/{self.n} PASS, {self.fails} FAIL")
        return 1 if self.fails else 0
