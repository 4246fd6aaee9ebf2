"""Sphinx configuration of the hill documentation site (built by scripts/docs).

Pages are MyST Markdown; the Python API reference comes from the docstrings
(numpydoc) with the signatures of the extension module taken from
python/hill/_hill.pyi; sphinx-gallery runs examples/ during the build. MathJax is
served from the site itself: scripts/docs installs it with npm into
docs/_build/mathjax/ before the build, so no page loads anything from the internet.
"""

from __future__ import annotations

import ast
import inspect
import os
import re
from pathlib import Path
from typing import Any

from docutils import nodes
from docutils.parsers.rst import Directive
from sphinx.ext.napoleon import Config as NapoleonConfig
from sphinx.ext.napoleon.docstring import GoogleDocstring

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
BUILD = DOCS / "_build"

import hill  # noqa: E402  (the installed package: the extension module must be built)

# -- Project ------------------------------------------------------------------

project = "hill"
author = "hill developers"
copyright = "hill developers; MIT OR Apache-2.0"
release = hill.__version__
version = release

# -- General ------------------------------------------------------------------

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "sphinx_gallery.gen_gallery",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "README.md", "tools", "gallery/*.ipynb", "gallery/*.py", "gallery/*.zip"]
templates_path = ["_templates"]

# -- MyST (Markdown pages) ----------------------------------------------------

myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3  # [text](page.md#a-heading) links to headings up to level 3
myst_dmath_double_inline = True

# -- Math: MathJax 3 from the site's own _static/mathjax -----------------------

MATHJAX = BUILD / "mathjax"  # holds mathjax/ (the npm package's es5/ folder), made by scripts/docs
if not (MATHJAX / "mathjax" / "tex-chtml.js").is_file():
    raise RuntimeError(
        f"MathJax is missing: {MATHJAX / 'mathjax' / 'tex-chtml.js'} does not exist. "
        "Build the site with ./scripts/docs, which installs MathJax 3 with npm first."
    )
mathjax_path = "mathjax/tex-chtml.js"

# -- HTML ---------------------------------------------------------------------

html_theme = "pydata_sphinx_theme"
html_title = f"hill {release}"
html_static_path = ["_static", str(MATHJAX)]
html_css_files = ["hill.css"]
html_favicon = "_extra/favicon.ico"
html_extra_path = ["_extra"]  # /favicon.ico too, for the pages that declare no icon (rustdoc's redirects)
html_show_sourcelink = False
html_copy_source = False
html_last_updated_fmt = None
html_theme_options = {
    "navbar_align": "left",
    "navbar_end": ["theme-switcher"],
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "header_links_before_dropdown": 8,
    "footer_start": ["copyright"],
    "footer_end": ["sphinx-version"],
    "secondary_sidebar_items": ["page-toc"],
}
html_context = {"default_mode": "auto"}  # without it the theme logs "invalid theme mode" on a first visit
html_sidebars = {"index": [], "changelog": [], "benchmarks": []}

# -- Python API: autodoc, autosummary, numpydoc ---------------------------------

autosummary_generate = True
autosummary_imported_members = True
autodoc_default_options = {"members": True, "undoc-members": False}
autodoc_typehints = "signature"
# Keep the package's type aliases as written instead of numpy's expanded unions.
autodoc_type_aliases = {"ArrayLike": "ArrayLike", "FloatArray": "FloatArray", "UInt8Array": "UInt8Array"}
python_use_unqualified_type_names = True
autodoc_member_order = "groupwise"
add_module_names = False
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
numpydoc_validation_checks: set[str] = set()

# -- Gallery: examples/ run during the build ------------------------------------

# The examples write their PNGs to HILL_EXAMPLES_OUT (they must not litter examples/);
# the gallery shows the matplotlib figures they leave open.
os.environ["HILL_EXAMPLES_OUT"] = str(BUILD / "examples-out")
os.environ["MPLBACKEND"] = "Agg"

sphinx_gallery_conf = {
    "examples_dirs": str(ROOT / "examples"),
    "gallery_dirs": str(DOCS / "gallery"),
    "filename_pattern": r"\.py$",  # run every example
    "ignore_pattern": r"__init__\.py",
    "within_subsection_order": "FileNameSortKey",
    "image_scrapers": ("matplotlib",),
    "abort_on_example_error": True,
    "remove_config_comments": True,
    "download_all_examples": False,
    "show_memory": False,
    "show_signature": False,
    "min_reported_time": 0,
    "capture_repr": (),
    "write_computation_times": False,  # its page would load jQuery and DataTables from CDNs
}


# -- Extension-module signatures and constant docs from the stubs (_hill.pyi) ---


class Stubs:
    """What the hand-written stubs of hill._hill say: signatures, aliases, attribute docs."""

    def __init__(self, path: Path) -> None:
        tree = ast.parse(path.read_text(encoding="utf-8"))
        self.aliases: dict[str, str] = {}
        self.signatures: dict[str, tuple[str, str | None]] = {}
        self.data_docs: dict[str, str] = {}
        body = tree.body
        for i, node in enumerate(body):
            if isinstance(node, ast.Assign) and len(node.targets) == 1 and isinstance(node.targets[0], ast.Name):
                if node.targets[0].id.startswith("_"):
                    self.aliases[node.targets[0].id] = ast.unparse(node.value)
            elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
                nxt = body[i + 1] if i + 1 < len(body) else None
                if (
                    isinstance(nxt, ast.Expr)
                    and isinstance(nxt.value, ast.Constant)
                    and isinstance(nxt.value.value, str)
                ):
                    self.data_docs[node.target.id] = nxt.value.value
            elif isinstance(node, ast.FunctionDef):
                self._record(node, "", is_method=False)
            elif isinstance(node, ast.ClassDef):
                for item in node.body:
                    if isinstance(item, ast.FunctionDef):
                        self._record(item, f"{node.name}.", is_method=True)

    def _expand(self, text: str) -> str:
        """Replace the stubs' private aliases (_Number, ...) by what they stand for."""
        for name, value in self.aliases.items():
            text = re.sub(rf"\b{re.escape(name)}\b", value, text)
        return text

    def _record(self, node: ast.FunctionDef, prefix: str, is_method: bool) -> None:
        args = node.args
        if is_method and args.args and args.args[0].arg in ("self", "cls"):
            args = ast.arguments(
                posonlyargs=args.posonlyargs,
                args=args.args[1:],
                vararg=args.vararg,
                kwonlyargs=args.kwonlyargs,
                kw_defaults=args.kw_defaults,
                kwarg=args.kwarg,
                defaults=args.defaults,
            )
        ret = self._expand(ast.unparse(node.returns)) if node.returns is not None else None
        name = "__init__" if node.name == "__new__" else node.name
        self.signatures[f"{prefix}{name}"] = (self._expand(f"({ast.unparse(args)})"), ret)


STUBS = Stubs(ROOT / "python" / "hill" / "_hill.pyi")


def _stub_signature(app: Any, what: str, name: str, obj: Any, options: Any, signature: Any, return_annotation: Any):
    """Give the extension's functions, methods and classes the signatures of their stubs.

    Python-level functions (hill.evaluate, ...) keep their own signatures.
    """
    if what not in ("function", "method", "class", "exception") or not name.startswith("hill"):
        return None
    if inspect.isfunction(obj) or inspect.ismethod(obj):
        return None
    qualname = getattr(obj, "__qualname__", None)
    if not isinstance(qualname, str):
        return None
    if what in ("class", "exception"):
        if getattr(obj, "__module__", None) not in ("hill", "hill._hill"):
            return None
        found = STUBS.signatures.get(f"{qualname}.__init__")
        return (found[0], None) if found else None
    return STUBS.signatures.get(qualname)


# -- Docstrings not converted to numpydoc yet ---------------------------------------

#: A Google-style section header ("Args:", "Returns:", ...) on a line of its own.
GOOGLE_SECTION = re.compile(r"^\s*(Args|Arguments|Attributes|Returns|Raises|Yields|Examples?|Notes?):\s*$")
#: napoleon's settings for those: an "Attributes:" section as fields (autodoc documents
#: the members themselves), parameters and return types as fields.
NAPOLEON = NapoleonConfig(napoleon_use_ivar=True, napoleon_use_param=True, napoleon_use_rtype=True)


def _google_docstring(app: Any, what: str, name: str, obj: Any, options: Any, lines: list[str]) -> None:
    """Turn the sections of a Google-style docstring into reST fields (sphinx.ext.napoleon).

    Only docstrings with a Google section header are touched, so numpydoc docstrings go to
    numpydoc unchanged; attributes and properties ("F_max (N): ...") are left alone.
    """
    if what in ("attribute", "property", "data") or not any(GOOGLE_SECTION.match(line) for line in lines):
        return
    lines[:] = GoogleDocstring(lines, NAPOLEON, app, what, name, obj, options).lines()


#: Literal text in docstrings of hill written before their numpydoc conversion that
#: reST would read as markup (a lone * or **); shown as code instead. An entry that no
#: longer matches does nothing and can be deleted.
LITERAL_TEXT = {
    "hill.Params": ["Params(**kwargs)"],
    "hill.ArmScenario": ["ArmScenario(*, flexor=None, extensor=None, **arm)"],
    "hill.ArmModel": ['ArmModel(model="haeufle2014", *, params=None, activation=None, **overrides)'],
    "hill.PlantarflexionResult": ["*_rel"],
}


def _stub_docstring(app: Any, what: str, name: str, obj: Any, options: Any, lines: list[str]) -> None:
    """Constants of the extension module have no docstring of their own: take the stub's.

    Also shows the LITERAL_TEXT of a docstring as code.
    """
    for text in LITERAL_TEXT.get(name, ()):
        for i, line in enumerate(lines):
            if text in line and f"``{text}``" not in line:
                lines[i] = line.replace(text, f"``{text}``")
    if what == "data" and name.startswith("hill.") and not lines:
        doc = STUBS.data_docs.get(name.rsplit(".", 1)[1])
        if doc:
            lines.extend(inspect.cleandoc(doc).splitlines() + [""])


class DrivenSeries(Directive):
    """A table of hill.energy.DRIVEN_SERIES: every series of a DrivenResult with its unit."""

    def run(self) -> list[nodes.Node]:
        from hill.energy import DRIVEN_SERIES

        table = nodes.table()
        group = nodes.tgroup(cols=2)
        table += group
        group += [nodes.colspec(colwidth=1), nodes.colspec(colwidth=3)]
        head = nodes.thead()
        group += head
        head += self._row("series", "unit")
        body = nodes.tbody()
        group += body
        for key, unit in DRIVEN_SERIES.items():
            body += self._row(key, unit, literal=True)
        return [table]

    @staticmethod
    def _row(first: str, second: str, literal: bool = False) -> nodes.row:
        row = nodes.row()
        for k, text in enumerate((first, second)):
            entry = nodes.entry()
            para = nodes.paragraph()
            para += nodes.literal(text=text) if literal and k == 0 else nodes.Text(text)
            entry += para
            row += entry
        return row


# -- Every public name of hill appears in the API reference ----------------------

API_PAGE = DOCS / "api" / "hill.rst"


def _documented_names(text: str) -> set[str]:
    names = set(re.findall(r"^\s{3,}(?:hill\.)?([A-Za-z_][A-Za-z0-9_]*)\s*$", text, flags=re.M))
    names |= set(
        re.findall(r"^\.\. auto(?:data|class|function|exception):: hill\.([A-Za-z_][A-Za-z0-9_]*)", text, flags=re.M)
    )
    return names


def _check_api_coverage(app: Any) -> None:
    from sphinx.util import logging

    missing = sorted(set(hill.__all__) - {"__version__"} - _documented_names(API_PAGE.read_text(encoding="utf-8")))
    if missing:
        logging.getLogger(__name__).warning("hill.__all__ names missing from docs/api/hill.rst: %s", ", ".join(missing))


def setup(app: Any) -> dict[str, Any]:
    app.connect("autodoc-process-signature", _stub_signature, priority=400)  # before numpydoc's
    app.connect("autodoc-process-docstring", _google_docstring, priority=400)  # before numpydoc (500)
    app.connect("autodoc-process-docstring", _stub_docstring)
    app.add_directive("hill-driven-series", DrivenSeries)
    app.connect("builder-inited", _check_api_coverage)
    return {"parallel_read_safe": True}
