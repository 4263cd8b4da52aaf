"""The five-bar's independent coordinates θ = [θ1, θ2]: closed-form loop closure and singularity rule.

With B_i = A_i + l_p (cos θi, 0, sin θi), P is where the circles of radius l_d about B1 and B2 meet,
on the side above the line B1B2 (the assembly mode): with d = B2 − B1,

    P = (B1 + B2)/2 + √(l_d² − |d|²/4) · n,    n = d rotated +90° (from +x towards +z) / |d|.

The tree's passive angles are β_i = angle(P − B_i) − θ_i. ``G`` and ``Ġ θ̇`` come from the generic
:class:`~hybrid5dof.constrained.closure_map.JacobianClosureMap` (exact closure Jacobian and drift).

**Singularity rule** (:data:`SINGULAR_SINE`): refused when the distal links are aligned
(|sin ∠B1PB2| below the bound: P cannot move along the common line, G blows up; also |d| ≥ 2 l_d,
where no closed configuration exists) or a proximal link is aligned with its distal link
(|sin β_i| below the bound: P loses a direction of motion).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from ...constrained import JacobianClosureMap, LoopClosure
from ...errors import SingularConfiguration
from .description import TIP_FRAMES
from .params import JOINT_NAMES, FiveBarParams

__all__ = ["CLOSURE", "SINGULAR_SINE", "FiveBarClosureMap", "singularity_margin"]

Array = NDArray[np.float64]

#: The loop closure at P: the passive revolute of a planar loop is a point contact.
CLOSURE = LoopClosure("P", TIP_FRAMES[0], TIP_FRAMES[1], "point")
#: Configurations whose distal-distal or proximal-distal |sin(angle)| is below this are refused.
SINGULAR_SINE = 1e-3


def _wrap(angle: float) -> float:
    return math.atan2(math.sin(angle), math.cos(angle))


def _points(q: Array, p: FiveBarParams) -> tuple[tuple[float, float], tuple[float, float], float]:
    """(B1, B2) as (x, z) pairs and |B1B2| [m]."""
    a, lp = p.base_half_width, p.proximal_length
    b1 = (-a + lp * math.cos(q[0]), lp * math.sin(q[0]))
    b2 = (a + lp * math.cos(q[1]), lp * math.sin(q[1]))
    return b1, b2, math.hypot(b2[0] - b1[0], b2[1] - b1[1])


def singularity_margin(q: Array, p: FiveBarParams) -> tuple[float, float, float]:
    """``(|sin ∠B1PB2|, |sin β1|, |sin β2|)`` at θ = ``q`` (2,); the first is 0 where no P exists."""
    _, _, distance = _points(q, p)
    ld = p.distal_length
    if not 0.0 < distance < 2.0 * ld:
        return 0.0, 0.0, 0.0
    h = math.sqrt(ld * ld - 0.25 * distance * distance)
    sin_p = distance * h / (ld * ld)  # 2 sin(α/2) cos(α/2), α the angle at P
    beta = FiveBarClosureMap.passive_angles(q, p)
    return sin_p, abs(math.sin(beta[0])), abs(math.sin(beta[1]))


class FiveBarClosureMap(JacobianClosureMap):
    """θ → tree state of the five-bar (closed-form configuration, generic G and Ġθ̇).

    Args:
        model: the five-bar tree (:func:`~hybrid5dof.machines.five_bar.description.build_tree`).
        params: its parameter set.
    """

    def __init__(self, model: pin.Model, params: FiveBarParams) -> None:
        super().__init__(model, (CLOSURE,), JOINT_NAMES)
        self.params = params
        self._beta = [model.joints[model.getJointId(f"beta{leg}")].idx_q for leg in (1, 2)]

    @staticmethod
    def tip(q: Array, p: FiveBarParams) -> tuple[float, float]:
        """P = (x, z) [m] at θ = ``q`` (2,) (assembly mode: above B1B2). Unchecked."""
        b1, b2, distance = _points(q, p)
        h = math.sqrt(max(p.distal_length**2 - 0.25 * distance * distance, 0.0))
        dx, dz = (b2[0] - b1[0]) / distance, (b2[1] - b1[1]) / distance
        return 0.5 * (b1[0] + b2[0]) - h * dz, 0.5 * (b1[1] + b2[1]) + h * dx

    @staticmethod
    def passive_angles(q: Array, p: FiveBarParams) -> tuple[float, float]:
        """(β1, β2) [rad]: each distal link's angle relative to its proximal link. Unchecked."""
        b1, b2, _ = _points(q, p)
        px, pz = FiveBarClosureMap.tip(q, p)
        return (_wrap(math.atan2(pz - b1[1], px - b1[0]) - q[0]), _wrap(math.atan2(pz - b2[1], px - b2[0]) - q[1]))

    def check_singular(self, q: Array) -> None:
        """The five-bar's singularity rule (see the module docstring).

        Raises:
            SingularConfiguration: naming θ, which alignment, its |sin| and the bound.
        """
        sin_p, sin_1, sin_2 = singularity_margin(q, self.params)
        where = f"theta = [{float(q[0])!r}, {float(q[1])!r}] rad"
        if sin_p < SINGULAR_SINE:
            _, _, distance = _points(q, self.params)
            raise SingularConfiguration(
                f"{where}: the distal links are aligned or the loop cannot close (|B1B2| = {distance:.6g} m, "
                f"closes for 0 < |B1B2| < {2 * self.params.distal_length:.6g} m; |sin angle at P| = {sin_p:.3g} "
                f"< {SINGULAR_SINE:g})"
            )
        for leg, sine in ((1, sin_1), (2, sin_2)):
            if sine < SINGULAR_SINE:
                raise SingularConfiguration(
                    f"{where}: proximal link {leg} is aligned with distal link {leg} "
                    f"(|sin beta{leg}| = {sine:.3g} < {SINGULAR_SINE:g})"
                )

    def tree_configuration(self, q: Array, max_iterations: int = 50) -> Array:
        """``[θ1, β1, θ2, β2]`` (4,) in closed form (unchecked; ``max_iterations`` unused)."""
        out = np.zeros(self.model.nq)
        out[list(self.independent)] = q
        out[self._beta] = self.passive_angles(q, self.params)
        return out
