"""The 5-DOF hybrid machining robot (2 parallel + 3 serial DOF): its parameters, description,
closed-form kinematics, parallel pair, loop closures, the report's paths and scenarios, and the
hooks (:class:`~.hooks.HybridHooks`) through which it plugs into the generic layers.

Its public entry points are re-exported by the package: :func:`hybrid5dof.load`,
:func:`hybrid5dof.load_closed_loop`, :mod:`hybrid5dof.kinematics`, :mod:`hybrid5dof.parallel`, …
Submodules load on first use (``from hybrid5dof.machines.hybrid5dof import workspace``).
"""

from __future__ import annotations

from .perturbed import mass_perturbed

__all__ = ["mass_perturbed"]
