"""The README's Python examples run as written (quick start, sweeps and clusters)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[2] / "README.md"


def python_blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", README.read_text(encoding="utf-8"), flags=re.S)


def test_readme_has_the_quick_start_and_sweep_examples() -> None:
    blocks = python_blocks()
    assert len(blocks) >= 3
    assert any("hill.evaluate" in b for b in blocks)
    assert any("hill.sweep_arm" in b for b in blocks)
    assert any("hill.dask.sweep_arm" in b for b in blocks)


@pytest.mark.parametrize("index", range(len(python_blocks())))
def test_readme_python_block_runs_as_a_saved_script(index: int, tmp_path: Path) -> None:
    """Each ```python block, saved as its own file and run by a fresh interpreter."""
    block = python_blocks()[index]
    if "dask" in block:
        pytest.importorskip("distributed")
    if "import mujoco" in block:
        pytest.importorskip("mujoco")
    script = tmp_path / f"readme_block_{index}.py"
    script.write_text(block, encoding="utf-8")
    env = {**os.environ, "MPLBACKEND": "Agg"}
    done = subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stderr
    if "hill.evaluate" in block and "jacobian=True" not in block:
        assert "(2, 5)" in done.stdout  # the broadcast shape the quick start promises
    if "hill.dask.sweep_arm" in block:
        assert done.stdout.split()[:2] == ["1000", "0"]  # every run came back, none failed
