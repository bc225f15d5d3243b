"""hotmesh from Python against the peers a Python user would otherwise pick, in one run, on the
same meshes: the Hodge stars against meshplex 0.17.1, Lloyd and ODT against optimesh 0.8.7 (the
last open releases, in ../shared/peers; never a dependency of the project), and the Python call
overhead of energy and gradient against the same Rust calls timed inside Rust.

    PYTHONPATH=../shared/peers/mp:../shared/peers/om:../shared/peers/stub \\
        target/python-venv/bin/python crates/hotmesh-py/bench/peers.py [N ...]

Timings are the minimum of a few runs (three for the smoothers) on a shared machine; report
ratios from one run."""

import sys
from pathlib import Path

import numpy as np

import hotmesh

# The repository's scripts/ holds the timing helper the bench scripts share.
sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "scripts"))
from bench_timing import best  # noqa: E402


def quality(points, triangles):
    """Min angle (degrees), the 1st percentile of the triangles' smallest angles (the worst
    single angle of a smoothed mesh is chaotic; the tail is not), and ★1-HOT, measured by
    hotmesh on the result (zero weights)."""
    m = hotmesh.Mesh(np.ascontiguousarray(points[:, :2]), np.ascontiguousarray(triangles))
    p = m.points[m.triangles]
    angles = []
    for k in range(3):
        a, b, c = p[:, k], p[:, (k + 1) % 3], p[:, (k + 2) % 3]
        u, v = b - a, c - a
        cos = (u * v).sum(1) / np.linalg.norm(u, axis=1) / np.linalg.norm(v, axis=1)
        angles.append(np.degrees(np.arccos(np.clip(cos, -1, 1))))
    smallest = np.min(angles, axis=0)
    return float(np.min(smallest)), float(np.percentile(smallest, 1)), m.energy(star=1, precision="auto").value


def main(sizes, reps=3):
    import meshplex
    import optimesh

    rows = []
    for n in sizes:
        m = hotmesh.generate("square", n, seed=1, jitter=0.3)
        X, C = m.points, m.triangles
        # Hodge stars: hotmesh's ⋆0, ⋆1, ⋆2 against meshplex's control volumes and ce ratios.
        t_h, _ = best(lambda: m.stars())

        def mp():
            mesh = meshplex.MeshTri(X, C)
            return mesh.control_volumes, mesh.ce_ratios

        t_p, (cv, _) = best(mp)
        s0 = m.stars()[0]
        rows.append((n, "Hodge stars", t_h, t_p, f"max |⋆0 − control volume| {np.max(np.abs(np.sort(s0) - np.sort(cv))):.1e}"))
        # optimesh's smoothers are the classical, unweighted ones, each step capped at half the
        # smallest inradius of the vertex's triangles: hotmesh's with uniform sizing and
        # step_limit="half-inradius" run the same algorithm (the like-for-like row); without the
        # cap each step goes the whole way; the default sizing keeps the input's spacing.
        # Without a callback hotmesh keeps no per-step rows and measures only the last step, as
        # optimesh measures none; "rows every step" passes a callback, so every step is
        # measured (two bounded energy passes and the angle scan) as the CLI's log is.
        variants = [
            ("uniform, step limit half-inradius (like for like)", dict(sizing="uniform", step_limit="half-inradius")),
            ("uniform", dict(sizing="uniform")),
            ("uniform, rows every step", dict(sizing="uniform", callback=lambda row: None)),
            ("input", dict(sizing="input")),
        ]
        for name, ours, theirs, steps in [("Lloyd", "lloyd", "lloyd", 20), ("ODT", "odt", "odt-fixed-point", 20)]:
            t_p, (Xp, Cp) = best(lambda: optimesh.optimize_points_cells(X.copy(), C.copy(), theirs, 0.0, steps), reps=reps)
            qp = quality(Xp, Cp)
            for label, options in variants:
                t_h, (out, _) = best(lambda: m.optimize(method=ours, iters=steps, **options), reps=reps)
                qh = quality(out.points, out.triangles)
                rows.append((n, f"{name}, {steps} steps, sizing {label}", t_h, t_p, f"min angle {qh[0]:.2f}° vs {qp[0]:.2f}°, 1% angle {qh[1]:.2f}° vs {qp[1]:.2f}°, ★1-HOT {qh[2]:.6e} vs {qp[2]:.6e}"))
        # The Python call overhead: the same energy and gradient calls timed inside Rust.
        from hotmesh import _hotmesh

        for call, f in [("energy", lambda: m.energy()), ("gradient", lambda: m.gradient())]:
            t_py, _ = best(f, reps=7)
            t_rs = _hotmesh._rust_seconds(m, call, 7)
            rows.append((n, f"{call} call: Python vs inside Rust", t_py, t_rs, f"overhead {100 * (t_py / t_rs - 1):.1f}%"))
    print("| n | task | hotmesh (s) | peer (s) | peer / hotmesh | quality |")
    # (For the call rows, 'peer' is the same call timed inside Rust.)
    print("|---|---|---|---|---|---|")
    for n, task, th, tp, q in rows:
        ratio = "" if tp != tp else f"{tp / th:.1f}×"
        peer = "" if tp != tp else f"{tp:.4f}"
        print(f"| {n} | {task} | {th:.4f} | {peer} | {ratio} | {q} |")


if __name__ == "__main__":
    main([int(a) for a in sys.argv[1:]] or [10000])
