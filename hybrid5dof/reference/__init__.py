"""Hand-written numpy references that tests compare against Pinocchio (never call Pinocchio)."""

from __future__ import annotations

from .newton_euler import Body, NewtonEuler

__all__ = ["Body", "NewtonEuler"]
