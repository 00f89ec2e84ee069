"""Axis-angle kernels: every map goes through the quaternion kernels (one formula each).

exp = matrix of the quaternion of the rotation vector; log = rotation vector of
the largest-pivot quaternion of the matrix; Rodrigues' formula = matrix of the
quaternion of (axis, angle).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from .. import _numerics
from . import quaternion as _q

F64 = NDArray[np.float64]


def exp_one(v: list[float], check: bool = False) -> list[float]:
    return _q.to_matrix_one(_q.from_rotvec_one(v, check))


def exp(v: F64, out: F64 | None = None, check: bool = False) -> F64:
    """exp on arrays: the quaternion rows of the vectors straight into the matrix rows.

    ``check``: as :func:`rotlib._kernels.quaternion.from_rotvec`.
    """
    n = v.size // 3
    if out is None:
        out = np.empty(v.shape[:-1] + (3, 3))
    _q.matrix_rows(_q.rotvec_rows(v.reshape(n, 3).T, unit=False, check=check), out.reshape(n, 9))
    return out


def log_one(r: list[float]) -> list[float]:
    return _q.to_rotvec_one(_q.from_matrix_one(r))


def log(R: F64, out: F64 | None = None) -> F64:
    return _q.to_rotvec(_q.from_matrix(R), out)


def to_matrix_one(k: list[float], theta: float) -> list[float]:
    return _q.to_matrix_one(_q.from_axis_angle_one(k, theta))


def to_matrix(k: F64, theta: F64, out: F64 | None = None) -> F64:
    r"""The quaternion of (axis, angle) built as component rows, straight into the matrix kernel.

    The matrix kernel folds the normalization in, so the rows need only be
    proportional to the quaternion: :math:`(a \lVert k\rVert, b\, k)` with
    :math:`(a, b) \propto (\cos\frac\theta2, \sin\frac\theta2)` from
    :func:`rotlib._numerics.half_turn_pair` (one ``tan``). Axes of moderate
    length are used as they are (no division); others (tiny, huge, or the zero
    axis of an identity) are normalized first, exactly scaled.
    """
    batch = _numerics.batch_shape(k.shape[:-1], theta.shape)
    n = math.prod(batch)
    if out is None:
        out = np.empty(batch + (3, 3))
    a, b = _numerics.half_turn_pair(theta)
    Q = np.empty((4, n))
    Qb = Q.reshape((4,) + batch)
    n2 = _numerics.sq_norm(k)
    if n2.size and np.minimum.reduce(n2, axis=None) >= _N2_LO and np.maximum.reduce(n2, axis=None) <= _N2_HI:
        np.multiply(np.sqrt(n2), a, out=Qb[0])
        np.multiply(np.moveaxis(np.broadcast_to(k, batch + (3,)), -1, 0), b, out=Qb[1:])
    else:
        ku, _ = _numerics.unit_rows(k)
        Qb[0] = a
        np.multiply(np.moveaxis(np.broadcast_to(ku, batch + (3,)), -1, 0), b, out=Qb[1:])
    _q.matrix_rows(Q, out.reshape(n, 9))
    return out


_N2_LO, _N2_HI = 1e-280, 1e280
"""Squared axis lengths used as they are by :func:`to_matrix` (the matrix kernel squares them again)."""


def from_matrix_one(r: list[float]) -> tuple[list[float], float]:
    return _q.to_axis_angle_one(_q.from_matrix_one(r))


def from_matrix(R: F64, out: tuple[F64, F64] | None = None) -> tuple[F64, F64]:
    return _q.to_axis_angle(_q.from_matrix(R), out)
