"""The drives' ratings in a feasibility report: voltage, current, RMS torque, speed and screw force per motor.

Like the joints' nominal speed and effort ratings, the drive ratings are reported as ratios of need
to rating (``> 1``: the drive cannot follow the trajectory as timed; ``hybrid5dof retime`` finds a
timing that it can). :func:`add_drive_limits` adds them to the hybrid machine's
:class:`hybrid5dof.machine.FeasibilityExtras`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from .actuators import UTILISATION_KINDS, actuator_loads, utilisation
from .params import Params

__all__ = ["MAX_SAMPLES", "add_drive_limits", "drive_ratios"]

Array = NDArray[np.float64]

#: The drive loads use at most this many evenly spread samples of the feasibility grid (inverse
#: dynamics of the closed-loop machine per sample: kept cheap, every simulate checks feasibility).
MAX_SAMPLES = 400


def drive_ratios(params: Params, times: Array, q: Array, v: Array, a: Array) -> dict[str, Any]:
    """Per motor (5,): every ratio of :data:`~.actuators.UTILISATION_KINDS` and ``worst``, plus the motor names."""
    stride = max(1, int(np.ceil(times.size / MAX_SAMPLES)))
    pick = np.unique(np.append(np.arange(0, times.size, stride), times.size - 1))
    loads = actuator_loads(params, times[pick], q[pick], v[pick], a[pick])
    ratios = utilisation(loads, params.drives.bank())
    return {"motors": list(loads.names), **{k: ratios[k] for k in (*UTILISATION_KINDS, "worst")}}


def add_drive_limits(extras: Any, params: Params, times: Array, q: Array, v: Array, a: Array) -> None:
    """Add ``drive_ratios`` (fields) and a table (lines) to a feasibility report's machine extras."""
    ratios = drive_ratios(params, times, q, v, a)
    extras.fields["drive_ratios"] = {k: (val.tolist() if isinstance(val, np.ndarray) else val)
                                     for k, val in ratios.items()}
    extras.lines.append(f"{'drive':<10}" + "".join(f"{k:>13}" for k in (*UTILISATION_KINDS, "worst"))
                        + "   (need / rating)")
    for j, name in enumerate(ratios["motors"]):
        extras.lines.append(f"{name:<10}" + "".join(f"{ratios[k][j]:>13.3f}" for k in (*UTILISATION_KINDS, "worst")))
