"""Per-proposal gains at N = 10**6: each current rotlib piece against its prototype.

Run after ``_prototypes.py`` (``python benchmarks/_pieces.py``); wall and CPU
medians of interleaved repeats.
"""

from __future__ import annotations

import statistics
import sys
import time

import numpy as np

import rotlib as rl
from rotlib import _validation as V
from rotlib.quaternion import _from_matrix_unchecked, _to_matrix_unit

sys.path.insert(0, __file__.rsplit("/", 1)[0])
import _prototypes as P  # noqa: E402


def main(repeats: int = 7) -> None:
    rng = np.random.default_rng(3)
    n = 10**6
    q = rng.standard_normal((n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    R = rl.quaternion.to_matrix(q)
    qa = V.as_quaternion(q, "q")
    rv = rl.quaternion.to_rotvec(q)
    pairs = [
        ("as_array(R): isfinite(R).all() -> isfinite(R.sum())",
         lambda: V.as_array(R, "R", (3, 3)), lambda: P.as_array_fast(R, "R", (3, 3))),
        ("as_quaternion: finiteness from the norm",
         lambda: V.as_quaternion(q, "q"), lambda: P.as_quaternion_fast(q, "q")),
        ("as_rotation_matrix: blocked column dots",
         lambda: V.as_rotation_matrix(R, "R"), lambda: P.as_rotation_matrix_fast(R, "R")),
        ("_from_matrix_unchecked: blocked, branch-free K row",
         lambda: _from_matrix_unchecked(R),
         lambda: P._blocked(P._from_matrix_block, [R], (4,), R.shape[:-2])),
        ("_to_matrix_unit: blocked, out= stores",
         lambda: _to_matrix_unit(qa),
         lambda: P._blocked(P._to_matrix_block, [qa], (3, 3), qa.shape[:-1])),
        ("quaternion.to_matrix: SoA blocks, normalizing inside",
         lambda: _to_matrix_unit(V.as_quaternion(q, "q")),
         lambda: P.quaternion_to_matrix(q)),
        ("axis_angle.exp: blocked, out= stores (bit-identical)",
         lambda: rl.axis_angle.exp(rv),
         lambda: P._blocked(P._exp_block, [rv], (3, 3), rv.shape[:-1])),
        ("axis_angle.exp: SoA blocks, half-angle sin/cos",
         lambda: rl.axis_angle.exp(rv), lambda: P._soa_exp(rv)),
    ]
    print(f"{'piece (N = 10**6)':<54} {'now':>9} {'proto':>9} {'gain':>6} {'(CPU)':>6}")
    for name, f_now, f_new in pairs:
        diff = np.abs(np.asarray(f_now()) - np.asarray(f_new())).max()
        assert diff == 0 or ("half-angle" in name and diff <= 2e-15), name
        wall = [[], []]
        cpu = [[], []]
        for _ in range(repeats):
            for f, w, c in zip((f_now, f_new), wall, cpu, strict=True):
                t0, c0 = time.perf_counter(), time.process_time()
                f()
                w.append(time.perf_counter() - t0)
                c.append(time.process_time() - c0)
        a, b = (statistics.median(x) for x in wall)
        ca, cb = (statistics.median(x) for x in cpu)
        print(f"{name:<54} {a * 1e3:6.1f} ms {b * 1e3:6.1f} ms {a / b:5.1f}x {ca / cb:5.1f}x")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 7)
