"""The Haeufle et al. (2014) Hill-type muscle-tendon model, vectorised over NumPy arrays.

The model (contractile element with concentric and eccentric force-velocity relation,
parallel elastic, serial elastic and serial damping element) runs in the Rust crate
hill-core; this package translates NumPy arrays to it and back.

Main entry points:

- ``Params``: one muscle's parameters by their code names (F_max, l_CEopt, ...;
  docs/reference/model.md#muscle-parameters).
- ``evaluate(params, l_ce, l_mtc, dot_l_mtc, q)``: every element force and dl_CE/dt,
  broadcasting over arrays (an ``MtcResult``).
- ``equilibrium_l_ce(params, l_mtc, q)``: the initial condition of section 2.6.
- ``simulate_arm(variant, ...)``: the paper's elbow-arm scenario (an ``ArmResult``);
  ``sweep_arm`` runs it many times in parallel.
- ``ArmModel(variant, ...)``: the arm's equations of motion for ``solve_ivp``.
- ``ArmScenario``: the scenario's parameters, readable from / writable to TOML files.
- ``simulate_driven(params, t, l_mtc=..., u=...)``: one muscle driven by sampled
  inputs, with activation, element powers and metabolic energy (a ``DrivenResult``).
- ``simulate_plantarflexion(energy=...)``: the in-vivo experiment of Haeufle et al.
  (2020) on the shipped data, with the comparison table.
- ``HillError`` (a ``ValueError``): every invalid parameter, input or scenario;
  ``InvalidStateError`` for a state of a batch, ``IntegrationError`` for a failed
  simulation (both ``HillError``\\ s, with the index or the time as attributes).

Examples
--------
>>> import hill
>>> flexor = hill.Params.flexor_2014()
>>> l_ce = hill.equilibrium_l_ce(flexor, 0.264, 0.5)   # static equilibrium (m)
>>> out = hill.evaluate(flexor, l_ce, 0.264, 0.0, 0.5)  # isometric: the CE is at rest
>>> bool(abs(out.dot_l_ce) < 1e-12), bool(out.f_mtc == out.f_see + out.f_sde)
(True, True)
"""

from __future__ import annotations

import enum
from typing import TYPE_CHECKING, Any

from ._arm import ArmResult, simulate_arm, sweep_arm
from ._errors import HillError, IntegrationError, InvalidStateError
from ._evaluate import equilibrium_l_ce, evaluate, residual
from ._hill import (
    ACTIVATIONS,
    BRANCH_CONCENTRIC,
    BRANCH_ECCENTRIC,
    ENERGY_MODELS,
    FLAG_C2_NEAR_ZERO,
    FLAG_CE_OUT_OF_RANGE,
    FLAG_CONCENTRIC_DISCRIMINANT_CLAMPED,
    FLAG_ECCENTRIC_DISCRIMINANT_CLAMPED,
    FLAG_ECCENTRIC_ROOT_NEGATIVE,
    FLAG_INVALID_INPUT,
    FLAG_NEGATIVE_FORCE,
    FLAG_SEE_SLACK,
    FLAGS,
    JACOBIAN_WRT,
    KINK_BRANCH_SWITCH,
    KINK_LIMB_SWITCH,
    KINK_PEE_SLACK,
    KINK_SEE_LINEAR,
    KINK_SEE_SLACK,
    KINK_TOLERANCE,
    PAPER,
    RESIDUAL_WRT,
    SUMMARY_KEYS,
    VARIANTS,
    ArmModel,
    ArmScenario,
    MtcResult,
    Params,
    __version__,
    flag_names,
    kink_names,
)
from ._types import (
    Activation,
    DrivenActivation,
    EnergyModel,
    Errors,
    Geometry,
    Muscle,
    OutputName,
    SampleHandling,
    ScenarioLike,
    Variant,
)
from .energy import DrivenResult, PlantarflexionResult, simulate_driven, simulate_plantarflexion

__all__ = [
    "ACTIVATIONS",
    "BRANCH_CONCENTRIC",
    "BRANCH_ECCENTRIC",
    "ENERGY_MODELS",
    "FLAGS",
    "FLAG_C2_NEAR_ZERO",
    "FLAG_CE_OUT_OF_RANGE",
    "FLAG_CONCENTRIC_DISCRIMINANT_CLAMPED",
    "FLAG_ECCENTRIC_DISCRIMINANT_CLAMPED",
    "FLAG_ECCENTRIC_ROOT_NEGATIVE",
    "FLAG_INVALID_INPUT",
    "FLAG_NEGATIVE_FORCE",
    "FLAG_SEE_SLACK",
    "JACOBIAN_WRT",
    "KINK_BRANCH_SWITCH",
    "KINK_LIMB_SWITCH",
    "KINK_PEE_SLACK",
    "KINK_SEE_LINEAR",
    "KINK_SEE_SLACK",
    "KINK_TOLERANCE",
    "PAPER",
    "RESIDUAL_WRT",
    "SUMMARY_KEYS",
    "VARIANTS",
    "Activation",
    "ArmModel",
    "ArmResult",
    "ArmScenario",
    "Branch",
    "DrivenActivation",
    "DrivenResult",
    "EnergyModel",
    "Errors",
    "Flag",
    "Geometry",
    "HillError",
    "IntegrationError",
    "InvalidStateError",
    "MtcResult",
    "Muscle",
    "OutputName",
    "Params",
    "PlantarflexionResult",
    "SampleHandling",
    "ScenarioLike",
    "Variant",
    "__version__",
    "equilibrium_l_ce",
    "evaluate",
    "flag_names",
    "kink_names",
    "residual",
    "simulate_arm",
    "simulate_driven",
    "simulate_plantarflexion",
    "sweep_arm",
]


class Branch(enum.IntEnum):
    """The branch of the force-velocity relation a state is on (``MtcResult.branch``).

    Attributes
    ----------
    CONCENTRIC : int
        0: the concentric hyperbola, Eq. 3 (every state of the "previous" variant).
    ECCENTRIC : int
        1: the eccentric hyperbola, Eq. 8 (2014 variant, dl_CE/dt > 0).

    Examples
    --------
    >>> import hill
    >>> out = hill.evaluate(hill.Params.flexor_2014(), 0.09, 0.27, [-0.5, 0.5], 0.5)
    >>> [hill.Branch(b).name for b in out.branch]
    ['CONCENTRIC', 'ECCENTRIC']
    """

    CONCENTRIC = BRANCH_CONCENTRIC
    ECCENTRIC = BRANCH_ECCENTRIC


Flag = enum.IntFlag("Flag", dict(FLAGS), module=__name__)  # type: ignore[misc]
Flag.__doc__ = """The flag bits of ``MtcResult.flags`` and the ``*_flags`` series (an ``enum.IntFlag``).

The numerical corner cases hill-core reports (``hill._hill.FLAGS`` lists them, so a new
core flag appears here), plus ``INVALID_INPUT``, set by ``evaluate(..., errors="nan")``
on a state it replaced by NaN. ``Flag(bits)`` decodes a value; ``flag_names(bits)``
gives the names.

Examples
--------
>>> import hill
>>> bits = hill.Flag.NEGATIVE_FORCE | hill.Flag.SEE_SLACK
>>> int(bits) == hill.FLAG_NEGATIVE_FORCE | hill.FLAG_SEE_SLACK, hill.flag_names(int(bits))
(True, ['negative_force', 'see_slack'])
"""

# Public objects are documented, pickled and shown under ``hill``, where users find them.
for _obj in (ArmResult, simulate_arm, sweep_arm, equilibrium_l_ce, evaluate, residual):
    _obj.__module__ = __name__
del _obj

if not TYPE_CHECKING:

    def __getattr__(name: str) -> Any:
        """Resolve ``hill.MODELS``, the deprecated name of ``hill.VARIANTS``."""
        if name == "MODELS":
            from ._deprecation import warn_renamed

            warn_renamed("hill", "MODELS", "VARIANTS")
            return VARIANTS
        raise AttributeError(f"module 'hill' has no attribute {name!r}")
