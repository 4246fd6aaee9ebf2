"""Driven simulations against an independent SciPy integration of the same equations.

The reference below re-implements, from docs/reference/model.md#evaluation-order and
docs/reference/energy.md#heat-rate-and-work-rate (not through hill),
the 2014 MTC (Eq. 2-19), the Umberger/He activation and the haeufle2020 heat and
work rates, and integrates them with scipy.integrate.solve_ivp interval by interval
of the piecewise-linear synthetic inputs.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import hill

# The GM of docs/reference/plantarflexion.md#gm-muscle ("muscle_param_GM_exp").
FT = 0.45
L_OPT = 0.0574
PCSA = 379.89e-6 / L_OPT * math.cos(math.radians(27.0))
F_MAX = 0.25e6 * PCSA
A_REL0 = 0.1 + 0.4 * FT
B_REL0 = 12.0 * A_REL0
L_SEE0 = 0.315 - L_OPT
MASS = 1059.7 * 379.89e-6 * math.cos(math.radians(27.0))
GM = dict(
    F_max=F_MAX,
    l_CEopt=L_OPT,
    A_rel0=A_REL0,
    B_rel0=B_REL0,
    l_SEE0=L_SEE0,
    DeltaF_SEE0=0.4 * F_MAX,
)


def gm_params() -> hill.Params:
    return hill.Params(**GM)


class Reference:
    """The MTC, activation and heat model written out from the reference pages."""

    dw, nu_des, nu_asc = 0.35, 1.5, 3.0
    s_e, f_e = 2.0, 1.5
    l_pee0 = 0.9 * L_OPT
    k_pee = 2.0 * F_MAX / (L_OPT * (0.35 + 1.0 - 0.9)) ** 2.5
    d_max = 0.3 * F_MAX * A_REL0 / (L_OPT * B_REL0)
    r_se = 0.01
    l_nll = (1.0 + 0.0425) * L_SEE0
    nu_see = 0.0425 / 0.017
    k_nl = 0.4 * F_MAX / (0.0425 * L_SEE0) ** nu_see
    k_l = 0.4 * F_MAX / (0.017 * L_SEE0)
    c2 = 1.0 / (0.090 - 0.056 * FT)
    c1 = 1.0 / (0.080 - 0.047 * FT) - c2
    h_am, f_ft = 1.28 * FT + 25.0, FT / 100.0
    a_st, a_ft = 100.0 / 12.0, 153.0 / 12.0
    a_l = 4.0 * a_st

    def f_isom(self, l_ce: float) -> float:
        dw, nu = (self.dw, self.nu_des) if l_ce >= L_OPT else (self.dw, self.nu_asc)
        return math.exp(-(abs((l_ce / L_OPT - 1.0) / dw) ** nu))

    def f_see(self, l_see: float) -> float:
        if l_see <= L_SEE0:
            return 0.0
        if l_see < self.l_nll:
            return self.k_nl * (l_see - L_SEE0) ** self.nu_see
        return 0.4 * F_MAX + self.k_l * (l_see - self.l_nll)

    def mtc(self, l_ce: float, l_mtc: float, v_mtc: float, q: float) -> tuple[float, float, float]:
        """Return (dl_CE/dt, F_CE, F_isom)."""
        fi = self.f_isom(l_ce)
        fp = self.k_pee * (l_ce - self.l_pee0) ** 2.5 if l_ce > self.l_pee0 else 0.0
        fs = self.f_see(abs(l_mtc - l_ce))
        a = A_REL0 * (1.0 if l_ce < L_OPT else fi) * (1.0 + 3.0 * q) / 4.0
        b = B_REL0 * (3.0 + 4.0 * q) / 7.0

        def root(a: float, b: float, sign: float) -> float:
            d0 = L_OPT * b * self.d_max * (self.r_se + (1 - self.r_se) * (q * fi + fp / F_MAX))
            c2 = self.d_max * (self.r_se - (a - fp / F_MAX) * (1 - self.r_se))
            c1 = -(c2 * v_mtc + d0 + fs - fp + F_MAX * a)
            c0 = d0 * v_mtc + L_OPT * b * (fs - fp - F_MAX * q * fi)
            return (-c1 + sign * math.sqrt(c1 * c1 - 4 * c2 * c0)) / (2 * c2)

        v = root(a, b, -1.0)
        if v > 0.0:
            ae = -self.f_e * q * fi
            be = b * q * fi * (1 - self.f_e) / (self.s_e * (q * fi + a))
            a, b = ae, be
            v = root(a, b, 1.0)
        f_ce = F_MAX * ((q * fi + a) / (1.0 - v / (L_OPT * b)) - a)
        return v, f_ce, fi

    def heat(self, u: float, a: float, a0: float, l_ce: float, v: float, fi: float) -> float:
        big_a = u if u > a0 else 0.5 * (u + a)
        am, s = big_a**0.6, big_a**2
        vv = v / L_OPT
        short = -self.a_st * vv * (1 - self.f_ft) - self.a_ft * vv * self.f_ft
        if l_ce < L_OPT:
            return self.h_am * am + (short * s if vv < 0 else self.a_l * vv * big_a)
        hdot_am = (0.4 * self.h_am + 0.6 * self.h_am * fi) * am
        return hdot_am + (short * fi * s if vv < 0 else self.a_l * vv * fi * big_a)


def equilibrium(ref: Reference, l_mtc: float, q: float) -> float:
    from scipy.optimize import brentq

    return brentq(
        lambda l_ce: (
            q * ref.f_isom(l_ce) * F_MAX
            + (ref.k_pee * (l_ce - ref.l_pee0) ** 2.5 if l_ce > ref.l_pee0 else 0.0)
            - ref.f_see(l_mtc - l_ce)
        ),
        1e-6,
        l_mtc - 1e-9,
        xtol=1e-15,
        rtol=1e-15,
    )


def synthetic() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """1 s at 1 kHz: a sinusoidal MTC length and a bursty stimulation."""
    t = np.linspace(0.0, 1.0, 1001)
    l_mtc = 0.305 + 0.004 * np.sin(2 * np.pi * 1.5 * t)
    u = 0.02 + 0.3 * np.clip(np.sin(2 * np.pi * 1.5 * t + 0.5), 0.0, None)
    return t, l_mtc, u


def reference_run(t: np.ndarray, l_mtc: np.ndarray, u_raw: np.ndarray) -> np.ndarray:
    """Integrate [l_CE, a, H, W] with solve_ivp, one sample interval at a time."""
    ref = Reference()
    u = np.clip(u_raw, 0.001, 1.0)
    a0 = float(u_raw[0])
    y = np.array([equilibrium(ref, float(l_mtc[0]), a0), a0, 0.0, 0.0])
    out = [y.copy()]
    for k in range(t.size - 1):
        h = t[k + 1] - t[k]
        dl, du = (l_mtc[k + 1] - l_mtc[k]) / h, (u[k + 1] - u[k]) / h

        def rhs(tt: float, yy: np.ndarray, k: int = k, dl: float = dl, du: float = du) -> list[float]:
            s = tt - t[k]
            lm, uu = l_mtc[k] + dl * s, u[k] + du * s
            v, f_ce, fi = ref.mtc(yy[0], lm, dl, yy[1])
            return [
                v,
                (uu - yy[1]) * (ref.c1 * uu + ref.c2),
                ref.heat(uu, yy[1], a0, yy[0], v, fi),
                -f_ce * v / MASS,
            ]

        sol = solve_ivp(rhs, (t[k], t[k + 1]), y, method="DOP853", rtol=1e-11, atol=1e-13)
        y = sol.y[:, -1]
        out.append(y.copy())
    return np.array(out).T


def test_synthetic_drive_matches_an_independent_scipy_integration() -> None:
    t, l_mtc, u = synthetic()
    r = hill.simulate_driven(gm_params(), t, l_mtc=l_mtc, u=u, rtol=1e-10, atol=1e-13)
    y = reference_run(t, l_mtc, u)
    assert r.t.shape == t.shape
    np.testing.assert_allclose(r.l_ce, y[0], rtol=1e-8)
    np.testing.assert_allclose(r.activation, y[1], rtol=1e-8)
    np.testing.assert_allclose(r.heat, y[2], rtol=1e-7, atol=1e-10)
    np.testing.assert_allclose(r.work, y[3], rtol=1e-6, atol=1e-8)
    np.testing.assert_allclose(r.energy, y[2] + np.abs(y[3]), rtol=1e-7, atol=1e-8)
    assert r.summary["energy_model"] == "haeufle2020" and r.summary["flags"] == 0


def test_default_tolerance_and_sample_handling_agree() -> None:
    t, l_mtc, u = synthetic()
    base = hill.simulate_driven(gm_params(), t, l_mtc=l_mtc, u=u)
    fine = hill.simulate_driven(gm_params(), t, l_mtc=l_mtc, u=u, rtol=1e-10, atol=1e-13)
    kinks = hill.simulate_driven(gm_params(), t, l_mtc=l_mtc, u=u, sample_handling="continuous", every=50)
    assert abs(base.energy[-1] / fine.energy[-1] - 1) < 1e-4
    assert abs(kinks.energy[-1] / fine.energy[-1] - 1) < 1e-3
    # Energy balance of the element works (J) and P_SDE >= 0.
    assert abs(fine.summary["energy_balance_residual"]) < 1e-7 * abs(fine.w_ce[-1])
    assert np.all(base.p_sde >= 0.0)


def test_angle_input_and_variants() -> None:
    t, l_mtc, u = synthetic()
    angle = (l_mtc - 0.315) / -0.064
    a = hill.simulate_driven(gm_params(), t, angle=angle, lever_arm=-0.064, l_mtc_ref=0.315, u=u)
    b = hill.simulate_driven(gm_params(), t, l_mtc=l_mtc, u=u)
    np.testing.assert_allclose(a.energy, b.energy, rtol=1e-12)
    um = hill.simulate_driven(gm_params(), t, l_mtc=l_mtc, u=u, energy="umberger2003")
    assert um.summary["energy_model"] == "umberger2003" and um.heat[-1] > b.heat[-1]
    none = hill.simulate_driven(gm_params(), t, l_mtc=l_mtc, u=u, energy=None)
    assert none.summary["energy_model"] is None and np.all(none.heat == 0.0)
    np.testing.assert_allclose(none.work, 0.0)  # no mass without an energy model: W/kg is 0
    fo = hill.simulate_driven(gm_params(), t, l_mtc=l_mtc, u=u, activation="first-order", tau_act=0.02)
    assert fo.summary["activation"] == "first-order"


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(energy="umberger"), "unknown energy model 'umberger'"),
        (dict(activation="hatze"), "unknown activation 'hatze'"),
        (dict(energy_params={"FT": 1.5}), r"FT = 1.5: must be in \[0, 1\]"),
        (dict(energy_params={"mass": -1.0}), "mass = -1"),
        (dict(rtol=-1.0), "rtol"),
        (dict(sample_handling="spline"), "unknown sample_handling"),
    ],
)
def test_bad_arguments_raise_hill_error(kwargs: dict[str, object], match: str) -> None:
    t, l_mtc, u = synthetic()
    with pytest.raises(hill.HillError, match=match):
        hill.simulate_driven(gm_params(), t, l_mtc=l_mtc, u=u, **kwargs)  # type: ignore[arg-type]


def test_bad_inputs_name_the_quantity() -> None:
    t, l_mtc, u = synthetic()
    with pytest.raises(hill.HillError, match="invalid input t"):
        hill.simulate_driven(gm_params(), t[::-1], l_mtc=l_mtc, u=u)
    with pytest.raises(hill.HillError, match="l_MTC samples"):
        hill.simulate_driven(gm_params(), t, l_mtc=l_mtc[:-1], u=u)
    with pytest.raises(hill.HillError, match="no static equilibrium"):
        hill.simulate_driven(gm_params(), t, l_mtc=l_mtc - 0.1, u=u)
    with pytest.raises(TypeError, match="did you mean 'mass'"):
        hill.simulate_driven(gm_params(), t, l_mtc=l_mtc, u=u, energy_params={"mas": 1.0})
