"""Tests for rotlib.axis_angle: Rodrigues, from_matrix, exp / log."""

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
    SPECIAL_ANGLES,
    ULP,
    angles_0_pi,
    max_abs,
    random_rotations,
    ref_rodrigues,
    rotation_angle_error,
    rotation_matrices,
    rotvecs,
    unit_axes,
)

aa = rl.axis_angle


@given(k=unit_axes(), a=st.one_of(angles_0_pi, st.floats(-2 * PI, 2 * PI)))
def test_rodrigues_matches_reference(k, a):
    R = aa.to_matrix(k, a)
    assert R.shape == (3, 3) and R.dtype == np.float64
    assert max_abs(R, ref_rodrigues(k, a)) <= EPS_TOL


@given(k=unit_axes(), a=angles_0_pi, scale=st.sampled_from([1e-3, 0.5, 2.0, 1e6]))
def test_to_matrix_normalizes_axis(k, a, scale):
    assert max_abs(aa.to_matrix(scale * k, a), aa.to_matrix(k, a)) <= EPS_TOL


def test_zero_axis_zero_angle_is_identity():
    np.testing.assert_array_equal(aa.to_matrix([0, 0, 0], 0.0), np.eye(3))


def test_to_matrix_rotates_axis_fixed_and_right_handed():
    k = np.array([1.0, -1.0, 1.0]) / math.sqrt(3)
    R = aa.to_matrix(k, 1.234)
    np.testing.assert_allclose(R @ k, k, atol=1e-15)
    np.testing.assert_allclose(aa.to_matrix([0, 0, 1], PI / 2) @ [1, 0, 0], [0, 1, 0], atol=1e-16)


@given(R=rotation_matrices())
def test_from_matrix_round_trip(R):
    k, a = aa.from_matrix(R)
    assert k.shape == (3,) and np.shape(a) == ()
    assert 0.0 <= a <= PI
    assert abs(np.linalg.norm(k) - 1) <= 1e-15
    assert max_abs(aa.to_matrix(k, a), R) <= EPS_TOL


@given(k=unit_axes(), a=angles_0_pi)
def test_from_matrix_recovers_axis_angle(k, a):
    R = ref_rodrigues(k, a)
    k2, a2 = aa.from_matrix(R)
    assert abs(a2 - a) <= EPS_TOL
    assert max_abs(aa.to_matrix(k2, a2), R) <= EPS_TOL
    if 1e-6 < a < PI - 1e-6:  # axis well defined and unique
        assert max_abs(k2, k) <= 1e-9 / min(a, PI - a) + EPS_TOL
    elif a >= PI - 1e-15 or a == PI:
        assert min(max_abs(k2, k), max_abs(k2, -k)) <= EPS_TOL


def test_from_matrix_identity_axis_convention():
    k, a = aa.from_matrix(np.eye(3))
    np.testing.assert_array_equal(k, [1.0, 0.0, 0.0])
    assert a == 0.0
    v = aa.log(np.eye(3))
    np.testing.assert_array_equal(v, [0.0, 0.0, 0.0])


@given(v=rotvecs())
def test_exp_matches_rodrigues(v):
    a = np.linalg.norm(v)
    R = aa.exp(v)
    expected = np.eye(3) if a == 0 else ref_rodrigues(v / a, a)
    assert max_abs(R, expected) <= EPS_TOL


@given(R=rotation_matrices())
def test_exp_log_round_trip_matrix(R):
    v = aa.log(R)
    assert np.linalg.norm(v) <= PI + 1e-15
    assert max_abs(aa.exp(v), R) <= EPS_TOL


@given(v=rotvecs(max_angle=PI - 1e-9))
def test_log_exp_round_trip_vector(v):
    """Below pi the rotation vector is unique; log(exp(v)) == v."""
    assert max_abs(aa.log(aa.exp(v)), v) <= EPS_TOL


@given(v=rotvecs())
def test_log_at_pi_is_either_sign(v):
    w = aa.log(aa.exp(v))
    if np.linalg.norm(v) >= PI - 1e-15:
        assert min(max_abs(w, v), max_abs(w, -v)) <= EPS_TOL
    assert max_abs(aa.exp(w), aa.exp(v)) <= EPS_TOL


@pytest.mark.parametrize("shape", [(5,), (2, 3)])
def test_batches(shape, rng):
    R = random_rotations(rng, math.prod(shape)).reshape(*shape, 3, 3)
    R[(0,) * len(shape)] = np.eye(3)
    R[(1,) * len(shape)] = ref_rodrigues([1, -1, 1], PI)
    k, a = aa.from_matrix(R)
    assert k.shape == (*shape, 3) and a.shape == shape
    assert max_abs(aa.to_matrix(k, a), R) <= EPS_TOL
    v = aa.log(R)
    assert v.shape == (*shape, 3)
    assert max_abs(aa.exp(v), R) <= EPS_TOL
    # axis (3,) broadcasts against angles (...)
    ang = rng.uniform(0, PI, size=shape)
    out = aa.to_matrix([0, 0, 1.0], ang)
    assert out.shape == (*shape, 3, 3)
    assert max_abs(out[(0,) * len(shape)], ref_rodrigues([0, 0, 1], ang[(0,) * len(shape)])) <= EPS_TOL


def test_special_angle_batch_in_one_call():
    """Angles 0, tiny, pi and near-pi in the *same* vectorized call."""
    k = np.array([1.0, -1.0, 1.0]) / math.sqrt(3)
    a = np.array(SPECIAL_ANGLES)
    R = np.stack([ref_rodrigues(k, x) for x in a])
    k2, a2 = aa.from_matrix(R)
    np.testing.assert_allclose(a2, a, rtol=0, atol=EPS_TOL)
    assert max_abs(aa.to_matrix(k2, a2), R) <= EPS_TOL
    v = aa.log(R)
    np.testing.assert_allclose(np.linalg.norm(v, axis=-1), a, rtol=0, atol=EPS_TOL)
    assert np.max(rotation_angle_error(aa.exp(v), R)) <= EPS_TOL
    assert max_abs(aa.exp(v), R) <= EPS_TOL


@given(vs=st.lists(rotvecs(), min_size=1, max_size=8))
def test_mixed_batch_exp_log(vs):
    """Angles 0, tiny, pi, near pi and generic in ONE vectorized call."""
    v = np.array(vs)
    R = aa.exp(v)
    for i in range(len(v)):
        assert max_abs(R[i], aa.exp(v[i])) <= ULP
    w = aa.log(R)
    assert max_abs(aa.exp(w), R) <= EPS_TOL
    k, a = aa.from_matrix(R)
    assert max_abs(aa.to_matrix(k, a), R) <= EPS_TOL
    for i in range(len(v)):
        assert max_abs(w[i], aa.log(R[i])) <= ULP
