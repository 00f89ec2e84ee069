"""SciPy's Rotation as a test oracle on seeded random batches.

SciPy quaternions are scalar-LAST (x, y, z, w); rotlib's are scalar-first.
SciPy uses the same letter convention (uppercase intrinsic, lowercase extrinsic).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import rotlib as rl

from .rotlib_helpers import (
    ALL_SEQUENCES,
    EPS_TOL,
    PI,
    angle_diff,
    is_proper,
    max_abs,
    quat_dist_up_to_sign,
    random_unit_quats,
)

Rotation = pytest.importorskip("scipy.spatial.transform").Rotation
Slerp = pytest.importorskip("scipy.spatial.transform").Slerp

N = 300


def to_scipy(q):
    return np.asarray(q)[..., [1, 2, 3, 0]]


def from_scipy(q):
    return np.asarray(q)[..., [3, 0, 1, 2]]


@pytest.fixture(scope="module")
def quats():
    rng = np.random.default_rng(2026)
    q = random_unit_quats(rng, N)
    # add adversarial members: identity, half turns about mixed-sign axes, near pi
    extra = [
        [1.0, 0, 0, 0],
        [0.0, 1 / math.sqrt(3), -1 / math.sqrt(3), 1 / math.sqrt(3)],
        [0.0, 1 / math.sqrt(2), -1 / math.sqrt(2), 0],
        [0.0, 0, 1 / math.sqrt(2), -1 / math.sqrt(2)],
        [math.cos((PI - 1e-8) / 2), 0, -math.sin((PI - 1e-8) / 2), 0],
        [math.cos(5e-9), math.sin(5e-9), 0, 0],
    ]
    return np.concatenate([q, np.array(extra)])


@pytest.fixture(scope="module")
def mats(quats):
    return Rotation.from_quat(to_scipy(quats)).as_matrix()


def test_quaternion_to_matrix(quats, mats):
    assert max_abs(rl.quaternion.to_matrix(quats), mats) <= EPS_TOL


def test_quaternion_from_matrix(quats, mats):
    q = rl.quaternion.from_matrix(mats)
    ref = from_scipy(Rotation.from_matrix(mats).as_quat())
    assert np.max(quat_dist_up_to_sign(q, ref)) <= EPS_TOL
    assert np.max(quat_dist_up_to_sign(q, quats)) <= EPS_TOL


def test_quaternion_multiply_composition(quats):
    p, q = quats[:-1], quats[1:]
    ref = (Rotation.from_quat(to_scipy(p)) * Rotation.from_quat(to_scipy(q))).as_quat()
    assert np.max(quat_dist_up_to_sign(rl.quaternion.multiply(p, q), from_scipy(ref))) <= EPS_TOL


def test_quaternion_rotate(quats):
    v = np.random.default_rng(5).normal(size=(len(quats), 3))
    ref = Rotation.from_quat(to_scipy(quats)).apply(v)
    assert max_abs(rl.quaternion.rotate(quats, v), ref) <= EPS_TOL * 4


def test_rotvec(quats, mats):
    ref = Rotation.from_matrix(mats).as_rotvec()
    got = rl.axis_angle.log(mats)
    near_pi = np.linalg.norm(ref, axis=-1) > PI - 1e-6
    assert max_abs(got[~near_pi], ref[~near_pi]) <= EPS_TOL
    assert max_abs(rl.axis_angle.exp(ref), mats) <= EPS_TOL
    assert max_abs(rl.quaternion.to_rotvec(quats)[~near_pi], ref[~near_pi]) <= EPS_TOL
    assert max_abs(rl.quaternion.to_matrix(rl.quaternion.from_rotvec(ref)), mats) <= EPS_TOL


def test_axis_angle_from_matrix(mats):
    k, a = rl.axis_angle.from_matrix(mats)
    ref = Rotation.from_matrix(mats).as_rotvec()
    np.testing.assert_allclose(a, np.linalg.norm(ref, axis=-1), rtol=0, atol=EPS_TOL)
    assert max_abs(rl.axis_angle.to_matrix(k, a), mats) <= EPS_TOL


def test_angle_between(quats, mats):
    p, q = mats[:-1], mats[1:]
    ref = (Rotation.from_matrix(p).inv() * Rotation.from_matrix(q)).magnitude()
    np.testing.assert_allclose(rl.so3.angle_between(p, q), ref, rtol=0, atol=EPS_TOL)
    np.testing.assert_allclose(
        rl.quaternion.angle_between(quats[:-1], quats[1:]), ref, rtol=0, atol=EPS_TOL
    )


@pytest.mark.parametrize("seq", ALL_SEQUENCES)
def test_euler_to_matrix(seq):
    rng = np.random.default_rng(sum(map(ord, seq)))
    a = rng.uniform(-PI, PI, size=(N, 3))
    a[:10, 1] = 0.0 if is_proper(seq) else PI / 2  # locked rows too
    ref = Rotation.from_euler(seq, a).as_matrix()
    assert max_abs(rl.euler.to_matrix(a, seq), ref) <= EPS_TOL
    assert max_abs(rl.euler.to_matrix(np.degrees(a), seq, degrees=True), ref) <= EPS_TOL


@pytest.mark.parametrize("seq", ALL_SEQUENCES)
def test_euler_from_matrix(seq, mats):
    """Compare via matrices; also the angles themselves where well-conditioned."""
    with warnings.catch_warnings():  # the adversarial members include locked matrices
        warnings.simplefilter("ignore")
        got = rl.euler.from_matrix(mats, seq)
        ref = Rotation.from_matrix(mats).as_euler(seq)
    assert max_abs(rl.euler.to_matrix(got, seq), mats) <= EPS_TOL
    mid = ref[:, 1]
    margin = np.abs(np.sin(mid)) if is_proper(seq) else np.abs(np.cos(mid))
    good = margin > 1e-2
    tol = EPS_TOL / margin[good]
    assert np.all(angle_diff(got[good], ref[good]).max(axis=-1) <= tol)


def test_slerp(quats):
    rng = np.random.default_rng(11)
    q0, q1 = quats[:-1], quats[1:]
    ts = rng.uniform(0, 1, size=7)
    for i in range(0, len(q0), 13):
        sl = Slerp([0.0, 1.0], Rotation.from_quat(to_scipy(np.stack([q0[i], q1[i]]))))
        ref = sl(ts).as_matrix()
        got = rl.interpolate.slerp(q0[i], q1[i], ts)
        assert max_abs(rl.quaternion.to_matrix(got), ref) <= EPS_TOL, i


def test_random_is_rotation_per_scipy():
    R = rl.so3.random(100, rng=3)
    np.testing.assert_allclose(Rotation.from_matrix(R).as_matrix(), R, atol=EPS_TOL)


@pytest.mark.parametrize("seq", ALL_SEQUENCES)
def test_euler_to_quaternion(seq):
    rng = np.random.default_rng(sum(map(ord, seq)) + 1)
    a = rng.uniform(-PI, PI, size=(N, 3))
    a[:10, 1] = 0.0 if is_proper(seq) else PI / 2
    ref = from_scipy(Rotation.from_euler(seq, a).as_quat())
    got = rl.euler.to_quaternion(a, seq)
    assert np.max(quat_dist_up_to_sign(got, ref)) <= EPS_TOL
    assert max_abs(rl.quaternion.to_matrix(got), rl.euler.to_matrix(a, seq)) <= EPS_TOL
    one = rl.euler.to_quaternion(a[3].tolist(), seq)
    assert np.max(quat_dist_up_to_sign(one, ref[3])) <= EPS_TOL


@pytest.mark.parametrize("seq", ALL_SEQUENCES)
def test_euler_from_quaternion(seq, quats, mats):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        got = rl.euler.from_quaternion(quats, seq)
        ref = Rotation.from_quat(to_scipy(quats)).as_euler(seq)
        via_matrix = rl.euler.from_matrix(mats, seq)
        negated = rl.euler.from_quaternion(-3.0 * quats, seq)  # sign and scale invariant
    assert max_abs(rl.euler.to_matrix(got, seq), mats) <= EPS_TOL
    assert max_abs(got, negated) == 0.0 or max_abs(rl.euler.to_matrix(negated, seq), mats) <= EPS_TOL
    mid = ref[:, 1]
    margin = np.abs(np.sin(mid)) if is_proper(seq) else np.abs(np.cos(mid))
    good = margin > 1e-2
    assert np.all(angle_diff(got[good], ref[good]).max(axis=-1) <= EPS_TOL / margin[good])
    assert np.all(angle_diff(got[good], via_matrix[good]).max(axis=-1) <= EPS_TOL / margin[good])
