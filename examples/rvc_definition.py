"""The report's RVC robot definition, rebuilt with hybrid5dof.dh — and why its sixth joint is wrong.

The report defines (MATLAB, Peter Corke's RVC toolbox, lengths in mm):

    l(1) = Link('prismatic', 'theta', 0, 'a', 0, 'alpha', pi/2, 'modified');
    l(2) = Link('revolute', 'd', 0, 'a', 0, 'alpha', pi/2, 'modified');
    l(3) = Link('prismatic', 'theta', pi/2, 'a', a(3), 'alpha', 0, 'offset', 465+50+2*285, 'modified');
    l(4) = Link('revolute', 'd', 0, 'a', a(4), 'alpha', alpha(4), 'modified');
    l(5) = Link('revolute', 'd', 0, 'a', a(5), 'alpha', alpha(5), 'modified');
    l(6) = Link([0,0,0,-pi/4], 'modified');      % <- a sixth *revolute* joint
    R = SerialLink(l, 'name', 'Derafsh e Kaviyani')

``Link([θ d a α], ...)`` makes a revolute joint, so RVC's model has 6 joints although the machine
has 5: frame 6 is a fixed tool frame (SPEC §2). Here it is a ``"fixed"`` row.
"""

from __future__ import annotations

import math

import numpy as np

import hybrid5dof
from hybrid5dof.dh import DHLink, build_robot, hybrid_dh_table


def report_rvc_table() -> list[DHLink]:
    """The report's RVC table as printed (SI), including the spurious revolute sixth joint."""
    L0, L1 = (465 + 50 + 2 * 285) * 1e-3, 0.450
    return [
        DHLink(math.pi / 2, 0.0, 0.0, 0.0, "prismatic", "l1"),
        DHLink(math.pi / 2, 0.0, 0.0, 0.0, "revolute", "l2"),
        DHLink(0.0, 0.0, L0, math.pi / 2, "prismatic", "l3"),
        DHLink(0.0, L1, 0.0, 0.0, "revolute", "l4"),
        DHLink(math.pi / 4, 0.0, 0.0, 0.0, "revolute", "l5"),
        DHLink(-math.pi / 4, 0.0, 0.0, 0.0, "revolute", "l6"),  # spurious: should be fixed
    ]


def main() -> None:
    as_printed = build_robot(report_rvc_table(), name="report_rvc")
    corrected = build_robot(hybrid_dh_table(), name="hybrid5dof_dh")
    urdf_model = hybrid5dof.load()
    print(f"report's RVC model: nq = {as_printed.nq} (the machine has 5 joints)")
    print(f"corrected DH model: nq = {corrected.nq}")
    q = np.array([0.4, 0.3, 0.6, -0.3, 0.5])
    same = np.allclose(corrected.fk(q).homogeneous, urdf_model.fk(q).homogeneous, atol=1e-12)
    print(f"corrected DH model = URDF model at q = {q}: {same}")
    # with the spurious joint at zero the poses agree; any motion of it turns the tool
    agree = np.allclose(as_printed.fk(np.append(q, 0.0)).homogeneous, corrected.fk(q).homogeneous, atol=1e-12)
    turned = np.allclose(as_printed.fk(np.append(q, 0.5)).homogeneous, corrected.fk(q).homogeneous, atol=1e-12)
    print(f"RVC model with q6 = 0 matches: {agree}; with q6 = 0.5 rad matches: {turned}")


if __name__ == "__main__":
    main()
