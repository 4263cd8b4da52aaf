"""``hybrid5dof info``: the model summary and the tool pose at a configuration."""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

import numpy as np

__all__ = ["outside_limits", "register", "summary"]

#: Joints of q given in m (the others in rad), and the flag that converts each kind at the boundary.
_PRISMATIC = (0, 2)


def outside_limits(q: Any, lower: Any, upper: Any, names: Any, *, mm: bool = False, deg: bool = False) -> list[str]:
    """One note per joint of ``q`` (SI) outside ``[lower, upper]``, with the likely forgotten unit flag.

    A revolute value beyond a full turn without ``--deg`` was probably given in degrees; a prismatic
    value beyond 20 m without ``--mm`` in millimetres.
    """
    notes = []
    for i, (name, value, lo, hi) in enumerate(zip(names, q, lower, upper, strict=True)):
        if lo <= value <= hi:
            continue
        prismatic = i in _PRISMATIC
        unit = "m" if prismatic else "rad"
        note = f"{name} = {value:.6g} {unit} is outside its limits [{lo:.6g}, {hi:.6g}] {unit}"
        if prismatic and not mm and abs(value) > 20.0:
            note += " (given in mm? add --mm)"
        elif not prismatic and not deg and abs(value) > 2.0 * math.pi:
            note += " (given in degrees? add --deg)"
        notes.append(note)
    return notes


def summary(q: Any = None) -> dict[str, Any]:
    """Model summary of the reference robot and its tool pose at ``q``.

    Args:
        q: [φ1 m, φ2 rad, φ3 m, φ4 rad, φ5 rad], shape (5,); zeros when ``None``.

    Returns:
        A JSON-ready dict: name, nq, nv, joint names, limits (``None`` for unlimited), the mass
        carried by φ1 [kg], q, tool position [m] (3,), rotation (3×3) and ``outside_limits``
        (one note per joint outside its range, see :func:`outside_limits`).

    Raises:
        InvalidInput: q of the wrong shape, NaN or inf.
    """
    from ..machines.hybrid5dof.serial import load

    robot = load()
    q = np.zeros(robot.nq) if q is None else robot.check_q(q)
    pose = robot.fk(q)
    p = robot.params
    assert p is not None  # load() always builds the hybrid robot
    return {
        "name": robot.name,
        "nq": robot.nq,
        "nv": robot.nv,
        "joints": robot.joint_names,
        "q_lower": [None if math.isinf(v) else v for v in p.q_lower],
        "q_upper": [None if math.isinf(v) else v for v in p.q_upper],
        "moving_mass_kg": float(robot.mass_matrix(q)[0, 0]),
        "q": q.tolist(),
        "tool_position_m": pose.translation.tolist(),
        "tool_rotation": pose.rotation.tolist(),
        "outside_limits": outside_limits(q, p.q_lower, p.q_upper, robot.joint_names),
    }


def _run(args: argparse.Namespace) -> int:
    from .._checks import as_vector

    q = as_vector(args.q, 5, "q (phi1 phi2 phi3 phi4 phi5)").copy()  # before indexing for --mm/--deg
    if args.mm:
        q[[0, 2]] *= 1e-3
    if args.deg:
        q[[1, 3, 4]] = np.radians(q[[1, 3, 4]])
    info = summary(q)
    info["outside_limits"] = outside_limits(q, *_limits(info), info["joints"], mm=args.mm, deg=args.deg)
    if args.json:
        print(json.dumps(info, indent=2))
        return 0
    print(f"{info['name']}: nq = {info['nq']}, nv = {info['nv']}, joints {', '.join(info['joints'])}")
    for name, lo, hi in zip(info["joints"], info["q_lower"], info["q_upper"], strict=True):
        rng = "unlimited" if lo is None else f"[{lo:+.4f}, {hi:+.4f}]"
        print(f"  {name}: {rng}")
    print(f"M[0,0] (mass carried by phi1) = {info['moving_mass_kg']:.4f} kg")
    print(f"q = {np.array2string(np.array(info['q']), precision=4)}")
    print(f"tool position [m] = {np.array2string(np.array(info['tool_position_m']), precision=6)}")
    print("tool rotation =")
    print(np.array2string(np.array(info["tool_rotation"]), precision=6, suppress_small=True))
    for note in info["outside_limits"]:
        print(f"warning: {note}")
    return 0


def _limits(info: dict[str, Any]) -> tuple[list[float], list[float]]:
    """The summary's limits with ``None`` (unlimited) back as ∓inf."""
    lower = [-math.inf if v is None else v for v in info["q_lower"]]
    upper = [math.inf if v is None else v for v in info["q_upper"]]
    return lower, upper


def register(subparsers: Any) -> None:
    """Add the ``info`` command."""
    parser = subparsers.add_parser("info", help="model summary and tool pose at a configuration")
    parser.add_argument("q", nargs="*", type=float, default=[0.0] * 5, help="φ1 φ2 φ3 φ4 φ5 (m, rad unless --mm/--deg)")
    parser.add_argument("--mm", action="store_true", help="φ1, φ3 given in mm")
    parser.add_argument("--deg", action="store_true", help="φ2, φ4, φ5 given in degrees")
    parser.add_argument("--json", action="store_true", help="machine-readable output")
    parser.set_defaults(func=_run)
