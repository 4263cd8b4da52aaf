"""``hybrid5dof ik X Y Z``: closed-form inverse kinematics of a tool point and heading,
with the ball-screw nut positions of the parallel pair."""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

import numpy as np

from ..machines.hybrid5dof.params import JOINT_NAMES

__all__ = ["register", "solve_point", "unit_warnings"]


def solve_point(point: Any, psi: float = 0.0, phi5: float = 0.0, *, all_branches: bool = False) -> dict[str, Any]:
    """IK of the reference robot for a tool point and orientation (ψ, φ5), SI.

    Args:
        point: tool point in the base frame [m], shape (3,).
        psi: tool heading ψ = φ2 + φ4 [rad].
        phi5: angle of the 45° joint [rad].
        all_branches: also return the solution outside the joint limits.

    Returns:
        A JSON-ready dict: the target and, per solution, q, each joint (m / rad / deg), the
        nut positions X1, X2 [m] (``None`` at or beyond the parallel singularity) and flags.

    Raises:
        UnreachablePose: no solution (the message says which joint fails and by how much).
        InvalidInput: non-finite numbers.
    """
    from .._checks import as_finite_float, as_vector
    from ..errors import SingularConfiguration
    from ..machines.hybrid5dof.kinematics import forward, inverse
    from ..machines.hybrid5dof.parallel import to_actuators
    from ..machines.hybrid5dof.params import REFERENCE

    p = REFERENCE
    position = as_vector(point, 3, "point")
    psi, phi5 = as_finite_float(psi, "psi"), as_finite_float(phi5, "phi5")
    T = forward([0.0, 0.0, 0.0, psi, phi5], p)  # R depends on ψ = φ2 + φ4 and φ5 only
    T[:3, 3] = position
    solutions = []
    for q in inverse(T, p, within_limits=not all_branches):
        q = q + 0.0  # turns −0.0 (e.g. −asin(0)) into 0.0 for printing
        entry: dict[str, Any] = {"q": q.tolist()}
        for i, name in enumerate(JOINT_NAMES):
            if i in (0, 2):
                entry[f"{name}_m"] = float(q[i])
            else:
                entry[f"{name}_rad"] = float(q[i])
                entry[f"{name}_deg"] = math.degrees(q[i])
        try:
            X1, X2 = to_actuators(q[0], q[1], p, check=False)
            lo, hi = p.screw_stroke
            entry["X1_m"], entry["X2_m"] = X1, X2
            entry["within_screw_stroke"] = bool(lo <= X1 <= hi and lo <= X2 <= hi)
        except SingularConfiguration:
            entry["X1_m"] = entry["X2_m"] = None
            entry["within_screw_stroke"] = False
        entry["within_limits"] = bool(np.all((q >= p.lower) & (q <= p.upper)))
        solutions.append(entry)
    return {
        "target": {"position_m": position.tolist(), "psi_rad": psi, "phi5_rad": phi5},
        "solutions": solutions,
    }


def _print_text(result: dict[str, Any], mm: bool) -> None:
    target = result["target"]
    scale, unit = (1e3, "mm") if mm else (1.0, "m")
    position = np.array(target["position_m"]) * scale
    print(f"target point = {np.array2string(position, precision=6)} {unit}, "
          f"psi = {target['psi_rad']:.6g} rad ({math.degrees(target['psi_rad']):.4f}°), "
          f"phi5 = {target['phi5_rad']:.6g} rad ({math.degrees(target['phi5_rad']):.4f}°)")
    for k, entry in enumerate(result["solutions"], start=1):
        status = "within joint limits" if entry["within_limits"] else "OUTSIDE the joint limits"
        print(f"solution {k} ({status}):")
        for name in JOINT_NAMES:
            if f"{name}_m" in entry:
                print(f"  {name} = {entry[f'{name}_m'] * scale:.6f} {unit}")
            else:
                print(f"  {name} = {entry[f'{name}_rad']:+.6f} rad ({entry[f'{name}_deg']:+.4f}°)")
        if entry["X1_m"] is None:
            print("  actuators: none (at or beyond the parallel-pair singularity |phi2| = 90°)")
        else:
            stroke = "" if entry["within_screw_stroke"] else " (OUTSIDE the screw stroke)"
            X1, X2 = entry["X1_m"] * scale, entry["X2_m"] * scale
            print(f"  actuators: X1 = {X1:.6f} {unit}, X2 = {X2:.6f} {unit}{stroke}")


def unit_warnings(psi: float, phi5: float, *, deg: bool) -> list[str]:
    """Notes for angles beyond a full turn given without ``--deg`` (probably degrees)."""
    if deg:
        return []
    return [f"{flag} {value:g} rad is more than a full turn (given in degrees? add --deg)"
            for flag, value in (("--psi", psi), ("--phi5", phi5)) if math.isfinite(value) and abs(value) > 2 * math.pi]


def _run(args: argparse.Namespace) -> int:
    for note in unit_warnings(args.psi, args.phi5, deg=args.deg):
        print(f"warning: {note}", file=sys.stderr)
    point = np.array([args.x, args.y, args.z], dtype=float) * (1e-3 if args.mm else 1.0)
    psi, phi5 = (math.radians(args.psi), math.radians(args.phi5)) if args.deg else (args.psi, args.phi5)
    result = solve_point(point, psi, phi5, all_branches=args.all_branches)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        _print_text(result, args.mm)
    return 0


def register(subparsers: Any) -> None:
    """Add the ``ik`` command."""
    parser = subparsers.add_parser(
        "ik", help="inverse kinematics of a tool point and heading, with the screw nut positions",
        description="Closed-form IK (SPEC §4). Exits with 2 and the reason if the target is unreachable.",
    )
    for axis in ("x", "y", "z"):
        parser.add_argument(axis, type=float, help=f"tool point {axis} in the base frame (m, or mm with --mm)")
    parser.add_argument("--psi", type=float, default=0.0, help="tool heading psi = phi2 + phi4 (rad, deg with --deg)")
    parser.add_argument("--phi5", type=float, default=0.0, help="45° joint angle phi5 (rad, deg with --deg)")
    parser.add_argument("--mm", action="store_true", help="point given (and lengths printed) in mm")
    parser.add_argument("--deg", action="store_true", help="psi and phi5 given in degrees")
    parser.add_argument("--all-branches", action="store_true", help="also show the solution outside the joint limits")
    parser.add_argument("--json", action="store_true", help="machine-readable output (SI units)")
    parser.set_defaults(func=_run)
