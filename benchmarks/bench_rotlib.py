"""Speed of rotlib against SciPy's ``Rotation`` on the same data, in the same run.

Run ``make bench`` (or ``python benchmarks/bench_rotlib.py``). For every
operation the two libraries get the same float64 input; SciPy's own
conversions into and out of ``Rotation`` are inside its timed region (it
reads and returns scalar-first quaternions through ``scalar_first=True``),
so each row compares "array in, array out" for both.

Two sizes:

- N = 1: per-call overhead (median over repeats of a timeit loop);
- N = 10**6: throughput (median of single calls), with the memory-bandwidth
  floor: the bytes the operation must read and write at the copy bandwidth
  measured in this run with a large ``np.copyto``.

rotlib and SciPy are timed alternately (rl, sp, rl, sp, ...), so a noisy
neighbour slows both, and the ratio rotlib/SciPy is the number to read.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy
from scipy.spatial.transform import Rotation, Slerp

import rotlib as rl

# ---------------------------------------------------------------------------
# Machine description
# ---------------------------------------------------------------------------


def cpu_model() -> str:
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def blas_description() -> str:
    try:
        import threadpoolctl

        infos = threadpoolctl.threadpool_info()
        return "; ".join(
            f"{i.get('internal_api')} {i.get('version')} ({i.get('num_threads')} threads, "
            f"{i.get('architecture')})"
            for i in infos
        ) or "none loaded"
    except ImportError:
        pass
    try:
        cfg = np.show_config(mode="dicts")
        blas = cfg["Build Dependencies"]["blas"]
        simd = cfg.get("SIMD Extensions", {})
        return (
            f"{blas.get('name')} {blas.get('version')} [numpy.show_config; threadpoolctl "
            f"not installed]; SIMD baseline {simd.get('baseline')}, found {simd.get('found')}"
        )
    except Exception as exc:  # pragma: no cover - depends on the NumPy build
        return f"unknown ({exc})"


def machine_description() -> str:
    lines = [
        f"CPU      : {cpu_model()}",
        f"cores    : {os.cpu_count()} logical (shared with other jobs: timings are noisy)",
        f"python   : {platform.python_version()}  numpy {np.__version__}  "
        f"scipy {scipy.__version__}  rotlib {rl.__version__}",
        f"BLAS     : {blas_description()}",
        "OPENBLAS_CORETYPE = "
        + repr(os.environ.get("OPENBLAS_CORETYPE", "<not set>"))
        + " (left as found; none of these kernels calls BLAS)",
    ]
    return "\n".join(lines)


# ---------------------------------------------------------------------------
# Timing
# ---------------------------------------------------------------------------


def _calibrate(fn: Callable[[], object], target: float) -> int:
    """Loop count so that one repeat of ``fn`` takes about ``target`` seconds."""
    number = 1
    while True:
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        dt = time.perf_counter() - t0
        if dt >= target / 4 or number >= 1 << 22:
            return max(1, int(number * target / max(dt, 1e-9)))
        number *= 4


def time_pair(
    fns: list[Callable[[], object]], repeats: int, target: float = 0.05
) -> tuple[list[float], list[float]]:
    """Median wall and CPU seconds per call of each function, timed alternately.

    The repeats are interleaved (f0, f1, f0, f1, ...) so that load from other
    processes hits all functions alike. The CPU time (``time.process_time``)
    is a second opinion that waiting for a busy core does not inflate; both
    libraries run single-threaded here, so on an idle machine the two agree.
    """
    for fn in fns:  # warm up (imports, caches, first-touch of the output pages)
        fn()
    numbers = [_calibrate(fn, target) for fn in fns]
    wall: list[list[float]] = [[] for _ in fns]
    cpu: list[list[float]] = [[] for _ in fns]
    for _ in range(repeats):
        for fn, number, w, c in zip(fns, numbers, wall, cpu, strict=True):
            t0, c0 = time.perf_counter(), time.process_time()
            for _ in range(number):
                fn()
            w.append((time.perf_counter() - t0) / number)
            c.append((time.process_time() - c0) / number)
    return [statistics.median(s) for s in wall], [statistics.median(s) for s in cpu]


def copy_bandwidth(nbytes: int = 400 * 2**20, repeats: int = 7) -> tuple[float, float]:
    """(pre-faulted, allocating) copy bandwidth in bytes/s, counting read + write.

    ``np.copyto`` into an existing array measures the streaming bandwidth;
    ``np.copy`` into a fresh array also pays the page faults of new memory,
    which every function that returns a new large array pays too.
    """
    src = np.ones(nbytes // 8)
    dst = np.empty_like(src)
    np.copyto(dst, src)
    t_to, t_new = [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        np.copyto(dst, src)
        t_to.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        tmp = np.copy(src)
        t_new.append(time.perf_counter() - t0)
        del tmp
    return 2 * src.nbytes / statistics.median(t_to), 2 * src.nbytes / statistics.median(t_new)


# ---------------------------------------------------------------------------
# The cases
# ---------------------------------------------------------------------------


@dataclass
class Case:
    name: str
    rl_fn: Callable[[dict], object]
    sp_fn: Callable[[dict], object]
    bytes_per_item: int  # float64 bytes read + written per rotation (minimum traffic)
    check: Callable[[object, object], None] | None = None


def _close(a, b, atol=1e-12):
    np.testing.assert_allclose(np.asarray(a), np.asarray(b), atol=atol, rtol=0)


def _close_sign(a, b, atol=1e-12):
    a, b = np.asarray(a), np.asarray(b)
    s = np.sign(np.sum(a * b, axis=-1, keepdims=True))
    _close(a, s * b, atol)


def make_data(n: int, rng: np.random.Generator) -> dict:
    """The same float64 inputs for both libraries (scalar-first quaternions)."""
    q = rng.standard_normal((n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    p = rng.standard_normal((n, 4))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    R = rl.quaternion.to_matrix(q)
    angles = rl.euler.from_matrix(R, "ZYX")
    rotvec = rl.quaternion.to_rotvec(q)
    v = rng.standard_normal((n, 3))
    keys = rng.standard_normal((n + 1, 4))
    keys /= np.linalg.norm(keys, axis=1, keepdims=True)
    # t such that SciPy's i + t[i] - i recovers t[i] exactly: the same data for both.
    t = (np.arange(n) + rng.random(n)) - np.arange(n)
    d = {
        "q": q, "p": p, "R": R, "angles": angles, "rotvec": rotvec, "v": v,
        # N independent SLERP pairs (keys[i], keys[i+1]) at t[i]: SciPy's Slerp
        # over the keyframes keys at times 0..N, evaluated at i + t[i].
        "q0": keys[:-1], "q1": keys[1:], "t": t, "keys": keys,
        "times": np.arange(n + 1.0), "t_eval": np.arange(n) + t,
        # One pair, N parameters (sampling a path).
        "a0": keys[0], "a1": keys[1],
    }
    return d


def _sp_slerp_pairs(d):
    s = Slerp(d["times"], Rotation.from_quat(d["keys"], scalar_first=True))
    return s(d["t_eval"]).as_quat(scalar_first=True)


def _sp_slerp_path(d):
    s = Slerp([0.0, 1.0], Rotation.from_quat([d["a0"], d["a1"]], scalar_first=True))
    return s(d["t"]).as_quat(scalar_first=True)


CASES = [
    Case("quat -> matrix",
         lambda d: rl.quaternion.to_matrix(d["q"]),
         lambda d: Rotation.from_quat(d["q"], scalar_first=True).as_matrix(),
         32 + 72, _close),
    Case("matrix -> quat",
         lambda d: rl.quaternion.from_matrix(d["R"]),
         lambda d: Rotation.from_matrix(d["R"]).as_quat(canonical=True, scalar_first=True),
         72 + 32, _close_sign),
    Case("Euler ZYX -> matrix",
         lambda d: rl.euler.to_matrix(d["angles"], "ZYX"),
         lambda d: Rotation.from_euler("ZYX", d["angles"]).as_matrix(),
         24 + 72, _close),
    Case("matrix -> Euler ZYX",
         lambda d: rl.euler.from_matrix(d["R"], "ZYX"),
         lambda d: Rotation.from_matrix(d["R"]).as_euler("ZYX"),
         72 + 24, _close),
    Case("axis-angle exp",
         lambda d: rl.axis_angle.exp(d["rotvec"]),
         lambda d: Rotation.from_rotvec(d["rotvec"]).as_matrix(),
         24 + 72, _close),
    Case("axis-angle log",
         lambda d: rl.axis_angle.log(d["R"]),
         lambda d: Rotation.from_matrix(d["R"]).as_rotvec(),
         72 + 24, None),  # at angle ~pi the two may pick opposite signs
    Case("quat multiply",
         lambda d: rl.quaternion.multiply(d["p"], d["q"]),
         lambda d: (Rotation.from_quat(d["p"], scalar_first=True)
                    * Rotation.from_quat(d["q"], scalar_first=True)).as_quat(scalar_first=True),
         32 + 32 + 32, _close_sign),
    Case("rotate vectors",
         lambda d: rl.quaternion.rotate(d["q"], d["v"]),
         lambda d: Rotation.from_quat(d["q"], scalar_first=True).apply(d["v"]),
         32 + 24 + 24, _close),
    Case("SLERP, N pairs",
         lambda d: rl.interpolate.slerp(d["q0"], d["q1"], d["t"]),
         _sp_slerp_pairs,
         32 + 32 + 8 + 32, _close_sign),
    Case("SLERP, 1 pair, N t",
         lambda d: rl.interpolate.slerp(d["a0"], d["a1"], d["t"]),
         _sp_slerp_path,
         8 + 32, _close_sign),
]


def _squeeze1(d: dict) -> dict:
    """N = 1 as a single rotation (no batch axis), the usual per-call case."""
    out = dict(d)
    for key in ("q", "p", "R", "angles", "rotvec", "v"):
        out[key] = d[key][0]
    out["t"] = float(d["t"][0])
    out["t_eval"] = float(d["t_eval"][0])
    return out


def _fmt_time(s: float) -> str:
    if s < 1e-3:
        return f"{s * 1e6:8.2f} us"
    return f"{s * 1e3:8.2f} ms"


def run(sizes=(1, 10**6), repeats: int = 7, seed: int = 0, only: str | None = None) -> None:
    print(machine_description())
    bw, bw_new = copy_bandwidth()
    print(
        f"copy bandwidth: {bw / 1e9:.2f} GB/s (np.copyto, read + write, 400 MiB); "
        f"{bw_new / 1e9:.2f} GB/s into freshly allocated memory (np.copy)"
    )
    print(f"median of {repeats} interleaved repeats; ratio = rotlib / SciPy (< 1: rotlib faster)")
    rng = np.random.default_rng(seed)
    warnings.simplefilter("ignore", rl.GimbalLockWarning)
    warnings.simplefilter("ignore", UserWarning)
    rows = []
    for n in sizes:
        data = make_data(n, rng)
        if n == 1:
            data = _squeeze1(data)
        for case in CASES:
            if only and only.lower() not in case.name.lower():
                continue
            a, b = case.rl_fn(data), case.sp_fn(data)
            if case.check is not None:
                case.check(np.reshape(a, np.shape(b)), b)
            target = 0.05 if n < 1000 else 0.0
            (t_rl, t_sp), (c_rl, c_sp) = time_pair(
                [lambda c=case, d=data: c.rl_fn(d), lambda c=case, d=data: c.sp_fn(d)], repeats, target
            )
            floor = case.bytes_per_item * n / bw
            rows.append((case.name, n, t_rl, t_sp, c_rl / c_sp if c_sp > 0 else float("nan"), floor,
                         case.bytes_per_item * n / bw_new))
    header = (
        f"{'operation':<22} {'N':>7} {'rotlib':>11} {'SciPy':>11} {'rl/SciPy':>9}"
        f" {'(CPU)':>6} {'bw floor':>11} {'rl/floor':>9} {'floor new':>11}"
    )
    print()
    print(header)
    print("-" * len(header))
    for name, n, t_rl, t_sp, cpu_ratio, floor, floor_new in rows:
        if n >= 1000:
            fl = f"{_fmt_time(floor)} {t_rl / floor:8.1f}x {_fmt_time(floor_new)}"
        else:
            fl = ""
        mark = " " if t_rl / t_sp <= (0.5 if n == 1 else 1.0) else "*"
        print(
            f"{name:<22} {n:>7} {_fmt_time(t_rl)} {_fmt_time(t_sp)} {t_rl / t_sp:8.2f}{mark}"
            f" {cpu_ratio:6.2f} {fl}"
        )
    print("\n* = misses the goal (ratio <= 0.5 at N = 1, <= 1.0 at N = 10**6)")
    print(
        "rl/SciPy = ratio of median wall times; (CPU) = the same ratio of median CPU times.\n"
        "bw floor = (float64 bytes the operation must read + write) / copy bandwidth "
        "(np.copyto); rl/floor = rotlib time / floor;\n"
        "floor new = the same bytes at the bandwidth of copying into freshly allocated "
        "memory (page faults included), which every new output array pays."
    )


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--sizes", type=int, nargs="+", default=[1, 10**6])
    ap.add_argument("--only", help="run only the operations whose name contains this")
    args = ap.parse_args(argv)
    run(tuple(args.sizes), args.repeats, only=args.only)
    return 0


if __name__ == "__main__":
    sys.exit(main())
