"""Hand-written numpy references that tests compare against Pinocchio (never call Pinocchio)."""

from __future__ import annotations

from .newton_euler import Body, NewtonEuler, hybrid_newton_euler

__all__ = ["Body", "NewtonEuler", "hybrid_newton_euler"]
