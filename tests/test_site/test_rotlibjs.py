"""The site's JavaScript twin ``window.rotlibjs`` against rotlib, in headless Chromium.

Every function of ``window.rotlibjs`` (book/_static/rotlibjs.js, loaded by every page
of the built site) is evaluated on at least 1000 random and adversarial inputs per
function: middle Euler angles at and near gimbal lock for all 24 sequences, outer
angles at +-pi, rotations by angles at and near 0 and pi about coordinate and
mixed-sign axes, the 24 rotations of the cube, q and -q, non-unit and extreme-scale
quaternions, SLERP/NLERP endpoints equal, opposite and nearly so, t at 0 and 1 and
outside [0, 1], both ``shortest`` settings. Each function's inputs go to the page in
one ``page.evaluate``. The results are compared with rotlib in Python: the worst
absolute error must be at most 1e-12, Euler angles must lie in the same ranges, and
gimbal lock must be found exactly where rotlib warns (``GimbalLockWarning``), with the
same third angle set to 0. Bad input must throw an error naming the argument, and no
function may modify its input. Each function's worst error and number of inputs are
written to ``_build/site-checks/rotlibjs--<function>.json``.
"""

from __future__ import annotations

import functools
import warnings

import numpy as np
import pytest
from sitekit import record, require_site

import rotlib as rl

PAGE = "book/conventions.html"
TOL = 1e-12
MIN_INPUTS = 1000
PROPER = {"ZYZ", "ZXZ", "XYX", "XZX", "YXY", "YZY"}
SEQS = list(rl.euler.SEQUENCES)
TESTED = {
    "eulerToMatrix", "matrixToEuler", "gimbalLock", "ratesMatrix", "quatToMatrix",
    "matrixToQuat", "exp", "log", "multiply", "slerp", "nlerp",
}

# Runs rotlibjs[name](...args) for each argument list; an exception becomes {error}.
BATCH_JS = """
([name, calls]) => calls.map(args => {
  try { return {value: window.rotlibjs[name](...args)}; }
  catch (e) { return {error: e.name + ': ' + e.message}; }
})
"""


@pytest.fixture
def js(page_run):
    require_site(PAGE)
    page_run.goto(PAGE)
    page = page_run.page
    page.wait_for_function("() => window.rotlibjs !== undefined", timeout=10000)

    def run(name: str, calls: list) -> list:
        out = page.evaluate(BATCH_JS, [name, calls])
        bad = [(c, o["error"]) for c, o in zip(calls, out, strict=True) if "error" in o]
        assert not bad, f"rotlibjs.{name} threw on {len(bad)} valid inputs, first {bad[0][0]}: {bad[0][1]}"
        return [o["value"] for o in out]

    run.page = page
    yield run
    assert not page_run.errors, f"console errors: {page_run.errors[:5]}"
    assert not page_run.blocked, f"requests left 127.0.0.1: {page_run.blocked[:5]}"


def report(name: str, n: int, err: np.ndarray, inputs: list, extra: dict | None = None):
    """Record the worst error of one function and assert it is within TOL."""
    err = np.asarray(err, dtype=float).reshape(n, -1).max(axis=1)
    k = int(np.argmax(err))
    record("rotlibjs", name, {"inputs": n, "worst_error": float(err[k]), **(extra or {})})
    assert n >= MIN_INPUTS, f"rotlibjs.{name}: only {n} inputs, need {MIN_INPUTS}"
    assert err[k] <= TOL, (
        f"rotlibjs.{name}{tuple(inputs[k])}: worst error {err[k]:.3g} > {TOL:g} against rotlib"
    )


# ---------------------------------------------------------------------------- inputs


def unit_axes(rng, n):
    coord = np.vstack([np.eye(3), -np.eye(3)])
    mixed = np.array([[1, -1, 1], [-1, 2, -2], [1, 1, -1], [0, 1, -1], [-1, 0, 1], [1e-9, -1, 1e-9]], float)
    rand = rng.normal(size=(n, 3))
    a = np.vstack([coord, mixed, rand])
    return a / np.linalg.norm(a, axis=1, keepdims=True)


def cube_rotations():
    out = []
    for perm in ([0, 1, 2], [1, 2, 0], [2, 0, 1], [0, 2, 1], [2, 1, 0], [1, 0, 2]):
        for signs in np.array(np.meshgrid([1, -1], [1, -1], [1, -1])).T.reshape(-1, 3):
            P = np.zeros((3, 3))
            P[range(3), perm] = signs
            if np.linalg.det(P) > 0:
                out.append(P)
    return np.array(out)  # the 24 rotations of the cube


def lock_angles(rng, seq, n):
    """Euler triples at and near the lock of seq (middle angle), outer angles random and edge."""
    locks = [0.0, np.pi] if seq.upper() in PROPER else [np.pi / 2, -np.pi / 2]
    offsets = [0.0, 0.0, 0.0, 1e-16, -1e-16, 4e-16, 1e-15, -1e-15, 1e-12, -1e-12, 1e-8, -1e-8, 1e-4]
    out = []
    for _ in range(n):
        mid = locks[rng.integers(len(locks))] + offsets[rng.integers(len(offsets))]
        outer = rng.choice([np.pi, -np.pi, 0.0, np.pi / 2, 1.0])
        out.append([rng.uniform(-np.pi, np.pi), mid, rng.uniform(-np.pi, np.pi)])
        out.append([outer, mid, -outer])
    return np.array(out)


def matrices(rng):
    """Rotation matrices: random, angle near 0 and pi, cube rotations, slightly non-orthogonal."""
    axes = unit_axes(rng, 60)
    near_pi = np.pi - np.array([0.0, 1e-15, 1e-12, 1e-8, 1e-4])
    near_0 = np.array([0.0, 1e-300, 1e-17, 1e-12, 1e-8, 1e-4])
    ang = np.concatenate([near_pi, near_0])
    k = np.repeat(axes, len(ang), axis=0)
    th = np.tile(ang, len(axes))
    R = [
        rl.so3.random(400, rng=rng),
        rl.axis_angle.to_matrix(k, th),
        cube_rotations(),
        rl.so3.random(50, rng=rng) + 1e-10 * rng.normal(size=(50, 3, 3)),  # within the 1e-9 rule
        np.array([np.diag([1.0, -1, -1]), np.diag([-1.0, 1, -1]), np.diag([-1.0, -1, 1]), np.eye(3)]),
    ]
    return np.concatenate(R)


def quaternions(rng, n=600, extreme=True):
    q = rng.normal(size=(n, 4)) * 10.0 ** rng.uniform(-3, 3, size=(n, 1))
    special = np.array(
        [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [0, 1, -1, 0], [0, 0, -1, 1],
         [-1, 0, 0, 0], [0, -1, 0, 0], [1e-200, 0, -1e-200, 0], [1e200, 1e199, 0, -1e200],
         [1, 1e-17, 0, 0], [-1e-17, 1, 0, 0], [0, 0, 0, -1e-310]], float)
    if not extreme:  # products of these overflow or underflow (in both)
        special = special[np.abs(special).max(axis=1) < 1e100]
        special = special[np.abs(special).max(axis=1) > 1e-100]
    q = np.vstack([q, special])
    return np.vstack([q, -q])  # q and -q


def seq_pairs(seqs, arrays):
    return [(a, s) for s in seqs for a in arrays[s]]


# ----------------------------------------------------------------------------- tests


def test_every_function_is_compared(js):
    """A function added to rotlibjs must be added to this comparison too."""
    names = js.page.evaluate(
        "() => Object.keys(window.rotlibjs).filter(k => typeof window.rotlibjs[k] === 'function')"
    )
    assert set(names) == TESTED, f"untested: {set(names) - TESTED}; gone: {TESTED - set(names)}"
    seqs = js.page.evaluate("() => window.rotlibjs.SEQUENCES")
    assert seqs == SEQS, f"rotlibjs.SEQUENCES = {seqs}, rotlib: {SEQS}"


def test_euler_to_matrix(js):
    rng = np.random.default_rng(1501)
    per = {}
    for s in SEQS:
        rand = rng.uniform(-np.pi, np.pi, size=(30, 3))
        big = rng.uniform(-20, 20, size=(4, 3))
        edges = np.array([[np.pi, 0, -np.pi], [-np.pi, np.pi, np.pi], [0, 0, 0]])
        per[s] = np.vstack([rand, big, edges, lock_angles(rng, s, 4)])
    calls = [[a.tolist(), s] for a, s in seq_pairs(SEQS, per)]
    got = np.array(js("eulerToMatrix", calls))
    want = np.array([rl.euler.to_matrix(a, s) for a, s in calls])
    report("eulerToMatrix", len(calls), np.abs(got - want), calls)


def python_euler(R, seq):
    """rotlib's angles and whether it warned of gimbal lock, one matrix per call."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        a = rl.euler.from_matrix(R, seq)
    return a, any(issubclass(w.category, rl.GimbalLockWarning) for w in caught)


@functools.cache
def euler_reference():
    """The Euler inputs (matrix, seq) and rotlib's (angles, warned) for each, computed once."""
    calls = euler_cases(np.random.default_rng(1502))
    return calls, [python_euler(R, s) for R, s in calls]


def euler_cases(rng):
    base = matrices(rng)[::4]
    calls = []
    for s in SEQS:
        Rs = np.concatenate([base, rl.euler.to_matrix(lock_angles(rng, s, 20), s)])
        calls += [[R.tolist(), s] for R in Rs]
    return calls


def test_matrix_to_euler(js):
    calls, py = euler_reference()
    got = np.array(js("matrixToEuler", calls))
    want = np.array([a for a, _ in py])
    locked = np.array([lk for _, lk in py])
    err = np.abs(got - want)
    # same ranges: first and third in (-pi, pi], middle [0, pi] or [-pi/2, pi/2]
    proper = np.array([s.upper() in PROPER for _, s in calls])
    lo = np.where(proper, 0.0, -np.pi / 2)
    hi = np.where(proper, np.pi, np.pi / 2)
    out_of_range = (
        (got[:, [0, 2]] <= -np.pi).any(axis=1) | (got[:, [0, 2]] > np.pi).any(axis=1)
        | (got[:, 1] < lo) | (got[:, 1] > hi)
    )
    assert not out_of_range.any(), f"angles out of range for {calls[int(np.argmax(out_of_range))]}"
    # at lock both set the third angle to 0
    assert (got[locked, 2] == 0).all(), "rotlibjs did not zero the third angle where rotlib found lock"
    # the angles reproduce the matrix (in the browser too)
    back = np.array(js("eulerToMatrix", [[a.tolist(), s] for a, (_, s) in zip(got, calls, strict=True)]))
    R_in = np.array([R for R, _ in calls])
    py_back = np.array([rl.euler.to_matrix(a, s) for a, (_, s) in zip(want, calls, strict=True)])
    # (some inputs are rotations perturbed by 1e-10: measured against rotlib's own round trip)
    repro = np.abs(back - R_in).max(axis=(1, 2)) - np.abs(py_back - R_in).max(axis=(1, 2))
    k = int(np.argmax(repro))
    assert repro[k] <= 1e-14, (
        f"eulerToMatrix(matrixToEuler(R)) with R, seq = {calls[k]}: "
        f"misses R by {repro[k]:.3g} more than rotlib's round trip"
    )
    repro = float(np.abs(back - py_back).max())
    report("matrixToEuler", len(calls), err, calls,
           {"locked_inputs": int(locked.sum()), "round_trip_vs_rotlib": repro})


def test_gimbal_lock(js):
    calls, py = euler_reference()
    got = np.array(js("gimbalLock", calls), dtype=bool)
    want = np.array([locked for _, locked in py])
    diff = got != want
    n_locked = int(want.sum())
    assert n_locked >= 24 * 10, f"only {n_locked} locked inputs: the adversarial set misses the lock"
    assert not diff.any(), (
        f"gimbalLock{tuple(calls[int(np.argmax(diff))])}: rotlibjs says "
        f"{bool(got[diff][0])}, rotlib {'warns' if want[diff][0] else 'does not warn'}"
    )
    report("gimbalLock", len(calls), diff.astype(float), calls, {"locked_inputs": n_locked})


def test_rates_matrix(js):
    rng = np.random.default_rng(1504)
    per = {s: np.vstack([rng.uniform(-np.pi, np.pi, size=(40, 3)), lock_angles(rng, s, 3)]) for s in SEQS}
    calls = [[a.tolist(), s] for a, s in seq_pairs(SEQS, per)]
    got = np.array(js("ratesMatrix", calls))
    want = np.array([rl.euler.rates_matrix(a, s) for a, s in calls])
    report("ratesMatrix", len(calls), np.abs(got - want), calls)


def test_quat_to_matrix(js):
    q = quaternions(np.random.default_rng(1505))
    calls = [[x.tolist()] for x in q]
    got = np.array(js("quatToMatrix", calls))
    report("quatToMatrix", len(calls), np.abs(got - rl.quaternion.to_matrix(q)), calls)


def test_matrix_to_quat(js):
    R = matrices(np.random.default_rng(1506))
    calls = [[x.tolist()] for x in R]
    got = np.array(js("matrixToQuat", calls))
    # canonical sign in both: compared component by component, no sign freedom
    report("matrixToQuat", len(calls), np.abs(got - rl.quaternion.from_matrix(R)), calls)


def test_exp(js):
    rng = np.random.default_rng(1507)
    axes = unit_axes(rng, 60)
    norms = np.array([0.0, 1e-300, 1e-20, 1e-8, 0.5, np.pi - 1e-12, np.pi, np.pi + 1e-12,
                      2 * np.pi, 7.0, 30.0])
    v = np.vstack([
        np.repeat(axes, len(norms), axis=0) * np.tile(norms, len(axes))[:, None],
        rng.uniform(-np.pi, np.pi, size=(400, 3)),
    ])
    calls = [[x.tolist()] for x in v]
    got = np.array(js("exp", calls))
    report("exp", len(calls), np.abs(got - rl.axis_angle.exp(v)), calls)


def test_log(js):
    R = matrices(np.random.default_rng(1508))
    calls = [[x.tolist()] for x in R]
    got = np.array(js("log", calls))
    want = rl.axis_angle.log(R)
    norms = np.linalg.norm(got, axis=1)
    assert (norms <= np.pi + 4e-16).all(), f"|log R| > pi: {norms.max()!r}"
    report("log", len(calls), np.abs(got - want), calls)


def test_multiply(js):
    rng = np.random.default_rng(1509)
    p, q = quaternions(rng, extreme=False), quaternions(rng, extreme=False)[::-1]
    calls = [[a.tolist(), b.tolist()] for a, b in zip(p, q, strict=True)]
    got = np.array(js("multiply", calls))
    want = rl.quaternion.multiply(p, q)
    scale = np.linalg.norm(p, axis=1) * np.linalg.norm(q, axis=1)
    # relative to |p| |q| (the product of non-unit inputs spans 1e-400 to 1e400)
    report("multiply", len(calls), np.abs(got - want) / scale[:, None], calls)


def interpolation_cases(rng):
    q0 = rl.quaternion.normalize(rng.normal(size=(100, 4)))
    noise = 1e-12 * rng.normal(size=(100, 4))
    partners = {
        "random": rng.normal(size=(100, 4)),
        "equal": q0,
        "opposite": -q0,
        "near": q0 + noise,
        "near-opposite": -q0 + noise,
        "perpendicular": np.stack([-q0[:, 1], q0[:, 0], q0[:, 3], -q0[:, 2]], -1),
    }
    ts = [0.0, 1.0, 0.5, 1e-17, 1 - 1e-16, 0.25, -0.3, 1.3]
    calls = []
    for q1 in partners.values():
        for k in range(len(q0)):
            for t in (ts[k % len(ts)], float(rng.uniform())):
                calls.append([q0[k].tolist(), q1[k].tolist(), t, bool(k % 2)])
    # non-unit endpoints (normalized for you), both shortest settings
    for k in range(20):
        calls.append([(3 * q0[k]).tolist(), (-0.01 * q0[-k - 1]).tolist(), 0.4, bool(k % 2)])
    return calls


@pytest.mark.parametrize("name", ["slerp", "nlerp"])
def test_interpolation(js, name):
    calls = interpolation_cases(np.random.default_rng(1510))
    fn = getattr(rl.interpolate, name)
    ok, raises = [], []
    for c in calls:
        try:
            fn(c[0], c[1], c[2], shortest=c[3])
            ok.append(c)
        except ValueError:
            raises.append(c)  # NLERP through zero (q1 = -q0, shortest=False, t = 1/2)
    assert len(raises) <= 20, f"{len(raises)} inputs raise in rotlib"
    got = np.array(js(name, ok))
    want = np.array([fn(c[0], c[1], c[2], shortest=c[3]) for c in ok])
    err = np.abs(got - want).max(axis=1)
    # A tie: q0 . q1 = 0 up to rounding (rotations 180 degrees apart, both arcs equally
    # long). Whether shortest=True flips q1 then depends on how the dot product was
    # rounded (NumPy may fuse multiply-adds), so either arc is accepted there.
    dots = np.array([np.dot(rl.quaternion.normalize(c[0]), rl.quaternion.normalize(c[1])) for c in ok])
    tie = np.array([c[3] for c in ok]) & (np.abs(dots) <= 1e-15)
    for k in np.flatnonzero(tie):
        c = ok[k]
        other = fn(c[0], -np.asarray(c[1]), c[2], shortest=False)
        err[k] = min(err[k], np.abs(got[k] - other).max())
    # Nearly opposite endpoints on the long arc (q1 = -q0 + 1e-12 noise, shortest=False):
    # the answer depends on the last bits of the normalized inputs, amplified by
    # 1 / |q0 + q1| (~1e12); an ulp of difference in the normalization (NumPy sums in
    # another order) is then measured against that condition number, not against 1e-12.
    chord = np.array([
        np.linalg.norm(rl.quaternion.normalize(c[0]) + np.sign(d if c[3] and d < 0 else 1)
                       * rl.quaternion.normalize(c[1]))
        for c, d in zip(ok, dots, strict=True)
    ])
    ill = (chord > 0) & (chord < 1e-3)  # (exactly opposite: a defined answer, compared as usual)
    if ill.any():
        ratio = err[ill] / (1e-15 / chord[ill])
        k = int(np.argmax(ratio))
        assert ratio[k] <= 1, (
            f"rotlibjs.{name}{tuple(np.array(ok, dtype=object)[ill][k])}: error {err[ill][k]:.3g} exceeds "
            f"1e-15 times the condition number 1/|q0 + q1| = {1 / chord[ill][k]:.3g}"
        )
    t = np.array([c[2] for c in ok])
    ends = (t == 0) | (t == 1)
    extra = {"t_at_0_or_1": int(ends.sum()), "ties_either_arc": int(tie.sum()),
             "ill_conditioned": int(ill.sum()),
             "worst_error_ill_conditioned": float(err[ill].max()) if ill.any() else 0.0}
    err = np.where(ill, 0.0, err)
    if raises:
        thrown = js.page.evaluate(BATCH_JS, [name, raises])
        assert all("error" in o and "RangeError" in o["error"] for o in thrown), (
            f"rotlibjs.{name}{tuple(raises[0])}: rotlib raises ValueError, rotlibjs returned {thrown[0]}"
        )
        extra["raise_in_both"] = len(raises)
    report(name, len(ok), err, ok, extra)


BAD_CALLS = [
    ("eulerToMatrix", [[0, 0, 0], "ZYx"], "seq"),
    ("eulerToMatrix", [[0, 0, 0], "ABC"], "seq"),
    ("eulerToMatrix", [[0, 0], "ZYX"], "angles"),
    ("eulerToMatrix", [[0, "1", 0], "ZYX"], "angles[1]"),
    ("matrixToEuler", [[[1, 0, 0], [0, 1, 0], [0, 0, -1]], "ZYX"], "reflection"),
    ("matrixToEuler", [[[2, 0, 0], [0, 1, 0], [0, 0, 1]], "ZYX"], "not orthogonal"),
    # off SO(3) by 1e-7: rotlib's rule rejects it (1e-9 for float64), so must the twin
    ("matrixToQuat", [[[1, 1e-7, 0], [0, 1, 0], [0, 0, 1]]], "not orthogonal"),
    ("matrixToQuat", [[[1, 0, 0], [0, 1, 0]]], "R must be"),
    ("log", [[[1, 0, 0], [0, 1, 0], [0, 0, None]]], "R[2][2]"),
    ("quatToMatrix", [[0, 0, 0, 0]], "zero quaternion"),
    ("exp", [[0, 1]], "rotvec"),
    ("multiply", [[1, 0, 0], [1, 0, 0, 0]], "p"),
    ("slerp", [[1, 0, 0, 0], [0, 1, 0, 0], "0.5"], "t"),
    ("nlerp", [[1, 0, 0, 0], [0, 0, 0, 0], 0.5], "q1"),
]


def test_bad_input_throws_a_named_error(js):
    # non-finite numbers cannot be sent as JSON: build them in the page
    out = js.page.evaluate(
        """(bad) => {
      const r = window.rotlibjs;
      bad = bad.concat([["exp", [[NaN, 0, 0]], "non-finite"], ["slerp", [[1,0,0,0],[1,0,0,0], Infinity], "t"],
                        ["ratesMatrix", [[0, Infinity, 0], "ZYZ"], "non-finite"]]);
      return bad.map(([name, args, word]) => {
        try { r[name](...args); return [name, word, null]; }
        catch (e) { return [name, word, e.name + ': ' + e.message]; }
      });
    }""",
        [list(b) for b in BAD_CALLS],
    )
    for name, word, msg in out:
        assert msg is not None, f"rotlibjs.{name} accepted bad input (expected an error about {word!r})"
        assert msg.startswith(("TypeError", "RangeError")), f"rotlibjs.{name}: {msg}"
        assert word in msg and f"rotlibjs.{name}" in msg, f"rotlibjs.{name}: message {msg!r} lacks {word!r}"


def test_inputs_are_not_modified(js):
    out = js.page.evaluate(
        """() => {
      const r = window.rotlibjs, deep = x => Array.isArray(x) ? Object.freeze(x.map(deep)) : x;
      const R = deep([[0, -1, 0], [1, 0, 0], [0, 0, 1]]), q = deep([-1, 2, 0, 0.5]),
            p = deep([0, 0, 0, -1]), v = deep([0.1, -3, 4]), a = deep([3, 0, -3]);
      const before = JSON.stringify([R, q, p, v, a]);
      // frozen inputs: any write would throw in the module's strict mode
      r.matrixToEuler(R, "ZYX"); r.gimbalLock(R, "zyz"); r.matrixToQuat(R); r.log(R);
      r.eulerToMatrix(a, "XYX"); r.ratesMatrix(a, "xyz"); r.quatToMatrix(q); r.exp(v);
      r.multiply(p, q); r.slerp(p, q, 0.3); r.nlerp(p, q, 0.7, false); r.slerp(q, q, 1);
      const res = r.slerp(q, q, 0.5); res[0] = 7;   // results are new arrays
      return [before === JSON.stringify([R, q, p, v, a]), r.slerp(q, q, 0.5)[0] !== 7];
    }"""
    )
    assert out == [True, True], f"inputs modified or results shared: {out}"

