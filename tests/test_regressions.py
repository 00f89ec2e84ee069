"""Named regression tests for the classic traps, and the slides' worked examples."""

from __future__ import annotations

import itertools
import math
import warnings

import numpy as np
import pytest

import rotlib as rl

from .rotlib_helpers import (
    ALL_SEQUENCES,
    EPS_TOL,
    PI,
    is_proper,
    max_abs,
    quat_dist_up_to_sign,
    ref_euler_matrix,
    ref_quat_to_matrix,
    ref_rodrigues,
    ref_rot,
    rotation_angle_error,
)

so3, eu, aa, qt, ip = rl.so3, rl.euler, rl.axis_angle, rl.quaternion, rl.interpolate


def _unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


# ---------------------------------------------------------------- half turns about mixed-sign axes
MIXED_AXES = {
    "(1,-1,1)/sqrt3": (1, -1, 1),
    "(1,-1,0)/sqrt2": (1, -1, 0),
    "(0,1,-1)/sqrt2": (0, 1, -1),
    "(-1,0,1)/sqrt2": (-1, 0, 1),
    "(1,1,1)/sqrt3": (1, 1, 1),
    "x": (1, 0, 0),
    "-y": (0, -1, 0),
    "z": (0, 0, 1),
}
for signs in itertools.product((1, -1), repeat=3):
    MIXED_AXES[f"signs{signs}(1,2,3)"] = tuple(s * c for s, c in zip(signs, (1, 2, 3), strict=True))
MIXED_AXES["(3,-1e-9,-2)"] = (3, -1e-9, -2)


def _half_turn(k):
    """Exact-as-possible rotation by pi about k: 2 k k^T - I."""
    k = _unit(k)
    return 2.0 * np.outer(k, k) - np.eye(3)


@pytest.mark.parametrize("k", list(MIXED_AXES.values()), ids=list(MIXED_AXES))
@pytest.mark.parametrize("build", ["outer", "rodrigues"])
def test_half_turn_mixed_sign_axis(k, build):
    k = _unit(k)
    R = _half_turn(k) if build == "outer" else ref_rodrigues(k, PI)
    # axis_angle.from_matrix
    k2, a2 = aa.from_matrix(R)
    assert abs(a2 - PI) <= EPS_TOL
    assert min(max_abs(k2, k), max_abs(k2, -k)) <= EPS_TOL, (k, k2)
    assert max_abs(aa.to_matrix(k2, a2), R) <= EPS_TOL
    # log
    v = aa.log(R)
    assert abs(np.linalg.norm(v) - PI) <= EPS_TOL
    assert min(max_abs(v, PI * k), max_abs(v, -PI * k)) <= EPS_TOL, (k, v)
    assert max_abs(aa.exp(v), R) <= EPS_TOL
    # quaternion.from_matrix: (0, +-k)
    q = qt.from_matrix(R)
    assert quat_dist_up_to_sign(q, np.concatenate([[0.0], k])) <= EPS_TOL, (k, q)
    assert max_abs(qt.to_matrix(q), R) <= EPS_TOL


def test_half_turns_in_one_batch():
    ks = np.array([_unit(k) for k in MIXED_AXES.values()])
    R = np.stack([_half_turn(k) for k in ks] + [np.eye(3), ref_rodrigues([1, 2, 3], 0.7)])
    v = aa.log(R)
    assert max_abs(aa.exp(v), R) <= EPS_TOL
    q = qt.from_matrix(R)
    assert max_abs(qt.to_matrix(q), R) <= EPS_TOL
    k2, a2 = aa.from_matrix(R)
    assert max_abs(aa.to_matrix(k2, a2), R) <= EPS_TOL


# ---------------------------------------------------------------- tiny angles
TINY = [1e-8, 1e-12, 1e-300, 0.0]
K_MIXED = _unit([1.0, -2.0, 3.0])


@pytest.mark.parametrize("theta", TINY, ids=[repr(t) for t in TINY])
def test_tiny_angle_exp_log(theta):
    v = theta * K_MIXED
    R = aa.exp(v)
    assert np.all(np.isfinite(R))
    expected = ref_rodrigues(K_MIXED, theta)
    assert max_abs(R, expected) <= 3e-16
    # off-diagonal entries carry the angle with full relative precision
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / 2
    np.testing.assert_allclose(w, v, rtol=1e-15, atol=0)
    back = aa.log(R)
    np.testing.assert_allclose(back, v, rtol=1e-14, atol=0)
    k, a = aa.from_matrix(R)
    if theta == 0.0:
        np.testing.assert_array_equal(k, [1.0, 0, 0])
        assert a == 0.0
    else:
        assert a == pytest.approx(theta, rel=1e-14)
        np.testing.assert_allclose(k, K_MIXED, rtol=0, atol=EPS_TOL)


@pytest.mark.parametrize("theta", TINY, ids=[repr(t) for t in TINY])
def test_tiny_angle_quaternion(theta):
    v = theta * K_MIXED
    q = qt.from_rotvec(v)
    np.testing.assert_allclose(q[1:], v / 2, rtol=1e-15, atol=0)
    assert q[0] == 1.0
    np.testing.assert_allclose(qt.to_rotvec(q), v, rtol=1e-14, atol=0)
    q2 = qt.from_axis_angle(K_MIXED, theta)
    assert max_abs(q2, q) <= 1e-16
    k, a = qt.to_axis_angle(q)
    if theta == 0.0:
        np.testing.assert_array_equal(k, [1.0, 0, 0])
        assert a == 0.0
    else:
        assert a == pytest.approx(theta, rel=1e-14)
        np.testing.assert_allclose(k, K_MIXED, rtol=0, atol=EPS_TOL)
    R = qt.to_matrix(q)
    back = qt.from_matrix(R)
    assert quat_dist_up_to_sign(back, q) <= 1e-16
    np.testing.assert_allclose(np.abs(back[1:]), np.abs(v / 2), rtol=1e-14, atol=0)
    assert qt.angle_between(qt.identity(), q) == pytest.approx(theta, rel=1e-14, abs=0)


@pytest.mark.parametrize("s", [1e-200, 1e-300, 1e-310, 1e-315, 3e-320], ids=repr)
def test_axis_is_unit_for_subnormal_vector_part(s):
    """q = (1, s, -s, s): the axis is exactly (1, -1, 1)/sqrt3 (scale by a power of 2 first)."""
    q = np.array([1.0, s, -s, s])
    k_true = np.array([1.0, -1.0, 1.0]) / math.sqrt(3)
    k, a = qt.to_axis_angle(q)
    assert abs(np.linalg.norm(k) - 1) <= 1e-15, k
    assert max_abs(k, k_true) <= 1e-15
    assert a > 0
    v = qt.to_rotvec(q)
    assert np.all(np.sign(v) == [1, -1, 1])
    R = np.eye(3) + 2 * s * np.array([[0.0, -1, -1], [1, 0, -1], [1, 1, 0]])  # hat(2 s (1,-1,1))
    k2, a2 = aa.from_matrix(R)
    assert abs(np.linalg.norm(k2) - 1) <= 1e-15, k2
    assert max_abs(k2, k_true) <= 1e-15


# ---------------------------------------------------------------- just below pi
@pytest.mark.parametrize("delta", [1e-4, 1e-8, 1e-12], ids=["pi-1e-4", "pi-1e-8", "pi-1e-12"])
@pytest.mark.parametrize("k", [(1, -1, 1), (0, 1, -1), (1, 2, 3)], ids=["(1,-1,1)", "(0,1,-1)", "(1,2,3)"])
def test_angle_just_below_pi(delta, k):
    k = _unit(k)
    theta = PI - delta
    R = ref_rodrigues(k, theta)
    k2, a2 = aa.from_matrix(R)
    assert abs(a2 - theta) <= EPS_TOL
    assert max_abs(k2, k) <= EPS_TOL, "below pi the axis is unique: it must not flip"
    v = aa.log(R)
    assert max_abs(v, theta * k) <= EPS_TOL
    q = qt.from_matrix(R)
    q_ref = np.concatenate([[math.cos(theta / 2)], math.sin(theta / 2) * k])
    assert quat_dist_up_to_sign(q, q_ref) <= EPS_TOL
    assert max_abs(qt.to_rotvec(q_ref), theta * k) <= EPS_TOL
    assert max_abs(qt.to_rotvec(-q_ref), theta * k) <= EPS_TOL


def test_exp_log_no_runtime_warnings():
    """Edge inputs must not leak RuntimeWarnings (overflow / divide / invalid) to users."""
    edge_q = np.array(
        [
            [1e-310, 1.0, 0.0, 0.0],
            [-1e-310, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
            [1.0, 1e-310, 0.0, 0.0],
            [1.0, 0.0, 0.0, 0.0],
            [5e-324, 0.6, 0.0, 0.8],
        ]
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        qt.to_rotvec(edge_q)
        qt.to_axis_angle(edge_q)
        R = qt.to_matrix(edge_q)
        aa.log(R)
        aa.from_matrix(R)
        qt.from_matrix(R)
        aa.exp(np.array([[1e-310, 0, 0], [0, 0, 0], [PI, 0, 0], [0, 5e-324, 0]]))
        qt.from_rotvec(np.array([[1e-310, 0, 0], [0, 0, 0], [0, 5e-324, 0]]))
        so3.angle_between(R, R[::-1])
        qt.angle_between(edge_q, edge_q[::-1])
        ip.slerp(edge_q, edge_q[::-1], 0.3)
        ip.slerp(edge_q, edge_q, 0.3)
        ip.slerp(edge_q, -edge_q, 0.3)
        for seq in ("ZYX", "zyz"):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", rl.GimbalLockWarning)
                eu.from_matrix(R, seq)


# ---------------------------------------------------------------- Euler traps
@pytest.mark.parametrize("seq", ALL_SEQUENCES)
def test_euler_outer_angles_never_minus_pi_with_signed_zeros(seq):
    """Half turns whose zero entries are -0.0: atan2(-0.0, -1) = -pi must be mapped to +pi."""
    mats = []
    for k in np.eye(3):
        R = 2.0 * np.outer(k, k) - np.eye(3)
        R[R == 0] = -0.0
        mats.append(R)
        mats.append(np.abs(R) * np.sign(R + 0.0))  # the +0.0 version
    mats = np.stack(mats)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rl.GimbalLockWarning)
        a = eu.from_matrix(mats, seq)
    assert np.all(a[:, [0, 2]] > -PI), a
    assert np.all(a[:, [0, 2]] <= PI), a
    assert max_abs(eu.to_matrix(a, seq), mats) <= EPS_TOL


@pytest.mark.parametrize("seq", ALL_SEQUENCES)
def test_gimbal_neighbourhood_scipy_breaker(seq):
    """pi/2 - 5e-8 (Tait-Bryan) / 5e-8 (proper): SciPy's as_euler loses ~1e-9 here; we must not."""
    mid = 5e-8 if is_proper(seq) else PI / 2 - 5e-8
    a = np.array([0.3, mid, -0.2])
    R = eu.to_matrix(a, seq)
    with warnings.catch_warnings():
        warnings.simplefilter("error", rl.GimbalLockWarning)
        back = eu.from_matrix(R, seq)
    assert max_abs(eu.to_matrix(back, seq), R) <= EPS_TOL
    assert rotation_angle_error(eu.to_matrix(back, seq), R) <= EPS_TOL


def test_gimbal_lock_batch_warns_exactly_once():
    a = np.zeros((50, 3))
    a[:, 0] = np.linspace(-3, 3, 50)
    a[:, 1] = PI / 2
    a[:, 2] = np.linspace(1, -1, 50)
    R = eu.to_matrix(a, "ZYX")
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        back = eu.from_matrix(R, "ZYX")
    assert sum(issubclass(w.category, rl.GimbalLockWarning) for w in rec) == 1
    np.testing.assert_array_equal(back[:, 2], 0.0)
    assert max_abs(eu.to_matrix(back, "ZYX"), R) <= EPS_TOL


# ---------------------------------------------------------------- the slides
@pytest.mark.parametrize("angles", [(0.3, -1.2, 2.5), (PI, PI / 2, -PI), (0.0, 0.0, 0.0)])
def test_slide_6_zyz_composition(angles):
    phi, theta, psi = angles
    expected = so3.rot_z(phi) @ so3.rot_y(theta) @ so3.rot_z(psi)
    assert max_abs(eu.to_matrix([phi, theta, psi], "ZYZ"), expected) <= EPS_TOL
    # the closed form printed on slide 6
    cf, sf, ct, st, cp, sp = (f(x) for x in angles for f in (np.cos, np.sin))
    closed = np.array(
        [
            [cf * ct * cp - sf * sp, -cf * ct * sp - sf * cp, cf * st],
            [sf * ct * cp + cf * sp, -sf * ct * sp + cf * cp, sf * st],
            [-st * cp, st * sp, ct],
        ]
    )
    assert max_abs(eu.to_matrix([phi, theta, psi], "ZYZ"), closed) <= EPS_TOL


@pytest.mark.parametrize("angles", [(0.3, -1.2, 2.5), (-2.0, 0.7, 0.1)])
def test_slide_7_zyx_composition(angles):
    phi, theta, psi = angles
    expected = so3.rot_z(phi) @ so3.rot_y(theta) @ so3.rot_x(psi)
    assert max_abs(eu.to_matrix([phi, theta, psi], "ZYX"), expected) <= EPS_TOL
    assert max_abs(expected, ref_rot("z", phi) @ ref_rot("y", theta) @ ref_rot("x", psi)) <= EPS_TOL


def test_slide_28_zyx_euler_is_xyz_fixed():
    phi, theta, psi = 0.4, -0.9, 2.2
    zyx = eu.to_matrix([phi, theta, psi], "ZYX")
    xyz_fixed = eu.to_matrix([psi, theta, phi], "xyz")
    assert max_abs(zyx, xyz_fixed) <= EPS_TOL
    assert max_abs(xyz_fixed, ref_euler_matrix([psi, theta, phi], "xyz")) <= EPS_TOL
    # and the extraction agrees
    R = eu.to_matrix([phi, theta, psi], "ZYX")
    np.testing.assert_allclose(eu.from_matrix(R, "xyz"), [psi, theta, phi], rtol=0, atol=EPS_TOL)


def test_slide_8_euler_distance_is_misleading():
    """r1 = (0, 90, 0) deg and r2 = (90, 89, 90)... differ by 'a lot' in angles, little in rotation."""
    r1 = np.radians([90.0, 90.0, 0.0])
    r2 = np.radians([0.0, 90.0, -90.0])
    R1, R2 = eu.to_matrix(r1, "ZYX"), eu.to_matrix(r2, "ZYX")
    assert np.linalg.norm(r1 - r2) > 2.0
    assert so3.angle_between(R1, R2) <= EPS_TOL  # the same orientation: gimbal lock


def test_slide_14_axis_angle_wraparound():
    """r1 = 179 deg about z, r2 = -179 deg about z: |r1 - r2| = 358 deg, true distance 2 deg."""
    r1 = np.radians([0.0, 0.0, 179.0])
    r2 = np.radians([0.0, 0.0, -179.0])
    assert np.degrees(np.linalg.norm(r1 - r2)) == pytest.approx(358.0)
    d = so3.angle_between(aa.exp(r1), aa.exp(r2))
    assert np.degrees(d) == pytest.approx(2.0, abs=1e-12)
    dq = qt.angle_between(qt.from_rotvec(r1), qt.from_rotvec(r2))
    assert np.degrees(dq) == pytest.approx(2.0, abs=1e-12)


def test_slides_17_18_differencing_rotations():
    """k1 = (pi/2, 0, 0), k2 = (0, pi/2, 0): naive |k1 - k2| = 127.28 deg; true 120 deg."""
    k1 = np.array([PI / 2, 0, 0])
    k2 = np.array([0, PI / 2, 0])
    assert np.degrees(np.linalg.norm(k1 - k2)) == pytest.approx(127.28, abs=5e-3)
    R1, R2 = aa.exp(k1), aa.exp(k2)
    # exp and the elementary rotations evaluate cos(pi/2) differently: agree to an ulp of 1
    np.testing.assert_allclose(R1, so3.rot_x(PI / 2), rtol=0, atol=2.3e-16)
    np.testing.assert_allclose(R2, so3.rot_y(PI / 2), rtol=0, atol=2.3e-16)
    R = R1.T @ R2  # slide 18: R = R_B1^T R_B2
    np.testing.assert_allclose(R, [[0, 0, 1], [-1, 0, 0], [0, -1, 0]], atol=1e-15)
    assert so3.angle_between(R1, R2) == pytest.approx(2 * PI / 3, abs=1e-15)
    assert np.degrees(so3.angle_between(R1, R2)) == pytest.approx(120.0, abs=1e-12)
    k, a = aa.from_matrix(R)
    assert a == pytest.approx(2 * PI / 3, abs=1e-15)
    np.testing.assert_allclose(np.abs(k), 1 / math.sqrt(3), rtol=0, atol=1e-15)  # (+-1,+-1,+-1)/sqrt3
    np.testing.assert_allclose(k, np.array([-1.0, 1.0, -1.0]) / math.sqrt(3), atol=1e-15)
    assert max_abs(aa.to_matrix(k, a), R) <= EPS_TOL


def test_slide_24_quaternion_rotation_example():
    """Q = (1/sqrt2, (0, 1/sqrt2, 0)) rotates P_a = (0, (1, 0, 0)) to P_b = (0, (0, 0, -1))."""
    Q = np.array([1 / math.sqrt(2), 0, 1 / math.sqrt(2), 0])
    P = np.array([0.0, 1, 0, 0])
    Pb = qt.multiply(qt.multiply(Q, P), qt.conjugate(Q))
    np.testing.assert_allclose(Pb, [0, 0, 0, -1], rtol=0, atol=1e-15)
    np.testing.assert_allclose(qt.rotate(Q, [1, 0, 0]), [0, 0, -1], rtol=0, atol=1e-15)
    np.testing.assert_allclose(qt.to_matrix(Q), so3.rot_y(PI / 2), rtol=0, atol=1e-15)


def test_slide_25_quaternion_difference():
    """Same rotations as slides 17-18 with quaternions: Q_cb = Q_ca Q_ba^-1, angle 2 pi/3."""
    Q_ba = qt.from_axis_angle([1, 0, 0], PI / 2)
    Q_ca = qt.from_axis_angle([0, 1, 0], PI / 2)
    np.testing.assert_allclose(Q_ba, [1 / math.sqrt(2), 1 / math.sqrt(2), 0, 0], atol=1e-16)
    Q_cb = qt.multiply(Q_ca, qt.inverse(Q_ba))
    # (1 + j)(1 - i) / 2 = (1 - i + j + k) / 2
    np.testing.assert_allclose(Q_cb, [0.5, -0.5, 0.5, 0.5], rtol=0, atol=1e-15)
    k, a = qt.to_axis_angle(Q_cb)
    assert a == pytest.approx(2 * PI / 3, abs=1e-15)
    np.testing.assert_allclose(k, np.array([-1.0, 1.0, 1.0]) / math.sqrt(3), rtol=0, atol=1e-15)
    # the body-frame difference of slide 18, Q_ba^-1 Q_ca, has the axis (-1, 1, -1)/sqrt3
    k2, a2 = qt.to_axis_angle(qt.multiply(qt.inverse(Q_ba), Q_ca))
    np.testing.assert_allclose(k2, np.array([-1.0, 1.0, -1.0]) / math.sqrt(3), rtol=0, atol=1e-15)
    assert a2 == pytest.approx(2 * PI / 3, abs=1e-15)
    assert qt.angle_between(Q_ba, Q_ca) == pytest.approx(2 * PI / 3, abs=1e-15)


def test_slide_26_lerp_is_not_a_rotation_slerp_is():
    R1, R2 = so3.rot_x(0.0), so3.rot_x(2.5)
    naive = ip.lerp_matrix(R1, R2, 0.5)
    assert not so3.is_rotation_matrix(naive)
    q = ip.slerp(qt.from_matrix(R1), qt.from_matrix(R2), 0.5)
    assert max_abs(qt.to_matrix(q), so3.rot_x(1.25)) <= EPS_TOL


# ---------------------------------------------------------------- input types
def _all_calls():
    q = [1, -1, 1, 1]  # integer-valued so that the int and float16 versions are exact
    R = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
    v = [1, -2, 3]
    return {
        "so3.rot_x": (so3.rot_x, [1]),
        "so3.hat": (so3.hat, [v]),
        "so3.vee": (so3.vee, [R]),
        "so3.check_rotation_matrix": (so3.check_rotation_matrix, [R]),
        "so3.orthonormalize": (so3.orthonormalize, [R]),
        "so3.angle_between": (so3.angle_between, [R, R]),
        "euler.to_matrix": (lambda a: eu.to_matrix(a, "ZYX"), [v]),
        "euler.from_matrix": (lambda m: eu.from_matrix(m, "XYZ"), [R]),
        "axis_angle.to_matrix": (aa.to_matrix, [v, 1]),
        "axis_angle.exp": (aa.exp, [v]),
        "axis_angle.log": (aa.log, [R]),
        "axis_angle.from_matrix": (aa.from_matrix, [R]),
        "quaternion.multiply": (qt.multiply, [q, q]),
        "quaternion.conjugate": (qt.conjugate, [q]),
        "quaternion.inverse": (qt.inverse, [q]),
        "quaternion.normalize": (qt.normalize, [q]),
        "quaternion.canonical": (qt.canonical, [q]),
        "quaternion.rotate": (qt.rotate, [q, v]),
        "quaternion.from_axis_angle": (qt.from_axis_angle, [v, 1]),
        "quaternion.to_axis_angle": (qt.to_axis_angle, [q]),
        "quaternion.from_matrix": (qt.from_matrix, [R]),
        "quaternion.to_matrix": (qt.to_matrix, [q]),
        "quaternion.angle_between": (qt.angle_between, [q, q]),
        "quaternion.from_rotvec": (qt.from_rotvec, [v]),
        "quaternion.to_rotvec": (qt.to_rotvec, [q]),
        "interpolate.slerp": (ip.slerp, [q, [1, 0, 0, 0], 0]),
        "interpolate.nlerp": (ip.nlerp, [q, [1, 0, 0, 0], 1]),
        "interpolate.lerp_matrix": (ip.lerp_matrix, [R, R, 0]),
    }


CALLS = _all_calls()


def _to_tuple(x):
    return tuple(_to_tuple(y) for y in x) if isinstance(x, list) else x
CONVERSIONS = {
    "list": lambda x: x,
    "tuple": lambda x: _to_tuple(x),
    "int64": lambda x: np.asarray(x, dtype=np.int64),
    "float32": lambda x: np.asarray(x, dtype=np.float32),
    "float16": lambda x: np.asarray(x, dtype=np.float16),
}  # fmt: skip


@pytest.mark.parametrize("conv", list(CONVERSIONS))
@pytest.mark.parametrize("name", list(CALLS))
def test_input_types_give_float64(name, conv):
    f, args = CALLS[name]
    ref = f(*[np.asarray(a, dtype=np.float64) for a in args])
    out = f(*[CONVERSIONS[conv](a) for a in args])
    ref_parts = ref if isinstance(ref, tuple) else (ref,)
    parts = out if isinstance(out, tuple) else (out,)
    for p, r in zip(parts, ref_parts, strict=True):
        p = np.asarray(p)
        if p.dtype == bool:
            continue
        assert p.dtype == np.float64, (name, conv, p.dtype)
        np.testing.assert_allclose(p, r, rtol=0, atol=1e-15)


def test_float32_rotation_accepted_where_rotation_required():
    R32 = eu.to_matrix([0.3, 0.2, 0.1], "ZYX").astype(np.float32)
    for f in (aa.log, qt.from_matrix, lambda m: eu.from_matrix(m, "ZYX")):
        out = f(R32)
        assert out.dtype == np.float64


# ---------------------------------------------------------------- no mutation
def _mutation_cases():
    rng = np.random.default_rng(0)
    q = rng.normal(size=(4, 4))
    q[:, 0] = -np.abs(q[:, 0])  # negative w: canonical() must flip a *copy*
    R = np.stack([ref_quat_to_matrix(x) for x in q])
    v = rng.normal(size=(4, 3))
    t = np.linspace(0, 1, 4)
    noisy = R + 1e-3
    return {
        "hat": (so3.hat, [v]),
        "vee": (so3.vee, [noisy]),
        "orthonormalize-svd": (lambda m: so3.orthonormalize(m, "svd"), [noisy]),
        "orthonormalize-gs": (lambda m: so3.orthonormalize(m, "gram_schmidt"), [noisy]),
        "check_rotation_matrix": (so3.check_rotation_matrix, [R]),
        "angle_between": (so3.angle_between, [R, R[::-1]]),
        "euler.to_matrix": (lambda a: eu.to_matrix(a, "zyz", degrees=True), [v]),
        "euler.from_matrix": (lambda m: eu.from_matrix(m, "ZYX", degrees=True), [R]),
        "axis_angle.to_matrix": (aa.to_matrix, [v, t]),
        "axis_angle.exp": (aa.exp, [v]),
        "axis_angle.log": (aa.log, [R]),
        "axis_angle.from_matrix": (aa.from_matrix, [R]),
        "multiply": (qt.multiply, [q, q[::-1]]),
        "conjugate": (qt.conjugate, [q]),
        "inverse": (qt.inverse, [q]),
        "normalize": (qt.normalize, [q]),
        "canonical": (qt.canonical, [q]),
        "rotate": (qt.rotate, [q, v]),
        "from_axis_angle": (qt.from_axis_angle, [v, t]),
        "to_axis_angle": (qt.to_axis_angle, [q]),
        "quaternion.from_matrix": (qt.from_matrix, [R]),
        "quaternion.to_matrix": (qt.to_matrix, [q]),
        "quaternion.angle_between": (qt.angle_between, [q, -q]),
        "from_rotvec": (qt.from_rotvec, [v]),
        "to_rotvec": (qt.to_rotvec, [q]),
        "slerp": (ip.slerp, [q, -q[::-1], t]),
        "nlerp": (ip.nlerp, [q, -q[::-1], t]),
        "lerp_matrix": (ip.lerp_matrix, [R, R[::-1], t]),
    }


MUTATION = _mutation_cases()


@pytest.mark.parametrize("name", list(MUTATION))
def test_functions_never_mutate_inputs(name):
    f, args = MUTATION[name]
    args = [np.array(a, copy=True) for a in args]
    before = [a.copy() for a in args]
    f(*args)
    for a, b in zip(args, before, strict=True):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("name", list(MUTATION))
def test_outputs_do_not_alias_inputs(name):
    """Writing into a result must not change the caller's input."""
    f, args = MUTATION[name]
    args = [np.array(a, copy=True) for a in args]
    out = f(*args)
    for p in out if isinstance(out, tuple) else (out,):
        p = np.asarray(p)
        for a in args:
            assert not np.shares_memory(p, a), name
