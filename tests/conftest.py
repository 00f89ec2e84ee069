"""pytest configuration for the rotlib tests: hypothesis profiles and fixtures.

The "ci" profile (the default; pick another with HYPOTHESIS_PROFILE=dev) is
deterministic: derandomize=True, no example database, no deadline.
Strategies and reference helpers live in rotlib_helpers.py.
"""

from __future__ import annotations

import os
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

# --------------------------------------------------------------------------
# Hypothesis profiles: "ci" is deterministic (derandomize) and the default.
# --------------------------------------------------------------------------
settings.register_profile(
    "ci",
    deadline=None,
    derandomize=True,
    max_examples=100,
    database=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
settings.register_profile(
    "dev",
    deadline=None,
    max_examples=500,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


@pytest.fixture
def rng():
    return np.random.default_rng(20261213)


@pytest.fixture
def no_gimbal_warning():
    """Turn GimbalLockWarning into an error inside the test."""
    import rotlib as rl

    with warnings.catch_warnings():
        warnings.simplefilter("error", rl.GimbalLockWarning)
        yield
