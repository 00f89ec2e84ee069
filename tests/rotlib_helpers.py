"""Shared strategies and independent reference helpers for the rotlib tests.

Everything here that computes an *expected* value is written independently of
rotlib (explicit matrices, closed forms), so a test never checks rotlib against
itself. (A module of its own, not conftest.py: tests/test_site has a conftest.py
too, and ``from conftest import ...`` would be ambiguous.)
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

PI = math.pi
EPS_TOL = 1e-14  # max-abs threshold for round trips and oracle comparisons
# Batch versus element-wise results: a single rotation takes rotlib's Python-float fast
# path (rotlib/_single.py), a batch the NumPy kernels. libm and NumPy's SIMD sin, cos and
# atan2 may round differently, so the two agree to a few ulps of quantities of size <= pi.
ULP = 8 * float(2.0**-52)

PROPER = ("ZYZ", "ZXZ", "XYX", "XZX", "YXY", "YZY")
TAIT_BRYAN = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
ALL_SEQUENCES = PROPER + TAIT_BRYAN + tuple(s.lower() for s in PROPER + TAIT_BRYAN)


def is_proper(seq: str) -> bool:
    return seq[0].lower() == seq[2].lower()


# --------------------------------------------------------------------------
# Independent reference implementations
# --------------------------------------------------------------------------
def ref_rot(axis: str, a: float) -> np.ndarray:
    """Elementary active rotation about the x, y or z axis (slides 5 and 7)."""
    c, s = math.cos(a), math.sin(a)
    axis = axis.lower()
    if axis == "x":
        return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "y":
        return np.array([[c, 0, s], [0, 1.0, 0], [-s, 0, c]])
    if axis == "z":
        return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
    raise AssertionError(axis)


def ref_euler_matrix(angles, seq: str) -> np.ndarray:
    """Uppercase: intrinsic R_A(a1) R_B(a2) R_C(a3); lowercase: extrinsic R_c(a3) R_b(a2) R_a(a1)."""
    a1, a2, a3 = (float(x) for x in angles)
    if seq.isupper():
        return ref_rot(seq[0], a1) @ ref_rot(seq[1], a2) @ ref_rot(seq[2], a3)
    return ref_rot(seq[2], a3) @ ref_rot(seq[1], a2) @ ref_rot(seq[0], a1)


def ref_rodrigues(axis, angle) -> np.ndarray:
    k = np.asarray(axis, dtype=float)
    k = k / np.linalg.norm(k)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * (K @ K)


def ref_quat_to_matrix(q) -> np.ndarray:
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def ref_hamilton(p, q) -> np.ndarray:
    """Hamilton product (scalar first) written from the slide-20 formula."""
    p = np.asarray(p, dtype=float)
    q = np.asarray(q, dtype=float)
    p0, pv = p[..., :1], p[..., 1:]
    q0, qv = q[..., :1], q[..., 1:]
    w = p0 * q0 - np.sum(pv * qv, axis=-1, keepdims=True)
    v = p0 * qv + q0 * pv + np.cross(pv, qv)
    return np.concatenate([w, v], axis=-1)


def rotation_angle_error(R1, R2) -> np.ndarray:
    """Angle of R1^T R2, computed independently of rotlib.

    For rotations ||R1 - R2||_F = 2 sqrt(2) sin(theta / 2): asin of that is
    exact for small and medium angles. Near pi asin is ill-conditioned, so there
    theta = atan2(||R - R^T||_F / (2 sqrt 2), (tr R - 1) / 2) with R = R1^T R2.
    """
    R1 = np.asarray(R1, dtype=float)
    R2 = np.asarray(R2, dtype=float)
    R1, R2 = np.broadcast_arrays(R1, R2)
    d = np.sqrt(np.sum((R1 - R2) ** 2, axis=(-2, -1))) / (2.0 * math.sqrt(2.0))
    small = 2.0 * np.arcsin(np.clip(d, 0.0, 1.0))
    R = np.swapaxes(R1, -1, -2) @ R2
    s = np.sqrt(np.sum((R - np.swapaxes(R, -1, -2)) ** 2, axis=(-2, -1))) / (2.0 * math.sqrt(2.0))
    c = (np.trace(R, axis1=-2, axis2=-1) - 1.0) / 2.0
    big = np.arctan2(s, c)
    return np.where(d < 0.7, small, big)


def quat_rotation_angle(p, q) -> np.ndarray:
    """Rotation angle between unit quaternions p and q, independent of rotlib (sign-invariant)."""
    p = np.asarray(p, dtype=float)
    q = np.asarray(q, dtype=float)
    d = np.minimum(np.linalg.norm(p - q, axis=-1), np.linalg.norm(p + q, axis=-1))
    return 4.0 * np.arcsin(np.clip(d / 2.0, 0.0, 1.0))


def max_abs(a, b) -> float:
    return float(np.max(np.abs(np.asarray(a, dtype=float) - np.asarray(b, dtype=float))))


def quat_dist_up_to_sign(p, q) -> np.ndarray:
    """Elementwise max-abs distance of p to q or -q, whichever is nearer, per quaternion."""
    p = np.asarray(p, dtype=float)
    q = np.asarray(q, dtype=float)
    return np.minimum(np.max(np.abs(p - q), axis=-1), np.max(np.abs(p + q), axis=-1))


def wrap_angle(a) -> np.ndarray:
    """Wrap to (-pi, pi]."""
    a = np.asarray(a, dtype=float)
    return np.pi - np.mod(np.pi - a, 2 * np.pi)


def angle_diff(a, b) -> np.ndarray:
    return np.abs(wrap_angle(np.asarray(a, dtype=float) - np.asarray(b, dtype=float)))


def random_unit_quats(rng, n) -> np.ndarray:
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def random_rotations(rng, n) -> np.ndarray:
    return np.stack([ref_quat_to_matrix(q) for q in random_unit_quats(rng, n)])


# --------------------------------------------------------------------------
# Strategies
# --------------------------------------------------------------------------
SPECIAL_AXES = [
    (1.0, 0.0, 0.0),
    (0.0, 1.0, 0.0),
    (0.0, 0.0, 1.0),
    (-1.0, 0.0, 0.0),
    (0.0, -1.0, 0.0),
    (0.0, 0.0, -1.0),
    (1.0, -1.0, 1.0),
    (1.0, -1.0, 0.0),
    (0.0, 1.0, -1.0),
    (-1.0, 0.0, 1.0),
    (-1.0, -1.0, 1.0),
    (1.0, 1.0, -1.0),
    (-1.0, 1.0, 1.0),
    (1.0, 1.0, 1.0),
    (1.0, -2.0, 3.0),
    (1e-9, -1.0, 1e-9),
    (1.0, -1e-12, 1e-12),
]

SPECIAL_ANGLES = [
    0.0,
    1e-300,
    1e-12,
    1e-8,
    1e-4,
    PI / 2,
    PI - 1e-4,
    PI - 1e-8,
    PI - 1e-12,
    math.nextafter(PI, 0.0),
    PI,
]


def _normalize(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


finite_unit = st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False)


@st.composite
def unit_axes(draw):
    """Unit 3-vectors: coordinate axes, mixed-sign diagonals, near-axes and random."""
    if draw(st.booleans()):
        v = np.array(draw(st.sampled_from(SPECIAL_AXES)))
        signs = np.array(draw(st.tuples(*[st.sampled_from([-1.0, 1.0])] * 3)))
        v = v * signs
    else:
        v = np.array(draw(st.tuples(finite_unit, finite_unit, finite_unit)))
        if np.linalg.norm(v) < 1e-3:
            v = np.array([1.0, -1.0, 1.0])
    return _normalize(v)


angles_0_pi = st.one_of(
    st.sampled_from(SPECIAL_ANGLES),
    st.floats(0.0, PI, allow_nan=False),
)


@st.composite
def rotvecs(draw, max_angle=PI):
    k = draw(unit_axes())
    a = draw(angles_0_pi)
    return k * min(a, max_angle)


@st.composite
def unit_quaternions(draw):
    """Unit quaternions, both signs of w, incl. angle 0 and pi and mixed-sign axes."""
    if draw(st.booleans()):
        k = draw(unit_axes())
        a = draw(angles_0_pi)
        q = np.concatenate([[math.cos(a / 2)], math.sin(a / 2) * k])
        if draw(st.booleans()):
            q = -q
        return q
    v = np.array(draw(st.tuples(finite_unit, finite_unit, finite_unit, finite_unit)))
    n = np.linalg.norm(v)
    if n < 1e-3:
        v, n = np.array([0.5, -0.5, 0.5, -0.5]), 1.0
    return v / n


def rotation_matrices():
    return unit_quaternions().map(ref_quat_to_matrix)


def gimbal_offsets():
    return [10.0**-k for k in range(1, 13)] + [5e-8]


@st.composite
def euler_angles(draw, seq, allow_lock=True):
    """Angle triples for ``seq``: random, boundaries, and gimbal-lock neighbourhoods."""
    outer = st.one_of(
        st.floats(-PI, PI, allow_nan=False),
        st.sampled_from([0.0, PI, -PI, PI / 2, -PI / 2, 1e-12, PI - 1e-12, -PI + 1e-12, 3.0]),
        st.floats(-2 * PI, 2 * PI, allow_nan=False),
    )
    if is_proper(seq):
        special_mid = list(gimbal_offsets()) + [PI - d for d in gimbal_offsets()]
        locks = [0.0, PI]
        mid_range = st.floats(0.0, PI, allow_nan=False)
    else:
        special_mid = [PI / 2 - d for d in gimbal_offsets()] + [-PI / 2 + d for d in gimbal_offsets()]
        locks = [PI / 2, -PI / 2]
        mid_range = st.floats(-PI / 2, PI / 2, allow_nan=False)
    choices = [mid_range, st.sampled_from(special_mid)]
    if allow_lock:
        choices.append(st.sampled_from(locks))
    mid = draw(st.one_of(*choices))
    return np.array([draw(outer), mid, draw(outer)])
