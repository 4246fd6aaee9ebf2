"""Speed of the Python package against pure NumPy / pure Python (run by hand, not a test).

    python benches/python_bench.py [--n 1000000] [--repeat 5] [--parts evaluate small arm]

1. hill.evaluate on n random flexor states (concentric and eccentric mixed) vs a
   vectorised NumPy implementation of the ten steps of docs/reference/model.md
   ("Evaluation order"), written below and checked to agree to 1e-9 first; vs a numba
   @njit loop of the same steps in the same order (numba is a bench-only dependency:
   `pip install numba`, skipped if missing), checked against hill.evaluate to 1e-12
   first; and vs the Rust batch alone (hill._hill._bench_batch: timed inside Rust, no
   Python); all with one thread, once with every output and once with
   outputs=(dot_l_ce, f_mtc), hill.evaluate with new output columns per call and with
   out= columns reused (as the numba loop reuses its output arrays).
2. small batches: the cost of one hill.evaluate call for 2 and 64 states
   (contiguous float64, outputs=(dot_l_ce, f_mtc); and with a broadcast float q),
   and of one ArmModel.rhs call.
3. hill.simulate_arm vs scipy.integrate.solve_ivp (RK45, same rtol/atol) driving a
   pure-Python right-hand side of the arm (docs/reference/arm-scenario.md, "Arm
   mechanics", written below), and
   driving hill.ArmModel.rhs.

Medians of `repeat` runs; ratios are "how many times faster than the baseline".
"""

from __future__ import annotations

import argparse
import functools
import math
import os
import platform
import statistics
import timeit
from collections.abc import Callable
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

import hill

# ---------------------------------------------------------------------------
# docs/reference/model.md in NumPy (vectorised) and in plain Python (scalar)
# ---------------------------------------------------------------------------


class Constants:
    """Primary and derived constants of one muscle (docs/reference/model.md, "Derived constants")."""

    def __init__(self, p: hill.Params) -> None:
        self.F_max, self.l_opt = p.F_max, p.l_CEopt
        self.dW_des, self.dW_asc = p.DeltaW_limb_des, p.DeltaW_limb_asc
        self.nu_des, self.nu_asc = p.nu_CElimb_des, p.nu_CElimb_asc
        self.A0, self.B0, self.S_e, self.F_e = p.A_rel0, p.B_rel0, p.S_eccentric, p.F_eccentric
        self.l_pee0 = p.L_PEE0 * p.l_CEopt
        self.nu_pee = p.nu_PEE
        self.K_pee = p.F_PEE * p.F_max / (p.l_CEopt * (p.DeltaW_limb_des + 1 - p.L_PEE0)) ** p.nu_PEE
        self.d = p.D_SE * p.F_max * p.A_rel0 / (p.l_CEopt * p.B_rel0)
        self.R = p.R_SE
        self.l_see0 = p.l_SEE0
        self.l_seenll = (1 + p.DeltaU_SEEnll) * p.l_SEE0
        self.nu_see = p.DeltaU_SEEnll / p.DeltaU_SEEl
        self.K_seenl = p.DeltaF_SEE0 / (p.DeltaU_SEEnll * p.l_SEE0) ** self.nu_see
        self.K_seel = p.DeltaF_SEE0 / (p.DeltaU_SEEl * p.l_SEE0)
        self.dF_see0 = p.DeltaF_SEE0


def numpy_mtc(c: Constants, l_ce: Any, l_mtc: Any, dot_l_mtc: Any, q: Any, eccentric: bool = True) -> dict[str, Any]:
    """Steps 1-10 of docs/reference/model.md ("Evaluation order"), vectorised."""
    desc = l_ce >= c.l_opt
    dW = np.where(desc, c.dW_des, c.dW_asc)
    nu = np.where(desc, c.nu_des, c.nu_asc)
    f_isom = np.exp(-(np.abs((l_ce / c.l_opt - 1.0) / dW) ** nu))
    f_pee = np.where(l_ce >= c.l_pee0, c.K_pee * np.maximum(l_ce - c.l_pee0, 0.0) ** c.nu_pee, 0.0)
    l_see = np.abs(l_mtc - l_ce)
    f_see = np.where(
        l_see >= c.l_seenll,
        c.dF_see0 + c.K_seel * (l_see - c.l_seenll),
        np.where(l_see > c.l_see0, c.K_seenl * np.maximum(l_see - c.l_see0, 0.0) ** c.nu_see, 0.0),
    )
    L_A = np.where(desc, f_isom, 1.0)
    A = c.A0 * L_A * (1 + 3 * q) / 4
    B = c.B0 * (3 + 4 * q) / 7
    qf = q * f_isom
    pee_rel = f_pee / c.F_max

    def root(A: Any, B: Any, sign: float) -> Any:
        d0 = c.l_opt * B * c.d * (c.R + (1 - c.R) * (qf + pee_rel))
        c2 = c.d * (c.R - (A - pee_rel) * (1 - c.R))
        c1 = -(c2 * dot_l_mtc + d0 + f_see - f_pee + c.F_max * A)
        c0 = d0 * dot_l_mtc + c.l_opt * B * (f_see - f_pee - c.F_max * qf)
        disc = c1 * c1 - 4 * c2 * c0
        s = sign * np.sqrt(np.maximum(disc, 0.0))
        with np.errstate(divide="ignore", invalid="ignore"):
            # (-C1 + s) / (2 C2) in the cancellation-free form where it matters (Eq. 19;
            # docs/reference/model.md, "Cancellation-free root").
            r = np.where(-c1 * s < 0, 2 * c0 / (-c1 - s), (-c1 + s) / (2 * c2))
        return np.where(disc < 0, 0.0, r)

    dot = root(A, B, -1.0)
    if eccentric:
        ecc = dot > 0
        A_e = -c.F_e * qf
        with np.errstate(divide="ignore", invalid="ignore"):
            B_e = B * qf * (1 - c.F_e) / (c.S_e * (qf + A))
        dot = np.where(ecc, root(A_e, B_e, 1.0), dot)
        A = np.where(ecc, A_e, A)
        B = np.where(ecc, B_e, B)
    f_ce = c.F_max * ((qf + A) / (1 - dot / (c.l_opt * B)) - A)
    f_sde = c.d * ((1 - c.R) * (f_ce + f_pee) / c.F_max + c.R) * (dot_l_mtc - dot)
    return {"dot_l_ce": dot, "f_mtc": f_see + f_sde, "f_see": f_see, "f_pee": f_pee,
            "f_isom": f_isom, "f_ce": f_ce, "f_sde": f_sde}  # fmt: skip


def python_mtc(
    c: Constants, l_ce: float, l_mtc: float, dot_l_mtc: float, q: float, eccentric: bool
) -> tuple[float, float]:
    """Steps 1-10 of docs/reference/model.md for one state in plain Python: (F_MTC, dl_CE/dt)."""
    if l_ce >= c.l_opt:
        f_isom = math.exp(-(abs((l_ce / c.l_opt - 1.0) / c.dW_des) ** c.nu_des))
        L_A = f_isom
    else:
        f_isom = math.exp(-(abs((l_ce / c.l_opt - 1.0) / c.dW_asc) ** c.nu_asc))
        L_A = 1.0
    f_pee = c.K_pee * (l_ce - c.l_pee0) ** c.nu_pee if l_ce >= c.l_pee0 else 0.0
    l_see = abs(l_mtc - l_ce)
    if l_see >= c.l_seenll:
        f_see = c.dF_see0 + c.K_seel * (l_see - c.l_seenll)
    elif l_see > c.l_see0:
        f_see = c.K_seenl * (l_see - c.l_see0) ** c.nu_see
    else:
        f_see = 0.0
    A = c.A0 * L_A * (1 + 3 * q) / 4
    B = c.B0 * (3 + 4 * q) / 7
    qf = q * f_isom
    pee_rel = f_pee / c.F_max

    def root(A: float, B: float, sign: float) -> float:
        d0 = c.l_opt * B * c.d * (c.R + (1 - c.R) * (qf + pee_rel))
        c2 = c.d * (c.R - (A - pee_rel) * (1 - c.R))
        c1 = -(c2 * dot_l_mtc + d0 + f_see - f_pee + c.F_max * A)
        c0 = d0 * dot_l_mtc + c.l_opt * B * (f_see - f_pee - c.F_max * qf)
        disc = c1 * c1 - 4 * c2 * c0
        if disc < 0:
            return 0.0
        s = sign * math.sqrt(disc)
        return 2 * c0 / (-c1 - s) if -c1 * s < 0 else (-c1 + s) / (2 * c2)

    dot = root(A, B, -1.0)
    if eccentric and dot > 0:
        A_e = -c.F_e * qf
        B = B * qf * (1 - c.F_e) / (c.S_e * (qf + A))
        A = A_e
        dot = root(A, B, 1.0)
    f_ce = c.F_max * ((qf + A) / (1 - dot / (c.l_opt * B)) - A)
    f_sde = c.d * ((1 - c.R) * (f_ce + f_pee) / c.F_max + c.R) * (dot_l_mtc - dot)
    return f_see + f_sde, dot


def python_arm_rhs(model: str) -> Callable[[float, np.ndarray], list[float]]:
    """The arm of docs/reference/arm-scenario.md (Eq. 20) as a pure-Python solve_ivp right-hand side."""
    s = hill.ArmScenario()
    flex, ext = Constants(s.flexor), Constants(s.extensor)
    cf, ce = s.flex_lmtc, s.ext_lmtc
    q_f, q_e, inertia = s.q_flex, s.q_ext, s.I
    ecc = model == "haeufle2014"

    def rhs(t: float, y: np.ndarray) -> list[float]:
        phi, omega, l_f, l_e = float(y[0]), float(y[1]), float(y[2]), float(y[3])
        dl_f = cf[1] + 2 * cf[2] * phi
        dl_e = ce[1] + 2 * ce[2] * phi
        F_f, v_f = python_mtc(flex, l_f, cf[0] + cf[1] * phi + cf[2] * phi * phi, dl_f * omega, q_f, ecc)
        F_e, v_e = python_mtc(ext, l_e, ce[0] + ce[1] * phi + ce[2] * phi * phi, dl_e * omega, q_e, ecc)
        return [omega, (-dl_f * F_f - dl_e * F_e) / inertia, v_f, v_e]

    return rhs


# ---------------------------------------------------------------------------
# docs/reference/model.md as a numba @njit loop (what a Python user would write; bench only)
# ---------------------------------------------------------------------------


def numba_kernel(c: Constants) -> Callable[..., None] | None:
    """Return an @njit loop over states writing (dl_CE/dt, F_MTC), or None without numba."""
    try:
        import numba
    except ImportError:
        return None
    F_max, l_opt, A0, B0, S_e, F_e = c.F_max, c.l_opt, c.A0, c.B0, c.S_e, c.F_e
    dW_des, dW_asc, v_des, v_asc = c.dW_des, c.dW_asc, c.nu_des, c.nu_asc
    l_pee0, v_pee, K_pee, d, R = c.l_pee0, c.nu_pee, c.K_pee, c.d, c.R
    l_see0, l_seenll, v_see, K_seenl, K_seel, dF0 = c.l_see0, c.l_seenll, c.nu_see, c.K_seenl, c.K_seel, c.dF_see0

    @numba.njit(cache=False, fastmath=False)
    def root(A: float, B: float, sign: float, qf: float, f_pee: float, f_see: float, v_mtc: float) -> float:
        # Eq. 17-19 with Eq. 18's D_0; the cancellation-free form where -C_1 and the root agree in sign.
        pee_rel = f_pee / F_max
        d0 = l_opt * B * d * (R + (1 - R) * (qf + pee_rel))
        c2 = d * (R - (A - pee_rel) * (1 - R))
        c1 = -(c2 * v_mtc + d0 + f_see - f_pee + F_max * A)
        c0 = d0 * v_mtc + l_opt * B * (f_see - f_pee - F_max * qf)
        disc = c1 * c1 - 4 * c2 * c0
        if disc < 0:
            return 0.0
        s = sign * math.sqrt(disc)
        return 2 * c0 / (-c1 - s) if -c1 * s < 0 else (-c1 + s) / (2 * c2)

    @numba.njit(cache=False, fastmath=False)
    def kernel(l_ce: Any, l_mtc: Any, v_mtc: Any, q: Any, dot_out: Any, f_out: Any) -> None:
        for i in range(l_ce.shape[0]):
            lc, qi, vm = l_ce[i], q[i], v_mtc[i]
            if lc >= l_opt:  # Eq. 2, descending limb; L_A = F_isom (Eq. 5)
                f_isom = math.exp(-(abs((lc / l_opt - 1.0) / dW_des) ** v_des))
                L_A = f_isom
            else:
                f_isom = math.exp(-(abs((lc / l_opt - 1.0) / dW_asc) ** v_asc))
                L_A = 1.0
            f_pee = K_pee * (lc - l_pee0) ** v_pee if lc >= l_pee0 else 0.0  # Eq. 12
            l_see = abs(l_mtc[i] - lc)  # Eq. 14
            if l_see >= l_seenll:
                f_see = dF0 + K_seel * (l_see - l_seenll)
            elif l_see > l_see0:
                f_see = K_seenl * (l_see - l_see0) ** v_see
            else:
                f_see = 0.0
            A = A0 * L_A * (1 + 3 * qi) / 4  # Eq. 4-7
            B = B0 * (3 + 4 * qi) / 7
            qf = qi * f_isom
            dot = root(A, B, -1.0, qf, f_pee, f_see, vm)
            if dot > 0:  # Eq. 10-11, eccentric branch with the + root
                B = B * qf * (1 - F_e) / (S_e * (qf + A))
                A = -F_e * qf
                dot = root(A, B, 1.0, qf, f_pee, f_see, vm)
            f_ce = F_max * ((qf + A) / (1 - dot / (l_opt * B)) - A)  # Eq. 3 / 8
            f_sde = d * ((1 - R) * (f_ce + f_pee) / F_max + R) * (vm - dot)  # Eq. 13
            dot_out[i] = dot
            f_out[i] = f_see + f_sde

    return kernel  # type: ignore[no-any-return]


# ---------------------------------------------------------------------------
# timing
# ---------------------------------------------------------------------------


def median_time(fn: Callable[[], object], repeat: int) -> float:
    fn()  # warm up
    return statistics.median(timeit.repeat(fn, number=1, repeat=repeat))


def paired_ratio(slow: Callable[[], object], fast: Callable[[], object], repeat: int) -> float:
    """Median over `repeat` rounds of time(slow) / time(fast), the two run back to back in
    each round (so that a load change on a shared machine hits both)."""
    slow(), fast()  # warm up
    return statistics.median(timeit.timeit(slow, number=1) / timeit.timeit(fast, number=1) for _ in range(repeat))


def fmt(t: float) -> str:
    return f"{t * 1e3:9.2f} ms" if t < 10 else f"{t:9.2f} s "


def states(n: int, p: hill.Params, seed: int = 1) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(seed)
    l_ce = p.l_CEopt * rng.uniform(0.55, 1.5, n)
    l_mtc = l_ce + p.l_SEE0 * rng.uniform(0.99, 1.08, n)
    dot = rng.uniform(-1.5, 1.5, n)
    q = np.exp(rng.uniform(np.log(p.q_0), 0.0, n))
    return l_ce, l_mtc, dot, q


def max_rel_err(a: np.ndarray, b: np.ndarray, scale: float) -> float:
    """max |a - b| / max(|b|, scale): relative error, against `scale` where |b| is smaller."""
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), scale)))


def bench_evaluate(n: int, repeat: int) -> None:
    p = hill.Params.flexor_2014()
    c = Constants(p)
    cols = states(n, p)
    print(f"== hill.evaluate, {n:,} random flexor states (golden domain), median of {repeat}")
    for model in hill.VARIANTS:
        ours = hill.evaluate(p, *cols, variant=model)
        ref = numpy_mtc(c, *cols, eccentric=model == "haeufle2014")
        worst = max(max_rel_err(getattr(ours, k), ref[k], 1e-3 if k in ("dot_l_ce", "f_isom") else 1.0) for k in ref)
        assert worst <= 1.0e-9, f"NumPy reference disagrees with hill.evaluate ({model}): {worst:.3g}"
        print(f"   {model}: NumPy reference agrees, worst error / bound (1e-9 rel) = {worst / 1e-9:.3f}")
    model = "haeufle2014"
    two = ("dot_l_ce", "f_mtc")
    eccentric = float(np.mean(hill.evaluate(p, *cols, outputs="branch").branch == hill.BRANCH_ECCENTRIC))
    print(f"   states on the eccentric branch: {eccentric:.1%}")
    kernel = numba_kernel(c)
    rows = [("pure NumPy, vectorised", median_time(lambda: numpy_mtc(c, *cols), repeat))]
    dot_out, f_out = np.empty(n), np.empty(n)
    if kernel is not None:
        kernel(*cols, dot_out, f_out)  # compile
        ours = hill.evaluate(p, *cols, outputs=two)
        # Relative to the scales l_CEopt B_rel0 (m/s) and F_max (N) near zero.
        worst = max(max_rel_err(dot_out, ours.dot_l_ce, c.l_opt * c.B0), max_rel_err(f_out, ours.f_mtc, c.F_max))
        assert worst <= 1.0e-12, f"numba loop disagrees with hill.evaluate: {worst:.3g}"
        print(f"   numba loop agrees with hill.evaluate on every state: worst relative error {worst:.2g} (bound 1e-12)")
        t_numba = median_time(lambda: kernel(*cols, dot_out, f_out), repeat)
        rows.append(("numba @njit loop, 2 outputs, reused", t_numba))

    def rust(fresh: bool, **kw: object) -> float:
        return statistics.median(
            hill._hill._bench_batch(p, *cols, variant=model, threads=1, repeat=repeat, fresh=fresh, **kw)
        )

    two_outputs = functools.partial(hill.evaluate, p, *cols, variant=model, threads=1, outputs=two)
    t_hill2 = median_time(two_outputs, repeat)
    t_hill2_out = median_time(functools.partial(two_outputs, out=(dot_out, f_out)), repeat)
    t_rust2, t_rust2_new = rust(False, outputs=two), rust(True, outputs=two)
    t_hill = median_time(lambda: hill.evaluate(p, *cols, variant=model, threads=1), repeat)
    t_rust, t_rust_new = rust(False), rust(True)
    t_hill_t2 = median_time(lambda: hill.evaluate(p, *cols, variant=model, threads=2, outputs=two), repeat)
    rows += [
        ("hill.evaluate, 2 outputs, new columns", t_hill2),
        ("hill.evaluate, 2 outputs, out= reused", t_hill2_out),
        ("Rust batch alone, 2 outputs", t_rust2),
        ("Rust alone, 2 outputs, new columns", t_rust2_new),
        ("hill.evaluate, all outputs", t_hill),
        ("Rust batch alone, all outputs", t_rust),
        ("Rust alone, all outputs, new columns", t_rust_new),
        ("hill.evaluate, 2 outputs, threads=2", t_hill_t2),
    ]
    t_numpy = rows[0][1]
    for name, t in rows:
        print(f"   {name:<38} {fmt(t)}  {t / n * 1e9:6.1f} ns/state  x{t_numpy / t:6.1f} vs NumPy")
    if kernel is not None:
        numba_call = functools.partial(kernel, *cols, dot_out, f_out)
        fresh = paired_ratio(numba_call, two_outputs, 2 * repeat)
        reuse = paired_ratio(numba_call, functools.partial(two_outputs, out=(dot_out, f_out)), 2 * repeat)
        print(f"   hill.evaluate (2 outputs, threads=1) vs the numba loop: x{t_numba / t_hill2:.2f} with new "
              f"columns, x{t_numba / t_hill2_out:.2f} with out= reused (goal >= 7); run back to back, "
              f"median of {2 * repeat} ratios: x{fresh:.2f} / x{reuse:.2f}")  # fmt: skip
    print(f"   hill.evaluate / Rust batch alone: {t_hill2 / t_rust2:.2f} (2 outputs), "
          f"{t_hill / t_rust:.2f} (all; goal <= 1.15); with new output columns in Rust too (the same "
          f"work): {t_hill2 / t_rust2_new:.2f} / {t_hill / t_rust_new:.2f}")  # fmt: skip


def bench_small(repeat: int) -> None:
    """Per-call cost of small batches (a simulator's once-per-step call)."""
    p = hill.Params.flexor_2014()
    print(f"== small batches: one call, best of {repeat} x 2000 calls")
    calls = 2000
    for n in (2, 64):
        l_ce, l_mtc, dot, q = states(n, p, seed=5)
        cases = [
            ("contiguous float64, outputs=2", (l_ce, l_mtc, dot, q), {"outputs": ("dot_l_ce", "f_mtc")}),
            ("contiguous float64, all outputs", (l_ce, l_mtc, dot, q), {}),
            ("broadcast q=0.5 (float), outputs=2", (l_ce, l_mtc, dot, 0.5), {"outputs": ("dot_l_ce", "f_mtc")}),
        ]
        for name, args, kw in cases:
            call = functools.partial(hill.evaluate, p, *args, threads=1, **kw)
            t = min(timeit.repeat(call, number=calls, repeat=repeat)) / calls
            print(f"   n={n:<3} {name:<38} {t * 1e6:6.2f} us per call")
    arm = hill.ArmModel()
    y0 = arm.y0
    t = min(timeit.repeat(lambda: arm.rhs(0.1, y0), number=calls, repeat=repeat)) / calls
    print(f"   ArmModel.rhs(t, y) (4 states, ndarray)            {t * 1e6:6.2f} us per call")


def bench_arm(repeat: int) -> None:
    rtol, atol = 1e-6, 1e-9
    print(f"== arm scenario, t = 0..1 s, rtol={rtol:g}, atol={atol:g}, median of {repeat}")
    for model in hill.VARIANTS:
        arm = hill.ArmModel(model)
        y0 = arm.y0
        py_rhs = python_arm_rhs(model)
        y1 = y0 + np.array([0.1, 2.0, 0.0, 0.0])
        np.testing.assert_allclose(py_rhs(0.1, y1), arm.rhs(0.1, y1),
                                   rtol=1e-9, atol=1e-9)  # fmt: skip
        ours = hill.simulate_arm(model, rtol=rtol, atol=atol)
        sol = solve_ivp(py_rhs, (0.0, 1.0), y0, method="RK45", rtol=rtol, atol=atol, dense_output=True)
        t = np.linspace(0, 1, 2001)
        omega_max = np.degrees(sol.sol(t)[1].max())
        d_phi = np.degrees(np.max(np.abs(sol.sol(ours.t)[0] - ours.phi)))
        print(f"   {model}: omega_max {ours.summary['omega_max_deg_s']:.2f} (hill) vs {omega_max:.2f} deg/s (SciPy, "
              f"pure-Python rhs); max |delta phi| = {d_phi:.2e} deg; nfev {ours.nfev} vs {sol.nfev}")  # fmt: skip
        tol = {"rtol": rtol, "atol": atol}
        t_hill = median_time(functools.partial(hill.simulate_arm, model, **tol), repeat)
        t_py = median_time(functools.partial(solve_ivp, py_rhs, (0.0, 1.0), y0, method="RK45", **tol), repeat)
        t_mixed = median_time(functools.partial(solve_ivp, arm.rhs, (0.0, 1.0), y0, method="RK45", **tol), repeat)
        for name, tt in (
            ("solve_ivp + pure-Python rhs", t_py),
            ("solve_ivp + hill.ArmModel.rhs", t_mixed),
            ("hill.simulate_arm", t_hill),
        ):
            print(f"   {model:<12} {name:<31} {fmt(tt)}  x{t_py / tt:7.1f} vs pure Python")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--parts", nargs="+", choices=("evaluate", "small", "arm"), default=("evaluate", "small", "arm"))
    args = ap.parse_args()
    print(f"hill {hill.__version__}, numpy {np.__version__}, Python {platform.python_version()}, "
          f"{os.cpu_count()} CPUs, {platform.machine()}")  # fmt: skip
    if "evaluate" in args.parts:
        bench_evaluate(args.n, args.repeat)
    if "small" in args.parts:
        bench_small(args.repeat)
    if "arm" in args.parts:
        bench_arm(args.repeat)


if __name__ == "__main__":
    main()
