"""Validation of sets of rotations with weights (the mean and the alignment).

A *set* is the second-to-last batch axis of the input: ``n`` rotation matrices
``(..., n, 3, 3)``, ``n`` quaternions ``(..., n, 4)``, or ``n`` vector pairs
``(..., n, 3)``. Weights have shape ``(n,)`` or ``(..., n)`` and must be
finite, non-negative, and have a positive sum in every set.
"""

from __future__ import annotations

import numpy as np

from ._validation import as_array


def set_size(arr: np.ndarray, name: str, tail: tuple[int, ...], what: str) -> int:
    """Number of items in the set axis of ``arr``; raises for no set axis or an empty set."""
    if arr.ndim < len(tail) + 1:
        shape = "(..., n, " + ", ".join(str(t) for t in tail) + ")"
        raise ValueError(
            f"{name} must have shape {shape} (a set of n {what}), got shape {arr.shape}"
        )
    n = arr.shape[-len(tail) - 1]
    if n == 0 or arr.size == 0:
        raise ValueError(f"{name} is empty (shape {arr.shape}): there is nothing to average or align")
    return n


def normalized_weights(weights, n: int, batch: tuple[int, ...], ref: str) -> np.ndarray:
    """Weights ``(..., n)`` divided by their sum; uniform ``1/n`` when ``weights`` is None.

    ``ref`` names the argument whose set the weights belong to (for the messages).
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
        np.broadcast_shapes(w.shape[:-1], batch)
    except ValueError:
        raise ValueError(
            f"weights has shape {w.shape}, whose batch shape {w.shape[:-1]} does not "
            f"broadcast against the batch shape {batch} of {ref}"
        ) from None
    if (w < 0).any():
        idx = tuple(int(i) for i in np.unravel_index(int(np.argmin(w)), w.shape))
        raise ValueError(
            f"weights must be non-negative, got {float(w[idx])!r} at index {idx if w.ndim > 1 else idx[0]}"
        )
    total = w.sum(axis=-1, keepdims=True)
    if (total <= 0).any():
        raise ValueError("weights sum to zero: at least one weight of each set must be positive")
    return np.broadcast_to(w / total, np.broadcast_shapes(w.shape[:-1], batch) + (n,))
