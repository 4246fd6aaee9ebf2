"""Driven simulations and the plantarflexion experiment of Haeufle et al. (2020).

One muscle driven by a sampled MTC length and stimulation, with activation
dynamics, the mechanical power and work of every element and the metabolic
energy model (energy.md): ``haeufle2020`` (the authors' Simulink wiring, the
default) or ``umberger2003`` (the same heat terms in Umberger's units). All of
it runs in hill-core; this module only shapes arguments and results.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _hill
from ._hill import HillError, Params
from ._result import ResultMapping

FloatArray = NDArray[np.float64]

#: Series of a DrivenResult (arrays, one value per output time) and their units.
DRIVEN_SERIES: dict[str, str] = {
    "t": "s",
    "l_mtc": "m",
    "dot_l_mtc": "m/s",
    "u": "1 (saturated stimulation)",
    "activation": "1 (a = q)",
    "l_ce": "m",
    "dot_l_ce": "m/s",
    "f_mtc": "N",
    "f_ce": "N",
    "f_pee": "N",
    "f_see": "N",
    "f_sde": "N",
    "f_isom": "1",
    "heat_am": "J/kg (activation-maintenance heat)",
    "heat_sl": "J/kg (shortening-lengthening heat)",
    "heat": "J/kg (H)",
    "work": "J/kg (W, signed)",
    "energy": "J/kg (E = H + |W| for haeufle2020, H + W for umberger2003)",
    "p_ce": "W (power delivered by the CE)",
    "p_pee": "W (rate of PEE stored energy)",
    "p_see": "W (rate of SEE stored energy)",
    "p_sde": "W (dissipated in the SDE)",
    "p_mtc": "W (power delivered by the MTC)",
    "w_ce": "J (work of the CE since t[0])",
    "w_mtc": "J (work of the MTC since t[0])",
    "d_sde": "J (dissipated since t[0])",
    "e_see": "J (stored in the SEE)",
    "e_pee": "J (stored in the PEE)",
}


class DrivenResult(ResultMapping):
    """The result of simulate_driven / simulate_plantarflexion.

    Attributes are NumPy arrays named as DRIVEN_SERIES (units there): t (s), energy,
    heat, heat_am, heat_sl, work (J/kg), activation (1), f_mtc (N), l_ce (m), the
    element powers p_* (W) and works w_ce, w_mtc, d_sde (J), stored energies e_see,
    e_pee (J), flags (uint8 per sample); summary (dict: energy_model, activation,
    model, mass (kg), flags, min_see_stretch (m), l_ce_rel_min/max, efficiency,
    rhs_evals, steps_accepted, steps_rejected, energy_balance_residual (J)).
    """

    t: FloatArray
    energy: FloatArray
    heat: FloatArray
    heat_am: FloatArray
    heat_sl: FloatArray
    work: FloatArray
    activation: FloatArray
    f_mtc: FloatArray
    l_ce: FloatArray
    summary: dict[str, Any]

    def __init__(self, data: Mapping[str, Any]) -> None:
        """Build from the dict returned by the extension."""
        for key, value in data.items():
            setattr(self, key, value)

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"{type(self).__name__}(energy_model={s['energy_model']!r}, n={self.t.size}, "
            f"E_end={float(self.energy[-1]):.4g} J/kg, nfev={s['rhs_evals']})"
        )


class PlantarflexionResult(DrivenResult):
    """DrivenResult of the plantarflexion experiment (every 10 ms), plus comparison.

    comparison: dict of arrays at the 31P-MRS times: t (s), measured, predicted,
    measured_rel, predicted_rel (J/kg; *_rel relative to the first time, 1.96 s).
    """

    comparison: dict[str, FloatArray]


def _vector(name: str, value: ArrayLike) -> FloatArray:
    a = np.ascontiguousarray(np.asarray(value, dtype=np.float64))
    if a.ndim != 1:
        raise HillError(f"{name} must be 1-D, got shape {a.shape}")
    return a


def simulate_driven(
    params: Params,
    t: ArrayLike,
    l_mtc: ArrayLike | None = None,
    u: ArrayLike | None = None,
    *,
    angle: ArrayLike | None = None,
    lever_arm: float | None = None,
    l_mtc_ref: float | None = None,
    activation: str = "umberger",
    tau_act: float = 0.01,
    umberger_c1: float | None = None,
    umberger_c2: float | None = None,
    energy: str | None = "haeufle2020",
    energy_params: Mapping[str, float] | None = None,
    model: str = "haeufle2014",
    rtol: float = 1e-6,
    atol: float = 1e-9,
    every: int = 1,
    sample_handling: str = "intervals",
) -> DrivenResult:
    """Simulate one muscle driven by sampled l_MTC(t) and stimulation u(t).

    Both inputs are linearly interpolated between the samples (dl_MTC/dt is the
    interpolant's slope); u is saturated to [q_0, 1]; a(0) = u[0]; l_CE(0) is the
    static equilibrium. hill-core's Dormand-Prince 5(4) integrates sample interval by
    sample interval (sample_handling="intervals"), so no step straddles a kink of the
    inputs; "continuous" lets the error control step across them instead.

    Args:
        params: the muscle (hill.Params).
        t: sample times (s), strictly increasing.
        l_mtc: MTC length at each sample (m); or give angle instead.
        u: stimulation at each sample (1).
        angle, lever_arm, l_mtc_ref: joint angle (rad), lever arm (m) and reference
            length (m): l_MTC = l_mtc_ref + lever_arm * angle.
        activation: "umberger" (da/dt = (u - a)(c1 u + c2)), "first-order"
            (tau_act, s) or "none" (q = u).
        umberger_c1, umberger_c2: 1/s; default from the fast-twitch fraction FT.
        energy: "haeufle2020", "umberger2003" or None (no heat; work is still computed).
        energy_params: FT, rho (kg/m^3), tension (N/m^2), v_max_ST (l_CEopt/s) shape the
            defaults (mass = rho F_max / tension l_CEopt); h_AM, S, alpha_ST, alpha_FT,
            alpha_L, f_FT, mass override single values.
        model: "haeufle2014" or "previous".
        rtol, atol: integrator tolerances (every state component).
        every: output every n-th sample (and the last).
        sample_handling: "intervals" or "continuous".

    Returns:
        A DrivenResult.

    Raises:
        HillError: invalid parameters or inputs (naming the quantity and its range).
        IntegrationError: the integration failed (attribute t holds the time).
        TypeError: an unknown energy_params name.
    """
    tt = _vector("t", t)
    if angle is not None:
        if l_mtc is not None:
            raise HillError("give either l_mtc or angle (with lever_arm and l_mtc_ref), not both")
        if lever_arm is None or l_mtc_ref is None:
            raise HillError("angle needs lever_arm (m) and l_mtc_ref (m)")
        lengths = float(l_mtc_ref) + float(lever_arm) * _vector("angle", angle)
    elif l_mtc is None:
        raise HillError("l_mtc (or angle with lever_arm and l_mtc_ref) is required")
    else:
        lengths = _vector("l_mtc", l_mtc)
    if u is None:
        raise HillError("u (the stimulation samples) is required")
    data = _hill.simulate_driven_flat(
        params,
        tt,
        lengths,
        _vector("u", u),
        model=model,
        activation=activation,
        tau_act=tau_act,
        umberger_c1=umberger_c1,
        umberger_c2=umberger_c2,
        energy=energy,
        energy_params=dict(energy_params) if energy_params is not None else None,
        rtol=rtol,
        atol=atol,
        every=every,
        sample_handling=sample_handling,
    )
    return DrivenResult(data)


def simulate_plantarflexion(
    energy: str = "haeufle2020",
    *,
    rtol: float = 1e-6,
    atol: float = 1e-9,
    sample_handling: str = "intervals",
) -> PlantarflexionResult:
    """Run the plantarflexion experiment of Haeufle et al. (2020) on the shipped data.

    The GM of energy.md (2014 model, Umberger activation) driven for 60 s by the
    measured ankle angle and EMG (4 kHz); output every 10 ms.

    Returns:
        A PlantarflexionResult: arrays t (s), energy, heat, work (J/kg), activation (1),
        f_mtc (N), l_ce (m) and the other DRIVEN_SERIES; comparison (predicted vs
        measured energy at the 31P-MRS times, raw and relative to 1.96 s); summary.
    """
    return PlantarflexionResult(
        _hill.simulate_plantarflexion_flat(
            energy, rtol=rtol, atol=atol, sample_handling=sample_handling
        )
    )
