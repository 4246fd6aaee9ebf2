"""The paper's elbow-arm scenario (section 3): ``simulate_arm``, ``ArmResult``, ``sweep_arm``.

The integration (hill-core's Dormand-Prince 5(4)), the events and the summary all run in
the core; this module checks arguments and lays the results out as SciPy's ``OdeResult``
and as typed NumPy columns.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _hill
from ._deprecation import renamed_keywords, warn_renamed
from ._errors import HillError
from ._evaluate import FloatArray, _as_float64
from ._hill import SUMMARY_KEYS, ArmModel
from ._result import ResultMapping
from ._types import Activation, ScenarioLike, Variant

UInt8Array = NDArray[np.uint8]


class ArmResult(ResultMapping):
    """The outcome of ``simulate_arm``, laid out like SciPy's ``OdeResult``.

    Item access (``result["t"]``) and ``keys()`` work as for ``OdeResult``. Built by
    ``simulate_arm``; the constructor takes the dict the extension returns.

    Parameters
    ----------
    data : mapping
        The series, ``summary`` and (with ``work=True``) ``work`` of one run.

    Attributes
    ----------
    t : numpy.ndarray
        Sample times (s), shape (n,): t = 0 and every accepted step, or ``t_eval``.
    y : numpy.ndarray
        States, shape (n_states, n): phi (rad), dphi/dt (rad/s), l_CE_flex, l_CE_ext (m)
        and, with activation dynamics, both activation states.
    phi, phi_deg, omega, omega_deg_s : numpy.ndarray
        Elbow angle (rad, deg) and angular velocity (rad/s, deg/s), shape (n,).
    flexor_q, flexor_l_mtc, ..., extensor_flags : numpy.ndarray
        Per-muscle series of shape (n,), ``flexor_<name>`` and ``extensor_<name>`` for
        the names of ``hill._hill.MUSCLE_SERIES``: q, l_mtc (m), lever_arm (m), l_ce (m),
        dot_l_ce (m/s), f_mtc, f_see, f_pee, f_ce, f_sde (N), f_isom (1), branch (uint8:
        0 concentric, 1 eccentric) and flags (uint8, ``hill.Flag`` bits).
    summary : dict
        model (the variant name, as the CLI's files call it), t_reach_s (None if never
        reached, 0.0 if the arm starts at or past the target), omega_max_deg_s,
        t_omega_max_s, phi_max_deg, phi_end_deg, rhs_evals, steps_accepted,
        steps_rejected, stage_retries (steps retried at a quarter size after a stage
        left the muscle model's domain), flexor_flags and extensor_flags (lists of flag
        names: the union over every muscle evaluation of the run, Runge-Kutta stages
        included).
    t_events : list of numpy.ndarray
        ``[times the target was reached]``, as ``solve_ivp``'s ``t_events`` for one
        event: shape (1,) if the target was reached, (0,) otherwise.
    work : dict or None
        With ``simulate_arm(..., work=True)``, each muscle's element work over the run,
        ``{"flexor": {...}, "extensor": {...}}``, each a dict of floats (J): w_ce (work
        done by the CE, integral of -F_CE dl_CE/dt), w_mtc (work done by the MTC on the
        arm, integral of -F_MTC dl_MTC/dt), d_sde (dissipated in the serial damper,
        >= 0), de_see and de_pee (change of the stored elastic energies, end - start)
        and residual (w_ce - (w_mtc + de_see + de_pee + d_sde), zero up to the
        integration error); None otherwise.
    variant : str
        The model variant (``model`` is its deprecated name).
    nfev : int
        Right-hand-side evaluations.
    status : int
        0 (failures raise ``IntegrationError`` instead).
    message : str
        The solver's message.
    success : bool
        True.

    Examples
    --------
    >>> import hill
    >>> run = hill.simulate_arm("previous", t_eval=[0.0, 0.5, 1.0])
    >>> run.t.tolist(), run.y.shape, run.success
    ([0.0, 0.5, 1.0], (4, 3), True)
    >>> run["phi"] is run.phi, run.variant
    (True, 'previous')
    """

    t: FloatArray
    y: NDArray[np.float64]
    phi: FloatArray
    phi_deg: FloatArray
    omega: FloatArray
    omega_deg_s: FloatArray
    flexor_q: FloatArray
    flexor_l_mtc: FloatArray
    flexor_lever_arm: FloatArray
    flexor_l_ce: FloatArray
    flexor_dot_l_ce: FloatArray
    flexor_f_mtc: FloatArray
    flexor_f_see: FloatArray
    flexor_f_pee: FloatArray
    flexor_f_isom: FloatArray
    flexor_f_ce: FloatArray
    flexor_f_sde: FloatArray
    flexor_branch: UInt8Array
    flexor_flags: UInt8Array
    extensor_q: FloatArray
    extensor_l_mtc: FloatArray
    extensor_lever_arm: FloatArray
    extensor_l_ce: FloatArray
    extensor_dot_l_ce: FloatArray
    extensor_f_mtc: FloatArray
    extensor_f_see: FloatArray
    extensor_f_pee: FloatArray
    extensor_f_isom: FloatArray
    extensor_f_ce: FloatArray
    extensor_f_sde: FloatArray
    extensor_branch: UInt8Array
    extensor_flags: UInt8Array
    summary: dict[str, Any]
    work: dict[str, dict[str, float]] | None
    t_events: list[FloatArray]
    variant: Variant
    nfev: int
    status: int
    message: str
    success: bool

    def __init__(self, data: Mapping[str, Any]) -> None:
        self.work = None
        for key, value in data.items():
            setattr(self, key, value)
        self.variant = cast(Variant, str(self.summary["model"]))
        self.nfev = int(self.summary["rhs_evals"])
        reach = self.summary["t_reach_s"]
        self.t_events = [np.array([] if reach is None else [float(reach)], dtype=np.float64)]
        self.status = 0
        self.message = "The solver successfully reached the end of the integration interval."
        self.success = True

    @property
    def model(self) -> Variant:
        """Deprecated name of ``variant`` (emits a DeprecationWarning)."""
        warn_renamed("ArmResult", "model", "variant")
        return self.variant

    def __repr__(self) -> str:
        s = self.summary
        reach = "never" if s["t_reach_s"] is None else f"{s['t_reach_s']:.4f} s"
        return (
            f"ArmResult(variant={self.variant!r}, n={self.t.size}, t_reach={reach}, "
            f"omega_max={s['omega_max_deg_s']:.1f} deg/s, phi_end={s['phi_end_deg']:.2f} deg, "
            f"nfev={self.nfev})"
        )


@renamed_keywords(model="variant", params="scenario")
def simulate_arm(
    variant: Variant = "haeufle2014",
    *,
    t_end: float | None = None,
    rtol: float = 1e-6,
    atol: float = 1e-9,
    t_eval: ArrayLike | None = None,
    activation: Activation | None = None,
    scenario: ScenarioLike = None,
    work: bool = False,
    **overrides: Any,
) -> ArmResult:
    """Simulate the paper's elbow-arm scenario (the paper's section 3, docs/reference/arm-scenario.md).

    Two antagonistic muscles move the forearm (Eq. 20) from 45 deg toward 135 deg;
    hill-core integrates the arm and both CE lengths with Dormand-Prince 5(4) and records
    when the target is reached.

    Parameters
    ----------
    variant : {"haeufle2014", "previous"}, default "haeufle2014"
        The model variant (positional, or ``variant=``; ``model=`` is its deprecated name).
    t_end : float, optional
        Simulated time (s); ``None`` keeps the scenario's (default 1.0).
    rtol : float, default 1e-6
        Relative tolerance of every state component; at least 100 machine epsilons
        (2.2e-14), below which no step can meet it.
    atol : float, default 1e-9
        Absolute tolerance (units of each component), >= 0.
    t_eval : array_like, optional
        Non-decreasing sample times within [0, t_end] (dense output); ``None`` samples
        t = 0 and every accepted step.
    activation : {"none", "first-order", "hatze", "umberger", "millard"}, optional
        Activation dynamics; ``None`` keeps the scenario's (default "none").
    scenario : ArmScenario, dict, str or os.PathLike, optional
        The scenario: ``None`` (defaults), an ``ArmScenario``, a dict of ``ArmScenario``
        keywords, or the path of a TOML parameter file. ``params=`` is its deprecated
        name.
    work : bool, default False
        Also integrate each muscle's element work (Gauss-Legendre quadrature of the
        element powers on every step's dense output) into ``ArmResult.work``; the
        integration itself is the same.
    **overrides
        ``ArmScenario`` keywords applied on top: ``I``, ``q_flex``, ``q_ext``,
        ``phi0_deg``, ``phi_des_deg``, ``reach_tol_deg``, ``flex_lmtc=[...]``,
        ``ext_lmtc=[...]``, ``tau_act``, ``hatze_*``, ``geometry``, ``a_e``,
        ``flexor=Params``, ``extensor=Params``.

    Returns
    -------
    ArmResult
        ``t``, ``y``, named series, ``summary``, ``t_events``, ``nfev``, ``status``,
        ``message``, ``success`` (and ``work``).

    Raises
    ------
    HillError
        An invalid scenario, tolerance (named, with the allowed range) or sample time;
        an unknown variant or activation.
    IntegrationError
        The integration failed after the start (attribute ``t``: the time).
    TypeError
        An unknown keyword.

    See Also
    --------
    ArmModel : The same equations for ``scipy.integrate.solve_ivp``.
    sweep_arm : Many runs in parallel.

    Examples
    --------
    >>> import numpy as np, hill
    >>> run = hill.simulate_arm("haeufle2014", t_eval=np.linspace(0.0, 1.0, 101))
    >>> run.y.shape, run.t_events[0].shape                   # the target was reached
    ((4, 101), (1,))
    >>> s = run.summary
    >>> bool(s["phi_max_deg"] >= run.phi_deg.max() - 1e-9), s["flexor_flags"]
    (True, [])
    >>> hill.simulate_arm(rtol=1e-300, atol=0.0)
    Traceback (most recent call last):
        ...
    hill.HillError: invalid parameter rtol = 1e-300: must be finite and >= 2.220446049250313e-14
    """
    if t_end is not None:
        overrides["t_end"] = t_end
    arm = ArmModel(variant, scenario=scenario, activation=activation, **overrides)
    times = None
    if t_eval is not None:
        times = np.ascontiguousarray(_as_float64("t_eval", t_eval))
        if times.ndim != 1:
            raise HillError(f"t_eval must be 1-D, got shape {times.shape}")
        down = np.flatnonzero(np.diff(times) < 0)
        if down.size:
            i = int(down[0]) + 1
            raise HillError(
                f"t_eval must be non-decreasing: t_eval[{i}] = {float(times[i])!r} "
                f"< t_eval[{i - 1}] = {float(times[i - 1])!r}"
            )
    return ArmResult(arm._run(rtol, atol, times, work))


def _sweep_columns(runs: Mapping[str, ArrayLike] | Sequence[Mapping[str, float]]) -> dict[str, FloatArray]:
    """Normalise ``runs`` (a dict of equal-length arrays, or a list of dicts) to 1-d float64 columns."""
    if isinstance(runs, Mapping):
        cols = {str(k): np.ascontiguousarray(_as_float64(str(k), v)).reshape(-1) for k, v in runs.items()}
        shapes = {k: np.shape(v) for k, v in runs.items()}
        if any(len(s) > 1 for s in shapes.values()):
            raise HillError(f"ragged sweep: every column must be 1-d, got shapes {shapes}")
    else:
        rows = list(runs)
        names = list(dict.fromkeys(k for r in rows for k in r))
        for i, r in enumerate(rows):
            missing = [k for k in names if k not in r]
            if missing:
                raise HillError(f"ragged sweep: run {i} lacks {', '.join(missing)}")
        cols = {k: np.array([r[k] for r in rows], dtype=np.float64) for k in names}
    lengths = {k: v.size for k, v in cols.items()}
    if len(set(lengths.values())) > 1:
        raise HillError(f"ragged sweep: columns have different lengths {lengths}")
    return cols


#: The sweep columns that hold text: the variant name and the error message of each run.
_TEXT_COLUMNS = ("model", "error")


@renamed_keywords(model="variant", params="scenario")
def sweep_arm(
    runs: Mapping[str, ArrayLike] | Sequence[Mapping[str, float]] | str | os.PathLike[str],
    *,
    variant: Variant = "haeufle2014",
    threads: int | None = None,
    rtol: float = 1e-6,
    atol: float = 1e-9,
    scenario: ScenarioLike = None,
) -> dict[str, NDArray[Any]]:
    """Run the elbow-arm scenario once per run, in parallel, with the GIL released.

    Each row equals ``simulate_arm`` for that run exactly, for any number of threads.

    Parameters
    ----------
    runs : dict of array_like, list of dict, str or os.PathLike
        The varied parameters: a dict of equal-length arrays, a list of dicts with the
        same keys, or the path of a grid file as ``hill sweep --grid`` reads it
        (``.toml``: the cartesian product of its axes, ``.csv``: one row per run). Names
        are the fields of docs/reference/arm-scenario.md#arm-field-names (``I``, ``q_flex``, ``q_ext``, ``phi0_deg``,
        ``t_end``, ``flex_lmtc[0]``, ...) and muscle parameters as
        ``"flexor.<code name>"`` / ``"extensor.<code name>"`` (e.g. ``"flexor.F_max"``;
        the deprecated ``v_*`` exponent names still work).
    variant : {"haeufle2014", "previous"}, default "haeufle2014"
        The model variant (``model=`` is its deprecated name).
    threads : int, optional
        ``None`` uses every core; n in 1..1024 uses at most n (clamped to the cores
        available). Rows do not depend on it.
    rtol, atol : float, default 1e-6, 1e-9
        The integrator's tolerances, checked (as for ``simulate_arm``) before any run.
    scenario : ArmScenario, dict, str or os.PathLike, optional
        The base scenario the runs modify, as for ``simulate_arm`` (``params=`` is its
        deprecated name).

    Returns
    -------
    dict of str to numpy.ndarray
        1-d arrays in input order: one float64 array per varied parameter; ``model``
        (str, the variant); one per metric of ``simulate_arm(...).summary``: float64
        (``t_reach_s`` is NaN where the target was never reached; NaN where a run
        failed), int64 counts (``rhs_evals``, ``steps_accepted``, ``steps_rejected``,
        ``stage_retries``; -1 where a run failed) and uint8 bit sets ``flexor_flags``,
        ``extensor_flags`` (as ``MtcResult.flags``; 0 where a run failed); and ``error``
        (str: the run's error message, ``""`` where it succeeded).

    Raises
    ------
    HillError
        An unknown parameter name (with the closest valid one), ragged columns, an
        empty sweep, an unknown variant, invalid tolerances, a bad grid file.
    OSError
        The grid file cannot be read.

    See Also
    --------
    hill.dask.sweep_arm : The same over a Dask cluster.

    Notes
    -----
    The columns are copied into the core before the GIL is released, so other Python
    threads may keep using (and writing) the arrays passed in ``runs``.

    Examples
    --------
    >>> import numpy as np, hill
    >>> rows = hill.sweep_arm({"q_flex": [0.5, 0.66, 3.0]}, threads=2)
    >>> rows["error"].tolist()[:2], rows["rhs_evals"].dtype, rows["flexor_flags"].dtype
    (['', ''], dtype('int64'), dtype('uint8'))
    >>> str(rows["error"][2])                                  # a failed run keeps its row
    'invalid parameter q_flex = 3: must be in [0.001, 1]'
    >>> one = hill.simulate_arm(q_flex=0.66).summary
    >>> bool(rows["omega_max_deg_s"][1] == one["omega_max_deg_s"])
    True
    """
    if isinstance(runs, (str, os.PathLike)):
        runs = dict(zip(*_hill.read_grid(runs), strict=True))
    cols = _sweep_columns(runs)
    names = list(cols)
    out = _hill.sweep_arm_flat(names, [cols[k] for k in names], variant, threads, rtol, atol, scenario)
    result: dict[str, NDArray[Any]] = {k: cols[k] for k in names}
    for k in (*SUMMARY_KEYS, "error"):
        result[k] = np.array(out[k], dtype=str) if k in _TEXT_COLUMNS else np.asarray(out[k])
    return result
