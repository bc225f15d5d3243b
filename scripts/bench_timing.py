"""Timing for the Python bench scripts (scripts/scipy_spsolve.py, crates/hotmesh-py/bench/):
the best of a few runs, since the machine is shared and noisy."""
import time


def best(f, reps=3):
    """The shortest of `reps` wall times of `f()` (seconds), and the last result."""
    t = float("inf")
    out = None
    for _ in range(reps):
        t0 = time.perf_counter()
        out = f()
        t = min(t, time.perf_counter() - t0)
    return t, out
