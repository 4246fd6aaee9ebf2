"""The string options of the API as ``typing.Literal`` types (checked by mypy and IDEs).

Each equals the corresponding tuple of names the extension takes from hill-core
(``hill.VARIANTS``, ``hill.ACTIVATIONS``, ``hill.ENERGY_MODELS``, ...);
``python/tests/test_typing.py`` checks that they agree.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Literal, TypeAlias

if TYPE_CHECKING:
    from ._hill import ArmScenario

__all__ = [
    "Activation",
    "DrivenActivation",
    "EnergyModel",
    "Errors",
    "Geometry",
    "Muscle",
    "OutputName",
    "SampleHandling",
    "ScenarioLike",
    "Variant",
]

#: A model variant: "haeufle2014" (concentric and eccentric hyperbolas, the paper) or
#: "previous" (the concentric hyperbola for every velocity, Guenther et al. 2007).
Variant: TypeAlias = Literal["haeufle2014", "previous"]

#: What evaluate does with an invalid state: raise InvalidStateError, or give it NaN
#: outputs and the INVALID_INPUT flag.
Errors: TypeAlias = Literal["raise", "nan"]

#: Activation dynamics of the arm and of co-simulated muscles.
Activation: TypeAlias = Literal["none", "first-order", "hatze", "umberger", "millard"]

#: Activation dynamics of a driven muscle (simulate_driven).
DrivenActivation: TypeAlias = Literal["none", "first-order", "umberger"]

#: A metabolic energy model (docs/reference/energy.md#metabolic-energy-expenditure).
EnergyModel: TypeAlias = Literal["haeufle2020", "umberger2003"]

#: How simulate_driven hands the piecewise-linear inputs to the integrator.
SampleHandling: TypeAlias = Literal["intervals", "continuous"]

#: How the arm's l_MTC(phi) is defined: moment-arm polynomials or the site elbow.
Geometry: TypeAlias = Literal["polynomials", "sites"]

#: A muscle section of a parameter file.
Muscle: TypeAlias = Literal["flexor", "extensor"]

#: An output of evaluate (MtcResult.FIELDS).
OutputName: TypeAlias = Literal["dot_l_ce", "f_mtc", "f_see", "f_pee", "f_isom", "f_ce", "f_sde", "branch", "flags"]

#: What the ``scenario`` argument takes: None (the defaults of
#: docs/reference/arm-scenario.md#arm-inputs-and-initial-state), an
#: ArmScenario, a dict of ArmScenario keywords or the path of a TOML parameter file.
ScenarioLike: TypeAlias = "ArmScenario | Mapping[str, Any] | str | os.PathLike[str] | None"
