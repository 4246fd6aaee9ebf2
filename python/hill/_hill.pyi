"""Stubs of the extension module hill._hill (hand-written; checked by mypy.stubtest)."""

import os
from collections.abc import Mapping, Sequence
from typing import Any, SupportsFloat, SupportsIndex, TypeAlias, final

import numpy as np
from numpy.typing import ArrayLike, NDArray
from typing_extensions import deprecated

from hill._errors import HillError as HillError
from hill._errors import IntegrationError as IntegrationError
from hill._errors import InvalidStateError as InvalidStateError
from hill._types import Activation, Muscle, ScenarioLike, Variant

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
    "MODELS",
    "MUSCLE_SERIES",
    "PAPER",
    "RESIDUAL_WRT",
    "SUMMARY_KEYS",
    "VARIANTS",
    "ArmModel",
    "ArmScenario",
    "CoupledSet",
    "HillError",
    "IntegrationError",
    "InvalidStateError",
    "MtcResult",
    "Params",
    "__version__",
    "_bench_batch",
    "equilibrium_l_ce_flat",
    "evaluate",
    "evaluate_jacobian_flat",
    "flag_names",
    "kink_names",
    "read_grid",
    "residual_flat",
    "simulate_driven_flat",
    "simulate_plantarflexion_flat",
    "sweep_arm_flat",
]

__version__: str

FLAG_CONCENTRIC_DISCRIMINANT_CLAMPED: int
FLAG_ECCENTRIC_DISCRIMINANT_CLAMPED: int
FLAG_C2_NEAR_ZERO: int
FLAG_ECCENTRIC_ROOT_NEGATIVE: int
FLAG_NEGATIVE_FORCE: int
FLAG_SEE_SLACK: int
FLAG_CE_OUT_OF_RANGE: int
FLAG_INVALID_INPUT: int
FLAGS: dict[str, int]
"""Every flag bit by upper-case name: hill-core's corner cases, then INVALID_INPUT."""
BRANCH_CONCENTRIC: int
BRANCH_ECCENTRIC: int
VARIANTS: tuple[str, ...]
"""The model variants, from hill-core: ("haeufle2014", "previous")."""
MODELS: tuple[str, ...]
"""The old name of VARIANTS (hill.MODELS warns)."""
MUSCLE_SERIES: tuple[str, ...]
"""Per-muscle series of simulate_arm (prefixed flexor_ / extensor_), in order."""
SUMMARY_KEYS: tuple[str, ...]
"""The keys of simulate_arm(...).summary and of sweep_arm's metric columns, in order."""
PAPER: dict[str, tuple[float, float]]
"""The paper's section-3 figures per model: (t_reach in s, omega_max in deg/s)."""
ACTIVATIONS: tuple[str, ...]
"""The activation dynamics, from hill-core: ("none", "first-order", "hatze", "umberger")."""
ENERGY_MODELS: tuple[str, ...]
"""The metabolic energy models: ("haeufle2020", "umberger2003")."""

_Number: TypeAlias = SupportsFloat
_MuscleValue: TypeAlias = Params | Mapping[str, SupportsFloat]

@final
class Params:
    NAMES: tuple[str, ...]
    def __new__(cls, **kwargs: _Number) -> Params: ...
    @staticmethod
    def flexor_2014() -> Params: ...
    @staticmethod
    def extensor_2014() -> Params: ...
    @staticmethod
    def from_toml(text: str | os.PathLike[str], muscle: Muscle = "flexor") -> Params: ...
    @staticmethod
    def load(path: str | os.PathLike[str], muscle: Muscle = "flexor") -> Params: ...
    def to_toml(self, muscle: Muscle = "flexor") -> str: ...
    def replace(self, **changes: _Number) -> Params: ...
    def to_dict(self) -> dict[str, float]: ...
    @property
    def derived(self) -> dict[str, float]: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, float]]: ...
    @property
    def F_max(self) -> float: ...
    @property
    def l_CEopt(self) -> float: ...
    @property
    def DeltaW_limb_des(self) -> float: ...
    @property
    def DeltaW_limb_asc(self) -> float: ...
    @property
    def nu_CElimb_des(self) -> float: ...
    @property
    def nu_CElimb_asc(self) -> float: ...
    @property
    @deprecated("use nu_CElimb_des")
    def v_CElimb_des(self) -> float: ...
    @property
    @deprecated("use nu_CElimb_asc")
    def v_CElimb_asc(self) -> float: ...
    @property
    def A_rel0(self) -> float: ...
    @property
    def B_rel0(self) -> float: ...
    @property
    def S_eccentric(self) -> float: ...
    @property
    def F_eccentric(self) -> float: ...
    @property
    def L_PEE0(self) -> float: ...
    @property
    def nu_PEE(self) -> float: ...
    @property
    @deprecated("use nu_PEE")
    def v_PEE(self) -> float: ...
    @property
    def F_PEE(self) -> float: ...
    @property
    def l_SEE0(self) -> float: ...
    @property
    def DeltaU_SEEnll(self) -> float: ...
    @property
    def DeltaU_SEEl(self) -> float: ...
    @property
    def DeltaF_SEE0(self) -> float: ...
    @property
    def D_SE(self) -> float: ...
    @property
    def R_SE(self) -> float: ...
    @property
    def q_0(self) -> float: ...
    @property
    def nu_SEE(self) -> float: ...

@final
class ArmScenario:
    KEYS: tuple[str, ...]
    def __new__(
        cls,
        *,
        flexor: _MuscleValue | None = ...,
        extensor: _MuscleValue | None = ...,
        **arm: Any,
    ) -> ArmScenario: ...
    @staticmethod
    def from_toml(text: str | os.PathLike[str]) -> ArmScenario: ...
    @staticmethod
    def load(path: str | os.PathLike[str]) -> ArmScenario: ...
    def to_toml(self) -> str: ...
    def replace(self, **changes: Any) -> ArmScenario: ...
    def to_dict(self) -> dict[str, dict[str, Any]]: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, Any]]: ...
    @property
    def flexor(self) -> Params: ...
    @property
    def extensor(self) -> Params: ...
    @property
    def I(self) -> float: ...
    @property
    def q_flex(self) -> float: ...
    @property
    def q_ext(self) -> float: ...
    @property
    def phi0_deg(self) -> float: ...
    @property
    def phi_des_deg(self) -> float: ...
    @property
    def reach_tol_deg(self) -> float: ...
    @property
    def t_end(self) -> float: ...
    @property
    def flex_lmtc(self) -> tuple[float, float, float]: ...
    @property
    def ext_lmtc(self) -> tuple[float, float, float]: ...
    @property
    def activation(self) -> Activation: ...
    @property
    def tau_act(self) -> float: ...
    @property
    def hatze_m(self) -> float: ...
    @property
    def hatze_c(self) -> float: ...
    @property
    def hatze_eta(self) -> float: ...
    @property
    def hatze_k(self) -> float: ...
    @property
    def hatze_q0(self) -> float: ...
    @property
    def hatze_nu(self) -> float: ...
    @property
    def geometry(self) -> str: ...
    @property
    def a_e(self) -> float: ...

@final
class CoupledSet:
    def __new__(
        cls,
        params: list[Params],
        variant: Variant = "haeufle2014",
        activation: Activation = "none",
        tau_act: float = 0.01,
        substeps: int = 1,
        work: bool = False,
        names: list[str] | None = None,
    ) -> CoupledSet: ...
    def __len__(self) -> int: ...
    def reset(
        self,
        t: float,
        l_mtc: NDArray[np.float64],
        dot_l_mtc: NDArray[np.float64],
        u: NDArray[np.float64],
    ) -> None: ...
    def advance(
        self,
        dt: float,
        l_mtc: NDArray[np.float64],
        dot_l_mtc: NDArray[np.float64],
        u: NDArray[np.float64],
        f_mtc: NDArray[np.float64],
    ) -> None: ...
    def column(self, name: str) -> NDArray[np.float64]: ...
    def work(self) -> list[dict[str, float]]: ...

@final
class ArmModel:
    def __new__(
        cls,
        variant: Variant | None = None,
        *,
        scenario: ScenarioLike = None,
        activation: Activation | None = None,
        **overrides: Any,
    ) -> ArmModel: ...
    @property
    def dim(self) -> int: ...
    @property
    def variant(self) -> Variant: ...
    @property
    @deprecated("use variant")
    def model(self) -> Variant: ...
    @property
    def scenario(self) -> ArmScenario: ...
    @property
    def y0(self) -> NDArray[np.float64]: ...
    def initial_state(self) -> NDArray[np.float64]: ...
    def rhs(self, t: float, y: ArrayLike) -> NDArray[np.float64]: ...
    def jac(self, t: float, y: ArrayLike) -> NDArray[np.float64]: ...
    def jac_u(self, t: float, y: ArrayLike) -> NDArray[np.float64]: ...
    def muscle_samples(self, y: ArrayLike) -> dict[str, float]: ...
    def __getnewargs_ex__(self) -> tuple[tuple[Variant], dict[str, ArmScenario]]: ...
    def _run(
        self,
        rtol: float = 1e-6,
        atol: float = 1e-9,
        t_eval: NDArray[np.float64] | None = None,
        work: bool = False,
    ) -> dict[str, Any]: ...

def flag_names(bits: SupportsIndex) -> list[str]: ...

@final
class MtcResult:
    FIELDS: tuple[str, ...]
    JACOBIAN_FIELDS: tuple[str, ...]
    def __new__(cls, variant: Variant, shape: Sequence[int], **columns: Any) -> MtcResult: ...
    @property
    def dot_l_ce(self) -> NDArray[np.float64]: ...
    @property
    def f_mtc(self) -> NDArray[np.float64]: ...
    @property
    def f_see(self) -> NDArray[np.float64]: ...
    @property
    def f_pee(self) -> NDArray[np.float64]: ...
    @property
    def f_isom(self) -> NDArray[np.float64]: ...
    @property
    def f_ce(self) -> NDArray[np.float64]: ...
    @property
    def f_sde(self) -> NDArray[np.float64]: ...
    @property
    def branch(self) -> NDArray[np.uint8]: ...
    @property
    def flags(self) -> NDArray[np.uint8]: ...
    @property
    def variant(self) -> Variant: ...
    @property
    @deprecated("use variant")
    def model(self) -> Variant: ...
    @property
    def shape(self) -> tuple[int, ...]: ...
    @property
    def outputs(self) -> tuple[str, ...]: ...
    @property
    def d_dot_l_ce(self) -> NDArray[np.float64] | None: ...
    @property
    def d_f_mtc(self) -> NDArray[np.float64] | None: ...
    @property
    def d_f_see(self) -> NDArray[np.float64] | None: ...
    @property
    def d_f_ce(self) -> NDArray[np.float64] | None: ...
    @property
    def kinks(self) -> NDArray[np.uint8] | None: ...
    def to_dict(self) -> dict[str, NDArray[Any]]: ...

def evaluate(
    params: Params,
    l_ce: object,
    l_mtc: object,
    dot_l_mtc: object,
    q: object,
    variant: str = "haeufle2014",
    threads: int | None = None,
    outputs: str | Sequence[str] | None = None,
    errors: str = "raise",
    out: Mapping[str, NDArray[Any]] | None = None,
) -> MtcResult | None: ...
def equilibrium_l_ce_flat(
    params: Params, l_mtc: NDArray[np.float64], q: NDArray[np.float64]
) -> NDArray[np.float64]: ...
def _bench_batch(
    params: Params,
    l_ce: NDArray[np.float64],
    l_mtc: NDArray[np.float64],
    dot_l_mtc: NDArray[np.float64],
    q: NDArray[np.float64],
    variant: Variant = "haeufle2014",
    threads: int | None = None,
    repeat: int = 5,
    outputs: str | Sequence[str] | None = None,
    fresh: bool = False,
) -> list[float]: ...
def read_grid(path: str | os.PathLike[str]) -> tuple[list[str], list[NDArray[np.float64]]]: ...
def sweep_arm_flat(
    names: list[str],
    columns: list[NDArray[np.float64]],
    variant: str,
    threads: int | None,
    rtol: float,
    atol: float,
    scenario: ScenarioLike = None,
) -> dict[str, Any]: ...

# Exact derivatives (crates/hill-py/src/jacobian.rs).
KINK_BRANCH_SWITCH: int
KINK_LIMB_SWITCH: int
KINK_PEE_SLACK: int
KINK_SEE_SLACK: int
KINK_SEE_LINEAR: int
KINK_TOLERANCE: float
"""Relative distance to a non-smooth point below which a KINK_* bit is set."""
JACOBIAN_WRT: tuple[str, ...]
"""The inputs of the last axis of evaluate(..., jacobian=True)'s d_* arrays, in order."""
RESIDUAL_WRT: tuple[str, ...]
"""The inputs of the last axis of residual(..., jacobian=True)'s gradient, in order."""

def kink_names(bits: SupportsIndex) -> list[str]: ...
def evaluate_jacobian_flat(
    params: Params,
    l_ce: NDArray[np.float64],
    l_mtc: NDArray[np.float64],
    dot_l_mtc: NDArray[np.float64],
    q: NDArray[np.float64],
    variant: str = "haeufle2014",
) -> tuple[NDArray[Any], ...]: ...
def residual_flat(
    params: Params,
    l_ce: NDArray[np.float64],
    dot_l_ce: NDArray[np.float64],
    l_mtc: NDArray[np.float64],
    dot_l_mtc: NDArray[np.float64],
    q: NDArray[np.float64],
    variant: str = "haeufle2014",
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.uint8], NDArray[np.uint8]]: ...
def simulate_driven_flat(
    params: Params,
    t: NDArray[np.float64],
    l_mtc: NDArray[np.float64],
    u: NDArray[np.float64],
    *,
    variant: str,
    activation: str,
    tau_act: float,
    umberger_c1: float | None,
    umberger_c2: float | None,
    energy: str | None,
    energy_params: Mapping[str, float] | None = None,
    rtol: float,
    atol: float,
    every: int,
    sample_handling: str,
) -> dict[str, Any]: ...
def simulate_plantarflexion_flat(energy: str, *, rtol: float, atol: float, sample_handling: str) -> dict[str, Any]: ...
