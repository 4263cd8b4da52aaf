"""Step-response record and its metrics (overshoot, rise/settling time, load rejection)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["StepResponse"]

Array = np.ndarray


def _first_crossing(time: Array, signal: Array, level: float) -> float:
    """First time ``signal`` reaches ``level`` (upward), linearly interpolated; NaN if never."""
    above = np.nonzero(signal >= level)[0]
    if above.size == 0:
        return math.nan
    k = int(above[0])
    if k == 0:
        return float(time[0])
    t0, t1, y0, y1 = time[k - 1], time[k], signal[k - 1], signal[k]
    return float(t0 + (level - y0) * (t1 - t0) / (y1 - y0))


def _last_exit(time: Array, deviation: Array, band: float) -> float:
    """Time after which ``|deviation|`` stays within ``band`` (the sample after the last exit)."""
    outside = np.nonzero(np.abs(deviation) > band)[0]
    if outside.size == 0:
        return float(time[0])
    k = int(outside[-1])
    return float(time[min(k + 1, time.size - 1)])


@dataclass(frozen=True)
class StepResponse:
    """A simulated reference step followed by a load-torque step (SI units).

    Attributes:
        time: sample times [s], shape (N,).
        reference: reference angle r(t) [rad], shape (N,).
        angle: motor angle θ(t) [rad], shape (N,).
        voltage: motor voltage V(t) [V], shape (N,).
        load: load torque T_load(t) [N·m], shape (N,).
        step_height: reference step height [rad].
        load_step_time: when the load torque steps [s].
        poles: closed-loop poles of the feedback loop [rad/s].
    """

    time: Array
    reference: Array
    angle: Array
    voltage: Array
    load: Array
    step_height: float
    load_step_time: float
    poles: Array = field(repr=False)

    def _before_load(self) -> tuple[Array, Array]:
        mask = self.time < self.load_step_time
        return self.time[mask], self.angle[mask] / self.step_height

    def _after_load(self) -> tuple[Array, Array]:
        mask = self.time >= self.load_step_time
        return self.time[mask] - self.load_step_time, self.angle[mask] - self.step_height

    @property
    def overshoot(self) -> float:
        """Percent overshoot of the reference response (before the load step), ≥ 0."""
        _, y = self._before_load()
        return float(max(0.0, 100.0 * (y.max() - 1.0)))

    @property
    def rise_time(self) -> float:
        """10 %–90 % rise time of the reference response [s]."""
        t, y = self._before_load()
        return _first_crossing(t, y, 0.9) - _first_crossing(t, y, 0.1)

    @property
    def settling_time(self) -> float:
        """Time for the reference response to stay within 2 % of the step [s]."""
        t, y = self._before_load()
        return _last_exit(t, y - 1.0, 0.02)

    @property
    def steady_state_error(self) -> float:
        """Reference minus angle just before the load step [rad]."""
        _, y = self._before_load()
        return float(self.step_height * (1.0 - y[-1]))

    @property
    def final_error(self) -> float:
        """Reference minus angle at the end, after the load step [rad]."""
        return float(self.step_height - self.angle[-1])

    @property
    def load_peak_deviation(self) -> float:
        """Signed largest deviation of θ from the reference after the load step [rad]."""
        _, deviation = self._after_load()
        return float(deviation[np.argmax(np.abs(deviation))])

    @property
    def load_recovery_time(self) -> float:
        """Time after the load step until |θ − r| stays within 2 % of the peak deviation [s]."""
        t, deviation = self._after_load()
        return _last_exit(t, deviation, 0.02 * abs(self.load_peak_deviation))

    def summary(self) -> dict[str, Any]:
        """The metrics as plain floats (deviation also in degrees, for the report's figure)."""
        return {
            "overshoot_percent": self.overshoot,
            "rise_time_s": self.rise_time,
            "settling_time_s": self.settling_time,
            "steady_state_error_rad": self.steady_state_error,
            "final_error_rad": self.final_error,
            "load_peak_deviation_rad": self.load_peak_deviation,
            "load_peak_deviation_deg": math.degrees(self.load_peak_deviation),
            "load_recovery_time_s": self.load_recovery_time,
            "poles": [complex(p) for p in self.poles],
        }
