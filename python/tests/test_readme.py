"""The README's Python examples run as written (quick start, sweeps and clusters)."""

from __future__ import annotations

import re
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


def test_readme_python_examples_run(capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("distributed")
    namespace: dict[str, object] = {}
    for block in python_blocks():
        exec(compile(block, str(README), "exec"), namespace)  # noqa: S102 - our own README
    printed = capsys.readouterr().out
    assert "(2, 5)" in printed  # the broadcast shape the quick start promises
    rows = namespace["rows"]
    assert len(rows["q_flex"]) == 1000  # type: ignore[index]
