//! Reverse mode over a mesh: record once per sign pattern, replay over lanes of triangles.
//!
//! Every triangle runs the same generic code ([`local::local_value`]); what differs between two
//! triangles is only the path through it: the energy spec, the triangle's sign factors, and the
//! signs the code asks for (its orientation). So the program is recorded once per pattern
//! ([`Rev::trace`]) and replayed forward and backward over [`LANES`] triangles at a time
//! ([`Replay`]). A triangle whose guards fail under every trace known for its key gets its own
//! recording, which then serves the triangles after it. A triangle that some trace accepts runs
//! exactly the operations its own recording would have, so its result has the same bits in any
//! batch, on any thread.
//!
//! The traces are kept per thread across calls, at most `MAX_TRACES` of them.
//!
//! ```
//! use hotmesh::energy::{EnergySpec, Star};
//! use hotmesh::grad::local::pack;
//! use hotmesh::grad::reverse::reverse_batch;
//! // A batch of triangles sharing one sign pattern replays one recorded trace.
//! let spec = EnergySpec::formula(Star::Star1);
//! let batch: Vec<_> = (1..=10).map(|k| ([1i8, 1, 1], pack(&[[0.0, 0.0], [1.0, 0.0], [0.5, k as f64 / 10.0]], &[0.0; 3]))).collect();
//! let results = reverse_batch(&batch, &spec);
//! assert_eq!(results.len(), 10);
//! assert!(results.iter().all(|r| r.is_ok()));
//! ```

use super::local::{self, Inputs};
use crate::energy::EnergySpec;
use crate::geometry::ZeroArea;
use crate::scalar::{Replay, Rev, Trace};
use std::cell::RefCell;

/// Triangles per replay: the width of every forward and backward operation.
pub const LANES: usize = 64;

/// How many traces a thread keeps (the patterns of a mesh are a handful; this bounds a cache
/// that many specs would fill).
const MAX_TRACES: usize = 64;

type Key = (EnergySpec, [i8; 3]);

#[derive(Default)]
struct Workspace {
    traces: Vec<(Key, Trace<9>)>,
    replay: Replay<LANES>,
}

thread_local! {
    static WORKSPACE: RefCell<Workspace> = RefCell::new(Workspace::default());
}

/// Value and gradient of every triangle of `problems` (sign factors and inputs), in order.
pub fn reverse_batch(problems: &[([i8; 3], Inputs)], spec: &EnergySpec) -> Vec<Result<(f64, Inputs), ZeroArea>> {
    let mut results: Vec<Option<Result<(f64, Inputs), ZeroArea>>> = vec![None; problems.len()];
    let mut pending: Vec<usize> = (0..problems.len()).collect();
    WORKSPACE.with(|w| {
        let Workspace { traces, replay } = &mut *w.borrow_mut();
        while let Some(&first) = pending.first() {
            let key: Key = (*spec, problems[first].0);
            let (group, rest): (Vec<usize>, Vec<usize>) = pending.iter().partition(|&&i| problems[i].0 == key.1);
            let mut group = group;
            for (_, trace) in traces.iter().filter(|(k, _)| *k == key) {
                group = replay_over(replay, trace, problems, &group, &mut results);
            }
            while let Some(&head) = group.first() {
                let (factors, v) = problems[head];
                match Rev::trace(&v, |x| local::local_value(x, spec, factors)) {
                    Err(e) => {
                        results[head] = Some(Err(e));
                        group.remove(0);
                    }
                    Ok((_, trace)) if !trace.replayable() => {
                        results[head] = Some(Rev::gradient(&v, |x| local::local_value(x, spec, factors)));
                        group.remove(0);
                    }
                    Ok((_, trace)) => {
                        group = replay_over(replay, &trace, problems, &group, &mut results);
                        if traces.len() == MAX_TRACES {
                            traces.remove(0);
                        }
                        traces.push((key, trace));
                    }
                }
            }
            pending = rest;
        }
    });
    results.into_iter().map(|r| r.expect("every triangle has a result")).collect()
}

/// Replays `trace` over the triangles `group` (indices into `problems`), [`LANES`] at a time,
/// storing the results of those whose guards hold; returns the others, in order.
fn replay_over(
    replay: &mut Replay<LANES>,
    trace: &Trace<9>,
    problems: &[([i8; 3], Inputs)],
    group: &[usize],
    results: &mut [Option<Result<(f64, Inputs), ZeroArea>>],
) -> Vec<usize> {
    let mut rejected = Vec::new();
    for lanes in group.chunks(LANES) {
        let r = replay.gradient(trace, |x| {
            for l in 0..LANES {
                // Short batches repeat their first triangle in the spare lanes.
                let v = &problems[lanes.get(l).copied().unwrap_or(lanes[0])].1;
                for (xi, vi) in x.iter_mut().zip(v) {
                    xi[l] = *vi;
                }
            }
        });
        for (l, &t) in lanes.iter().enumerate() {
            if r.valid(l) {
                results[t] = Some(Ok((r.value(l), r.gradient(l))));
            } else {
                rejected.push(t);
            }
        }
    }
    rejected
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::energy::{Family, Normalization, Star};

    fn problems() -> Vec<([i8; 3], Inputs)> {
        crate::grad::mixed_problems(12345, 300, 37)
    }

    #[test]
    fn batched_replay_has_the_bits_of_one_recording_per_triangle() {
        let problems = problems();
        let mut specs = vec![EnergySpec::formula(Star::Star1), EnergySpec::formula(Star::Star0)];
        specs.push(EnergySpec { normalization: Normalization::Area, family: Family::Theory, ..EnergySpec::formula(Star::Star2) });
        for spec in specs {
            let batched = reverse_batch(&problems, &spec);
            let mut orientations = [0, 0];
            for ((factors, v), got) in problems.iter().zip(&batched) {
                let want = Rev::gradient(v, |x| local::local_value(x, &spec, *factors));
                match (got, &want) {
                    (Ok((gv, gg)), Ok((wv, wg))) => {
                        assert_eq!(gv.to_bits(), wv.to_bits());
                        assert_eq!(gg.map(f64::to_bits), wg.map(f64::to_bits));
                        let twice_area = (v[2] - v[0]) * (v[5] - v[1]) - (v[3] - v[1]) * (v[4] - v[0]);
                        orientations[usize::from(twice_area > 0.0)] += 1;
                    }
                    (Err(_), Err(_)) => {}
                    _ => panic!("batched {got:?} against one recording {want:?}"),
                }
            }
            assert!(orientations.iter().all(|&n| n > 50), "both orientations were exercised: {orientations:?}");
            assert!(batched.iter().filter(|r| r.is_err()).count() >= 5, "zero-area triangles were exercised");
        }
    }

    #[test]
    fn batched_reverse_agrees_with_the_forward_dual() {
        let spec = EnergySpec::formula(Star::Star1);
        let problems = problems();
        for ((factors, v), got) in problems.iter().zip(reverse_batch(&problems, &spec)) {
            let Ok((value, g)) = got else { continue };
            let (fv, fg) = local::fwd(v, &spec, *factors).unwrap();
            let scale = fg.iter().fold(fv.abs(), |m, x| m.max(x.abs()));
            assert!((value - fv).abs() <= 1e-12 * scale);
            for (a, b) in g.iter().zip(&fg) {
                assert!((a - b).abs() <= 1e-9 * scale, "{a} against {b}");
            }
        }
    }
}
