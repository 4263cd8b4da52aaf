"""The five-bar as a closed-loop machine: :func:`load_five_bar`, :class:`FiveBarHooks`.

>>> bar = load_five_bar()
>>> bar.inverse_dynamics([2.0944, 1.0472], [0, 0], [0, 0]).shape   # [τ1, τ2] holding it still
(2,)
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ...constrained import ClosedLoopMachine, build_constrained_tree, solver_settings
from ...errors import InvalidInput, SingularConfiguration
from ...machine import Display, MachineHooks
from ...violations import Violation, bound_violations
from .closure import CLOSURE, SINGULAR_SINE, FiveBarClosureMap, singularity_margin
from .description import TIP_FRAMES, build_tree, viewer_robot
from .params import REFERENCE, FiveBarParams

__all__ = ["FiveBarHooks", "load_five_bar"]

Array = NDArray[np.float64]


class FiveBarHooks(MachineHooks):
    """What the five-bar adds to the generic layers: its name, its valid region and its drawing."""

    name = "five_bar"

    def __init__(self, closure_map: FiveBarClosureMap) -> None:
        self._map = closure_map

    def limit_violations(self, q: Array, times: Array, joint_names: list[str]) -> list[Violation]:
        """The singularity rule passed by ``q`` (N, 2): the smallest alignment angle against its bound.

        The alignment angle is asin of the smallest |sin| of the rule (distal–distal, proximal–distal);
        0 where the loop cannot close at all.
        """
        angles = np.array([math.asin(min(1.0, min(singularity_margin(row, self._map.params)))) for row in q])
        return bound_violations(angles, times, math.asin(SINGULAR_SINE), math.inf, "/".join(joint_names), 1,
                                "singularity", True)

    def display(self) -> Display:
        """The tree with its visual geometry, drawn at the loop-closed configuration of θ."""
        drawn = viewer_robot(self._map.params)
        return Display(drawn.model, drawn.visual_model, self._configuration)

    def _configuration(self, q: Array) -> Array:
        try:
            self._map.check_singular(np.asarray(q, dtype=float))
        except SingularConfiguration as exc:
            raise InvalidInput(f"cannot draw the five-bar at θ = {np.asarray(q).tolist()}: {exc}") from exc
        return self._map.tree_configuration(np.asarray(q, dtype=float))

    def leaves_valid_region(self, q: Array) -> str | None:
        """The singularity rule's message if θ = ``q`` (2,) is refused, else ``None``."""
        try:
            self._map.check_singular(np.asarray(q, dtype=float))
        except SingularConfiguration as exc:
            return str(exc)
        return None


def load_five_bar(
    params: FiveBarParams | None = None,
    *,
    baumgarte: tuple[float, float] = (100.0, 20.0),
    accuracy: float = 1e-12,
    mu: float = 1e-8,
    max_iter: int = 5,
) -> ClosedLoopMachine:
    """Build the five-bar closed-loop machine (independent coordinates θ = [θ1, θ2], actuators at A1, A2).

    Args:
        params: the five-bar's numbers; the issue's reference when ``None``.
        baumgarte: (Kp [1/s²], Kd [1/s]) of the tree-level closure stabilisation, both ≥ 0.
        accuracy, mu, max_iter: proximal settings of the tree-level solve (μ > 0: the point contact
            of a planar loop is redundant out of the plane).

    Raises:
        InvalidInput: a bad ``params`` type or solver setting.
    """
    p = REFERENCE if params is None else params
    if not isinstance(p, FiveBarParams):
        raise InvalidInput(f"params must be a FiveBarParams, got {type(p).__name__}")
    settings = solver_settings(baumgarte, accuracy, mu, max_iter)
    model = build_tree(p)
    closure_map = FiveBarClosureMap(model, p)
    actuated = closure_map.independent  # θ1, θ2 are the motors' joints
    tree = build_constrained_tree(
        model, (CLOSURE,), actuated, **settings._asdict(),
        probe=closure_map.tree_configuration(np.radians([120.0, 60.0])), name="five-bar",
    )
    return ClosedLoopMachine(tree, closure_map, actuated, name="five_bar", hooks=FiveBarHooks(closure_map), params=p,
                             tool_frame=TIP_FRAMES[0])

