#!/usr/bin/env python3
"""Times scipy's sparse direct solve on the DEC Poisson matrices the dec bench exports.

    HOTMESH_DEC_EXPORT=out/mtx cargo bench -p hotmesh-bench --bench dec -- dec_poisson   # writes the matrices
    python3 scripts/scipy_spsolve.py out/mtx/poisson_random_*.mtx

For each matrix (MatrixMarket, symmetric lower triangle) and its `*_rhs.txt`, it times
`scipy.sparse.linalg.spsolve` (SuperLU) with the default COLAMD column ordering and with
MMD on AᵀA+A (the better one for SPD matrices), best of 3, and prints the relative residual.
Timing only: scipy is not a dependency of the build.
"""
import sys

import numpy as np
import scipy
import scipy.io
import scipy.sparse.linalg as sla
from bench_timing import best  # scripts/ is on the path when run as scripts/scipy_spsolve.py


def main(paths):
    print(f"scipy {scipy.__version__}, numpy {np.__version__}")
    for p in paths:
        a = scipy.io.mmread(p).tocsc()  # mmread expands the symmetric storage
        b = np.loadtxt(p.replace(".mtx", "_rhs.txt"))
        for spec in ["COLAMD", "MMD_AT_PLUS_A"]:
            t, x = best(lambda: sla.spsolve(a, b, permc_spec=spec))
            r = np.linalg.norm(a @ x - b) / np.linalg.norm(b)
            print(f"{p}: n={a.shape[0]} nnz={a.nnz} spsolve({spec}) {t:.3f} s, residual {r:.1e}")


if __name__ == "__main__":
    main(sys.argv[1:])
