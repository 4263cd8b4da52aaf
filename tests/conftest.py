"""Shared fixtures and hypothesis strategies for the test-suite."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

import hybrid5dof
from hybrid5dof.machines.hybrid5dof.params import REFERENCE

settings.register_profile(
    "default",
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
settings.register_profile("thorough", max_examples=1000, deadline=None)
# CI runs the same examples every time (a red CI run then reproduces); local runs explore
settings.register_profile("ci", parent=settings.get_profile("default"), derandomize=True, database=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci" if os.environ.get("CI") else "default"))

_finite = {"allow_nan": False, "allow_infinity": False}


def in_limit_q(params: hybrid5dof.Params = REFERENCE) -> st.SearchStrategy[np.ndarray]:
    """Configurations inside the joint limits (φ4, φ5 drawn from (−π, π])."""
    lo = [v if math.isfinite(v) else -math.pi for v in params.q_lower]
    hi = [v if math.isfinite(v) else math.pi for v in params.q_upper]
    return st.tuples(*(st.floats(lo[i], hi[i], **_finite) for i in range(5))).map(np.array)


def any_q(scale: float = 5.0) -> st.SearchStrategy[np.ndarray]:
    """Configurations anywhere (inside and outside the limits)."""
    return st.tuples(*(st.floats(-scale, scale, **_finite) for _ in range(5))).map(np.array)


def any_v(scale: float = 3.0, n: int = 5) -> st.SearchStrategy[np.ndarray]:
    """Velocities or accelerations of moderate size."""
    return st.tuples(*(st.floats(-scale, scale, **_finite) for _ in range(n))).map(np.array)


@pytest.fixture(scope="session")
def robot() -> hybrid5dof.Robot:
    """The reference robot's equivalent serial model (shared: tests must not mutate it)."""
    return hybrid5dof.load()


@pytest.fixture(scope="session")
def params() -> hybrid5dof.Params:
    """The reference parameter set."""
    return REFERENCE
