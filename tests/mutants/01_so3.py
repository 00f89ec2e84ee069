"""Mutants of the exercises of chapter 1 (notebooks/01_so3.ipynb).

Each section replaces one exercise's solution cell. A ``wrong`` section is a
mistake students really make and must fail that exercise's canonical check; an
``alternative`` section is a correct solution that differs from the reference
and must pass it. The mutation test of ``make test`` (tests/test_grade.py) runs
them through the grader; they never reach the student notebooks or the site.
"""

# %% ex-so3-hat-vee wrong: cross-product sign slip (hat(v) is the transpose)
import numpy as np


def hat(v):
    """Skew-symmetric matrices (..., 3, 3) with hat(v) @ w == cross(v, w)."""
    v = np.asarray(v, dtype=float)
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    o = np.zeros_like(x)
    return np.stack([np.stack([o, z, -y], -1),
                     np.stack([-z, o, x], -1),
                     np.stack([y, -x, o], -1)], -2)


def vee(S):
    """Vectors (..., 3) of the skew part (S - S^T)/2 of S (..., 3, 3)."""
    S = np.asarray(S, dtype=float)
    return np.stack([S[..., 1, 2], S[..., 2, 0], S[..., 0, 1]], -1)


# %% ex-so3-hat-vee wrong: vee reads three entries instead of the skew part


def hat(v):
    """Skew-symmetric matrices (..., 3, 3) with hat(v) @ w == cross(v, w)."""
    v = np.asarray(v, dtype=float)
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    o = np.zeros_like(x)
    return np.stack([np.stack([o, -z, y], -1),
                     np.stack([z, o, -x], -1),
                     np.stack([-y, x, o], -1)], -2)


def vee(S):
    """Vectors (..., 3) of the skew part (S - S^T)/2 of S (..., 3, 3)."""
    S = np.asarray(S, dtype=float)
    return np.stack([S[..., 2, 1], S[..., 0, 2], S[..., 1, 0]], -1)


# %% ex-so3-hat-vee alternative: hat from the Levi-Civita symbol with einsum


def hat(v):
    """Skew-symmetric matrices (..., 3, 3) with hat(v) @ w == cross(v, w)."""
    eps = np.zeros((3, 3, 3))
    eps[0, 1, 2] = eps[1, 2, 0] = eps[2, 0, 1] = 1.0
    eps[0, 2, 1] = eps[2, 1, 0] = eps[1, 0, 2] = -1.0
    return -np.einsum("ijk,...k->...ij", eps, np.asarray(v, dtype=float))


def vee(S):
    """Vectors (..., 3) of the skew part (S - S^T)/2 of S (..., 3, 3)."""
    S = np.asarray(S, dtype=float)
    return 0.5 * np.stack([S[..., 2, 1] - S[..., 1, 2],
                           S[..., 0, 2] - S[..., 2, 0],
                           S[..., 1, 0] - S[..., 0, 1]], -1)
