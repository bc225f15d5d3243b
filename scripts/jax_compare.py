#!/usr/bin/env python3
"""Side by side with JAX, in one run: star-1 HOT (formula family, signed boundary; SPEC §2-§3)
written in jax.numpy, checked against hotmesh, and timed beside every hotmesh gradient method.

What it does, for each mesh size (triangles, default 100000 and 1000000) and for one thread and
the machine's default:

1. generates the mesh with hotmesh.generate("square", ...) (generate's own numbering), with
   random weights of a tenth of the squared spacing, seeded;
2. checks the JAX energy against hotmesh's (Mesh.energy: f64 with a rigorous bound) to 1e-12
   relative, and jax.grad against hotmesh's exact-to-rounding analytic gradient to 1e-10
   relative (normwise over positions and weights); a failed check stops the run (exit 1);
3. times, as best of --repeats after a warm-up: JAX's jit(energy), jit(grad), jit(value_and_grad)
   and a jvp-of-grad HVP; hotmesh's bare energy pass, every f64 gradient method and its HVP,
   each inside Rust (hotmesh._rust_seconds: no Python in the loop, no file loading);
4. prints the table in ns per triangle with each row over its own side's energy, and writes
   report.md and results.json (with versions, CPU and arguments) to --out.

"One thread" pins the process to one CPU (os.sched_setaffinity) before JAX starts, because
XLA's single-thread flags still use about 1.8 cores, and sets RAYON_NUM_THREADS=1 for hotmesh.

It installs nothing. It needs jax (pip install jax jaxlib, CPU), numpy and the hotmesh Python
package (pip install ./crates/hotmesh-py). Not part of CI: minutes per size.

    python3 scripts/jax_compare.py --out out/jax-compare [--triangles 100000,1000000]
"""

import argparse
import json
import os
import platform
import subprocess
import sys
import time

HOTMESH_METHODS = ["analytic", "fwd", "reverse", "dual", "complex", "fd"]


def star1_energy(xp, points, weights, triangles):
    """Sum over triangles and edges of (4 d3h + 4 dh3)/12, SPEC's rational form:
    d3h = H (D_ij^3 + D_ji^3) / (8 L^4), dh3 = H^3 / L^2, H = sgn(A) cross(u, c - x_i)."""
    p = [points[triangles[:, k]] for k in range(3)]
    w = [weights[triangles[:, k]] for k in range(3)]
    e1 = p[1] - p[0]
    e2 = p[2] - p[0]
    a = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    alpha = (e1[:, 0] ** 2 + e1[:, 1] ** 2 + w[0] - w[1]) * 0.5
    beta = (e2[:, 0] ** 2 + e2[:, 1] ** 2 + w[0] - w[2]) * 0.5
    inv_a = 1.0 / a
    r = [(alpha * e2[:, 1] - beta * e1[:, 1]) * inv_a, (beta * e1[:, 0] - alpha * e2[:, 0]) * inv_a]
    zero = xp.zeros_like(a)
    rel = [[zero, zero], [e1[:, 0], e1[:, 1]], [e2[:, 0], e2[:, 1]]]
    orientation = xp.sign(a)
    total = 0.0
    for k in range(3):
        i, j = (k + 1) % 3, (k + 2) % 3
        u = [rel[j][0] - rel[i][0], rel[j][1] - rel[i][1]]
        s = [r[0] - rel[i][0], r[1] - rel[i][1]]
        len2 = u[0] ** 2 + u[1] ** 2
        dw = w[i] - w[j]
        h = orientation * (u[0] * s[1] - u[1] * s[0])
        dp, dm = len2 + dw, len2 - dw
        d3h = h * (dp**3 + dm**3) / (8.0 * len2**2)
        dh3 = h**3 / len2
        total = total + xp.sum((4.0 * d3h + 4.0 * dh3) / 12.0)
    return total


def best_of(repeats, f):
    best = float("inf")
    for _ in range(repeats):
        t = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t)
    return best


def child(args):
    """One thread setting, every size: prints one JSON object."""
    if args.threads == "1":
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    import numpy as np

    try:
        import jax
        import jax.numpy as jnp
    except ImportError:
        print(json.dumps({"error": "jax is not installed: pip install jax jaxlib"}))
        return 3
    jax.config.update("jax_enable_x64", True)
    import hotmesh

    out = {"threads": args.threads, "cpus": len(os.sched_getaffinity(0)), "sizes": []}
    for n_tri in args.triangles:
        mesh0 = hotmesh.generate("square", max(n_tri // 2, 4), seed=args.seed)
        rng = np.random.default_rng(args.seed)
        spacing2 = 1.0 / mesh0.n_vertices
        points = np.ascontiguousarray(mesh0.points)
        triangles = np.ascontiguousarray(mesh0.triangles)
        weights = 0.1 * spacing2 * rng.random(mesh0.n_vertices)
        mesh = hotmesh.Mesh(points, triangles, weights)
        m = mesh.n_triangles
        x, w, t = jnp.asarray(points), jnp.asarray(weights), jnp.asarray(triangles)

        def energy(x, w):
            return star1_energy(jnp, x, w, t)

        e_jit = jax.jit(energy)
        grad_jit = jax.jit(jax.grad(energy, argnums=(0, 1)))
        vg_jit = jax.jit(jax.value_and_grad(energy, argnums=(0, 1)))
        grad_fn = jax.grad(energy, argnums=(0, 1))
        hvp_jit = jax.jit(lambda x, w, vx, vw: jax.jvp(grad_fn, (x, w), (vx, vw))[1])
        direction = ((np.arange(3 * mesh.n_vertices) % 7) - 3.0) / 3.0
        vx = jnp.asarray(direction[: 2 * mesh.n_vertices].reshape(-1, 2))
        vw = jnp.asarray(direction[2 * mesh.n_vertices :])

        # The checks.
        ours = mesh.energy(star=1)
        theirs = float(e_jit(x, w))
        energy_rel = abs(theirs - ours.value) / abs(ours.value)
        _, gx, gw = mesh.gradient(star=1, method="analytic")
        jx, jw = grad_jit(x, w)
        ours_flat = np.concatenate([gx.ravel(), gw])
        theirs_flat = np.concatenate([np.asarray(jx).ravel(), np.asarray(jw)])
        grad_rel = np.max(np.abs(ours_flat - theirs_flat)) / np.max(np.abs(ours_flat))
        checks = {"energy_relative_difference": energy_rel, "gradient_relative_difference": float(grad_rel),
                  "energy_bound_relative": ours.relative_error_bound}
        if not (energy_rel <= 1e-12 and grad_rel <= 1e-10):
            print(json.dumps({"error": f"{m} triangles: JAX and hotmesh differ", "checks": checks}))
            return 1

        def timed(f):
            jax.block_until_ready(f())  # compile and warm up
            return best_of(args.repeats, lambda: jax.block_until_ready(f()))

        rows = {
            "jax energy": timed(lambda: e_jit(x, w)),
            "jax grad": timed(lambda: grad_jit(x, w)),
            "jax value_and_grad": timed(lambda: vg_jit(x, w)),
            "jax hvp (jvp of grad)": timed(lambda: hvp_jit(x, w, vx, vw)),
            "hotmesh energy": hotmesh._hotmesh._rust_seconds(mesh, "energy-bare", args.repeats),
            "hotmesh energy with its bound": hotmesh._hotmesh._rust_seconds(mesh, "energy", args.repeats),
        }
        for method in HOTMESH_METHODS:
            if method == "fd" and m > 300_000:
                continue
            rows[f"hotmesh {method}"] = hotmesh._hotmesh._rust_seconds(mesh, f"gradient:{method}", args.repeats)
        rows["hotmesh hvp"] = hotmesh._hotmesh._rust_seconds(mesh, "hvp", args.repeats)
        out["sizes"].append({"triangles": m, "vertices": mesh.n_vertices, "checks": checks, "seconds": rows})
    print(json.dumps(out))
    return 0


def table(result):
    lines = []
    for size in result["sizes"]:
        m = size["triangles"]
        secs = size["seconds"]
        lines.append(f"\n{m} triangles, threads: {result['threads']} ({result['cpus']} CPUs allowed); "
                     f"checks: energy {size['checks']['energy_relative_difference']:.1e}, "
                     f"gradient {size['checks']['gradient_relative_difference']:.1e} relative")
        lines.append("| call | ns per triangle | × its own energy | × JAX's counterpart |")
        lines.append("|---|---|---|---|")
        counterpart = {"hotmesh energy": "jax energy", "hotmesh hvp": "jax hvp (jvp of grad)"}
        for name, s in secs.items():
            own = secs["jax energy"] if name.startswith("jax") else secs["hotmesh energy"]
            vs = counterpart.get(name, "jax grad" if name.startswith("hotmesh ") and "energy" not in name else None)
            ratio = f"{s / secs[vs]:.2f}" if vs else "—"
            lines.append(f"| {name} | {s / m * 1e9:.1f} | {s / own:.2f} | {ratio} |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--triangles", default="100000,1000000", help="mesh sizes, comma-separated")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default="out/jax-compare")
    ap.add_argument("--threads", choices=["1", "default", "both"], default="both")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    args.triangles = [int(s) for s in str(args.triangles).split(",")]
    if args.child:
        return child(args)
    results = []
    for threads in (["1", "default"] if args.threads == "both" else [args.threads]):
        env = dict(os.environ)
        if threads == "1":
            env["RAYON_NUM_THREADS"] = "1"
            env["XLA_FLAGS"] = "--xla_cpu_multi_thread_eigen=false intra_op_parallelism_threads=1"
        cmd = [sys.executable, __file__, "--child", "--threads", threads, "--repeats", str(args.repeats),
               "--seed", str(args.seed), "--triangles", ",".join(map(str, args.triangles))]
        proc = subprocess.run(cmd, env=env, capture_output=True, text=True)
        lines = [line for line in proc.stdout.splitlines() if line.startswith("{")]
        if not lines:
            sys.stderr.write(proc.stderr)
            return proc.returncode or 1
        result = json.loads(lines[-1])
        if "error" in result:
            print(json.dumps(result, indent=1), file=sys.stderr)
            return proc.returncode or 1
        results.append(result)
        print(table(result), flush=True)
    import numpy
    import jax
    import hotmesh
    provenance = {
        "script": "scripts/jax_compare.py", "arguments": sys.argv[1:], "date": time.strftime("%Y-%m-%d %H:%M:%S"),
        "jax": jax.__version__, "numpy": numpy.__version__, "hotmesh": hotmesh.__version__,
        "python": platform.python_version(), "cpu": platform.processor() or platform.machine(),
        "git": subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                              cwd=os.path.dirname(os.path.abspath(__file__))).stdout.strip(),
    }
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump({"provenance": provenance, "results": results}, f, indent=1)
    with open(os.path.join(args.out, "report.md"), "w") as f:
        f.write("# star-1 HOT, hotmesh beside JAX\n\n")
        f.write(f"`{' '.join(['python3', 'scripts/jax_compare.py'] + sys.argv[1:])}`, {provenance['date']}, "
                f"jax {provenance['jax']}, hotmesh {provenance['hotmesh']} ({provenance['git'][:10]}).\n")
        f.write("Best of the repeats; hotmesh timed inside Rust (no Python, no loading), JAX after compilation.\n")
        for r in results:
            f.write(table(r) + "\n")
    print(f"\nwrote {args.out}/report.md and results.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())
