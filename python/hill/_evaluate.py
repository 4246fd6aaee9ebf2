"""Evaluating the MTC over NumPy arrays: ``evaluate``, ``residual``, ``equilibrium_l_ce``.

The model runs in hill-core (``hill._hill``); this module only broadcasts, converts and
checks arrays, and places the outputs. 1-D float64 inputs of one length go to the
extension as they are (its fast path); anything else is converted chunk by chunk into
the output arrays, so broadcast inputs are never materialised.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Literal, TypeAlias, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _hill
from ._deprecation import renamed_keywords
from ._errors import HillError, InvalidStateError
from ._hill import MtcResult, Params
from ._types import Errors, OutputName, Variant

FloatArray = NDArray[np.float64]

#: States per chunk when evaluate must convert or broadcast its inputs.
_CHUNK = 1 << 16

#: The outputs, in MtcResult.FIELDS order, and the dtype of each.
_FIELDS: tuple[str, ...] = MtcResult.FIELDS
_DTYPES = {name: np.dtype(np.uint8 if name in ("branch", "flags") else np.float64) for name in _FIELDS}

#: An out= argument: arrays by output name, or one per requested output in order.
OutArrays: TypeAlias = Mapping[str, NDArray[Any]] | Sequence[NDArray[Any] | None]


def _as_real(name: str, value: ArrayLike) -> NDArray[Any]:
    """Return one input as an array of a real dtype float64 represents exactly.

    Masked arrays and longdouble raise HillError (hill would silently drop the mask
    or round); non-real dtypes raise TypeError. Nothing is copied or converted.
    """
    if isinstance(value, np.ma.MaskedArray):
        raise HillError(
            f"{name} is a masked array: hill does not skip masked states; pass "
            f"{name}.filled(np.nan) with errors='nan', or the unmasked states only"
        )
    a = np.asarray(value)
    if a.dtype.kind not in "iuf":
        raise TypeError(f"{name} must be real numbers, got dtype {a.dtype}")
    if a.dtype.kind == "f" and a.dtype.itemsize > 8:
        raise HillError(
            f"{name} has dtype {a.dtype} (longdouble): hill computes in float64 and would "
            f"round it; convert explicitly with .astype(np.float64)"
        )
    return a


def _as_float64(name: str, value: ArrayLike) -> FloatArray:
    """Convert one input to a float64 array (checked as _as_real)."""
    return _as_real(name, value).astype(np.float64, copy=False)


def _broadcast_shape(arrays: Mapping[str, NDArray[Any]]) -> tuple[int, ...]:
    """Return the broadcast shape of the inputs, or raise HillError naming their shapes."""
    try:
        return tuple(np.broadcast_shapes(*(a.shape for a in arrays.values())))
    except ValueError as err:
        shapes = ", ".join(f"{n} {a.shape}" for n, a in arrays.items())
        raise HillError(f"inputs do not broadcast together: {shapes}") from err


def _broadcast(inputs: Mapping[str, ArrayLike]) -> tuple[tuple[int, ...], list[FloatArray]]:
    """Broadcast the inputs together; return the shape and flat C-contiguous float64 copies."""
    arrays = {name: _as_float64(name, v) for name, v in inputs.items()}
    shape = _broadcast_shape(arrays)
    flat = [np.ascontiguousarray(np.broadcast_to(a, shape)).reshape(-1) for a in arrays.values()]
    return shape, flat


def _shaped(a: NDArray[Any], shape: tuple[int, ...]) -> Any:
    """Return flat results in ``shape``: a NumPy scalar for scalar inputs, as ufuncs do."""
    a = a.reshape(shape)
    return a[()] if shape == () else a


def _located(err: InvalidStateError, shape: tuple[int, ...], offset: int = 0) -> InvalidStateError:
    """Return ``err`` (a chunk's or a flat batch's) with the index in the full ``shape``.

    ``offset`` is the flat index of the first state of the chunk the error counts from.
    """
    index = err.index + offset
    multi = tuple(int(i) for i in np.unravel_index(index, shape)) if shape else ()
    if len(shape) == 0:
        message = err.reason
    elif len(shape) == 1:
        message = f"state {index}: {err.reason}"
    else:
        message = f"state {index} (index {multi}): {err.reason}"
    return InvalidStateError(message, index, multi, err.reason)


def _check_params(params: object) -> Params:
    if not isinstance(params, Params):
        raise TypeError(f"params must be a hill.Params, got {type(params).__name__}")
    return params


def _requested(outputs: str | Sequence[str] | None, out: OutArrays | None) -> tuple[str, ...]:
    """Return the requested output names (lower case, in the order given, no repeats).

    Without ``outputs``, a dict ``out`` requests its keys and anything else every field.
    """
    if outputs is None:
        if isinstance(out, Mapping):
            outputs = [str(k) for k in out]
        else:
            return _FIELDS
    names = [outputs] if isinstance(outputs, str) else list(outputs)
    requested: list[str] = []
    for name in names:
        if not isinstance(name, str):
            raise TypeError("outputs must be None, an output name or a sequence of names")
        if name.lower() not in _FIELDS:
            raise HillError(f"unknown output '{name}': expected some of {', '.join(_FIELDS)}")
        if name.lower() not in requested:
            requested.append(name.lower())
    if not requested:
        raise HillError(f"outputs is empty: name at least one of {', '.join(_FIELDS)}")
    return tuple(requested)


def _check_out_array(label: str, a: object, shape: tuple[int, ...], dtype: np.dtype[Any]) -> NDArray[Any]:
    """Return ``a`` if it can receive an output of ``shape`` and ``dtype`` in place."""
    if not isinstance(a, np.ndarray) or isinstance(a, np.ma.MaskedArray):
        raise HillError(f"{label} must be a numpy.ndarray, got {type(a).__name__}")
    if a.shape != shape:
        raise HillError(f"{label} has shape {a.shape}, expected the broadcast shape {shape}")
    if a.dtype != dtype:
        raise HillError(f"{label} has dtype {a.dtype}, expected {dtype} (no casting)")
    if not a.flags.writeable:
        raise HillError(f"{label} is read-only")
    if not a.flags.c_contiguous:
        raise HillError(f"{label} is not C-contiguous")
    return a


def _out_buffers(
    out: OutArrays, names: tuple[str, ...], shape: tuple[int, ...], inputs: Mapping[str, NDArray[Any]]
) -> dict[str, NDArray[Any]]:
    """Check the ``out=`` arrays; return one buffer per requested output (new where not given)."""
    if isinstance(out, Mapping):
        given = {str(k).lower(): v for k, v in out.items()}
        extra = [k for k in given if k not in names]
        if extra:
            raise HillError(f"out has arrays for {extra}, which are not requested outputs ({', '.join(names)})")
    elif isinstance(out, (tuple, list)):
        if len(out) != len(names):
            raise HillError(
                f"out has {len(out)} arrays, expected {len(names)}: one per requested output ({', '.join(names)})"
            )
        given = {n: a for n, a in zip(names, out, strict=True) if a is not None}
    else:
        raise TypeError(f"out must be a dict of arrays by output name or a tuple of arrays, got {type(out).__name__}")
    checked = {n: _check_out_array(f"out[{n!r}]", a, shape, _DTYPES[n]) for n, a in given.items()}
    for n, a in checked.items():
        for source, x in inputs.items():
            if np.may_share_memory(a, x):
                raise HillError(f"out[{n!r}] shares memory with the input {source}: give the output its own array")
        for m, b in checked.items():
            if m < n and np.may_share_memory(a, b):
                raise HillError(f"out[{m!r}] and out[{n!r}] share memory: give each output its own array")
    return {n: checked[n] if n in checked else np.empty(shape, dtype=_DTYPES[n]) for n in names}


@renamed_keywords(model="variant")
def evaluate(
    params: Params,
    l_ce: ArrayLike,
    l_mtc: ArrayLike,
    dot_l_mtc: ArrayLike,
    q: ArrayLike,
    *,
    variant: Variant = "haeufle2014",
    threads: int | None = None,
    outputs: OutputName | Sequence[OutputName] | None = None,
    errors: Errors = "raise",
    jacobian: bool = False,
    out: OutArrays | None = None,
) -> MtcResult:
    """Evaluate the muscle-tendon complex at every broadcast state.

    Solves the force balance of the contractile, parallel elastic, serial elastic and
    serial damping elements (Eq. 1) for the CE velocity (Eq. 16-19) and returns it with
    every element force, in the ten steps of docs/reference/model.md#evaluation-order. The
    inputs broadcast like NumPy arrays.

    Parameters
    ----------
    params : Params
        The muscle.
    l_ce : array_like
        CE length l_CE (m), the state variable.
    l_mtc : array_like
        MTC length l_MTC (m).
    dot_l_mtc : array_like
        MTC velocity dl_MTC/dt (m/s, positive = lengthening).
    q : array_like
        Activity, in [q_0, 1].
    variant : {"haeufle2014", "previous"}, default "haeufle2014"
        The model variant: concentric and eccentric hyperbolas (the paper), or the
        concentric one for every velocity (Guenther et al. 2007). ``model=`` is its
        deprecated name.
    threads : int, optional
        ``None`` uses every core; n in 1..1024 uses at most n (clamped to the cores
        available). The results are identical for every value.
    outputs : str or sequence of str, optional
        The outputs to compute, e.g. ``("dot_l_ce", "f_mtc")``; the result holds only
        those (the others raise ``AttributeError``). ``None``: every one of
        ``MtcResult.FIELDS``, or the keys of a dict ``out``.
    errors : {"raise", "nan"}, default "raise"
        ``"raise"``: an invalid state raises ``InvalidStateError``. ``"nan"``: an invalid
        state gets NaN outputs, branch 0 and the flag ``Flag.INVALID_INPUT``; every other
        state is evaluated as usual.
    jacobian : bool, default False
        Also return the exact derivatives ``d_dot_l_ce``, ``d_f_mtc``, ``d_f_see``,
        ``d_f_ce`` of shape ``(..., 4)`` with respect to ``JACOBIAN_WRT`` and the
        ``kinks`` bits (implicit differentiation of Eq. 16 in the core, one thread).
        Needs ``outputs=None``, ``errors="raise"``, ``out=None``.
    out : dict or tuple of numpy.ndarray, optional
        Arrays to write the outputs into, as a ufunc's ``out``: a dict by output name, or
        a tuple with one array (or ``None``: allocate) per requested output in the order
        of ``outputs`` (``MtcResult.FIELDS`` without it). Each must have the broadcast
        shape and exactly the output's dtype (float64; uint8 for ``branch`` and
        ``flags``), be writeable and C-contiguous, and share no memory with an input or
        another output. The core writes into them directly; the result refers to them.

    Returns
    -------
    MtcResult
        The requested outputs with the broadcast shape, or NumPy scalars
        (``np.float64``, ``np.uint8``) when every input is a scalar and ``out`` is not
        given.

    Raises
    ------
    InvalidStateError
        With ``errors="raise"``, the first state outside the model's domain (non-finite
        values, ``l_CE >= l_MTC``, ``q`` outside [q_0, 1], ...), its flat index and N-d
        index as attributes ``index`` and ``multi_index``.
    HillError
        Inputs that do not broadcast; masked or longdouble inputs; an unknown variant,
        output name or ``errors`` value; ``threads`` outside 1..1024; an unusable
        ``out`` array (the message names it and says why).
    TypeError
        ``params`` is not a ``Params``, an input is not real-valued, or ``out`` is
        neither a dict nor a tuple.

    See Also
    --------
    residual : The force balance for a given dl_CE/dt, for collocation solvers.
    equilibrium_l_ce : The static-equilibrium l_CE (the initial condition).

    Notes
    -----
    1-D float64 arrays of one length (and Python floats) go to the core without any
    conversion; other dtypes, layouts and broadcast shapes are converted chunk by chunk.
    The GIL is released while the core reads the inputs and writes the outputs in place,
    in NumPy's own buffers, without copying them: another Python thread that writes to
    one of those arrays during the call races with it (the results are then undefined).
    Share arrays between threads only for reading, or give each thread its own ``out``.
    On an error, the ``out`` arrays may hold the outputs of some states.

    Examples
    --------
    >>> import numpy as np, hill
    >>> p = hill.Params.flexor_2014()
    >>> out = hill.evaluate(p, np.linspace(0.08, 0.10, 5), 0.27, [[-0.5], [0.5]], 0.5)
    >>> out.f_mtc.shape, out.branch.dtype                 # inputs broadcast like NumPy
    ((2, 5), dtype('uint8'))
    >>> bool(np.all(out.f_mtc == out.f_see + out.f_sde))  # Eq. 1: F_MTC = F_SEE + F_SDE
    True

    At the static equilibrium with a resting MTC the CE does not move, and scalar inputs
    give NumPy scalars:

    >>> l_ce = hill.equilibrium_l_ce(p, 0.264, 0.5)
    >>> v = hill.evaluate(p, l_ce, 0.264, 0.0, 0.5).dot_l_ce
    >>> type(v).__name__, bool(abs(v) < 1e-12)
    ('float64', True)

    Writing into preallocated arrays, e.g. in a simulation loop:

    >>> f = np.empty(5)
    >>> res = hill.evaluate(p, np.linspace(0.08, 0.10, 5), 0.27, 0.1, 0.5, out={"f_mtc": f})
    >>> res.f_mtc is f, res.outputs
    (True, ('f_mtc',))
    """
    if jacobian:
        if outputs is not None or errors != "raise" or out is not None:
            raise HillError(
                'evaluate(..., jacobian=True) computes every output: use outputs=None, errors="raise", out=None'
            )
        params = _check_params(params)
        shape, flat = _broadcast({"l_CE": l_ce, "l_MTC": l_mtc, "dot_l_MTC": dot_l_mtc, "q": q})
        return _evaluate_jacobian(params, shape, flat, variant)
    if out is None:
        result = _hill.evaluate(params, l_ce, l_mtc, dot_l_mtc, q, variant, threads, outputs, errors)
        if result is not None:
            return result
    inputs = {"l_CE": l_ce, "l_MTC": l_mtc, "dot_l_MTC": dot_l_mtc, "q": q}
    return _evaluate_general(params, inputs, variant, threads, outputs, errors, out)


def _evaluate_jacobian(
    params: Params, shape: tuple[int, ...], flat: Sequence[FloatArray], variant: Variant
) -> MtcResult:
    """evaluate(..., jacobian=True): values and the rows of 4 partials, reshaped."""
    l_ce, l_mtc, dot_l_mtc, q = flat
    try:
        out = _hill.evaluate_jacobian_flat(params, l_ce, l_mtc, dot_l_mtc, q, variant)
    except InvalidStateError as err:
        raise _located(err, shape) from err
    values = {name: _shaped(a, shape) for name, a in zip(_FIELDS, out[:9], strict=True)}
    rows = {name: a.reshape((*shape, 4)) for name, a in zip(MtcResult.JACOBIAN_FIELDS, out[9:13], strict=False)}
    return MtcResult(variant, shape, **values, **rows, kinks=_shaped(out[13], shape))


def _evaluate_general(
    params: Params,
    inputs: Mapping[str, ArrayLike],
    variant: Variant,
    threads: int | None,
    outputs: str | Sequence[str] | None,
    errors: str,
    out: OutArrays | None,
) -> MtcResult:
    """evaluate for inputs the fast path does not take, or with out=: chunk by chunk.

    The core writes each chunk straight into (flat views of) the output arrays.
    """
    _check_params(params)
    arrays = {name: _as_real(name, v) for name, v in inputs.items()}
    shape = _broadcast_shape(arrays)
    names = _requested(outputs, out)
    if out is None:
        buffers = {n: np.empty(shape, dtype=_DTYPES[n]) for n in names}
    else:
        buffers = _out_buffers(out, names, shape, arrays)
    flat = {n: b.reshape(-1) for n, b in buffers.items()}
    try:
        # 1-D float64 inputs of one length and Python floats: one call, no chunks.
        l_ce, l_mtc, dot_l_mtc, q = inputs.values()
        done = _hill.evaluate(params, l_ce, l_mtc, dot_l_mtc, q, variant, threads, names, errors, flat) is not None
    except InvalidStateError as err:
        raise _located(err, shape) from err
    if not done:
        _evaluate_chunks(params, arrays, shape, variant, threads, names, errors, flat)
    if out is None:
        return MtcResult(variant, shape, **{k: _shaped(v, shape) for k, v in buffers.items()})
    return MtcResult(variant, shape, **buffers)


def _evaluate_chunks(
    params: Params,
    arrays: Mapping[str, NDArray[Any]],
    shape: tuple[int, ...],
    variant: str,
    threads: int | None,
    names: tuple[str, ...],
    errors: str,
    flat: Mapping[str, NDArray[Any]],
) -> None:
    """Evaluate broadcast inputs chunk by chunk into the flat output views ``flat``."""
    views = [np.broadcast_to(a, shape) for a in arrays.values()]
    n = int(np.prod(shape, dtype=np.int64))
    for start in range(0, max(n, 1), _CHUNK):
        stop = min(start + _CHUNK, n)
        a, b, c, d = (_flat_chunk(v, start, stop) for v in views)
        part = {k: f[start:stop] for k, f in flat.items()}
        try:
            _hill.evaluate(params, a, b, c, d, variant, threads, names, errors, part)
        except InvalidStateError as err:
            raise _located(err, shape, start) from err


def _flat_chunk(view: NDArray[Any], start: int, stop: int) -> FloatArray:
    """Return flat states start:stop of a broadcast view as a contiguous float64 array."""
    if view.flags.c_contiguous and view.dtype == np.float64:
        return view.reshape(-1)[start:stop]
    return np.ascontiguousarray(view.flat[start:stop], dtype=np.float64)


@overload
def residual(
    params: Params,
    l_ce: ArrayLike,
    dot_l_ce: ArrayLike,
    l_mtc: ArrayLike,
    dot_l_mtc: ArrayLike,
    q: ArrayLike,
    *,
    variant: Variant = ...,
    jacobian: Literal[False] = ...,
) -> FloatArray: ...
@overload
def residual(
    params: Params,
    l_ce: ArrayLike,
    dot_l_ce: ArrayLike,
    l_mtc: ArrayLike,
    dot_l_mtc: ArrayLike,
    q: ArrayLike,
    *,
    variant: Variant = ...,
    jacobian: Literal[True],
) -> tuple[FloatArray, FloatArray]: ...
@renamed_keywords(model="variant")
def residual(
    params: Params,
    l_ce: ArrayLike,
    dot_l_ce: ArrayLike,
    l_mtc: ArrayLike,
    dot_l_mtc: ArrayLike,
    q: ArrayLike,
    *,
    variant: Variant = "haeufle2014",
    jacobian: bool = False,
) -> FloatArray | tuple[FloatArray, FloatArray]:
    """Return the force-balance residual R = F_SEE + F_SDE - F_CE - F_PEE (N).

    The implicit form of the contraction dynamics (Eq. 1) for collocation solvers that
    treat dl_CE/dt as a variable: R = 0 exactly at the ``dot_l_ce`` that ``evaluate``
    returns. F_CE is on the eccentric hyperbola for ``dot_l_ce > 0`` in
    ``"haeufle2014"``, on the concentric one otherwise.

    Parameters
    ----------
    params : Params
        The muscle.
    l_ce : array_like
        CE length (m).
    dot_l_ce : array_like
        CE velocity (m/s), the free variable.
    l_mtc : array_like
        MTC length (m).
    dot_l_mtc : array_like
        MTC velocity (m/s).
    q : array_like
        Activity, in [q_0, 1].
    variant : {"haeufle2014", "previous"}, default "haeufle2014"
        The model variant (``model=`` is its deprecated name).
    jacobian : bool, default False
        Also return the gradient with respect to ``(l_ce, dot_l_ce, l_mtc, dot_l_mtc,
        q)`` (``RESIDUAL_WRT``).

    Returns
    -------
    R : numpy.ndarray
        The residual (N) with the broadcast shape (a NumPy scalar for scalar inputs).
    gradient : numpy.ndarray
        With ``jacobian=True`` only: shape ``(..., 5)``.

    Raises
    ------
    InvalidStateError
        An invalid state (as in ``evaluate``; also a non-finite ``dot_l_ce``, or one on the
        hyperbola's pole), with its index.
    HillError
        Inputs that do not broadcast, or an unknown variant.

    See Also
    --------
    evaluate : The dl_CE/dt at which the residual vanishes.

    Notes
    -----
    Inputs that are already flat C-contiguous float64 are read in place with the GIL
    released, as in ``evaluate``: another thread writing them during the call races with it.

    Examples
    --------
    >>> import numpy as np, hill
    >>> p = hill.Params.flexor_2014()
    >>> v = hill.evaluate(p, 0.09, 0.27, [-0.2, 0.2], 0.5).dot_l_ce
    >>> r = hill.residual(p, 0.09, v, 0.27, [-0.2, 0.2], 0.5)
    >>> bool(np.all(np.abs(r) < 1e-9 * p.F_max))       # Eq. 1 holds at evaluate's root
    True
    >>> r, grad = hill.residual(p, 0.09, v, 0.27, [-0.2, 0.2], 0.5, jacobian=True)
    >>> grad.shape
    (2, 5)
    """
    params = _check_params(params)
    shape, flat = _broadcast({"l_CE": l_ce, "dot_l_CE": dot_l_ce, "l_MTC": l_mtc, "dot_l_MTC": dot_l_mtc, "q": q})
    try:
        l_ce_, v_, l_mtc_, dot_l_mtc_, q_ = flat
        value, gradient, _branch, _kinks = _hill.residual_flat(params, l_ce_, v_, l_mtc_, dot_l_mtc_, q_, variant)
    except InvalidStateError as err:
        raise _located(err, shape) from err
    if jacobian:
        return _shaped(value, shape), gradient.reshape((*shape, 5))
    return _shaped(value, shape)  # type: ignore[no-any-return]


def equilibrium_l_ce(params: Params, l_mtc: ArrayLike, q: ArrayLike) -> FloatArray:
    """Return the static-equilibrium CE length l_CE (m) (paper, section 2.6 step 1).

    Solves ``q F_isom(l_CE) F_max + F_PEE(l_CE) = F_SEE(l_MTC - l_CE)`` for
    ``0 < l_CE < l_MTC`` at every broadcast ``(l_mtc, q)``: the initial condition of a
    simulation that starts at rest.

    Parameters
    ----------
    params : Params
        The muscle.
    l_mtc : array_like
        MTC length (m).
    q : array_like
        Activity, in [q_0, 1].

    Returns
    -------
    numpy.ndarray
        The CE length l_CE (m) with the broadcast shape (a NumPy scalar for scalar
        inputs).

    Raises
    ------
    InvalidStateError
        An invalid input or no equilibrium (a slack tendon, ``l_MTC <= l_SEE0``), with
        its index.
    HillError
        Inputs that do not broadcast.

    Notes
    -----
    Inputs that are already flat C-contiguous float64 are read in place with the GIL
    released, as in ``evaluate``: another thread writing them during the call races with it.

    Examples
    --------
    >>> import hill
    >>> p = hill.Params.flexor_2014()
    >>> l_ce = hill.equilibrium_l_ce(p, [0.26, 0.27], 0.5)
    >>> out = hill.evaluate(p, l_ce, [0.26, 0.27], 0.0, 0.5)
    >>> bool(abs(out.dot_l_ce).max() < 1e-12)            # the CE is at rest there
    True
    """
    params = _check_params(params)
    shape, (l_mtc_, q_) = _broadcast({"l_MTC": l_mtc, "q": q})
    try:
        out = _hill.equilibrium_l_ce_flat(params, l_mtc_, q_)
    except InvalidStateError as err:
        raise _located(err, shape) from err
    return _shaped(out, shape)  # type: ignore[no-any-return]
