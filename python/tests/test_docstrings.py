"""The documentation of the public API: numpydoc docstrings whose Examples run.

Every public function and class of ``hill``, ``hill.dask``, ``hill.energy`` and
``hill.mujoco`` (those of the extension ``hill._hill`` included, whose docstrings are the
pyo3 doc comments in ``crates/hill-py``) has a numpydoc docstring with Parameters,
Returns, Raises and Examples as they apply, checked with ``numpydoc.validate`` (the
checks a Sphinx build with numpydoc applies); and every example runs as a doctest here,
so ``pytest python/tests`` covers what ``pytest --doctest-modules python/hill`` would.
"""

from __future__ import annotations

import doctest
import enum
import importlib
import inspect
import types
from collections.abc import Iterator
from typing import Any

import pytest

import hill

MODULES = [
    "hill",
    "hill._errors",
    "hill._evaluate",
    "hill._arm",
    "hill.energy",
    "hill.dask",
    "hill.mujoco",
    "hill._mujoco_convert",
    "hill._mujoco_models",
    "hill._mujoco_plugin",
]
"""The package's modules with docstring examples (hill._hill's are collected from its objects).

A module's examples are those of the objects it defines: ``hill.mujoco`` re-exports the
functions of ``hill._mujoco_*``, whose examples are collected from those modules."""

PUBLIC = {"hill": hill.__all__, "hill.dask": ["sweep_arm"], "hill.energy": None, "hill.mujoco": None}
"""The public namespaces and their names (None: the module's __all__)."""

# numpydoc checks left out: an extended summary and a See Also section are optional, the
# summary may sit on the line of the opening quotes (pyo3 doc comments) and need not be an
# infinitive or one line.
OPTIONAL = {"ES01", "SA01", "GL01", "GL02", "SS05", "SS06"}


def _module(name: str) -> types.ModuleType:
    if name.startswith(("hill.mujoco", "hill._mujoco")):
        pytest.importorskip("mujoco")
    if name == "hill.dask":
        pytest.importorskip("dask")
    return importlib.import_module(name)


def _public_objects() -> Iterator[tuple[str, Any]]:
    """Yield (dotted name, object) for every public function and class, and their methods."""
    for modname, names in PUBLIC.items():
        try:
            module = _module(modname)
        except pytest.skip.Exception:
            continue
        for name in names if names is not None else module.__all__:
            obj = getattr(module, name)
            if not (inspect.isclass(obj) or callable(obj)) or _is_type_alias(obj):
                continue
            yield f"{modname}.{name}", obj
            if inspect.isclass(obj) and not issubclass(obj, enum.Enum):
                for attr, value in vars(obj).items():
                    if not attr.startswith("_"):
                        yield f"{modname}.{name}.{attr}", value


def _is_type_alias(obj: object) -> bool:
    return type(obj).__module__ == "typing" or isinstance(obj, str)


PUBLIC_OBJECTS = dict(_public_objects())


@pytest.mark.parametrize("name", sorted(PUBLIC_OBJECTS))
def test_numpydoc_docstring(name: str) -> None:
    numpydoc_validate = pytest.importorskip("numpydoc.validate")
    obj = PUBLIC_OBJECTS[name]
    member = name.count(".") > (2 if name.startswith(("hill.dask", "hill.energy", "hill.mujoco")) else 1)
    routine = inspect.isroutine(obj) or inspect.ismethoddescriptor(obj)
    if member and not routine and not inspect.isclass(obj):
        # A property or constant: a docstring with a summary is enough.
        assert (getattr(obj, "__doc__", None) or "").strip(), f"{name} has no docstring"
        return
    skip = set(OPTIONAL)
    if member:
        skip.add("EX01")  # methods: examples where they help, the class has one
    if inspect.isclass(obj) and issubclass(obj, enum.Enum):
        skip |= {"PR01", "PR02"}  # the Enum constructor's signature, not the members'
    errors = [(code, msg) for code, msg in numpydoc_validate.validate(name)["errors"] if code not in skip]
    assert not errors, f"{name}: {errors}"


def _examples(module: types.ModuleType) -> list[doctest.DocTest]:
    finder = doctest.DocTestFinder(exclude_empty=True)
    return [t for t in finder.find(module, module.__name__) if t.examples]


def _extension_examples() -> list[doctest.DocTest]:
    """The examples of the extension's objects (pyo3 doc comments), which DocTestFinder skips."""
    parser = doctest.DocTestParser()
    tests = []
    for name, obj in PUBLIC_OBJECTS.items():
        if _is_extension(obj) and obj.__doc__:
            test = parser.get_doctest(obj.__doc__, {}, name, None, 0)
            if test.examples:
                tests.append(test)
    return tests


def _is_extension(obj: Any) -> bool:
    """Whether ``obj`` is compiled: a class, function or method of ``hill._hill``."""
    if inspect.isclass(obj):
        try:
            inspect.getsourcefile(obj)
        except TypeError:
            return True
        return False
    if inspect.isbuiltin(obj):
        return True
    owner = getattr(obj, "__objclass__", None)
    return owner is not None and _is_extension(owner)


def _all_examples() -> dict[str, doctest.DocTest]:
    tests: dict[str, doctest.DocTest] = {}
    for modname in MODULES:
        try:
            module = _module(modname)
        except pytest.skip.Exception:
            continue
        tests.update({t.name: t for t in _examples(module)})
    tests.update({t.name: t for t in _extension_examples()})
    return tests


EXAMPLES = _all_examples()


def test_the_examples_cover_the_extension_and_every_module() -> None:
    names = set(EXAMPLES)
    for expected in ("hill.evaluate", "hill.Params", "hill.ArmModel.rhs", "hill.flag_names", "hill.ArmResult"):
        assert any(n == expected or n.endswith("." + expected.split(".", 1)[1]) for n in names), expected
    assert len(EXAMPLES) >= 35, sorted(names)


def test_every_public_mujoco_function_has_an_example() -> None:
    mujoco_api = pytest.importorskip("hill.mujoco")
    functions = [n for n in mujoco_api.__all__ if inspect.isfunction(getattr(mujoco_api, n))]
    assert "convert" in functions and "state" in functions
    missing = [n for n in functions if not any(t.rsplit(".", 1)[-1] == n for t in EXAMPLES)]
    assert not missing, missing


def test_the_activation_options_list_every_activation_model() -> None:
    """Each documented activation option is the set hill._hill accepts (hill.ACTIVATIONS)."""
    allowed = "{" + ", ".join(f'"{a}"' for a in hill.ACTIVATIONS) + "}"
    assert "millard" in allowed and "umberger" in allowed
    documented: list[Any] = [hill.ArmScenario, hill.ArmModel, hill.simulate_arm]
    try:
        documented.append(_module("hill.mujoco").MuscleSet)
    except pytest.skip.Exception:
        pass
    for obj in documented:
        assert allowed in " ".join((obj.__doc__ or "").split()), obj.__name__


@pytest.mark.parametrize("name", sorted(EXAMPLES))
def test_docstring_examples_run(name: str) -> None:
    test = EXAMPLES[name]
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    report: list[str] = []
    runner.run(test, out=report.append, clear_globs=False)
    assert runner.failures == 0, "".join(report)
