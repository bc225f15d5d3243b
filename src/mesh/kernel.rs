//! The kernel of a vertex's patch: the positions from which the whole link is visible.

use super::{LabeledMesh, VertexId};
use crate::scalar::Scalar;
use std::cmp::Ordering;

/// A convex polygon, counter-clockwise, with collinear and repeated vertices removed.
#[derive(Clone, Debug, PartialEq)]
pub struct KernelPolygon<S> {
    /// The corners, counter-clockwise.
    pub vertices: Vec<[S; 2]>,
}

/// The kernel of `v`'s patch: the intersection of the half-planes of its link edges, computed by
/// clipping the patch polygon (which contains the kernel) against each half-plane. Exact when `S`
/// is. Returns `None` when the link is not a single path or cycle.
pub fn kernel_polygon<S: Scalar>(mesh: &LabeledMesh, v: VertexId) -> Option<KernelPolygon<S>> {
    let patch = mesh.patch(v);
    let ring = patch.link_cycle.as_ref()?;
    let p = |u: VertexId| mesh.point(u).map(S::from_f64);
    let mut poly: Vec<[S; 2]> = ring.iter().map(|&u| p(u)).collect();
    if !patch.interior {
        poly.push(p(v));
    }
    // Normalize the subject polygon to counter-clockwise so "inside" is "left of" for it, and
    // orient each half-plane so the center vertex (in the mesh as given) is inside.
    for &(a, b) in &patch.link_edges {
        let (pa, pb) = (p(a), p(b));
        let side = orient(&pa, &pb, &p(v));
        let (pa, pb) = if side == Ordering::Less {
            (pb, pa)
        } else {
            (pa, pb)
        };
        poly = clip(&poly, &pa, &pb);
        if poly.is_empty() {
            break;
        }
    }
    Some(KernelPolygon {
        vertices: simplify(poly),
    })
}

fn orient<S: Scalar>(a: &[S; 2], b: &[S; 2], c: &[S; 2]) -> Ordering {
    let ab = [b[0].clone() - a[0].clone(), b[1].clone() - a[1].clone()];
    let ac = [c[0].clone() - a[0].clone(), c[1].clone() - a[1].clone()];
    crate::geometry::cross(&ab, &ac).sign()
}

/// Sutherland–Hodgman: keeps the part of `poly` left of (or on) the line `a → b`.
fn clip<S: Scalar>(poly: &[[S; 2]], a: &[S; 2], b: &[S; 2]) -> Vec<[S; 2]> {
    let n = poly.len();
    let dir = [b[0].clone() - a[0].clone(), b[1].clone() - a[1].clone()];
    let side = |p: &[S; 2]| {
        crate::geometry::cross(
            &dir,
            &[p[0].clone() - a[0].clone(), p[1].clone() - a[1].clone()],
        )
    };
    let mut out = Vec::with_capacity(n + 1);
    for i in 0..n {
        let (cur, next) = (&poly[i], &poly[(i + 1) % n]);
        let (sc, sn) = (side(cur), side(next));
        let (in_c, in_n) = (sc.sign() != Ordering::Less, sn.sign() != Ordering::Less);
        if in_c {
            out.push(cur.clone());
        }
        if in_c != in_n && sc.sign() != Ordering::Equal && sn.sign() != Ordering::Equal {
            // The crossing point, cur + t (next - cur) with t = sc / (sc - sn).
            let t = sc.clone() / (sc - sn);
            out.push([
                cur[0].clone() + t.clone() * (next[0].clone() - cur[0].clone()),
                cur[1].clone() + t * (next[1].clone() - cur[1].clone()),
            ]);
        }
    }
    out
}

/// Drops repeated and collinear vertices, and orients counter-clockwise.
fn simplify<S: Scalar>(mut poly: Vec<[S; 2]>) -> Vec<[S; 2]> {
    loop {
        let n = poly.len();
        if n < 3 {
            return poly;
        }
        let drop = (0..n).find(|&i| {
            let (prev, cur, next) = (&poly[(i + n - 1) % n], &poly[i], &poly[(i + 1) % n]);
            orient(prev, cur, next) == Ordering::Equal
        });
        match drop {
            Some(i) => {
                poly.remove(i);
            }
            None => break,
        }
    }
    let twice_area = (0..poly.len()).fold(S::zero(), |acc, i| {
        acc + crate::geometry::cross(&poly[i], &poly[(i + 1) % poly.len()])
    });
    if twice_area.sign() == Ordering::Less {
        poly.reverse();
    }
    poly
}
