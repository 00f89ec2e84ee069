r"""Kernel of quaternion integration of body rates (validated float64 input).

Over a step of length :math:`\Delta t` with constant body rate :math:`\omega`,
:math:`\dot q = \tfrac12 q \otimes (0, \omega)` has the exact solution
:math:`q(t + \Delta t) = q(t) \otimes \exp(\omega \Delta t / 2)`, where
:math:`\exp(v) = (\cos|v|, \hat v \sin|v|)` for a pure quaternion :math:`v`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .. import _numerics
from .quaternion import multiply

F64 = NDArray[np.float64]


def increments(theta: F64) -> F64:
    r"""Unit quaternions :math:`(\cos\frac{|\theta|}{2}, \frac{\theta}{|\theta|}\sin\frac{|\theta|}{2})`
    of rotation vectors ``theta`` (..., 3), exact near 0 (ratio 1/2 there)."""
    n = np.sqrt(_numerics.sq_norm(theta))
    half = 0.5 * n
    out = np.empty(theta.shape[:-1] + (4,))
    out[..., 0] = np.cos(half)
    safe = n > 0
    ratio = np.where(safe, np.sin(half) / np.where(safe, n, 1.0), 0.5)
    out[..., 1:] = theta * ratio[..., None]
    return out


def integrate(q0: F64, theta: F64) -> F64:
    r"""Orientations :math:`q_0, q_0 \otimes \delta_0, q_0 \otimes \delta_0 \otimes \delta_1, \dots`

    ``q0`` (..., 4) unit quaternions, ``theta`` (..., n, 3) the rotation vectors
    :math:`\omega_k \Delta t_k` of the n steps. Returns (..., n + 1, 4).

    The running products are formed by a parallel prefix scan (Hillis and
    Steele): :math:`\lceil \log_2 n \rceil` vectorized passes, each multiplying
    every partial product by the one ``d`` steps earlier. Each result is thus a
    product of :math:`O(\log n)` rounded factors rather than :math:`n`, and is
    renormalized after every pass, so the rounding error stays at a few ulps.
    """
    P = increments(theta)
    n = P.shape[-2]
    d = 1
    while d < n:
        head = P[..., :d, :]
        tail = multiply(P[..., : n - d, :], P[..., d:, :])
        P = np.concatenate([np.broadcast_to(head, tail.shape[:-2] + head.shape[-2:]), tail], axis=-2)
        P /= np.sqrt(_numerics.sq_norm(P))[..., None]
        d *= 2
    out = multiply(q0[..., None, :], P)
    out /= np.sqrt(_numerics.sq_norm(out))[..., None]
    start = np.broadcast_to(q0[..., None, :], out.shape[:-2] + (1, 4))
    return np.concatenate([start, out], axis=-2)
