"""What a tool path asks of φ4 near the pole: :func:`pole_report`.

Where the tool axis passes near the vertical (the pole, φ5 = 0), ψ = φ2 + φ4 follows the axis'
azimuth, which turns at ≈ (axis speed across the meridian) / (angle from the pole): a path that
misses the pole by a small angle needs φ4 fast. The report gives the closest approach, the peak φ4
speed and the joint's speed rating (``Params.velocity_limits[3]``); the general feasibility check
(:func:`hybrid5dof.feasibility.check`) reports every joint's speed against its rating as well.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .tool_axis import angle_from_pole

__all__ = ["PoleReport", "pole_report"]


@dataclass(frozen=True)
class PoleReport:
    """φ4 near the pole along a tool path (SI: rad, rad/s, s).

    Attributes:
        closest_angle: smallest angle between the tool axis and the vertical [rad], at ``closest_time`` [s].
        peak_phi4_speed: largest |φ̇4| [rad/s], at ``peak_time`` [s], where the axis is
            ``angle_at_peak`` [rad] from the pole.
        phi4_rating: φ4's speed rating [rad/s]. dwell_time: time spent in φ4-only turns at the pole [s].
    """

    closest_angle: float
    closest_time: float
    peak_phi4_speed: float
    peak_time: float
    angle_at_peak: float
    phi4_rating: float
    dwell_time: float

    @property
    def ratio(self) -> float:
        """peak |φ̇4| / rating."""
        return self.peak_phi4_speed / self.phi4_rating

    def message(self) -> str:
        """One line for the CLI."""
        verdict = "within" if self.ratio <= 1.0 else "EXCEEDS"
        return (f"pole: closest tool axis {math.degrees(self.closest_angle):.4g}° from vertical at "
                f"t = {self.closest_time:.4g} s; peak phi4 speed {self.peak_phi4_speed:.4g} rad/s at t = "
                f"{self.peak_time:.4g} s ({math.degrees(self.angle_at_peak):.3g}° from vertical), {verdict} its "
                f"rating {self.phi4_rating:g} rad/s (ratio {self.ratio:.3g}); phi4-only turns {self.dwell_time:.3g} s")

    def to_dict(self) -> dict[str, Any]:
        """JSON-able dictionary."""
        return {"closest_angle_rad": self.closest_angle, "closest_time_s": self.closest_time,
                "peak_phi4_speed_rad_s": self.peak_phi4_speed, "peak_time_s": self.peak_time,
                "angle_at_peak_rad": self.angle_at_peak, "phi4_rating_rad_s": self.phi4_rating,
                "ratio": self.ratio, "dwell_time_s": self.dwell_time, "message": self.message()}


def pole_report(trajectory: Any, dt: float = 1e-3) -> PoleReport:
    """Sample a :class:`~.toolpath_ik.ToolPathTrajectory` every ``dt`` s and report φ4 near the pole."""
    times = trajectory.times(dt)
    axis = trajectory.tool_axis(times)
    angle = angle_from_pole(axis)
    speed = np.abs(trajectory.joint(times).qd[:, 3])
    closest, peak = int(np.argmin(angle)), int(np.argmax(speed))
    dwell = sum(piece.duration for piece in trajectory.motion.pieces if piece.kind == "dwell")
    return PoleReport(float(angle[closest]), float(times[closest]), float(speed[peak]), float(times[peak]),
                      float(angle[peak]), float(trajectory.params.velocity_limits[3]), float(dwell))
