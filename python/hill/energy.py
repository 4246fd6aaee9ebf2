"""Driven simulations and the plantarflexion experiment of Haeufle et al. (2020).

One muscle driven by a sampled MTC length and stimulation, with activation
dynamics, the mechanical power and work of every element and the metabolic
energy model (docs/reference/energy.md#metabolic-energy-expenditure): ``haeufle2020`` (the authors' Simulink wiring, the
default) or ``umberger2003`` (the same heat terms in Umberger's units). All of
it runs in hill-core; this module only shapes arguments and results.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _hill
from ._deprecation import renamed_keywords
from ._errors import HillError
from ._hill import Params
from ._result import ResultMapping
from ._types import DrivenActivation, EnergyModel, SampleHandling, Variant

__all__ = ["DRIVEN_SERIES", "DrivenResult", "PlantarflexionResult", "simulate_driven", "simulate_plantarflexion"]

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
    """The result of ``simulate_driven`` (and ``simulate_plantarflexion``).

    Item access (``result["energy"]``) and ``keys()`` work as for SciPy's ``OdeResult``.
    Built by ``simulate_driven``; the constructor takes the dict the extension returns.

    Parameters
    ----------
    data : mapping
        The series and the summary of one run.

    Attributes
    ----------
    t, l_mtc, dot_l_mtc, u, activation, l_ce, dot_l_ce : numpy.ndarray
        Inputs and state at each output time (units in ``DRIVEN_SERIES``).
    f_mtc, f_ce, f_pee, f_see, f_sde, f_isom : numpy.ndarray
        Element forces (N; f_isom in 1).
    heat_am, heat_sl, heat, work, energy : numpy.ndarray
        Metabolic energy since t[0] (J/kg): activation-maintenance and
        shortening-lengthening heat, their sum H, the work W and E.
    p_ce, p_pee, p_see, p_sde, p_mtc : numpy.ndarray
        Element powers (W).
    w_ce, w_mtc, d_sde, e_see, e_pee : numpy.ndarray
        Element work and dissipation since t[0], stored elastic energies (J).
    flags : numpy.ndarray
        uint8 ``hill.Flag`` bits per output time.
    summary : dict
        energy_model, activation, model (the variant), mass (kg), flags (bits),
        min_see_stretch (m), l_ce_rel_min, l_ce_rel_max, efficiency, rhs_evals,
        steps_accepted, steps_rejected, energy_balance_residual (J).

    Examples
    --------
    >>> import numpy as np, hill
    >>> t = np.linspace(0.0, 0.2, 201)
    >>> r = hill.simulate_driven(hill.Params.flexor_2014(), t, l_mtc=np.full(t.size, 0.264), u=np.full(t.size, 0.5))
    >>> r.t.shape == r.energy.shape, bool(np.all(np.diff(r.heat) >= 0))   # heat only accrues
    (True, True)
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
    """The ``DrivenResult`` of the plantarflexion experiment (every 10 ms), with the comparison.

    Parameters
    ----------
    data : mapping
        The series, the summary and the comparison table of the run.

    Attributes
    ----------
    comparison : dict of str to numpy.ndarray
        At the 31P-MRS times: t (s), measured, predicted, measured_rel, predicted_rel
        (J/kg; ``*_rel`` relative to the first time, 1.96 s).

    See Also
    --------
    simulate_plantarflexion : Runs the experiment.

    Examples
    --------
    >>> import hill
    >>> issubclass(hill.PlantarflexionResult, hill.DrivenResult)   # every driven series, plus
    True
    """

    comparison: dict[str, FloatArray]


def _vector(name: str, value: ArrayLike) -> FloatArray:
    """Return ``value`` as a contiguous 1-D float64 array, or raise HillError naming it."""
    a = np.ascontiguousarray(np.asarray(value, dtype=np.float64))
    if a.ndim != 1:
        raise HillError(f"{name} must be 1-D, got shape {a.shape}")
    return a


@renamed_keywords(model="variant")
def simulate_driven(
    params: Params,
    t: ArrayLike,
    l_mtc: ArrayLike | None = None,
    u: ArrayLike | None = None,
    *,
    angle: ArrayLike | None = None,
    lever_arm: float | None = None,
    l_mtc_ref: float | None = None,
    activation: DrivenActivation = "umberger",
    tau_act: float = 0.01,
    umberger_c1: float | None = None,
    umberger_c2: float | None = None,
    energy: EnergyModel | None = "haeufle2020",
    energy_params: Mapping[str, float] | None = None,
    variant: Variant = "haeufle2014",
    rtol: float = 1e-6,
    atol: float = 1e-9,
    every: int = 1,
    sample_handling: SampleHandling = "intervals",
) -> DrivenResult:
    """Simulate one muscle driven by sampled l_MTC(t) and stimulation u(t).

    Both inputs are linearly interpolated between the samples (dl_MTC/dt is the
    interpolant's slope); u is saturated to [q_0, 1]; a(0) = u[0]; l_CE(0) is the static
    equilibrium. hill-core's Dormand-Prince 5(4) integrates sample interval by sample
    interval (``sample_handling="intervals"``), so no step straddles a kink of the
    inputs; ``"continuous"`` lets the error control step across them instead.

    Parameters
    ----------
    params : Params
        The muscle.
    t : array_like
        Sample times (s), strictly increasing.
    l_mtc : array_like, optional
        MTC length at each sample (m); or give ``angle`` instead.
    u : array_like
        Stimulation at each sample (1).
    angle : array_like, optional
        Joint angle at each sample (rad): ``l_MTC = l_mtc_ref + lever_arm * angle``.
    lever_arm : float, optional
        Lever arm (m; negative when a larger angle shortens the MTC), with ``angle``.
    l_mtc_ref : float, optional
        MTC length at zero angle (m), with ``angle``.
    activation : {"umberger", "first-order", "none"}, default "umberger"
        Activation dynamics: Umberger/He ``da/dt = (u - a)(c1 u + c2)``, first order
        (``tau_act``) or none (``q = u``).
    tau_act : float, default 0.01
        First-order activation time constant (s).
    umberger_c1, umberger_c2 : float, optional
        Umberger/He rates (1/s); by default from the fast-twitch fraction ``FT``.
    energy : {"haeufle2020", "umberger2003"} or None, default "haeufle2020"
        The metabolic energy model (docs/reference/energy.md#metabolic-energy-expenditure);
        ``None``: no heat (work is still computed).
    energy_params : dict of str to float, optional
        ``FT``, ``rho`` (kg/m^3), ``tension`` (N/m^2), ``v_max_ST`` (l_CEopt/s) shape the
        defaults (``mass = rho F_max / tension l_CEopt``); ``h_AM``, ``S``, ``alpha_ST``,
        ``alpha_FT``, ``alpha_L``, ``f_FT``, ``mass`` override single values.
    variant : {"haeufle2014", "previous"}, default "haeufle2014"
        The model variant (``model=`` is its deprecated name).
    rtol, atol : float, default 1e-6, 1e-9
        Integrator tolerances (every state component); rtol at least 2.2e-14.
    every : int, default 1
        Output every n-th sample (and the last).
    sample_handling : {"intervals", "continuous"}, default "intervals"
        How the integrator meets the kinks of the interpolated inputs.

    Returns
    -------
    DrivenResult
        The series at the output times and the run's summary.

    Raises
    ------
    HillError
        Invalid parameters or inputs (naming the quantity and its range), e.g. times that
        do not increase, or neither/both of ``l_mtc`` and ``angle``.
    IntegrationError
        The integration failed (attribute ``t``: the time).
    TypeError
        An unknown ``energy_params`` name.

    Examples
    --------
    >>> import numpy as np, hill
    >>> t = np.linspace(0.0, 1.0, 1001)                     # s
    >>> l = 0.264 + 0.005 * np.sin(2 * np.pi * t)           # l_MTC(t) (m)
    >>> u = np.where(t < 0.5, 0.8, 0.05)                    # stimulation
    >>> r = hill.simulate_driven(hill.Params.flexor_2014(), t, l_mtc=l, u=u)
    >>> r.t.size, bool(abs(r.summary["energy_balance_residual"]) < 1e-6)
    (1001, True)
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
        variant=variant,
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
    energy: EnergyModel = "haeufle2020",
    *,
    rtol: float = 1e-6,
    atol: float = 1e-9,
    sample_handling: SampleHandling = "intervals",
) -> PlantarflexionResult:
    """Run the plantarflexion experiment of Haeufle et al. (2020) on the shipped data.

    The GM of docs/reference/plantarflexion.md#gm-muscle (2014 variant, Umberger activation) driven for 60 s by the
    measured ankle angle and EMG (4 kHz); output every 10 ms. About a second of
    computation.

    Parameters
    ----------
    energy : {"haeufle2020", "umberger2003"}, default "haeufle2020"
        The metabolic energy model.
    rtol, atol : float, default 1e-6, 1e-9
        Integrator tolerances.
    sample_handling : {"intervals", "continuous"}, default "intervals"
        As for ``simulate_driven``.

    Returns
    -------
    PlantarflexionResult
        Arrays t (s), energy, heat, work (J/kg), activation (1), f_mtc (N), l_ce (m) and
        the other ``DRIVEN_SERIES``; ``comparison`` (predicted vs measured energy at the
        31P-MRS times, raw and relative to 1.96 s); ``summary``.

    Raises
    ------
    HillError
        An unknown energy model or sample handling, invalid tolerances.
    IntegrationError
        The integration failed.

    Examples
    --------
    >>> import hill
    >>> pf = hill.simulate_plantarflexion()              # 60 s of data at 4 kHz
    >>> float(pf.t[-1]), round(float(pf.comparison["t"][0]), 9)   # data end, first 31P-MRS time
    (60.0, 1.96)
    """
    return PlantarflexionResult(
        _hill.simulate_plantarflexion_flat(energy, rtol=rtol, atol=atol, sample_handling=sample_handling)
    )
