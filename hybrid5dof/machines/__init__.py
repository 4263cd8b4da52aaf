"""The machines: each subpackage plugs one machine into the generic layers.

* :mod:`hybrid5dof.machines.hybrid5dof`: the 5-DOF hybrid machining robot (the report's machine).
* :mod:`hybrid5dof.machines.five_bar`: a planar five-bar linkage (a second closed-loop machine).

Generic modules never import from here; what a machine adds reaches them through the hook object
it attaches to its robots (:class:`hybrid5dof.machine.MachineHooks`).
"""

from __future__ import annotations

__all__: list[str] = []
