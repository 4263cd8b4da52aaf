"""The report's own joint ranges (its Fig. 5) next to SPEC's, as parameter sets of the hybrid machine.

The report samples its workspace (Fig. 7) over ``q1 = linspace(0, 2000, 100)`` mm,
``q2 = linspace(-0.92, 0.92, 30)`` rad, ``q3 = linspace(0, 500, 25)`` mm and
``q4, q5 = linspace(0, 2π, 10)``. SPEC §3 keeps φ2 (±53°) but shifts φ1 to [−0.2, 1.8] m and
widens φ3 to [0, 1.2] m: the report's 0–500 mm ram cannot hold either of its own paths.
"""

from __future__ import annotations

import math

from .._resolve import resolve_params
from ..params import Params

__all__ = ["RANGES", "REPORT_LOWER", "REPORT_UPPER", "ranges_params", "report_ranges_params"]

#: The report's joint ranges (SI: m, rad, m, rad, rad), Fig. 5.
REPORT_LOWER = (0.0, -0.92, 0.0, 0.0, 0.0)
REPORT_UPPER = (2.0, 0.92, 0.5, 2.0 * math.pi, 2.0 * math.pi)

#: Names accepted by :func:`ranges_params` (``workspace --ranges``).
RANGES = ("spec", "report")


def report_ranges_params(params: Params | None = None) -> Params:
    """``params`` (the reference when ``None``) with the report's joint ranges.

    The screw stroke is widened to what those ranges need (``X = φ1 ∓ (L3/2) tan φ2``): the
    report gives none, and a Params whose screws cannot reach its own joint ranges is refused.
    """
    p = resolve_params(params)
    reach = 0.5 * p.L3 * math.tan(max(abs(REPORT_LOWER[1]), abs(REPORT_UPPER[1])))
    stroke = (min(p.screw_stroke[0], REPORT_LOWER[0] - reach), max(p.screw_stroke[1], REPORT_UPPER[0] + reach))
    return p.replace(q_lower=REPORT_LOWER, q_upper=REPORT_UPPER, screw_stroke=stroke)


def ranges_params(name: str, params: Params | None = None) -> Params:
    """The parameter set for ``--ranges name``: ``"spec"`` (SPEC §3, ``params`` as given) or ``"report"``.

    Raises:
        InvalidInput: an unknown name (the message lists the choices).
    """
    from ....errors import InvalidInput

    if name == "spec":
        return resolve_params(params)
    if name == "report":
        return report_ranges_params(params)
    raise InvalidInput(f"ranges must be one of {list(RANGES)}, got {name!r}")
