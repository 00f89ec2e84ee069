"""Large batches take rotlib's blocked code paths (rotlib._batch.blockwise, the
row-wise exp): they must give the same results as small batches, for every batch shape."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import rotlib as rl
from rotlib._batch import BLOCK

from .rotlib_helpers import EPS_TOL, max_abs, ref_quat_to_matrix, ref_rodrigues

N = 3 * BLOCK + 17  # several full blocks and a ragged last one


@pytest.fixture(scope="module")
def data():
    rng = np.random.default_rng(7)
    q = rng.normal(size=(N, 4))
    # adversarial rows among the random ones: identity, pi about a mixed-sign axis, tiny
    q[:3] = [[1, 0, 0, 0], [0, 1, -1, 1], [1, 1e-300, 0, 0]]
    v = rng.normal(size=(N, 3)) * rng.uniform(0, 3, size=(N, 1))
    v[:4] = [[0, 0, 0], [1e-300, 0, 0], np.pi * np.array([1, -1, 1]) / np.sqrt(3), [0, 1e-9, 0]]
    return q, v


def _pieces(f, x, size=1000):
    """f applied to small batches (which stay below the blocking threshold)."""
    return np.concatenate([f(x[s : s + size]) for s in range(0, len(x), size)])


def test_quaternion_to_and_from_matrix(data):
    q, _ = data
    R = rl.quaternion.to_matrix(q)
    assert max_abs(R, _pieces(rl.quaternion.to_matrix, q)) == 0.0
    assert max_abs(R[:50], np.stack([ref_quat_to_matrix(x) for x in q[:50]])) <= EPS_TOL
    back = rl.quaternion.from_matrix(R)
    assert max_abs(back, _pieces(rl.quaternion.from_matrix, R)) == 0.0
    assert max_abs(rl.quaternion.to_matrix(back), R) <= EPS_TOL


def test_exp_rows_match_the_small_batch_kernel(data):
    _, v = data
    R = rl.axis_angle.exp(v)
    small = _pieces(rl.axis_angle.exp, v)
    assert max_abs(R, small) <= 4e-15  # two formulas, each within an ulp or two of exact
    ref = np.stack([ref_rodrigues(x / np.linalg.norm(x), np.linalg.norm(x)) for x in v[2:60]])
    assert max_abs(R[2:60], ref) <= EPS_TOL
    np.testing.assert_array_equal(R[0], np.eye(3))
    assert R[1, 2, 1] == 1e-300 and R[1, 1, 2] == -1e-300  # tiny vectors keep their entries
    assert np.all(rl.so3.is_rotation_matrix(R, atol=1e-14))


def test_log_and_axis_angle(data):
    _, v = data
    R = rl.axis_angle.exp(v)
    w = rl.axis_angle.log(R)
    assert max_abs(w, _pieces(rl.axis_angle.log, R)) == 0.0
    assert max_abs(rl.axis_angle.exp(w), R) <= EPS_TOL
    axis, angle = rl.axis_angle.from_matrix(R)
    axis_s, angle_s = rl.axis_angle.from_matrix(R[:1000])
    assert max_abs(axis[:1000], axis_s) == 0.0 and max_abs(angle[:1000], angle_s) == 0.0
    assert axis.shape == (N, 3) and angle.shape == (N,)


@pytest.mark.parametrize("seq", ["ZYX", "zyz", "XZX", "yxz"])
def test_euler_both_ways(data, seq):
    q, _ = data
    R = rl.quaternion.to_matrix(q)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rl.GimbalLockWarning)
        angles = rl.euler.from_matrix(R, seq)
        small = _pieces(lambda m: rl.euler.from_matrix(m, seq), R)
    assert max_abs(angles, small) == 0.0
    assert max_abs(rl.euler.to_matrix(angles, seq), R) <= EPS_TOL
    small_R = _pieces(lambda a: rl.euler.to_matrix(a, seq), angles)
    assert max_abs(rl.euler.to_matrix(angles, seq), small_R) == 0.0


def test_gimbal_lock_warns_once_in_a_large_batch(data):
    q, _ = data
    R = rl.quaternion.to_matrix(q)
    R[-1] = rl.so3.rot_y(np.pi / 2)  # locked, in the last (ragged) block
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        angles = rl.euler.from_matrix(R, "ZYX")
    locks = [w for w in caught if issubclass(w.category, rl.GimbalLockWarning)]
    assert len(locks) == 1 and angles[-1, 2] == 0.0


def test_rotate_broadcasts_and_multidimensional_batches(data):
    q, v = data
    out = rl.quaternion.rotate(q, v)
    assert max_abs(out, np.einsum("nij,nj->ni", rl.quaternion.to_matrix(q), v)) <= 4 * EPS_TOL
    one = rl.quaternion.rotate(q[5], v)  # one rotation, many vectors
    assert max_abs(one, v @ rl.quaternion.to_matrix(q[5]).T) <= 4 * EPS_TOL
    m = 3 * BLOCK
    R = rl.quaternion.to_matrix(q[:m].reshape(3, BLOCK, 4))  # batch shape (3, BLOCK)
    assert R.shape == (3, BLOCK, 3, 3)
    assert max_abs(R.reshape(-1, 3, 3), rl.quaternion.to_matrix(q[:m])) == 0.0


def test_errors_in_a_large_batch_name_the_argument(data):
    q, _ = data
    R = rl.quaternion.to_matrix(q)
    R[-1] = np.diag([1.0, 1.0, -1.0])
    with pytest.raises(ValueError, match="R has determinant -1"):
        rl.quaternion.from_matrix(R)
    R[-1] = 1.01 * np.eye(3)
    with pytest.raises(ValueError, match=rf"R is not orthogonal.*at index \({N - 1},\)"):
        rl.axis_angle.log(R)
    bad = q.copy()
    bad[-1] = 0.0
    with pytest.raises(ValueError, match="q contains a zero quaternion"):
        rl.quaternion.to_matrix(bad)


def test_both_matrix_kernels_agree_bit_for_bit():
    """The few-row and the many-row quaternion -> matrix kernels do the same arithmetic."""
    from rotlib._kernels import quaternion as kq

    rng = np.random.default_rng(12)
    n = 3 * kq.FEW
    q = rng.normal(size=(n, 4)) * rng.choice([1e-100, 1.0, 1e100], size=(n, 1))
    h = np.sqrt(0.5)
    q[:6] = [[0.5, 0.5, 0.5, 0.5], [h, 0, 0, h], [0, 0, 0, 1],
             [h, h, 0, 0], [0.5, -0.5, 0.5, -0.5], [0, h, -h, 0]]
    many = kq.to_matrix(q)  # above FEW rows: the row-by-row kernel
    few = np.concatenate([kq.to_matrix(b) for b in np.split(q, 6)])  # FEW / 2 rows each
    assert np.array_equal(many, few) and np.array_equal(np.signbit(many), np.signbit(few)), (
        f"kernels differ by {np.abs(many - few).max()}"
    )
    # exact quarter and half turns give exact zeros and ones on both
    assert set(np.unique(many[:6])) <= {-1.0, 0.0, 1.0}, many[:6]


def test_matrix_to_quaternion_sign_rule_with_and_without_zero_w():
    """Canonical sign: w > 0, or w == 0 and the first non-zero component > 0, in any batch."""
    rng = np.random.default_rng(13)
    R = rl.quaternion.to_matrix(rng.normal(size=(50, 4)))
    half = np.array([np.diag([1.0, -1.0, -1.0]), np.diag([-1.0, 1.0, -1.0]),
                     [[0, 1, 0], [1, 0, 0], [0, 0, -1.0]]])
    for batch in (R, np.concatenate([R, half])):
        q = rl.quaternion.from_matrix(batch)
        first = np.argmax(q != 0, axis=1)  # index of the first non-zero component
        key = q[np.arange(len(q)), first]
        bad = int(np.argmin(key > 0))
        assert (key > 0).all(), f"non-canonical sign at index {bad}: {q[bad]}"
        assert max_abs(rl.quaternion.to_matrix(q), batch) < 1e-14, "from_matrix does not invert to_matrix"
