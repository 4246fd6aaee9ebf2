"""Every Markdown file the repository's text names must be a file of the repository.

The code, tests and pages cite the reference (``docs/reference/<page>.md#<anchor>``), the
guides, READMEs and the changelog. A citation of a page that was renamed, or of notes that
were never part of the repository, leaves a newcomer with nothing to read; this test finds
them.

Scanned: the files ``git ls-files`` lists with the suffixes of ``SUFFIXES`` and everything
under ``scripts/``. A mention is any token ending in ``.md`` (a path such as
``docs/reference/energy.md``, a bare file name, or the target of a Markdown link), with an
optional ``#anchor``. Rules, kept simple on purpose:

- A mention resolves when the path, exactly as written, names a tracked file relative to the
  citing file's folder, to its package (the nearest folder above it with a ``Cargo.toml``
  or ``pyproject.toml``: Rust code builds paths from ``CARGO_MANIFEST_DIR``) or to the
  repository root. A bare file name therefore resolves only when that file sits in one of
  those folders; there is no search by name, so a bare name of a page elsewhere fails even
  when it is unambiguous.
- In Python, string literals joined by ``/`` (``ROOT / "docs" / "index.md"``) are read as
  the one path they build.
- An ``#anchor`` must be a MyST label ``(anchor)=`` of the target page or the GitHub
  anchor of one of its headings.
- Tokens that are parts of URLs (``scheme://…``), placeholders written with ``<…>`` or
  ``*``, and the example name of ``PLACEHOLDERS`` are not mentions.
- No text may name the machine-local folders the project was written with (the parent
  folder ``shared`` or anything under the root folder ``work``): users get the repository
  only.

The test skips when it does not run from a git checkout with ``docs/reference`` (the suite
also runs against an installed wheel from a temporary folder).
"""

from __future__ import annotations

import posixpath
import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SELF = Path(__file__).resolve()

PLACEHOLDERS = {"page.md"}  # "page.md#anchor": how a citation is spelled, in examples
SUFFIXES = (".rs", ".py", ".pyi", ".md", ".toml", ".cpp", ".c", ".h", ".txt", ".sh")

# A path-like token ending in ".md" (at least one word character before the suffix, so
# "<page>.md" and ".md" alone are not mentions), with its optional anchor.
MENTION = re.compile(r"(?<![\w./:-])([\w./:-]*\w\.md)(?![\w-])(#[\w-]+)?")
PATH_JOIN = re.compile(r"""["']\s*/\s*["']""")  # "docs" / "guide" -> docs/guide
LABEL = re.compile(r"^\(([\w-]+)\)=\s*$", re.M)
HEADING = re.compile(r"^#{1,6}\s+(.+?)\s*#*\s*$", re.M)
# Spelled in two pieces so this file does not match its own pattern.
LOCAL = re.compile("(" + r"\.\./" + "shared" + "|" + "/" + "work/" + ")")


def _checkout_files() -> list[str]:
    """The tracked files of the checkout this test lives in (skip outside a checkout)."""
    if not (ROOT / ".git").exists() or not (ROOT / "docs" / "reference").is_dir():
        pytest.skip("not run from a git checkout with docs/reference")
    if shutil.which("git") is None:
        pytest.skip("git is not installed")
    out = subprocess.run(["git", "-C", str(ROOT), "ls-files", "-z"], capture_output=True, check=True).stdout.decode()
    return [f for f in out.split("\0") if f and (ROOT / f).is_file()]


def _scanned(files: list[str]) -> list[str]:
    """The text files whose mentions are checked: SUFFIXES and scripts/, not this file."""
    return [f for f in files if (f.endswith(SUFFIXES) or f.startswith("scripts/")) and (ROOT / f).resolve() != SELF]


def _slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"[`*_]|\{[^}]*\}", "", heading).strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def _anchors(text: str) -> set[str]:
    """The anchors a Markdown page defines: its MyST labels and its heading anchors."""
    return set(LABEL.findall(text)) | {_slug(h) for h in HEADING.findall(text)}


def _package(citing: str, tracked: set[str]) -> str:
    """The nearest folder above ``citing`` with a Cargo.toml or pyproject.toml ("" the root)."""
    folder = posixpath.dirname(citing)
    while folder:
        if {f"{folder}/Cargo.toml", f"{folder}/pyproject.toml"} & tracked:
            return folder
        folder = posixpath.dirname(folder)
    return ""


def _resolve(citing: str, target: str, tracked: set[str]) -> str | None:
    """The tracked file ``target`` names from ``citing``, or None."""
    relative = target.lstrip("/")  # "/../../README.md" appended to a manifest folder
    for base in (posixpath.dirname(citing), _package(citing, tracked), ""):
        path = posixpath.normpath(posixpath.join(base, relative))
        if path in tracked:
            return path
    return None


def _read(path: str) -> str | None:
    try:
        return (ROOT / path).read_text(encoding="utf-8")
    except UnicodeDecodeError:
        return None


def _mentions(text: str, python: bool):
    """(line number, target, anchor or None) of every .md mention in ``text``."""
    for number, line in enumerate(text.splitlines(), start=1):
        if python:
            line = PATH_JOIN.sub("/", line)
        for match in MENTION.finditer(line):
            target, anchor = match.group(1), match.group(2)
            start = match.start(1)
            if "://" in target or target.startswith(("http:", "https:")):
                continue
            if line[max(0, start - 1) : start] in ("<", "*") or "*" in target:
                continue
            target = target.rstrip(".:")
            if target in PLACEHOLDERS:
                continue
            yield number, target, anchor[1:] if anchor else None


def test_every_cited_markdown_file_exists():
    files = _checkout_files()
    tracked = set(files)
    anchors: dict[str, set[str]] = {}
    broken = []
    for citing in _scanned(files):
        text = _read(citing)
        if text is None:
            continue
        for number, target, anchor in _mentions(text, citing.endswith((".py", ".pyi"))):
            found = _resolve(citing, target, tracked)
            if found is None:
                broken.append(f"{citing}:{number}: {target} is not a file of the repository")
                continue
            if anchor is None:
                continue
            if found not in anchors:
                anchors[found] = _anchors(_read(found) or "")
            if anchor not in anchors[found]:
                broken.append(f"{citing}:{number}: {found} has no anchor #{anchor}")
    assert not broken, "unresolved citations:\n" + "\n".join(broken)


def test_no_machine_local_paths():
    files = _checkout_files()
    found = []
    for path in _scanned(files):
        text = _read(path)
        if text is None:
            continue
        for number, line in enumerate(text.splitlines(), start=1):
            if LOCAL.search(line):
                found.append(f"{path}:{number}: {line.strip()}")
    assert not found, "paths outside the repository:\n" + "\n".join(found)


def test_slug_matches_the_labels_of_the_reference():
    """The heading rule above agrees with the labels the reference pages set by hand."""
    _checkout_files()
    for page in sorted((ROOT / "docs" / "reference").glob("*.md")):
        text = page.read_text(encoding="utf-8")
        lines = text.splitlines()
        for i, line in enumerate(lines[:-1]):
            label = LABEL.match(line)
            if label and lines[i + 1].startswith("#"):
                heading = HEADING.match(lines[i + 1]).group(1)
                assert _slug(heading) == label.group(1), (page.name, heading)
