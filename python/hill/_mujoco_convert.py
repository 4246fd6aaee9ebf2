"""``hill.mujoco.convert``: MuJoCo muscle actuators become Haeufle muscles (``hill.muscle``).

A muscle actuator is any actuator with ``gaintype`` muscle: the ``<muscle>`` shortcut or
``<general gaintype="muscle" ...>`` (how MuJoCo saves every muscle), whatever default
class set it. Each converted actuator keeps its name, tendon, gear, group and force range
and becomes a ``hill.muscle`` actuator of one plugin instance, with the parameters of
``docs/reference/mujoco-mapping.md``:

    F_max = F0,   l_CEopt = L0,   l_SEE0 = LT,   DeltaF_SEE0 = 0.4 F0

(``F0 = force`` if ``force > 0``, ``scale/acc0`` if ``force < 0``; ``L0``, ``LT`` from
``range`` and the compiled ``lengthrange``), every other parameter from ``base`` (default
the 2014 flexor) and ``overrides``. Where ``LT <= 0`` (MuJoCo's tendon length is then no
length: a fixed tendon, or a length range short against ``range``) the muscle gets
``l_SEE0 = L0 * base.l_SEE0/base.l_CEopt`` and the offset
``l_MTC = actuator_length + l_SEE0 - LT``, so that its fibre length at a rigid tendon is
MuJoCo's ``L * L0``.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import mujoco  # type: ignore[import-untyped,import-not-found,unused-ignore]
import numpy as np

from . import HillError, Params
from ._mujoco_plugin import PLUGIN_NAME, load

__all__ = ["convert", "muscle_params"]

_ACTIVATIONS = ("none", "first-order", "hatze")
_VARIANTS = ("haeufle2014", "previous")
_MAPPED = ("F_max", "l_CEopt", "l_SEE0", "DeltaF_SEE0")
_TIMECONST = ("tau_act", "tau_deact", "tau_smooth")


def _load_spec(source: Any) -> Any:
    """Return a fresh MjSpec of `source`: a path, an MJCF string or an MjSpec (copied)."""
    if isinstance(source, mujoco.MjSpec):
        return source.copy()
    if isinstance(source, os.PathLike) or (isinstance(source, str) and not source.lstrip().startswith("<")):
        path = Path(source)
        if not path.is_file():
            raise HillError(f"convert: no MJCF file {str(path)!r} (source is a path, an MJCF string or an MjSpec)")
        return mujoco.MjSpec.from_file(str(path))
    if isinstance(source, str):
        return mujoco.MjSpec.from_string(source)
    raise TypeError(f"convert: source must be a path, an MJCF string or a mujoco.MjSpec, got {type(source).__name__}")


def _name(model: Any, aid: int) -> str:
    name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_ACTUATOR, aid)
    return name if name else f"#{aid}"


def _peak_force(model: Any, aid: int) -> float:
    """MuJoCo's peak active force F0 of muscle `aid` (``mju_muscleGain``)."""
    g = model.actuator_gainprm[aid]
    force, scale = float(g[2]), float(g[3])
    if force > 0:
        return force
    if force < 0:
        return scale / max(float(model.actuator_acc0[aid]), mujoco.mjMINVAL)
    raise HillError(
        f"actuator {_name(model, aid)!r}: force = 0, so MuJoCo applies no active force, but F_max "
        "must be > 0: give overrides={name: {'F_max': ...}} or leave it out of muscles="
    )


def muscle_params(model: Any, actuator: str | int, base: Params | None = None) -> tuple[Params, float]:
    """Return the Haeufle parameters of a MuJoCo muscle actuator and its ``l_MTC`` offset.

    The mapping is that of ``docs/reference/mujoco-mapping.md``: ``F_max = F0``,
    ``l_CEopt = L0``, ``l_SEE0 = LT``, ``DeltaF_SEE0 = 0.4 F0``, every other parameter
    from ``base``; where ``LT <= 0`` the tendon gets ``l_SEE0 = L0 * base.l_SEE0/base.l_CEopt``
    and the offset ``l_SEE0 - LT``.

    Parameters
    ----------
    model : mujoco.MjModel
        The compiled model (with the muscles' ``lengthrange`` computed).
    actuator : str or int
        The muscle actuator's name or id.
    base : Params, optional
        The parameters the mapping does not set (default ``Params.flexor_2014()``).

    Returns
    -------
    params : Params
        ``base`` with the actuator's force and lengths.
    offset : float
        The ``l_MTC`` offset (m): ``l_MTC = actuator_length + offset``; 0 unless ``LT <= 0``.

    Raises
    ------
    HillError
        An unknown actuator, one that is not a muscle (gaintype muscle), ``force = 0``, an
        empty ``lengthrange`` or ``range``.

    Examples
    --------
    >>> import mujoco, hill.mujoco
    >>> xml = hill.mujoco.site_elbow_xml().replace(
    ...     '<general name="flexor" tendon="flexor" gainprm="1" biastype="none" ctrllimited="false"/>',
    ...     '<muscle name="flexor" tendon="flexor" force="1000" lengthrange="0.22 0.28"/>')
    >>> p, offset = hill.mujoco.muscle_params(mujoco.MjModel.from_xml_string(xml), "flexor")
    >>> p.F_max, p.DeltaF_SEE0, offset                # F0 and 0.4 F0; LT > 0: no offset
    (1000.0, 400.0, 0.0)
    >>> round(p.l_CEopt, 12), round(p.l_SEE0, 12)     # L0 = 0.06/(1.05 - 0.75), LT = 0.22 - 0.75 L0
    (0.2, 0.07)
    """
    aid = actuator if isinstance(actuator, int) else mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, actuator)
    if not 0 <= aid < model.nactuator:
        raise HillError(f"actuator {actuator!r} not found in the model")
    if model.actuator_gaintype[aid] != mujoco.mjtGain.mjGAIN_MUSCLE:
        raise HillError(f"actuator {_name(model, aid)!r} is not a MuJoCo muscle (gaintype muscle)")
    g = model.actuator_gainprm[aid]
    r0, r1 = float(g[0]), float(g[1])
    lmin, lmax = (float(v) for v in model.actuator_lengthrange[aid])
    if not lmax > lmin:
        raise HillError(
            f"actuator {_name(model, aid)!r}: lengthrange [{lmin}, {lmax}] is empty "
            '(compile with the muscle lengthrange computed, <compiler><lengthrange mode="muscle"/>)'
        )
    if not r1 > r0:
        raise HillError(f"actuator {_name(model, aid)!r}: range [{r0}, {r1}] is empty")
    f0 = _peak_force(model, aid)
    l0 = (lmax - lmin) / (r1 - r0)
    lt = lmin - r0 * l0
    base = base or Params.flexor_2014()
    offset = 0.0
    if lt <= 0:
        slack = l0 * base.l_SEE0 / base.l_CEopt
        offset = slack - lt
        lt = slack
    return base.replace(F_max=f0, l_CEopt=l0, l_SEE0=lt, DeltaF_SEE0=0.4 * f0), offset


def _is_tendon(model: Any, aid: int) -> bool:
    return bool(model.actuator_trntype[aid] == mujoco.mjtTrn.mjTRN_TENDON)


def _select(model: Any, muscles: Iterable[str] | None) -> list[int]:
    """The ids of the actuators to convert (see ``convert``)."""
    muscle_ids = [i for i in range(model.nactuator) if model.actuator_gaintype[i] == mujoco.mjtGain.mjGAIN_MUSCLE]
    if muscles is None:
        skipped = [_name(model, i) for i in muscle_ids if not _is_tendon(model, i)]
        if skipped:
            warnings.warn(
                f"convert: muscle actuators {skipped} do not act on a tendon and stay MuJoCo muscles "
                "(a Haeufle muscle needs a tendon)",
                stacklevel=3,
            )
        return [i for i in muscle_ids if _is_tendon(model, i)]
    if isinstance(muscles, str):
        raise TypeError("convert: muscles must be a collection of actuator names, not one string")
    names = [_name(model, i) for i in muscle_ids]
    ids = []
    for name in muscles:
        aid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
        if aid < 0:
            raise HillError(f"convert: muscles names {name!r}, which is not an actuator (muscle actuators: {names})")
        if aid not in muscle_ids:
            raise HillError(
                f"convert: actuator {name!r} is not a MuJoCo muscle (gaintype muscle; muscle actuators: {names})"
            )
        if not _is_tendon(model, aid):
            trn = mujoco.mjtTrn(model.actuator_trntype[aid]).name
            raise HillError(f"convert: actuator {name!r} acts through {trn}, but a Haeufle muscle needs a tendon")
        if aid not in ids:
            ids.append(aid)
    return sorted(ids)


def _instance_name(spec: Any) -> str:
    taken = {p.name for p in spec.plugins}
    name, k = "hill", 1
    while name in taken:
        name, k = f"hill_{k}", k + 1
    return name


def _check_overrides(
    model: Any, ids: list[int], overrides: Mapping[str, Mapping[str, float]] | None
) -> dict[str, dict[str, float]]:
    if overrides is None:
        return {}
    names = {_name(model, i) for i in ids}
    unknown = sorted(set(overrides) - names)
    if unknown:
        raise HillError(f"convert: overrides names {unknown}, which are not converted actuators ({sorted(names)})")
    out: dict[str, dict[str, float]] = {}
    for actuator, changes in overrides.items():
        bad = sorted(set(changes) - set(Params.NAMES))
        if bad:
            raise HillError(
                f"convert: overrides[{actuator!r}] names {bad}, which are not parameters ({list(Params.NAMES)})"
            )
        out[actuator] = {k: float(v) for k, v in changes.items()}
    return out


def _drive_range(activation: str, q_0: float, source: tuple[float, float] | None) -> tuple[float, float]:
    """The control range of a converted muscle: the drive range intersected with the source's."""
    drive = (q_0, 1.0) if activation == "none" else (0.0, 1.0)
    if source is None or not source[1] > source[0]:
        return drive
    lo, hi = max(drive[0], source[0]), min(drive[1], source[1])
    return (lo, hi) if hi > lo else drive


def convert(
    source: Any,
    *,
    muscles: Iterable[str] | None = None,
    variant: str = "haeufle2014",
    activation: str = "none",
    base: Params | None = None,
    overrides: Mapping[str, Mapping[str, float]] | None = None,
) -> Any:
    """Return a ``mujoco.MjSpec`` in which MuJoCo's muscles are Haeufle muscles.

    The result compiles with ``spec.compile()``; ``mujoco.mj_step`` then runs the muscles
    (the state is in ``data.act``: ``l_CE``, then the activation state; ``hill.mujoco.state``
    reads them). Keyframes keep their other entries; their converted muscles start from
    the static equilibrium (``l_CE = 0``) with the keyframe's activation.

    Parameters
    ----------
    source : str, os.PathLike or mujoco.MjSpec
        A path to an MJCF file (includes resolved relative to it), an MJCF string, or an
        ``mujoco.MjSpec`` (not modified).
    muscles : iterable of str, optional
        The actuator names to convert; default every muscle actuator on a tendon (muscles
        through joints or sites stay MuJoCo muscles, with a warning).
    variant : {"haeufle2014", "previous"}, default "haeufle2014"
        The model variant.
    activation : {"none", "first-order", "hatze"}, default "none"
        ``"none"``: ctrl is the activity q, ctrlrange [q_0, 1]; ``"first-order"``: ctrl is
        the excitation of MuJoCo's own muscle activation dynamics with each muscle's
        ``timeconst``; ``"hatze"``: ctrl is the stimulation. With dynamics ctrlrange is
        [0, 1]; each stays within the source's.
    base : Params, optional
        The parameters the mapping does not set (default ``Params.flexor_2014()``).
    overrides : dict of str to dict of str to float, optional
        Per actuator name, parameter overrides by code name (``{"a0_elbow_flexor":
        {"F_max": 700.0}}``).

    Returns
    -------
    mujoco.MjSpec
        A new spec with one ``hill.muscle`` plugin instance carrying the converted
        actuators (``source`` unchanged if it was a spec; no instance, with a warning, if
        the model has no muscle to convert).

    Raises
    ------
    HillError
        An unknown or unsuitable actuator in ``muscles`` or ``overrides``, an unknown
        parameter, a bad ``variant`` or ``activation``, a muscle the mapping cannot take
        (``force = 0``, empty ``lengthrange``), invalid parameters; the message names the
        actuator.
    TypeError
        ``source`` of another type, ``muscles`` one string, ``base`` not a ``Params``.

    Examples
    --------
    >>> import mujoco, hill.mujoco
    >>> xml = hill.mujoco.planar_arms_xml(6, lengthrange="sampled")
    >>> model = hill.mujoco.convert(xml, activation="first-order").compile()
    >>> model.actuator_plugin.tolist(), model.na     # l_CE and the activation per muscle
    ([0, 0, 0, 0, 0, 0], 12)
    >>> data = mujoco.MjData(model)
    >>> data.ctrl[:] = 1.0
    >>> for _ in range(50):
    ...     mujoco.mj_step(model, data)
    >>> bool(all(hill.mujoco.state(model, data)["f_mtc"] > 0))
    True
    """
    load()
    if variant not in _VARIANTS:
        raise HillError(f"convert: variant = {variant!r}: must be one of {list(_VARIANTS)}")
    if activation not in _ACTIVATIONS:
        raise HillError(f"convert: activation = {activation!r}: must be one of {list(_ACTIVATIONS)}")
    if base is not None and not isinstance(base, Params):
        raise TypeError(f"convert: base must be hill.Params, got {type(base).__name__}")
    spec = _load_spec(source)
    model = spec.compile()
    ids = _select(model, muscles)
    changes = _check_overrides(model, ids, overrides)
    if not ids:
        warnings.warn("convert: the model has no muscle actuator to convert", stacklevel=2)
        return spec
    base = base or Params.flexor_2014()
    table = [_Muscle(model, aid, base, changes.get(_name(model, aid), {}), activation) for aid in ids]
    per_actuator = _per_actuator(table, base, activation)
    user_offset = int(model.nuser_actuator)
    instance = _add_instance(spec, base, variant, activation, per_actuator, user_offset)
    actdim = 1 if activation == "none" else 2
    actuators = list(spec.actuators)
    for m in table:
        user = [float(v) for v in model.actuator_user[m.aid]] if user_offset else []
        user += [m.values[k] for k in per_actuator]
        _make_plugin_actuator(actuators[m.aid], instance, actdim, user, m.ctrlrange)
    _remap_keyframes(spec, model, ids, actdim)
    return spec


class _Muscle:
    """One muscle to convert: its actuator id, the values of every per-actuator quantity
    (parameters, time constants, offset) and its control range."""

    def __init__(self, model: Any, aid: int, base: Params, changes: dict[str, float], activation: str) -> None:
        params, offset = muscle_params(model, aid, base)
        if changes:
            try:
                params = params.replace(**changes)
            except HillError as err:
                raise HillError(f"convert: overrides[{_name(model, aid)!r}]: {err}") from err
        if activation == "first-order" and model.actuator_dyntype[aid] != mujoco.mjtDyn.mjDYN_MUSCLE:
            warnings.warn(
                f"convert: muscle {_name(model, aid)!r} has no muscle activation dynamics in MuJoCo "
                "(dyntype is not muscle): it gets MuJoCo's default timeconst 0.01 0.04",
                stacklevel=4,
            )
            timeconst: Any = (0.01, 0.04, 0.0)
        else:
            timeconst = model.actuator_dynprm[aid][:3]
        self.aid = aid
        self.params = params
        self.values: dict[str, float] = params.to_dict()
        self.values.update(zip(_TIMECONST, (float(v) for v in timeconst), strict=True), offset=offset)
        ctrl = model.actuator_ctrlrange[aid]
        source = (float(ctrl[0]), float(ctrl[1])) if model.actuator_ctrllimited[aid] else None
        self.ctrlrange = _drive_range(activation, params.q_0, source)


def _per_actuator(muscles: list[_Muscle], base: Params, activation: str) -> list[str]:
    """The quantities each actuator carries in `user`: the mapped parameters, every other
    parameter some muscle has apart from `base`, the time constants, the offset if used."""
    names = list(_MAPPED)
    shared = base.to_dict()
    for m in muscles:
        names += [k for k, v in m.params.to_dict().items() if k not in names and v != shared[k]]
    if activation == "first-order":
        names += list(_TIMECONST)
    if any(m.values["offset"] for m in muscles):
        names.append("offset")
    return names


def _add_instance(
    spec: Any, base: Params, variant: str, activation: str, per_actuator: list[str], user_offset: int
) -> str:
    """Add the hill.muscle instance (its shared parameters: `base` where it differs from the
    2014 flexor) to `spec`; return its name."""
    name = _instance_name(spec)
    plugin = spec.add_plugin(name=name, plugin_name=PLUGIN_NAME, active=True)
    defaults = Params.flexor_2014().to_dict()
    config = {k: repr(v) for k, v in base.to_dict().items() if k not in per_actuator and v != defaults[k]}
    config.update(variant=variant, activation=activation, per_actuator=" ".join(per_actuator))
    if user_offset:
        config["user_offset"] = str(user_offset)
    plugin.config = config
    spec.activate_plugin(PLUGIN_NAME)
    spec.nuser_actuator = user_offset + len(per_actuator)
    return name


def _make_plugin_actuator(
    a: Any, instance: str, actdim: int, user: list[float], ctrlrange: tuple[float, float]
) -> None:
    """Turn spec actuator `a` into a ``hill.muscle`` actuator of `instance`."""
    a.gaintype = mujoco.mjtGain.mjGAIN_FIXED
    a.biastype = mujoco.mjtBias.mjBIAS_NONE
    a.dyntype = mujoco.mjtDyn.mjDYN_NONE
    a.gainprm = [1.0] + [0.0] * (mujoco.mjNGAIN - 1)
    a.biasprm = [0.0] * mujoco.mjNBIAS
    a.dynprm = [1.0] + [0.0] * (mujoco.mjNDYN - 1)
    a.actlimited = mujoco.mjtLimited.mjLIMITED_FALSE
    a.actearly = 0
    a.actdim = actdim
    a.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
    a.ctrlrange = list(ctrlrange)
    a.userdata = user
    a.plugin.name = instance
    a.plugin.active = True


def _remap_keyframes(spec: Any, model: Any, ids: list[int], actdim: int) -> None:
    """Rewrite each keyframe's ``act`` for the new layout: converted muscles get l_CE = 0
    (start from equilibrium) and, with activation dynamics, the keyframe's activation."""
    converted = set(ids)
    for key in spec.keys:
        old = np.asarray(key.act, dtype=float)
        if old.size != model.na or old.size == 0:
            continue
        new: list[float] = []
        for i in range(model.nactuator):
            adr, num = int(model.actuator_actadr[i]), int(model.actuator_actnum[i])
            entries = [float(v) for v in old[adr : adr + num]] if adr >= 0 else []
            if i in converted:
                new.append(0.0)
                if actdim > 1:
                    new.append(entries[-1] if entries else 0.0)
            else:
                new.extend(entries)
        key.act = new
