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
from numpy.typing import ArrayLike, NDArray

from . import _batch, _numerics, _validate
from ._kernels import quaternion as _q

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

F64 = NDArray[np.float64]

_TINY_INVERTIBLE = 1.0 / np.finfo(np.float64).max  # 1 / |q| is finite above this


def _unit(q: ArrayLike, name: str = "q") -> F64:
    return _validate.unit_quaternion(_validate.as_quaternion(q, name), name)


def identity() -> F64:
    """The identity quaternion :math:`(1, 0, 0, 0)`.

    Examples
    --------
    >>> import rotlib as rl
    >>> rl.quaternion.identity()
    array([1., 0., 0., 0.])
    """
    return np.array([1.0, 0.0, 0.0, 0.0])


def multiply(p: ArrayLike, q: ArrayLike) -> F64:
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
    pf, qf = _validate.floats(p, 4), _validate.floats(q, 4)
    if pf is not None and qf is not None:
        return np.array(_q.multiply_one(pf, qf))
    pa, qa = _validate.as_quaternion(p, "p"), _validate.as_quaternion(q, "q")
    batch = _validate.broadcast_batch(("p", pa, 1), ("q", qa, 1))
    return _batch.dispatch(_q.multiply_one, _q.multiply, [pa, qa], [1, 1], (4,), batch)


def conjugate(q: ArrayLike) -> F64:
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
    q = _validate.as_quaternion(q, "q")
    out = -q
    out[..., 0] = q[..., 0]
    return out


def inverse(q: ArrayLike) -> F64:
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
        If ``q`` contains a zero quaternion, or one so small (below about
        5.6e-309) that its inverse overflows float64.

    Examples
    --------
    >>> import rotlib as rl
    >>> rl.quaternion.multiply([0.0, 0.0, 2.0, 0.0], rl.quaternion.inverse([0.0, 0.0, 2.0, 0.0]))
    array([1., 0., 0., 0.])
    """
    q = _validate.as_quaternion(q, "q")
    u, n = _numerics.unit_rows(q)
    if not (n > 0).all():
        raise ValueError("q contains a zero quaternion, which has no inverse")
    if not (n >= _TINY_INVERTIBLE).all():
        raise ValueError(
            f"q contains a quaternion of norm {float(n.min()):.3g}: its inverse is larger than "
            "the largest float64"
        )
    # Q^-1 = conj(u) / |q|, with u = q / |q| computed scale-safely.
    out = -u
    out[..., 0] = u[..., 0]
    out /= n[..., None]
    return out


def normalize(q: ArrayLike) -> F64:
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
    return _unit(q)


def canonical(q: ArrayLike) -> F64:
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
    array([1., 0., 0., 0.])
    """
    return np.ascontiguousarray(_q.canonical(_unit(q)))


def rotate(q: ArrayLike, v: ArrayLike) -> F64:
    r"""Rotate vectors: :math:`P_b = Q P_a Q^*` with :math:`P = (0, \mathbf p)` (slide 23).

    Evaluated without forming the two products, as
    :math:`\mathbf t = \mathbf q \times \mathbf p`,
    :math:`\mathbf p' = \mathbf p + s\,(q_0 \mathbf t + \mathbf q \times \mathbf t)`
    with :math:`s = 2 / \lVert q\rVert^2` (for a unit quaternion the familiar
    :math:`\mathbf p + 2 q_0 \mathbf t + 2\,\mathbf q \times \mathbf t`; the
    factor normalizes any other), which equals ``to_matrix(q) @ v``.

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
    qf, vf = _validate.floats(q, 4), _validate.floats(v, 3)
    if qf is not None and vf is not None:
        try:  # the normalization folds into the formula: q as it is when its scale is moderate
            return np.array(_q.rotate_one(qf, vf, check=True))
        except _numerics.OutOfRange:  # zero (the named error), tiny or huge
            return np.array(_q.rotate_one(_validate.unit_quaternion_floats(qf), vf))
    qa, va = _validate.as_array(q, "q", (4,), finite=False), _validate.as_array(v, "v", (3,))
    batch = _validate.broadcast_batch(("q", qa, 1), ("v", va, 1))
    return _batch.dispatch_checked(  # zero, non-finite, tiny or huge q: validated in full
        _q.rotate_one, _q.rotate, [qa, va], [1, 1], (3,), _validate.quaternions_and_vectors, batch
    )


def from_axis_angle(axis: ArrayLike, angle: ArrayLike) -> F64:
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
    >>> rl.quaternion.from_axis_angle([0, 0, 2], np.pi)  # exact at quarter turns
    array([0., 0., 0., 1.])
    """
    k, theta, batch = _validate.axis_angle(axis, angle)
    return _batch.dispatch(_q.from_axis_angle_one, _q.from_axis_angle, [k, theta], [1, 0], (4,), batch)


def to_axis_angle(q: ArrayLike) -> tuple[F64, F64]:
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
    qf = _validate.floats(q, 4)
    if qf is not None:
        axis, angle = _q.to_axis_angle_one(_validate.unit_quaternion_floats(qf))
        return np.array(axis), np.array(angle)
    u = _validate.nonzero_quaternion(q)
    return _batch.dispatch_pair(_q.to_axis_angle_one, _q.to_axis_angle, [u], [1], [(3,), ()])


def from_rotvec(rotvec: ArrayLike) -> F64:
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
    vf = _validate.floats(rotvec, 3)
    if vf is not None:
        return np.array(_q.from_rotvec_one(_validate.finite_norm_floats(vf, "rotvec")))
    v = _validate.as_array(rotvec, "rotvec", (3,), finite=False)
    # zero, tiny, huge or non-finite vectors: validated in full
    return _batch.dispatch_checked(_q.from_rotvec_one, _q.from_rotvec, [v], [1], (4,), _validate.rotvecs)


def to_rotvec(q: ArrayLike) -> F64:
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
    >>> rl.quaternion.to_rotvec([0.0, 0.0, 0.0, -1.0])  # pi about z: the canonical sign
    array([0.        , 0.        , 3.14159265])
    """
    qf = _validate.floats(q, 4)
    if qf is not None:
        return np.array(_q.to_rotvec_one(_validate.unit_quaternion_floats(qf)))
    return _batch.dispatch(_q.to_rotvec_one, _q.to_rotvec, [_validate.nonzero_quaternion(q)], [1], (3,))


def from_matrix(R: ArrayLike) -> F64:
    r"""Unit quaternions of rotation matrices, by largest-component branching.

    Of the four squares :math:`4q_0^2 = 1 + \operatorname{tr} R` and
    :math:`4q_i^2 = 1 - \operatorname{tr} R + 2R_{ii}`, the largest is used
    as the pivot and the other components come from sums and differences of
    off-diagonal entries (Shepperd 1978). Every result keeps full precision,
    including rotations by :math:`\pi` about mixed-sign axes.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices, accepted by the rule of
        :func:`rotlib.so3.is_rotation_matrix`: :math:`\max|R^\top R - I| \le
        \max(10^{-9}, 8\varepsilon)` for the input's dtype, and :math:`\det R > 0`.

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
    r = _validate.rotation_floats(R)
    if r is not None:
        return np.array(_q.from_matrix_one(r))
    Ra = _validate.as_rotation_matrix(R, "R")
    return _batch.dispatch(_q.from_matrix_one, _q.from_matrix, [Ra], [2], (4,))


def to_matrix(q: ArrayLike) -> F64:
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
    qf = _validate.floats(q, 4)
    if qf is not None:
        return _validate.matrix(_q.to_matrix_one(_validate.moderate_quaternion_floats(qf)))
    qa = _validate.as_array(q, "q", (4,), finite=False)
    return _batch.dispatch_checked(  # zero, non-finite, tiny or huge q: validated in full
        _q.to_matrix_one, _q.to_matrix, [qa], [1], (3, 3), _validate.moderate_quaternions,
        block=_batch.MATRIX_BLOCK,
    )


def angle_between(p: ArrayLike, q: ArrayLike) -> F64:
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
    pf, qf = _validate.floats(p, 4), _validate.floats(q, 4)
    if pf is not None and qf is not None:
        pu, qu = _validate.unit_quaternion_floats(pf, "p"), _validate.unit_quaternion_floats(qf, "q")
        return np.array(_q.angle_between_one(pu, qu))
    pa, qa = _validate.nonzero_quaternion(p, "p"), _validate.nonzero_quaternion(q, "q")
    batch = _validate.broadcast_batch(("p", pa, 1), ("q", qa, 1))
    return _batch.dispatch(_q.angle_between_one, _q.angle_between, [pa, qa], [1, 1], (), batch)


# ---------------------------------------------------------------------------
# Averaging (chapter 11) and kinematics (chapter 10)
# ---------------------------------------------------------------------------

from ._kernels import kinematics as _kinematics  # noqa: E402
from ._kernels import mean as _mean  # noqa: E402

__all__ += ["mean", "integrate"]


def mean(q: ArrayLike, weights: ArrayLike | None = None) -> F64:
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
    qs = _unit(q, "q")
    n = _validate.set_size(qs, "q", (4,), "quaternions")
    w = _validate.set_weights(weights, n, qs.shape[:-2], "q")
    out, gap = _mean.quaternion_mean(qs, w)
    bad = gap <= _mean.GAP_TOL
    if bad.any():
        raise ValueError(
            f"the mean of q is not unique{_validate.first_set(bad)}: the two largest eigenvalues of "
            "sum w_i q_i q_i^T are equal, as for rotations spread evenly over a half-turn"
        )
    return _q.canonical(out)


def integrate(q0: ArrayLike, omega_body: ArrayLike, dt: ArrayLike) -> F64:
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
    q0u = _unit(q0, "q0")
    w = _validate.as_array(omega_body, "omega_body", (3,))
    if w.ndim < 2:
        raise ValueError(
            f"omega_body must have shape (..., n, 3), one rate per step, got shape {w.shape}"
        )
    step = _validate.as_array(dt, "dt")
    try:
        step = np.broadcast_to(step, np.broadcast_shapes(step.shape, w.shape[:-1]))
    except ValueError:
        raise ValueError(
            f"dt must be a number or have shape (..., {w.shape[-2]}) to match the "
            f"{w.shape[-2]} steps of omega_body, got shape {step.shape}"
        ) from None
    try:
        batch = np.broadcast_shapes(q0u.shape[:-1], w.shape[:-2])
    except ValueError:
        raise ValueError(
            f"q0 has batch shape {q0u.shape[:-1]}, which does not broadcast against the "
            f"trajectory shape {w.shape[:-2]} of omega_body"
        ) from None
    if w.shape[-2] == 0:
        return np.broadcast_to(q0u[..., None, :], batch + (1, 4)).copy()
    return _kinematics.integrate(q0u, w * step[..., None])
