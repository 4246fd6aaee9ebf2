"""The ``Literal`` types of the string options equal the names the core accepts."""

from __future__ import annotations

import typing

import pytest

import hill
from hill import _types


@pytest.mark.parametrize(
    ("alias", "names"),
    [
        (hill.Variant, hill.VARIANTS),
        (hill.Activation, hill.ACTIVATIONS),
        (hill.EnergyModel, hill.ENERGY_MODELS),
        (hill.OutputName, hill.MtcResult.FIELDS),
    ],
)
def test_literals_list_exactly_the_core_names(alias: object, names: tuple[str, ...]) -> None:
    assert typing.get_args(alias) == names


def test_every_literal_value_is_accepted_and_others_are_not() -> None:
    p = hill.Params.flexor_2014()
    for variant in typing.get_args(hill.Variant):
        assert hill.evaluate(p, 0.09, 0.27, 0.0, 0.5, variant=variant).variant == variant
    for errors in typing.get_args(hill.Errors):
        hill.evaluate(p, 0.09, 0.27, 0.0, 0.5, errors=errors)
    for activation in typing.get_args(hill.Activation):
        assert hill.ArmScenario(activation=activation).activation == activation
    for geometry in typing.get_args(hill.Geometry):
        assert hill.ArmScenario(geometry=geometry).geometry == geometry
    for muscle in typing.get_args(hill.Muscle):
        assert hill.Params.from_toml(f"[{muscle}]\n", muscle=muscle) is not None
    for handling in typing.get_args(hill.SampleHandling):
        with pytest.raises(hill.HillError, match="samples"):  # the handling name itself is accepted
            hill.simulate_driven(p, [0.0], l_mtc=[0.27], u=[0.5], sample_handling=handling)
    for activation in typing.get_args(hill.DrivenActivation):
        with pytest.raises(hill.HillError, match="samples"):
            hill.simulate_driven(p, [0.0], l_mtc=[0.27], u=[0.5], activation=activation)


def test_unknown_names_list_the_core_names() -> None:
    # The lists come from hill-core's ALL arrays: "umberger" is an activation too.
    with pytest.raises(
        hill.HillError,
        match="unknown activation 'fast': expected 'none', 'first-order', 'hatze', 'umberger' or 'millard'",
    ):
        hill.simulate_arm(activation="fast")  # type: ignore[arg-type]
    with pytest.raises(
        hill.HillError,
        match="unknown activation 'fast': expected 'none', 'first-order', 'hatze', 'umberger' or 'millard'",
    ):
        hill.ArmScenario(activation="fast")
    with pytest.raises(hill.HillError, match="unknown geometry 'tube': expected 'polynomials' or 'sites'"):
        hill.ArmScenario(geometry="tube")
    with pytest.raises(hill.HillError, match="unknown energy model 'x': expected 'haeufle2020' or 'umberger2003'"):
        hill.simulate_plantarflexion("x")  # type: ignore[arg-type]


def test_the_scenario_alias_names_what_scenario_takes() -> None:
    assert "ArmScenario" in str(_types.ScenarioLike) and "PathLike" in str(_types.ScenarioLike)
