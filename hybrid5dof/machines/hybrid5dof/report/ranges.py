"""The report's own joint ranges (its Fig. 5) next to SPEC's, as parameter sets of the hybrid machine.

The report samples its workspace (Fig. 7) over ``q1 = linspace(0, 2000, 100)`` mm,
``q2 = linspace(-0.92, 0.92, 30)`` rad, ``q3 = linspace(0, 500, 25)`` mm and
``q4, q5 = linspace(0, 2π, 10)``. SPEC §3 keeps φ2 (±53°) but shifts φ1 to [−0.2, 1.8] m and
widens φ3 to [0, 1.2] m: the report's 0–500 mm ram cannot hold either of its own paths.
"""

from __future__ import annotations

import math
from typing import Any

from .._resolve import resolve_params
from ..params import Params
from ._axes import figure

__all__ = ["RANGES", "REPORT_LOWER", "REPORT_UPPER", "plot_joint_ranges", "ranges_params", "report_ranges_params"]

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


def plot_joint_ranges(path: Any, params: Params | None = None, dt: float = 0.005) -> Any:
    """Report Fig. 5 as a picture: the report's and SPEC's ranges of φ1..φ3 and what its two paths need; PNG.

    The paths' needs come from their inverse kinematics without limits (:mod:`.playback`).
    """
    from ..report_paths import lissajous, saddle
    from .playback import kinematic_playback

    p = resolve_params(params)
    needs = {name: kinematic_playback(traj, dt, p).q for name, traj in (("saddle", saddle(p)),
                                                                       ("Lissajous", lissajous(p)))}
    fig = figure((11, 4.2))
    axes = fig.subplots(1, 3)
    units = (("φ1", 1e3, "mm"), ("φ2", math.degrees(1.0), "deg"), ("φ3", 1e3, "mm"))
    for j, (ax, (name, scale, unit)) in enumerate(zip(axes, units, strict=True)):
        rows = [("report (Fig. 5)", REPORT_LOWER[j], REPORT_UPPER[j], "tab:orange"),
                ("SPEC", p.q_lower[j], p.q_upper[j], "tab:blue")]
        rows += [(f"{label} needs", float(q[:, j].min()), float(q[:, j].max()), "0.45") for label, q in needs.items()]
        for k, (_, lo, hi, colour) in enumerate(rows):
            ax.barh(k, scale * (hi - lo), left=scale * lo, color=colour, alpha=0.8, height=0.6)
            ax.text(scale * 0.5 * (lo + hi), k, f"{scale * lo:.0f} … {scale * hi:.0f}", va="center", ha="center",
                    fontsize=8, color="white", weight="bold")
        ax.set_yticks(range(len(rows)), [r[0] for r in rows])
        ax.invert_yaxis()
        ax.set_xlabel(f"{name} [{unit}]")
        ax.grid(alpha=0.3, axis="x")
        ax.use_sticky_edges = False  # bars pin the axis to their ends otherwise
        ax.margins(x=0.06)
        if j:
            ax.tick_params(labelleft=False)
    fig.suptitle("Joint ranges: the report's, SPEC's, and what the report's paths need (φ4, φ5: unlimited)",
                 fontsize=11)
    fig.savefig(path, dpi=100)
    return path
