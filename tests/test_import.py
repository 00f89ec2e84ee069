"""`import rotlib` needs only NumPy; rotlib.plotting is imported lazily."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import pytest


def _run(code: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )


def _ok(code: str) -> str:
    r = _run(code)
    assert r.returncode == 0, r.stdout + r.stderr
    return r.stdout


def test_import_does_not_pull_matplotlib_or_scipy():
    _ok(
        """
        import sys
        import rotlib
        import rotlib.so3, rotlib.euler, rotlib.axis_angle, rotlib.quaternion, rotlib.interpolate
        bad = sorted(m for m in sys.modules if m.split(".")[0] in ("matplotlib", "scipy", "IPython"))
        assert not bad, bad
        assert "rotlib.plotting" not in sys.modules
        """
    )


def test_import_works_without_matplotlib_and_scipy():
    """Block the optional packages outright: the core must still import and compute."""
    _ok(
        """
        import sys
        for m in ("matplotlib", "scipy", "IPython"):
            sys.modules[m] = None
        import rotlib as rl
        R = rl.euler.to_matrix([0.1, 0.2, 0.3], "ZYX")
        q = rl.quaternion.from_matrix(R)
        rl.interpolate.slerp(q, rl.quaternion.identity(), 0.5)
        rl.axis_angle.log(R)
        rl.so3.random(3, rng=0)
        """
    )


def test_modules_are_attributes_after_plain_import():
    _ok(
        """
        import rotlib as rl
        for name in ("so3", "euler", "axis_angle", "quaternion", "interpolate"):
            assert hasattr(rl, name), name
        assert issubclass(rl.GimbalLockWarning, UserWarning)
        """
    )


def test_plotting_is_lazy():
    out = _ok(
        """
        import sys
        import rotlib as rl
        assert "matplotlib" not in sys.modules
        assert "plotting" in dir(rl)
        f = rl.plotting.draw_frame
        assert callable(f)
        assert "matplotlib" in sys.modules
        import rotlib.plotting
        assert rotlib.plotting is rl.plotting
        from rotlib import plotting
        assert plotting is rl.plotting
        print("ok")
        """
    )
    assert out.strip() == "ok"


def test_unknown_attribute_raises_attribute_error():
    import rotlib as rl

    with pytest.raises(AttributeError):
        rl.no_such_module  # noqa: B018
