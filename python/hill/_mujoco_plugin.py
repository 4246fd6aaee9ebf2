"""The ``hill.muscle`` MuJoCo actuator plugin: loading it and reading its muscles.

The plugin library ``libhill_mujoco.so`` (built from ``crates/hill-mujoco``, shipped inside
this package) registers the actuator plugin ``hill.muscle`` with MuJoCo. Every actuator
that names a ``hill.muscle`` instance is a Haeufle muscle on its tendon, advanced by
hill-core's muscle bank inside ``mj_step`` (see ``docs/guide/mujoco.md``):

- state in ``data.act``: per actuator ``l_CE`` (m), then with activation dynamics the
  activation state; ``l_CE = 0`` (after ``mj_resetData``) starts from the static
  equilibrium at the next ``mj_forward``/``mj_step``;
- force ``data.actuator_force = -F_MTC`` at the start of each step.

``load()`` runs on ``import hill.mujoco``: it checks that the installed MuJoCo is the
version the library was compiled for, makes MuJoCo's own library visible to it and calls
``mujoco.mj_loadPluginLibrary``. ``state(model, data)`` reads every hill actuator's
``l_CE``, activity, ``F_MTC``, flags and limits.
"""

from __future__ import annotations

import ctypes
import os
from pathlib import Path
from typing import Any

import mujoco  # type: ignore[import-untyped,import-not-found,unused-ignore]
import numpy as np
from numpy.typing import NDArray

from . import HillError

__all__ = [
    "LIMIT_CE_HALVED",
    "LIMIT_CTRL_CLAMPED",
    "LIMIT_NO_EQUILIBRIUM",
    "LIMIT_TENDON_GAP",
    "LIMIT_UNSTABLE",
    "MUJOCO_HEADER_VERSION",
    "PLUGIN_NAME",
    "attributes",
    "instance_config",
    "load",
    "plugin_library",
    "state",
]

PLUGIN_NAME = "hill.muscle"
"""The name of the actuator plugin (``<plugin plugin="hill.muscle">`` in MJCF)."""

MUJOCO_HEADER_VERSION = 4002000
"""``mjVERSION_HEADER`` of the MuJoCo headers the plugin library is compiled against
(4.2.0); the plugin runs with MuJoCo 4.2.x."""

LIMIT_TENDON_GAP = 1
"""A step would have stretched the CE to within half the tendon slack length of l_MTC."""
LIMIT_CE_HALVED = 2
"""A step would have shortened the CE to less than half its length."""
LIMIT_UNSTABLE = 4
"""A locally unstable state: a Newton denominator of the step was floored."""
LIMIT_NO_EQUILIBRIUM = 8
"""The start found no static equilibrium (l_MTC shorter than the slack tendon)."""
LIMIT_CTRL_CLAMPED = 16
"""The control was outside the drive range and was clamped ([q_0, 1] without activation
dynamics, [0, 1] with them), as MuJoCo's own muscle clamps its control."""

_LIBRARY = "libhill_mujoco.so"


class _Columns(ctypes.Structure):
    """``HillColumns`` of ``crates/hill-mujoco/src/hill_mujoco.h``."""

    _fields_ = [
        ("n", ctypes.c_int),
        ("actuator", ctypes.POINTER(ctypes.c_int)),
        ("length", ctypes.POINTER(ctypes.c_double)),
        ("velocity", ctypes.POINTER(ctypes.c_double)),
        ("ctrl", ctypes.POINTER(ctypes.c_double)),
        ("l_ce", ctypes.POINTER(ctypes.c_double)),
        ("act", ctypes.POINTER(ctypes.c_double)),
        ("dot_l_ce", ctypes.POINTER(ctypes.c_double)),
        ("dot_act", ctypes.POINTER(ctypes.c_double)),
        ("f_mtc", ctypes.POINTER(ctypes.c_double)),
        ("q", ctypes.POINTER(ctypes.c_double)),
        ("flags", ctypes.POINTER(ctypes.c_uint8)),
        ("limits", ctypes.POINTER(ctypes.c_uint8)),
    ]


_loaded: ctypes.CDLL | None = None


def plugin_library() -> Path:
    """Return the path of the ``hill.muscle`` plugin library.

    ``$HILL_MUJOCO_PLUGIN`` if that environment variable is set, else the
    ``libhill_mujoco.so`` shipped in this package (C programs load the same file).

    Returns
    -------
    pathlib.Path
        The library's path (it need not exist when ``$HILL_MUJOCO_PLUGIN`` names a
        missing file; ``load`` checks).

    Examples
    --------
    >>> import hill.mujoco
    >>> hill.mujoco.plugin_library().suffix
    '.so'
    """
    override = os.environ.get("HILL_MUJOCO_PLUGIN")
    return Path(override) if override else Path(__file__).with_name(_LIBRARY)


def _version(v: int) -> str:
    return f"{v // 1000000}.{v // 1000 % 1000}.{v % 1000}"


def _check_version() -> None:
    library = int(mujoco.mj_version())
    if library // 1000 != MUJOCO_HEADER_VERSION // 1000:
        major, minor = MUJOCO_HEADER_VERSION // 1000000, MUJOCO_HEADER_VERSION // 1000 % 1000
        raise ImportError(
            f"hill's MuJoCo plugin ({PLUGIN_NAME}) was compiled against the MuJoCo "
            f"{_version(MUJOCO_HEADER_VERSION)} headers and runs with MuJoCo {major}.{minor}.x, "
            f"but the installed mujoco is {mujoco.__version__} (mj_version() = {library}): "
            f'install "mujoco>={major}.{minor},<{major}.{minor + 1}"'
        )


def _share_mujoco_symbols() -> None:
    """Make the already loaded MuJoCo library's symbols global, so that the plugin (which
    does not name a MuJoCo soname, so it serves every 4.2.x) resolves against it."""
    directory = Path(mujoco.__file__).parent
    for lib in sorted(directory.glob("libmujoco.so*")):
        try:
            ctypes.CDLL(str(lib), mode=os.RTLD_GLOBAL | os.RTLD_NOW | os.RTLD_NOLOAD)
            return
        except OSError:
            continue
    raise ImportError(f"hill's MuJoCo plugin: no loaded libmujoco.so* in {directory}")


def load() -> ctypes.CDLL:
    """Load the plugin library into MuJoCo once and return it.

    The first call checks the MuJoCo version and calls ``mujoco.mj_loadPluginLibrary``;
    later calls return the same library. ``import hill.mujoco`` calls it.

    Returns
    -------
    ctypes.CDLL
        The loaded plugin library.

    Raises
    ------
    ImportError
        The installed MuJoCo is not 4.2.x, the library is missing, it was compiled against
        other MuJoCo headers, or it did not register the plugin.

    Examples
    --------
    >>> from hill._mujoco_plugin import load
    >>> load() is load()
    True
    """
    global _loaded
    if _loaded is not None:
        return _loaded
    _check_version()
    path = plugin_library()
    if not path.is_file():
        raise ImportError(
            f"hill's MuJoCo plugin library {path} does not exist (it is built with the "
            "package on Linux: reinstall hill-muscle, or set HILL_MUJOCO_PLUGIN to a "
            "libhill_mujoco.so built by `cargo build --release -p hill-mujoco`)"
        )
    _share_mujoco_symbols()
    mujoco.mj_loadPluginLibrary(str(path))
    lib = ctypes.CDLL(str(path))
    lib.hill_mujoco_header_version.restype = ctypes.c_int
    lib.hill_plugin_slot.restype = ctypes.c_int
    lib.hill_instance_columns.restype = _Columns
    lib.hill_instance_columns.argtypes = [ctypes.c_void_p]
    header = int(lib.hill_mujoco_header_version())
    if header != MUJOCO_HEADER_VERSION:
        raise ImportError(
            f"{path} was compiled against the MuJoCo {_version(header)} headers, this "
            f"package expects {_version(MUJOCO_HEADER_VERSION)}: reinstall hill-muscle"
        )
    if lib.hill_plugin_slot() < 0:
        raise ImportError(f"{path} did not register {PLUGIN_NAME} with MuJoCo {mujoco.__version__}")
    _loaded = lib
    return lib


def attributes() -> tuple[str, ...]:
    """Return the plugin's configuration attributes, in the order MuJoCo stores them.

    These are the keys of ``<config key=... value=.../>`` in a ``hill.muscle`` instance
    (and of ``instance_config``): the model options and every ``hill.Params`` name.

    Returns
    -------
    tuple of str
        The attribute names.

    Raises
    ------
    ImportError
        The plugin library cannot be loaded (see ``load``).

    Examples
    --------
    >>> import hill, hill.mujoco
    >>> names = hill.mujoco.attributes()
    >>> "variant" in names, "per_actuator" in names, set(hill.Params.NAMES) <= set(names)
    (True, True, True)
    """
    lib = load()
    lib.hill_attribute_name.restype = ctypes.c_char_p
    lib.hill_attribute_name.argtypes = [ctypes.c_int]
    return tuple(lib.hill_attribute_name(i).decode() for i in range(int(lib.hill_attribute_count())))


def instance_config(model: Any, instance: int | str = 0) -> dict[str, str]:
    """Return the configuration attributes a compiled model gives one hill.muscle instance.

    Parameters
    ----------
    model : mujoco.MjModel
        The compiled model.
    instance : int or str, default 0
        The plugin instance: its index among the model's plugin instances, or its name.

    Returns
    -------
    dict of str to str
        ``{attribute: value}`` as written in the model; attributes not set are left out.

    Raises
    ------
    HillError
        No hill.muscle instance of that index or name.

    Examples
    --------
    >>> import hill.mujoco
    >>> spec = hill.mujoco.convert(hill.mujoco.planar_arms_xml(2, lengthrange="sampled"))
    >>> config = hill.mujoco.instance_config(spec.compile(), "hill")
    >>> config["variant"], config["activation"], config["per_actuator"]
    ('haeufle2014', 'none', 'F_max l_CEopt l_SEE0 DeltaF_SEE0')
    """
    ids = _hill_instances(model)
    if isinstance(instance, str):
        found = [i for i in ids if mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_PLUGIN, i) == instance]
        if not found:
            raise HillError(f"no {PLUGIN_NAME} instance named {instance!r} in the model")
        instance = found[0]
    if instance not in ids:
        raise HillError(f"plugin instance {instance} is not a {PLUGIN_NAME} instance (those are {ids})")
    raw = bytes(np.asarray(model.plugin_attr, dtype=np.uint8)[int(model.plugin_attradr[instance]) :])
    # The attribute block runs on into the next instances': only the first len(attributes()) belong here.
    values = raw.split(b"\x00")
    return {k: v.decode() for k, v in zip(attributes(), values, strict=False) if v}


def _hill_instances(model: Any) -> list[int]:
    slot = int(load().hill_plugin_slot())
    return [i for i in range(int(model.nplugin)) if int(model.plugin[i]) == slot]


def state(model: Any, data: Any) -> dict[str, NDArray[Any]]:
    """Return every hill actuator's muscle state, in actuator order.

    Parameters
    ----------
    model : mujoco.MjModel
        The compiled model.
    data : mujoco.MjData
        Its data.

    Returns
    -------
    dict of str to numpy.ndarray
        One entry per hill actuator under each key:

        - ``actuator``: actuator ids (intp);
        - ``l_ce``: CE length (m), the current state (``data.act``);
        - ``act``: activation state (``data.act``; NaN without activation dynamics);
        - ``q``, ``f_mtc`` (N), ``flags`` (uint8, ``hill.FLAG_*`` bits), ``limits``
          (uint8, ``LIMIT_*`` bits): of the last evaluation, i.e. at the start of the step
          just taken, the same instant as ``data.actuator_force = -f_mtc`` (call
          ``mujoco.mj_forward`` first for values at the current state).

    Raises
    ------
    HillError
        ``data`` does not belong to ``model`` (its plugin instances differ).

    Examples
    --------
    >>> import mujoco, hill.mujoco
    >>> model = hill.mujoco.convert(hill.mujoco.planar_arms_xml(6, lengthrange="sampled")).compile()
    >>> data = mujoco.MjData(model)
    >>> data.ctrl[:] = 0.5
    >>> for _ in range(10):
    ...     mujoco.mj_step(model, data)
    >>> s = hill.mujoco.state(model, data)
    >>> s["actuator"].tolist(), s["flags"].dtype.name
    ([0, 1, 2, 3, 4, 5], 'uint8')
    >>> bool(all(s["f_mtc"] == -data.actuator_force))
    True
    """
    lib = load()
    ids: list[NDArray[np.int32]] = []
    cols: dict[str, list[NDArray[Any]]] = {k: [] for k in ("q", "f_mtc", "flags", "limits")}
    slot = int(lib.hill_plugin_slot())
    for inst in _hill_instances(model):
        address = int(data.plugin_data[inst]) if inst < len(data.plugin_data) else 0
        if address == 0 or int(data.plugin[inst]) != slot:
            raise HillError(f"data has no {PLUGIN_NAME} instance {inst}: is it an MjData of this model?")
        c = lib.hill_instance_columns(address)
        n = int(c.n)
        if n != int(np.count_nonzero(np.asarray(model.actuator_plugin) == inst)):
            raise HillError(
                f"{PLUGIN_NAME} instance {inst} of data has {n} muscles, not the model's: "
                "is data an MjData of this model?"
            )
        ids.append(np.ctypeslib.as_array(c.actuator, (n,)).copy() if n else np.zeros(0, np.int32))
        for key in cols:
            ptr = getattr(c, key)
            cols[key].append(np.ctypeslib.as_array(ptr, (n,)).copy() if n else np.zeros(0))
    actuator = np.concatenate(ids).astype(np.intp) if ids else np.zeros(0, np.intp)
    order = np.argsort(actuator, kind="stable")
    actuator = actuator[order]
    adr = np.asarray(model.actuator_actadr)[actuator]
    num = np.asarray(model.actuator_actnum)[actuator]
    act = np.asarray(data.act)
    if actuator.size and (np.any(adr < 0) or np.any(adr + num > act.size)):
        raise HillError("data.act does not fit the model's hill actuators: is data an MjData of this model?")
    out: dict[str, NDArray[Any]] = {
        "actuator": actuator,
        "l_ce": act[adr].copy() if actuator.size else np.zeros(0),
        "act": np.where(num > 1, act[np.minimum(adr + 1, act.size - 1)], np.nan) if actuator.size else np.zeros(0),
    }
    for key, parts in cols.items():
        joined = np.concatenate(parts) if parts else np.zeros(0)
        out[key] = joined[order]
    out["flags"] = out["flags"].astype(np.uint8)
    out["limits"] = out["limits"].astype(np.uint8)
    return out


load()
