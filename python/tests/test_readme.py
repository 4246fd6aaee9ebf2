"""The README front page: its Python blocks run as written, its links lead to files of the
repository, its `hill arm` synopsis is the command's, and its numbers are BENCHMARKS.md's."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
TEXT = README.read_text(encoding="utf-8")


def python_blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", TEXT, flags=re.S)


def test_readme_has_the_quick_start_example() -> None:
    blocks = python_blocks()
    assert any("hill.evaluate" in b and "hill.simulate_arm" in b for b in blocks)


@pytest.mark.parametrize("index", range(len(python_blocks())))
def test_readme_python_block_runs_as_a_saved_script(index: int, tmp_path: Path) -> None:
    """Each ```python block, saved as its own file and run by a fresh interpreter."""
    block = python_blocks()[index]
    script = tmp_path / f"readme_block_{index}.py"
    script.write_text(block, encoding="utf-8")
    env = {**os.environ, "MPLBACKEND": "Agg"}
    done = subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stderr
    if "hill.evaluate" in block:
        assert "(2, 5)" in done.stdout  # the broadcast shape the quick start promises


def test_every_link_of_the_readme_is_a_file_of_the_repository() -> None:
    targets = re.findall(r"\]\(([^)\s]+)\)", TEXT)
    local = [t.split("#")[0] for t in targets if not re.match(r"[a-z]+:", t) and not t.startswith("#")]
    assert len(local) >= 15  # the site's pages, BENCHMARKS.md, ARCHITECTURE.md, CITATION.md, …
    missing = [t for t in local if not (ROOT / t).exists()]
    assert not missing, f"README links to files that do not exist: {missing}"


def test_the_readme_links_every_guide_page() -> None:
    guide = sorted(p.relative_to(ROOT).as_posix() for p in (ROOT / "docs" / "guide").glob("*.md"))
    unlinked = [g for g in guide if g != "docs/guide/index.md" and f"]({g})" not in TEXT]
    assert not unlinked, f"guide pages the README does not link: {unlinked}"


def test_the_commands_the_readme_names_exist() -> None:
    for script in re.findall(r"\./scripts/([\w-]+)", TEXT):
        assert os.access(ROOT / "scripts" / script, os.X_OK), f"scripts/{script} is not an executable file"
    assert "./scripts/test" in (ROOT / ".ci" / "run").read_text(encoding="utf-8")


def _synopsis_options() -> dict[str, set[str]]:
    """Options of the README's `hill arm` synopsis, with the values listed as a|b|c."""
    block = re.search(r"```text\n(hill arm \[.*?)```", TEXT, flags=re.S)
    assert block, "the README has no `hill arm` synopsis"
    options: dict[str, set[str]] = {}
    for name, value in re.findall(r"\[(-o|--[\w-]+)(?: ([^\]]+))?\]", block.group(1)):
        options[name] = set(value.split("|")) if value and "|" in value else set()
    return options


def _help_options(help_text: str) -> dict[str, set[str]]:
    """Options of `hill arm --help` with their possible values (clap's long help)."""
    options: dict[str, set[str]] = {}
    current = None
    for line in help_text.splitlines():
        option = re.match(r"  (?:(-\w), |    )(--[\w-]+)", line)  # clap's option lines, not their help
        if option:
            current = option.group(2)
            options[current] = set()
            if option.group(1):
                options[option.group(1)] = set()
            continue
        value = re.match(r"\s+- ([\w-]+):", line)
        if value and current:
            options[current].add(value.group(1))
    options.pop("--help", None)
    options.pop("-h", None)
    options.pop("--output", None)  # the synopsis spells it -o
    return options


def test_the_hill_arm_synopsis_lists_every_option_and_value() -> None:
    """Against `hill arm --help` of the binary cargo test builds (or HILL_BIN)."""
    binary = Path(os.environ.get("HILL_BIN", ROOT / "target" / "debug" / "hill"))
    if not binary.is_file():
        pytest.skip(f"no hill binary at {binary} (cargo build -p hill-cli, or set HILL_BIN)")
    done = subprocess.run([str(binary), "arm", "--help"], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert _synopsis_options() == _help_options(done.stdout)


def test_the_headline_numbers_are_copies_of_benchmarks_md() -> None:
    """Every number of the README's headline table, and its pass date, are in BENCHMARKS.md's headline pass."""
    benchmarks = (ROOT / "BENCHMARKS.md").read_text(encoding="utf-8").split("\n## Headline", 1)[1]
    benchmarks = benchmarks.split("\n## ", 1)[0]  # the headline pass only
    section = TEXT.split("## Headline numbers", 1)[1].split("\n## ", 1)[0]
    rows = [line for line in section.splitlines() if line.startswith("| ") and "---" not in line][1:]
    assert len(rows) >= 5
    numbers = [n for row in rows for n in re.findall(r"\d+(?:\.\d+)?(?:e-?\d+)?", row)]
    not_there = sorted({n for n in numbers if n not in benchmarks})
    assert not not_there, f"headline numbers that BENCHMARKS.md does not have: {not_there}"
    date = re.search(r"pass \w+ of (\d{4}-\d{2}-\d{2})", section)
    assert date and date.group(1) in benchmarks
