"""What a tool path asks of φ4 near the pole: :func:`pole_report`.

Where the tool axis passes near the vertical (the pole, φ5 = 0), ψ = φ2 + φ4 follows the axis'
azimuth, which turns at ≈ (axis speed across the meridian) / (angle from the pole): a path that
misses the pole by a small angle needs φ4 fast. The report gives the closest approach, the peak φ4
speed and the joint's speed rating (``Params.velocity_limits[3]``); the general feasibility check
(:func:`hybrid5dof.feasibility.check`) reports every joint's speed against its rating as well.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import minimize_scalar

from .tool_axis import angle_from_pole
from .toolpath_plan import POLE

__all__ = ["REFINE_BELOW", "PoleReport", "pole_report"]

Array = NDArray[np.float64]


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
    """Report φ4 near the pole along a :class:`~.toolpath_ik.ToolPathTrajectory`.

    The path is sampled every ``dt`` s; then each local minimum of the axis' angle from the pole
    (below :data:`REFINE_BELOW`) is refined: the closest approach by a bounded scalar minimisation
    between its neighbouring samples, and φ̇4 on a grid of ±3 widths (angle / axis speed) around it,
    by central differences of the trajectory's exact φ4 (for a crossing, closer than
    :data:`~.toolpath_plan.POLE`, the trajectory's own rates: φ5 carries it and ψ is smooth).
    A near miss's φ4 spike lasts about miss / ω, far shorter than ``dt``: sampling alone misses it.
    """
    times = trajectory.times(dt)
    angle = angle_from_pole(trajectory.tool_axis(times))
    speed = np.abs(trajectory.joint(times).qd[:, 3])
    parts = [(times, angle, speed), *_refined(trajectory, times, angle)]
    times, angle, speed = (np.concatenate([part[i] for part in parts]) for i in range(3))
    closest, peak = int(np.argmin(angle)), int(np.argmax(speed))
    dwell = sum(piece.duration for piece in trajectory.motion.pieces if piece.kind == "dwell")
    return PoleReport(float(angle[closest]), float(times[closest]), float(speed[peak]), float(times[peak]),
                      float(angle[peak]), float(trajectory.params.velocity_limits[3]), float(dwell))


#: Local minima of the axis' angle from the pole below this [rad] are refined by :func:`pole_report`.
REFINE_BELOW = 0.2
_MAX_REFINED = 200


def _refined(trajectory: Any, times: Array, angle: Array) -> Iterator[tuple[Array, Array, Array]]:
    """(times, angles, |φ̇4|) around each refined closest approach of the sampled path.

    At most :data:`_MAX_REFINED` minima, those with the largest φ4 demand ω / angle first.
    """
    if times.size < 2:
        return
    inner = np.flatnonzero((angle[1:-1] < angle[:-2]) & (angle[1:-1] <= angle[2:])) + 1
    ends = [k for k in (0, times.size - 1) if angle[k] <= angle[min(max(k, 1), times.size - 2)]]
    candidates = np.union1d(inner, ends).astype(int)
    candidates = candidates[angle[candidates] < REFINE_BELOW]
    rate = np.linalg.norm(trajectory.motion.motion(times[candidates]).axis_rate, axis=1)
    demand = rate / np.maximum(angle[candidates], 1e-300)
    candidates = candidates[np.argsort(-demand)[:_MAX_REFINED]]

    def angle_at(t: float) -> float:
        return float(angle_from_pole(trajectory.tool_axis(np.array([t])))[0])

    for k in candidates.tolist():
        lo, hi = float(times[max(k - 1, 0)]), float(times[min(k + 1, times.size - 1)])
        best = minimize_scalar(angle_at, bounds=(lo, hi), method="bounded",
                               options={"xatol": 1e-15 * max(1.0, abs(hi))})
        t_star = float(best.x)
        omega = float(np.linalg.norm(trajectory.motion.motion(np.array([t_star])).axis_rate[0]))
        closest = angle_at(t_star)
        width = max(closest, 1e-12) / max(omega, 1e-12)
        near = np.unique(np.clip(t_star + np.linspace(-3.0, 3.0, 25) * width, lo, hi))
        if closest < POLE:  # a crossing, carried by φ5 (the plan's smooth ψ, the trajectory's own rates)
            speed = np.abs(trajectory.joint(near).qd[:, 3])
        else:
            speed = _phi4_speed(trajectory, near, 1e-3 * width)
        yield near, angle_from_pole(trajectory.tool_axis(near)), speed


def _phi4_speed(trajectory: Any, times: Array, step: float) -> Array:
    """|φ̇4| at ``times`` by central differences (±``step`` [s]) of the trajectory's exact φ4.

    q is the closed form at every t, so this is what the trajectory asks of φ4. Its own rates come
    from a stencil over ±1e-4 rad of axis travel within 1e-6 rad of the pole (right for a crossing,
    where ψ is smooth), which averages a nearer miss's swing; the differences follow the swing.
    """
    step = max(step, 1e-15 * max(1.0, float(np.max(np.abs(times)))))
    sample = trajectory.joint(np.concatenate([times - step, times, times + step]))  # one evaluation
    behind, _, ahead = np.split(sample.q[:, 3], 3)
    return np.maximum(np.abs(ahead - behind) / (2.0 * step), np.abs(np.split(sample.qd[:, 3], 3)[1]))
