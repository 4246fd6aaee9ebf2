#!/usr/bin/env python3
"""Reference solutions for crates/hill-ode/tests/dopri5.rs from SciPy's RK45, and the
arm reference crates/hill-core/tests/data/scipy_reference/arm.csv.

SciPy's ``solve_ivp(method="RK45")`` is an independent Dormand-Prince 5(4)
implementation. It is run with tight tolerances (rtol=1e-10, atol=1e-12) so its
values are close to the true solution; the Rust test compares to a tolerance
consistent with that rtol. Regenerate with

    python crates/hill-ode/tests/data/scipy_reference/make_reference.py

from the repository root (writes the CSV files next to this script).
"""

import csv
import math
from pathlib import Path

import numpy as np
import scipy
from scipy.integrate import solve_ivp

HERE = Path(__file__).resolve().parent
# The arm reference (arm_model.py, arm.csv) lives in hill-core, whose tests read it.
CORE_DATA = HERE.parents[2].parent / "hill-core" / "tests" / "data"
ARM_DIR = CORE_DATA / "scipy_reference"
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


def check_arm_model_against_golden():
    """The Python model of arm_model.py must reproduce the authors' golden rows."""
    import arm_model

    path = CORE_DATA / "golden" / "mtc_reference.csv"
    worst = 0.0
    with path.open() as f:
        for row in csv.DictReader(f):
            m = arm_model.FLEXOR if row["muscle"] == "1" else arm_model.EXTENSOR
            args = [float(row[k]) for k in ("l_CE", "l_MTC", "dot_l_MTC", "q")]
            v, f_mtc, f_ce = arm_model.evaluate(m, *args, eccentric=True)
            for got, key, floor in ((v, "dot_l_CE", 1e-12), (f_mtc, "F_MTC", 1e-9), (f_ce, "F_CE", 1e-9)):
                want = float(row[key])
                worst = max(worst, abs(got - want) / max(abs(want), floor))
    if worst > 1e-9:
        raise RuntimeError(f"arm_model.py deviates from the golden rows by {worst:.1e}")
    return worst


ARM_TIMES = [0.05, 0.1, 0.2, 0.3, 0.5, 1.0]


def arm_summary(arm, method, rtol, atol):
    """Integrate 0..1 s with events; return the summary metrics of
    docs/reference/arm-scenario.md#arm-outputs."""
    target = math.radians(arm.target_deg)
    reach = lambda t, y: y[0] - target  # noqa: E731
    reach.direction = 1
    peak = lambda t, y: arm.rhs(t, y)[1]  # noqa: E731
    peak.direction = -1
    top = lambda t, y: y[1]  # noqa: E731
    top.direction = -1
    sol = solve_ivp(arm.rhs, (0.0, 1.0), arm.y0(), method=method, rtol=rtol, atol=atol,
                    events=[reach, peak, top])
    if not sol.success:
        raise RuntimeError(sol.message)
    pts = [(t, y) for t, y in zip(sol.t, sol.y.T)]
    for te, ye in zip(sol.t_events, sol.y_events):
        pts += list(zip(te, ye))
    t_om, y_om = max(pts, key=lambda p: p[1][1])
    return {
        "t_reach_s": sol.t_events[0][0] if len(sol.t_events[0]) else math.nan,
        "omega_max_deg_s": math.degrees(y_om[1]),
        "t_omega_max_s": t_om,
        "phi_max_deg": math.degrees(max(p[1][0] for p in pts)),
        "phi_end_deg": math.degrees(sol.y[0, -1]),
        "nfev": sol.nfev,
    }


def write_arm():
    """arm.csv: states at ARM_TIMES and the summary of both models, with the DOP853 check."""
    import arm_model

    worst = check_arm_model_against_golden()
    rows, dev = [], 0.0
    for name, ecc in (("haeufle2014", True), ("previous", False)):
        arm = arm_model.Arm(eccentric=ecc)
        for t in ARM_TIMES:
            y = endpoint(arm.rhs, arm.y0(), t, "RK45", RTOL, ATOL)
            y_tight = endpoint(arm.rhs, arm.y0(), t, "DOP853", 1e-13, 1e-15)
            dev = max(dev, float(np.max(np.abs(y - y_tight) / np.maximum(np.abs(y_tight), 1e-3))))
            rows.append((name, "state", t, *y))
        s = arm_summary(arm, "RK45", RTOL, ATOL)
        tight = arm_summary(arm, "DOP853", 1e-13, 1e-15)
        for k in ("t_reach_s", "omega_max_deg_s", "t_omega_max_s", "phi_max_deg", "phi_end_deg"):
            if not math.isnan(s[k]):
                dev = max(dev, abs(s[k] - tight[k]) / max(abs(tight[k]), 1e-3))
        rows.append((name, "summary", s["t_reach_s"], s["omega_max_deg_s"], s["t_omega_max_s"],
                     s["phi_max_deg"], s["phi_end_deg"]))
        print(f"{name}: {s}")
    path = ARM_DIR / "arm.csv"
    with path.open("w") as f:
        f.write(f"# scipy {scipy.__version__} numpy {np.__version__}: solve_ivp RK45 rtol={RTOL} "
                f"atol={ATOL} on arm_model.py (golden rows matched to {worst:.1e}); "
                f"max relative |RK45 - DOP853(1e-13)| = {dev:.1e}\n")
        f.write("model,kind,a,b,c,d,e\n")
        f.write("# kind state: t,phi (rad),omega (rad/s),l_CE flexor (m),l_CE extensor (m)\n")
        f.write("# kind summary: t_reach_s,omega_max_deg_s,t_omega_max_s,phi_max_deg,phi_end_deg\n")
        for r in rows:
            f.write(",".join([r[0], r[1]] + [repr(float(v)) for v in r[2:]]) + "\n")
    print(f"wrote {path} ({len(rows)} rows); max relative deviation from DOP853: {dev:.1e}")


if __name__ == "__main__":
    import sys

    sys.path.insert(0, str(ARM_DIR))
    for name, (rhs, y0, times) in PROBLEMS.items():
        write(name, rhs, y0, times)
    write_arm()
