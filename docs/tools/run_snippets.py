"""Run every ```python block of the site's Markdown pages as a script of its own.

Usage: python docs/tools/run_snippets.py DOCS_DIR

Each block is saved to a temporary directory and run by a fresh interpreter there
(the pages promise that their snippets run as written). Blocks that need an optional
package that is not installed are skipped with a note. docs/reference/ (the model
reference) and the build folder are left out. Prints each failure with its page and
line and exits with 1 if any block failed.
"""

from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

FENCE = re.compile(r"^```python[ \t]*\n(.*?)^```[ \t]*$", re.S | re.M)
#: Optional packages a snippet may import, by the name it imports.
OPTIONAL = ("scipy", "mujoco", "distributed", "matplotlib", "casadi")
LEFT_OUT = ("_build", "reference", "gallery", "api/generated")


def blocks(docs: Path) -> list[tuple[Path, int, str]]:
    """(page, line of the fence, code) for every ```python block."""
    found = []
    for page in sorted(docs.rglob("*.md")):
        rel = page.relative_to(docs).as_posix()
        if any(rel == p or rel.startswith(p + "/") for p in LEFT_OUT) or rel == "README.md":
            continue
        text = page.read_text(encoding="utf-8")
        for match in FENCE.finditer(text):
            found.append((page, text.count("\n", 0, match.start()) + 1, match.group(1)))
    return found


def missing_package(code: str) -> str | None:
    for name in OPTIONAL:
        if re.search(rf"^\s*(from|import)\s+{name}\b", code, re.M) and importlib.util.find_spec(name) is None:
            return name
    return None


def main(argv: list[str]) -> int:
    docs = Path(argv[1] if len(argv) > 1 else "docs").resolve()
    failures = skipped = 0
    found = blocks(docs)
    env = {**os.environ, "MPLBACKEND": "Agg"}
    start = time.monotonic()
    with tempfile.TemporaryDirectory() as tmp:
        for k, (page, line, code) in enumerate(found):
            where = f"{page.relative_to(docs)}:{line}"
            absent = missing_package(code)
            if absent:
                print(f"skipped {where}: needs {absent}")
                skipped += 1
                continue
            script = Path(tmp) / f"snippet_{k}.py"
            script.write_text(code, encoding="utf-8")
            done = subprocess.run(
                [sys.executable, str(script)],
                cwd=tmp,
                env=env,
                capture_output=True,
                text=True,
                timeout=600,
                check=False,
            )
            if done.returncode != 0:
                failures += 1
                print(f"FAILED {where}:\n{done.stderr.strip()}\n", file=sys.stderr)
    ran = len(found) - skipped
    print(f"snippets: {ran - failures} passed, {failures} failed, {skipped} skipped ({time.monotonic() - start:.0f} s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
