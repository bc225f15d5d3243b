//! Limited-memory BFGS directions (Nocedal–Wright Alg. 7.4, two-loop recursion).
//!
//! The memory is cleared whenever the triangulation changes: the energy is a different
//! function of the labels on the new connectivity, so curvature pairs from the old one are
//! not information about it.

use std::collections::VecDeque;

#[derive(Clone, Debug)]
pub struct Lbfgs {
    memory: usize,
    /// `(s, y, 1 / yᵀs)`, oldest first.
    pairs: VecDeque<(Vec<f64>, Vec<f64>, f64)>,
}

pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl Lbfgs {
    pub fn new(memory: usize) -> Self {
        Lbfgs { memory, pairs: VecDeque::new() }
    }
    pub fn clear(&mut self) {
        self.pairs.clear();
    }
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }
    /// Records a step `s` and gradient change `y`. Pairs without safely positive curvature
    /// (`yᵀs ≤ 1e-12 |s| |y|`) are skipped, which keeps the implicit Hessian positive definite.
    pub fn push(&mut self, s: Vec<f64>, y: Vec<f64>) {
        if self.memory == 0 {
            return;
        }
        let sy = dot(&s, &y);
        let bound = 1e-12 * dot(&s, &s).sqrt() * dot(&y, &y).sqrt();
        if !(sy > bound) || !sy.is_finite() {
            return;
        }
        if self.pairs.len() == self.memory {
            self.pairs.pop_front();
        }
        self.pairs.push_back((s, y, 1.0 / sy));
    }
    /// `-H g`, with the initial Hessian `γ I`, `γ = sᵀy / yᵀy` of the newest pair. With an
    /// empty memory this is `-g` (steepest descent).
    pub fn direction(&self, g: &[f64]) -> Vec<f64> {
        let mut q = g.to_vec();
        let mut alphas = Vec::with_capacity(self.pairs.len());
        for (s, y, rho) in self.pairs.iter().rev() {
            let a = rho * dot(s, &q);
            for (qi, yi) in q.iter_mut().zip(y) {
                *qi -= a * yi;
            }
            alphas.push(a);
        }
        if let Some((s, y, _)) = self.pairs.back() {
            let gamma = dot(s, y) / dot(y, y);
            for qi in q.iter_mut() {
                *qi *= gamma;
            }
        }
        for ((s, y, rho), a) in self.pairs.iter().zip(alphas.iter().rev()) {
            let b = rho * dot(y, &q);
            for (qi, si) in q.iter_mut().zip(s) {
                *qi += (a - b) * si;
            }
        }
        q.iter_mut().for_each(|x| *x = -*x);
        q
    }
}
