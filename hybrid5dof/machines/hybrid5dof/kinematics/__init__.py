"""Hand-derived kinematics of the hybrid robot (SPEC §4): closed forms that tests hold
against Pinocchio, and the closed-form inverse kinematics."""

from __future__ import annotations

from .forward import forward
from .inverse import ApproximateIK, inverse
from .jacobian import (
    jacobian_base,
    jacobian_base_derivative,
    jacobian_tool,
    jacobian_tool_derivative,
    joint_accelerations_from_task,
)
from .position_ik import inverse_position

__all__ = [
    "ApproximateIK",
    "forward",
    "inverse",
    "inverse_position",
    "jacobian_base",
    "jacobian_base_derivative",
    "jacobian_tool",
    "jacobian_tool_derivative",
    "joint_accelerations_from_task",
]
