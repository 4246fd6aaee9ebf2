"""Item access and keys() for result objects, as scipy's OdeResult offers them."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any


class ResultMapping:
    """Attributes readable as result["name"], listed by keys(), iterated by name."""

    def keys(self) -> list[str]:
        """Return the attribute names, as ``OdeResult.keys()``.

        Returns
        -------
        list of str
            Every result attribute, in the order it was set.
        """
        return list(vars(self))

    def __getitem__(self, key: str) -> Any:
        try:
            return vars(self)[key]
        except KeyError:
            raise KeyError(key) from None

    def __iter__(self) -> Iterator[str]:
        return iter(self.keys())
