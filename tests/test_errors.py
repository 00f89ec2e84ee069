"""The error contract (README and book/api.md): bad input gets a ValueError naming the argument.

Each bad input is its own test id. The argument name expected in the message is
read from the function's signature, so the test checks that the message names
the argument the caller actually passed.
"""

from __future__ import annotations

import inspect
import math
import re
import warnings

import numpy as np
import pytest

import rotlib as rl

from .rotlib_helpers import PI, PROPER, TAIT_BRYAN

so3, eu, aa, qt, ip = rl.so3, rl.euler, rl.axis_angle, rl.quaternion, rl.interpolate

Q = np.array([0.5, -0.5, 0.5, 0.5])
Q2 = np.array([math.cos(0.3), 0.0, math.sin(0.3), 0.0])
R_ = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
V = np.array([0.1, -0.2, 0.3])

# (function, valid positional args, kind of each array arg: "s" angle (...), "v3", "q", "m")
FUNCS = {
    "so3.rot_x": (so3.rot_x, [0.3], ["s"]),
    "so3.rot_y": (so3.rot_y, [0.3], ["s"]),
    "so3.rot_z": (so3.rot_z, [0.3], ["s"]),
    "so3.hat": (so3.hat, [V], ["v3"]),
    "so3.vee": (so3.vee, [R_ - R_.T], ["m"]),
    "so3.is_rotation_matrix": (so3.is_rotation_matrix, [R_], ["m"]),
    "so3.check_rotation_matrix": (so3.check_rotation_matrix, [R_], ["m"]),
    "so3.orthonormalize": (so3.orthonormalize, [R_], ["m"]),
    "so3.orthogonality_error": (so3.orthogonality_error, [R_], ["m"]),
    "so3.angle_between": (so3.angle_between, [R_, np.eye(3)], ["m", "m"]),
    "euler.to_matrix": (eu.to_matrix, [V, "ZYX"], ["v3", None]),
    "euler.from_matrix": (eu.from_matrix, [R_, "ZYX"], ["m", None]),
    "euler.rates_matrix": (eu.rates_matrix, [V, "ZYX"], ["v3", None]),
    "axis_angle.to_matrix": (aa.to_matrix, [V, 0.4], ["v3", "s"]),
    "axis_angle.from_matrix": (aa.from_matrix, [R_], ["m"]),
    "axis_angle.exp": (aa.exp, [V], ["v3"]),
    "axis_angle.log": (aa.log, [R_], ["m"]),
    "quaternion.multiply": (qt.multiply, [Q, Q2], ["q", "q"]),
    "quaternion.conjugate": (qt.conjugate, [Q], ["q"]),
    "quaternion.inverse": (qt.inverse, [Q], ["q"]),
    "quaternion.normalize": (qt.normalize, [Q], ["q"]),
    "quaternion.canonical": (qt.canonical, [Q], ["q"]),
    "quaternion.rotate": (qt.rotate, [Q, V], ["q", "v3"]),
    "quaternion.from_axis_angle": (qt.from_axis_angle, [V, 0.4], ["v3", "s"]),
    "quaternion.to_axis_angle": (qt.to_axis_angle, [Q], ["q"]),
    "quaternion.from_rotvec": (qt.from_rotvec, [V], ["v3"]),
    "quaternion.to_rotvec": (qt.to_rotvec, [Q], ["q"]),
    "quaternion.from_matrix": (qt.from_matrix, [R_], ["m"]),
    "quaternion.to_matrix": (qt.to_matrix, [Q], ["q"]),
    "quaternion.angle_between": (qt.angle_between, [Q, Q2], ["q", "q"]),
    "interpolate.slerp": (ip.slerp, [Q, Q2, 0.5], ["q", "q", "s"]),
    "interpolate.nlerp": (ip.nlerp, [Q, Q2, 0.5], ["q", "q", "s"]),
    "interpolate.lerp_matrix": (ip.lerp_matrix, [R_, np.eye(3), 0.5], ["m", "m", "s"]),
}

WRONG_SHAPE = {  # a wrong trailing shape per kind, and the expected trailing size
    "v3": ((7, 2), r"3"),
    "q": ((7, 3), r"4"),
    "m": ((7, 3, 2), r"3\s*[,x×]\s*3"),
}


def _param_name(f, i):
    return list(inspect.signature(f).parameters)[i]


def names_argument(msg: str, name: str) -> bool:
    """True if ``msg`` names the argument ``name`` (not just contains the letter)."""
    pat = re.escape(name)
    if re.match(rf"{pat}\b", msg):
        return True
    forms = [
        rf"[`'\"]{pat}[`'\"]",
        rf"\b{pat}\s*[=:\[]",
        rf"argument {pat}\b",
        rf"\b{pat} (must|contains|is|has)\b",
    ]
    if any(re.search(f, msg) for f in forms):
        return True
    return len(name) > 1 and re.search(rf"(?<![\w.]){pat}(?![\w(])", msg) is not None


def test_names_argument_helper():
    assert names_argument("angle contains non-finite values", "angle")
    assert names_argument("bad input: 'a' has NaN", "a")
    assert not names_argument("R1 must be a rotation", "R")
    assert not names_argument("this is a reflection", "a")


def _call(f, args):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rl.GimbalLockWarning)
        return f(*args)


def _cases_nonfinite():
    for fname, (f, args, kinds) in FUNCS.items():
        for i, kind in enumerate(kinds):
            if kind is None:
                continue
            for label, bad in (("nan", np.nan), ("inf", np.inf), ("-inf", -np.inf)):
                yield pytest.param(f, args, i, bad, id=f"{fname}-{_param_name(f, i)}-{label}")


@pytest.mark.parametrize("f, args, i, bad", list(_cases_nonfinite()))
def test_nonfinite_raises(f, args, i, bad):
    a = np.array(args[i], dtype=float, copy=True)
    a.flat[-1] = bad
    batch = np.stack([np.array(args[i], dtype=float), a])  # the bad value hides in a batch
    for x in (a, batch):
        new = list(args)
        new[i] = x
        with pytest.raises(ValueError) as exc:
            _call(f, new)
        msg = str(exc.value)
        assert names_argument(msg, _param_name(f, i)), msg
        assert re.search(r"nan|inf|finite", msg, re.I), msg


def _cases_shape():
    for fname, (f, args, kinds) in FUNCS.items():
        for i, kind in enumerate(kinds):
            if kind in WRONG_SHAPE:
                yield pytest.param(f, args, i, kind, id=f"{fname}-{_param_name(f, i)}")


@pytest.mark.parametrize("f, args, i, kind", list(_cases_shape()))
def test_wrong_shape_raises(f, args, i, kind):
    shape, expected = WRONG_SHAPE[kind]
    new = list(args)
    new[i] = np.ones(shape)
    with pytest.raises(ValueError) as exc:
        _call(f, new)
    msg = str(exc.value)
    assert names_argument(msg, _param_name(f, i)), msg
    assert str(shape) in msg, f"received shape {shape} not in: {msg}"
    assert re.search(expected, msg.replace(str(shape), "")), f"expected shape not in: {msg}"


@pytest.mark.parametrize(
    "f, args",
    [
        pytest.param(qt.multiply, [np.ones((2, 4)), np.ones((3, 4))], id="multiply"),
        pytest.param(aa.to_matrix, [np.ones((5, 3)), np.ones(4)], id="axis_angle.to_matrix"),
        pytest.param(ip.slerp, [np.ones((2, 4)), np.ones((3, 4)), 0.5], id="slerp-q"),
        pytest.param(ip.slerp, [Q, Q2, np.ones((2, 3))], id="slerp-t-ok"),
        pytest.param(ip.slerp, [np.ones((5, 4)), Q2, np.ones(3)], id="slerp-t"),
        pytest.param(qt.rotate, [np.ones((2, 4)), np.ones((3, 3))], id="rotate"),
    ],
)
def test_non_broadcastable_raises(f, args):
    if np.shape(args[-1]) == (2, 3):  # control case: that one broadcasts fine
        assert f(*args).shape == (2, 3, 4)
        return
    with pytest.raises(ValueError):
        f(*args)


def test_scalar_where_vector_expected():
    with pytest.raises(ValueError, match=r"v"):
        so3.hat(1.0)
    with pytest.raises(ValueError, match=r"q"):
        qt.to_matrix(1.0)


# ---------------------------------------------------------------- zero quaternion
ZERO_Q_FUNCS = [
    ("normalize", qt.normalize, [Q], 0),
    ("inverse", qt.inverse, [Q], 0),
    ("to_matrix", qt.to_matrix, [Q], 0),
    ("rotate", qt.rotate, [Q, V], 0),
    ("to_axis_angle", qt.to_axis_angle, [Q], 0),
    ("to_rotvec", qt.to_rotvec, [Q], 0),
    ("angle_between-p", qt.angle_between, [Q, Q2], 0),
    ("angle_between-q", qt.angle_between, [Q, Q2], 1),
    ("slerp-q0", ip.slerp, [Q, Q2, 0.5], 0),
    ("slerp-q1", ip.slerp, [Q, Q2, 0.5], 1),
    ("nlerp-q0", ip.nlerp, [Q, Q2, 0.5], 0),
    ("nlerp-q1", ip.nlerp, [Q, Q2, 0.5], 1),
]


@pytest.mark.parametrize("batch", [False, True], ids=["single", "in-batch"])
@pytest.mark.parametrize("f, args, i", [pytest.param(*c[1:], id=c[0]) for c in ZERO_Q_FUNCS])
def test_zero_quaternion_raises(f, args, i, batch):
    new = list(args)
    new[i] = np.stack([Q, np.zeros(4)]) if batch else np.zeros(4)
    with pytest.raises(ValueError) as exc:
        f(*new)
    msg = str(exc.value)
    assert names_argument(msg, _param_name(f, i)), msg
    assert "zero" in msg.lower(), msg


@pytest.mark.parametrize("f", [aa.to_matrix, qt.from_axis_angle], ids=["axis_angle", "quaternion"])
@pytest.mark.parametrize("angle", [0.5, -1e-8, PI, [0.0, 0.2]], ids=["0.5", "-1e-8", "pi", "batch"])
def test_zero_axis_nonzero_angle_raises(f, angle):
    axis = np.zeros((2, 3)) if np.ndim(angle) else np.zeros(3)
    with pytest.raises(ValueError) as exc:
        f(axis, angle)
    msg = str(exc.value)
    assert names_argument(msg, "axis"), msg
    assert "zero" in msg.lower(), msg


@pytest.mark.parametrize("f", [aa.to_matrix, qt.from_axis_angle], ids=["axis_angle", "quaternion"])
def test_zero_axis_zero_angle_is_identity(f):
    out = f(np.array([[0.0, 0, 0], [0, 0, 1.0]]), np.array([0.0, PI / 2]))
    ident = np.eye(3) if f is aa.to_matrix else np.array([1.0, 0, 0, 0])
    np.testing.assert_array_equal(out[0], ident)
    assert np.all(np.isfinite(out))


# ---------------------------------------------------------------- not a rotation
NOT_ROTATIONS = {
    "scaled": (2.0 * np.eye(3), r"orthogonal"),
    "shear": (np.array([[1.0, 0.1, 0], [0, 1, 0], [0, 0, 1]]), r"orthogonal"),
    "random": (np.arange(9.0).reshape(3, 3), r"orthogonal"),
    "reflection": (np.diag([1.0, 1.0, -1.0]), r"reflection"),
    "minus-identity": (-np.eye(3), r"reflection"),
    "permutation-odd": (np.array([[0.0, 1, 0], [1, 0, 0], [0, 0, 1]]), r"reflection"),
}
NEEDS_ROTATION = [
    ("euler.from_matrix", eu.from_matrix, [R_, "ZYX"], 0),
    ("axis_angle.from_matrix", aa.from_matrix, [R_], 0),
    ("axis_angle.log", aa.log, [R_], 0),
    ("quaternion.from_matrix", qt.from_matrix, [R_], 0),
    ("so3.check_rotation_matrix", so3.check_rotation_matrix, [R_], 0),
    ("so3.angle_between-R1", so3.angle_between, [R_, np.eye(3)], 0),
    ("so3.angle_between-R2", so3.angle_between, [R_, np.eye(3)], 1),
]


@pytest.mark.parametrize("bad", list(NOT_ROTATIONS), ids=list(NOT_ROTATIONS))
@pytest.mark.parametrize("f, args, i", [pytest.param(*c[1:], id=c[0]) for c in NEEDS_ROTATION])
def test_not_a_rotation_raises(f, args, i, bad):
    M, expected = NOT_ROTATIONS[bad]
    for x in (M, np.stack([np.eye(3), M, R_])):
        new = list(args)
        new[i] = x
        with pytest.raises(ValueError) as exc:
            _call(f, new)
        msg = str(exc.value)
        assert names_argument(msg, _param_name(f, i)), msg
        assert re.search(expected, msg, re.I), msg
        if expected == "reflection":
            assert re.search(r"determinant|det", msg, re.I), msg


def test_not_orthogonal_message_gives_the_error():
    with pytest.raises(ValueError) as exc:
        aa.log(2.0 * np.eye(3))
    assert re.search(r"\d", str(exc.value)), "the orthogonality error should be quoted"


def test_is_rotation_matrix_does_not_raise_on_non_rotations():
    out = so3.is_rotation_matrix(np.stack([2.0 * np.eye(3), np.diag([1.0, 1.0, -1.0])]))
    np.testing.assert_array_equal(out, [False, False])


# ---------------------------------------------------------------- Euler sequences
BAD_SEQS = ["XYZZ", "XY", "", "ABC", "XXY", "ZZY", "XYz", "xYz", "Zyx", "zyX", "ZYX ", "xyx1"]


@pytest.mark.parametrize("seq", BAD_SEQS, ids=[repr(s) for s in BAD_SEQS])
@pytest.mark.parametrize(
    "f, arg", [(eu.to_matrix, V), (eu.from_matrix, R_), (eu.rates_matrix, V)],
    ids=["to_matrix", "from_matrix", "rates_matrix"],
)
def test_bad_sequence_raises(f, arg, seq):
    with pytest.raises(ValueError) as exc:
        f(arg, seq)
    msg = str(exc.value)
    assert names_argument(msg, "seq"), msg
    missing = [s for s in PROPER + TAIT_BRYAN if s not in msg]
    assert not missing, f"valid sequences {missing} not listed in: {msg}"


# ---------------------------------------------------------------- methods
@pytest.mark.parametrize("method", ["qr", "polar", "", "gram-schmidt"])
def test_unknown_orthonormalize_method(method):
    with pytest.raises(ValueError) as exc:
        so3.orthonormalize(R_, method=method)
    msg = str(exc.value)
    assert names_argument(msg, "method"), msg
    assert "svd" in msg and "gram_schmidt" in msg, msg


# ---------------------------------------------------------------- never NaN silently
EDGE_CALLS = {
    "rot_x-0": lambda: so3.rot_x(0.0),
    "angle_between-equal": lambda: so3.angle_between(R_, R_),
    "angle_between-pi": lambda: so3.angle_between(np.eye(3), np.diag([1.0, -1, -1])),
    "orthonormalize-gs-identity": lambda: so3.orthonormalize(np.eye(3), "gram_schmidt"),
    "euler.from_matrix-identity": lambda: _call(eu.from_matrix, [np.eye(3), "ZYZ"]),
    "euler.from_matrix-lock": lambda: _call(eu.from_matrix, [eu.to_matrix([1, PI / 2, 2], "ZYX"), "ZYX"]),
    "euler.rates_matrix-lock": lambda: eu.rates_matrix([1, PI / 2, 2], "ZYX"),
    "axis_angle.from_matrix-identity": lambda: aa.from_matrix(np.eye(3)),
    "axis_angle.from_matrix-pi": lambda: aa.from_matrix(np.diag([-1.0, 1, -1])),
    "axis_angle.exp-0": lambda: aa.exp(np.zeros(3)),
    "axis_angle.exp-tiny": lambda: aa.exp([1e-300, 0, 0]),
    "axis_angle.log-identity": lambda: aa.log(np.eye(3)),
    "axis_angle.log-pi": lambda: aa.log(np.diag([-1.0, -1, 1])),
    "quaternion.to_axis_angle-identity": lambda: qt.to_axis_angle([1.0, 0, 0, 0]),
    "quaternion.to_axis_angle-minus-identity": lambda: qt.to_axis_angle([-1.0, 0, 0, 0]),
    "quaternion.to_rotvec-identity": lambda: qt.to_rotvec([1.0, 0, 0, 0]),
    "quaternion.to_rotvec-pi": lambda: qt.to_rotvec([0.0, 0, 1, 0]),
    "quaternion.from_rotvec-0": lambda: qt.from_rotvec(np.zeros(3)),
    "quaternion.from_matrix-pi": lambda: qt.from_matrix(np.diag([-1.0, -1, 1])),
    "quaternion.angle_between-equal": lambda: qt.angle_between(Q, Q),
    "quaternion.angle_between-opposite": lambda: qt.angle_between(Q, -Q),
    "quaternion.normalize-tiny": lambda: qt.normalize([1e-300, 0, 0, 1e-300]),
    "slerp-equal": lambda: ip.slerp(Q, Q, np.linspace(0, 1, 5)),
    "slerp-opposite": lambda: ip.slerp(Q, -Q, np.linspace(0, 1, 5)),
    "slerp-opposite-long": lambda: ip.slerp(Q, -Q, np.linspace(0, 1, 5), shortest=False),
    "slerp-orthogonal": lambda: ip.slerp(Q, [0.5, 0.5, -0.5, 0.5], np.linspace(0, 1, 5)),
}


def test_nlerp_through_zero_is_finite_or_raises():
    """nlerp(q, -q, 0.5, shortest=False) passes through 0: either a finite answer or a ValueError."""
    try:
        out = ip.nlerp(Q, -Q, np.linspace(0, 1, 5), shortest=False)
    except ValueError:
        return
    assert np.all(np.isfinite(out)), out


@pytest.mark.parametrize("call", list(EDGE_CALLS.values()), ids=list(EDGE_CALLS))
def test_edge_inputs_never_return_nan(call):
    out = call()
    parts = out if isinstance(out, tuple) else (out,)
    for p in parts:
        assert np.all(np.isfinite(p)), out


@pytest.mark.parametrize("bad", ["1.0", np.array(["0", "1", "0"]), np.datetime64("2026-01-01")])
def test_non_numeric_input_raises(bad):
    """Strings and dates are not numbers, even when NumPy could parse them."""
    with pytest.raises(ValueError, match="angle must be an array of real numbers"):
        rl.so3.rot_x(bad)
