"""rl.quaternion.integrate: body-rate integration with exact exponential steps.

Constant rates are compared with the closed form q0 exp(omega t / 2); varying
rates with the step-by-step product built from SciPy's rotation vectors.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import rotlib as rl

from .rotlib_helpers import quat_dist_up_to_sign, unit_quaternions

Rotation = pytest.importorskip("scipy.spatial.transform").Rotation


def test_quarter_turn_about_z():
    q = rl.quaternion.integrate(rl.quaternion.identity(), np.tile([0, 0, np.pi / 2], (10, 1)), 0.1)
    assert q.shape == (11, 4)
    np.testing.assert_allclose(q[-1], rl.quaternion.from_axis_angle([0, 0, 1], np.pi / 2), atol=1e-15)
    np.testing.assert_array_equal(q[0], [1.0, 0, 0, 0])


@pytest.mark.parametrize("n", [1, 2, 3, 7, 64, 1000, 4097])
def test_constant_rate_matches_closed_form(rng, n):
    q0 = rl.quaternion.normalize(rng.normal(size=4))
    omega = rng.normal(size=3) * 2.0
    dt = 0.013
    q = rl.quaternion.integrate(q0, np.tile(omega, (n, 1)), dt)
    t = dt * np.arange(n + 1)
    exact = rl.quaternion.multiply(q0, rl.quaternion.from_rotvec(t[:, None] * omega))
    err = quat_dist_up_to_sign(q, exact).max()
    assert err < 2e-15 * max(1.0, np.log2(n)), f"n={n}: max error {err:.2e}"
    assert np.abs(np.linalg.norm(q, axis=-1) - 1).max() < 4e-16


def test_body_rate_multiplies_on_the_right(rng):
    # A body rate about the body x axis, starting from a rotated q0, turns about
    # q0's rotated x axis in space: R(t) = R0 Rx(w t), not Rx(w t) R0.
    q0 = rl.quaternion.from_axis_angle([0, 0, 1], np.pi / 2)
    q = rl.quaternion.integrate(q0, [[1.0, 0, 0]], 0.5)[-1]
    R = rl.quaternion.to_matrix(q)
    np.testing.assert_allclose(R, rl.so3.rot_z(np.pi / 2) @ rl.so3.rot_x(0.5), atol=1e-15)


def test_varying_rates_match_stepwise_product(rng):
    n = 300
    omega = np.cumsum(rng.normal(size=(n, 3)), axis=0) * 0.1
    dt = rng.uniform(0.001, 0.02, size=n)
    q0 = rl.quaternion.normalize(rng.normal(size=4))
    got = rl.quaternion.integrate(q0, omega, dt)
    ref = Rotation.from_quat(q0, scalar_first=True)
    for k in range(n):
        ref = ref * Rotation.from_rotvec(omega[k] * dt[k])
        if k % 37 == 0 or k == n - 1:
            d = quat_dist_up_to_sign(got[k + 1], ref.as_quat(scalar_first=True))
            assert d < 1e-13, f"step {k + 1}: |q - q_ref| = {d:.2e}"


def test_batch_of_trajectories_equals_one_at_a_time(rng):
    q0 = rl.quaternion.normalize(rng.normal(size=(4, 4)))
    omega = rng.normal(size=(4, 9, 3))
    dt = rng.uniform(0.01, 0.1, size=(4, 9))
    q = rl.quaternion.integrate(q0, omega, dt)
    assert q.shape == (4, 10, 4)
    for i in range(4):
        np.testing.assert_allclose(q[i], rl.quaternion.integrate(q0[i], omega[i], dt[i]), atol=1e-15)
    # one q0 for every trajectory, one scalar dt
    assert rl.quaternion.integrate(q0[0], omega, 0.1).shape == (4, 10, 4)


def test_zero_steps_and_zero_rate(rng):
    q0 = rl.quaternion.normalize(rng.normal(size=4))
    np.testing.assert_array_equal(rl.quaternion.integrate(q0, np.zeros((0, 3)), 0.1), q0[None])
    q = rl.quaternion.integrate(q0, np.zeros((5, 3)), 0.1)
    np.testing.assert_allclose(q, np.tile(q0, (6, 1)), atol=1e-16)


def test_backwards_step_undoes_forwards(rng):
    q0 = rl.quaternion.normalize(rng.normal(size=4))
    omega = rng.normal(size=(20, 3))
    fwd = rl.quaternion.integrate(q0, omega, 0.05)
    back = rl.quaternion.integrate(fwd[-1], omega[::-1], -0.05)
    assert quat_dist_up_to_sign(back[-1], q0) < 1e-14


@given(q0=unit_quaternions(), left=unit_quaternions(), seed=st.integers(0, 10_000))
def test_sign_and_left_equivariance(q0, left, seed):
    rng = np.random.default_rng(seed)
    omega = rng.normal(size=(12, 3))
    q = rl.quaternion.integrate(q0, omega, 0.07)
    np.testing.assert_allclose(rl.quaternion.integrate(-q0, omega, 0.07), -q, atol=1e-15)
    moved = rl.quaternion.integrate(rl.quaternion.multiply(left, q0), omega, 0.07)
    assert quat_dist_up_to_sign(moved, rl.quaternion.multiply(left, q)).max() < 1e-14


def test_inputs_not_modified(rng):
    q0 = rng.normal(size=4)
    omega = rng.normal(size=(5, 3))
    dt = np.full(5, 0.1)
    copies = [x.copy() for x in (q0, omega, dt)]
    rl.quaternion.integrate(q0, omega, dt)
    for x, c in zip((q0, omega, dt), copies, strict=True):
        np.testing.assert_array_equal(x, c)


@pytest.mark.parametrize(
    ("q0", "omega", "dt", "match"),
    [
        ([0.0, 0, 0, 0], np.zeros((3, 3)), 0.1, "zero quaternion"),
        ([1.0, 0, 0], np.zeros((3, 3)), 0.1, r"q0 must have shape \(\.\.\., 4\)"),
        ([1.0, 0, 0, 0], [0.0, 0, 1], 0.1, r"omega_body must have shape \(\.\.\., n, 3\)"),
        ([1.0, 0, 0, 0], np.zeros((3, 2)), 0.1, r"omega_body must have shape \(\.\.\., 3\)"),
        ([1.0, 0, 0, 0], np.zeros((3, 3)), [0.1, 0.2], r"dt must be a number or have shape \(\.\.\., 3\)"),
        ([1.0, 0, 0, 0], np.zeros((3, 3)), np.nan, "dt contains non-finite"),
        ([1.0, 0, 0, 0], [[0.0, np.inf, 0]], 0.1, "omega_body contains non-finite"),
        (np.ones((2, 4)), np.zeros((3, 5, 3)), 0.1, "does not broadcast"),
    ],
)
def test_errors(q0, omega, dt, match):
    with pytest.raises(ValueError, match=match):
        rl.quaternion.integrate(q0, omega, dt)
