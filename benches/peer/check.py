"""Validate the C++ peer (branch_free.cpp) against the project's Python package.

    .venv/bin/python benches/peer/check.py <binary> [K=20000]    (from the repository root)

Runs `<binary> --dump K`, evaluates the same states with
`hill.evaluate(hill.Params.flexor_2014(), ..., outputs=("dot_l_ce", "f_mtc"))`
(model "haeufle2014", one thread) and reports, per output, the worst error relative to
max(|hill|, FLOOR * scale), scale = 1 m/s for dot_l_ce and F_max = 1420 N for f_mtc.

FLOOR = 1e-3 gives absolute floors of 1e-12 m/s and 1.42e-9 N, the "absolute floor"
the golden reference (crates/hill-core/tests/data/golden/README.md) calls a fair test
bound; the run fails (exit 1) if any error exceeds TOL = 1e-9. The worst error with
the stricter floor 1e-9 * scale is printed too, for information.

It also regenerates the inputs with the Rust bench's splitmix64 workload
(crates/hill-core/benches/support/workload.rs) in Python and fails unless the dumped
inputs equal them bit for bit.
"""

import io
import subprocess
import sys

import numpy as np

import hill

TOL = 1e-9
FLOOR = 1e-3
F_MAX = 1420.0  # flexor 2014
SCALES = {"dot_l_ce": 1.0, "f_mtc": F_MAX}


L_CE_OPT, L_SEE0, Q_0 = 0.092, 0.172, 0.001  # flexor 2014
M64 = (1 << 64) - 1


def mixed_states(n: int) -> np.ndarray:
    """The Rust bench's `mixed_states` (splitmix64 from 0x2014), columns l_ce, l_mtc, dot_l_mtc, q."""
    s = 0x2014

    def nxt() -> float:
        nonlocal s
        s = (s + 0x9E3779B97F4A7C15) & M64
        z = s
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & M64
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & M64
        return float(z ^ (z >> 31)) / 2.0**64

    rows = np.empty((n, 4))
    for i in range(n):
        l_ce = (0.5 + 1.1 * nxt()) * L_CE_OPT
        rows[i, 0] = l_ce
        rows[i, 1] = l_ce + (0.98 + 0.12 * nxt()) * L_SEE0
        rows[i, 2] = 3.0 * nxt() - 1.5
        rows[i, 3] = Q_0 ** nxt()
    return rows


def main() -> int:
    if len(sys.argv) not in (2, 3):
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    binary = sys.argv[1]
    k = int(sys.argv[2]) if len(sys.argv) == 3 else 20000
    out = subprocess.run([binary, "--dump", str(k)], check=True, capture_output=True, text=True)
    data = np.genfromtxt(io.StringIO(out.stdout), delimiter=",", names=True, dtype=np.float64)
    if data.shape != (k,):
        print(f"expected {k} rows, got {data.shape}", file=sys.stderr)
        return 2
    inputs = np.column_stack([data[c] for c in ("l_ce", "l_mtc", "dot_l_mtc", "q")])
    same = np.array_equal(inputs.view(np.uint64), mixed_states(k).view(np.uint64))
    print(f"{binary}: inputs equal the Rust workload bit for bit: {same}")
    ref = hill.evaluate(
        hill.Params.flexor_2014(),
        np.ascontiguousarray(data["l_ce"]),
        np.ascontiguousarray(data["l_mtc"]),
        np.ascontiguousarray(data["dot_l_mtc"]),
        np.ascontiguousarray(data["q"]),
        threads=1,
        outputs=("dot_l_ce", "f_mtc"),
    )
    ok = same
    print(f"{binary}: {k} states, {np.count_nonzero(ref.dot_l_ce > 0)} eccentric")
    for name, scale in SCALES.items():
        h = np.asarray(getattr(ref, name))
        c = data[name]
        diff = np.abs(c - h)
        if not np.all(np.isfinite(c)):
            print(f"  {name}: {np.count_nonzero(~np.isfinite(c))} non-finite C++ values")
            ok = False
        rel = diff / np.maximum(np.abs(h), FLOOR * scale)
        strict = diff / np.maximum(np.abs(h), 1e-9 * scale)
        i = int(np.nanargmax(rel))
        bad = np.count_nonzero(~(rel <= TOL))
        print(
            f"  {name:8s} worst rel err {rel[i]:.3e} (state {i}: hill {h[i]:.17g}, c++ {c[i]:.17g});"
            f" floor 1e-9*scale: {np.nanmax(strict):.3e}; over {TOL:g}: {bad}"
        )
        ok &= bad == 0
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
