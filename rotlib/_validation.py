"""Input validation shared by every module (the error contract, CONVENTIONS §3).

Every public function turns its inputs into float64 arrays with
:func:`as_array`, which names the argument in every error it raises. The
checks are single cheap passes over the data: one conversion, one shape
check, one finiteness test.
"""

from __future__ import annotations

import math

import numpy as np

from . import _single

__all__ = [
    "as_array",
    "as_quaternion",
    "as_rotation_matrix",
    "blockwise",
    "norm",
    "rotation_atol",
    "rotation_input",
    "unit",
    "unit_quaternion",
]

def _describe(tail: tuple[int, ...]) -> str:
    return "(" + ", ".join(["..."] + [str(n) for n in tail]) + ")"


def as_array(x, name: str, tail: tuple[int, ...] = ()) -> np.ndarray:
    """Return ``x`` as a float64 array whose trailing dimensions are ``tail``.

    Raises :class:`ValueError` naming ``name`` if ``x`` is not real numeric,
    has the wrong trailing shape, or contains NaN or infinity. The input is
    never modified; the result may share memory with it, so callers must not
    write into it.
    """
    arr = np.asarray(x)
    if arr.dtype.kind not in "biuf":
        if arr.dtype.kind == "c":
            raise ValueError(f"{name} must be real, got a complex array")
        if arr.dtype.kind != "O":  # strings, dates, structured data: not numbers
            raise ValueError(f"{name} must be an array of real numbers, got dtype {arr.dtype}")
        try:
            arr = arr.astype(np.float64)
        except (TypeError, ValueError):
            raise ValueError(
                f"{name} must be an array of real numbers, got dtype {arr.dtype}"
            ) from None
    elif arr.dtype != np.float64:
        arr = arr.astype(np.float64)
    if tail:
        n = len(tail)
        if arr.ndim < n or arr.shape[arr.ndim - n :] != tail:
            raise ValueError(
                f"{name} must have shape {_describe(tail)}, got shape {arr.shape}"
            )
    # One reduction: a finite sum proves every entry finite. A non-finite sum
    # means a NaN or inf entry, or an overflowing sum; the exact test decides.
    if not math.isfinite(arr.sum()) and not np.isfinite(arr).all():
        raise ValueError(f"{name} contains non-finite values (NaN or inf)")
    return arr


def norm(v: np.ndarray) -> np.ndarray:
    """Euclidean norm over the last axis, without underflow for tiny vectors.

    The plain ``sqrt(sum(v**2))`` returns 0 for vectors below ~1e-154, whose
    squares underflow; those few are recomputed after scaling by their
    largest component. (Rotation vectors and quaternion parts this small
    are legitimate: exp and log must keep their direction.)
    """
    n = np.sqrt(np.einsum("...i,...i->...", v, v))
    tiny = n < 1e-150
    if tiny.any():
        scale = np.abs(v).max(axis=-1)
        ok = tiny & (scale > 0)
        if ok.any():
            s = np.where(ok, scale, 1.0)[..., None]
            scaled = np.sqrt(np.einsum("...i,...i->...", v / s, v / s)) * s[..., 0]
            n = np.where(ok, scaled, n)
    return n


def unit(v: np.ndarray, n: np.ndarray) -> np.ndarray:
    """``v / n`` for vectors with norms ``n > 0``, exact for tiny and subnormal ``v``.

    Subnormal numbers carry fewer significant bits, so tiny vectors are first
    scaled by a power of two (exactly) into the normal range.
    """
    out = v / n[..., None]
    tiny = n < 1e-150
    if tiny.any():
        vt = v[tiny]
        _, e = np.frexp(np.abs(vt).max(axis=-1))
        vs = np.ldexp(vt, -e[:, None])
        out[tiny] = vs / norm(vs)[:, None]
    return out


def rotation_atol(x) -> float:
    """Tolerance for accepting ``x`` as a rotation matrix.

    float64 input: 1e-6, loose enough for matrices that went through a few
    thousand products, tight enough to reject anything that is not a
    rotation. Lower-precision input (float32, float16) gets 50 ulps of its
    own type, since rounding a rotation to float32 alone costs ~1e-7.
    """
    dtype = getattr(x, "dtype", None)
    if dtype is not None and dtype.kind == "f" and dtype.itemsize < 8:
        return max(1e-6, 50 * float(np.finfo(dtype).eps))
    return 1e-6


def det3(R: np.ndarray) -> np.ndarray:
    """Determinant of (..., 3, 3) arrays by the triple product (no LAPACK call)."""
    a, b, c = R[..., 0, :], R[..., 1, :], R[..., 2, :]
    return (
        a[..., 0] * (b[..., 1] * c[..., 2] - b[..., 2] * c[..., 1])
        - a[..., 1] * (b[..., 0] * c[..., 2] - b[..., 2] * c[..., 0])
        + a[..., 2] * (b[..., 0] * c[..., 1] - b[..., 1] * c[..., 0])
    )


def max_orthogonality_error(R: np.ndarray) -> np.ndarray:
    """Max |R^T R - I| per matrix from the six column dot products (no matmul)."""
    c0, c1, c2 = R[..., :, 0], R[..., :, 1], R[..., :, 2]
    err = np.abs(np.einsum("...i,...i->...", c0, c0) - 1.0)
    for a, b in ((c1, c1), (c2, c2)):
        err = np.maximum(err, np.abs(np.einsum("...i,...i->...", a, b) - 1.0))
    for a, b in ((c0, c1), (c0, c2), (c1, c2)):
        err = np.maximum(err, np.abs(np.einsum("...i,...i->...", a, b)))
    return err


def rotation_problem(R: np.ndarray, atol: float) -> str | None:
    """Describe why ``R`` (float64, (..., 3, 3)) is not a batch of rotations, or None."""
    if R.size == 0:
        return None
    err = max_orthogonality_error(R)
    worst = float(err.max())
    if worst > atol:
        idx = tuple(int(i) for i in np.unravel_index(int(err.argmax()), err.shape)) if err.ndim else ()
        where = f" at index {idx}" if idx else ""
        return (
            f"is not orthogonal: max |R^T R - I| = {worst:.3g}{where} "
            f"exceeds the tolerance {atol:.3g}"
        )
    det = det3(R)
    if (det < 0).any():
        return "has determinant -1: a reflection, not a rotation"
    return None


def as_rotation_matrix(R, name: str = "R", atol: float | None = None) -> np.ndarray:
    """Validate a (batch of) rotation matrices and return it as float64."""
    arr = as_array(R, name, (3, 3))
    return _check_rotations(arr, name, rotation_atol(np.asarray(R)) if atol is None else atol)


def _check_rotations(arr: np.ndarray, name: str, tol: float) -> np.ndarray:
    """Raise unless the float64 (..., 3, 3) array ``arr`` holds rotations; return it."""
    if arr.size > 9 * BLOCK:
        # Large batches: a cheap pass block by block (in cache); the full
        # diagnosis below runs only to word the error.
        flat = arr.reshape(-1, 3, 3)
        if all(
            max_orthogonality_error(b).max() <= tol and not (det3(b) < 0).any()
            for b in (flat[s : s + BLOCK] for s in range(0, flat.shape[0], BLOCK))
        ):
            return arr
    problem = rotation_problem(arr, tol)
    if problem is not None:
        raise ValueError(f"{name} {problem}")
    return arr


def rotation_input(R, name: str = "R"):
    """Validate rotation matrices: ``(nine floats, None)`` for one matrix, else ``(None, array)``.

    A single matrix is checked in Python floats (see :mod:`rotlib._single`);
    a batch, or a single matrix that fails that check, gets the full check,
    which raises with the diagnosis.
    """
    arr = as_array(R, name, (3, 3))
    tol = rotation_atol(np.asarray(R))
    if arr.ndim == 2:
        r = arr.ravel().tolist()
        if _single.is_rotation(r, tol):
            return r, None
    return None, _check_rotations(arr, name, tol)


BLOCK = 4096
"""Batch size of the blocks large inputs are processed in (see :func:`blockwise`)."""


def blockwise(kernel, arrays, tails, out_tails, write_out: bool = False):
    """Apply ``kernel`` to a large batch block by block, so temporaries stay in cache.

    The kernels are vectorized NumPy over their block; the Python loop runs
    over blocks of :data:`BLOCK` rotations, not over rotations. At N = 10**6
    this makes the elementwise kernels 2-4 times faster than one call on the
    whole batch, whose dozens of temporaries each go through main memory.

    Parameters
    ----------
    kernel : callable
        ``kernel(*blocks)`` returns one array, or a tuple of arrays when
        ``out_tails`` is a list.
    arrays : list of ndarray
        Validated inputs whose batch shapes broadcast.
    tails : list of int
        Number of trailing (non-batch) dimensions of each input.
    out_tails : tuple of int, or list of tuples
        Trailing shape of the output(s).
    write_out : bool
        Call ``kernel(*blocks, out)`` so that it writes its (single) result
        straight into the output block, with no temporary to copy.
    """
    batch = np.broadcast_shapes(*(a.shape[: a.ndim - t] for a, t in zip(arrays, tails, strict=True)))
    n = math.prod(batch)
    if n <= BLOCK:
        return kernel(*arrays, None) if write_out else kernel(*arrays)
    flat = [
        np.broadcast_to(a, batch + a.shape[a.ndim - t :]).reshape((n,) + a.shape[a.ndim - t :])
        for a, t in zip(arrays, tails, strict=True)
    ]
    multi = isinstance(out_tails, list)
    outs = [np.empty((n,) + tail) for tail in (out_tails if multi else [out_tails])]
    for s in range(0, n, BLOCK):
        if write_out:
            kernel(*(f[s : s + BLOCK] for f in flat), outs[0][s : s + BLOCK])
            continue
        res = kernel(*(f[s : s + BLOCK] for f in flat))
        for o, r in zip(outs, res if multi else (res,), strict=True):
            o[s : s + BLOCK] = r
    shaped = [o.reshape(batch + o.shape[1:]) for o in outs]
    return tuple(shaped) if multi else shaped[0]


def as_quaternion(q, name: str = "q", normalize: bool = True) -> np.ndarray:
    """Validate quaternions (..., 4); with ``normalize``, return unit quaternions.

    A zero quaternion cannot be normalized and raises :class:`ValueError`.
    """
    arr = as_array(q, name, (4,))
    return unit_quaternion(arr, name) if normalize else arr


def unit_quaternion(arr: np.ndarray, name: str = "q") -> np.ndarray:
    """Normalize validated float64 quaternions (overflow-safe); a zero one raises."""
    n = np.sqrt(np.einsum("...i,...i->...", arr, arr))
    if n.size and not (1e-150 < n.min() and n.max() < 1e150):
        # Rescale first so that squares neither underflow nor overflow.
        scale = np.abs(arr).max(axis=-1, keepdims=True)
        scaled = np.divide(arr, scale, out=np.zeros_like(arr), where=scale > 0)
        n = np.sqrt(np.einsum("...i,...i->...", scaled, scaled)) * scale[..., 0]
        arr = scaled * (scale / np.where(n == 0, 1.0, n)[..., None])
        if (n == 0).any():
            raise ValueError(f"{name} contains a zero quaternion, which represents no rotation")
        return arr
    if (n == 0).any():
        raise ValueError(f"{name} contains a zero quaternion, which represents no rotation")
    return arr / n[..., None]
