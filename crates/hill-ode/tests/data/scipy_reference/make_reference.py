#!/usr/bin/env python3
"""Reference solutions for crates/hill-core/tests/dopri5.rs from SciPy's RK45.

SciPy's ``solve_ivp(method="RK45")`` is an independent Dormand-Prince 5(4)
implementation. It is run with tight tolerances (rtol=1e-10, atol=1e-12) so its
values are close to the true solution; the Rust test compares to a tolerance
consistent with that rtol. Regenerate with

    python crates/hill-ode/tests/data/scipy_reference/make_reference.py

from the repository root (writes the CSV files next to this script).
"""

from pathlib import Path

import numpy as np
import scipy
from scipy.integrate import solve_ivp

HERE = Path(__file__).resolve().parent
RTOL, ATOL = 1e-10, 1e-12


def van_der_pol(t, y, mu=1.0):
    """x'' - mu (1 - x^2) x' + x = 0 as a first-order system."""
    return [y[1], mu * (1.0 - y[0] ** 2) * y[1] - y[0]]


def lotka_volterra(t, y, a=1.5, b=1.0, c=3.0, d=1.0):
    """Prey y0, predator y1: y0' = a y0 - b y0 y1, y1' = -c y1 + d y0 y1."""
    return [a * y[0] - b * y[0] * y[1], -c * y[1] + d * y[0] * y[1]]


PROBLEMS = {
    "van_der_pol": (van_der_pol, [2.0, 0.0], [0.5, 1.0, 2.0, 3.0, 5.0, 7.5, 10.0, 15.0, 20.0]),
    "lotka_volterra": (lotka_volterra, [10.0, 5.0], [0.5, 1.0, 2.0, 3.0, 5.0, 7.5, 10.0, 12.5, 15.0]),
}


def endpoint(rhs, y0, t, method, rtol, atol):
    """Integrate from 0 to t and return the final state (a step end, not interpolated)."""
    sol = solve_ivp(rhs, (0.0, t), y0, method=method, rtol=rtol, atol=atol)
    if not sol.success:
        raise RuntimeError(sol.message)
    return sol.y[:, -1]


def write(name, rhs, y0, times):
    rows = [(t, endpoint(rhs, y0, t, "RK45", RTOL, ATOL)) for t in times]
    # Accuracy check of the reference itself against a much tighter DOP853 run.
    dev = max(np.max(np.abs(y - endpoint(rhs, y0, t, "DOP853", 1e-13, 1e-15))) for t, y in rows)
    path = HERE / f"{name}.csv"
    with path.open("w") as f:
        f.write(f"# scipy {scipy.__version__} numpy {np.__version__}: solve_ivp RK45 "
                f"rtol={RTOL} atol={ATOL} y0={y0}; max |RK45 - DOP853(1e-13)| = {dev:.1e}\n")
        f.write("t,y0,y1\n")
        for t, y in rows:
            f.write(f"{float(t)!r},{float(y[0])!r},{float(y[1])!r}\n")
    print(f"wrote {path} ({len(rows)} rows); max deviation from DOP853 at 1e-13: {dev:.1e}")


if __name__ == "__main__":
    for name, (rhs, y0, times) in PROBLEMS.items():
        write(name, rhs, y0, times)
