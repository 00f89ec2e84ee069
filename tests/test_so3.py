"""Unit and property tests for rotlib.so3 (rotation matrices, the hub)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import rotlib as rl

from .rotlib_helpers import (
    PI,
    max_abs,
    random_rotations,
    ref_rot,
    rotation_angle_error,
    rotation_matrices,
    unit_axes,
)

so3 = rl.so3

angles = st.one_of(
    st.floats(-4 * PI, 4 * PI, allow_nan=False),
    st.sampled_from([0.0, PI, -PI, PI / 2, 1e-300, -1e-12]),
)


# ---------------------------------------------------------------- elementary rotations
@pytest.mark.parametrize("name", ["x", "y", "z"])
@given(a=angles)
def test_elementary_rotation_matches_reference(name, a):
    R = getattr(so3, f"rot_{name}")(a)
    assert R.shape == (3, 3)
    assert R.dtype == np.float64
    assert max_abs(R, ref_rot(name, a)) <= 1e-15


def test_right_handed_active():
    ex, ey, ez = np.eye(3)
    np.testing.assert_allclose(so3.rot_z(PI / 2) @ ex, ey, atol=1e-15)
    np.testing.assert_allclose(so3.rot_x(PI / 2) @ ey, ez, atol=1e-15)
    np.testing.assert_allclose(so3.rot_y(PI / 2) @ ez, ex, atol=1e-15)


@pytest.mark.parametrize("shape", [(), (5,), (2, 3)])
@pytest.mark.parametrize("name", ["x", "y", "z"])
def test_elementary_rotation_batches(name, shape, rng):
    a = rng.uniform(-PI, PI, size=shape)
    R = getattr(so3, f"rot_{name}")(a)
    assert R.shape == (*shape, 3, 3)
    flat_a = np.reshape(a, -1)
    flat_R = R.reshape(-1, 3, 3)
    for ai, Ri in zip(flat_a, flat_R, strict=True):
        assert max_abs(Ri, ref_rot(name, ai)) <= 1e-15


def test_elementary_rotation_int_and_list_input():
    R = so3.rot_z([0, 1])
    assert R.dtype == np.float64 and R.shape == (2, 3, 3)
    assert max_abs(R[1], ref_rot("z", 1.0)) <= 1e-15
    R32 = so3.rot_x(np.float32(0.5))
    assert R32.dtype == np.float64


# ---------------------------------------------------------------- hat / vee
@given(a=st.tuples(*[st.floats(-10, 10)] * 3), b=st.tuples(*[st.floats(-10, 10)] * 3))
def test_hat_is_cross_product(a, b):
    a, b = np.array(a), np.array(b)
    S = so3.hat(a)
    assert S.shape == (3, 3)
    np.testing.assert_allclose(S @ b, np.cross(a, b), rtol=0, atol=1e-12)
    np.testing.assert_array_equal(S, -S.T)


@given(a=st.tuples(*[st.floats(-10, 10)] * 3))
def test_vee_inverts_hat(a):
    a = np.array(a)
    np.testing.assert_array_equal(so3.vee(so3.hat(a)), a)


def test_vee_uses_skew_part(rng):
    v = rng.normal(size=3)
    A = rng.normal(size=(3, 3))
    sym = A + A.T
    np.testing.assert_allclose(so3.vee(so3.hat(v) + sym), v, rtol=0, atol=1e-14)


def test_hat_vee_batches(rng):
    v = rng.normal(size=(2, 3, 3))
    S = so3.hat(v)
    assert S.shape == (2, 3, 3, 3)
    np.testing.assert_allclose(so3.vee(S), v, atol=0)
    w = rng.normal(size=(2, 3, 3))
    np.testing.assert_allclose(
        np.einsum("...ij,...j->...i", S, w), np.cross(v, w), rtol=0, atol=1e-14
    )


# ---------------------------------------------------------------- predicates
def test_is_rotation_matrix_basic(rng):
    Rs = random_rotations(rng, 5)
    assert so3.is_rotation_matrix(np.eye(3))
    out = so3.is_rotation_matrix(Rs)
    assert out.shape == (5,) and out.dtype == bool and out.all()
    bad = np.stack([np.diag([1.0, 1.0, -1.0]), 2 * np.eye(3), np.ones((3, 3)), Rs[0] + 1e-6, Rs[1]])
    np.testing.assert_array_equal(
        so3.is_rotation_matrix(bad), [False, False, False, False, True]
    )
    assert so3.is_rotation_matrix(Rs[0] + 1e-6, atol=1e-4)
    assert so3.is_rotation_matrix(Rs.reshape(5, 1, 3, 3)).shape == (5, 1)


def test_check_rotation_matrix_returns_float64():
    out = so3.check_rotation_matrix([[1, 0, 0], [0, 1, 0], [0, 0, 1]])
    assert isinstance(out, np.ndarray) and out.dtype == np.float64
    np.testing.assert_array_equal(out, np.eye(3))


def test_orthogonality_error():
    assert so3.orthogonality_error(np.eye(3)) == 0.0
    np.testing.assert_allclose(so3.orthogonality_error(2 * np.eye(3)), math.sqrt(27), rtol=1e-15)


# ---------------------------------------------------------------- group axioms
@given(R1=rotation_matrices(), R2=rotation_matrices(), R3=rotation_matrices())
def test_group_axioms(R1, R2, R3):
    # closure
    assert so3.is_rotation_matrix(R1 @ R2)
    # associativity
    assert max_abs((R1 @ R2) @ R3, R1 @ (R2 @ R3)) <= 1e-14
    # inverse is the transpose; identity
    assert max_abs(R1.T @ R1, np.eye(3)) <= 1e-14
    assert abs(np.linalg.det(R1) - 1) <= 1e-14


# ---------------------------------------------------------------- orthonormalize
@pytest.mark.parametrize("method", ["svd", "gram_schmidt"])
def test_orthonormalize_keeps_rotations(method, rng):
    Rs = random_rotations(rng, 20)
    out = so3.orthonormalize(Rs, method=method)
    assert out.shape == Rs.shape
    assert max_abs(out, Rs) <= 1e-14


@pytest.mark.parametrize("method", ["svd", "gram_schmidt"])
def test_orthonormalize_repairs_drift(method, rng):
    Rs = random_rotations(rng, 20)
    noisy = Rs + 1e-6 * rng.normal(size=Rs.shape)
    out = so3.orthonormalize(noisy, method=method)
    assert np.max(so3.orthogonality_error(out)) <= 1e-14
    assert np.all(np.abs(np.linalg.det(out) - 1) <= 1e-14)
    assert np.max(rotation_angle_error(out, Rs)) <= 1e-5


def test_orthonormalize_svd_is_nearest_rotation(rng):
    Rs = random_rotations(rng, 10)
    noisy = Rs + 1e-3 * rng.normal(size=Rs.shape)
    U, _, Vt = np.linalg.svd(noisy)
    D = np.ones((10, 3))
    D[:, 2] = np.sign(np.linalg.det(U @ Vt))
    expected = np.einsum("nij,nj,njk->nik", U, D, Vt)
    assert max_abs(so3.orthonormalize(noisy, method="svd"), expected) <= 1e-14


def test_orthonormalize_default_is_svd(rng):
    noisy = random_rotations(rng, 4) + 1e-3 * rng.normal(size=(4, 3, 3))
    np.testing.assert_array_equal(so3.orthonormalize(noisy), so3.orthonormalize(noisy, "svd"))


def test_gram_schmidt_column_order(rng):
    A = random_rotations(rng, 1)[0] + 1e-2 * rng.normal(size=(3, 3))
    out = so3.orthonormalize(A, method="gram_schmidt")
    c0 = A[:, 0] / np.linalg.norm(A[:, 0])
    np.testing.assert_allclose(out[:, 0], c0, rtol=0, atol=1e-15)
    # second column lies in span(a0, a1) on the same side as a1
    n = np.cross(A[:, 0], A[:, 1])
    assert abs(out[:, 1] @ n) <= 1e-14
    assert out[:, 1] @ A[:, 1] > 0
    np.testing.assert_allclose(out[:, 2], np.cross(out[:, 0], out[:, 1]), atol=1e-15)


def test_orthonormalize_does_not_mutate(rng):
    A = random_rotations(rng, 3) + 1e-3
    A0 = A.copy()
    so3.orthonormalize(A, "svd")
    so3.orthonormalize(A, "gram_schmidt")
    np.testing.assert_array_equal(A, A0)


# ---------------------------------------------------------------- angle_between
@given(R1=rotation_matrices(), R2=rotation_matrices())
def test_angle_between_properties(R1, R2):
    a = so3.angle_between(R1, R2)
    assert 0.0 <= a <= PI
    assert abs(a - so3.angle_between(R2, R1)) <= 1e-15
    assert abs(a - rotation_angle_error(R1, R2)) <= 1e-14
    assert so3.angle_between(R1, R1) <= 1e-15


@given(k=unit_axes(), a=st.floats(-PI, PI))
def test_angle_between_identity_and_axis_rotation(k, a):
    from .rotlib_helpers import ref_rodrigues

    R = ref_rodrigues(k, a)
    got = so3.angle_between(np.eye(3), R)
    assert abs(got - abs(a)) <= 1e-14 * max(1.0, abs(a))


@pytest.mark.parametrize("a", [1e-6, 1e-10, 1e-14, 1e-200])
def test_angle_between_small_angles_relative_accuracy(a):
    """acos((tr-1)/2) loses everything below ~1e-8; the contract asks for stable formulas."""
    got = so3.angle_between(np.eye(3), ref_rot("x", a))
    assert got == pytest.approx(a, rel=1e-9)


def test_angle_between_broadcasts(rng):
    R1 = random_rotations(rng, 6).reshape(2, 3, 3, 3)
    R2 = random_rotations(rng, 3)
    out = so3.angle_between(R1, R2)
    assert out.shape == (2, 3)
    np.testing.assert_allclose(out, rotation_angle_error(R1, R2), rtol=0, atol=1e-14)
    assert so3.angle_between(R1, np.eye(3)).shape == (2, 3)


# ---------------------------------------------------------------- random
def test_random_shapes_and_validity():
    assert so3.random().shape == (3, 3)
    assert so3.random(5, rng=0).shape == (5, 3, 3)
    R = so3.random((2, 3), rng=1)
    assert R.shape == (2, 3, 3, 3) and R.dtype == np.float64
    assert so3.is_rotation_matrix(R).all()
    assert np.max(so3.orthogonality_error(R)) <= 1e-14


def test_random_reproducible():
    np.testing.assert_array_equal(so3.random(4, rng=7), so3.random(4, rng=7))
    g1, g2 = np.random.default_rng(3), np.random.default_rng(3)
    np.testing.assert_array_equal(so3.random(4, rng=g1), so3.random(4, rng=g2))
    assert not np.array_equal(so3.random(4, rng=7), so3.random(4, rng=8))


def test_random_is_haar_uniform():
    """Haar measure: E[tr R] = 0, E[tr^2] = 1, P(angle <= pi/2) = (pi/2 - 1)/pi."""
    R = so3.random(40000, rng=12345)
    tr = np.trace(R, axis1=-2, axis2=-1)
    assert abs(tr.mean()) < 0.03
    assert abs((tr**2).mean() - 1.0) < 0.05
    ang = rotation_angle_error(R, np.eye(3))
    assert abs(np.mean(ang <= PI / 2) - (PI / 2 - 1) / PI) < 0.01
    # no preferred direction of the rotated x axis
    assert np.max(np.abs(R[:, :, 0].mean(axis=0))) < 0.02
