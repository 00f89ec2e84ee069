"""rl.so3.mean and rl.quaternion.mean: the chordal L2 mean of rotations.

SciPy's ``Rotation.mean`` (Markley's eigenvector method) is the oracle;
hypothesis checks the invariances (q -> -q per input, a common rotation on
either side, permutations, weight scale) and the error contract.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import rotlib as rl

from .rotlib_helpers import quat_dist_up_to_sign, rotation_angle_error, unit_quaternions

Rotation = pytest.importorskip("scipy.spatial.transform").Rotation


def cluster(rng, n, spread):
    """n unit quaternions within about `spread` radians of a random centre, random signs."""
    centre = rl.quaternion.normalize(rng.normal(size=4))
    q = rl.quaternion.multiply(centre, rl.quaternion.from_rotvec(spread * rng.normal(size=(n, 3))))
    return q * rng.choice([-1.0, 1.0], size=(n, 1))


@st.composite
def quaternion_sets(draw, max_n=8):
    """A centre from unit_quaternions() and up to max_n rotations within 1 rad of it."""
    centre = draw(unit_quaternions())
    n = draw(st.integers(1, max_n))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    v = rng.normal(size=(n, 3))
    v *= rng.uniform(0, 1.0, size=(n, 1)) / np.linalg.norm(v, axis=1, keepdims=True).clip(1e-300)
    q = rl.quaternion.multiply(centre, rl.quaternion.from_rotvec(v))
    w = rng.uniform(0.1, 1.0, size=n)
    return q, w


# --- the simplest cases -------------------------------------------------------


def test_mean_of_one_rotation_is_itself():
    R = rl.so3.rot_x(0.7)
    np.testing.assert_allclose(rl.so3.mean(R[None]), R, atol=1e-15)
    q = rl.quaternion.from_matrix(R)
    np.testing.assert_allclose(rl.quaternion.mean(-q[None]), q, atol=1e-15)


def test_mean_about_one_axis_is_the_middle_angle():
    angles = np.radians([10.0, 20.0, 30.0])
    np.testing.assert_allclose(rl.so3.mean(rl.so3.rot_z(angles)), rl.so3.rot_z(np.radians(20.0)), atol=1e-15)
    # symmetric weights keep the middle; asymmetric ones pull towards the heavier rotation
    m = rl.quaternion.mean(rl.quaternion.from_axis_angle([0, 0, 1], angles), [1.0, 0.0, 0.0])
    np.testing.assert_allclose(m, rl.quaternion.from_axis_angle([0, 0, 1], angles[0]), atol=1e-15)


def test_quaternion_mean_is_canonical_and_unit(rng):
    for n in (1, 2, 5, 40):
        m = rl.quaternion.mean(cluster(rng, n, 0.8))
        assert m[0] >= 0, f"n={n}: mean {m} has w < 0"
        assert abs(np.linalg.norm(m) - 1) < 4e-16, f"n={n}: |mean| - 1 = {np.linalg.norm(m) - 1:.2e}"


def test_batched_sets_equal_one_at_a_time(rng):
    q = np.stack([cluster(rng, 6, 0.5) for _ in range(4)])   # (4, 6, 4)
    w = rng.uniform(0.1, 1, size=(4, 6))
    got = rl.quaternion.mean(q, w)
    R = rl.quaternion.to_matrix(q)
    gotR = rl.so3.mean(R, w)
    assert got.shape == (4, 4) and gotR.shape == (4, 3, 3)
    for i in range(4):
        np.testing.assert_array_equal(got[i], rl.quaternion.mean(q[i], w[i]), err_msg=f"set {i}")
        np.testing.assert_allclose(gotR[i], rl.so3.mean(R[i], w[i]), atol=1e-15, err_msg=f"set {i}")
    # one weight vector for every set
    np.testing.assert_allclose(rl.quaternion.mean(q, w[0]), [rl.quaternion.mean(x, w[0]) for x in q], atol=0)


# --- SciPy as the oracle ------------------------------------------------------


@pytest.mark.parametrize("spread", [1e-6, 0.1, 0.3, 0.6])
def test_agrees_with_scipy_rotation_mean(rng, spread):
    worst_q = worst_R = 0.0
    for trial in range(100):
        n = int(rng.integers(1, 60))
        q = cluster(rng, n, spread)
        w = None if trial % 3 == 0 else rng.uniform(0, 1, size=n) + 1e-3
        ref = Rotation.from_quat(q, scalar_first=True).mean(w)
        ref_q = ref.as_quat(scalar_first=True)
        got_q = rl.quaternion.mean(q, w)
        got_R = rl.so3.mean(rl.quaternion.to_matrix(q), w)
        worst_q = max(worst_q, float(quat_dist_up_to_sign(got_q, ref_q)))
        worst_R = max(worst_R, float(np.abs(got_R - ref.as_matrix()).max()))
    assert worst_q <= 1e-14, f"quaternion.mean vs SciPy, spread {spread}: max |dq| = {worst_q:.2e}"
    assert worst_R <= 1e-14, f"so3.mean vs SciPy, spread {spread}: max |dR| = {worst_R:.2e}"


def test_matrix_and_quaternion_means_are_the_same_rotation(rng):
    for spread in (0.05, 0.5, 1.2):
        q = cluster(rng, 25, spread)
        w = rng.uniform(0.1, 1, size=25)
        a = rl.quaternion.to_matrix(rl.quaternion.mean(q, w))
        b = rl.so3.mean(rl.quaternion.to_matrix(q), w)
        np.testing.assert_allclose(a, b, atol=1e-14, err_msg=f"spread {spread}")


def test_mean_minimizes_the_chordal_cost(rng):
    # No nearby rotation has a smaller sum of squared Frobenius distances.
    R = rl.so3.random(12, rng=rng)
    w = rng.uniform(0.1, 1, 12)
    m = rl.so3.mean(R, w)

    def cost(X):
        return float(np.einsum("n,nij->", w, (X - R) ** 2))

    c0 = cost(m)
    for v in rng.normal(size=(50, 3)) * 1e-3:
        assert cost(m @ rl.axis_angle.exp(v)) > c0, f"perturbation {v} lowers the chordal cost"


# --- properties -----------------------------------------------------------------


@given(data=quaternion_sets(), signs=st.lists(st.sampled_from([-1.0, 1.0]), min_size=8, max_size=8))
def test_invariant_under_q_to_minus_q_per_input(data, signs):
    q, w = data
    flipped = q * np.array(signs[: len(q)])[:, None]
    np.testing.assert_allclose(rl.quaternion.mean(flipped, w), rl.quaternion.mean(q, w), atol=1e-15)


@given(data=quaternion_sets(), left=unit_quaternions(), right=unit_quaternions())
def test_equivariant_under_a_common_rotation(data, left, right):
    q, w = data
    moved = rl.quaternion.multiply(rl.quaternion.multiply(left, q), right)
    expected = rl.quaternion.multiply(rl.quaternion.multiply(left, rl.quaternion.mean(q, w)), right)
    assert quat_dist_up_to_sign(rl.quaternion.mean(moved, w), expected) < 1e-14
    R = rl.quaternion.to_matrix(q)
    L, Rr = rl.quaternion.to_matrix(left), rl.quaternion.to_matrix(right)
    got = rl.so3.mean(L @ R @ Rr, w)
    assert rotation_angle_error(got, L @ rl.so3.mean(R, w) @ Rr) < 1e-14


@given(data=quaternion_sets(), scale=st.sampled_from([1e-6, 3.0, 1e8]), seed=st.integers(0, 1000))
def test_invariant_under_permutation_and_weight_scale(data, scale, seed):
    q, w = data
    p = np.random.default_rng(seed).permutation(len(q))
    a = rl.quaternion.mean(q, w)
    np.testing.assert_allclose(rl.quaternion.mean(q[p], w[p] * scale), a, atol=1e-15)
    np.testing.assert_allclose(rl.quaternion.mean(q[p] * 2.5, w[p]), a, atol=1e-15)   # norms ignored


def test_inputs_not_modified(rng):
    q = cluster(rng, 5, 0.3)
    w = rng.uniform(size=5)
    q0, w0 = q.copy(), w.copy()
    rl.quaternion.mean(q, w)
    R = rl.quaternion.to_matrix(q)
    R0 = R.copy()
    rl.so3.mean(R, w)
    np.testing.assert_array_equal(q, q0)
    np.testing.assert_array_equal(w, w0)
    np.testing.assert_array_equal(R, R0)


# --- the error contract ----------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: rl.so3.mean(np.zeros((0, 3, 3))), "R is empty"),
        (lambda: rl.quaternion.mean(np.zeros((0, 4))), "q is empty"),
        (lambda: rl.so3.mean(np.eye(3)), r"R must have shape \(\.\.\., n, 3, 3\)"),
        (lambda: rl.quaternion.mean([1.0, 0, 0, 0]), r"q must have shape \(\.\.\., n, 4\)"),
        (lambda: rl.quaternion.mean(np.zeros((2, 3))), r"q must have shape"),
        (lambda: rl.so3.mean([np.eye(3), 2 * np.eye(3)]), "R is not orthogonal"),
        (lambda: rl.so3.mean([np.eye(3), np.diag([1.0, 1, -1])]), "reflection"),
        (lambda: rl.quaternion.mean([[1.0, 0, 0, 0], [0, 0, 0, 0]]), "zero quaternion"),
        (lambda: rl.quaternion.mean([[1.0, 0, 0, 0], [np.nan, 0, 0, 0]]), "q contains non-finite"),
        (lambda: rl.quaternion.mean(np.eye(4)[:2], [1.0, -0.5]),
         r"weights must be non-negative, got -0\.5 at index 1"),
        (lambda: rl.quaternion.mean(np.eye(4)[:2], [0.0, 0.0]), "weights sum to zero"),
        (lambda: rl.quaternion.mean(np.eye(4)[:2], [1.0, 1, 1]), r"weights must have shape \(\.\.\., 2\)"),
        (lambda: rl.so3.mean(np.stack([np.eye(3)] * 2), 1.0), r"weights must have shape \(\.\.\., 2\)"),
        (lambda: rl.quaternion.mean(np.eye(4)[:2], [1.0, np.inf]), "weights contains non-finite"),
        (lambda: rl.quaternion.mean(np.ones((3, 2, 4)), np.ones((2, 2))), "does not broadcast"),
    ],
)
def test_errors(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_non_unique_mean_is_an_error():
    # the identity and a half-turn about z, equal weights: K = diag(1/2, 0, 0, 1/2),
    # so every unit combination of (1,0,0,0) and (0,0,0,1), i.e. every rotation
    # about z, is an equally good mean
    q = [[1.0, 0, 0, 0], [0, 0, 0, 1.0]]
    with pytest.raises(ValueError, match="the mean of q is not unique"):
        rl.quaternion.mean(q)
    with pytest.raises(ValueError, match="the chordal mean of R is not unique"):
        rl.so3.mean(rl.quaternion.to_matrix(q))
    # three half-turns about x, y, z: the mean matrix is -I/3 (rank 3, det < 0, s2 = s3)
    R = [rl.so3.rot_x(np.pi), rl.so3.rot_y(np.pi), rl.so3.rot_z(np.pi)]
    with pytest.raises(ValueError, match="not unique"):
        rl.so3.mean(R)
    # in a batch the message names the set
    good = rl.quaternion.from_axis_angle([0, 0, 1], [0.1, 0.2])
    with pytest.raises(ValueError, match=r"set at batch index \(1,\)"):
        rl.quaternion.mean(np.stack([good, np.array(q)]))
    # unequal weights make it unique again
    np.testing.assert_allclose(rl.quaternion.mean(q, [2.0, 1.0]), [1.0, 0, 0, 0], atol=0)
