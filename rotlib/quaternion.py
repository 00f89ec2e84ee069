r"""Quaternions: Hamilton's four-number representation (slides 20-25).

A quaternion :math:`Q = q_0 + i q_1 + j q_2 + k q_3` is stored
**scalar-first** as ``(w, x, y, z) = (q_0, q_1, q_2, q_3)`` and multiplied
with the **Hamilton** rule :math:`i^2 = j^2 = k^2 = ijk = -1` (so
:math:`ij = k`). The unit quaternion for a rotation by :math:`\theta` about
the unit axis :math:`\hat k` is

.. math::

   Q_{\hat k, \theta} = \left(\cos\tfrac{\theta}{2},\ \hat k \sin\tfrac{\theta}{2}\right),

it rotates a vector :math:`p` by :math:`P_b = Q P_a Q^*` with
:math:`P = (0, p)`, and :math:`Q` and :math:`-Q` are the same rotation (the
double cover of SO(3) by :math:`S^3`).

Functions that need a rotation normalize their quaternion inputs (that is
not an error); a zero quaternion raises :class:`ValueError`. Shapes:
quaternions ``(..., 4)``, vectors ``(..., 3)``, angles ``(...)``, matrices
``(..., 3, 3)``; batch dimensions broadcast.

References
----------
W. R. Hamilton, "On quaternions; or on a new system of imaginaries in
algebra", *Philosophical Magazine*, 1844.
J. Diebel, "Representing attitude: Euler angles, unit quaternions, and
rotation vectors", Stanford University, 2006.
"""

from __future__ import annotations

import numpy as np

from . import _single
from ._validation import (
    as_array,
    as_quaternion,
    blockwise,
    norm,
    rotation_input,
    unit,
    unit_quaternion,
)

__all__ = [
    "identity",
    "multiply",
    "conjugate",
    "inverse",
    "normalize",
    "canonical",
    "rotate",
    "from_axis_angle",
    "to_axis_angle",
    "from_rotvec",
    "to_rotvec",
    "from_matrix",
    "to_matrix",
    "angle_between",
]


# ---------------------------------------------------------------------------
# Kernels on validated float64 arrays (no checks). Other modules use these.
# ---------------------------------------------------------------------------


def _multiply(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    pw, px, py, pz = p[..., 0], p[..., 1], p[..., 2], p[..., 3]
    qw, qx, qy, qz = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    shape = np.broadcast_shapes(p.shape, q.shape)
    out = np.empty(shape)
    out[..., 0] = pw * qw - px * qx - py * qy - pz * qz
    out[..., 1] = pw * qx + px * qw + py * qz - pz * qy
    out[..., 2] = pw * qy - px * qz + py * qw + pz * qx
    out[..., 3] = pw * qz + px * qy - py * qx + pz * qw
    return out


def _canonical_unit(q: np.ndarray) -> np.ndarray:
    """Flip signs so that w > 0, or w == 0 and the first non-zero of x, y, z > 0."""
    key = q[..., 0]
    for i in (1, 2, 3):
        key = np.where(key == 0, q[..., i], key)
    return np.where((key < 0)[..., None], -q, q)


def _to_matrix_unit(q: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    # Doubling is exact, so x * (y + y) == 2 * (x * y) bit for bit: three
    # additions replace nine multiplications by 2.
    x2, y2, z2 = x + x, y + y, z + z
    xx, yy, zz = x * x2, y * y2, z * z2
    xy, xz, yz = x * y2, x * z2, y * z2
    wx, wy, wz = w * x2, w * y2, w * z2
    R = np.empty(q.shape[:-1] + (3, 3)) if out is None else out
    R[..., 0, 0] = 1.0 - (yy + zz)
    R[..., 0, 1] = xy - wz
    R[..., 0, 2] = xz + wy
    R[..., 1, 0] = xy + wz
    R[..., 1, 1] = 1.0 - (xx + zz)
    R[..., 1, 2] = yz - wx
    R[..., 2, 0] = xz - wy
    R[..., 2, 1] = yz + wx
    R[..., 2, 2] = 1.0 - (xx + yy)
    return R


# K = 4 q q^T is linear in R: entry (i, j) of K is values[..., _K_INDEX[i, j]] below.
_K_INDEX = np.array([[0, 4, 5, 6], [4, 1, 7, 8], [5, 7, 2, 9], [6, 8, 9, 3]])


def _from_matrix_unchecked(R: np.ndarray) -> np.ndarray:
    """Largest-component (Shepperd) conversion; returns canonical unit quaternions.

    The four squares 4w^2 = 1 + tr, 4x^2 = 1 - tr + 2 R_00, ... are the
    diagonal of K = 4 q q^T, whose off-diagonal entries are sums and
    differences of R's off-diagonal entries. The row of K at its largest
    diagonal entry is proportional to q with the largest possible pivot:
    every component keeps full precision.
    """
    d0, d1, d2 = R[..., 0, 0], R[..., 1, 1], R[..., 2, 2]
    tr = d0 + d1 + d2
    m = 1.0 - tr
    values = np.stack(
        [
            1.0 + tr,
            m + 2.0 * d0,
            m + 2.0 * d1,
            m + 2.0 * d2,
            R[..., 2, 1] - R[..., 1, 2],
            R[..., 0, 2] - R[..., 2, 0],
            R[..., 1, 0] - R[..., 0, 1],
            R[..., 1, 0] + R[..., 0, 1],
            R[..., 2, 0] + R[..., 0, 2],
            R[..., 2, 1] + R[..., 1, 2],
        ],
        axis=-1,
    )
    pivot = values[..., :4].argmax(axis=-1)
    q = np.take_along_axis(values, _K_INDEX[pivot], axis=-1)
    q /= np.sqrt(np.einsum("...i,...i->...", q, q))[..., None]
    return _canonical_unit(q)


def _rotate_unit(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    w, ux, uy, uz = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    vx, vy, vz = v[..., 0], v[..., 1], v[..., 2]
    tx = 2.0 * (uy * vz - uz * vy)  # t = 2 u x v
    ty = 2.0 * (uz * vx - ux * vz)
    tz = 2.0 * (ux * vy - uy * vx)
    out = np.empty(np.broadcast_shapes(q.shape[:-1], v.shape[:-1]) + (3,))
    out[..., 0] = vx + w * tx + (uy * tz - uz * ty)  # v + w t + u x t
    out[..., 1] = vy + w * ty + (uz * tx - ux * tz)
    out[..., 2] = vz + w * tz + (ux * ty - uy * tx)
    return out


def _to_axis_angle_unit(q: np.ndarray):
    q = np.where(q[..., :1] < 0, -q, q)
    v = q[..., 1:]
    s = norm(v)
    angle = 2.0 * np.arctan2(s, q[..., 0])
    safe = s > 0
    axis = np.where(safe[..., None], unit(v, np.where(safe, s, 1.0)), [1.0, 0.0, 0.0])
    return axis, angle


def _to_rotvec_unit(q: np.ndarray) -> np.ndarray:
    q = np.where((q[..., :1] < 0), -q, q)
    v = q[..., 1:]
    s = norm(v)
    w = q[..., 0]
    angle = 2.0 * np.arctan2(s, w)
    # angle / s -> 2 / w as s -> 0 (then w = 1), with no 0 / 0.
    safe = s > 0
    ratio = np.where(safe, angle / np.where(safe, s, 1.0), 2.0 / np.where(safe, 1.0, w))
    return v * ratio[..., None]


def _from_rotvec(v: np.ndarray) -> np.ndarray:
    theta = norm(v)
    half = 0.5 * theta
    q = np.empty(v.shape[:-1] + (4,))
    np.cos(half, out=q[..., 0])
    # sin(theta/2) / theta, which is 1/2 at 0 and exact near it.
    ratio = np.sin(half, out=np.empty(np.shape(theta)))
    np.divide(ratio, theta, out=ratio, where=theta > 0)
    ratio[theta == 0] = 0.5
    np.multiply(v, ratio[..., None], out=q[..., 1:])
    return q


# ---------------------------------------------------------------------------
# Public API
# ---------------------------------------------------------------------------


def identity() -> np.ndarray:
    """The identity quaternion :math:`(1, 0, 0, 0)`.

    Examples
    --------
    >>> import rotlib as rl
    >>> rl.quaternion.identity()
    array([1., 0., 0., 0.])
    """
    return np.array([1.0, 0.0, 0.0, 0.0])


def multiply(p, q) -> np.ndarray:
    r"""Hamilton product :math:`PQ` (slide 20).

    .. math::

       (p_0, \mathbf p)(q_0, \mathbf q) = \left(p_0 q_0 - \mathbf p \cdot
       \mathbf q,\ p_0 \mathbf q + q_0 \mathbf p + \mathbf p \times \mathbf q
       \right)

    It is the quaternion algebra itself, so inputs are not normalized. For
    unit quaternions, ``multiply(p, q)`` is the rotation "first ``q``, then
    ``p``", matching the matrix product ``to_matrix(p) @ to_matrix(q)``.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Scalar-first quaternions; batch shapes broadcast.

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import rotlib as rl
    >>> i, j = [0, 1, 0, 0], [0, 0, 1, 0]
    >>> rl.quaternion.multiply(i, j)  # ij = k
    array([0., 0., 0., 1.])
    """
    return _multiply(as_quaternion(p, "p", normalize=False), as_quaternion(q, "q", normalize=False))


def conjugate(q) -> np.ndarray:
    r"""Quaternion conjugate :math:`Q^* = (q_0, -\mathbf q)` (slide 20).

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import rotlib as rl
    >>> rl.quaternion.conjugate([1.0, 2.0, 3.0, 4.0])
    array([ 1., -2., -3., -4.])
    """
    q = as_quaternion(q, "q", normalize=False)
    out = -q
    out[..., 0] = q[..., 0]
    return out


def inverse(q) -> np.ndarray:
    r"""Multiplicative inverse :math:`Q^{-1} = Q^* / \lVert Q \rVert^2` (slide 22).

    For a unit quaternion the inverse is the conjugate.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Non-zero quaternions.

    Returns
    -------
    ndarray, shape (..., 4)

    Raises
    ------
    ValueError
        If ``q`` contains a zero quaternion.

    Examples
    --------
    >>> import rotlib as rl
    >>> rl.quaternion.multiply([0.0, 0.0, 2.0, 0.0], rl.quaternion.inverse([0.0, 0.0, 2.0, 0.0]))
    array([1., 0., 0., 0.])
    """
    q = as_quaternion(q, "q", normalize=False)
    scale = np.abs(q).max(axis=-1, keepdims=True)
    if (scale == 0).any():
        raise ValueError("q contains a zero quaternion, which has no inverse")
    qs = q / scale  # rescaled so that the squared norm cannot under- or overflow
    out = -qs
    out[..., 0] = qs[..., 0]
    return out / (np.einsum("...i,...i->...", qs, qs)[..., None] * scale)


def normalize(q) -> np.ndarray:
    r"""Scale to unit norm, :math:`Q / \lVert Q \rVert`: a point on :math:`S^3`.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Non-zero quaternions (any scale, overflow-safe).

    Returns
    -------
    ndarray, shape (..., 4)

    Raises
    ------
    ValueError
        If ``q`` contains a zero quaternion.

    Examples
    --------
    >>> import rotlib as rl
    >>> rl.quaternion.normalize([0.0, 3.0, 0.0, 4.0])
    array([0. , 0.6, 0. , 0.8])
    """
    return as_quaternion(q, "q")


def canonical(q) -> np.ndarray:
    r"""The unit representative with :math:`w \ge 0` of :math:`\pm Q`.

    Normalizes, then flips the sign so that ``w > 0``; when ``w == 0`` (a
    rotation by exactly :math:`\pi`) the first non-zero of ``x, y, z`` is
    made positive, so the result is unique.

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import rotlib as rl
    >>> rl.quaternion.canonical([-1.0, 0.0, 0.0, 0.0])
    array([ 1., -0., -0., -0.])
    """
    return _canonical_unit(as_quaternion(q, "q"))


def rotate(q, v) -> np.ndarray:
    r"""Rotate vectors: :math:`P_b = Q P_a Q^*` with :math:`P = (0, \mathbf p)` (slide 23).

    Evaluated without forming the two products, as
    :math:`\mathbf t = 2\,\mathbf q \times \mathbf p`,
    :math:`\mathbf p' = \mathbf p + q_0 \mathbf t + \mathbf q \times \mathbf t`,
    which equals ``to_matrix(q) @ v``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions (normalized for you).
    v : array_like, shape (..., 3)
        Vectors; batch shapes broadcast with ``q``.

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> q = [np.sqrt(0.5), 0.0, np.sqrt(0.5), 0.0]  # slide 24: 90 deg about y
    >>> np.round(rl.quaternion.rotate(q, [0.0, 0.0, 1.0]), 12) + 0.0
    array([1., 0., 0.])
    """
    q = as_array(q, "q", (4,))
    v = as_array(v, "v", (3,))
    if q.ndim == 1 and v.ndim == 1 and (u := _single.unit_quaternion(q.tolist())) is not None:
        return _single.rotate(u, v.tolist())
    return blockwise(lambda qb, vb: _rotate_unit(unit_quaternion(qb, "q"), vb), [q, v], [1, 1], (3,))


def from_axis_angle(axis, angle) -> np.ndarray:
    r"""Quaternion :math:`(\cos\frac{\theta}{2}, \hat k \sin\frac{\theta}{2})` (slide 23).

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        Rotation axes, normalized for you. A zero axis is allowed only with
        a zero angle (the identity).
    angle : array_like, shape (...)
        Angles in radians; any real value (no canonicalization, so the
        double cover shows: ``angle + 2 pi`` gives ``-q``).

    Returns
    -------
    ndarray, shape (..., 4)

    Raises
    ------
    ValueError
        For a zero axis with a non-zero angle.

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> rl.quaternion.from_axis_angle([0, 0, 2], np.pi)
    array([6.123234e-17, 0.000000e+00, 0.000000e+00, 1.000000e+00])
    """
    from .axis_angle import _unit_axis

    k, theta = _unit_axis(axis, angle)
    q = np.empty(np.broadcast_shapes(k.shape[:-1], theta.shape) + (4,))
    q[..., 0] = np.cos(0.5 * theta)
    q[..., 1:] = k * np.sin(0.5 * theta)[..., None]
    return q


def to_axis_angle(q):
    r"""Axis and angle of quaternions (slide 23 read backwards).

    .. math::

       \theta = 2\operatorname{atan2}(\lVert\mathbf q\rVert, |q_0|), \qquad
       \hat k = \operatorname{sign}(q_0)\,\mathbf q / \lVert\mathbf q\rVert

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions (normalized for you; ``q`` and ``-q`` give the same result).

    Returns
    -------
    axis : ndarray, shape (..., 3)
        Unit axes. At angle 0 the axis is arbitrary and ``(1, 0, 0)`` is
        returned.
    angle : ndarray, shape (...)
        Angles in :math:`[0, \pi]`.

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> axis, angle = rl.quaternion.to_axis_angle([0.5, 0.5, 0.5, 0.5])
    >>> axis, float(np.degrees(angle))
    (array([0.57735027, 0.57735027, 0.57735027]), 120.0)
    """
    return _to_axis_angle_unit(as_quaternion(q, "q"))


def from_rotvec(rotvec) -> np.ndarray:
    r"""Quaternion of a rotation vector :math:`\boldsymbol\omega = \hat k\theta`.

    :math:`\sin(\theta/2)/\theta` is evaluated as a quotient only where
    :math:`\theta > 0` (it is :math:`\tfrac12` at 0), so tiny vectors keep
    full relative precision.

    Parameters
    ----------
    rotvec : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import rotlib as rl
    >>> rl.quaternion.from_rotvec([1e-20, 0.0, 0.0])
    array([1.e+00, 5.e-21, 0.e+00, 0.e+00])
    """
    return _from_rotvec(as_array(rotvec, "rotvec", (3,)))


def to_rotvec(q) -> np.ndarray:
    r"""Rotation vector :math:`\hat k\theta` with :math:`\theta \in [0, \pi]`.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions (normalized for you; sign-invariant).

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> import rotlib as rl
    >>> rl.quaternion.to_rotvec([0.0, 0.0, 0.0, -1.0])  # pi about z
    array([ 0.        ,  0.        , -3.14159265])
    """
    return _to_rotvec_unit(as_quaternion(q, "q"))


def from_matrix(R) -> np.ndarray:
    r"""Unit quaternions of rotation matrices, by largest-component branching.

    Of the four squares :math:`4q_0^2 = 1 + \operatorname{tr} R` and
    :math:`4q_i^2 = 1 - \operatorname{tr} R + 2R_{ii}`, the largest is used
    as the pivot and the other components come from sums and differences of
    off-diagonal entries (Shepperd 1978). Every result keeps full precision,
    including rotations by :math:`\pi` about mixed-sign axes.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices.

    Returns
    -------
    ndarray, shape (..., 4)
        Canonical unit quaternions (:math:`w \ge 0`, see :func:`canonical`).

    Raises
    ------
    ValueError
        If ``R`` is not a rotation matrix.

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> rl.quaternion.from_matrix(np.diag([1.0, -1.0, -1.0]))  # pi about x
    array([0., 1., 0., 0.])
    """
    single, R = rotation_input(R, "R")
    if single is not None:
        return np.array(_single.from_matrix(single))
    return blockwise(_from_matrix_unchecked, [R], [2], (4,))


def to_matrix(q) -> np.ndarray:
    r"""Rotation matrices of quaternions (normalized for you).

    .. math::

       R = \begin{pmatrix}
       1 - 2(y^2 + z^2) & 2(xy - wz) & 2(xz + wy) \\
       2(xy + wz) & 1 - 2(x^2 + z^2) & 2(yz - wx) \\
       2(xz - wy) & 2(yz + wx) & 1 - 2(x^2 + y^2)
       \end{pmatrix}

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import rotlib as rl
    >>> rl.quaternion.to_matrix([0.0, 0.0, 0.0, 1.0])  # pi about z
    array([[-1.,  0.,  0.],
           [ 0., -1.,  0.],
           [ 0.,  0.,  1.]])
    """
    q = as_array(q, "q", (4,))
    if q.ndim == 1 and (u := _single.unit_quaternion(q.tolist())) is not None:
        return _single.to_matrix(*u)
    kernel = lambda b, out: _to_matrix_unit(unit_quaternion(b, "q"), out)  # noqa: E731
    return blockwise(kernel, [q], [1], (3, 3), write_out=True)


def angle_between(p, q) -> np.ndarray:
    r"""Rotation angle from ``p`` to ``q``, in :math:`[0, \pi]`, sign-invariant.

    With :math:`q' = \pm q` on the same hemisphere as :math:`p`,

    .. math::

       \theta = 4 \operatorname{atan2}(\lVert p - q' \rVert, \lVert p + q' \rVert),

    which is exact at every angle, unlike :math:`2\arccos|p\cdot q|`.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Quaternions (normalized for you); batch shapes broadcast.

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> p = rl.quaternion.from_rotvec([np.pi / 2, 0, 0])
    >>> q = rl.quaternion.from_rotvec([0, np.pi / 2, 0])
    >>> float(np.degrees(rl.quaternion.angle_between(p, -q)))  # slide 25
    120.0
    """
    p = as_quaternion(p, "p")
    q = as_quaternion(q, "q")
    d = np.einsum("...i,...i->...", p, q)
    q = np.where((d < 0)[..., None], -q, q)
    return 4.0 * np.arctan2(norm(p - q), norm(p + q))


# ---------------------------------------------------------------------------
# Averaging (chapter 11) and kinematics (chapter 10)
# ---------------------------------------------------------------------------

from . import _sets  # noqa: E402
from ._kernels import kinematics as _kinematics  # noqa: E402
from ._kernels import mean as _mean_kernels  # noqa: E402

__all__ += ["mean", "integrate"]


def mean(q, weights=None) -> np.ndarray:
    r"""Chordal L2 mean of a set of unit quaternions (Markley's method).

    The unit quaternion maximizing :math:`\bar q^\top K \bar q` with

    .. math::

       K = \sum_i w_i\, q_i q_i^\top \qquad (4 \times 4),

    i.e. the eigenvector of :math:`K` of the largest eigenvalue. Each term is
    unchanged by :math:`q_i \to -q_i`, so the mean does not depend on the sign
    of any input (the component-wise average does). Because
    :math:`\lVert R(p) - R(q)\rVert_F^2 = 8\,(1 - (p \cdot q)^2)`, this is the
    same rotation as :func:`rotlib.so3.mean`, the projection of the mean
    matrix onto SO(3), and the one SciPy's ``Rotation.mean`` returns.

    Parameters
    ----------
    q : array_like, shape (..., n, 4)
        A set of ``n >= 1`` quaternions ``(w, x, y, z)`` along axis ``-2``
        (normalized first; a zero quaternion raises). Leading dimensions are
        independent sets.
    weights : array_like, shape (n,) or (..., n), optional
        Non-negative weights (any scale). Default: equal weights.

    Returns
    -------
    ndarray, shape (..., 4)
        The mean as a canonical unit quaternion (:math:`w \ge 0`, see
        :func:`canonical`).

    Raises
    ------
    ValueError
        If ``q`` is empty or has no set axis, contains a zero quaternion, the
        weights are invalid, or the mean is not unique (the two largest
        eigenvalues of :math:`K` are equal, e.g. for the identity and a
        half-turn with equal weights).

    References
    ----------
    F. L. Markley, Y. Cheng, J. L. Crassidis, Y. Oshman, "Averaging
    quaternions", *J. Guidance, Control, and Dynamics* 30(4), 2007, 1193-1197.

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> qs = rl.quaternion.from_axis_angle([0, 0, 1], np.radians([10.0, 20.0, 30.0]))
    >>> qs[1] = -qs[1]                       # the same rotation: the mean is unchanged
    >>> m = rl.quaternion.mean(qs)
    >>> float(np.degrees(rl.quaternion.to_axis_angle(m)[1]))  # doctest: +ELLIPSIS
    20.0...
    """
    q = as_quaternion(q, "q")
    n = _sets.set_size(q, "q", (4,), "quaternions")
    w = _sets.normalized_weights(weights, n, q.shape[:-2], "q")
    out, gap = _mean_kernels.quaternion_mean(q, w)
    bad = gap <= _mean_kernels.GAP_TOL
    if bad.any():
        where = ""
        if bad.ndim:
            idx = tuple(int(i) for i in np.unravel_index(int(np.argmax(bad)), bad.shape))
            where = f" (set at batch index {idx})"
        raise ValueError(
            f"the mean of q is not unique{where}: the two largest eigenvalues of "
            "sum w_i q_i q_i^T are equal, as for rotations spread evenly over a half-turn"
        )
    return _canonical_unit(out)


def integrate(q0, omega_body, dt) -> np.ndarray:
    r"""Integrate body angular rates: orientations after each fixed step.

    Quaternion kinematics :math:`\dot q = \tfrac12\, q \otimes (0, \omega_b)`,
    with the body rate held constant over each step (zero-order hold), has
    the exact step

    .. math::

       q_{k+1} = q_k \otimes \exp\!\big(\tfrac12\,\omega_k \Delta t_k\big),
       \qquad
       \exp(v) = \Big(\cos\lVert v\rVert,\ \frac{v}{\lVert v\rVert}\sin\lVert v\rVert\Big),

    so a constant rate is integrated without any error beyond rounding,
    whatever the step (compare the first-order step
    :math:`q_{k+1} = q_k + \tfrac12 q_k \otimes \omega_k \Delta t`, whose error
    grows with :math:`\Delta t`). The body rate multiplies on the **right**;
    a rate given in the space (world) frame, :math:`\omega_s = R\,\omega_b`,
    would multiply on the left (Solà 2017, section 4.6).

    The running products are computed by a vectorized parallel prefix scan
    (about :math:`\log_2 n` passes, renormalized after each), so long
    trajectories keep unit norm and a few-ulp accuracy.

    Parameters
    ----------
    q0 : array_like, shape (4,) or (..., 4)
        Initial orientation(s) (normalized first).
    omega_body : array_like, shape (..., n, 3)
        Body-frame angular velocity (rad/s) during each of the ``n`` steps;
        leading dimensions are independent trajectories and broadcast
        against those of ``q0``.
    dt : float or array_like, shape (..., n)
        Step length(s) in seconds (finite; a negative step integrates
        backwards).

    Returns
    -------
    ndarray, shape (..., n + 1, 4)
        ``q0`` followed by the orientation after each step (unit
        quaternions; signs follow the product, not canonicalized).

    Raises
    ------
    ValueError
        For wrong shapes, non-finite values, a zero ``q0``, or ``dt`` that
        does not broadcast against the ``n`` steps.

    References
    ----------
    J. Solà, "Quaternion kinematics for the error-state Kalman filter",
    arXiv:1711.02508, 2017, sections 4.6 and 5.

    Examples
    --------
    Ten steps of 0.1 s at 90°/s about the body z axis: a quarter turn.

    >>> import numpy as np, rotlib as rl
    >>> omega = np.tile([0.0, 0.0, np.pi / 2], (10, 1))
    >>> q = rl.quaternion.integrate(rl.quaternion.identity(), omega, 0.1)
    >>> q.shape
    (11, 4)
    >>> float(np.degrees(rl.quaternion.angle_between(q[-1], rl.quaternion.identity())))
    90.0
    """
    q0 = as_quaternion(q0, "q0")
    w = as_array(omega_body, "omega_body", (3,))
    if w.ndim < 2:
        raise ValueError(
            f"omega_body must have shape (..., n, 3), one rate per step, got shape {w.shape}"
        )
    step = as_array(dt, "dt")
    try:
        step = np.broadcast_to(step, np.broadcast_shapes(step.shape, w.shape[:-1]))
    except ValueError:
        raise ValueError(
            f"dt must be a number or have shape (..., {w.shape[-2]}) to match the "
            f"{w.shape[-2]} steps of omega_body, got shape {step.shape}"
        ) from None
    if w.shape[-2] == 0:
        batch = np.broadcast_shapes(q0.shape[:-1], w.shape[:-2])
        return np.broadcast_to(q0[..., None, :], batch + (1, 4)).copy()
    try:
        np.broadcast_shapes(q0.shape[:-1], w.shape[:-2])
    except ValueError:
        raise ValueError(
            f"q0 has batch shape {q0.shape[:-1]}, which does not broadcast against the "
            f"trajectory shape {w.shape[:-2]} of omega_body"
        ) from None
    return _kinematics.integrate(q0, w * step[..., None])
