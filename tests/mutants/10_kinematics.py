"""Mutants of the exercises of chapter 10 (notebooks/10_kinematics.ipynb).

Each section replaces one exercise's solution cell. A ``wrong`` section is a
mistake students really make and must fail that exercise's canonical check; an
``alternative`` section is a correct solution that differs from the reference
and must pass it. The mutation test of ``make test`` runs them through the
grader; they never reach the student notebooks or the site.
"""

# %% ex-kinematics-body-rate wrong: the space-frame rate vee(R_dot R^T) instead of the body rate
import numpy as np

import rotlib as rl


def body_rate(R, R_dot):
    """Body angular velocity omega_b with R_dot = R @ hat(omega_b), shape (3,)."""
    R = np.asarray(R, dtype=float)
    R_dot = np.asarray(R_dot, dtype=float)
    return rl.so3.vee(R_dot @ R.T)


# %% ex-kinematics-body-rate wrong: transposes the derivative, vee(R_dot^T R) (the sign of omega flips)
import numpy as np

import rotlib as rl


def body_rate(R, R_dot):
    """Body angular velocity omega_b with R_dot = R @ hat(omega_b), shape (3,)."""
    R = np.asarray(R, dtype=float)
    R_dot = np.asarray(R_dot, dtype=float)
    return rl.so3.vee(R_dot.T @ R)


# %% ex-kinematics-body-rate wrong: reads omega from R_dot alone, as if R were the identity
import numpy as np

import rotlib as rl


def body_rate(R, R_dot):
    """Body angular velocity omega_b with R_dot = R @ hat(omega_b), shape (3,)."""
    return rl.so3.vee(np.asarray(R_dot, dtype=float))


# %% ex-kinematics-body-rate alternative: the space rate rotated back into the body, R^T vee(R_dot R^T)
import numpy as np


def body_rate(R, R_dot):
    """Body angular velocity omega_b with R_dot = R @ hat(omega_b), shape (3,)."""
    R = np.asarray(R, dtype=float)
    S = np.asarray(R_dot, dtype=float) @ R.T
    omega_s = 0.5 * np.array([S[2, 1] - S[1, 2], S[0, 2] - S[2, 0], S[1, 0] - S[0, 1]])
    return R.T @ omega_s


# %% ex-kinematics-quat-step wrong: multiplies on the left (a space-frame rate), dq * q
import numpy as np

import rotlib as rl


def quat_step(q, omega_body, dt):
    """Orientation after rotating at the constant body rate omega_body for dt seconds."""
    theta = np.asarray(omega_body, dtype=float) * dt
    angle = np.linalg.norm(theta)
    if angle == 0.0:
        return np.asarray(q, dtype=float)
    dq = np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * theta / angle])
    return rl.quaternion.multiply(dq, q)


# %% ex-kinematics-quat-step wrong: forgets the half angle, (cos |theta|, sin |theta| axis)
import numpy as np

import rotlib as rl


def quat_step(q, omega_body, dt):
    """Orientation after rotating at the constant body rate omega_body for dt seconds."""
    theta = np.asarray(omega_body, dtype=float) * dt
    angle = np.linalg.norm(theta)
    if angle == 0.0:
        return np.asarray(q, dtype=float)
    dq = np.concatenate([[np.cos(angle)], np.sin(angle) * theta / angle])
    return rl.quaternion.multiply(q, dq)


# %% ex-kinematics-quat-step wrong: the first-order step q + q * (0, omega) dt / 2, renormalized
import numpy as np

import rotlib as rl


def quat_step(q, omega_body, dt):
    """Orientation after rotating at the constant body rate omega_body for dt seconds."""
    q = np.asarray(q, dtype=float)
    pure = np.concatenate([[0.0], np.asarray(omega_body, dtype=float)])
    q_new = q + 0.5 * dt * rl.quaternion.multiply(q, pure)
    return q_new / np.linalg.norm(q_new)


# %% ex-kinematics-quat-step wrong: builds the increment scalar-last, (axis sin, cos)
import numpy as np

import rotlib as rl


def quat_step(q, omega_body, dt):
    """Orientation after rotating at the constant body rate omega_body for dt seconds."""
    theta = np.asarray(omega_body, dtype=float) * dt
    angle = np.linalg.norm(theta)
    if angle == 0.0:
        return np.asarray(q, dtype=float)
    dq = np.concatenate([np.sin(angle / 2) * theta / angle, [np.cos(angle / 2)]])
    return rl.quaternion.multiply(q, dq)


# %% ex-kinematics-quat-step alternative: through matrices, R exp(hat(omega dt)), back to a quaternion
import numpy as np

import rotlib as rl


def quat_step(q, omega_body, dt):
    """Orientation after rotating at the constant body rate omega_body for dt seconds."""
    R = rl.quaternion.to_matrix(q)
    return rl.quaternion.from_matrix(R @ rl.axis_angle.exp(np.asarray(omega_body, dtype=float) * dt))


# %% ex-kinematics-boxminus wrong: the world-frame difference log(R2 R1^T)
import numpy as np

import rotlib as rl


def boxminus(R2, R1):
    """Rotation vector tau, |tau| <= pi, with R2 = R1 @ exp(hat(tau))."""
    R1 = np.asarray(R1, dtype=float)
    R2 = np.asarray(R2, dtype=float)
    return rl.axis_angle.log(R2 @ R1.T)


# %% ex-kinematics-boxminus wrong: the naive difference of rotation vectors log(R2) - log(R1)
import numpy as np

import rotlib as rl


def boxminus(R2, R1):
    """Rotation vector tau, |tau| <= pi, with R2 = R1 @ exp(hat(tau))."""
    return rl.axis_angle.log(R2) - rl.axis_angle.log(R1)


# %% ex-kinematics-boxminus wrong: transposes the wrong factor, log(R2^T R1) (the vector from R2 to R1)
import numpy as np

import rotlib as rl


def boxminus(R2, R1):
    """Rotation vector tau, |tau| <= pi, with R2 = R1 @ exp(hat(tau))."""
    R1 = np.asarray(R1, dtype=float)
    R2 = np.asarray(R2, dtype=float)
    return rl.axis_angle.log(R2.T @ R1)


# %% ex-kinematics-boxminus alternative: with quaternions, the rotation vector of conj(q1) * q2
import numpy as np

import rotlib as rl


def boxminus(R2, R1):
    """Rotation vector tau, |tau| <= pi, with R2 = R1 @ exp(hat(tau))."""
    q1 = rl.quaternion.from_matrix(R1)
    q2 = rl.quaternion.from_matrix(R2)
    return rl.quaternion.to_rotvec(rl.quaternion.multiply(rl.quaternion.conjugate(q1), q2))
