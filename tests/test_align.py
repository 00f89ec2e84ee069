"""rl.so3.align_vectors: Wahba's problem by weighted Kabsch (SVD).

SciPy's ``Rotation.align_vectors`` (same argument order, a ~ R @ b) is the
oracle; SciPy returns the root-sum-square residual, rotlib the root mean
square. Hypothesis checks equivariance and the single-pair rule.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import rotlib as rl

from .rotlib_helpers import rotation_angle_error, rotation_matrices, unit_axes

Rotation = pytest.importorskip("scipy.spatial.transform").Rotation


def noisy_pairs(rng, n, noise):
    R = rl.so3.random(rng=rng)
    b = rng.normal(size=(n, 3))
    a = b @ R.T + noise * rng.normal(size=(n, 3))
    return a, b, R


def test_three_axes_rotated_by_90_degrees():
    b = np.eye(3)
    R_true = rl.so3.rot_z(np.pi / 2)
    R, rmsd = rl.so3.align_vectors(b @ R_true.T, b)
    np.testing.assert_allclose(R, R_true, atol=1e-15)
    assert rmsd < 1e-15


def test_exact_data_recovered(rng):
    for n in (2, 3, 10, 200):
        a, b, R_true = noisy_pairs(rng, n, 0.0)
        R, rmsd = rl.so3.align_vectors(a, b)
        assert rotation_angle_error(R, R_true) < 1e-14, f"n={n}"
        assert rmsd < 1e-14, f"n={n}: rmsd {rmsd:.2e}"


def test_rmsd_is_the_weighted_rms_residual(rng):
    a, b, _ = noisy_pairs(rng, 30, 0.05)
    w = rng.uniform(0.1, 2.0, 30)
    R, rmsd = rl.so3.align_vectors(a, b, w)
    res = np.linalg.norm(a - b @ R.T, axis=1)
    np.testing.assert_allclose(rmsd, np.sqrt(np.sum(w * res**2) / w.sum()), rtol=1e-14)


def test_reflection_excluded():
    # b mirrored through the xy plane: the best orthogonal map is a reflection;
    # the det correction gives the best rotation instead
    b = np.array([[1.0, 0, 0], [0, 2, 0], [0, 0, 3], [1, 1, 1]])
    a = b * [1, 1, -1]
    R, rmsd = rl.so3.align_vectors(a, b)
    assert abs(np.linalg.det(R) - 1) < 1e-14
    assert rmsd > 0.5


@pytest.mark.parametrize("noise", [0.0, 1e-3, 0.1])
def test_agrees_with_scipy_align_vectors(rng, noise):
    worst_R = worst_r = 0.0
    for trial in range(100):
        n = int(rng.integers(2, 50))
        a, b, _ = noisy_pairs(rng, n, noise)
        w = None if trial % 2 else rng.uniform(0.01, 3.0, n)
        ref, rssd = Rotation.align_vectors(a, b, w)
        R, rmsd = rl.so3.align_vectors(a, b, w)
        total = n if w is None else w.sum()
        worst_R = max(worst_R, float(np.abs(R - ref.as_matrix()).max()))
        # SciPy's rssd is the square root of an expanded sum with cancellation
        # (it is ~5e-7 for exact data); compare the squares on the scale of the data
        scale = np.sum((1.0 if w is None else w) * (np.sum(a**2, 1) + np.sum(b**2, 1)))
        worst_r = max(worst_r, abs(rmsd**2 * total - rssd**2) / scale)
    assert worst_R <= 1e-14, f"align_vectors vs SciPy, noise {noise}: max |dR| = {worst_R:.2e}"
    assert worst_r <= 1e-14, f"rmsd**2 * sum w vs SciPy's rssd**2, noise {noise}: {worst_r:.2e}"


def test_single_pair_is_the_minimal_rotation(rng):
    for _ in range(50):
        a, b = rng.normal(size=(2, 3))
        R, rmsd = rl.so3.align_vectors(a[None], b[None])
        ref, _ = Rotation.align_vectors(a[None], b[None])
        np.testing.assert_allclose(R, ref.as_matrix(), atol=1e-14)
        # R b is along a; the axis is perpendicular to both
        np.testing.assert_allclose(R @ b / np.linalg.norm(b), a / np.linalg.norm(a), atol=1e-15)
        np.testing.assert_allclose(rmsd, abs(np.linalg.norm(a) - np.linalg.norm(b)), atol=1e-14)


def test_single_pair_opposite_and_equal():
    R, _ = rl.so3.align_vectors([[-2.0, 0, 0]], [[1.0, 0, 0]])
    np.testing.assert_allclose(R @ [1.0, 0, 0], [-1.0, 0, 0], atol=1e-15)
    assert abs(np.linalg.det(R) - 1) < 1e-15
    # documented axis: b x e_k with e_k the axis of b's smallest component (here e_y -> z)
    np.testing.assert_allclose(rl.axis_angle.log(R), [0, 0, np.pi], atol=1e-15)
    R, rmsd = rl.so3.align_vectors([[0, 3.0, 0]], [[0, 3.0, 0]])
    np.testing.assert_allclose(R, np.eye(3), atol=0)
    assert rmsd == 0


@given(Q=rotation_matrices(), k=unit_axes(), seed=st.integers(0, 10_000))
def test_equivariance_under_common_rotations(Q, k, seed):
    # align(P a, Q b) = P R Q^T for rotations P, Q
    rng = np.random.default_rng(seed)
    a, b, _ = noisy_pairs(rng, 6, 0.05)
    P = rl.axis_angle.exp(k * 2.0)
    R, r = rl.so3.align_vectors(a, b)
    R2, r2 = rl.so3.align_vectors(a @ P.T, b @ Q.T)
    assert rotation_angle_error(R2, P @ R @ Q.T) < 1e-13
    np.testing.assert_allclose(r2, r, rtol=1e-12)


@given(seed=st.integers(0, 10_000), scale=st.sampled_from([1e-3, 7.0, 1e6]))
def test_weight_scale_and_order_do_not_matter(seed, scale):
    rng = np.random.default_rng(seed)
    a, b, _ = noisy_pairs(rng, 7, 0.1)
    w = rng.uniform(0.1, 1, 7)
    p = rng.permutation(7)
    R, r = rl.so3.align_vectors(a, b, w)
    R2, r2 = rl.so3.align_vectors(a[p], b[p], scale * w[p])
    np.testing.assert_allclose(R2, R, atol=1e-14)
    np.testing.assert_allclose(r2, r, rtol=1e-12)


def test_batched_equals_one_at_a_time(rng):
    sets = [noisy_pairs(rng, 5, 0.05)[:2] for _ in range(3)]
    a = np.stack([s[0] for s in sets])
    b = np.stack([s[1] for s in sets])
    R, r = rl.so3.align_vectors(a, b)
    assert R.shape == (3, 3, 3) and r.shape == (3,)
    for i in range(3):
        Ri, ri = rl.so3.align_vectors(a[i], b[i])
        np.testing.assert_allclose(R[i], Ri, atol=1e-15, err_msg=f"set {i}")
        np.testing.assert_allclose(r[i], ri, rtol=1e-14, err_msg=f"set {i}")


@pytest.mark.parametrize(
    ("a", "b", "weights", "match"),
    [
        (np.zeros((0, 3)), np.zeros((0, 3)), None, "a is empty"),
        (np.ones((3, 3)), np.ones((2, 3)), None, "a and b must have the same shape"),
        ([1.0, 0, 0], [1.0, 0, 0], None, r"a must have shape \(\.\.\., n, 3\)"),
        (np.ones((2, 2)), np.ones((2, 2)), None, r"a must have shape \(\.\.\., 3\)"),
        ([[1.0, 0, 0]], [[0.0, 0, 0]], None, "b is a zero vector"),
        ([[0.0, 0, 0]], [[1.0, 0, 0]], None, "a is a zero vector"),
        ([[1.0, 0, 0], [2, 0, 0]], [[0, 1.0, 0], [0, -3, 0]], None, "not unique"),      # collinear
        (np.zeros((4, 3)), np.zeros((4, 3)), None, "not unique"),                        # all zero
        (np.eye(3), np.eye(3), [1.0, 0.0, 0.0], "not unique"),                           # one pair weighted
        (np.eye(3), np.eye(3), [1.0, -1.0, 1.0], "weights must be non-negative"),
        (np.eye(3), np.eye(3), [1.0, 1.0], r"weights must have shape \(\.\.\., 3\)"),
        (np.eye(3), [[np.nan, 0, 0]] * 3, None, "b contains non-finite"),
    ],
)
def test_errors(a, b, weights, match):
    with pytest.raises(ValueError, match=match):
        rl.so3.align_vectors(a, b, weights)
