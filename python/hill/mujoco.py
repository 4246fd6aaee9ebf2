"""Haeufle muscles driving MuJoCo tendon actuators: ``hill.mujoco.MuscleSet``.

Each muscle is a MuJoCo actuator on a tendon (a spatial tendon between sites, possibly
wrapping over geometry, or a fixed tendon with a user offset): the muscle-tendon length
and velocity are the actuator's ``data.actuator_length`` and ``data.actuator_velocity``
(``l_MTC = offset + scale * length``, ``dl_MTC/dt = scale * velocity``), and its tension
``F_MTC >= 0`` enters MuJoCo as actuator force ``-scale * F_MTC`` written to
``data.ctrl`` (a pulling muscle shortens its tendon; MuJoCo's actuator force is positive
when it lengthens it). The actuator must therefore be a gain-1, bias-free, unfiltered,
unlimited ``<general>`` actuator with gear 1; anything else is rejected with an error
naming the actuator.

Scheme of one ``MuscleSet.step`` (hill-core's ``cosim`` module; the same for rapier):

1. ``data.ctrl`` holds ``-F_MTC(t)`` from the muscle state at ``t``, constant over the
   step (like any actuator control);
2. ``mujoco.mj_step`` advances the bodies from ``t`` to ``t + dt`` with the model's
   integrator (RK4 in the tests);
3. ``mj_fwdPosition`` and ``mj_fwdVelocity`` give ``l_MTC`` and ``dl_MTC/dt`` at ``t + dt``;
4. one batch call into hill-core's muscle bank advances every muscle (``dl_CE/dt`` of
   Eq. 19, plus the activation state with activation dynamics) over ``[t, t + dt]`` by a
   fixed-cost, L-stable second-order scheme that never leaves the model's domain (``substeps``
   sub-steps, default 1), the path ``l_MTC(s)`` being the cubic Hermite interpolant of both
   ends' lengths and velocities, and evaluates ``F_MTC(t + dt)``, which is written to
   ``data.ctrl`` for the next step.

The native way to run Haeufle muscles in MuJoCo is the ``hill.muscle`` actuator plugin
(``convert``, then plain ``mujoco.mj_step``); ``MuscleSet`` is the older coupling from
Python.

No MuJoCo callback is installed (they are process-global): any number of ``MuscleSet``
objects on any number of ``MjModel``/``MjData`` pairs can coexist; each set drives the
``MjData`` passed to its ``step``.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence
from typing import Any

import mujoco  # type: ignore[import-untyped,import-not-found,unused-ignore]
import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _hill
from ._errors import HillError
from ._hill import Params
from ._mujoco_convert import convert, muscle_params
from ._mujoco_models import planar_arms_xml
from ._mujoco_plugin import (
    LIMIT_CE_HALVED,
    LIMIT_CTRL_CLAMPED,
    LIMIT_NO_EQUILIBRIUM,
    LIMIT_TENDON_GAP,
    LIMIT_UNSTABLE,
    MUJOCO_HEADER_VERSION,
    PLUGIN_NAME,
    attributes,
    instance_config,
    plugin_library,
    state,
)
from ._types import Activation, Variant

__all__ = [
    "LIMIT_CE_HALVED",
    "LIMIT_CTRL_CLAMPED",
    "LIMIT_NO_EQUILIBRIUM",
    "LIMIT_TENDON_GAP",
    "LIMIT_UNSTABLE",
    "MUJOCO_HEADER_VERSION",
    "PLUGIN_NAME",
    "MuscleSet",
    "attributes",
    "convert",
    "instance_config",
    "muscle_params",
    "params_from_muscle_actuator",
    "planar_arms_xml",
    "plugin_library",
    "site_elbow_xml",
    "state",
]


def _check_actuator(model: Any, name: str) -> int:
    """Return the id of actuator ``name`` if it is a muscle-ready tendon actuator."""
    aid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
    if aid < 0:
        names = [model.actuator(i).name for i in range(model.nu)]
        raise HillError(f"actuator {name!r} not found in the model (actuators: {names})")
    problems = []
    if model.actuator_trntype[aid] != mujoco.mjtTrn.mjTRN_TENDON:
        trn = mujoco.mjtTrn(model.actuator_trntype[aid]).name
        problems.append(f"it must act on a tendon, not through {trn}")
    if model.actuator_dyntype[aid] != mujoco.mjtDyn.mjDYN_NONE:
        problems.append(f"dyntype must be none, got {mujoco.mjtDyn(model.actuator_dyntype[aid]).name}")
    gain = model.actuator_gainprm[aid]
    if model.actuator_gaintype[aid] != mujoco.mjtGain.mjGAIN_FIXED or gain[0] != 1.0 or np.any(gain[1:] != 0):
        problems.append(f"it must have gaintype fixed with gainprm 1 (got {gain[:3].tolist()}...)")
    if model.actuator_biastype[aid] != mujoco.mjtBias.mjBIAS_NONE and np.any(model.actuator_biasprm[aid] != 0):
        problems.append("it must have no bias (biastype none)")
    gear = model.actuator_gear[aid]
    if gear[0] != 1.0 or np.any(gear[1:] != 0):
        problems.append(f"gear must be 1, got {gear[0]}")
    if model.actuator_ctrllimited[aid]:
        problems.append("ctrllimited must be false (the control is the force)")
    if model.actuator_forcelimited[aid]:
        problems.append("forcelimited must be false")
    if problems:
        raise HillError(
            f"actuator {name!r} cannot carry a hill muscle: "
            + "; ".join(problems)
            + ' (use <general name=... tendon=... gainprm="1" biastype="none" ctrllimited="false"/>)'
        )
    return int(aid)


def _per_muscle(
    name: str, value: ArrayLike | Mapping[str, float] | None, names: Sequence[str], default: float
) -> NDArray[np.float64]:
    """Return ``value`` as an array in set order (a mapping by actuator name or an array)."""
    if value is None:
        return np.full(len(names), default)
    if isinstance(value, Mapping):
        unknown = set(value) - set(names)
        if unknown:
            raise HillError(f"{name}: unknown actuator names {sorted(unknown)} (set: {list(names)})")
        missing = [n for n in names if n not in value]
        if missing and default != default:  # NaN default: every entry required
            raise HillError(f"{name}: missing entries for {missing}")
        return np.array([float(value.get(n, default)) for n in names])
    arr = np.ascontiguousarray(value, dtype=np.float64)
    if arr.ndim == 0:
        arr = np.full(len(names), float(arr))
    if arr.shape != (len(names),):
        raise HillError(f"{name} must have one entry per muscle ({len(names)}), got shape {arr.shape}")
    return arr


class MuscleSet:
    """Haeufle muscles on MuJoCo tendon actuators (see the module docstring for the scheme).

    Parameters
    ----------
    model : mujoco.MjModel
        The compiled model.
    muscles : dict of str to Params
        ``{actuator name: hill.Params}``; the set's order is this mapping's order.
    variant : {"haeufle2014", "previous"}, default "haeufle2014"
        The model variant.
    activation : {"none", "first-order", "hatze", "umberger", "millard"}, optional
        ``None`` / ``"none"``: ``q`` is the activity; otherwise ``q`` is the stimulation
        ``u`` of these activation dynamics.
    tau_act : float, default 0.01
        First-order activation time constant (s).
    offset, scale : dict of str to float or array_like, optional
        Per muscle (by actuator name or in set order): ``l_MTC = offset + scale * length``
        (m); defaults 0 and 1 (spatial tendons measure absolute lengths; fixed tendons
        need an offset).
    substeps : int, default 1
        Sub-steps of the bank's scheme per MuJoCo step (1 to 64).
    rtol, atol : float, optional
        Deprecated and ignored (the muscles no longer run an adaptive solver per step; use
        ``substeps``).
    work : bool, default False
        Keep each muscle's element work over the steps since ``reset`` (``work``; one extra
        MTC evaluation per muscle and step).

    Attributes
    ----------
    names : tuple of str
        The actuator names, in set order.
    actuator_ids : numpy.ndarray
        Their MuJoCo actuator ids.

    Raises
    ------
    HillError
        An unknown actuator, one that is not a gain-1 bias-free tendon ``general``
        actuator (the message names it and says why), bad options.
    TypeError
        A muscle that is not a ``hill.Params``.

    Examples
    --------
    >>> import math, mujoco, hill, hill.mujoco
    >>> model = mujoco.MjModel.from_xml_string(hill.mujoco.site_elbow_xml())
    >>> data = mujoco.MjData(model)
    >>> muscles = hill.mujoco.MuscleSet(
    ...     model, {"flexor": hill.Params.flexor_2014(), "extensor": hill.Params.extensor_2014()}
    ... )
    >>> data.qpos[0] = math.radians(45)
    >>> q = {"flexor": 0.66, "extensor": 0.12}
    >>> muscles.reset(data, q=q)
    >>> for _ in range(100):
    ...     muscles.step(data, q=q)
    >>> len(muscles), bool(data.qpos[0] > math.radians(45))     # the flexor wins
    (2, True)
    """

    def __init__(
        self,
        model: Any,
        muscles: Mapping[str, Params],
        variant: Variant = "haeufle2014",
        activation: Activation | None = None,
        *,
        tau_act: float = 0.01,
        offset: ArrayLike | Mapping[str, float] | None = None,
        scale: ArrayLike | Mapping[str, float] | None = None,
        substeps: int = 1,
        rtol: float | None = None,
        atol: float | None = None,
        work: bool = False,
    ) -> None:
        for old, value in (("rtol", rtol), ("atol", atol)):
            if value is not None:
                warnings.warn(
                    f"MuscleSet(): '{old}' is deprecated and ignored (the muscle bank's scheme has a "
                    "fixed cost per step); use 'substeps'",
                    DeprecationWarning,
                    stacklevel=2,
                )
        if not muscles:
            raise HillError("a MuscleSet needs at least one muscle")
        self.model = model
        self.names: tuple[str, ...] = tuple(muscles)
        for n, p in muscles.items():
            if not isinstance(p, Params):
                raise TypeError(f"muscle {n!r}: expected hill.Params, got {type(p).__name__}")
        ids = np.array([_check_actuator(model, n) for n in self.names], dtype=np.intp)
        if len(set(ids.tolist())) != len(ids):
            raise HillError("each actuator may carry only one muscle")
        self.actuator_ids = ids
        # A contiguous ascending block is read and written through a slice (no copy).
        lo = int(ids[0])
        self._sel: slice | NDArray[np.intp] = (
            slice(lo, lo + len(ids)) if np.array_equal(ids, np.arange(lo, lo + len(ids))) else ids
        )
        self.offset = _per_muscle("offset", offset, self.names, 0.0)
        self.scale = _per_muscle("scale", scale, self.names, 1.0)
        if np.any(self.scale <= 0) or not np.all(np.isfinite(self.scale)):
            raise HillError(f"scale must be > 0 and finite, got {self.scale.tolist()}")
        self.variant = variant
        self.activation = activation or "none"
        self._core = _hill.CoupledSet(
            list(muscles.values()), variant, self.activation, tau_act, substeps, work, list(self.names)
        )
        self._identity = bool(np.all(self.offset == 0.0) and np.all(self.scale == 1.0))
        self._dt = float(model.opt.timestep)
        self._f: NDArray[np.float64] = np.zeros(len(ids))
        self._ctrl: NDArray[np.float64] = np.zeros(len(ids))
        self._reset = False

    def __len__(self) -> int:
        return len(self.names)

    def _u(self, q: ArrayLike | Mapping[str, float]) -> NDArray[np.float64]:
        if isinstance(q, np.ndarray) and q.dtype == np.float64 and q.shape == self._f.shape and q.flags.c_contiguous:
            return q  # the fast path: an array in set order
        return _per_muscle("q", q, self.names, float("nan"))

    def _measure(self, data: Any) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        length = data.actuator_length[self._sel]
        velocity = data.actuator_velocity[self._sel]
        if self._identity:
            return np.ascontiguousarray(length), np.ascontiguousarray(velocity)
        return self.offset + self.scale * length, self.scale * velocity

    def write_ctrl(self, data: Any) -> None:
        """Write the current tensions into ``data.ctrl`` as actuator forces ``-scale * F_MTC``.

        Parameters
        ----------
        data : mujoco.MjData
            The data whose controls of the set's actuators are written.
        """
        if self._identity:
            np.negative(self._f, out=self._ctrl)
        else:
            np.multiply(self.scale, self._f, out=self._ctrl)
            np.negative(self._ctrl, out=self._ctrl)
        data.ctrl[self._sel] = self._ctrl

    def reset(self, data: Any, q: ArrayLike | Mapping[str, float]) -> None:
        """Start from ``data``'s state and write the forces to ``data.ctrl``.

        Runs ``mj_forward``, then sets each ``l_CE`` to the static equilibrium at its
        ``l_MTC`` (activation at rest).

        Parameters
        ----------
        data : mujoco.MjData
            The data of the set's model.
        q : dict of str to float or array_like
            Activity (or stimulation with activation dynamics) per muscle: a mapping by
            actuator name or an array in set order.

        Raises
        ------
        HillError
            A bad ``q`` or a muscle without a static equilibrium; the message names the
            actuator.
        """
        mujoco.mj_forward(self.model, data)
        length, velocity = self._measure(data)
        self._core.reset(float(data.time), length, velocity, self._u(q))
        self._f[:] = self._core.column("f_mtc")
        self._reset = True
        self.write_ctrl(data)

    def advance(self, data: Any, q: ArrayLike | Mapping[str, float]) -> None:
        """Advance the muscles over the step ``data`` has just taken (``model.opt.timestep``).

        Recomputes lengths and velocities at the new state, integrates the muscles and
        writes the new forces to ``data.ctrl``; ``step`` is ``mj_step`` followed by this.

        Parameters
        ----------
        data : mujoco.MjData
            The data, after ``mj_step``.
        q : dict of str to float or array_like
            As in ``reset``; held over the step.

        Raises
        ------
        HillError
            ``reset`` was not called, or a bad ``q``.
        IntegrationError
            A muscle state the model rejects; the message names the actuator.
        """
        if not self._reset:
            raise HillError("MuscleSet.reset(data, q) must be called before stepping")
        mujoco.mj_fwdPosition(self.model, data)
        mujoco.mj_fwdVelocity(self.model, data)
        length, velocity = self._measure(data)
        self._core.advance(self._dt, length, velocity, self._u(q), self._f)
        self.write_ctrl(data)

    def step(self, data: Any, q: ArrayLike | Mapping[str, float]) -> None:
        """Take one MuJoCo step (``mj_step``) driven by the muscles, then advance them.

        The set owns its actuators' ``data.ctrl`` entries: ``reset`` and every step
        write them (the tensions for the next step).

        Parameters
        ----------
        data : mujoco.MjData
            The data of the set's model.
        q : dict of str to float or array_like
            As in ``reset``; held over the step.

        Raises
        ------
        HillError
            ``reset`` was not called, or a bad ``q``.
        IntegrationError
            A muscle state the model rejects; the message names the actuator.
        """
        if not self._reset:
            raise HillError("MuscleSet.reset(data, q) must be called before stepping")
        mujoco.mj_step(self.model, data)
        self.advance(data, q)

    @property
    def f_mtc(self) -> NDArray[np.float64]:
        """MTC tension ``F_MTC`` (N) per muscle, applied over the next step."""
        f: NDArray[np.float64] = np.array(self._f, dtype=np.float64)
        return f

    @property
    def l_ce(self) -> NDArray[np.float64]:
        """CE length (m) per muscle."""
        col: NDArray[np.float64] = self._core.column("l_ce")
        return col

    @property
    def flags(self) -> NDArray[np.uint8]:
        """Flag bits (hill.FLAG_*) of each muscle's last evaluation."""
        return self._core.column("flags").astype(np.uint8)

    @property
    def work(self) -> dict[str, dict[str, float]]:
        """Each muscle's element work since ``reset``, by actuator name.

        A dict of floats (J) per muscle: w_ce (CE work, integral of -F_CE dl_CE/dt),
        w_mtc (work the MTC did on the bodies, integral of -F_MTC dl_MTC/dt), d_sde
        (dissipated in the serial damper, >= 0), de_see, de_pee (change of the stored
        elastic energies) and residual (w_ce - (w_mtc + de_see + de_pee + d_sde), O(dt^2)
        in the step). The powers are integrated over every step by the trapezoidal rule
        from the evaluations at both ends (hill-core's ``cosim::work``); the stored
        energies are exact at the ends. Raises HillError unless the set was built with
        ``work=True``.
        """
        return dict(zip(self.names, self._core.work(), strict=True))

    def column(self, name: str) -> NDArray[np.float64]:
        """Return one quantity per muscle, in set order.

        Parameters
        ----------
        name : str
            One of l_ce (m), q, act (1), f_mtc, f_see, f_pee, f_ce, f_sde (N), dot_l_ce
            (m/s), t (s), branch, flags, limits (as float64 codes; limits are the bank's
            safeguard bits of the last step).

        Returns
        -------
        numpy.ndarray
            The values as float64, shape ``(len(self),)``.

        Raises
        ------
        HillError
            An unknown name.
        """
        return self._core.column(name)


def params_from_muscle_actuator(model: Any, actuator: str | int, base: Params | None = None) -> Params:
    """Map a MuJoCo ``<muscle>`` actuator to Haeufle parameters.

    MuJoCo's muscle (rigid tendon) has peak force ``F0`` (``force``, or ``scale/acc0``
    when ``force < 0``), operating range ``[r0, r1]`` of normalised fibre length and the
    actuator length range ``[L_min, L_max]`` (``lengthrange``), from which it derives
    the optimal fibre length ``L0 = (L_max - L_min)/(r1 - r0)`` and the tendon length
    ``LT = L_min - r0 L0``. The mapping is::

        F_max = F0,   l_CEopt = L0,   l_SEE0 = LT,   DeltaF_SEE0 = 0.4 F0

    (``DeltaF_SEE0/F_max = 0.4`` as in both 2014 presets); every dimensionless parameter
    keeps ``base``'s value. This is ``muscle_params`` for muscles whose ``LT`` is positive
    (those need no ``l_MTC`` offset).

    Parameters
    ----------
    model : mujoco.MjModel
        The compiled model (with ``lengthrange`` computed).
    actuator : str or int
        The ``<muscle>`` actuator's name or id.
    base : Params, optional
        Where the dimensionless parameters come from (default ``Params.flexor_2014()``).

    Returns
    -------
    Params
        ``base`` with the actuator's force and lengths.

    Raises
    ------
    HillError
        An unknown actuator, one that is not a muscle (gaintype muscle), ``force = 0``, an
        empty length range, or ``LT <= 0`` (a muscle that needs an offset).

    Examples
    --------
    >>> import mujoco, hill, hill.mujoco
    >>> xml = hill.mujoco.site_elbow_xml().replace(
    ...     '<general name="flexor" tendon="flexor" gainprm="1" biastype="none" ctrllimited="false"/>',
    ...     '<muscle name="flexor" tendon="flexor" force="1000" lengthrange="0.22 0.28"/>')
    >>> p = hill.mujoco.params_from_muscle_actuator(mujoco.MjModel.from_xml_string(xml), "flexor")
    >>> p.F_max, p.DeltaF_SEE0                         # F0 and 0.4 F0
    (1000.0, 400.0)
    """
    params, offset = muscle_params(model, actuator, base)
    if offset != 0.0:
        raise HillError(
            f"actuator {actuator!r}: its tendon length LT = {params.l_SEE0 - offset!r} m is not positive, so "
            "the muscle needs an l_MTC offset, which a Params cannot carry: use hill.mujoco.muscle_params "
            "(parameters and offset) or hill.mujoco.convert"
        )
    return params


def site_elbow_xml(a_e: float = 0.2655, *, timestep: float = 1e-4, integrator: str = "RK4") -> str:
    """Return the MJCF of the site elbow with Haeufle-ready actuators.

    The geometry of docs/reference/site-elbow.md#site-elbow-in-mujoco: the upper arm is the
    world (along -x), the forearm a body on a hinge about +z at the origin (1 kg at the
    hinge, I = 0.05 kg m^2), gravity off; spatial tendons ``flexor``
    ((-0.25, 0, 0) to the forearm's (0.03, 0, 0)) and ``extensor`` ((-a_e, 0, 0) to
    (-0.025, 0, 0)), each with a gain-1 bias-free ``general`` actuator of the same name.
    ``qpos[0]`` is the elbow angle phi (rad).

    Parameters
    ----------
    a_e : float, default 0.2655
        The extensor origin's distance behind the hinge (m).
    timestep : float, default 1e-4
        MuJoCo's time step (s).
    integrator : str, default "RK4"
        MuJoCo's integrator name.

    Returns
    -------
    str
        The MJCF text, for ``mujoco.MjModel.from_xml_string``.

    Examples
    --------
    >>> import mujoco, hill.mujoco
    >>> model = mujoco.MjModel.from_xml_string(hill.mujoco.site_elbow_xml(timestep=1e-3))
    >>> model.nu, model.opt.timestep
    (2, 0.001)
    """
    return f"""<mujoco model="hill site elbow">
  <option timestep="{timestep!r}" integrator="{integrator}" gravity="0 0 0"/>
  <worldbody>
    <site name="flexor_origin" pos="-0.25 0 0"/>
    <site name="extensor_origin" pos="{-a_e!r} 0 0"/>
    <body name="forearm">
      <joint name="elbow" type="hinge" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="1" diaginertia="0.05 0.05 0.05"/>
      <site name="flexor_insertion" pos="0.03 0 0"/>
      <site name="extensor_insertion" pos="-0.025 0 0"/>
    </body>
  </worldbody>
  <tendon>
    <spatial name="flexor"><site site="flexor_origin"/><site site="flexor_insertion"/></spatial>
    <spatial name="extensor"><site site="extensor_origin"/><site site="extensor_insertion"/></spatial>
  </tendon>
  <actuator>
    <general name="flexor" tendon="flexor" gainprm="1" biastype="none" ctrllimited="false"/>
    <general name="extensor" tendon="extensor" gainprm="1" biastype="none" ctrllimited="false"/>
  </actuator>
</mujoco>
"""
