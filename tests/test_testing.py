"""rotlib.testing: each helper passes on right answers and fails, with a message that teaches, on wrong ones.

The first line of every failure must name the call, the expected value and the
value that came back (the grading report shows only that line).
"""

from __future__ import annotations

import numpy as np
import pytest

import rotlib as rl
from rotlib.testing import (
    assert_close,
    assert_equal,
    assert_same_rotation,
    assert_shape,
    call_repr,
    case,
    describe_rotation,
    fmt,
    forbidden,
)

DEG = np.pi / 180


def first_line(excinfo: pytest.ExceptionInfo[AssertionError]) -> str:
    return str(excinfo.value).splitlines()[0]


# --- fmt --------------------------------------------------------------------


def test_fmt_cleans_rounding_noise_and_negative_zero():
    assert fmt(rl.so3.rot_x(np.pi / 2)) == "[[1, 0, 0], [0, 0, -1], [0, 1, 0]]"
    assert fmt(-0.0) == "0"
    assert fmt(np.array([-0.0, 1.5])) == "[0, 1.5]"


def test_fmt_keeps_small_values_that_are_the_point():
    # an all-tiny array keeps its digits: the largest entry sets the scale
    assert fmt(np.array([1e-10, 0.0, -2e-10])) == "[1e-10, 0, -2e-10]"
    assert fmt(1e-300) == "1e-300"


def test_fmt_degrees_nan_inf_bool_int_and_objects():
    assert fmt(np.pi / 2, degrees=True) == "90°"
    assert fmt([0.0, np.pi], degrees=True) == "[0, 180]°"
    assert fmt([np.nan, np.inf, -np.inf]) == "[nan, inf, -inf]"
    assert fmt(np.array([True, False])) == "[True, False]"
    assert fmt(np.array([3, -4])) == "[3, -4]"
    assert fmt("rot_z(90°)") == "rot_z(90°)"
    assert fmt(None) == "None"
    assert fmt([[1, 2], [3]]) == "[[1, 2], [3]]"  # ragged: repr


def test_fmt_truncates_big_arrays_with_shape():
    out = fmt(np.ones((200, 3, 3)))
    assert out.endswith("... (shape (200, 3, 3))]") and len(out) < 120
    out = fmt(np.arange(1000.0))
    assert "shape (1000,)" in out and len(out) < 120


def test_call_repr():
    assert call_repr("compose", R1="rot_z(90°)", R2="rot_x(90°)") == (
        "compose(R1, R2) with R1 = rot_z(90°), R2 = rot_x(90°)"
    )
    assert call_repr("f") == "f()"
    assert call_repr("hat", v=[1.0, -2.0, 3.0]) == "hat(v) with v = [1, -2, 3]"


def test_describe_rotation():
    assert describe_rotation(rl.so3.rot_z(np.pi / 2)) == "90° about [0, 0, 1]"
    assert describe_rotation(np.eye(3)) == "the identity"
    assert describe_rotation(np.diag([1.0, 1.0, -1.0])) == "not a rotation (det -1)"
    assert describe_rotation([0.0, 0.0, 0.0, 1.0]) == "180° about [0, 0, 1]"
    assert describe_rotation([2.0, 0.0, 0.0, 0.0]) == "not a unit quaternion (norm 2)"
    assert describe_rotation("nonsense") == "not a rotation"
    assert describe_rotation(np.full((3, 3), np.nan)) == "not a rotation"


# --- assert_close -------------------------------------------------------------


def test_assert_close_passes_within_tolerance():
    assert_close(rl.so3.rot_z(np.pi / 2) @ rl.so3.rot_x(np.pi / 2),
                 [[0, 0, 1], [1, 0, 0], [0, 1, 0]], call="compose(R1, R2)")
    assert_close(1.0 + 1e-9, 1.0, call="f()", atol=0, rtol=1e-8)
    assert_close([np.inf, 1.0], [np.inf, 1.0], call="f()")


def test_assert_close_single_case_message():
    R1, R2 = rl.so3.rot_z(np.pi / 2), rl.so3.rot_x(np.pi / 2)
    call = call_repr("compose", R1="rot_z(90°)", R2="rot_x(90°)")
    with pytest.raises(AssertionError) as ei:
        assert_close(R2 @ R1, R1 @ R2, call=call)  # wrong order
    line = first_line(ei)
    assert line == (
        "compose(R1, R2) with R1 = rot_z(90°), R2 = rot_x(90°): "
        "expected [[0, 0, 1], [1, 0, 0], [0, 1, 0]], got [[0, -1, 0], [0, 0, -1], [1, 0, 0]]"
    )
    # rot_z(90°) and rot_x(90°) are exact, so entries (0, 1) and (0, 2) are both off by
    # exactly 1: the message names the first of the tied entries.
    assert "largest error 1 at index (0, 1) > atol 1e-12" in str(ei.value)


def test_assert_close_scalar_in_degrees():
    with pytest.raises(AssertionError) as ei:
        assert_close(np.pi / 2, np.pi / 3, call="angle(R)", degrees=True)
    assert first_line(ei) == "angle(R): expected 60°, got 90°"


def test_assert_close_batch_names_first_failing_index_and_its_input():
    rng = np.random.default_rng(0)
    v = rng.normal(size=(50, 3))
    good = rl.so3.hat(v)
    bad = good.copy()
    bad[17] = bad[17].T  # one transposed matrix
    bad[30] = bad[30].T
    with pytest.raises(AssertionError) as ei:
        assert_close(bad, good, call="hat(v)", inputs={"v": v})
    line = first_line(ei)
    assert line.startswith(f"hat(v) at index 17 with v = {fmt(v[17])}: expected ")
    assert f"expected {fmt(good[17])}, got {fmt(bad[17])}" in line
    assert "2 of 50 results differ" in str(ei.value)


def test_assert_close_nested_batch_and_shared_input():
    e = np.zeros((4, 5))
    a = e.copy()
    a[2, 3] = 0.5
    with pytest.raises(AssertionError) as ei:
        assert_close(a, e, call="f(x, y)", inputs={"x": np.ones((4, 5)), "y": "rot_z(90°)"}, core_ndim=0)
    assert first_line(ei) == "f(x, y) at index (2, 3) with x = 1, y = rot_z(90°): expected 0, got 0.5"


def test_assert_close_core_ndim_inference():
    # (N, 3) rows are vectors: the message shows the whole failing row
    e = np.zeros((3, 3 + 1))[:, :3]
    a = e.copy()
    a[1, 2] = 1.0
    with pytest.raises(AssertionError) as ei:
        assert_close(a, e, call="g(x)", core_ndim=1)
    assert first_line(ei) == "g(x) at index 1: expected [0, 0, 0], got [0, 0, 1]"


def test_assert_close_shows_enough_digits_to_see_the_difference():
    with pytest.raises(AssertionError) as ei:
        assert_close(np.pi / 2 + 1e-9, np.pi / 2, call="pitch(R)")
    assert first_line(ei) == "pitch(R): expected 1.57079632679, got 1.57079632779"


def test_assert_close_nan_never_passes():
    with pytest.raises(AssertionError) as ei:
        assert_close(np.nan, 0.0, call="angle(I, I)")
    assert first_line(ei) == "angle(I, I): expected 0, got nan"
    with pytest.raises(AssertionError, match="got \\[nan, 1\\]"):
        assert_close([np.nan, 1.0], [0.0, 1.0], call="f()")


def test_assert_close_shape_mismatch_none_and_garbage():
    with pytest.raises(AssertionError) as ei:
        assert_close(np.zeros(3), np.zeros((3, 3)), call="hat(v)")
    assert first_line(ei) == "hat(v): expected shape (3, 3), got shape (3,)"
    with pytest.raises(AssertionError) as ei:
        assert_close(None, 1.0, call="f()")
    assert first_line(ei).startswith("f(): expected 1, got None")
    with pytest.raises(AssertionError) as ei:
        assert_close("abc", 1.0, call="f()")
    assert first_line(ei).startswith("f(): expected 1, got 'abc'")


def test_assert_close_broadcast_option():
    assert_close(0.0, np.zeros(5), call="f(x)", broadcast=True)
    with pytest.raises(AssertionError, match="expected shape"):
        assert_close(0.0, np.zeros(5), call="f(x)")


def test_assert_close_rtol_message():
    with pytest.raises(AssertionError) as ei:
        assert_close(1.1e-7, 1e-7, call="tiny()", atol=0, rtol=1e-6)
    assert first_line(ei) == "tiny(): expected 1e-7, got 1.1e-7"
    assert "rtol 1e-6" in str(ei.value)


def test_assert_close_bools_go_through_exact_comparison():
    with pytest.raises(AssertionError) as ei:
        assert_close(np.array([True, True]), np.array([True, False]), call="is_rotation(M)")
    assert first_line(ei) == "is_rotation(M) at index 1: expected False, got True"


# --- assert_equal --------------------------------------------------------------


def test_assert_equal_passes_and_fails():
    assert_equal(True, np.True_, call="f()")
    assert_equal("yzx", "yzx", call="f()")
    assert_equal((3,), [3], call="f()")
    with pytest.raises(AssertionError) as ei:
        assert_equal("zyx", "yzx", call="equivalent(a, 'XZY')[0]")
    assert first_line(ei) == "equivalent(a, 'XZY')[0]: expected 'yzx', got 'zyx'"
    with pytest.raises(AssertionError) as ei:
        assert_equal(None, "yzx", call="f()")
    assert first_line(ei) == "f(): expected 'yzx', got None"
    with pytest.raises(AssertionError) as ei:
        assert_equal(np.array([1, 2]), np.array([1, 2, 3]), call="f()")
    assert first_line(ei) == "f(): expected shape (3,), got shape (2,)"


def test_assert_equal_batch_with_named_inputs():
    names = ["rotation", "reflection", "scaled"]
    M = np.stack([np.eye(3), np.diag([1.0, 1, -1]), 2 * np.eye(3)])
    with pytest.raises(AssertionError) as ei:
        assert_equal(np.array([True, True, False]), np.array([True, False, False]),
                     call="is_rotation(M)", inputs={"M": M})
    assert first_line(ei) == (
        "is_rotation(M) at index 1 with M = [[1, 0, 0], [0, 1, 0], [0, 0, -1]]: expected False, got True"
    )
    assert names  # the names are what a check would put in `call` or `case`


# --- assert_shape ----------------------------------------------------------------


def test_assert_shape():
    assert_shape(np.zeros((4, 5, 3, 3)), (4, 5, 3, 3), call="hat(v)")
    assert_shape(1.0, (), call="angle()")
    with pytest.raises(AssertionError) as ei:
        assert_shape(np.zeros((20, 3)), [4, 5, 3], call="vee(S) with S of shape (4, 5, 3, 3)")
    assert first_line(ei) == (
        "vee(S) with S of shape (4, 5, 3, 3): expected shape (4, 5, 3), got shape (20, 3)"
    )
    with pytest.raises(AssertionError, match="got None"):
        assert_shape(None, (3,), call="f()")


# --- assert_same_rotation ------------------------------------------------------


def test_same_rotation_accepts_either_quaternion_sign():
    rng = np.random.default_rng(1)
    q = rl.quaternion.normalize(rng.normal(size=(20, 4)))
    flip = np.where(rng.random((20, 1)) < 0.5, -1.0, 1.0)
    assert_same_rotation(flip * q, q, call="f(q)")
    assert_same_rotation(rl.quaternion.to_matrix(q), rl.quaternion.to_matrix(-q), call="to_matrix(q)")


def test_same_rotation_rejects_a_different_rotation():
    q = rl.quaternion.from_axis_angle([0, 0, 1], np.pi / 2)
    wrong = rl.quaternion.from_axis_angle([0, 0, 1], -np.pi / 2)  # inverse
    with pytest.raises(AssertionError) as ei:
        assert_same_rotation(wrong, q, call="f()")
    line = first_line(ei)
    assert line.startswith("f(): expected [0.7071, 0, 0, 0.7071] (90° about [0, 0, 1]), got ")
    assert "(90° about [0, 0, -1])" in line
    assert "q and -q are the same rotation" in str(ei.value)


def test_same_rotation_rejects_scalar_last_and_non_unit():
    q = rl.quaternion.from_axis_angle([1, 0, 0], 0.3)
    with pytest.raises(AssertionError, match=r"^f\(\): expected \["):
        assert_same_rotation(np.roll(q, -1), q, call="f()")  # scalar last
    with pytest.raises(AssertionError) as ei:
        assert_same_rotation(2 * q, q, call="f()")
    assert first_line(ei).startswith("f(): expected a unit quaternion [")
    assert "of norm 2" in first_line(ei)


def test_same_rotation_matrix_batch_names_index_and_input():
    rng = np.random.default_rng(2)
    R = rl.so3.random(10, rng=rng)
    bad = R.copy()
    bad[4] = bad[4].T
    with pytest.raises(AssertionError) as ei:
        assert_same_rotation(bad, R, call="from_quat(q)", inputs={"q": rl.quaternion.from_matrix(R)})
    line = first_line(ei)
    assert line.startswith("from_quat(q) at index 4 with q = [")
    assert f"expected {fmt(R[4])} ({describe_rotation(R[4])}), got {fmt(bad[4])}" in line
    assert "1 of 10 results differ" in str(ei.value)


def test_same_rotation_reflection_is_described():
    with pytest.raises(AssertionError) as ei:
        assert_same_rotation(np.diag([1.0, 1, -1]), np.eye(3), call="f()")
    assert "got [[1, 0, 0], [0, 1, 0], [0, 0, -1]] (not a rotation (det -1))" in first_line(ei)


def test_same_rotation_bad_expected_is_a_usage_error():
    with pytest.raises(ValueError, match="expected must have shape"):
        assert_same_rotation(np.zeros(3), np.zeros(3), call="f()")


# --- case ---------------------------------------------------------------------


def test_case_prefixes_the_first_line():
    with pytest.raises(AssertionError) as ei:
        for deg in (0, 90, 180):
            with case(f"θ = {deg}°"):
                assert_close(np.cos(deg * DEG) if deg < 90 else 5.0, np.cos(deg * DEG), call=f"cos({deg}°)")
    assert first_line(ei) == "[θ = 90°] cos(90°): expected 0, got 5"


def test_case_gives_bare_assertions_a_message_and_names_crashes():
    with pytest.raises(AssertionError) as ei, case("empty"):
        raise AssertionError()
    assert first_line(ei) == "[empty] assertion failed (no message)"
    with pytest.raises(NotImplementedError, match=r"^Exercise: write the body of f\(\)$"), case("stub"):
        raise NotImplementedError("Exercise: write the body of f()")
    with pytest.raises(AssertionError) as ei, case("batch of 5"):
        np.zeros((5, 3)) @ np.zeros((5, 3))
    assert first_line(ei).startswith("[batch of 5] raised ValueError: matmul")
    assert isinstance(ei.value.__cause__, ValueError)
    with case("passes"):
        assert_close(1.0, 1.0, call="f()")


# --- forbidden ------------------------------------------------------------------


def test_forbidden_blocks_module_and_alias_and_restores():
    from rotlib.so3 import angle_between as alias

    ns = {"ab": alias}
    original = rl.so3.angle_between
    with pytest.raises(AssertionError, match="^must not call angle_between$"), forbidden(
        rl.so3.angle_between, rule="must not call angle_between", namespace=ns
    ):
        assert ns["ab"] is not alias
        ns["ab"](np.eye(3), np.eye(3))
    assert rl.so3.angle_between is original and ns["ab"] is alias
    with pytest.raises(AssertionError, match="no"), forbidden(rl.so3.angle_between, rule="no"):
        rl.so3.angle_between(np.eye(3), np.eye(3))
    assert rl.so3.angle_between is original


def test_forbidden_rejects_what_it_cannot_replace():
    with pytest.raises(ValueError, match="not a module-level function"), forbidden(lambda: 0, rule="x"):
        pass


def test_needs_only_numpy_and_rotlib():
    """The checks run in students' environments: no matplotlib, SciPy, IPython or pytest needed."""
    import subprocess
    import sys

    code = (
        "import sys\n"
        "for m in ('matplotlib', 'scipy', 'IPython', 'pytest'):\n"
        "    sys.modules[m] = None\n"
        "import numpy as np\n"
        "from rotlib.testing import assert_close\n"
        "try:\n"
        "    assert_close(np.ones(3), np.zeros(3), call='f(x)')\n"
        "except AssertionError as err:\n"
        "    print(str(err).splitlines()[0])\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "f(x): expected [0, 0, 0], got [1, 1, 1]"
