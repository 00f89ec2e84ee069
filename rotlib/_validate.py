"""The error contract and the one tolerance rule (see ``book/conventions.md``).

Every public function turns its inputs into float64 arrays here, and every
error names the argument and what is wrong with it (a :class:`ValueError`).
The checks are single cheap passes over the data: one conversion, one shape
check, one finiteness reduction.

What counts as a rotation (:func:`rotation_tolerance`): a matrix ``R`` whose
six column dot products are within ``atol`` of those of the identity,
``max |R^T R - I| <= atol``, and whose determinant is positive; by default
``atol = max(1e-9, 8 eps)``, with ``eps`` the machine epsilon of the input's
floating type (float64 for integers, lists and everything else): 1e-9 for
float64, 9.5e-7 for float32, 7.8e-3 for float16. ``is_rotation_matrix``,
``check_rotation_matrix`` and every conversion apply this same rule.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _numerics

F64 = NDArray[np.float64]


def _describe(tail: tuple[int, ...]) -> str:
    return "(" + ", ".join(["..."] + [str(n) for n in tail]) + ")"


def as_array(x: ArrayLike, name: str, tail: tuple[int, ...] = (), finite: bool = True) -> F64:
    """Return ``x`` as a float64 array whose trailing dimensions are ``tail``.

    Raises :class:`ValueError` naming ``name`` if ``x`` is ragged, not real
    numeric, too large for float64, has the wrong trailing shape, or contains
    NaN or infinity. The input is never modified; the result may share memory
    with it, so callers must not write into it. ``finite=False`` leaves the
    finiteness test to the caller (:func:`require_finite`), for a caller
    whose own pass over the data proves it.
    """
    if isinstance(x, np.ndarray):
        arr = x
    else:
        try:
            arr = np.asarray(x)
        except (ValueError, TypeError) as exc:
            raise ValueError(
                f"{name} must be a (nested) list or array of real numbers of a regular "
                f"shape, got {type(x).__name__} that NumPy cannot convert ({exc})"
            ) from None
    kind = arr.dtype.kind
    if kind != "f" or arr.dtype != np.float64:
        if kind == "c":
            raise ValueError(f"{name} must be real, got a complex array")
        if kind not in "biufO":  # strings, dates, structured data: not numbers
            raise ValueError(f"{name} must be an array of real numbers, got dtype {arr.dtype}")
        try:
            arr = arr.astype(np.float64)
        except OverflowError:
            raise ValueError(f"{name} contains a number too large for float64") from None
        except (TypeError, ValueError):
            raise ValueError(
                f"{name} must be an array of real numbers, got dtype {arr.dtype}"
            ) from None
    if tail:
        n = len(tail)
        if arr.ndim < n or arr.shape[arr.ndim - n :] != tail:
            raise ValueError(f"{name} must have shape {_describe(tail)}, got shape {arr.shape}")
    return require_finite(arr, name) if finite else arr


def require_finite(arr: F64, name: str) -> F64:
    """Raise unless every entry of the float64 array ``arr`` is finite; return it."""
    if arr.size < 4096:
        ok = np.count_nonzero(np.isfinite(arr)) == arr.size
    else:
        # One reduction: a finite sum proves every entry finite. A non-finite sum
        # means a NaN or inf entry, or an overflowing sum; the exact test decides.
        with np.errstate(over="ignore", invalid="ignore"):
            ok = math.isfinite(arr.sum()) or bool(np.isfinite(arr).all())
    if not ok:
        raise ValueError(f"{name} contains non-finite values (NaN or inf)")
    return arr


_NORM_LIMIT = 0.5e308  # a 3-vector whose entries are all below this has a finite norm


def finite_norms(v: F64, name: str) -> F64:
    """Raise unless every vector's Euclidean norm is finite in float64 (it can overflow)."""
    if v.size and np.abs(v).max() > _NORM_LIMIT and not np.isfinite(_numerics.norm(v)).all():
        raise ValueError(f"{name} has a vector whose length overflows float64 (above 1.8e308)")
    return v


# The full validations for rotlib._batch.dispatch_checked, run only when a kernel's range test fails.


def rotvecs(arrays: Sequence[F64]) -> list[F64]:
    """``[rotvec]``: finite entries and finite lengths."""
    return [finite_norms(require_finite(arrays[0], "rotvec"), "rotvec")]


def moderate_quaternions(arrays: Sequence[F64]) -> list[F64]:
    """``[q]``: :func:`moderate_quaternion` (a named error, or tiny and huge rows rescaled)."""
    return [moderate_quaternion(arrays[0], "q")]


def quaternions_and_vectors(arrays: Sequence[F64]) -> list[F64]:
    """``[q, v]``: :func:`nonzero_quaternion` for ``q``; ``v`` was validated in full already."""
    return [nonzero_quaternion(arrays[0]), arrays[1]]


def finite_norm_floats(v: list[float], name: str) -> list[float]:
    """:func:`finite_norms` for one vector of floats."""
    if not math.isfinite(math.hypot(*v)):
        raise ValueError(f"{name} has a vector whose length overflows float64 (above 1.8e308)")
    return v


def as_flag(value: object, name: str) -> bool:
    """A boolean argument: ``True``/``False`` (or NumPy bools), anything else raises."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise ValueError(f"{name} must be True or False, got {value!r}")


def as_choice(value: object, name: str, choices: tuple[str, ...]) -> str:
    """A string argument from a fixed set."""
    if isinstance(value, str) and value in choices:
        return value
    listed = " or ".join(repr(c) for c in choices)
    raise ValueError(f"{name} must be {listed}, got {value!r}")


def as_tolerance(atol: object, name: str = "atol") -> float:
    """A tolerance: a finite real number >= 0."""
    if isinstance(atol, (bool, np.bool_)) or not isinstance(atol, (numbers.Real, np.floating, np.integer)):
        raise ValueError(f"{name} must be a real number >= 0, got {atol!r}")
    tol = float(atol)
    if not math.isfinite(tol) or tol < 0:
        raise ValueError(f"{name} must be a finite number >= 0, got {atol!r}")
    return tol


def rotation_tolerance(x: object) -> float:
    """The default tolerance for accepting ``x`` as a rotation matrix (the one rule).

    ``max(1e-9, 8 eps)``, ``eps`` the machine epsilon of ``x``'s floating dtype
    (float64 for anything that is not a float array): 1e-9 for float64, about
    9.5e-7 for float32 (rounding a rotation to float32 alone costs ~1e-7) and
    7.8e-3 for float16.
    """
    dtype = getattr(x, "dtype", None)
    if dtype is not None and dtype.kind == "f" and dtype.itemsize < 8:
        return max(1e-9, 8.0 * float(np.finfo(dtype).eps))
    return 1e-9


def rotation_problem(R: F64, atol: float) -> str | None:
    """Describe why ``R`` (float64, (..., 3, 3)) is not a batch of rotations, or None."""
    if R.size == 0:
        return None
    with np.errstate(over="ignore", invalid="ignore"):
        return _rotation_problem(R, atol)


def _rotation_problem(R: F64, atol: float) -> str | None:
    err, det = _numerics.orthogonality_and_det(R)
    bad = ~(err <= atol)
    if bad.any():
        i = int(np.argmax(bad.ravel()))
        worst = float(err.max())
        idx = tuple(int(j) for j in np.unravel_index(i, err.shape)) if err.ndim else ()
        where = f" at index {idx}" if idx else ""
        return (
            f"is not orthogonal: |R^T R - I| = {float(err.ravel()[i]):.3g}{where} "
            f"(worst {worst:.3g}) exceeds the tolerance {atol:.3g}"
        )
    if not (det > 0).all():
        neg = np.argwhere(~(det > 0))
        where = f" at index {tuple(int(j) for j in neg[0])}" if det.ndim else ""
        return f"has determinant -1{where}: a reflection, not a rotation"
    return None


def is_rotation(R: F64, atol: float) -> NDArray[np.bool_]:
    """The rule itself, per matrix: orthogonality error <= atol and positive determinant."""
    with np.errstate(over="ignore", invalid="ignore"):
        err, det = _numerics.orthogonality_and_det(R)
        return (err <= atol) & (det > 0)


BLOCK_CHECK = 4096


def check_rotations(arr: F64, name: str, tol: float) -> F64:
    """Raise unless the float64 (..., 3, 3) array ``arr`` holds rotations; return it.

    ``arr`` need not have been tested for finiteness: a NaN or infinite entry
    fails the rotation test, and before the error is worded, the finiteness
    test runs, so such input gets :func:`require_finite`'s message.
    """
    if arr.size <= 36:  # a few matrices: the same test in Python floats is cheaper
        if all(_numerics.is_rotation_floats(r, tol) for r in arr.reshape(-1, 9).tolist()):
            return arr
    elif arr.size > 9 * BLOCK_CHECK:
        # Large batches: a cheap pass block by block (in cache); the full
        # diagnosis below runs only to word the error.
        flat = arr.reshape(-1, 3, 3)
        if all(
            is_rotation(b, tol).all()
            for b in (flat[s : s + BLOCK_CHECK] for s in range(0, flat.shape[0], BLOCK_CHECK))
        ):
            return arr
    problem = rotation_problem(arr, tol)
    if problem is not None:
        require_finite(arr, name)
        raise ValueError(f"{name} {problem}")
    return arr


def as_rotation_matrix(R: ArrayLike, name: str = "R", atol: float | None = None) -> F64:
    """Validate a (batch of) rotation matrices under the tolerance rule; return float64."""
    arr = as_array(R, name, (3, 3), finite=False)  # the rotation test proves finiteness
    tol = rotation_tolerance(R if isinstance(R, np.ndarray) else None) if atol is None else atol
    return check_rotations(arr, name, tol)


def _zero_quaternion(name: str) -> ValueError:
    return ValueError(f"{name} contains a zero quaternion, which represents no rotation")


def as_quaternion(q: ArrayLike, name: str = "q") -> F64:
    """Validate quaternions (..., 4) (not normalized)."""
    return as_array(q, name, (4,))


def unit_quaternion(arr: F64, name: str = "q") -> F64:
    """Normalize validated float64 quaternions at any scale; a zero one raises."""
    u, n = _numerics.unit_rows(arr)
    if not (n > 0).all():
        raise _zero_quaternion(name)
    return u


def nonzero_quaternion(q: ArrayLike, name: str = "q") -> F64:
    """Validate quaternions (..., 4) of any scale, none of them zero; no copy is made.

    The kernels normalize block by block (so no full-size normalized copy is built).
    """
    arr = as_array(q, name, (4,), finite=False)
    if arr.size:
        lo, hi = _numerics.sq_norm_range(arr)
        if lo > 0 and hi < math.inf:  # finite squared norms: finite entries (NaN fails too)
            return arr
        require_finite(arr, name)
        # a zero squared norm: a zero quaternion, or a subnormal one (whose squares underflow)
        if not arr.any(axis=-1).all():
            raise _zero_quaternion(name)
        return arr
    return require_finite(arr, name)


def unit_quaternion_floats(q: list[float], name: str = "q") -> list[float]:
    """:func:`unit_quaternion` for four Python floats."""
    u = _numerics.unit_floats(q)
    if u is None:
        raise _zero_quaternion(name)
    return u


def broadcast_batch(*args: tuple[str, F64, int]) -> tuple[int, ...]:
    """The common batch shape of ``(name, array, trailing ndim)`` triples, or a named error."""
    shapes = [a.shape[: a.ndim - t] for _, a, t in args]
    if all(s == shapes[0] for s in shapes):  # the common case, without NumPy's broadcast machinery
        return shapes[0]
    try:
        return np.broadcast_shapes(*shapes)
    except ValueError:
        described = ", ".join(f"{n} with batch shape {s}" for (n, _, _), s in zip(args, shapes, strict=True))
        raise ValueError(f"batch shapes do not broadcast: {described}") from None


def as_size(size: Any, name: str = "size") -> tuple[int, ...]:
    """A batch size: None (a single item), a non-negative int, or a tuple of them."""
    if size is None:
        return ()
    items = size if isinstance(size, (tuple, list)) else (size,)
    out = []
    for s in items:
        if isinstance(s, (bool, np.bool_)) or not isinstance(s, (numbers.Integral, np.integer)) or s < 0:
            raise ValueError(f"{name} must be None, a non-negative int or a tuple of them, got {size!r}")
        out.append(int(s))
    return tuple(out)


def as_rng(rng: Any, name: str = "rng") -> np.random.Generator:
    """A random generator from None, a non-negative int seed or a Generator."""
    if isinstance(rng, np.random.Generator):
        return rng
    if rng is None:
        return np.random.default_rng()
    integral = isinstance(rng, (numbers.Integral, np.integer)) and not isinstance(rng, (bool, np.bool_))
    if integral and int(rng) >= 0:
        return np.random.default_rng(int(rng))
    raise ValueError(f"{name} must be None, a non-negative int seed or a numpy.random.Generator, got {rng!r}")


# ---------------------------------------------------------------------------
# The single-rotation fast path: one rotation as Python floats
# ---------------------------------------------------------------------------


def floats(x: object, n: int) -> list[float] | None:
    """``x`` as ``n`` finite Python floats when it is one flat vector of them, else None.

    Accepts a list or tuple of ``n`` real numbers or a float64 array of shape
    ``(n,)``; anything else (batches, other dtypes, non-finite values) returns
    None and takes the full validation, which raises with the usual messages.
    """
    if isinstance(x, np.ndarray):
        if x.shape != (n,) or x.dtype != np.float64:
            return None
        vals: list[float] = x.tolist()
    elif isinstance(x, (list, tuple)) and len(x) == n:
        try:
            vals = [float(v) for v in x if isinstance(v, (float, int))]
        except OverflowError:
            return None
        if len(vals) != n:
            return None
    else:
        return None
    if not math.isfinite(sum(vals)) and not all(math.isfinite(v) for v in vals):
        return None
    return vals


def floats33(x: object) -> list[float] | None:
    """Nine row-major floats of one 3 x 3 matrix given as nested lists or a (3, 3) array."""
    if isinstance(x, np.ndarray):
        if x.shape != (3, 3) or x.dtype != np.float64:
            return None
        vals: list[float] = x.ravel().tolist()
    elif isinstance(x, (list, tuple)) and len(x) == 3:
        vals = []
        for row in x:
            r = floats(row, 3)
            if r is None:
                return None
            vals += r
    else:
        return None
    if not all(math.isfinite(v) for v in vals):
        return None
    return vals


def rotation_floats(x: object) -> list[float] | None:
    """Nine floats of one matrix that passes the rotation rule (float64 tolerance), else None."""
    r = floats33(x)
    if r is not None and _numerics.is_rotation_floats(r, 1e-9):
        return r
    return None


_Q_LO, _Q_HI = _numerics.Q_LO, _numerics.Q_HI


def moderate_quaternion(q: F64, name: str = "q") -> F64:
    """Non-zero finite quaternions whose squared norms neither underflow nor overflow.

    ``q`` need not have been tested for finiteness (``as_array(..., finite=False)``):
    squared norms in range prove it, and outside that range this raises on
    NaN or infinity as :func:`as_array` does. Rows outside that range are rescaled
    exactly by a power of two (the rotation is unchanged); a zero quaternion raises.
    """
    if q.size == 0:
        return require_finite(q, name)
    lo, hi = _numerics.sq_norm_range(q)
    if lo >= _Q_LO and hi <= _Q_HI:
        return q  # NaN and inf fail these comparisons: in range means finite too
    require_finite(q, name)
    n2 = _numerics.sq_norm(q)
    u, n = _numerics.unit_rows(q)
    if not (n > 0).all():
        raise _zero_quaternion(name)
    bad = ~((n2 >= _Q_LO) & (n2 <= _Q_HI))
    return np.where(bad[..., None], u, q)


def moderate_quaternion_floats(q: list[float], name: str = "q") -> list[float]:
    """:func:`moderate_quaternion` for four floats."""
    n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]
    if _Q_LO <= n2 <= _Q_HI:
        return q
    return unit_quaternion_floats(q, name)


def matrix(vals: list[float]) -> F64:
    """A (3, 3) float64 array from nine row-major floats."""
    return np.array(vals, dtype=np.float64).reshape(3, 3)


def axis_angle(axis: ArrayLike, angle: ArrayLike) -> tuple[F64, F64, tuple[int, ...]]:
    """Validate (axis, angle): axes of any scale, float64 angles and their common batch shape.

    A zero axis is accepted only with a zero angle (the identity). No copy is
    made: the kernels normalize the axes block by block.
    """
    k = as_array(axis, "axis", (3,), finite=False)
    theta = as_array(angle, "angle", finite=False)
    batch = broadcast_batch(("axis", k, 1), ("angle", theta, 0))
    if k.size <= 12 and theta.size <= 4:  # a few rows: the same tests in Python floats
        kl, tl = k.reshape(-1, 3).tolist(), theta.ravel().tolist()
        if not all(math.isfinite(x) for row in kl for x in row):
            require_finite(k, "axis")
        if not all(math.isfinite(x) for x in tl):
            require_finite(theta, "angle")
        if all(any(row) for row in kl) or not any(tl):
            return k, theta, batch
    require_finite(k, "axis")
    require_finite(theta, "angle")
    if k.size:
        if not _numerics.sq_norm_range(k)[0] > 0:
            zero = ~k.any(axis=-1)  # exact zeros (n2 also underflows for subnormal axes)
            if (np.broadcast_to(zero, batch) & (theta != 0)).any():
                raise ValueError("axis is a zero vector while angle is non-zero: no rotation axis")
    return k, theta, batch


def axis_angle_floats(k: list[float], theta: float) -> list[float]:
    """:func:`axis_angle` for one axis and angle."""
    if theta != 0.0 and not any(k):
        raise ValueError("axis is a zero vector while angle is non-zero: no rotation axis")
    return k


# ---------------------------------------------------------------------------
# Sets of rotations with weights (so3.mean, quaternion.mean, so3.align_vectors)
# ---------------------------------------------------------------------------


def set_size(arr: F64, name: str, tail: tuple[int, ...], what: str) -> int:
    """Number of items on the set axis of ``arr`` (the one before ``tail``).

    A set is ``(..., n, *tail)``: n rotation matrices, quaternions or vector
    pairs. Raises for an input without a set axis or an empty set.
    """
    if arr.ndim < len(tail) + 1:
        shape = "(..., n, " + ", ".join(str(t) for t in tail) + ")"
        raise ValueError(f"{name} must have shape {shape} (a set of n {what}), got shape {arr.shape}")
    n = int(arr.shape[-len(tail) - 1])
    if n == 0 or arr.size == 0:
        raise ValueError(f"{name} is empty (shape {arr.shape}): there is nothing to average or align")
    return n


def set_weights(weights: ArrayLike | None, n: int, batch: tuple[int, ...], ref: str) -> F64:
    """Weights ``(..., n)`` divided by their sum; ``1/n`` each when ``weights`` is None.

    Weights must be finite and non-negative with a positive sum in every set;
    ``ref`` names the argument whose items they weigh (for the messages).
    """
    if weights is None:
        return np.full(batch + (n,), 1.0 / n)
    w = as_array(weights, "weights")
    if w.ndim == 0 or w.shape[-1] != n:
        raise ValueError(
            f"weights must have shape (..., {n}), one weight per item of {ref} "
            f"({n} items), got shape {w.shape}"
        )
    try:
        out_batch = np.broadcast_shapes(w.shape[:-1], batch)
    except ValueError:
        raise ValueError(
            f"weights has shape {w.shape}, whose batch shape {w.shape[:-1]} does not "
            f"broadcast against the batch shape {batch} of {ref}"
        ) from None
    if (w < 0).any():
        idx = tuple(int(i) for i in np.unravel_index(int(np.argmin(w)), w.shape))
        where = idx if w.ndim > 1 else idx[0]
        raise ValueError(f"weights must be non-negative, got {float(w[idx])!r} at index {where}")
    total = w.sum(axis=-1, keepdims=True)
    if (total <= 0).any():
        raise ValueError("weights sum to zero: at least one weight of each set must be positive")
    return np.broadcast_to(w / total, out_batch + (n,))


def first_set(bad: NDArray[np.bool_]) -> str:
    """`` (set at batch index (i, ...))`` for the first True of a batch mask; "" for one set."""
    if bad.ndim == 0:
        return ""
    idx = tuple(int(i) for i in np.unravel_index(int(np.argmax(bad)), bad.shape))
    return f" (set at batch index {idx})"
