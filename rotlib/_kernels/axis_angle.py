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


def exp_one(v: list[float]) -> list[float]:
    return _q.to_matrix_one(_q.from_rotvec_one(v))


def exp(v: F64, out: F64 | None = None) -> F64:
    """exp on arrays: the quaternion rows of the vectors straight into the matrix rows."""
    n = v.size // 3
    if out is None:
        out = np.empty(v.shape[:-1] + (3, 3))
    _q.matrix_rows(_q.rotvec_rows(v.reshape(n, 3).T), out.reshape(n, 9))
    return out


def log_one(r: list[float]) -> list[float]:
    return _q.to_rotvec_one(_q.from_matrix_one(r))


def log(R: F64, out: F64 | None = None) -> F64:
    return _q.to_rotvec(_q.from_matrix(R), out)


def to_matrix_one(k: list[float], theta: float) -> list[float]:
    return _q.to_matrix_one(_q.from_axis_angle_one(k, theta))


def to_matrix(k: F64, theta: F64, out: F64 | None = None) -> F64:
    """The quaternion of (axis, angle) built as component rows, straight into the matrix kernel.

    The same products as ``_q.to_matrix(_q.from_axis_angle(k, theta))``,
    without writing the quaternions as (n, 4) rows and reading them back.
    """
    batch = _numerics.batch_shape(k.shape[:-1], theta.shape)
    n = math.prod(batch)
    if n <= _q.FEW:  # few rows: the (n, 4) quaternions cost fewer calls than the row layout
        return _q.to_matrix(_q.from_axis_angle(k, theta), out)
    ku, _ = _numerics.unit_rows(k)
    c, s = _numerics.half_sincos(theta)
    if out is None:
        out = np.empty(batch + (3, 3))
    Q = np.empty((4, n))
    Q[0].reshape(batch)[...] = c
    np.multiply(np.moveaxis(np.broadcast_to(ku, batch + (3,)), -1, 0), s, out=Q[1:].reshape((3,) + batch))
    _q.matrix_rows(Q, out.reshape(n, 9))
    return out


def from_matrix_one(r: list[float]) -> tuple[list[float], float]:
    return _q.to_axis_angle_one(_q.from_matrix_one(r))


def from_matrix(R: F64, out: tuple[F64, F64] | None = None) -> tuple[F64, F64]:
    return _q.to_axis_angle(_q.from_matrix(R), out)
