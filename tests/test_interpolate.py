"""Tests for rotlib.interpolate: slerp, nlerp and the naive lerp_matrix."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import rotlib as rl

from .rotlib_helpers import (
    EPS_TOL,
    max_abs,
    quat_dist_up_to_sign,
    quat_rotation_angle,
    random_unit_quats,
    ref_hamilton,
    ref_quat_to_matrix,
    unit_quaternions,
)

ip = rl.interpolate
qt = rl.quaternion

ts = st.floats(0.0, 1.0)


def _short(q0, q1):
    """q1 flipped into q0's hemisphere."""
    return q1 if np.dot(q0, q1) >= 0 else -q1


@pytest.mark.parametrize("f", [ip.slerp, ip.nlerp], ids=["slerp", "nlerp"])
@given(q0=unit_quaternions(), q1=unit_quaternions())
def test_endpoints(f, q0, q1):
    assert max_abs(f(q0, q1, 0.0), q0) <= 1e-15 * 2
    end = f(q0, q1, 1.0)
    if abs(np.dot(q0, q1)) <= 1e-15:  # a quarter turn apart: both signs are equally short
        assert min(max_abs(end, q1), max_abs(end, -q1)) <= 1e-15 * 2
    else:
        assert max_abs(end, _short(q0, q1)) <= 1e-15 * 2
    assert max_abs(f(q0, q1, 1.0, shortest=False), q1) <= 1e-15 * 2


@pytest.mark.parametrize("f", [ip.slerp, ip.nlerp], ids=["slerp", "nlerp"])
@given(q0=unit_quaternions(), q1=unit_quaternions(), t=ts)
def test_unit_norm_and_on_geodesic(f, q0, q1, t):
    q = f(q0, q1, t)
    assert abs(np.linalg.norm(q) - 1) <= 1e-15 * 2
    # the result lies on the shortest arc: angles add up
    total = quat_rotation_angle(q0, q1)
    a0, a1 = quat_rotation_angle(q0, q), quat_rotation_angle(q, q1)
    assert abs(a0 + a1 - total) <= EPS_TOL, (a0, a1, total)


@given(q0=unit_quaternions(), q1=unit_quaternions())
def test_slerp_constant_angular_speed(q0, q1):
    t = np.linspace(0.0, 1.0, 11)
    qs = ip.slerp(q0, q1, t)
    assert qs.shape == (11, 4)
    steps = quat_rotation_angle(qs[:-1], qs[1:])
    total = quat_rotation_angle(q0, q1)
    np.testing.assert_allclose(steps, total / 10, rtol=0, atol=EPS_TOL)
    # also in rotlib's own metric
    np.testing.assert_allclose(qt.angle_between(qs[:-1], qs[1:]), total / 10, rtol=0, atol=EPS_TOL)


@given(q0=unit_quaternions(), q1=unit_quaternions(), t=ts)
def test_slerp_closed_form(q0, q1, t):
    """slerp(q0, q1, t) = sin((1-t)W)/sin W q0 + sin(tW)/sin W q1 (slide 26), well-conditioned W."""
    q1s = _short(q0, q1)
    W = math.acos(min(1.0, float(np.dot(q0, q1s))))
    if W < 1e-3:
        return
    expected = (math.sin((1 - t) * W) * q0 + math.sin(t * W) * q1s) / math.sin(W)
    assert max_abs(ip.slerp(q0, q1, t), expected) <= 1e-14 / math.sin(W) + 1e-15


@pytest.mark.parametrize("f", [ip.slerp, ip.nlerp], ids=["slerp", "nlerp"])
@given(q0=unit_quaternions(), q1=unit_quaternions())
def test_midpoint_is_normalized_sum(f, q0, q1):
    """The midpoint of the arc q0 -> q1 is (q0 + q1)/|q0 + q1|; shortest=False keeps q1's sign."""
    for shortest, target in ((True, _short(q0, q1)), (False, q1)):
        if shortest and abs(np.dot(q0, q1)) < 1e-9:
            continue  # a half turn apart: which sign is "shortest" is decided by rounding
        s = q0 + target
        n = np.linalg.norm(s)
        if n < 1e-3:
            continue
        assert max_abs(f(q0, q1, 0.5, shortest=shortest), s / n) <= EPS_TOL


def test_nlerp_is_normalized_lerp(rng):
    q0, q1 = random_unit_quats(rng, 2)
    q1 = _short(q0, q1)
    for t in (0.1, 0.5, 0.9):
        lin = (1 - t) * q0 + t * q1
        np.testing.assert_allclose(ip.nlerp(q0, q1, t), lin / np.linalg.norm(lin), atol=1e-15)


def test_nlerp_midpoint_equals_slerp_midpoint(rng):
    q0, q1 = random_unit_quats(rng, 2)
    assert quat_dist_up_to_sign(ip.nlerp(q0, q1, 0.5), ip.slerp(q0, q1, 0.5)) <= 1e-15 * 2


def test_nlerp_is_not_constant_speed():
    q0 = np.array([1.0, 0, 0, 0])
    q1 = np.array([math.cos(1.4), 0, 0, math.sin(1.4)])  # rotation by 2.8 rad
    qs = ip.nlerp(q0, q1, np.linspace(0, 1, 5))
    steps = quat_rotation_angle(qs[:-1], qs[1:])
    assert np.ptp(steps) > 1e-2  # visibly non-uniform: why slerp exists


# ---------------------------------------------------------------- broadcasting of t
@pytest.mark.parametrize("f", [ip.slerp, ip.nlerp], ids=["slerp", "nlerp"])
def test_t_broadcasting(f, rng):
    q = random_unit_quats(rng, 12)
    q0, q1 = q[0], q[1]
    assert f(q0, q1, np.linspace(0, 1, 50)).shape == (50, 4)
    assert f(q0, q1, 0.3).shape == (4,)
    assert f(q0, q1, np.zeros((2, 3))).shape == (2, 3, 4)
    Q0, Q1 = q[:5], q[5:10]
    assert f(Q0, Q1, 0.3).shape == (5, 4)
    assert f(Q0, Q1, np.linspace(0, 1, 5)).shape == (5, 4)
    assert f(q[:3], q[3:6], np.linspace(0, 1, 2)[:, None]).shape == (2, 3, 4)
    assert f(q[:6].reshape(2, 3, 4), q1, np.full((2, 3), 0.5)).shape == (2, 3, 4)
    # element-wise consistency of the broadcast result
    out = f(q[:3], q[3:6], np.array([[0.0], [0.25], [1.0]]))
    for i, t in enumerate([0.0, 0.25, 1.0]):
        for j in range(3):
            assert max_abs(out[i, j], f(q[j], q[3 + j], t)) <= 1e-15 * 2


def test_slerp_batch_elementwise(rng):
    q0 = random_unit_quats(rng, 6).reshape(2, 3, 4)
    q1 = random_unit_quats(rng, 6).reshape(2, 3, 4)
    t = rng.uniform(size=(2, 3))
    out = ip.slerp(q0, q1, t)
    for idx in np.ndindex(2, 3):
        assert max_abs(out[idx], ip.slerp(q0[idx], q1[idx], t[idx])) <= 1e-15 * 2


# ---------------------------------------------------------------- lerp_matrix
def test_lerp_matrix_endpoints_and_failure(rng):
    R0 = ref_quat_to_matrix(random_unit_quats(rng, 1)[0])
    R1 = ref_quat_to_matrix(random_unit_quats(rng, 1)[0])
    np.testing.assert_allclose(ip.lerp_matrix(R0, R1, 0.0), R0, atol=1e-16)
    np.testing.assert_allclose(ip.lerp_matrix(R0, R1, 1.0), R1, atol=1e-16)
    mid = ip.lerp_matrix(R0, R1, 0.5)
    np.testing.assert_allclose(mid, 0.5 * (R0 + R1), atol=1e-16)
    # the naive average of identity and a half turn is singular: not a rotation (slide 26)
    half = ip.lerp_matrix(np.eye(3), np.diag([1.0, -1.0, -1.0]), 0.5)
    assert not rl.so3.is_rotation_matrix(half)
    assert abs(np.linalg.det(half)) <= 1e-16
    out = ip.lerp_matrix(R0, R1, np.linspace(0, 1, 7))
    assert out.shape == (7, 3, 3)
    assert not rl.so3.is_rotation_matrix(out[3]) or np.allclose(R0, R1)


@given(q=unit_quaternions(), t=ts)
def test_slerp_between_equal_is_exact(q, t):
    out = ip.slerp(q, q, t)
    assert np.all(np.isfinite(out))
    assert max_abs(out, q) <= 1e-15
    assert max_abs(ip.nlerp(q, q, t), q) <= 1e-15


@given(q=unit_quaternions(), t=ts)
def test_slerp_q_to_minus_q(q, t):
    out = ip.slerp(q, -q, t)
    assert np.all(np.isfinite(out))
    assert abs(np.linalg.norm(out) - 1) <= 1e-15 * 2
    assert max_abs(out, q) <= 1e-15  # shortest: -q is q, the path is constant
    long = ip.slerp(q, -q, t, shortest=False)
    assert np.all(np.isfinite(long))
    assert abs(np.linalg.norm(long) - 1) <= 1e-15 * 2


@pytest.mark.parametrize("eps", [1e-6, 1e-9, 1e-12, 1e-15, 1e-300])
def test_slerp_nearly_equal(eps):
    """No division by a tiny sin(W): result finite, unit, on the arc at fraction t."""
    q0 = np.array([0.5, -0.5, 0.5, 0.5])
    k = np.array([1.0, -1.0, 1.0]) / math.sqrt(3)

    def turn(a):  # quaternion of a rotation by a about k
        return np.concatenate([[math.cos(a / 2)], math.sin(a / 2) * k])

    q1 = ref_hamilton(q0, turn(eps))
    t = np.linspace(0, 1, 5)
    out = ip.slerp(q0, q1, t)
    assert np.all(np.isfinite(out))
    np.testing.assert_allclose(np.linalg.norm(out, axis=-1), 1.0, rtol=0, atol=4e-16)
    expected = np.stack([ref_quat_to_matrix(ref_hamilton(q0, turn(x * eps))) for x in t])
    assert max_abs(qt.to_matrix(out), expected) <= EPS_TOL
    assert max_abs(out[0], q0) <= 4e-16
