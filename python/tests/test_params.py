"""hill.Params and hill.ArmScenario: construction, access, equality, files, pickling."""

from __future__ import annotations

import copy
import pickle
from pathlib import Path

import pytest

import hill
from hill import ArmScenario, Params

# docs/reference/model.md#muscle-parameters: the parameter set of the 2014 publication.
FLEXOR = {
    "F_max": 1420.0, "l_CEopt": 0.092, "DeltaW_limb_des": 0.35, "DeltaW_limb_asc": 0.35,
    "nu_CElimb_des": 1.5, "nu_CElimb_asc": 3.0, "A_rel0": 0.25, "B_rel0": 2.25,
    "S_eccentric": 2.0, "F_eccentric": 1.5, "L_PEE0": 0.9, "nu_PEE": 2.5, "F_PEE": 2.0,
    "l_SEE0": 0.172, "DeltaU_SEEnll": 0.0425, "DeltaU_SEEl": 0.017, "DeltaF_SEE0": 568.0,
    "D_SE": 0.3, "R_SE": 0.01, "q_0": 0.001,
}  # fmt: skip
EXTENSOR = {**FLEXOR, "F_max": 1550.0, "l_CEopt": 0.093, "l_SEE0": 0.187, "DeltaF_SEE0": 620.0}


def test_presets_match_model_md() -> None:
    assert Params.flexor_2014().to_dict() == FLEXOR
    assert Params.extensor_2014().to_dict() == EXTENSOR
    assert list(Params.NAMES) == list(FLEXOR)
    for name, value in EXTENSOR.items():
        assert getattr(Params.extensor_2014(), name) == value


def test_keywords_default_to_the_flexor() -> None:
    assert Params() == Params.flexor_2014()
    p = Params(F_max=1000, l_SEE0=0.18)
    assert p.F_max == 1000.0 and p.l_SEE0 == 0.18 and p.l_CEopt == 0.092
    assert Params(**EXTENSOR) == Params.extensor_2014()


def test_replace_equality_hash_repr() -> None:
    base = Params.extensor_2014()
    changed = base.replace(F_max=1600.0, q_0=0.01)
    assert changed != base and changed.F_max == 1600.0 and base.F_max == 1550.0
    assert changed == Params(**{**EXTENSOR, "F_max": 1600.0, "q_0": 0.01})
    assert hash(changed) == hash(Params(**changed.to_dict()))
    assert len({Params.flexor_2014(), Params(), Params.extensor_2014()}) == 2
    assert repr(Params()) == "Params.flexor_2014()"
    assert repr(base) == "Params.extensor_2014()"
    assert repr(changed) == "Params.extensor_2014().replace(F_max=1600.0, q_0=0.01)"
    assert eval(repr(changed), {"Params": Params}) == changed
    assert Params() != "flexor"
    with pytest.raises(AttributeError):
        Params().F_max = 1.0  # type: ignore[misc]


def test_derived_constants() -> None:
    d = Params.flexor_2014().derived
    p = FLEXOR
    assert d["l_PEE0"] == pytest.approx(p["L_PEE0"] * p["l_CEopt"], rel=1e-15)
    k_pee = p["F_PEE"] * p["F_max"] / (p["l_CEopt"] * (p["DeltaW_limb_des"] + 1 - p["L_PEE0"])) ** p["nu_PEE"]
    assert d["K_PEE"] == pytest.approx(k_pee, rel=1e-14)
    assert d["nu_SEE"] == pytest.approx(p["DeltaU_SEEnll"] / p["DeltaU_SEEl"], rel=1e-15)
    assert d["KSEEl"] == pytest.approx(p["DeltaF_SEE0"] / (p["DeltaU_SEEl"] * p["l_SEE0"]), rel=1e-15)


def test_pickle_and_copy() -> None:
    p = Params.extensor_2014().replace(R_SE=0.02)
    assert pickle.loads(pickle.dumps(p)) == p
    assert copy.deepcopy(p) == p
    s = ArmScenario(q_flex=0.5, flexor=p, activation="hatze", ext_lmtc=[0.23, 0.02])
    assert pickle.loads(pickle.dumps(s)) == s


def test_scenario_defaults_match_arm_scenario_md() -> None:
    s = ArmScenario()
    assert (s.I, s.q_flex, s.q_ext, s.phi0_deg, s.phi_des_deg, s.reach_tol_deg, s.t_end) == (
        0.05, 0.66, 0.12, 45.0, 135.0, 1.0, 1.0,
    )  # fmt: skip
    assert s.flex_lmtc == (0.286, -0.014, -0.00396)
    assert s.ext_lmtc == (0.2260, 0.025, 0.0)
    assert s.activation == "none" and s.tau_act == 0.01
    assert (s.hatze_m, s.hatze_c, s.hatze_eta, s.hatze_k, s.hatze_q0, s.hatze_nu) == (
        11.25, 1.373e-4, 5.27e4, 2.9, 0.005, 3.0,
    )  # fmt: skip
    assert s.flexor == Params.flexor_2014() and s.extensor == Params.extensor_2014()
    assert repr(s) == "ArmScenario()"
    assert set(s.to_dict()) == {"flexor", "extensor", "arm"}
    assert set(s.to_dict()["arm"]) == set(ArmScenario.KEYS) - {"flexor", "extensor"}


def test_scenario_replace_and_repr() -> None:
    s = ArmScenario().replace(q_flex=0.8, flex_lmtc=[0.29], flexor={"F_max": 1500.0})
    assert s.q_flex == 0.8 and s.flex_lmtc == (0.29, 0.0, 0.0)
    assert s.flexor.F_max == 1500.0 and s.flexor.l_CEopt == 0.092
    namespace = {"ArmScenario": ArmScenario, "Params": Params}
    assert eval(repr(s), namespace) == s
    assert ArmScenario(**s.to_dict()["arm"], flexor=s.flexor, extensor=s.extensor) == s


def test_toml_round_trip(tmp_path: Path) -> None:
    s = ArmScenario(q_ext=0.2, activation="first-order", tau_act=0.02, extensor={"F_max": 1600.0})
    path = tmp_path / "scenario.toml"
    path.write_text(s.to_toml())
    text = path.read_text()
    assert "[flexor]" in text and "[extensor]" in text and "[arm]" in text
    assert ArmScenario.from_toml(path) == s
    assert ArmScenario.load(str(path)) == ArmScenario.load(path) == s
    assert Params.from_toml(path, muscle="extensor") == s.extensor
    assert Params.from_toml(path) == Params.flexor_2014()
    # simulate_arm / ArmModel take the path too
    assert hill.ArmModel(scenario=path).scenario == s


def test_params_to_toml_is_one_section(tmp_path: Path) -> None:
    p = Params.extensor_2014().replace(D_SE=0.4)
    text = p.to_toml("extensor")
    assert text.lstrip().startswith("[extensor]")
    path = tmp_path / "muscle.toml"
    path.write_text(text)
    assert Params.from_toml(path, "extensor") == p
    # Missing keys keep that muscle's own defaults.
    path.write_text("[extensor]\nF_max = 1700\n")
    assert Params.from_toml(path, "extensor") == Params.extensor_2014().replace(F_max=1700.0)
    with pytest.raises(hill.HillError, match="unknown muscle 'biceps'"):
        Params.from_toml(path, "biceps")


def test_toml_errors(tmp_path: Path) -> None:
    path = tmp_path / "bad.toml"
    path.write_text("[flexor]\nF_mx = 1\n")
    with pytest.raises(hill.HillError, match="line 2: unknown key `F_mx` in \\[flexor\\]; did you mean `F_max`"):
        ArmScenario.from_toml(path)
    path.write_text("[arm]\nI = -2.0\n")
    with pytest.raises(hill.HillError, match="I = -2"):
        hill.simulate_arm(scenario=path)
    with pytest.raises(FileNotFoundError, match=r"missing\.toml"):
        Params.from_toml(tmp_path / "missing.toml")


def test_docstrings_are_visible() -> None:
    for obj in (
        hill, hill.Params, hill.ArmScenario, hill.ArmModel, hill.evaluate, hill.equilibrium_l_ce,
        hill.simulate_arm, hill.MtcResult, hill.ArmResult, hill.HillError, hill.IntegrationError,
        hill.flag_names, Params.flexor_2014, Params.replace, Params.from_toml, Params.to_toml,
        ArmScenario.from_toml, hill.ArmModel.rhs,
    ):  # fmt: skip
        assert obj.__doc__ and len(obj.__doc__.strip()) > 10, obj
    assert "Maximum isometric force".lower() in (Params.F_max.__doc__ or "").lower()
