"""Writes the named seeds of the `cli` fuzz target (fuzz/corpus/cli/seed_*): the cases issue 27
and 30 found by hand, on the unit square with one interior vertex (4) at its centre.

Layout (fuzz/fuzz_targets/cli.rs): byte 0 the command (0-1 energy, 2 sweep --approach,
3 sweep --line, 4 info, 5 check, 6 kernel/barrier, 7 dec), byte 1 the vertex, byte 2 the
precision (f64, mpfr:128, auto, exact, mpfr:64), bytes 3-8 the command's numbers (quarters,
i8/4), byte 9 the scale exponent /8 (i8), then the mesh (fuzz_targets/common.rs)."""
import os

root = os.path.join(os.path.dirname(__file__), "..", "fuzz", "corpus", "cli")
os.makedirs(root, exist_ok=True)
# Lattice mesh of 5 vertices (header 2): x, y, w per vertex in quarters, then triangles.
mesh = bytes([2, 0, 0, 0, 4, 0, 0, 4, 4, 0, 0, 4, 0, 2, 2, 0, 0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4])


def i8(x):
    return x & 0xFF


seeds = {
    # toward (0.5, 0) from (0, 1), 48 steps: f64 said "finite" (the limit is +inf at rate 1)
    "approach_boundary_f64": [2, 4, 0, 2, 0, 0, 4, 46, 0, 0],
    "approach_boundary_auto": [2, 4, 2, 2, 0, 0, 4, 46, 0, 0],
    "approach_boundary_exact": [2, 4, 3, 2, 0, 0, 4, 30, 0, 0],
    # along the segment from the centre towards the boundary edge
    "line_to_boundary_f64": [3, 4, 0, 2, 2, 2, 0, 58, 0, 0],
    "line_to_boundary_auto": [3, 4, 2, 2, 2, 2, 1, 58, 0, 0],
    # the square scaled by 2^-536 (the energy underflows) and by 2^960 (it overflows)
    "energy_underflow_exact": [0, 0, 3, 0, 0, 0, 0, 0, 0, i8(-67)],
    "energy_overflow_exact": [0, 0, 3, 0, 0, 0, 0, 0, 0, 120],
    "energy_underflow_f64": [0, 0, 0, 0, 0, 0, 0, 0, 0, i8(-67)],
    "energy_auto": [1, 0, 2, 0, 0, 0, 0, 0, 0, 0],
    "info": [4, 0, 0, 0, 0, 0, 0, 0, 0, 0],
    "check": [5, 0, 0, 0, 0, 0, 0, 0, 0, 0],
    "kernel": [6, 4, 0, 0, 0, 0, 0, 0, 0, 0],
    "barrier": [6, 4, 0, 1, 0, 0, 0, 0, 0, 0],
    "dec_huge": [7, 0, 0, 0, 0, 0, 0, 0, 0, 120],
}
for name, params in seeds.items():
    assert len(params) == 10, name
    with open(os.path.join(root, f"seed_{name}"), "wb") as f:
        f.write(bytes(params) + mesh)
print(f"wrote {len(seeds)} seeds to {os.path.normpath(root)}")
