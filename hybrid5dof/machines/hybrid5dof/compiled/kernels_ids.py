"""Controller kinds of the kernel (kept apart so that planning a run needs no numba import)."""

__all__ = ["COMPUTED_TORQUE", "JOINT_PID", "PD_GRAVITY", "SLIDING_MODE"]

COMPUTED_TORQUE, PD_GRAVITY, SLIDING_MODE, JOINT_PID = 0, 1, 2, 3
