"""Interpolation kernels: SLERP and NLERP between unit quaternions."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from .. import _numerics

F64 = NDArray[np.float64]


def _sinc_one(u: float) -> float:
    return math.sin(u) / u if u != 0.0 else 1.0


def slerp_one(q0: list[float], q1: list[float], t: float, shortest: bool = True) -> list[float]:
    """SLERP for one pair of non-zero quaternions (normalized here) at one t."""
    tt = t
    q0 = _numerics.unit_floats(q0) or q0
    q1 = _numerics.unit_floats(q1) or q1
    if shortest and sum(a * b for a, b in zip(q0, q1, strict=True)) < 0:
        q1 = [-c for c in q1]
    diff = math.hypot(*(a - b for a, b in zip(q0, q1, strict=True)))
    if diff == 0.0:
        return list(q0)
    omega = 2.0 * math.atan2(diff, math.hypot(*(a + b for a, b in zip(q0, q1, strict=True))))
    if omega == math.pi:  # q1 = -q0 exactly: the great circle through q0 * i
        w, x, y, z = q0
        q1 = [-x, w, z, -y]
        omega, tt = 0.5 * math.pi, 2.0 * tt
    sw = _sinc_one(omega)
    a = (1.0 - tt) * _sinc_one((1.0 - tt) * omega) / sw
    b = tt * _sinc_one(tt * omega) / sw
    q = [a * c0 + b * c1 for c0, c1 in zip(q0, q1, strict=True)]
    u = _numerics.unit_floats(q)
    return u if u is not None else list(q0)


def _sin_ratio(x: F64, omega: F64) -> F64:
    r"""sin(x omega) / sin(omega) as x sinc(x omega / pi) / sinc(omega / pi): no 0/0."""
    return x * np.sinc(x * omega / np.pi) / np.sinc(omega / np.pi)


def slerp(q0: F64, q1: F64, t: F64, shortest: bool = True, out: F64 | None = None) -> F64:
    q0, _ = _numerics.unit_rows(q0)
    q1, _ = _numerics.unit_rows(q1)
    if shortest:
        d = _numerics.dot(q0, q1)
        q1 = np.where((d < 0)[..., None], -q1, q1)
    diff = _numerics.norm(q0 - q1)
    omega = 2.0 * np.arctan2(diff, _numerics.norm(q0 + q1))
    antipodal = omega == np.pi
    if antipodal.any():
        q_perp = np.stack([-q0[..., 1], q0[..., 0], q0[..., 3], -q0[..., 2]], axis=-1)
        q1 = np.where(antipodal[..., None], q_perp, q1)
        omega = np.where(antipodal, 0.5 * np.pi, omega)
        t = np.where(antipodal, 2.0 * t, t)
    a = _sin_ratio(1.0 - t, omega)
    b = _sin_ratio(t, omega)
    q = a[..., None] * q0 + b[..., None] * q1
    u, _ = _numerics.unit_rows(q)
    same = diff == 0
    if same.any():
        u = np.where(same[..., None], np.broadcast_to(q0, u.shape), u)
    if out is not None:
        out[...] = u
        return out
    return u


def nlerp_one(q0: list[float], q1: list[float], t: float, shortest: bool = True) -> list[float] | None:
    """NLERP for one pair (normalized here); None where the chord passes through zero."""
    tt = t
    q0 = _numerics.unit_floats(q0) or q0
    q1 = _numerics.unit_floats(q1) or q1
    if shortest and sum(a * b for a, b in zip(q0, q1, strict=True)) < 0:
        q1 = [-c for c in q1]
    s = max(1.0, abs(tt))  # scaled so that a huge t cannot overflow
    a, b = (1.0 - tt) / s, tt / s
    return _numerics.unit_floats([a * c0 + b * c1 for c0, c1 in zip(q0, q1, strict=True)])


def nlerp(q0: F64, q1: F64, t: F64, shortest: bool) -> tuple[F64, F64]:
    """Normalized chords and their norms (a zero norm: no rotation there)."""
    q0, _ = _numerics.unit_rows(q0)
    q1, _ = _numerics.unit_rows(q1)
    if shortest:
        d = _numerics.dot(q0, q1)
        q1 = np.where((d < 0)[..., None], -q1, q1)
    s = np.maximum(1.0, np.abs(t))
    q = ((1.0 - t) / s)[..., None] * q0 + (t / s)[..., None] * q1
    return _numerics.unit_rows(q)
