"""Load a Gmsh mesh, optimize it with nsh, and draw the dual cell areas (⋆0) before and after.

    python crates/hotmesh-py/examples/optimize_and_plot.py [MESH.msh] [OUT.png]

Without a mesh it writes and uses a generated L-shape (hotmesh can write .msh too)."""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import hotmesh

path = sys.argv[1] if len(sys.argv) > 1 else "lshape.msh"
if len(sys.argv) < 2:
    hotmesh.generate("lshape", 1500, seed=1, jitter=0.3).save(path)
mesh = hotmesh.load(path)
better, summary = mesh.optimize(method="nsh", iters=30)
print(f"★1-HOT {summary['initial_energy']:.6e} -> {summary['final_energy']:.6e} ({summary['reason']})")
fig, axes = plt.subplots(1, 2, figsize=(10, 5), sharey=True)
stars = {title: m.stars()[0] for m, title in [(mesh, "input"), (better, "nsh")]}
lo, hi = min(s.min() for s in stars.values()), max(s.max() for s in stars.values())  # one colour scale
for ax, m, title in [(axes[0], mesh, "input"), (axes[1], better, "nsh")]:
    tri = ax.tripcolor(m.points[:, 0], m.points[:, 1], m.triangles, stars[title], shading="gouraud", cmap="viridis", vmin=lo, vmax=hi)
    ax.set_title(f"⋆0 (dual cell area), {title}")
    ax.set_aspect("equal")
fig.colorbar(tri, ax=axes, shrink=0.8)
out = sys.argv[2] if len(sys.argv) > 2 else "star0.png"
fig.savefig(out, dpi=120)
print(f"wrote {out}; min ⋆0 {np.min(mesh.stars()[0]):.3e} -> {np.min(better.stars()[0]):.3e}")
