#!/usr/bin/env python3
"""How good can a mesh with N vertices be for DEC, and how much of that do the proxies reach?

For four domains (square, disk, graded L-shape, square with a hole), each with the problem the
DEC-error reference is optimized for and a second problem it is not, every method runs from
the same seeded input: hotmesh's lloyd, odt, hot, nsh (default; cold: --nsh-start input;
nsh-w: with weights), optimesh 0.8.7's Lloyd, CVT (full) and ODT run to convergence (from
../shared/peers/, when importable), and `optimize --method dec-error` on the first problem (the
DEC-optimal reference at this vertex count). Each result is judged by ★1-HOT, its minimum
angle, and the Poisson L2 and max errors on both problems; for each method, the fraction of the
input-to-limit L2 gap on the first problem that it closes.

One command, seeded, no network: every run's command line and output is logged.

    python3 scripts/dec_limit_study.py --vertices 2000 --out out/dec-limit-study

Needs a release build (cargo build --release). The picture needs matplotlib, the peer rows
need numpy and the peers' path (both optional: missing ones are reported, not faked).
"""

import argparse
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PEERS = ROOT.parent / "shared" / "peers"

DOMAINS = [
    # name, generate arguments, problem optimized for, second problem
    ("square", ["square"], "sin-sin", "harmonic"),
    ("disk", ["disk"], "sin-sin", "harmonic"),
    ("graded L", ["lshape", "--grading", "6"], "lshape-corner", "harmonic"),
    ("holed square", ["polygon", "HOLED"], "log-radius", "harmonic"),
]

HOLED = "-1 -1\n1 -1\n1 1\n-1 1\nhole\n-0.25 -0.25\n-0.25 0.25\n0.25 0.25\n0.25 -0.25\n"


class Runner:
    def __init__(self, hotmesh, log):
        self.hotmesh, self.log = hotmesh, log

    def __call__(self, *args, json_out=True):
        cmd = [str(self.hotmesh), *map(str, args)]
        t0 = time.perf_counter()
        r = subprocess.run(cmd, capture_output=True, text=True)
        dt = time.perf_counter() - t0
        with open(self.log, "a") as f:
            f.write(f"$ {' '.join(cmd)}\n# exit {r.returncode}, {dt:.2f} s\n{r.stdout[-4000:]}{r.stderr[-4000:]}\n")
        if r.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)}: exit {r.returncode}: {r.stderr.strip()[-500:]}")
        return (json.loads(r.stdout) if json_out else r.stdout), dt


def peer_run(method, mesh_path, out_path, steps):
    """optimesh 0.8.7 on the mesh, boundary fixed, to its tolerance or `steps`."""
    sys.path[:0] = [str(PEERS / p) for p in ("mp", "om", "stub")]
    import numpy as np
    import optimesh

    m = json.load(open(mesh_path))
    X, C = np.array(m["points"], dtype=float), np.array(m["triangles"], dtype=int)
    t0 = time.perf_counter()
    Xo, Co = optimesh.optimize_points_cells(X, C, method, 1e-9, steps)
    dt = time.perf_counter() - t0
    json.dump({"points": Xo.tolist(), "triangles": Co.tolist()}, open(out_path, "w"))
    return dt


def judge(run, path, problems):
    # The precision ladder: a limit mesh may hold a boundary triangle so flat that f64 cannot
    # vouch for its signed ★1 term (10k disk: -4.7e21 with a bound of 3e38), and a row that
    # cannot be judged is reported, not the end of the study.
    try:
        e, _ = run("energy", path, "--precision", "auto", "--json")
        info = {"hot1": e.get("value"), "hot1_rel_err": e.get("relative_error_bound")}
    except RuntimeError as err:
        info = {"hot1": None, "hot1_rel_err": None, "error_hot1": str(err)}
    m = json.load(open(path))
    P, T = m["points"], m["triangles"]
    lo = 180.0
    for t in T:
        for k in range(3):
            a, b, c = P[t[k]], P[t[(k + 1) % 3]], P[t[(k + 2) % 3]]
            u, v = (b[0] - a[0], b[1] - a[1]), (c[0] - a[0], c[1] - a[1])
            lo = min(lo, math.degrees(abs(math.atan2(u[0] * v[1] - u[1] * v[0], u[0] * v[0] + u[1] * v[1]))))
    info["min_angle_deg"] = lo
    for k, p in enumerate(problems):
        try:
            s, _ = run("poisson", path, "--problem", p, "--json")
            info[f"l2_{k}"], info[f"max_{k}"] = s.get("l2") or s.get("l2_abs"), s.get("max")
            info[f"field_{k}"] = s.get("l2_field")
        except RuntimeError as err:
            info[f"l2_{k}"] = info[f"max_{k}"] = info[f"field_{k}"] = None
            info[f"error_{k}"] = str(err)
    return info


SMOOTHERS = ["lloyd", "odt", "hot", "optimesh lloyd", "optimesh cvt-full", "optimesh odt"]


def goal_lines(rows):
    """Issue 25's goals, per mesh, from the study's own rows."""
    out = []
    for name in dict.fromkeys(r["mesh"] for r in rows):
        rs = {r["method"]: r for r in rows if r["mesh"] == name and "error" not in r}
        base, nsh = rs.get("input"), rs.get("nsh")
        if not (base and nsh):
            continue
        worse = [f"{k} on P{i + 1}" for i in (0, 1) for k in ("l2", "max", "field") if (nsh.get(f"{k}_{i}") or 0) > (base.get(f"{k}_{i}") or float("inf"))]
        out.append(f"- {name}: the default (nsh) {'is worse than its input in ' + ', '.join(worse) if worse else 'is never worse than its input'}; "
                   f"it closes {nsh.get('gap_closed', float('nan')):.2f} of the gap (goal 0.5).")
        smooth = [(rs[m]["field_0"], m) for m in SMOOTHERS if m in rs and rs[m].get("field_0")]
        peers = [(rs[m]["hot1"], m) for m in SMOOTHERS if m.startswith("optimesh") and m in rs and rs[m].get("hot1")]
        for label in ("nsh cold", "nsh cold uniform"):
            cold = rs.get(label)
            if cold and peers and cold.get("hot1") is not None:
                hot, who = min(peers)
                out.append(f"  - ★1-HOT from a cold start: {label} {cold['hot1']:.4e} against the best peer ({who}) {hot:.4e}: "
                           f"{'beats it' if cold['hot1'] < hot else 'does not beat it'}.")
        for which in ("dec-error", "dec-error ≥20°"):
            if which in rs and smooth and rs[which].get("field_0"):
                best, who = min(smooth)
                out.append(f"  - {which}: field L2 {rs[which]['field_0']:.3e}, {100 * (1 - rs[which]['field_0'] / best):.1f}% below the best smoother ({who}, {best:.3e}); goal 30%.")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vertices", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--iters", type=int, default=200)
    ap.add_argument("--peer-steps", type=int, default=1000)
    ap.add_argument("--out", default="out/dec-limit-study")
    ap.add_argument("--hotmesh", default=str(ROOT / "target" / "release" / "hotmesh"))
    ap.add_argument("--domains", default=",".join(d[0] for d in DOMAINS))
    ap.add_argument("--peers", default="lloyd,cvt-full,odt-fixed-point", help="optimesh methods to run (comma-separated; empty for none)")
    ap.add_argument("--skip", default="", help="hotmesh rows to leave out (comma-separated labels, e.g. 'dec-error nodal')")
    ap.add_argument("--report-only", action="store_true", help="rewrite report.md and the picture from OUT/report.json, running nothing")
    a = ap.parse_args()
    out = Path(a.out)
    if a.report_only:
        saved = json.loads((out / "report.json").read_text())
        for k in ("vertices", "seed", "iters", "peer_steps"):
            setattr(a, k, saved[k])
        a.peers, a.skip = saved.get("peers", a.peers), saved.get("skip", a.skip)
        write_report(a, out, saved["rows"], saved["hotmesh"], list(dict.fromkeys(r["mesh"] for r in saved["rows"])))
        return
    (out / "meshes").mkdir(parents=True, exist_ok=True)
    log = out / "runs.log"
    log.write_text(f"# dec_limit_study.py --vertices {a.vertices} --seed {a.seed} --iters {a.iters} --peers {a.peers!r} --skip {a.skip!r}\n")
    run = Runner(a.hotmesh, log)
    version = run("--version", json_out=False)[0].strip()
    (out / "holed.poly").write_text(HOLED)
    rows = []
    wanted = a.domains.split(",")
    for name, gen, p0, p1 in [d for d in DOMAINS if d[0] in wanted]:
        slug = name.replace(" ", "-")
        inp = out / "meshes" / f"{slug}-input.json"
        gen = [str(out / "holed.poly") if g == "HOLED" else g for g in gen]
        run("generate", *gen, "-n", a.vertices, "--seed", a.seed, "-o", inp, json_out=False)
        methods = [
            ("input", None),
            ("lloyd", ["--method", "lloyd"]),
            ("odt", ["--method", "odt"]),
            ("hot", ["--method", "hot"]),
            ("nsh", []),
            ("nsh cold", ["--nsh-start", "input"]),
            # The classical, unweighted objective from the input, as the peers run: the
            # like-for-like ★1-HOT comparison on a graded mesh (whose grading it gives up).
            ("nsh cold uniform", ["--nsh-start", "input", "--sizing", "uniform"]),
            ("nsh-w", ["--weights", "true"]),
            ("lloyd uniform", ["--method", "lloyd", "--sizing", "uniform"]),
            ("dec-error", ["--method", "dec-error", "--problem", p0]),
            # The quality-constrained limit: how good a mesh with no angle below 20° can be.
            ("dec-error ≥20°", ["--method", "dec-error", "--problem", p0, "--min-angle", "20"]),
            ("dec-error nodal", ["--method", "dec-error", "--problem", p0, "--error-norm", "l2"]),
        ]
        skip = set(filter(None, a.skip.split(",")))
        methods = [m for m in methods if m[0] not in skip]
        results = []
        for label, extra in methods:
            path = inp if extra is None else out / "meshes" / f"{slug}-{label.replace(' ', '-')}.json"
            dt = 0.0
            if extra is not None:
                try:
                    _, dt = run("optimize", inp, "-o", path, "--iters", a.iters, *extra, "--json")
                except RuntimeError as err:
                    results.append({"mesh": name, "method": label, "error": str(err)})
                    continue
            results.append({"mesh": name, "method": label, "time_s": dt, **judge(run, path, (p0, p1))})
        peers = [p for p in [("optimesh lloyd", "lloyd"), ("optimesh cvt-full", "cvt-full"), ("optimesh odt", "odt-fixed-point")] if p[1] in a.peers.split(",")]
        for label, method in peers:
            path = out / "meshes" / f"{slug}-{label.replace(' ', '-')}.json"
            try:
                dt = peer_run(method, inp, path, a.peer_steps)
                results.append({"mesh": name, "method": label, "time_s": dt, **judge(run, path, (p0, p1))})
            except Exception as err:  # noqa: BLE001 - a peer that cannot run is reported, not faked
                results.append({"mesh": name, "method": label, "error": f"{type(err).__name__}: {err}"})
        base = next(r for r in results if r["method"] == "input")
        for key, which in [("gap_closed", "dec-error"), ("gap_closed_20", "dec-error ≥20°")]:
            limit = next((r for r in results if r["method"] == which and r.get("field_0")), None)
            for r in results:
                r["problems"] = [p0, p1]
                if limit and r.get("field_0") is not None and base["field_0"] != limit["field_0"]:
                    r[key] = (base["field_0"] - r["field_0"]) / (base["field_0"] - limit["field_0"])
        rows += results
        print(f"{name}: done", file=sys.stderr)
        # After every mesh, so that a study stopped later keeps what it measured.
        write_report(a, out, rows, version, [d[0] for d in DOMAINS if d[0] in wanted and any(r["mesh"] == d[0] for r in rows)])
    write_report(a, out, rows, version, wanted)


def write_report(a, out, rows, version, wanted):
    """report.json, report.md (the table and the goals) and dec_limit.png from the rows."""
    report = {"vertices": a.vertices, "seed": a.seed, "iters": a.iters, "peer_steps": a.peer_steps, "peers": a.peers, "skip": a.skip, "hotmesh": version, "rows": rows}
    (out / "report.json").write_text(json.dumps(report, indent=1))
    fmt = lambda x, f="{:.3e}": "—" if x is None else f.format(x)  # noqa: E731
    lines = [
        f"# DEC-limit study ({version}; {a.vertices} vertices, seed {a.seed}, {a.iters} iterations, peers to 1e-9 or {a.peer_steps} steps)",
        "",
        "P1 is the problem dec-error is optimized for, P2 the second. L2 and max are nodal (⋆0-weighted); field L2 is the",
        "interpolated solution's error over the domain (what dec-error minimizes by default). Gap closed: the fraction of",
        "the input-to-dec-error field-L2 gap on P1 that a method closes (≥20°: to the limit with no angle below 20°).",
        "",
        "| mesh | method | ★1-HOT | min angle | L2 (P1) | max (P1) | field L2 (P1) | L2 (P2) | max (P2) | field L2 (P2) | gap closed | gap ≥20° | time (s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        if "error" in r:
            lines.append(f"| {r['mesh']} | {r['method']} | failed: {r['error'][:120]} |||||||||| |")
            continue
        lines.append(
            f"| {r['mesh']} ({r['problems'][0]}; {r['problems'][1]}) | {r['method']} | {fmt(r['hot1'])} | {r['min_angle_deg']:.1f}° | {fmt(r['l2_0'])} | {fmt(r['max_0'])} | "
            f"{fmt(r['field_0'])} | {fmt(r['l2_1'])} | {fmt(r['max_1'])} | {fmt(r['field_1'])} | {fmt(r.get('gap_closed'), '{:.2f}')} | "
            f"{fmt(r.get('gap_closed_20'), '{:.2f}')} | {r['time_s']:.1f} |"
        )
    lines += ["", "## The goals, computed from the rows above", ""] + goal_lines(rows)
    (out / "report.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        names = [d[0] for d in DOMAINS if d[0] in wanted]
        fig, axes = plt.subplots(1, len(names), figsize=(4.5 * len(names), 4.2), squeeze=False)
        for ax, name in zip(axes[0], names):
            rs = [r for r in rows if r["mesh"] == name and r.get("field_0") is not None]
            labels = [r["method"] for r in rs]
            ax.scatter(range(len(rs)), [r["field_0"] for r in rs], color="k", label=f"{rs[0]['problems'][0]} (optimized for)")
            ax.scatter(range(len(rs)), [r["field_1"] for r in rs], color="tab:blue", marker="x", label=f"{rs[0]['problems'][1]} (not)")
            for which, style in [("dec-error", "--"), ("dec-error ≥20°", "-.")]:
                lim = [r for r in rs if r["method"] == which]
                if lim:
                    ax.axhline(lim[0]["field_0"], color="tab:red", ls=style, label=f"DEC-optimal ({which})")
            ax.axhline(rs[0]["field_0"], color="tab:gray", ls=":", label="input")
            ax.set_yscale("log")
            ax.set_xticks(range(len(rs)), labels, rotation=70, fontsize=7)
            ax.set_title(name, fontsize=9)
            ax.set_ylabel("Poisson field L2 error")
            ax.legend(fontsize=7)
        fig.suptitle(f"{version}, {a.vertices} vertices, seed {a.seed}", fontsize=8)
        fig.tight_layout()
        fig.savefig(out / "dec_limit.png", dpi=120)
    except ImportError:
        print("matplotlib is not installed: no picture", file=sys.stderr)


if __name__ == "__main__":
    main()
