r"""The rotation group SO(3): rotation matrices, the hub of every conversion.

.. math::

   SO(3) = \{ R \in \mathbb{R}^{3\times 3} \mid R R^\top = I,\ \det R = +1 \}

Conventions (see the book's conventions page): right-handed frames, column
vectors, active rotations :math:`v' = R v`, angles in radians. Every function
broadcasts over leading batch dimensions: matrices have shape ``(..., 3, 3)``,
vectors ``(..., 3)``, angles ``(...)``.

References
----------
K. M. Lynch and F. C. Park, *Modern Robotics*, Cambridge University Press,
2017, chapter 3.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _batch, _validate
from ._kernels import quaternion as _q
from ._kernels import so3 as _so3

F64 = NDArray[np.float64]

__all__ = [
    "rot_x",
    "rot_y",
    "rot_z",
    "hat",
    "vee",
    "is_rotation_matrix",
    "check_rotation_matrix",
    "orthonormalize",
    "orthogonality_error",
    "angle_between",
    "random",
]


def _elementary(angle: ArrayLike, axis: int) -> F64:
    af = _validate.floats([angle], 1) if isinstance(angle, (float, int)) else None
    if af is not None:
        return _validate.matrix(_so3.elementary_one(af[0], axis))
    return _so3.elementary(_validate.as_array(angle, "angle"), axis)


def rot_x(angle: ArrayLike) -> F64:
    r"""Rotation about the x axis (slide 7's :math:`R_x(\psi)`).

    .. math::

       R_x(a) = \begin{pmatrix} 1 & 0 & 0 \\ 0 & \cos a & -\sin a \\
                0 & \sin a & \cos a \end{pmatrix}

    Parameters
    ----------
    angle : array_like, shape (...)
        Rotation angle in radians (right-hand rule about +x).

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> rl.so3.rot_x(np.pi / 2) @ [0.0, 1.0, 0.0]  # exact at quarter turns
    array([0., 0., 1.])
    """
    return _elementary(angle, 0)


def rot_y(angle: ArrayLike) -> F64:
    r"""Rotation about the y axis (slide 5's :math:`R_y(\theta)`).

    .. math::

       R_y(a) = \begin{pmatrix} \cos a & 0 & \sin a \\ 0 & 1 & 0 \\
                -\sin a & 0 & \cos a \end{pmatrix}

    Parameters
    ----------
    angle : array_like, shape (...)
        Rotation angle in radians (right-hand rule about +y).

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> rl.so3.rot_y([0.0, np.pi]).shape
    (2, 3, 3)
    """
    return _elementary(angle, 1)


def rot_z(angle: ArrayLike) -> F64:
    r"""Rotation about the z axis (slide 5's :math:`R_z(\phi)`).

    .. math::

       R_z(a) = \begin{pmatrix} \cos a & -\sin a & 0 \\ \sin a & \cos a & 0 \\
                0 & 0 & 1 \end{pmatrix}

    Parameters
    ----------
    angle : array_like, shape (...)
        Rotation angle in radians (right-hand rule about +z).

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> np.round(rl.so3.rot_z(np.pi / 2) @ [1.0, 0.0, 0.0], 12)
    array([0., 1., 0.])
    """
    return _elementary(angle, 2)


def hat(v: ArrayLike) -> F64:
    r"""Skew-symmetric matrix :math:`S(v)` with :math:`S(v)\,w = v \times w`.

    .. math::

       S(v) = \begin{pmatrix} 0 & -v_3 & v_2 \\ v_3 & 0 & -v_1 \\
              -v_2 & v_1 & 0 \end{pmatrix}

    Parameters
    ----------
    v : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 3, 3)

    See Also
    --------
    vee : the inverse map.

    Examples
    --------
    >>> import rotlib as rl
    >>> rl.so3.hat([1.0, 2.0, 3.0]) @ [4.0, 5.0, 6.0]
    array([-3.,  6., -3.])
    """
    return _so3.hat(_validate.as_array(v, "v", (3,)))


def vee(S: ArrayLike) -> F64:
    r"""Vector of the skew-symmetric part of ``S``: the inverse of :func:`hat`.

    .. math::

       \operatorname{vee}(S) = \tfrac12 \begin{pmatrix} S_{32} - S_{23} \\
       S_{13} - S_{31} \\ S_{21} - S_{12} \end{pmatrix}

    Only the skew-symmetric part :math:`(S - S^\top)/2` is used, so
    ``vee(hat(v)) == v`` exactly and any symmetric part is ignored.

    Parameters
    ----------
    S : array_like, shape (..., 3, 3)

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> import rotlib as rl
    >>> rl.so3.vee(rl.so3.hat([1.0, -2.0, 0.5]))
    array([ 1. , -2. ,  0.5])
    """
    return _so3.vee(_validate.as_array(S, "S", (3, 3)))


def orthogonality_error(R: ArrayLike) -> F64:
    r"""Frobenius norm of :math:`R^\top R - I`: how far ``R`` is from orthogonal.

    Zero (up to rounding, ~1e-16) for a rotation; grows as products of
    rotations accumulate rounding error (slide 19).

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> float(rl.so3.orthogonality_error(2 * np.eye(3)))
    5.196152422706632
    """
    R = _validate.as_array(R, "R", (3, 3))
    G = np.matmul(np.swapaxes(R, -1, -2), R) - np.eye(3)
    return np.asarray(np.sqrt(np.einsum("...ij,...ij->...", G, G)))


def is_rotation_matrix(R: ArrayLike, atol: float | None = None) -> NDArray[np.bool_]:
    r"""Test :math:`\max_{ij} |(R^\top R - I)_{ij}| \le \mathrm{atol}` and :math:`\det R > 0`.

    This is the one rule by which rotlib accepts a rotation: the same test,
    with the same default tolerance, runs in :func:`check_rotation_matrix`
    and in every conversion that requires a rotation matrix (see the
    conventions page). For a matrix that passes, :math:`\det R = 1` to within
    about ``1.5 * atol``.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
    atol : float or None
        Tolerance on every entry of :math:`R^\top R - I`. ``None`` (the
        default) applies the rule for the input's dtype:
        :math:`\max(10^{-9}, 8\varepsilon)`, i.e. 1e-9 for float64 (and
        integers and lists), about 9.5e-7 for float32 and 7.8e-3 for
        float16. NaN, inf or a negative value raises.

    Returns
    -------
    ndarray of bool, shape (...)

    Raises
    ------
    ValueError
        If ``R`` has the wrong shape or contains NaN or infinity, or for a bad ``atol``.

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> rl.so3.is_rotation_matrix([np.eye(3), np.diag([1.0, 1.0, -1.0])])
    array([ True, False])
    >>> bool(rl.so3.is_rotation_matrix(np.eye(3, dtype=np.float16) * 1.02))
    False
    """
    arr = _validate.as_array(R, "R", (3, 3))
    tol = _validate.rotation_tolerance(R if isinstance(R, np.ndarray) else None) if atol is None \
        else _validate.as_tolerance(atol)
    return np.asarray(_validate.is_rotation(arr, tol))


def check_rotation_matrix(R: ArrayLike, atol: float | None = None, name: str = "R") -> F64:
    """Return ``R`` as a new float64 array, or raise if it is not a rotation.

    The test is :func:`is_rotation_matrix`'s, with the same default tolerance.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
    atol : float or None
        As in :func:`is_rotation_matrix` (``None``: the rule for the dtype).
    name : str
        The argument's name used in the error message.

    Returns
    -------
    ndarray, shape (..., 3, 3), float64, C-contiguous

    Raises
    ------
    ValueError
        Naming ``name`` and what is wrong: the shape, non-finite entries, the
        orthogonality error, or "determinant -1: a reflection".

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> rl.so3.check_rotation_matrix(np.diag([1, -1, 1]))
    Traceback (most recent call last):
        ...
    ValueError: R has determinant -1: a reflection, not a rotation
    """
    if not isinstance(name, str):
        raise ValueError(f"name must be a string, got {name!r}")
    tol = None if atol is None else _validate.as_tolerance(atol)
    return np.array(_validate.as_rotation_matrix(R, name, tol), order="C", copy=True)


def orthonormalize(R: ArrayLike, method: str = "svd") -> F64:
    r"""Project nearly orthogonal matrices back onto SO(3) (slide 19).

    ``"svd"``
        The nearest rotation in the Frobenius norm: with
        :math:`R = U \Sigma V^\top`,
        :math:`\hat R = U \operatorname{diag}(1, 1, \det U V^\top) V^\top`
        (Higham 1989). The best possible fix, and symmetric in the columns.
    ``"gram_schmidt"``
        Keep the direction of the first column, make the second orthogonal
        to it, and take the third as their cross product. Cheaper, but it
        favours the first column and does not give the nearest rotation.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Finite matrices of full rank (any scale, 1e-300 to 1e300 alike; they
        need not be close to a rotation, but the result is only meaningful
        when they are). A matrix counts as rank-deficient when its smallest
        singular value is at most ``1e-12`` times its largest (SVD), or its
        first two columns are that close to dependent (Gram-Schmidt).
    method : {"svd", "gram_schmidt"}

    Returns
    -------
    ndarray, shape (..., 3, 3)
        Rotation matrices (orthogonal to rounding, below 1e-15; determinant +1).

    Raises
    ------
    ValueError
        For an unknown ``method``, or a zero or rank-deficient matrix (which
        has no unique nearest rotation).

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> drifted = rl.so3.rot_z(0.3) + 1e-4 * np.arange(9).reshape(3, 3)
    >>> bool(rl.so3.is_rotation_matrix(rl.so3.orthonormalize(drifted)))
    True
    """
    _validate.as_choice(method, "method", ("svd", "gram_schmidt"))
    M = _validate.as_array(R, "R", (3, 3))
    kernel = _so3.orthonormalize_svd if method == "svd" else _so3.orthonormalize_gram_schmidt
    Q, ratio = _batch.arrays_pair(kernel, [M], [2], [(3, 3), ()])
    if method == "svd" and not (ratio > _RANK_TOL).all():
        raise ValueError(
            "R is zero or rank-deficient (smallest singular value <= 1e-12 x the largest): "
            "it has no unique nearest rotation"
        )
    if method == "gram_schmidt":
        if not (ratio >= 0).all():
            raise ValueError("R has a zero first column: Gram-Schmidt is undefined")
        if not (ratio > _RANK_TOL).all():
            raise ValueError("R has parallel first and second columns: Gram-Schmidt is undefined")
    return Q


_RANK_TOL = 1e-12


def angle_between(R1: ArrayLike, R2: ArrayLike) -> F64:
    r"""Geodesic angle between rotations: the angle of :math:`R_1^\top R_2`.

    .. math::

       \theta = \operatorname{atan2}\!\left(\tfrac12\lVert
       \operatorname{vee}(D - D^\top)\rVert,\ \tfrac12(\operatorname{tr} D - 1)
       \right), \qquad D = R_1^\top R_2

    The atan2 form keeps full precision at every angle; the textbook
    :math:`\arccos((\operatorname{tr} D - 1)/2)` loses half the digits near
    0 and :math:`\pi` (see the chapter on numerics).

    Parameters
    ----------
    R1, R2 : array_like, shape (..., 3, 3)
        Rotation matrices (the rule of :func:`is_rotation_matrix`:
        :math:`\max|R^\top R - I| \le \max(10^{-9}, 8\varepsilon)`, :math:`\det R > 0`);
        the batch shapes broadcast.

    Returns
    -------
    ndarray, shape (...)
        Angles in :math:`[0, \pi]`.

    Raises
    ------
    ValueError
        If either argument is not a rotation matrix.

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> R1 = rl.so3.rot_x(np.pi / 2)
    >>> R2 = rl.so3.rot_y(np.pi / 2)
    >>> float(np.degrees(rl.so3.angle_between(R1, R2)))  # slide 18
    120.0
    """
    A = _validate.as_rotation_matrix(R1, "R1")
    B = _validate.as_rotation_matrix(R2, "R2")
    batch = _validate.broadcast_batch(("R1", A, 2), ("R2", B, 2))
    return _batch.dispatch(_so3.relative_angle_one, _so3.relative_angle, [A, B], [2, 2], (), batch)


def random(size: int | tuple[int, ...] | None = None, rng: int | np.random.Generator | None = None) -> F64:
    r"""Rotations drawn uniformly from SO(3) (Haar measure).

    Draws quaternions from a 4-D standard normal distribution and
    normalizes them: the result is uniform on :math:`S^3`, so the rotations
    are uniform on SO(3) (Shoemake 1992, *Uniform random rotations*).

    Parameters
    ----------
    size : None, int or tuple of int
        Batch shape (non-negative). ``None`` returns a single ``(3, 3)`` matrix.
    rng : None, int or numpy.random.Generator
        Seed (non-negative) or generator, passed to :func:`numpy.random.default_rng`.

    Returns
    -------
    ndarray, shape (\*size, 3, 3)

    Examples
    --------
    >>> import rotlib as rl
    >>> R = rl.so3.random(5, rng=0)
    >>> R.shape, bool(rl.so3.is_rotation_matrix(R).all())
    ((5, 3, 3), True)
    """
    shape = _validate.as_size(size, "size")
    gen = _validate.as_rng(rng, "rng")
    q = gen.standard_normal(shape + (4,))
    # A draw of exactly zero has probability zero; guard anyway.
    zero = ~(np.einsum("...i,...i->...", q, q) > 0)
    if zero.any():
        q[zero] = [1.0, 0.0, 0.0, 0.0]
    return _q.to_matrix(q)
