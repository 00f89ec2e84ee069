"""Tests for rotlib.quaternion (scalar-first, Hamilton product)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import rotlib as rl

from .rotlib_helpers import (
    EPS_TOL,
    PI,
    ULP,
    angles_0_pi,
    max_abs,
    quat_dist_up_to_sign,
    quat_rotation_angle,
    random_unit_quats,
    ref_hamilton,
    ref_quat_to_matrix,
    ref_rodrigues,
    rotation_angle_error,
    rotation_matrices,
    rotvecs,
    unit_axes,
    unit_quaternions,
)

qt = rl.quaternion

ONE = np.array([1.0, 0, 0, 0])
I_ = np.array([0, 1.0, 0, 0])
J_ = np.array([0, 0, 1.0, 0])
K_ = np.array([0, 0, 0, 1.0])

any_quats = st.tuples(*[st.floats(-10, 10)] * 4).map(np.array).filter(
    lambda q: np.linalg.norm(q) > 1e-3
)


def test_identity():
    np.testing.assert_array_equal(qt.identity(), ONE)
    assert qt.identity().dtype == np.float64


@pytest.mark.parametrize(
    "a, b, expected",
    [
        (I_, J_, K_),
        (J_, K_, I_),
        (K_, I_, J_),
        (J_, I_, -K_),
        (K_, J_, -I_),
        (I_, K_, -J_),
        (I_, I_, -ONE),
        (J_, J_, -ONE),
        (K_, K_, -ONE),
        (ONE, I_, I_),
    ],
    ids=["ij=k", "jk=i", "ki=j", "ji=-k", "kj=-i", "ik=-j", "ii", "jj", "kk", "1i"],
)
def test_hamilton_table(a, b, expected):
    np.testing.assert_array_equal(qt.multiply(a, b), expected)


def test_ijk_is_minus_one():
    np.testing.assert_array_equal(qt.multiply(qt.multiply(I_, J_), K_), -ONE)


@given(p=any_quats, q=any_quats)
def test_multiply_matches_slide_formula(p, q):
    np.testing.assert_allclose(qt.multiply(p, q), ref_hamilton(p, q), rtol=1e-14, atol=1e-13)


@given(p=unit_quaternions(), q=unit_quaternions(), r=unit_quaternions())
def test_multiply_associative_and_unit(p, q, r):
    assert max_abs(qt.multiply(qt.multiply(p, q), r), qt.multiply(p, qt.multiply(q, r))) <= 1e-15 * 4
    assert abs(np.linalg.norm(qt.multiply(p, q)) - 1) <= 1e-15 * 2


@given(p=unit_quaternions(), q=unit_quaternions())
def test_matrix_is_homomorphism(p, q):
    """R(p q) = R(p) R(q)."""
    assert max_abs(qt.to_matrix(qt.multiply(p, q)), qt.to_matrix(p) @ qt.to_matrix(q)) <= EPS_TOL


@given(q=unit_quaternions())
def test_to_matrix_matches_reference(q):
    R = qt.to_matrix(q)
    assert R.shape == (3, 3)
    assert max_abs(R, ref_quat_to_matrix(q)) <= EPS_TOL
    assert max_abs(qt.to_matrix(-q), R) <= EPS_TOL


@given(q=any_quats)
def test_to_matrix_normalizes(q):
    assert max_abs(qt.to_matrix(q), ref_quat_to_matrix(q)) <= EPS_TOL


@given(q=unit_quaternions(), v=st.tuples(*[st.floats(-10, 10)] * 3).map(np.array))
def test_rotate_is_matrix_and_sandwich(q, v):
    out = qt.rotate(q, v)
    assert out.shape == (3,)
    scale = max(1.0, float(np.max(np.abs(v))))
    assert max_abs(out, qt.to_matrix(q) @ v) <= EPS_TOL * scale
    P = np.concatenate([[0.0], v])
    sandwich = ref_hamilton(ref_hamilton(q, P), q * [1, -1, -1, -1])
    assert max_abs(out, sandwich[1:]) <= EPS_TOL * scale


def test_rotate_broadcasts(rng):
    q = random_unit_quats(rng, 6).reshape(2, 3, 4)
    v = rng.normal(size=(5, 1, 1, 3))
    out = qt.rotate(q, v)
    assert out.shape == (5, 2, 3, 3)
    expected = np.einsum("...ij,...j->...i", qt.to_matrix(q), v)
    assert max_abs(out, expected) <= EPS_TOL * 4
    assert qt.rotate(q[0, 0], rng.normal(size=(7, 3))).shape == (7, 3)


@given(q=any_quats)
def test_conjugate_inverse_normalize(q):
    c = qt.conjugate(q)
    np.testing.assert_array_equal(c, q * [1, -1, -1, -1])
    inv = qt.inverse(q)
    np.testing.assert_allclose(qt.multiply(q, inv), ONE, rtol=0, atol=1e-15 * 4)
    np.testing.assert_allclose(qt.multiply(inv, q), ONE, rtol=0, atol=1e-15 * 4)
    n = qt.normalize(q)
    assert abs(np.linalg.norm(n) - 1) <= 2e-16 * 2
    np.testing.assert_allclose(n, q / np.linalg.norm(q), rtol=0, atol=1e-15)


@pytest.mark.parametrize("scale", [1e-200, 1e-160, 1e160, 1e200])
def test_normalize_extreme_magnitudes(scale):
    q = np.array([1.0, -2.0, 3.0, -4.0]) * scale
    expected = np.array([1.0, -2.0, 3.0, -4.0]) / math.sqrt(30)
    np.testing.assert_allclose(qt.normalize(q), expected, rtol=0, atol=1e-15)
    assert max_abs(qt.to_matrix(q), ref_quat_to_matrix(expected)) <= EPS_TOL


@given(q=unit_quaternions())
def test_canonical(q):
    c = qt.canonical(q)
    assert c[0] >= 0
    assert quat_dist_up_to_sign(c, q) <= 1e-15
    np.testing.assert_allclose(qt.canonical(c), c, rtol=0, atol=1e-15)


def test_canonical_batch():
    q = np.array([[-0.5, 0.5, 0.5, 0.5], [0.5, -0.5, 0.5, 0.5], [-1.0, 0, 0, 0]])
    out = qt.canonical(q)
    assert np.all(out[:, 0] >= 0)
    np.testing.assert_allclose(out[0], -q[0])
    np.testing.assert_allclose(out[1], q[1])
    np.testing.assert_allclose(out[2], ONE)


@given(k=unit_axes(), a=st.one_of(angles_0_pi, st.floats(-2 * PI, 2 * PI)))
def test_from_axis_angle_formula(k, a):
    q = qt.from_axis_angle(k, a)
    expected = np.concatenate([[math.cos(a / 2)], math.sin(a / 2) * k])
    assert max_abs(q, expected) <= 1e-15 * 2
    assert max_abs(qt.to_matrix(q), ref_rodrigues(k, a)) <= EPS_TOL


def test_from_axis_angle_normalizes_axis_and_zero_axis_zero_angle():
    a = qt.from_axis_angle([0, 0, 5.0], PI / 3)
    np.testing.assert_allclose(a, [math.cos(PI / 6), 0, 0, math.sin(PI / 6)], atol=1e-16)
    np.testing.assert_array_equal(qt.from_axis_angle([0, 0, 0], 0.0), ONE)


@given(q=unit_quaternions())
def test_to_axis_angle_round_trip(q):
    k, a = qt.to_axis_angle(q)
    assert 0.0 <= a <= PI
    assert abs(np.linalg.norm(k) - 1) <= 1e-15
    assert max_abs(qt.to_matrix(qt.from_axis_angle(k, a)), qt.to_matrix(q)) <= EPS_TOL
    assert quat_dist_up_to_sign(qt.from_axis_angle(k, a), q) <= EPS_TOL


def test_to_axis_angle_identity_convention():
    for q in (ONE, -ONE):
        k, a = qt.to_axis_angle(q)
        np.testing.assert_array_equal(k, [1.0, 0, 0])
        assert a == 0.0


@given(R=rotation_matrices())
def test_matrix_round_trip(R):
    q = qt.from_matrix(R)
    assert q.shape == (4,)
    assert abs(np.linalg.norm(q) - 1) <= 1e-15
    assert max_abs(qt.to_matrix(q), R) <= EPS_TOL


@given(q=unit_quaternions())
def test_quaternion_round_trip(q):
    assert quat_dist_up_to_sign(qt.from_matrix(ref_quat_to_matrix(q)), q) <= EPS_TOL


@given(v=rotvecs())
def test_rotvec_round_trip(v):
    q = qt.from_rotvec(v)
    a = np.linalg.norm(v)
    assert max_abs(qt.to_matrix(q), np.eye(3) if a == 0 else ref_rodrigues(v / a, a)) <= EPS_TOL
    back = qt.to_rotvec(q)
    if a < PI - 1e-9:
        assert max_abs(back, v) <= EPS_TOL
    else:
        assert min(max_abs(back, v), max_abs(back, -v)) <= EPS_TOL
    assert np.linalg.norm(qt.to_rotvec(-q)) <= PI + 1e-15


@given(p=unit_quaternions(), q=unit_quaternions())
def test_angle_between(p, q):
    a = qt.angle_between(p, q)
    assert 0.0 <= a <= PI
    for s1 in (1, -1):
        for s2 in (1, -1):
            assert abs(qt.angle_between(s1 * p, s2 * q) - a) <= 1e-15 * 4
    assert abs(a - quat_rotation_angle(p, q)) <= EPS_TOL
    assert abs(a - rotation_angle_error(ref_quat_to_matrix(p), ref_quat_to_matrix(q))) <= EPS_TOL
    assert abs(qt.angle_between(q, p) - a) <= 1e-15 * 2


@pytest.mark.parametrize("a", [1e-5, 1e-9, 1e-13, 1e-250])
def test_angle_between_small_relative_accuracy(a):
    q = np.array([math.cos(a / 2), 0, math.sin(a / 2), 0])
    assert qt.angle_between(ONE, q) == pytest.approx(a, rel=1e-9)


@pytest.mark.parametrize("shape", [(5,), (2, 3)])
def test_batches(shape, rng):
    n = math.prod(shape)
    q = random_unit_quats(rng, n).reshape(*shape, 4)
    p = random_unit_quats(rng, n).reshape(*shape, 4)
    pq = qt.multiply(p, q)
    assert pq.shape == (*shape, 4)
    assert max_abs(pq, ref_hamilton(p, q)) <= 1e-15 * 4
    R = qt.to_matrix(q)
    assert R.shape == (*shape, 3, 3)
    back = qt.from_matrix(R)
    assert back.shape == (*shape, 4)
    assert np.max(quat_dist_up_to_sign(back, q)) <= EPS_TOL
    assert qt.angle_between(p, q).shape == shape
    k, a = qt.to_axis_angle(q)
    assert k.shape == (*shape, 3) and a.shape == shape
    assert qt.canonical(q).shape == (*shape, 4)
    assert qt.multiply(p, q[(0,) * len(shape)]).shape == (*shape, 4)


def test_inputs_are_float64_from_lists_ints_float32():
    for q in ([1, 0, 0, 0], (0, 0, 0, 2), np.array([1, 1, 1, 1], dtype=np.int32),
              np.array([0.5, 0.5, 0.5, 0.5], dtype=np.float32)):
        for f in (qt.normalize, qt.canonical, qt.conjugate, qt.inverse, qt.to_matrix):
            assert f(q).dtype == np.float64, f
    assert qt.multiply([1, 0, 0, 0], [0, 1, 0, 0]).dtype == np.float64
    assert qt.rotate([1, 0, 0, 0], [1, 2, 3]).dtype == np.float64


@given(qs=st.lists(unit_quaternions(), min_size=1, max_size=8))
def test_mixed_batch_conversions(qs):
    """Adversarial and generic quaternions in ONE vectorized call: masks must be per element."""
    q = np.array(qs)
    R = qt.to_matrix(q)
    assert max_abs(R, np.stack([ref_quat_to_matrix(x) for x in q])) <= EPS_TOL
    back = qt.from_matrix(R)
    assert np.max(quat_dist_up_to_sign(back, q)) <= EPS_TOL
    v = qt.to_rotvec(q)
    assert np.all(np.linalg.norm(v, axis=-1) <= PI + 1e-15)
    assert max_abs(qt.to_matrix(qt.from_rotvec(v)), R) <= EPS_TOL
    k, a = qt.to_axis_angle(q)
    assert max_abs(qt.to_matrix(qt.from_axis_angle(k, a)), R) <= EPS_TOL
    for i, x in enumerate(q):  # batch result == element-wise result
        assert max_abs(back[i], qt.from_matrix(R[i])) <= ULP
        assert max_abs(v[i], qt.to_rotvec(x)) <= ULP
