"""Keywords renamed for "one name for one thing", accepted under their old names for one
release with a ``DeprecationWarning`` that names the new one."""

from __future__ import annotations

import functools
import warnings
from collections.abc import Callable
from typing import Any, TypeVar, cast

F = TypeVar("F", bound=Callable[..., Any])


def warn_renamed(what: str, old: str, new: str, stacklevel: int = 3) -> None:
    """Emit the DeprecationWarning for ``old`` renamed to ``new`` in ``what``."""
    warnings.warn(
        f"{what}: '{old}' is deprecated and will be removed in the next release; use '{new}'",
        DeprecationWarning,
        stacklevel=stacklevel,
    )


def renamed_keywords(**renames: str) -> Callable[[F], F]:
    """Return a decorator that accepts each ``old=`` keyword as ``new=`` with a warning.

    ``renamed_keywords(model="variant")`` lets ``f(model="previous")`` work as
    ``f(variant="previous")``; giving both is a TypeError. The signature (and its type)
    is the new one: type checkers flag the old names.
    """

    def decorate(func: F) -> F:
        @functools.wraps(func)
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            for old, new in renames.items():
                if old in kwargs:
                    if new in kwargs:
                        raise TypeError(f"{func.__name__}() got both '{old}' (deprecated) and '{new}'")
                    warn_renamed(f"{func.__name__}()", old, new)
                    kwargs[new] = kwargs.pop(old)
            return func(*args, **kwargs)

        return cast(F, wrapper)

    return decorate
