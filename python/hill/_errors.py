"""The exceptions of hill, raised by the Python package and by the extension ``hill._hill``.

Every invalid parameter, input or scenario is a :class:`HillError` (a ``ValueError``)
whose message names the quantity, its value and the allowed range. Two subclasses carry
more, as attributes set by their constructors: :class:`InvalidStateError` the position of
the first invalid state of a batch, :class:`IntegrationError` the time at which a
simulation failed. All three pickle with their attributes (a Dask worker's error reaches
the client intact).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

__all__ = ["HillError", "IntegrationError", "InvalidStateError"]


class HillError(ValueError):
    """An invalid parameter, input or scenario.

    The message names the offending quantity, its value and the allowed range. Being a
    ``ValueError``, it is caught by code that expects NumPy's and SciPy's errors for bad
    values.

    Parameters
    ----------
    message : str
        What is wrong, e.g. ``"invalid parameter F_max = -1: must be finite and > 0"``.

    See Also
    --------
    InvalidStateError : A state of a batch outside the model's domain.
    IntegrationError : A simulation that failed while integrating.

    Examples
    --------
    >>> import hill
    >>> try:
    ...     hill.Params(F_max=-1.0)
    ... except hill.HillError as err:
    ...     print(err)
    invalid parameter F_max = -1: must be finite and > 0
    """

    def __init__(self, message: str) -> None:
        super().__init__(message)


class InvalidStateError(HillError):
    """A state of a batch outside the model's domain (raised with ``errors="raise"``).

    The first invalid state in C order is reported; its flat index and N-d index are in
    the message (``"state 9 (index (2, 1)): invalid input l_CE = NaN: ..."``) and in the
    attributes.

    Parameters
    ----------
    message : str
        The full message, with the index.
    index : int
        Flat (C-order) index of the state in the broadcast inputs.
    multi_index : tuple of int
        The same position as an N-d index (``()`` for scalar inputs).
    reason : str
        The model's message for that state, without the index.

    Attributes
    ----------
    index : int
        Flat (C-order) index of the first invalid state.
    multi_index : tuple of int
        Its N-d index in the broadcast shape (``()`` for scalar inputs).
    reason : str
        Why the state is invalid: the quantity, its value and the allowed range.

    Examples
    --------
    >>> import numpy as np, hill
    >>> l_ce = np.full((3, 4), 0.09)
    >>> l_ce[2, 1] = np.nan
    >>> try:
    ...     hill.evaluate(hill.Params.flexor_2014(), l_ce, 0.27, 0.0, 0.5)
    ... except hill.InvalidStateError as err:
    ...     print(err.index, err.multi_index)
    ...     print(err.reason.split(":")[0])
    9 (2, 1)
    invalid input l_CE = NaN
    """

    index: int
    multi_index: tuple[int, ...]
    reason: str

    def __init__(self, message: str, index: int, multi_index: Iterable[int], reason: str) -> None:
        super().__init__(message)
        self.index = int(index)
        self.multi_index = tuple(int(i) for i in multi_index)
        self.reason = str(reason)

    def __reduce__(self) -> tuple[Any, ...]:
        return (type(self), (str(self), self.index, self.multi_index, self.reason))


class IntegrationError(HillError):
    """A simulation (arm, driven muscle or co-simulation step) failed while integrating.

    Raised for failures after the start (a muscle state the model rejects, a step-size
    underflow, an exhausted step budget); invalid set-ups raise :class:`HillError` before
    any step is taken.

    Parameters
    ----------
    message : str
        What failed, with the time.
    t : float
        Time of the failure (s).

    Attributes
    ----------
    t : float
        Time of the failure (s).

    Examples
    --------
    A flexor path that shortens through the CE length as the elbow flexes:

    >>> import hill
    >>> try:
    ...     hill.simulate_arm(flex_lmtc=[0.45, -0.2, 0.0])
    ... except hill.IntegrationError as err:
    ...     print(0.0 < err.t < 3.0, f"t = {err.t}" in str(err))
    True True
    """

    t: float

    def __init__(self, message: str, t: float) -> None:
        super().__init__(message)
        self.t = float(t)

    def __reduce__(self) -> tuple[Any, ...]:
        return (type(self), (str(self), self.t))


# Public as hill.HillError, ...: tracebacks, reprs, pickles and the docs name them there.
for _cls in (HillError, InvalidStateError, IntegrationError):
    _cls.__module__ = "hill"
del _cls
