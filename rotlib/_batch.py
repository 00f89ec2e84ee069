"""Dispatch by batch size: the single-rotation path, the array path and the blockwise path.

Every rotlib function with a fast path has two kernels in ``rotlib._kernels``:
a Python-float form for one rotation and an array form for a batch. This
module chooses between them, and between one call and a call per block:

- at most :data:`SMALL` rotations: the Python-float kernel, row by row
  (a NumPy call costs about a microsecond even on four numbers, and an array
  kernel makes dozens of them; a handful of rows is cheaper in floats);
- up to :data:`BLOCK` rotations: one call of the array kernel;
- more: the array kernel block by block, so that its temporaries stay in
  cache and peak memory stays near the size of the output.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any, cast

import numpy as np
from numpy.typing import NDArray

from . import _numerics

F64 = NDArray[np.float64]

SMALL = 4
"""Batches of at most this many rotations take the Python-float kernels."""

BLOCK = 2048
"""Rotations per block of the blockwise path (see :func:`blockwise`)."""

MATRIX_BLOCK = 8192
"""Block for kernels that write matrices: nine floats out per rotation outweigh their
temporaries, so blocks four times as long stay within 1.3x the output in memory and
spend less time in per-call overhead."""


_CHECK: dict[str, Any] = {"check": True}
"""The keyword that makes a kernel test its own input range (see :func:`dispatch_checked`); read only.
A plain dict: ``**`` of a mappingproxy costs ~0.2 µs more per kernel call."""


def rows(a: F64, t: int, batch: tuple[int, ...]) -> list[list[float]]:
    """The rows of a validated array as Python floats, broadcast to ``batch``."""
    tail = a.shape[a.ndim - t :]
    b = a if a.shape[: a.ndim - t] == batch else np.broadcast_to(a, batch + tail)
    b = b.reshape((-1, math.prod(tail)))
    out: list[list[float]] = b.tolist()
    return out


def small(
    kernel: Callable[..., Any],
    arrays: Sequence[F64],
    tails: Sequence[int],
    batch: tuple[int, ...],
    out_tails: tuple[int, ...] | list[tuple[int, ...]],
    kw: dict[str, Any] | None = None,
) -> Any:
    """Apply a Python-float kernel row by row to a batch of at most :data:`SMALL` rotations."""
    cols: list[list[Any]] = [rows(a, t, batch) for a, t in zip(arrays, tails, strict=True)]
    # an input without trailing dimensions (an angle, t) reaches the kernel as a float
    cols = [[r[0] for r in c] if t == 0 else c for c, t in zip(cols, tails, strict=True)]
    rows_in = zip(*cols, strict=True)
    results = [kernel(*r, **kw) for r in rows_in] if kw else [kernel(*r) for r in rows_in]
    if isinstance(out_tails, list):
        return tuple(
            np.array([res[i] for res in results], dtype=np.float64).reshape(batch + tail)
            for i, tail in enumerate(out_tails)
        )
    return np.array(results, dtype=np.float64).reshape(batch + out_tails)


def blockwise(
    kernel: Callable[..., Any],
    arrays: Sequence[F64],
    tails: Sequence[int],
    batch: tuple[int, ...],
    out_tails: tuple[int, ...] | list[tuple[int, ...]],
    block: int | None = None,
    out_dtypes: list[type] | None = None,
    kw: dict[str, Any] | None = None,
) -> Any:
    """Apply an array kernel to a large batch block by block, so temporaries stay in cache.

    The kernel is vectorized NumPy over its block; the Python loop runs over
    blocks of :data:`BLOCK` rotations, not over rotations. ``kernel(*blocks,
    out=...)`` writes its result(s) into the output block given by ``out``
    (one array, or a tuple when ``out_tails`` is a list).
    """
    size = BLOCK if block is None else block
    n = math.prod(batch)
    flat = [
        np.broadcast_to(a, batch + a.shape[a.ndim - t :]).reshape((n,) + a.shape[a.ndim - t :])
        for a, t in zip(arrays, tails, strict=True)
    ]
    multi = isinstance(out_tails, list)
    tails_out = out_tails if isinstance(out_tails, list) else [out_tails]
    types = out_dtypes or [np.float64] * len(tails_out)
    outs: list[NDArray[Any]] = [
        np.empty((n,) + tail, dtype=dt) for tail, dt in zip(tails_out, types, strict=True)
    ]
    for s in range(0, n, size):
        o = tuple(x[s : s + size] for x in outs)
        kernel(*(f[s : s + size] for f in flat), out=o if multi else o[0], **(kw or {}))
    shaped = [o.reshape(batch + o.shape[1:]) for o in outs]
    return tuple(shaped) if multi else shaped[0]


def dispatch(
    one: Callable[..., Any],
    many: Callable[..., Any],
    arrays: Sequence[F64],
    tails: Sequence[int],
    out_tails: tuple[int, ...],
    batch: tuple[int, ...] | None = None,
    block: int | None = None,
) -> F64:
    """Run the single-rotation kernel ``one`` or the array kernel ``many`` on validated inputs.

    ``one(*rows)`` takes each input's row as a list of floats (a float for an
    input without trailing dimensions) and returns a list of floats (a tuple
    of them for several outputs); ``many(*arrays, out=None)`` returns arrays,
    written into ``out`` when it is given.
    """
    return cast(F64, _dispatch(one, many, arrays, tails, out_tails, batch, block=block))


def _dispatch(
    one: Callable[..., Any],
    many: Callable[..., Any],
    arrays: Sequence[F64],
    tails: Sequence[int],
    out_tails: tuple[int, ...] | list[tuple[int, ...]],
    batch: tuple[int, ...] | None = None,
    out_dtypes: list[type] | None = None,
    block: int | None = None,
    kw: dict[str, Any] | None = None,
) -> Any:
    if batch is None:
        if len(arrays) == 1:  # the common case, without NumPy's broadcast machinery
            batch = arrays[0].shape[: arrays[0].ndim - tails[0]]
        else:
            heads = (a.shape[: a.ndim - t] for a, t in zip(arrays, tails, strict=True))
            batch = _numerics.batch_shape(*heads)
    n = math.prod(batch)
    if 0 < n <= SMALL:
        return small(one, arrays, tails, batch, out_tails, kw)
    if block is None:
        # one float out per rotation (an angle): smaller blocks keep the temporaries below the output
        block = BLOCK // 2 if not isinstance(out_tails, list) and math.prod(out_tails) <= 1 else BLOCK
    if n <= max(block, BLOCK):
        return many(*arrays, **kw) if kw else many(*arrays)
    return blockwise(many, arrays, tails, batch, out_tails, block, out_dtypes, kw)


def dispatch_checked(
    one: Callable[..., Any],
    many: Callable[..., Any],
    arrays: Sequence[F64],
    tails: Sequence[int],
    out_tails: tuple[int, ...],
    validate: Callable[[Sequence[F64]], Sequence[F64]],
    batch: tuple[int, ...] | None = None,
    block: int | None = None,
) -> F64:
    """:func:`dispatch` on inputs not yet validated in full, for kernels that test their own range.

    ``one`` and ``many`` take ``check=True``: they then raise
    :class:`rotlib._numerics.OutOfRange` when the norms they compute anyway
    leave the range they take as they are (which also proves the inputs
    finite), sparing a separate validation pass. Only then does ``validate``
    run on ``arrays`` (raising the named error, or returning arrays the plain
    kernels handle, e.g. rescaled), and the kernels run again without the check.
    """
    try:
        return cast(F64, _dispatch(one, many, arrays, tails, out_tails, batch, block=block, kw=_CHECK))
    except _numerics.OutOfRange:
        return dispatch(one, many, validate(arrays), tails, out_tails, batch, block)



def dispatch_pair(
    one: Callable[..., Any],
    many: Callable[..., Any],
    arrays: Sequence[F64],
    tails: Sequence[int],
    out_tails: list[tuple[int, ...]],
    batch: tuple[int, ...] | None = None,
    out_dtypes: list[type] | None = None,
) -> tuple[F64, F64]:
    """:func:`dispatch` for kernels with two outputs (of the given dtypes, float64 by default)."""
    return cast("tuple[F64, F64]", _dispatch(one, many, arrays, tails, out_tails, batch, out_dtypes))


def arrays_pair(
    many: Callable[..., Any],
    arrays: Sequence[F64],
    tails: Sequence[int],
    out_tails: list[tuple[int, ...]],
) -> tuple[F64, F64]:
    """An array kernel with two outputs and no single-rotation form: one call, or blockwise."""
    batch = _numerics.batch_shape(*(a.shape[: a.ndim - t] for a, t in zip(arrays, tails, strict=True)))
    if math.prod(batch) <= BLOCK:
        return cast("tuple[F64, F64]", many(*arrays))
    return cast("tuple[F64, F64]", blockwise(many, arrays, tails, batch, out_tails))
