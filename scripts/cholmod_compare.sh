#!/usr/bin/env bash
# hotmesh's sparse Cholesky against CHOLMOD (SuiteSparse, through its C API) on the same DEC
# Poisson matrix, in one run: hotmesh's solver part under nested dissection and under AMD, then
# CHOLMOD's under AMD, METIS and its own nested dissection, each with the exact nnz(L) of its
# analysis. Everything on one thread.
#
#     bash scripts/cholmod_compare.sh [N=1000000] [SEED=13]
#
# Installs libsuitesparse-dev and OpenBLAS (serial) with apt-get when they are missing: Debian's
# reference BLAS would make CHOLMOD's supernodal factorization look several times slower than
# it is.
set -euo pipefail
cd "$(dirname "$0")/.."
n="${1:-1000000}"
seed="${2:-13}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
if [ ! -e /usr/include/suitesparse/cholmod.h ] || [ ! -d /usr/lib/x86_64-linux-gnu/openblas-serial ]; then
    $SUDO apt-get update -qq
    $SUDO apt-get install -y -qq libsuitesparse-dev libopenblas0-serial >/dev/null
fi
dir="${TMPDIR:-/tmp}/hotmesh-cholmod"
mkdir -p "$dir"
cc -O2 -o "$dir/cholmod_compare" scripts/cholmod_compare.c -I/usr/include/suitesparse -lcholmod -lm
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 RAYON_NUM_THREADS=1
HOTMESH_DEC_EXPORT="$dir" cargo run -q --release --example dec_scale -- "$n" "$seed"
"$dir/cholmod_compare" "$dir/poisson_$n.mtx" "$dir/poisson_${n}_rhs.txt"
