"""Hand-derived kinematics of the hybrid robot (SPEC §4): closed forms that tests hold
against Pinocchio, and the closed-form inverse kinematics."""

from __future__ import annotations

from .forward import forward

__all__ = ["forward"]
