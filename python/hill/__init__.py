"""The Haeufle et al. (2014) Hill-type muscle-tendon model, vectorised over NumPy arrays.

The model (contractile element with concentric and eccentric force-velocity
relation, parallel elastic, serial elastic and serial damping element) runs in
the Rust crate hill-core; this package translates NumPy arrays to it and back.

    >>> import hill
    >>> flexor = hill.Params.flexor_2014()
    >>> l_ce = hill.equilibrium_l_ce(flexor, 0.264, 0.5)        # static equilibrium (m)
    >>> out = hill.evaluate(flexor, l_ce, 0.264, 0.0, 0.5)     # isometric
    >>> round(float(out.f_mtc), 2)
    699.66

Main entry points:

- Params: one muscle's parameters by model.md's code names (F_max, l_CEopt, ...).
- evaluate(params, l_ce, l_mtc, dot_l_mtc, q): every element force and dl_CE/dt,
  broadcasting over arrays (an MtcResult).
- equilibrium_l_ce(params, l_mtc, q): the initial condition of section 2.6.
- simulate_arm(model, ...): the paper's elbow-arm scenario (an ArmResult).
- ArmModel(model, ...): the arm's equations of motion for scipy.integrate.solve_ivp.
- ArmScenario: the scenario's parameters, readable from / writable to TOML files.
- simulate_driven(params, t, l_mtc=..., u=...): one muscle driven by sampled
  inputs, with activation, element powers and metabolic energy (a DrivenResult).
- simulate_plantarflexion(energy=...): the in-vivo experiment of Haeufle et al.
  (2020) on the shipped data, with the comparison table.
- HillError (a ValueError): every invalid parameter, input or scenario;
  IntegrationError (a HillError) when an arm simulation fails, with the time.
"""

from __future__ import annotations

import enum
import os
from collections.abc import Iterator, Mapping, Sequence
from typing import Any, Literal, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _hill
from ._hill import (
    ACTIVATIONS,
    BRANCH_CONCENTRIC,
    BRANCH_ECCENTRIC,
    FLAG_C2_NEAR_ZERO,
    FLAG_CONCENTRIC_DISCRIMINANT_CLAMPED,
    FLAG_ECCENTRIC_DISCRIMINANT_CLAMPED,
    FLAG_ECCENTRIC_ROOT_NEGATIVE,
    FLAG_NEGATIVE_FORCE,
    FLAG_SEE_SLACK,
    JACOBIAN_WRT,
    KINK_BRANCH_SWITCH,
    KINK_LIMB_SWITCH,
    KINK_PEE_SLACK,
    KINK_SEE_LINEAR,
    KINK_SEE_SLACK,
    KINK_TOLERANCE,
    FLAG_INVALID_INPUT,
    FLAGS,
    MODELS,
    PAPER,
    RESIDUAL_WRT,
    SUMMARY_KEYS,
    ArmModel,
    ArmScenario,
    HillError,
    IntegrationError,
    Params,
    __version__,
    flag_names,
    kink_names,
)
from ._hill import ENERGY_MODELS
from ._result import ResultMapping
from .energy import DrivenResult, PlantarflexionResult, simulate_driven, simulate_plantarflexion

__all__ = [
    "ACTIVATIONS",
    "BRANCH_CONCENTRIC",
    "BRANCH_ECCENTRIC",
    "FLAG_C2_NEAR_ZERO",
    "FLAG_CONCENTRIC_DISCRIMINANT_CLAMPED",
    "FLAG_ECCENTRIC_DISCRIMINANT_CLAMPED",
    "FLAG_ECCENTRIC_ROOT_NEGATIVE",
    "FLAG_NEGATIVE_FORCE",
    "FLAG_SEE_SLACK",
    "JACOBIAN_WRT",
    "KINK_BRANCH_SWITCH",
    "KINK_LIMB_SWITCH",
    "KINK_PEE_SLACK",
    "KINK_SEE_LINEAR",
    "KINK_SEE_SLACK",
    "KINK_TOLERANCE",
    "FLAG_INVALID_INPUT",
    "MODELS",
    "PAPER",
    "RESIDUAL_WRT",
    "SUMMARY_KEYS",
    "ArmModel",
    "ArmResult",
    "ArmScenario",
    "Branch",
    "Flag",
    "HillError",
    "IntegrationError",
    "MtcResult",
    "Params",
    "__version__",
    "equilibrium_l_ce",
    "evaluate",
    "flag_names",
    "kink_names",
    "residual",
    "simulate_arm",
    "sweep_arm",
    "ENERGY_MODELS",
    "DrivenResult",
    "PlantarflexionResult",
    "simulate_driven",
    "simulate_plantarflexion",
]

FloatArray = NDArray[np.float64]
UInt8Array = NDArray[np.uint8]


class Branch(enum.IntEnum):
    """The branch of the force-velocity relation a state is on (MtcResult.branch values).

    CONCENTRIC (0): the concentric hyperbola, Eq. 3 (every state of the "previous"
    model); ECCENTRIC (1): the eccentric hyperbola, Eq. 8 (2014 model, dl_CE/dt > 0).
    """

    CONCENTRIC = BRANCH_CONCENTRIC
    ECCENTRIC = BRANCH_ECCENTRIC


#: The flag bits of MtcResult.flags and the arm series (an enum.IntFlag): the
#: numerical corner cases hill-core reports (hill._hill.FLAGS lists them), plus
#: INVALID_INPUT, set by evaluate(..., errors="nan") on a state it replaced by NaN.
#: Flag(bits) decodes a value, flag_names(bits) gives the names.
Flag = enum.IntFlag("Flag", dict(FLAGS), module=__name__)  # type: ignore[misc]


def _as_real(name: str, value: ArrayLike) -> NDArray[Any]:
    """Return one input as an array of a real dtype float64 represents exactly.

    Masked arrays and longdouble raise HillError (hill would silently drop the mask
    or round); non-real dtypes raise TypeError. Nothing is copied or converted.
    """
    if isinstance(value, np.ma.MaskedArray):
        raise HillError(
            f"{name} is a masked array: hill does not skip masked states; pass "
            f"{name}.filled(np.nan) with errors='nan', or the unmasked states only"
        )
    a = np.asarray(value)
    if a.dtype.kind not in "iuf":
        raise TypeError(f"{name} must be real numbers, got dtype {a.dtype}")
    if a.dtype.kind == "f" and a.dtype.itemsize > 8:
        raise HillError(
            f"{name} has dtype {a.dtype} (longdouble): hill computes in float64 and would "
            f"round it; convert explicitly with .astype(np.float64)"
        )
    return a


def _as_float64(name: str, value: ArrayLike) -> FloatArray:
    """Convert one input to a float64 array (checked as _as_real)."""
    return _as_real(name, value).astype(np.float64, copy=False)


def _broadcast_shape(arrays: Mapping[str, NDArray[Any]]) -> tuple[int, ...]:
    """Return the broadcast shape of the inputs, or raise HillError naming their shapes."""
    try:
        return tuple(np.broadcast_shapes(*(a.shape for a in arrays.values())))
    except ValueError:
        shapes = ", ".join(f"{n} {a.shape}" for n, a in arrays.items())
        raise HillError(f"inputs do not broadcast together: {shapes}") from None


def _broadcast(
    inputs: Mapping[str, ArrayLike],
) -> tuple[tuple[int, ...], list[FloatArray]]:
    """Broadcast the inputs together; return the shape and flat C-contiguous float64 copies."""
    arrays = {name: _as_float64(name, v) for name, v in inputs.items()}
    shape = _broadcast_shape(arrays)
    flat = [np.ascontiguousarray(np.broadcast_to(a, shape)).reshape(-1) for a in arrays.values()]
    return shape, flat


def _located(err: HillError, shape: tuple[int, ...], offset: int = 0) -> HillError:
    """Add the multi-index to a batch error (attributes index, multi_index, reason).

    offset is the flat index of the chunk the error's index counts from.
    """
    index = getattr(err, "index", None)
    reason = getattr(err, "reason", None)
    if index is None or reason is None:
        return err
    index += offset
    multi = tuple(int(i) for i in np.unravel_index(index, shape)) if shape else ()
    if len(shape) == 0:
        message = str(reason)
    elif len(shape) == 1:
        message = f"state {index}: {reason}"
    else:
        message = f"state {index} (index {multi}): {reason}"
    located = HillError(message)
    located.index = index  # type: ignore[attr-defined]
    located.multi_index = multi  # type: ignore[attr-defined]
    located.reason = reason  # type: ignore[attr-defined]
    return located


def _check_params(params: object) -> Params:
    if not isinstance(params, Params):
        raise TypeError(f"params must be a hill.Params, got {type(params).__name__}")
    return params


MtcResult = _hill.MtcResult

#: States per chunk when hill.evaluate must convert or broadcast its inputs.
_CHUNK = 1 << 16


def evaluate(
    params: Params,
    l_ce: ArrayLike,
    l_mtc: ArrayLike,
    dot_l_mtc: ArrayLike,
    q: ArrayLike,
    *,
    model: str = "haeufle2014",
    threads: int | None = None,
    outputs: str | Sequence[str] | None = None,
    errors: str = "raise",
    jacobian: bool = False,
) -> MtcResult:
    """Evaluate the MTC (model.md steps 1-10) at every broadcast state.

    Args:
        params: the muscle (hill.Params).
        l_ce: CE length l_CE (m), the state variable.
        l_mtc: MTC length l_MTC (m).
        dot_l_mtc: MTC velocity dl_MTC/dt (m/s, positive = lengthening).
        q: activity in [q_0, 1].
        model: "haeufle2014" (concentric and eccentric hyperbolas) or "previous"
            (the concentric hyperbola for every velocity, Guenther et al. 2007).
        threads: None uses every core; n in 1..1024 uses at most n (clamped to
            the cores available). The results are identical for every value.
        outputs: None (all of MtcResult.FIELDS) or the names to compute, e.g.
            ("dot_l_ce", "f_mtc"); the result holds only those (others raise
            AttributeError).
        errors: "raise" (default): an invalid state raises HillError and
            nothing is returned. "nan": an invalid state gets NaN outputs,
            branch 0 and the flag Flag.INVALID_INPUT; every other state is
            evaluated as usual.
        jacobian: also return the exact derivatives (d_dot_l_ce, d_f_mtc,
            d_f_see, d_f_ce of shape (..., 4), kinks; see MtcResult), from the
            implicit differentiation of Eq. 16 in the core (one thread).

    The inputs are scalars or arrays of any real dtype up to float64 and any
    memory layout that broadcast together. 1-D float64 arrays of one length
    (and Python floats) go to Rust without conversion; anything else is
    converted chunk by chunk, so broadcast inputs are never materialised.
    The GIL is released while computing.

    Returns:
        An MtcResult whose arrays have the broadcast shape (0-d for scalar inputs).

    Raises:
        HillError: a state outside the model's domain (non-finite values,
            l_CE >= l_MTC, q outside [q_0, 1], ...) with errors="raise", with the
            flat index in the message and as attribute index (multi_index holds
            the N-d index); inputs that do not broadcast; masked arrays and
            longdouble inputs; an unknown model, output name or errors value;
            threads outside 1..1024.
        TypeError: params is not a Params or an input is not real-valued.
    """
    if jacobian:
        if outputs is not None or errors != "raise":
            raise HillError('evaluate(..., jacobian=True) computes every output: use outputs=None, errors="raise"')
        params = _check_params(params)
        shape, flat = _broadcast({"l_CE": l_ce, "l_MTC": l_mtc, "dot_l_MTC": dot_l_mtc, "q": q})
        return _evaluate_jacobian(params, shape, flat, model)
    out = _hill.evaluate(params, l_ce, l_mtc, dot_l_mtc, q, model, threads, outputs, errors)
    if out is not None:
        return out
    return _evaluate_general(
        params, {"l_CE": l_ce, "l_MTC": l_mtc, "dot_l_MTC": dot_l_mtc, "q": q}, model, threads, outputs, errors
    )


def _evaluate_jacobian(
    params: Params, shape: tuple[int, ...], flat: Sequence[FloatArray], model: str
) -> MtcResult:
    """evaluate(..., jacobian=True): values and the rows of 4 partials, reshaped."""
    l_ce, l_mtc, dot_l_mtc, q = flat
    try:
        out = _hill.evaluate_jacobian_flat(params, l_ce, l_mtc, dot_l_mtc, q, model)
    except HillError as err:
        raise _located(err, shape) from None
    values = {name: a.reshape(shape) for name, a in zip(MtcResult.FIELDS, out[:9])}
    rows = {name: a.reshape(shape + (4,)) for name, a in zip(MtcResult.JACOBIAN_FIELDS, out[9:13])}
    return MtcResult(model, shape, **values, **rows, kinks=out[13].reshape(shape))


@overload
def residual(
    params: Params,
    l_ce: ArrayLike,
    dot_l_ce: ArrayLike,
    l_mtc: ArrayLike,
    dot_l_mtc: ArrayLike,
    q: ArrayLike,
    *,
    model: str = ...,
    jacobian: Literal[False] = ...,
) -> FloatArray: ...
@overload
def residual(
    params: Params,
    l_ce: ArrayLike,
    dot_l_ce: ArrayLike,
    l_mtc: ArrayLike,
    dot_l_mtc: ArrayLike,
    q: ArrayLike,
    *,
    model: str = ...,
    jacobian: Literal[True],
) -> tuple[FloatArray, FloatArray]: ...
def residual(
    params: Params,
    l_ce: ArrayLike,
    dot_l_ce: ArrayLike,
    l_mtc: ArrayLike,
    dot_l_mtc: ArrayLike,
    q: ArrayLike,
    *,
    model: str = "haeufle2014",
    jacobian: bool = False,
) -> FloatArray | tuple[FloatArray, FloatArray]:
    """Return the force-balance residual R = F_SEE + F_SDE - F_CE - F_PEE (N).

    The implicit form of the contraction dynamics (Eq. 1) for collocation solvers
    that treat dl_CE/dt as a variable: R = 0 exactly at the dot_l_ce that
    evaluate returns. F_CE is on the eccentric hyperbola for dot_l_ce > 0 in
    "haeufle2014", on the concentric one otherwise.

    Args:
        params: the muscle (hill.Params).
        l_ce, dot_l_ce, l_mtc, dot_l_mtc, q: CE length (m), CE velocity (m/s),
            MTC length (m), MTC velocity (m/s), activity; broadcast together.
        model: "haeufle2014" or "previous".
        jacobian: also return the gradient, shape (..., 5), with respect to
            (l_ce, dot_l_ce, l_mtc, dot_l_mtc, q) (RESIDUAL_WRT).

    Returns:
        R with the broadcast shape, or (R, gradient) with jacobian=True.

    Raises:
        HillError: an invalid state (as evaluate; also a non-finite dot_l_ce, or
            dot_l_ce on the hyperbola's pole), with the index as in evaluate.
    """
    params = _check_params(params)
    shape, flat = _broadcast(
        {"l_CE": l_ce, "dot_l_CE": dot_l_ce, "l_MTC": l_mtc, "dot_l_MTC": dot_l_mtc, "q": q}
    )
    try:
        l_ce_, v_, l_mtc_, dot_l_mtc_, q_ = flat
        value, gradient, _branch, _kinks = _hill.residual_flat(
            params, l_ce_, v_, l_mtc_, dot_l_mtc_, q_, model
        )
    except HillError as err:
        raise _located(err, shape) from None
    if jacobian:
        return value.reshape(shape), gradient.reshape(shape + (5,))
    return value.reshape(shape)


def _evaluate_general(
    params: Params,
    inputs: Mapping[str, ArrayLike],
    model: str,
    threads: int | None,
    outputs: str | Sequence[str] | None,
    errors: str,
) -> MtcResult:
    """hill.evaluate for inputs the fast path does not take: broadcast, convert in chunks."""
    _check_params(params)
    arrays = {name: _as_real(name, v) for name, v in inputs.items()}
    shape = _broadcast_shape(arrays)
    views = [np.broadcast_to(a, shape) for a in arrays.values()]
    n = int(np.prod(shape, dtype=np.int64))
    columns: dict[str, NDArray[Any]] = {}
    for start in range(0, max(n, 1), _CHUNK):
        stop = min(start + _CHUNK, n)
        a, b, c, d = (_flat_chunk(v, start, stop) for v in views)
        try:
            part = _hill.evaluate(params, a, b, c, d, model, threads, outputs, errors)
        except HillError as err:
            raise _located(err, shape, start) from None
        if part is None:  # pragma: no cover - 1-D contiguous float64 always takes the fast path
            raise RuntimeError("hill._hill.evaluate rejected 1-D float64 chunks")
        if not columns:
            columns = {k: np.empty(n, dtype=v.dtype) for k, v in part.to_dict().items()}
        for k, v in part.to_dict().items():
            columns[k][start:stop] = v
    return MtcResult(model, shape, **{k: v.reshape(shape) for k, v in columns.items()})


def _flat_chunk(view: NDArray[Any], start: int, stop: int) -> FloatArray:
    """Return flat states start:stop of a broadcast view as a contiguous float64 array."""
    if view.flags.c_contiguous and view.dtype == np.float64:
        return view.reshape(-1)[start:stop]
    return np.ascontiguousarray(view.flat[start:stop], dtype=np.float64)


def equilibrium_l_ce(params: Params, l_mtc: ArrayLike, q: ArrayLike) -> FloatArray:
    """Return the static-equilibrium CE length l_CE (m) (paper, section 2.6 step 1).

    Solves q F_isom(l_CE) F_max + F_PEE(l_CE) = F_SEE(l_MTC - l_CE) for
    0 < l_CE < l_MTC at every broadcast (l_mtc, q); the result has the broadcast
    shape (0-d for scalar inputs).

    Raises:
        HillError: an invalid input or no equilibrium (slack tendon,
            l_MTC <= l_SEE0), with the index as in evaluate.
    """
    params = _check_params(params)
    shape, (l_mtc_, q_) = _broadcast({"l_MTC": l_mtc, "q": q})
    try:
        out = _hill.equilibrium_l_ce_flat(params, l_mtc_, q_)
    except HillError as err:
        raise _located(err, shape) from None
    return out.reshape(shape)


_MUSCLE_SERIES = _hill.MUSCLE_SERIES


class ArmResult(ResultMapping):
    """The outcome of hill.simulate_arm, laid out like scipy's OdeResult.

    Attributes:
        t: sample times (s), shape (n,): t = 0 and every accepted step, or t_eval.
        y: states, shape (n_states, n): phi (rad), dphi/dt (rad/s), l_CE_flex,
            l_CE_ext (m) and, with activation dynamics, both activation states.
        phi, phi_deg, omega, omega_deg_s: elbow angle (rad, deg) and angular
            velocity (rad/s, deg/s), shape (n,).
        flexor_<name>, extensor_<name>: per-muscle series of shape (n,) for the
            names q, l_mtc (m), lever_arm (m), l_ce (m), dot_l_ce (m/s), f_mtc,
            f_see, f_pee, f_ce, f_sde (N), f_isom (1), branch (uint8: 0
            concentric, 1 eccentric) and flags (uint8, FLAG_* bits).
        summary: dict with model, t_reach_s (None if never reached, 0.0 if
            the arm starts at or past the target), omega_max_deg_s,
            t_omega_max_s, phi_max_deg, phi_end_deg, rhs_evals, steps_accepted,
            steps_rejected, stage_retries (steps retried at a quarter size after
            a stage left the muscle model's domain), flexor_flags and
            extensor_flags (lists of flag names: the union over every muscle
            evaluation of the integration, Runge-Kutta stages included).
        t_events: [array of the reach time t_reach_s] as solve_ivp's t_events for
            one terminal-free event: shape (1,) if the target was reached, (0,)
            otherwise.
        work: with simulate_arm(..., work=True), each muscle's element work over
            the run, {"flexor": {...}, "extensor": {...}}, each a dict of floats (J):
            w_ce (work done by the CE, integral of -F_CE dl_CE/dt), w_mtc (work done
            by the MTC on the arm, integral of -F_MTC dl_MTC/dt), d_sde (dissipated
            in the serial damper, >= 0), de_see and de_pee (change of the stored
            elastic energies, end - start) and residual (w_ce - (w_mtc + de_see +
            de_pee + d_sde), zero up to the integration error); None otherwise.
        model: the model name. nfev: right-hand-side evaluations.
        status: 0; message: the solver's message; success: True (failures raise
            IntegrationError instead).

    Item access (result["t"]) and keys() work as for OdeResult.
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
    model: str
    nfev: int
    status: int
    message: str
    success: bool

    def __init__(self, data: Mapping[str, Any]) -> None:
        """Build from the dict returned by ArmModel._run."""
        self.work = None
        for key, value in data.items():
            setattr(self, key, value)
        self.model = str(self.summary["model"])
        self.nfev = int(self.summary["rhs_evals"])
        reach = self.summary["t_reach_s"]
        self.t_events = [np.array([] if reach is None else [float(reach)], dtype=np.float64)]
        self.status = 0
        self.message = "The solver successfully reached the end of the integration interval."
        self.success = True

    def __repr__(self) -> str:
        s = self.summary
        reach = "never" if s["t_reach_s"] is None else f"{s['t_reach_s']:.4f} s"
        return (
            f"ArmResult(model={self.model!r}, n={self.t.size}, t_reach={reach}, "
            f"omega_max={s['omega_max_deg_s']:.1f} deg/s, phi_end={s['phi_end_deg']:.2f} deg, "
            f"nfev={self.nfev})"
        )


def _flag_lists(rows: list[list[str]]) -> NDArray[Any]:
    """Return one list of flag names per run as an object array (runs differ in length)."""
    arr = np.empty(len(rows), dtype=object)
    for i, names in enumerate(rows):
        arr[i] = names
    return arr


def simulate_arm(
    model: str = "haeufle2014",
    *,
    t_end: float | None = None,
    rtol: float = 1e-6,
    atol: float = 1e-9,
    t_eval: ArrayLike | None = None,
    activation: str | None = None,
    params: ArmScenario | Mapping[str, Any] | str | os.PathLike[str] | None = None,
    work: bool = False,
    **overrides: Any,
) -> ArmResult:
    """Simulate the paper's elbow-arm scenario (arm-scenario.md) with hill-core's Dormand-Prince 5(4).

    Args:
        model: "haeufle2014" or "previous".
        t_end: simulated time (s); None keeps the scenario's (default 1.0).
        rtol, atol: the integrator's tolerances (every state component).
        t_eval: non-decreasing sample times within [0, t_end] (dense output);
            None samples t = 0 and every accepted step.
        activation: "none", "first-order" or "hatze"; None keeps the scenario's
            (default "none").
        params: the scenario: None (defaults), a hill.ArmScenario, a dict of
            ArmScenario keywords, or the path of a TOML parameter file.
        work: also integrate each muscle's element work (hill-core's Gauss-Legendre
            quadrature of the element powers on every step's dense output) into
            ArmResult.work; the integration itself is the same.
        **overrides: ArmScenario keywords applied on top: I, q_flex, q_ext,
            phi0_deg, phi_des_deg, reach_tol_deg, flex_lmtc=[...],
            ext_lmtc=[...], tau_act, hatze_*, flexor=Params, extensor=Params.

    Returns:
        An ArmResult (t, y, named series, summary, nfev, status, message, success).

    Raises:
        HillError: an invalid parameter, tolerance or sample time.
        IntegrationError: the integration failed (attribute t holds the time).
        TypeError: an unknown keyword.
    """
    if t_end is not None:
        overrides["t_end"] = t_end
    arm = ArmModel(model, params=params, activation=activation, **overrides)
    times = None
    if t_eval is not None:
        times = np.ascontiguousarray(_as_float64("t_eval", t_eval))
        if times.ndim != 1:
            raise HillError(f"t_eval must be 1-D, got shape {times.shape}")
        down = np.flatnonzero(np.diff(times) < 0)
        if down.size:
            i = int(down[0]) + 1
            raise HillError(
                f"t_eval must be non-decreasing: t_eval[{i}] = {float(times[i])!r} < t_eval[{i - 1}] = {float(times[i - 1])!r}"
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


def sweep_arm(
    runs: Mapping[str, ArrayLike] | Sequence[Mapping[str, float]] | str | os.PathLike[str],
    *,
    model: str = "haeufle2014",
    threads: int | None = None,
    rtol: float = 1e-6,
    atol: float = 1e-9,
    params: ArmScenario | Mapping[str, Any] | str | os.PathLike[str] | None = None,
) -> dict[str, NDArray[Any]]:
    """Run the elbow-arm scenario once per run, in parallel, with the GIL released.

    Args:
        runs: the varied parameters: a dict of equal-length arrays, a list of
            dicts with the same keys, or the path of a grid file as `hill sweep
            --grid` reads it (.toml: the cartesian product of its axes, .csv: one
            row per run). Names are the arm-scenario.md fields (I,
            q_flex, q_ext, phi0_deg, t_end, flex_lmtc[0], ...) and muscle
            parameters as "flexor.<code name>" / "extensor.<code name>"
            (e.g. "flexor.F_max").
        model: "haeufle2014" or "previous".
        threads: None uses every core; n in 1..1024 uses at most n (clamped
            to the cores available), as for evaluate. Rows do not depend on it.
        rtol, atol: the integrator's tolerances.
        params: the base scenario the runs modify (as for simulate_arm).

    Returns:
        A dict of 1-d arrays in input order: one per varied parameter, one per
        summary key of simulate_arm(...).summary (t_reach_s is NaN where the
        target was never reached; metrics are NaN / -1 where a run failed;
        flexor_flags / extensor_flags are lists of flag-name lists, empty where
        a run failed), and
        "error" (the run's error message, "" where it succeeded). Each row equals
        simulate_arm for that run exactly.

    Raises:
        HillError: an unknown parameter name, ragged columns, an empty sweep,
            an unknown model, a bad grid file (OSError if it cannot be read).
    """
    if isinstance(runs, (str, os.PathLike)):
        runs = dict(zip(*_hill.read_grid(runs), strict=True))
    cols = _sweep_columns(runs)
    names = list(cols)
    out = _hill.sweep_arm_flat(names, [cols[k] for k in names], model, threads, rtol, atol, params)
    result: dict[str, NDArray[Any]] = {k: cols[k] for k in names}
    for k in (*SUMMARY_KEYS, "error"):
        result[k] = _flag_lists(out[k]) if k.endswith("_flags") else np.asarray(out[k])
    return result
