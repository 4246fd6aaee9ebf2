"""The stubs match the extension module, the package type-checks, and the examples run."""

from __future__ import annotations

import ast
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def run(*args: str, env: dict[str, str] | None = None, cwd: Path = ROOT) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=600)


def test_the_installed_wheel_is_under_test() -> None:
    """scripts/test sets HILL_TEST_INSTALLED=1 when it runs these tests against the wheel."""
    if os.environ.get("HILL_TEST_INSTALLED") != "1":
        pytest.skip("testing the build in this checkout (HILL_TEST_INSTALLED unset)")
    import hill

    package = Path(hill.__file__).resolve().parent
    assert "site-packages" in package.parts, package
    # Not the source tree's python/hill (the wheel's venv may live inside the checkout).
    assert not package.is_relative_to(ROOT / "python"), package
    assert list(package.glob("_hill*.so")), "the wheel ships the compiled extension"


def test_stubtest() -> None:
    pytest.importorskip("mypy")
    result = run("-m", "mypy.stubtest", "hill._hill")
    assert result.returncode == 0, result.stdout + result.stderr


def test_mypy_strict_on_every_module_of_the_package() -> None:
    pytest.importorskip("mypy")
    source = ROOT / "python" / "hill"
    modules = sorted(p.name for p in source.iterdir() if p.suffix in (".py", ".pyi"))
    assert {"energy.py", "mujoco.py", "dask.py", "_hill.pyi", "_errors.py"} <= set(modules)
    # pyproject.toml's [tool.mypy] files is the whole package, so `mypy` alone checks it.
    result = run("-m", "mypy", "--strict", str(source))
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Success: no issues found" in result.stdout and f"{len(modules)} source files" in result.stdout


def test_ruff_lint_and_format_are_clean() -> None:
    ruff = shutil.which("ruff", path=str(Path(sys.executable).parent)) or shutil.which("ruff")
    if ruff is None:
        pytest.skip("ruff is not installed (pip install ruff)")
    for args in (["check", "python", "benches"], ["format", "--check", "python", "benches"]):
        done = subprocess.run([ruff, *args], cwd=ROOT, capture_output=True, text=True, timeout=120)
        assert done.returncode == 0, done.stdout + done.stderr


def test_benches_name_no_absolute_path_of_this_machine() -> None:
    absolute = re.compile(r"(?<![\w.])/(work|root|home|tmp|Users)/")
    for path in sorted((ROOT / "benches").rglob("*")):
        if path.is_file() and path.suffix in (".py", ".md", ".cpp", ".sh"):
            for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
                assert not absolute.search(line), f"{path.relative_to(ROOT)}:{number}: {line}"


CLIENT = """
import numpy as np
import numpy.typing as npt
import hill

p: hill.Params = hill.Params.flexor_2014().replace(F_max=1000.0)
out: hill.MtcResult = hill.evaluate(p, np.linspace(0.08, 0.1, 5), 0.27, [0.0], 0.5, threads=2)
f: npt.NDArray[np.float64] = out.f_mtc
l_ce: npt.NDArray[np.float64] = hill.equilibrium_l_ce(p, 0.27, 0.5)
run: hill.ArmResult = hill.simulate_arm("previous", q_flex=0.5, t_eval=[0.0, 0.5])
variant: hill.Variant = run.variant
rows = hill.sweep_arm({"q_flex": [0.5]}, variant="previous", scenario=hill.ArmScenario(I=0.06))
counts: npt.NDArray[np.int64] = rows["rhs_evals"]
buf = np.empty(5)
filled: hill.MtcResult = hill.evaluate(p, np.linspace(0.08, 0.1, 5), 0.27, 0.0, 0.5, out={"f_mtc": buf})
reach: float | None = run.summary["t_reach_s"]
arm = hill.ArmModel(scenario=hill.ArmScenario(q_ext=0.2))
dy: npt.NDArray[np.float64] = arm.rhs(0.0, arm.y0)
names: list[str] = hill.flag_names(hill.FLAG_C2_NEAR_ZERO)
value: float = p.F_max + arm.scenario.I
try:
    hill.Params(F_max=-1.0)
except hill.HillError as e:
    message: str = str(e)
try:
    hill.evaluate(p, float("nan"), 0.27, 0.0, 0.5)
except hill.InvalidStateError as bad:
    where: tuple[int, ...] = bad.multi_index
try:
    hill.simulate_arm(flex_lmtc=[0.45, -0.2, 0.0])
except hill.IntegrationError as failed:
    when: float = failed.t
"""

OLD_NAMES = """
import hill
hill.evaluate(hill.Params(), 0.09, 0.27, 0.0, 0.5, model="previous")
hill.evaluate(hill.Params(), 0.09, 0.27, 0.0, 0.5, variant="haeufle2015")
"""


def test_the_installed_package_is_typed_for_users(tmp_path: Path) -> None:
    pytest.importorskip("mypy")
    client = tmp_path / "client.py"
    client.write_text(CLIENT)
    result = run("-m", "mypy", "--strict", "--no-incremental", str(client), cwd=tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr


def test_type_checkers_flag_old_and_misspelt_names(tmp_path: Path) -> None:
    pytest.importorskip("mypy")
    client = tmp_path / "old.py"
    client.write_text(OLD_NAMES)
    result = run("-m", "mypy", "--strict", "--no-incremental", str(client), cwd=tmp_path)
    out = result.stdout
    assert result.returncode == 1, out
    assert 'Unexpected keyword argument "model"' in out, out
    assert "'haeufle2015'" in out and "Literal['haeufle2014', 'previous']" in out, out


NO_DEPRECATED_NAMES = ("-W", "error::DeprecationWarning")
"""Python options every example runs with: a deprecated name of hill's API (or anything else
deprecated) in an example fails its test."""

FIGURE_EXAMPLES = {
    "fig2_force_length.py": "fig2_force_length.png",
    "fig3_force_velocity.py": "fig3_force_velocity.png",
    "fig5_arm.py": "fig5_arm.png",
    "plantarflexion_energy.py": "plantarflexion_energy.png",
}
"""The examples run here (plain NumPy and matplotlib), by the figure each writes."""

EXAMPLES_RUN_ELSEWHERE = {
    "mujoco_arm_wrap.py": "test_mujoco.py",
    "mujoco_compare.py": "test_mujoco_plugin.py",
    "mujoco_elbow.py": "test_mujoco.py",
    "optimal_elbow.py": "test_jacobian.py",
}
"""The examples whose tests check more than the figure, by the test module that runs them."""


def test_every_example_is_run_with_deprecations_as_errors() -> None:
    scripts = {p.name for p in (ROOT / "examples").glob("*.py")}
    if not scripts:
        pytest.skip("needs the repository's examples/")
    assert scripts == set(FIGURE_EXAMPLES) | set(EXAMPLES_RUN_ELSEWHERE)
    for script, module in EXAMPLES_RUN_ELSEWHERE.items():
        source = (Path(__file__).parent / module).read_text(encoding="utf-8")
        assert f'"{script}"' in source, f"{module} does not run examples/{script}"
        assert "error::DeprecationWarning" in source, f"{module} runs examples with deprecations allowed"


@pytest.mark.parametrize(("script", "png"), sorted(FIGURE_EXAMPLES.items()))
def test_examples_write_their_figures(tmp_path: Path, script: str, png: str) -> None:
    pytest.importorskip("matplotlib")
    path = ROOT / "examples" / script
    if not path.exists():
        pytest.skip(f"{path} not found")
    env = {**os.environ, "MPLBACKEND": "Agg"}
    result = run(*NO_DEPRECATED_NAMES, str(path), str(tmp_path / "out"), env=env, cwd=tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr
    out = tmp_path / "out" / png
    assert out.exists() and out.stat().st_size > 10_000
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # The output directory may also come from the environment.
    env["HILL_EXAMPLES_OUT"] = str(tmp_path / "env")
    result = run(*NO_DEPRECATED_NAMES, str(path), env=env, cwd=tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr
    assert (tmp_path / "env" / png).stat().st_size > 10_000


def _requirement_names(requirements: list[str]) -> set[str]:
    return {re.split(r"[\s<>=!~;\[]", r, maxsplit=1)[0].lower() for r in requirements}


def test_the_optimal_extra_installs_what_the_optimal_control_example_imports() -> None:
    tomllib = pytest.importorskip("tomllib")
    script = ROOT / "examples" / "optimal_elbow.py"
    if not script.exists():
        pytest.skip(f"{script} not found")
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    extras = project["optional-dependencies"]
    provided = _requirement_names(project["dependencies"]) | _requirement_names(extras["plot"]) | {"hill"}
    imported = set()
    for node in ast.walk(ast.parse(script.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            imported |= {alias.name.split(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            imported.add(node.module.split(".")[0])
    third_party = {name for name in imported if name not in sys.stdlib_module_names} - provided
    assert {"scipy", "casadi"} <= third_party
    assert third_party <= _requirement_names(extras["optimal"]), extras["optimal"]
