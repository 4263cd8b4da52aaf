"""The 5-DOF hybrid machining robot (2 parallel + 3 serial DOF): its parameters, description,
closed-form kinematics, parallel pair, loop closures, the report's paths and scenarios.

Its public entry points are re-exported by the package: :func:`hybrid5dof.load`,
:func:`hybrid5dof.load_closed_loop`, :mod:`hybrid5dof.kinematics`, :mod:`hybrid5dof.parallel`, …
"""

from __future__ import annotations

__all__: list[str] = []
