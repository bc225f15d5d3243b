//! What one complex evaluation of a triangle's ★1-HOT costs, by the size of its imaginary part,
//! and what the complex-step gradient kernels cost: the measurement behind the step of
//! [`hotmesh::scalar::Complex::step`]. One thread, the 100k-triangle jittered grid of the
//! gradient bench, best of 3, ns per triangle.
//!
//! Run: `cargo run --release --example complex_step_cost`.
//!
//! A fixed step of 1e-200 makes products of two imaginary parts underflow (about 1e-400), and
//! x86 cores take a microcode assist on each: an evaluation with a moved input then costs about
//! 3.5× one with none. With the step at 2^-300 of the triangle's scale nothing underflows.

use hotmesh::energy::{EnergySpec, Star};
use hotmesh::grad::local::{self, local_value, pack, Inputs};
use hotmesh::scalar::Complex;
use std::hint::black_box;
use std::time::Instant;

fn best_ns(n: usize, mut f: impl FnMut() -> f64) -> f64 {
    (0..3)
        .map(|_| {
            let t = Instant::now();
            black_box(f());
            t.elapsed().as_secs_f64() * 1e9 / n as f64
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let mesh = hotmesh::testmeshes::jittered_grid(3, 224, 224, 0.25, 0.01);
    let spec = EnergySpec::formula(Star::Star1);
    let inputs: Vec<Inputs> = mesh
        .topology
        .triangle_ids()
        .map(|t| {
            let tri = mesh.topology.triangle(t);
            pack(&tri.map(|v| mesh.point(v)), &tri.map(|v| mesh.weight(v)))
        })
        .collect();
    let n = inputs.len();
    // One evaluation with input 0 moved by `step(v)` (0: no moved input).
    let moved = |step: &dyn Fn(&Inputs) -> f64| {
        best_ns(n, || {
            inputs
                .iter()
                .map(|v| {
                    let h = black_box(step(v));
                    let z: [Complex; 9] = std::array::from_fn(|k| Complex::new(v[k], if k == 0 { h } else { 0.0 }));
                    local_value(&z, &spec, [1, 1, 1]).map_or(0.0, |r| r.re + r.im)
                })
                .sum()
        })
    };
    println!("{n} triangles, ns per triangle (best of 3, one thread)");
    println!("  f64 evaluation                          {:>8.1}", best_ns(n, || inputs.iter().map(|v| local_value(v, &spec, [1, 1, 1]).unwrap_or(0.0)).sum()));
    println!("  complex, no input moved                 {:>8.1}", moved(&|_| 0.0));
    println!("  complex, input moved by 1e-200 (fixed)  {:>8.1}", moved(&|_| 1e-200));
    println!("  complex, input moved by 1e-150 (fixed)  {:>8.1}", moved(&|_| 1e-150));
    println!("  complex, input moved by Complex::step   {:>8.1}", moved(&|v| local::complex_steps(v)[0]));
    let kernel = |k: local::Kernel| best_ns(n, || inputs.iter().map(|v| k(v, &spec, [1, 1, 1]).map_or(0.0, |r| r.1[0])).sum());
    println!("  complex-step gradient, 9 directions one at a time  {:>8.1}", kernel(local::complex_step_one_at_a_time));
    println!("  complex-step gradient, 9 directions in lanes of 4  {:>8.1}", kernel(local::complex_step));
}
