"""Regression tests for rotlib 0.2: each item found by probing rotlib with hostile input.

One test (or a small group) per problem: sign invariance at half turns, NaN in the
rotation test, scale edges, orthonormalize on degenerate input, errors that name
their argument, the one tolerance rule, output layout, exact quarter turns.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import rotlib as rl

from .rotlib_helpers import EPS_TOL

EPS = float(np.finfo(float).eps)


@pytest.fixture(autouse=True)
def _warnings_are_errors():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warnings.simplefilter("ignore", rl.GimbalLockWarning)
        yield


# --- half turns: q and -q give the same axis-angle and rotation vector -----------------

HALF_TURNS = [[0, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0], [0, 1, -1, 1], [0, -1, 1, 0], [0, 0, -1, 1]]


@pytest.mark.parametrize("q", HALF_TURNS)
@pytest.mark.parametrize("batched", [False, True])
def test_half_turn_sign_invariance(q, batched):
    q = np.array(q, float)
    a, b = (q[None] if batched else q), (-q[None] if batched else -q)
    ax1, an1 = rl.quaternion.to_axis_angle(a)
    ax2, an2 = rl.quaternion.to_axis_angle(b)
    np.testing.assert_array_equal(ax1, ax2)
    np.testing.assert_array_equal(an1, an2)
    rv1, rv2 = rl.quaternion.to_rotvec(a), rl.quaternion.to_rotvec(b)
    np.testing.assert_array_equal(rv1, rv2)
    # and the same canonical choice as axis_angle.log of the matrix
    np.testing.assert_allclose(rv1, rl.axis_angle.log(rl.quaternion.to_matrix(a)), atol=EPS_TOL)


def test_issue_examples_of_half_turns():
    axis, _ = rl.quaternion.to_axis_angle([0, 0, 0, -1])
    np.testing.assert_array_equal(axis, [0.0, 0.0, 1.0])
    np.testing.assert_array_equal(rl.quaternion.to_rotvec([0, -1, 0, 0]), [np.pi, 0.0, 0.0])


# --- NaN from overflowing dot products is not a rotation ------------------------------

HUGE_R = 1e200 * np.array(rl.so3.rot_z(0.3))


@pytest.mark.parametrize(
    "call",
    [
        rl.quaternion.from_matrix,
        rl.axis_angle.log,
        rl.axis_angle.from_matrix,
        lambda R: rl.euler.from_matrix(R, "ZYX"),
        rl.so3.check_rotation_matrix,
        lambda R: rl.so3.angle_between(R, np.eye(3)),
        lambda R: rl.interpolate.lerp_matrix(R, np.eye(3), 0.5),
    ],
)
@pytest.mark.parametrize("batched", [False, True])
def test_overflowing_matrix_is_rejected(call, batched):
    R = HUGE_R[None] if batched else HUGE_R
    with pytest.raises(ValueError, match="R[01]? is not orthogonal"):
        call(R)
    with pytest.raises(ValueError, match="is not orthogonal"):
        call(R.tolist())


def test_overflowing_matrix_is_not_a_rotation():
    assert not rl.so3.is_rotation_matrix(HUGE_R)
    assert rl.so3.is_rotation_matrix(np.stack([np.eye(3), HUGE_R])).tolist() == [True, False]


# --- scale edges -------------------------------------------------------------------------


@pytest.mark.parametrize("scale", [5e-324, 1e-310, 1e-200, 1e200, 1e307])
def test_quaternions_at_extreme_scales(scale):
    q = scale * np.array([1.0, 0.0, 0.0, 1.0])
    R = rl.quaternion.to_matrix(q)
    np.testing.assert_array_equal(R, rl.quaternion.to_matrix([1.0, 0.0, 0.0, 1.0]))
    np.testing.assert_array_equal(rl.quaternion.to_matrix(q[None])[0], R)
    assert rl.so3.is_rotation_matrix(R, atol=1e-15)
    np.testing.assert_allclose(rl.quaternion.normalize(q), [2**-0.5, 0, 0, 2**-0.5], atol=EPS)
    np.testing.assert_allclose(rl.quaternion.rotate(q, [1.0, 0, 0]), [0, 1, 0], atol=EPS)
    if scale > 1e-300:
        qi = rl.quaternion.inverse(q)
        np.testing.assert_allclose(rl.quaternion.multiply(qi, q), [1, 0, 0, 0], atol=EPS)
    else:  # 1 / |q| is above the largest float
        with pytest.raises(ValueError, match="^q contains a quaternion of norm .* its inverse is larger"):
            rl.quaternion.inverse(q)


def test_issue_example_subnormal_quaternion_is_a_rotation():
    assert rl.so3.is_rotation_matrix(rl.quaternion.to_matrix([5e-324, 0, 0, 5e-324]))


@pytest.mark.parametrize("scale", [1e-300, 1e-200, 1e200, 1e300])
def test_axes_at_extreme_scales(scale):
    ref = rl.axis_angle.to_matrix([1.0, 1.0, 0.0], 1.0)
    np.testing.assert_allclose(rl.axis_angle.to_matrix([scale, scale, 0.0], 1.0), ref, atol=EPS_TOL)
    np.testing.assert_allclose(rl.quaternion.from_axis_angle([[scale, scale, 0]], [1.0])[0],
                               rl.quaternion.from_axis_angle([1, 1, 0], 1.0), atol=EPS_TOL)


@pytest.mark.parametrize("v", [[1e200, 1e200, 0.0], [1e300, -1e300, 1e300], [1.5e308, 0.0, 0.0]])
def test_huge_rotation_vectors_single_and_batched_agree(v):
    one = rl.axis_angle.exp(v)
    many = rl.axis_angle.exp([v, v, v, v, v, v])
    assert np.isfinite(one).all() and rl.so3.is_rotation_matrix(one)
    np.testing.assert_allclose(many, np.broadcast_to(one, many.shape), atol=1e-15)
    q9 = rl.quaternion.from_rotvec([v] * 9)
    np.testing.assert_allclose(q9[0], rl.quaternion.from_rotvec(v), atol=1e-15)


@pytest.mark.parametrize("v", [[1.5e308, 1.5e308, 0.0], [1.2e308, 1.2e308, 1.2e308]])
def test_rotation_vectors_whose_length_overflows_raise_a_named_error(v):
    for x in (v, [v], [v] * 10):
        with pytest.raises(ValueError, match="rotvec has a vector whose length overflows"):
            rl.axis_angle.exp(x)
        with pytest.raises(ValueError, match="rotvec has a vector whose length overflows"):
            rl.quaternion.from_rotvec(x)


@pytest.mark.parametrize("v", [[1.7e308, -1.7e308, 5e-324], [5e-324, 1e-320, -1e308]])
def test_vee_of_hat_is_exact_near_the_float_limit(v):
    np.testing.assert_array_equal(rl.so3.vee(rl.so3.hat(v)), v)
    np.testing.assert_array_equal(rl.so3.vee(rl.so3.hat([v, v])), [v, v])


@pytest.mark.parametrize("t", [1e300, -1e300, 1.7e308, [1e300, 2.0, -1e308]])
def test_nlerp_with_huge_t_stays_a_unit_quaternion(t):
    q = rl.interpolate.nlerp([1, 0, 0, 0], [0, 1, 0, 0], t)
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=EPS)


# --- orthonormalize ------------------------------------------------------------------


@pytest.mark.parametrize(
    "M", [np.zeros((3, 3)), np.ones((3, 3)), np.diag([1.0, 1.0, 0.0]), np.outer([1, 2, 3], [0, 1, 1.0])]
)
def test_svd_orthonormalize_rejects_zero_and_rank_deficient_input(M):
    with pytest.raises(ValueError, match="R is zero or rank-deficient"):
        rl.so3.orthonormalize(M)
    with pytest.raises(ValueError, match="R is zero or rank-deficient"):
        rl.so3.orthonormalize(np.stack([np.eye(3), M]))


@pytest.mark.parametrize("method", ["svd", "gram_schmidt"])
@pytest.mark.parametrize("scale", [1e-300, 1e-200, 1e200, 1e300])
def test_orthonormalize_is_scale_invariant(method, scale):
    R = rl.so3.rot_z(0.3) + 1e-4 * np.arange(9).reshape(3, 3)
    np.testing.assert_allclose(rl.so3.orthonormalize(scale * R, method), rl.so3.orthonormalize(R, method),
                               atol=1e-15)


def test_gram_schmidt_rejects_parallel_columns_at_any_scale():
    for s in (1e-200, 1.0, 1e200):
        with pytest.raises(ValueError, match="parallel first and second columns"):
            rl.so3.orthonormalize(s * np.ones((3, 3)), "gram_schmidt")


# --- errors name their argument -------------------------------------------------------


def test_ragged_lists_name_the_argument():
    with pytest.raises(ValueError, match="^p must be a .*regular shape"):
        rl.quaternion.multiply([[1, 0, 0, 0], [1, 0]], [1, 0, 0, 0])
    with pytest.raises(ValueError, match="^R must be a .*regular shape"):
        rl.quaternion.from_matrix([[1, 0, 0], [0, 1], [0, 0, 1]])


@pytest.mark.parametrize(
    "call, names",
    [
        (lambda: rl.quaternion.multiply(np.ones((3, 4)), np.ones((2, 4))), ("p", "q")),
        (lambda: rl.quaternion.rotate(np.ones((3, 4)), np.ones((2, 3))), ("q", "v")),
        (lambda: rl.quaternion.angle_between(np.ones((3, 4)), np.ones((2, 4))), ("p", "q")),
        (lambda: rl.axis_angle.to_matrix(np.ones((3, 3)), np.ones(2)), ("axis", "angle")),
        (lambda: rl.interpolate.slerp(np.ones((3, 4)), np.ones((3, 4)), np.ones(2)), ("q0", "t")),
        (lambda: rl.interpolate.nlerp(np.ones((3, 4)), np.ones((2, 4)), 0.5), ("q0", "q1")),
        (lambda: rl.so3.angle_between(np.tile(np.eye(3), (3, 1, 1)), np.tile(np.eye(3), (2, 1, 1))),
         ("R1", "R2")),
        (lambda: rl.interpolate.lerp_matrix(np.tile(np.eye(3), (3, 1, 1)), np.eye(3), np.ones(2)),
         ("R0", "t")),
    ],
)
def test_broadcast_mismatch_names_the_arguments(call, names):
    with pytest.raises(ValueError, match="batch shapes do not broadcast") as info:
        call()
    for n in names:
        assert f"{n} with batch shape" in str(info.value)


def test_integers_too_large_for_a_float():
    with pytest.raises(ValueError, match="^q contains a number too large for float64"):
        rl.quaternion.to_matrix([10**400, 0, 0, 0])
    with pytest.raises(ValueError, match="^angles contains a number too large for float64"):
        rl.euler.to_matrix([10**400, 0, 0], "ZYX")


@pytest.mark.parametrize("atol", [float("nan"), float("inf"), -1e-9, "1e-9", True])
def test_bad_tolerances_are_rejected(atol):
    for f in (rl.so3.is_rotation_matrix, rl.so3.check_rotation_matrix):
        with pytest.raises(ValueError, match="^atol must be"):
            f(np.eye(3), atol=atol)


@pytest.mark.parametrize("value", ["no", None, 0, 1, "True"])
def test_bool_flags_are_typed(value):
    with pytest.raises(ValueError, match="^degrees must be True or False"):
        rl.euler.to_matrix([1, 2, 3], "ZYX", degrees=value)
    with pytest.raises(ValueError, match="^degrees must be True or False"):
        rl.euler.from_matrix(np.eye(3), "ZYX", degrees=value)
    with pytest.raises(ValueError, match="^shortest must be True or False"):
        rl.interpolate.slerp([1, 0, 0, 0], [0, 1, 0, 0], 0.3, shortest=value)
    with pytest.raises(ValueError, match="^shortest must be True or False"):
        rl.interpolate.nlerp([1, 0, 0, 0], [0, 1, 0, 0], [0.3], shortest=value)


@pytest.mark.parametrize("size", [-1, 2.5, "3", (2, -1), True])
def test_random_size_errors_name_size(size):
    with pytest.raises(ValueError, match="^size must be"):
        rl.so3.random(size)


@pytest.mark.parametrize("rng", ["x", -3, 1.5, object()])
def test_random_rng_errors_name_rng(rng):
    with pytest.raises(ValueError, match="^rng must be"):
        rl.so3.random(2, rng=rng)


# --- one tolerance rule ---------------------------------------------------------------


def _drifted(err, dtype=np.float64):
    """A matrix whose orthogonality error is about ``err``: the identity scaled by sqrt(1 + err)."""
    return (np.sqrt(1.0 + err) * np.eye(3)).astype(dtype)


@pytest.mark.parametrize(
    "dtype, accepted, rejected",
    [(np.float64, 5e-10, 5e-9), (np.float32, 3e-7, 5e-6), (np.float16, 2e-3, 2e-2)],
)
def test_the_same_rule_everywhere(dtype, accepted, rejected):
    ok, bad = _drifted(accepted, dtype), _drifted(rejected, dtype)
    assert rl.so3.is_rotation_matrix(ok) and not rl.so3.is_rotation_matrix(bad)
    rl.so3.check_rotation_matrix(ok)
    rl.quaternion.from_matrix(ok)
    rl.axis_angle.log(ok)
    for call in (rl.so3.check_rotation_matrix, rl.quaternion.from_matrix, rl.axis_angle.log,
                 lambda R: rl.euler.from_matrix(R, "zyz")):
        with pytest.raises(ValueError, match="R is not orthogonal"):
            call(bad)
        with pytest.raises(ValueError, match="R is not orthogonal"):
            call(np.stack([bad] * 3))
    if dtype is np.float64:  # lists follow the float64 rule
        assert not rl.so3.is_rotation_matrix(bad.tolist())
        with pytest.raises(ValueError, match="R is not orthogonal"):
            rl.quaternion.from_matrix(bad.tolist())


def test_float16_no_longer_lets_a_scaled_identity_pass():
    M = np.eye(3, dtype=np.float16) * np.float16(1.02)
    assert not rl.so3.is_rotation_matrix(M)
    with pytest.raises(ValueError, match="R is not orthogonal"):
        rl.quaternion.from_matrix(M)


def test_an_explicit_atol_overrides_the_rule():
    M = _drifted(1e-7)
    assert rl.so3.is_rotation_matrix(M, atol=1e-6) and not rl.so3.is_rotation_matrix(M)
    rl.so3.check_rotation_matrix(M, atol=1e-6)


# --- outputs ---------------------------------------------------------------------------


@pytest.mark.parametrize("seq", ["ZYX", "XYZ", "ZYZ", "zyx"])
def test_batched_euler_angles_are_c_contiguous(seq):
    out = rl.euler.from_matrix(rl.so3.random(5, rng=1), seq)
    assert out.flags.c_contiguous and out.dtype == np.float64
    q = rl.quaternion.from_matrix(rl.so3.random(5, rng=1))
    assert rl.euler.from_quaternion(q, seq).flags.c_contiguous


QUARTER = [0.0, np.pi / 2, np.pi, -np.pi / 2, 3 * np.pi / 2, 2 * np.pi, -np.pi]


@pytest.mark.parametrize("a", QUARTER)
def test_exact_quarter_turns_give_exact_entries(a):
    exact = np.round(rl.so3.rot_z(a))
    np.testing.assert_array_equal(rl.so3.rot_z(a), exact)
    np.testing.assert_array_equal(rl.axis_angle.exp([0, 0, a]), exact)
    np.testing.assert_array_equal(rl.axis_angle.exp([[0, 0, a]] * 6), [exact] * 6)
    np.testing.assert_array_equal(rl.axis_angle.to_matrix([0, 0, 1], a), exact)
    np.testing.assert_array_equal(rl.euler.to_matrix([a, 0, 0], "ZYX"), exact)
    np.testing.assert_array_equal(rl.euler.to_matrix([[a, 0, 0]] * 7, "ZYX"), [exact] * 7)
    np.testing.assert_array_equal(rl.quaternion.to_matrix(rl.quaternion.from_axis_angle([0, 0, 1], a)), exact)
    np.testing.assert_array_equal(rl.euler.to_matrix([90, -90, 180], "XYZ", degrees=True),
                                  np.round(rl.euler.to_matrix([90, -90, 180], "XYZ", degrees=True)))


def test_compositions_of_quarter_turns_are_exact():
    rng = np.random.default_rng(3)
    k = rng.integers(-4, 5, size=(50, 3)) * (np.pi / 2)
    for seq in ("ZYX", "xyz", "ZXZ", "yzy"):
        R = rl.euler.to_matrix(k, seq)
        np.testing.assert_array_equal(R, np.round(R))
        for i in range(3):
            np.testing.assert_array_equal(rl.euler.to_matrix(k[i].tolist(), seq), R[i])


# --- 0.2 speed work: the new kernels keep every contract of the old ones -------------------


@pytest.mark.parametrize("n", [1, 6, 600, 9000])
def test_axis_angle_to_matrix_with_one_angle_for_many_axes(n):
    """A batch of axes with one scalar angle (the half-angle pair of a 0-d angle); regression."""
    rng = np.random.default_rng(n)
    k = rng.normal(size=(n, 3)) * rng.uniform(0.1, 10.0, size=(n, 1))
    R = rl.axis_angle.to_matrix(k, np.pi)
    ref = Rotation.from_rotvec(np.pi * k / np.linalg.norm(k, axis=1, keepdims=True)).as_matrix()
    assert R.shape == (n, 3, 3) and np.abs(R - ref).max() <= 2e-15


@pytest.mark.parametrize("n", [5, 600, 9000])
def test_matrix_kernels_at_extreme_axis_lengths_and_quarter_turns(n):
    """Axes of every scale, zero axes at angle 0, and exact quarter turns, on the few-row and row paths."""
    rng = np.random.default_rng(7)
    k = rng.normal(size=(n, 3))
    k[0] *= 1e-300
    k[1] *= 1e300
    k[2] = 0.0
    theta = rng.uniform(-7, 7, n)
    theta[2] = 0.0
    theta[3] = 3 * np.pi / 2
    k[3] = [0.0, 0.0, 2.0]
    R = rl.axis_angle.to_matrix(k, theta)
    np.testing.assert_array_equal(R[2], np.eye(3))
    np.testing.assert_array_equal(R[3], np.round(rl.so3.rot_z(3 * np.pi / 2)))
    assert rl.so3.is_rotation_matrix(R).all()
    for i in [0, 1] + list(range(4, n))[:50]:
        ks = np.ldexp(k[i], -np.frexp(np.abs(k[i]).max())[1])  # exact scaling, then normalize
        ref = Rotation.from_rotvec(theta[i] * ks / np.linalg.norm(ks)).as_matrix()
        assert np.abs(R[i] - ref).max() <= 4e-15, i
    v = k[3:] * theta[3:, None]
    np.testing.assert_array_equal(rl.axis_angle.exp(v)[0], np.round(rl.so3.rot_z(3 * np.pi)))


def test_half_turn_pair_is_proportional_to_the_half_angle_cosine_and_sine():
    from rotlib import _numerics

    theta = np.concatenate([np.linspace(-20, 20, 4001), [0.0, np.pi, -np.pi, 2 * np.pi, 1e-300, 1e300]])
    a, b = _numerics.half_turn_pair(theta)
    n = np.hypot(a, b)
    assert np.abs(a / n - np.cos(theta / 2)).max() <= 4e-16
    assert np.abs(b / n - np.sin(theta / 2)).max() <= 4e-16
    q = np.array([0.0, np.pi / 2, np.pi, 3 * np.pi / 2, 2 * np.pi])
    a, b = _numerics.half_turn_pair(q)  # the exact table at quarter turns
    np.testing.assert_array_equal(a, [1.0, np.sqrt(0.5), 0.0, -np.sqrt(0.5), -1.0])
    np.testing.assert_array_equal(b, [0.0, np.sqrt(0.5), 1.0, np.sqrt(0.5), 0.0])
    a0, b0 = _numerics.half_turn_pair(np.array(np.pi))
    assert a0.shape == () and float(a0) == 0.0 and float(b0) == 1.0


@pytest.mark.parametrize("n", [3, 100, 300, 5000])
def test_orthogonality_error_same_on_the_row_and_column_forms(n, monkeypatch):
    from rotlib import _numerics

    rng = np.random.default_rng(n)
    R = rl.so3.random(n, rng=rng) + 1e-7 * rng.normal(size=(n, 3, 3))
    R[0] *= 1e200  # overflowing dot products: inf, not NaN
    with np.errstate(over="ignore", invalid="ignore"):  # as its callers do
        err, det = _numerics.orthogonality_error(R), _numerics.det3(R)  # the column form
        monkeypatch.setattr(_numerics, "FEW_MATRICES", 10**9)  # the row form, at every n
        err_rows, det_rows = _numerics.orthogonality_and_det(R)
    np.testing.assert_array_equal(err, err_rows)
    np.testing.assert_array_equal(det, det_rows)
    assert err[0] == np.inf and (err[1:] < 1e-6).all()


def test_squared_norm_range_blocks_and_nan():
    from rotlib import _numerics

    rng = np.random.default_rng(2)
    q = rng.normal(size=(30000, 4))
    n2 = np.einsum("ij,ij->i", q, q)
    lo, hi = _numerics.sq_norm_range(q)
    assert abs(lo - n2.min()) <= 1e-15 * n2.min() and abs(hi - n2.max()) <= 1e-15 * n2.max()
    q[20000, 2] = np.nan
    lo, hi = _numerics.sq_norm_range(q)
    assert not (lo >= 0) and not (hi >= 0)  # NaN fails every range test
    q[20000, 2] = np.inf
    assert _numerics.sq_norm_range(q)[1] == np.inf


@pytest.mark.parametrize("scale", [1e-6, 0.3, 3.0])
def test_orthonormalize_newton_equals_the_single_path_and_beats_the_svd(scale):
    """Newton's polar iteration: bit-identical on every path, within 2 ulps of the polar factor."""
    rng = np.random.default_rng(11)
    M = rl.so3.random(200, rng=rng) + scale * rng.normal(size=(200, 3, 3))
    M = M[np.linalg.det(M) > 0]
    Q = rl.so3.orthonormalize(M)
    for i in range(0, len(M), 17):
        np.testing.assert_array_equal(rl.so3.orthonormalize(M[i].tolist()), Q[i])
    U, _, Vt = np.linalg.svd(M)
    ref = U @ Vt
    assert np.abs(Q - ref).max() <= 1e-14  # LAPACK's own factors are the less exact ones
    assert np.abs(np.swapaxes(Q, -1, -2) @ Q - np.eye(3)).max() <= 5e-16


def test_orthonormalize_hands_reflections_and_ill_conditioned_matrices_to_the_svd():
    mirror = np.diag([1.0, 1.0, -1.0]) @ rl.so3.rot_z(0.3)
    Q = rl.so3.orthonormalize(mirror)  # det < 0: the nearest rotation, not the polar factor
    assert rl.so3.is_rotation_matrix(Q) and np.linalg.det(Q) > 0
    np.testing.assert_array_equal(rl.so3.orthonormalize([mirror.tolist()]), [Q])
    thin = np.diag([1.0, 1.0, 1e-11])  # condition 1e11: the SVD decides (it accepts it)
    np.testing.assert_allclose(rl.so3.orthonormalize(thin), np.eye(3), atol=1e-15)
    with pytest.raises(ValueError, match="rank-deficient"):
        rl.so3.orthonormalize(np.diag([1.0, 1.0, 1e-13]).tolist())
    with pytest.raises(ValueError, match="rank-deficient"):
        rl.so3.orthonormalize(np.zeros((4, 3, 3)))


@pytest.mark.parametrize("n", [1, 3, 100, 600, 9000])
@pytest.mark.parametrize("where", [0, -1])
def test_to_matrix_kernel_range_test_falls_back_to_full_validation(n, where):
    """quaternion.to_matrix tests the squared norms in its kernel; any row out of range, in any
    block, gets the full validation: the named error, or the rescaled rotation."""
    rng = np.random.default_rng(n)
    q = rng.normal(size=(n, 4))
    ref = rl.quaternion.to_matrix(q)
    for bad, expect in ((np.nan, "non-finite"), (np.inf, "non-finite"), (0.0, "zero quaternion")):
        qb = q.copy()
        qb[where] = bad
        with pytest.raises(ValueError, match=expect):
            rl.quaternion.to_matrix(qb)
    for scale in (2.0**-1000, 2.0**600):  # exact scalings whose squared norms leave the range
        qs = q.copy()
        qs[where] *= scale
        R = rl.quaternion.to_matrix(qs)
        assert np.abs(R - ref).max() <= 4e-15 and R.flags.c_contiguous


def test_half_sincos_tan_is_unit_and_matches_sin_and_cos():
    from rotlib import _numerics

    theta = np.concatenate([np.linspace(-30, 30, 20001), [1e-300, 1e300, np.pi, 3 * np.pi / 2]])
    c, s = _numerics.half_sincos_tan(theta)
    assert np.abs(np.hypot(c, s) - 1.0).max() <= 2.3e-16  # unit to an ulp
    assert np.abs(c - np.cos(theta / 2)).max() <= 4e-16 and np.abs(s - np.sin(theta / 2)).max() <= 4e-16
    c, s = _numerics.half_sincos_tan(np.array([np.pi / 2, np.pi, 3 * np.pi / 2]))
    np.testing.assert_array_equal(c, [np.sqrt(0.5), 0.0, -np.sqrt(0.5)])
    np.testing.assert_array_equal(s, [np.sqrt(0.5), 1.0, np.sqrt(0.5)])


@pytest.mark.parametrize("n", [1, 3, 100, 3000])
@pytest.mark.parametrize("where", [0, -1])
def test_rotate_kernel_range_test_falls_back_to_full_validation(n, where):
    """quaternion.rotate folds the normalization into one factor and tests the squared norms in its
    kernel; a row out of range, in any block, gets the named error or the rescaled result."""
    rng = np.random.default_rng(n)
    q, v = rng.normal(size=(n, 4)), rng.normal(size=(n, 3))
    ref = rl.quaternion.rotate(q, v)
    np.testing.assert_allclose(ref, np.einsum("nij,nj->ni", rl.quaternion.to_matrix(q), v), atol=1e-14)
    for bad, expect in ((np.nan, "non-finite"), (np.inf, "non-finite"), (0.0, "zero quaternion")):
        qb = q.copy()
        qb[where] = bad
        with pytest.raises(ValueError, match=expect):
            rl.quaternion.rotate(qb, v)
    for scale in (2.0**-1000, 2.0**600):
        qs = q.copy()
        qs[where] *= scale
        assert np.abs(rl.quaternion.rotate(qs, v) - ref).max() <= 4e-15


@pytest.mark.parametrize("n", [1, 3, 100, 3000, 9000])
@pytest.mark.parametrize("where", [0, -1])
def test_rotvec_kernels_range_test_falls_back_to_full_validation(n, where):
    """exp and from_rotvec test the norms they compute in the kernel; a zero, tiny, huge or
    non-finite vector in any row or block gets the full validation (a named error or the exact
    extreme-scale path)."""
    rng = np.random.default_rng(n)
    v = rng.normal(size=(n, 3))
    R, q = rl.axis_angle.exp(v), rl.quaternion.from_rotvec(v)
    for bad in (np.nan, np.inf):
        vb = v.copy()
        vb[where, 1] = bad
        for f in (rl.axis_angle.exp, rl.quaternion.from_rotvec):
            with pytest.raises(ValueError, match="non-finite"):
                f(vb)
    vb = v.copy()
    vb[where] = 1.5e308  # each entry finite, the length (2.6e308) not
    for f in (rl.axis_angle.exp, rl.quaternion.from_rotvec):
        with pytest.raises(ValueError, match="overflows"):
            f(vb)
    vz = v.copy()
    vz[where] = 0.0
    np.testing.assert_array_equal(rl.axis_angle.exp(vz)[where], np.eye(3))
    np.testing.assert_array_equal(rl.quaternion.from_rotvec(vz)[where], [1.0, 0.0, 0.0, 0.0])
    keep = np.arange(n) != (where % n)
    assert np.array_equal(rl.axis_angle.exp(vz)[keep], R[keep])
    assert np.array_equal(rl.quaternion.from_rotvec(vz)[keep], q[keep])
