#!/usr/bin/env bash
# Build and run the branch-free C++ peer of the 2014 model (see README.md).
#   benches/peer/run.sh [n=1000000] [passes=15]
# Binaries go to <repo>/target/peer/{baseline,avx512,native-no-trapping-math}.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="$root/target/peer"
src="$here/branch_free.cpp"
mkdir -p "$out"

CXX="${CXX:-g++}"
common=(-O3 -std=c++17 -fno-math-errno)

# Scalar: baseline x86-64 (SSE2), no vectorisation.
"$CXX" "${common[@]}" -march=x86-64 -fno-tree-vectorize -DLABEL=baseline \
    "$src" -o "$out/baseline" -lm

# AVX-512: -fopenmp-simd turns on the `#pragma omp simd` loop and the
# `#pragma omp declare simd` redeclaration of exp in branch_free.cpp, which is what
# makes GCC call libmvec's _ZGVeN8v_exp (glibc's own headers declare it only under
# -ffast-math, which is not used: it would change results). No other flag is needed.
"$CXX" "${common[@]}" -march=native -mprefer-vector-width=512 -fopenmp-simd -DLABEL=avx512 \
    "$src" -o "$out/avx512" -lmvec -lm

# The same with -fno-trapping-math: without it GCC does not if-convert the loop's
# divisions on CPUs without AVX-512 masking (AMD Zen 3: the avx512 build stays scalar),
# with it the AVX2 loop vectorises. It changes no result (no trap is enabled).
"$CXX" "${common[@]}" -march=native -fno-trapping-math -fopenmp-simd -DLABEL=native-no-trapping-math \
    "$src" -o "$out/native-no-trapping-math" -lmvec -lm

n="${1:-1000000}"
passes="${2:-15}"
"$out/baseline" "$n" "$passes"
"$out/avx512" "$n" "$passes"
"$out/native-no-trapping-math" "$n" "$passes"
