"""Tests for rotlib.euler: all 24 sequences, round trips, ranges, gimbal lock."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import rotlib as rl

from .rotlib_helpers import (
    ALL_SEQUENCES,
    EPS_TOL,
    PI,
    PROPER,
    TAIT_BRYAN,
    angle_diff,
    euler_angles,
    is_proper,
    max_abs,
    random_rotations,
    ref_euler_matrix,
    rotation_matrices,
)

eu = rl.euler

# 24 sequences multiply every property test: 60 examples each is 1440 per property.
PER_SEQ_EXAMPLES = 60


def _quiet_from_matrix(R, seq, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rl.GimbalLockWarning)
        return eu.from_matrix(R, seq, **kw)


def test_sequences_constant():
    seqs = list(eu.SEQUENCES)
    assert len(seqs) == 24 == len(set(seqs))
    assert set(seqs) == set(ALL_SEQUENCES)


# ---------------------------------------------------------------- to_matrix definition
@pytest.mark.parametrize("seq", ALL_SEQUENCES)
@settings(max_examples=PER_SEQ_EXAMPLES)
@given(data=st.data())
def test_to_matrix_is_composition(seq, data):
    """Uppercase = intrinsic R_A R_B R_C (slides 6, 7); lowercase = extrinsic R_c R_b R_a."""
    angles = data.draw(euler_angles(seq))
    R = eu.to_matrix(angles, seq)
    assert R.shape == (3, 3) and R.dtype == np.float64
    assert max_abs(R, ref_euler_matrix(angles, seq)) <= EPS_TOL


@pytest.mark.parametrize("seq", [s for s in ALL_SEQUENCES if s.isupper()])
def test_intrinsic_equals_reversed_extrinsic(seq, rng):
    """ZYX Euler = XYZ fixed (slide 28), for every sequence."""
    a = rng.uniform(-PI, PI, size=(10, 3))
    R_int = eu.to_matrix(a, seq)
    R_ext = eu.to_matrix(a[:, ::-1], seq[::-1].lower())
    assert max_abs(R_int, R_ext) <= EPS_TOL


def test_degrees_flag(rng):
    a = rng.uniform(-180, 180, size=(5, 3))
    for seq in ("ZYX", "zxz"):
        assert max_abs(eu.to_matrix(a, seq, degrees=True), eu.to_matrix(np.radians(a), seq)) <= 1e-15
        R = eu.to_matrix(a, seq, degrees=True)
        back = _quiet_from_matrix(R, seq, degrees=True)
        np.testing.assert_allclose(np.radians(back), _quiet_from_matrix(R, seq), rtol=1e-15, atol=1e-15)
    R = eu.to_matrix([90, 0, 0], "ZYX", degrees=True)
    np.testing.assert_allclose(R, [[0, -1, 0], [1, 0, 0], [0, 0, 1]], rtol=0, atol=1e-15)


# ---------------------------------------------------------------- round trips
@pytest.mark.parametrize("seq", ALL_SEQUENCES)
@settings(max_examples=PER_SEQ_EXAMPLES)
@given(data=st.data())
def test_angles_matrix_round_trip(seq, data):
    """angles -> R -> angles -> R reproduces R to 1e-14 everywhere, lock and near-lock included."""
    angles = data.draw(euler_angles(seq))
    R = eu.to_matrix(angles, seq)
    back = _quiet_from_matrix(R, seq)
    assert back.shape == (3,)
    assert np.all(np.isfinite(back))
    assert max_abs(eu.to_matrix(back, seq), R) <= EPS_TOL, (angles, back)


@pytest.mark.parametrize("seq", ALL_SEQUENCES)
@settings(max_examples=PER_SEQ_EXAMPLES)
@given(R=rotation_matrices())
def test_matrix_angles_round_trip(seq, R):
    back = _quiet_from_matrix(R, seq)
    assert max_abs(eu.to_matrix(back, seq), R) <= EPS_TOL


@pytest.mark.parametrize("seq", ALL_SEQUENCES)
@settings(max_examples=PER_SEQ_EXAMPLES)
@given(R=rotation_matrices())
def test_extracted_angle_ranges(seq, R):
    a1, a2, a3 = _quiet_from_matrix(R, seq)
    for a in (a1, a3):
        assert -PI < a <= PI, (R.tolist(), (a1, a2, a3))
    if is_proper(seq):
        assert 0.0 <= a2 <= PI
    else:
        assert -PI / 2 <= a2 <= PI / 2


@pytest.mark.parametrize("seq", ALL_SEQUENCES)
@settings(max_examples=PER_SEQ_EXAMPLES)
@given(data=st.data())
def test_well_conditioned_angles_come_back(seq, data):
    """Away from gimbal lock the canonical angles themselves are recovered.

    The error of the outer angles grows like eps / |sin(distance to lock)|, so
    the tolerance is 1e-14 / margin with margin >= 0.05.
    """
    a1 = data.draw(st.floats(-PI + 1e-9, PI))
    a3 = data.draw(st.floats(-PI + 1e-9, PI))
    if is_proper(seq):
        a2 = data.draw(st.floats(0.05, PI - 0.05))
        margin = math.sin(a2)
    else:
        a2 = data.draw(st.floats(-PI / 2 + 0.05, PI / 2 - 0.05))
        margin = math.cos(a2)
    with warnings.catch_warnings():
        warnings.simplefilter("error", rl.GimbalLockWarning)
        back = eu.from_matrix(eu.to_matrix([a1, a2, a3], seq), seq)
    tol = EPS_TOL / margin
    assert angle_diff(back[0], a1) <= tol
    assert abs(back[1] - a2) <= tol
    assert angle_diff(back[2], a3) <= tol


# ---------------------------------------------------------------- batches
@pytest.mark.parametrize("shape", [(5,), (2, 3)])
@pytest.mark.parametrize("seq", ["ZYX", "zyz", "XZY", "yxy"])
def test_batches(seq, shape, rng):
    a = rng.uniform(-PI, PI, size=(*shape, 3))
    R = eu.to_matrix(a, seq)
    assert R.shape == (*shape, 3, 3)
    for idx in np.ndindex(*shape):
        assert max_abs(R[idx], ref_euler_matrix(a[idx], seq)) <= EPS_TOL
    back = _quiet_from_matrix(R, seq)
    assert back.shape == (*shape, 3)
    assert max_abs(eu.to_matrix(back, seq), R) <= EPS_TOL


@pytest.mark.parametrize("seq", ALL_SEQUENCES)
def test_mixed_batch_with_lock_and_generic(seq, rng):
    """A vectorized implementation must branch per element, not per batch."""
    lock = 0.0 if is_proper(seq) else PI / 2
    near = 1e-7 if is_proper(seq) else PI / 2 - 1e-7
    generic = 1.0 if is_proper(seq) else 0.4
    a = np.array(
        [[0.3, generic, -0.7], [0.3, lock, -0.7], [2.0, near, 1.0], [-3.0, generic, 3.0]]
    )
    R = eu.to_matrix(a, seq)
    with pytest.warns(rl.GimbalLockWarning):
        back = eu.from_matrix(R, seq)
    assert max_abs(eu.to_matrix(back, seq), R) <= EPS_TOL
    assert back[1, 2] == 0.0
    assert back[0, 2] != 0.0 and back[2, 2] != 0.0


# ---------------------------------------------------------------- gimbal lock
def _lock_angles(seq):
    if is_proper(seq):
        return [0.0, PI]
    return [PI / 2, -PI / 2]


@pytest.mark.parametrize("seq", ALL_SEQUENCES)
def test_gimbal_lock_warns_once_and_sets_third_zero(seq):
    mids = _lock_angles(seq)
    a = np.array([[0.4, m, -1.1] for m in mids] + [[2.5, m, 0.3] for m in mids])
    R = eu.to_matrix(a, seq)
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        back = eu.from_matrix(R, seq)
    locks = [w for w in rec if issubclass(w.category, rl.GimbalLockWarning)]
    assert len(locks) == 1, [str(w.message) for w in rec]
    np.testing.assert_array_equal(back[:, 2], 0.0)
    assert max_abs(eu.to_matrix(back, seq), R) <= EPS_TOL


def test_gimbal_lock_warning_class():
    assert issubclass(rl.GimbalLockWarning, UserWarning)


@pytest.mark.parametrize("seq", ALL_SEQUENCES)
def test_no_warning_generic_batch(seq, rng, no_gimbal_warning):
    R = random_rotations(rng, 50)
    back = eu.from_matrix(R, seq)
    assert max_abs(eu.to_matrix(back, seq), R) <= EPS_TOL


@pytest.mark.parametrize("seq", PROPER + TAIT_BRYAN)
def test_exact_lock_matrices(seq):
    """Exactly locked matrices (middle rotation built from exact 0/1 entries)."""
    axes = {"X": 0, "Y": 1, "Z": 2}

    def exact_mid(axis, mid):  # rotation by +-pi/2 or pi with exact entries
        i = axes[axis]
        j, k = (i + 1) % 3, (i + 2) % 3
        M = np.eye(3)
        if mid == "pi":
            M[j, j] = M[k, k] = -1.0
        else:
            s = 1.0 if mid == "+" else -1.0
            M[j, j] = M[k, k] = 0.0
            M[k, j], M[j, k] = s, -s
        return M

    from .rotlib_helpers import ref_rot

    mids = ["pi"] if is_proper(seq) else ["+", "-"]
    for mid in mids:
        R = ref_rot(seq[0], 0.8) @ exact_mid(seq[1], mid) @ ref_rot(seq[2], -0.3)
        with pytest.warns(rl.GimbalLockWarning):
            back = eu.from_matrix(R, seq)
        assert back[2] == 0.0
        assert max_abs(eu.to_matrix(back, seq), R) <= EPS_TOL
    if is_proper(seq):  # middle angle 0: pure rotation about the first axis
        R = ref_rot(seq[0], 0.8) @ ref_rot(seq[2], -0.3)
        with pytest.warns(rl.GimbalLockWarning):
            back = eu.from_matrix(R, seq)
        assert back[2] == 0.0 and back[1] == 0.0
        assert abs(back[0] - 0.5) <= 1e-15
        with pytest.warns(rl.GimbalLockWarning):
            back = eu.from_matrix(np.eye(3), seq)
        np.testing.assert_array_equal(back, [0.0, 0.0, 0.0])


@pytest.mark.parametrize("seq", ALL_SEQUENCES)
@pytest.mark.parametrize("k", [*range(1, 13), "5e-8"])
def test_gimbal_neighbourhood_exact_and_silent(seq, k, no_gimbal_warning):
    """Middle angle lock -/+ 10^-k (and 5e-8, where SciPy breaks): reconstruct to 1e-14, no warning."""
    d = 5e-8 if k == "5e-8" else 10.0**-k
    mids = [d, PI - d] if is_proper(seq) else [PI / 2 - d, -PI / 2 + d]
    a = np.array([[0.7, m, -2.1] for m in mids] + [[-2.9, m, 1.3] for m in mids])
    R = eu.to_matrix(a, seq)
    back = eu.from_matrix(R, seq)
    err = np.max(np.abs(eu.to_matrix(back, seq) - R), axis=(-2, -1))
    assert np.max(err) <= EPS_TOL, (seq, d, err)
    np.testing.assert_allclose(back[:, 1], a[:, 1], rtol=0, atol=EPS_TOL)


def test_rates_matrix_finite_difference(rng):
    """omega_hat = dR/dt R^T (space frame) must equal hat(E @ rates)."""
    for seq in ("ZYX", "zyz", "XZX", "yzx"):
        a = rng.uniform(-1, 1, size=3) + np.array([0, 1.0 if is_proper(seq) else 0, 0])
        rates = rng.normal(size=3)
        h = 1e-6
        Rp = eu.to_matrix(a + h * rates, seq)
        Rm = eu.to_matrix(a - h * rates, seq)
        Rdot = (Rp - Rm) / (2 * h)
        W = Rdot @ eu.to_matrix(a, seq).T
        omega = np.array([W[2, 1], W[0, 2], W[1, 0]])
        E = eu.rates_matrix(a, seq)
        assert E.shape == (3, 3)
        np.testing.assert_allclose(E @ rates, omega, atol=1e-8)


def test_rates_matrix_singular_at_lock():
    assert abs(np.linalg.det(eu.rates_matrix([0.3, PI / 2, 0.2], "ZYX"))) <= 1e-15
    assert abs(np.linalg.det(eu.rates_matrix([0.3, 0.0, 0.2], "ZYZ"))) <= 1e-15
    assert abs(np.linalg.det(eu.rates_matrix([0.3, 0.5, 0.2], "ZYX"))) > 0.5


# --- euler.to_quaternion / euler.from_quaternion (rotlib 0.2) --------------------------

@given(data=st.data(), seq=st.sampled_from(ALL_SEQUENCES))
def test_quaternion_round_trip_property(data, seq):
    a = data.draw(euler_angles(seq))
    q = rl.euler.to_quaternion(a, seq)
    assert abs(np.linalg.norm(q) - 1.0) <= 4e-16
    assert np.max(np.abs(rl.quaternion.to_matrix(q) - rl.euler.to_matrix(a, seq))) <= 2e-15
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rl.GimbalLockWarning)
        back = rl.euler.from_quaternion(q, seq)
    assert np.max(np.abs(rl.euler.to_matrix(back, seq) - rl.euler.to_matrix(a, seq))) <= 4e-15


def test_from_quaternion_warns_at_gimbal_lock_and_zeroes_the_third_angle():
    q = rl.euler.to_quaternion([0.3, np.pi / 2, -0.2], "ZYX")
    with pytest.warns(rl.GimbalLockWarning, match="quaternions"):
        a = rl.euler.from_quaternion(q, "ZYX")
    assert a[2] == 0.0
    np.testing.assert_allclose(rl.euler.to_matrix(a, "ZYX"), rl.quaternion.to_matrix(q), atol=1e-15)


def test_from_quaternion_errors():
    with pytest.raises(ValueError, match="^q contains a zero quaternion"):
        rl.euler.from_quaternion([0, 0, 0, 0], "ZYX")
    with pytest.raises(ValueError, match="^seq must be one of"):
        rl.euler.from_quaternion([1, 0, 0, 0], "Zyx")
    with pytest.raises(ValueError, match=r"^q must have shape \(\.\.\., 4\)"):
        rl.euler.from_quaternion([1, 0, 0], "ZYX")
    with pytest.raises(ValueError, match="^degrees must be True or False"):
        rl.euler.to_quaternion([1, 0, 0], "ZYX", degrees="yes")


def test_to_quaternion_degrees_and_exact_quarter_turns():
    np.testing.assert_array_equal(rl.euler.to_quaternion([180, 0, 0], "zyx", degrees=True), [0, 0, 0, 1])
    np.testing.assert_allclose(rl.euler.to_quaternion([10, 20, 30], "XYZ", degrees=True),
                               rl.euler.to_quaternion(np.radians([10, 20, 30]), "XYZ"), atol=1e-16)
