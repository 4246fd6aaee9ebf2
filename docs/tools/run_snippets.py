"""Run the code blocks of the site's Markdown pages and compare what they print.

Usage: python docs/tools/run_snippets.py DOCS_DIR [--hill PATH_TO_THE_HILL_BINARY]

- Every ```python block is saved to a temporary directory and run there by a fresh
  interpreter; it must exit with 0. Blocks that need an optional package that is not
  installed are skipped with a note.
- Every ```console block is a shell session: lines starting with "$ " are commands
  (run by bash in a fresh temporary directory per block, with the hill binary given by
  --hill first on PATH), the lines after each command are what it must print (stdout
  and stderr together, exactly; any exit code). Without --hill they are skipped.

The pages promise that their snippets run as written and print what they show.
docs/reference/ (the model reference) and the build folder are left out. Prints each
failure with its page and line and exits with 1 if any block failed.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

FENCE = re.compile(r"^```(python|console)[ \t]*\n(.*?)^```[ \t]*$", re.S | re.M)
#: Optional packages a snippet may import, by the name it imports.
OPTIONAL = ("scipy", "mujoco", "distributed", "matplotlib", "casadi")
LEFT_OUT = ("_build", "reference", "gallery", "api/generated")


def blocks(docs: Path) -> list[tuple[Path, int, str, str]]:
    """(page, line of the fence, language, code) for every ```python and ```console block."""
    found = []
    for page in sorted(docs.rglob("*.md")):
        rel = page.relative_to(docs).as_posix()
        if any(rel == p or rel.startswith(p + "/") for p in LEFT_OUT) or rel == "README.md":
            continue
        text = page.read_text(encoding="utf-8")
        for match in FENCE.finditer(text):
            found.append((page, text.count("\n", 0, match.start()) + 1, match.group(1), match.group(2)))
    return found


def missing_package(code: str) -> str | None:
    for name in OPTIONAL:
        if re.search(rf"^\s*(from|import)\s+{name}\b", code, re.M) and importlib.util.find_spec(name) is None:
            return name
    return None


def session(code: str) -> list[tuple[str, list[str]]]:
    """The (command, expected output lines) of a console block."""
    steps: list[tuple[str, list[str]]] = []
    for line in code.splitlines():
        if line.startswith("$ "):
            steps.append((line[2:], []))
        elif steps:
            steps[-1][1].append(line.rstrip())
        elif line.strip():
            raise ValueError(f"console block: output before the first command: {line!r}")
    return steps


def run_python(code: str, tmp: Path, env: dict[str, str]) -> str | None:
    """Run a python block; return what went wrong, or None."""
    script = tmp / "snippet.py"
    script.write_text(code, encoding="utf-8")
    done = subprocess.run(
        [sys.executable, str(script)], cwd=tmp, env=env, capture_output=True, text=True, timeout=600, check=False
    )
    return None if done.returncode == 0 else done.stderr.strip()


def run_console(code: str, tmp: Path, env: dict[str, str]) -> str | None:
    """Run a console block's commands in order; return the first mismatch, or None."""
    for command, expected in session(code):
        done = subprocess.run(
            ["bash", "-c", command],
            cwd=tmp,
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            timeout=600,
            check=False,
        )
        got = [line.rstrip() for line in done.stdout.splitlines()]
        if got != expected:
            return f"$ {command}\nprinted:\n" + "\n".join(got) + "\nthe page shows:\n" + "\n".join(expected)
    return None


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("docs", type=Path, nargs="?", default=Path("docs"))
    parser.add_argument("--hill", help="the hill binary for the console blocks (else they are skipped)")
    options = parser.parse_args(argv[1:])
    docs, hill = options.docs.resolve(), options.hill
    env = {**os.environ, "MPLBACKEND": "Agg"}
    if hill:
        env["PATH"] = f"{Path(hill).resolve().parent}{os.pathsep}{env['PATH']}"
    passed = failed = skipped = 0
    start = time.monotonic()
    for page, line, language, code in blocks(docs):
        where = f"{page.relative_to(docs)}:{line}"
        absent = missing_package(code) if language == "python" else (None if hill else "--hill")
        if absent:
            print(f"skipped {where}: needs {absent}")
            skipped += 1
            continue
        with tempfile.TemporaryDirectory() as tmp:
            run = run_python if language == "python" else run_console
            problem = run(code, Path(tmp), env)
        if problem is None:
            passed += 1
        else:
            failed += 1
            print(f"FAILED {where} ({language}):\n{problem}\n", file=sys.stderr)
    print(f"snippets: {passed} passed, {failed} failed, {skipped} skipped ({time.monotonic() - start:.0f} s)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
