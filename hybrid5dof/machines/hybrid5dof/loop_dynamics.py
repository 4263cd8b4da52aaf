"""The hybrid machine's closed-loop data for the generic core: tree, two 6D closures, actuated joints.

The generic pieces (Pinocchio's constrained solve, the massless-body regularisation and its
fixed-point refinement) are :mod:`hybrid5dof.constrained`; this module states what is this
machine's: the tree of :func:`~hybrid5dof.machines.hybrid5dof.serial.build_full_model` (11 joints,
order :data:`~.loop_kinematics.TREE_JOINTS`), its rotor inertias, the two CONTACT_6D closures between
the marker frames ``loop_i_nut_side`` and ``loop_i_rod_side``, and its actuated joints.

λ (12,) = [force (3), moment (3)] of leg 1 then leg 2, in the LOCAL frame of the nut-side marker
of each leg (N, N·m). Massless bodies: the sliders s1, s2 always (ε = 1e-6, one refinement); with
``nut_block_mass = 0`` also the nuts X1, X2 and the blocks (ε = 1e-3 under the screw forces, three
refinements); see :mod:`hybrid5dof.constrained.regularisation`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from ...constrained import ConstrainedTree, LoopClosure, build_constrained_tree
from ...constrained.regularisation import (
    ACTUATED_MASSLESS_REGULARISATION,
    MASSLESS_REGULARISATION,
    default_refinements,
    massless_joints,
)
from ...constrained.regularisation import regularisation as generic_regularisation
from ...errors import ModelError, SingularConfiguration
from .full_model import build_full_model
from .loop_kinematics import ACTUATED_INDEX, TREE_JOINTS
from .params import Params

__all__ = [
    "ACTUATED_MASSLESS_REGULARISATION",
    "LOOP_CLOSURES",
    "LOOP_FRAMES",
    "MASSLESS_REGULARISATION",
    "TREE_FD_MAX_PHI2",
    "TREE_FD_MAX_PHI2_MASSLESS_LEGS",
    "TREE_FD_RELATIVE_ACCURACY",
    "ConstraintForces",
    "LoopModel",
    "build_loop_model",
    "check_tree_fd_bound",
    "constraint_jacobian",
    "default_refinements",
    "massless_joints",
    "regularisation",
    "selection_matrix",
    "tree_fd_bound",
]

Array = NDArray[np.float64]

#: (nut-side, rod-side) marker frames of each leg; they coincide when the loop is closed.
LOOP_FRAMES = (("loop_1_nut_side", "loop_1_rod_side"), ("loop_2_nut_side", "loop_2_rod_side"))
#: The two closures as data: the markers coincide in position and orientation.
LOOP_CLOSURES = tuple(LoopClosure(f"loop_{leg}", a, b, "6d") for leg, (a, b) in enumerate(LOOP_FRAMES, start=1))
#: The tree with its closures (the generic type; the name is kept for old imports).
LoopModel = ConstrainedTree
#: A loop-consistent tree configuration where the regularised M is checked.
_PROBE = np.array([0.5, -0.3, 0.21, 0.7, -0.3, 0.21, 0.6, 0.3, 0.5, 0.4, -0.2])

#: Largest |φ2| [rad] (85°) where the tree-level forward dynamics keeps its accuracy bound
#: (:data:`TREE_FD_RELATIVE_ACCURACY`) with the legs' masses; beyond it the constrained solve
#: degrades fast (measured 4e-7 at 86°, 7e-3 at 88°, ~1 at 89°).
TREE_FD_MAX_PHI2 = math.radians(85.0)
#: The same with massless legs (``nut_block_mass = 0``, ε = 1e-3 on the actuated nuts): 75°
#: (measured 5e-9 at 75°, 2e-6 at 80°, 7e-2 at 85°).
TREE_FD_MAX_PHI2_MASSLESS_LEGS = math.radians(75.0)
#: Relative accuracy of the tree-level forward dynamics inside its |φ2| bound (measured ≤ 7e-9).
TREE_FD_RELATIVE_ACCURACY = 1e-8


class ConstraintForces(NamedTuple):
    """Loop-closure wrenches of an inverse-dynamics solution.

    Attributes:
        wrenches: λ (12,) = [force (3) N, moment (3) N·m] of leg 1 then leg 2, LOCAL frame of
            the nut-side marker; ``M a + h = B·efforts + Jcᵀ λ``.
        residual: ‖Jcᵀ λ − (τ_tree − B·efforts)‖ [N, N·m]; ~0 when the motion is loop-consistent.
    """

    wrenches: Array
    residual: float


def tree_fd_bound(tree: ConstrainedTree) -> float:
    """The |φ2| bound [rad] of the tree-level forward dynamics of ``tree`` (75° with massless legs, else 85°)."""
    massless_legs = bool(tree.regularisation[TREE_JOINTS.index("X1")] or tree.regularisation[TREE_JOINTS.index("X2")])
    return TREE_FD_MAX_PHI2_MASSLESS_LEGS if massless_legs else TREE_FD_MAX_PHI2


def check_tree_fd_bound(phi2: float, bound: float) -> None:
    """Raise :class:`SingularConfiguration` naming ``phi2`` and ``bound`` [rad] if ``|phi2| > bound``."""
    if not abs(phi2) <= bound:
        raise SingularConfiguration(
            f"phi2 = {phi2!r} rad ({math.degrees(phi2):.4g}°) is beyond the accuracy bound of the tree-level "
            f"forward dynamics, |phi2| ≤ {bound:.6g} rad ({math.degrees(bound):.4g}°), "
            f"inside which its relative error is ≤ {TREE_FD_RELATIVE_ACCURACY:g} (near the 90° singularity the "
            "constrained solve degrades); forward_dynamics(q, v, efforts) in serial coordinates stays exact "
            "up to 89.9°"
        )


def selection_matrix() -> Array:
    """``B`` (11×5): ``τ_tree = B · [F1, F2, τ3, τ4, τ5]`` (passive joints get no effort)."""
    B = np.zeros((11, 5))
    for column, row in enumerate(ACTUATED_INDEX):
        B[row, column] = 1.0
    return B


def regularisation(model: pin.Model) -> Array:
    """Fictitious armature (11,) [kg or kg·m²] of the machine's tree (the generic rule, its actuators)."""
    return generic_regularisation(model, ACTUATED_INDEX)


def constraint_jacobian(loop: ConstrainedTree, q: Array) -> Array:
    """Stacked constraint Jacobian ``Jc`` (12×11) of both closures at tree configuration ``q``."""
    return loop.constraint_jacobian(q)


def build_loop_model(
    params: Params, *, kp: float, kd: float, accuracy: float, mu: float, max_iter: int, refinements: int | None
) -> ConstrainedTree:
    """Build the tree from the xacro description, set gravity and armature, add the closures.

    Rotor inertias (``params.rotor_inertia``, SPEC §3 per serial joint) go where the motors
    are: entry 0 (φ1's drive) on each screw X1, X2; entries 2..4 on φ3..φ5; entry 1 has no
    motor in the parallel pair and is not used.
    """
    model, _, _, _ = build_full_model(params)
    names = tuple(model.names)[1:]
    if names != TREE_JOINTS:
        raise ModelError(f"expected whole-machine joints {TREE_JOINTS}, got {names}")
    model.gravity.linear = np.array([0.0, 0.0, -params.gravity])
    armature = np.zeros(11)
    rotor = np.asarray(params.rotor_inertia, dtype=float)
    armature[[TREE_JOINTS.index("X1"), TREE_JOINTS.index("X2")]] = rotor[0]
    armature[8:11] = rotor[2:5]
    model.armature = armature
    return build_constrained_tree(
        model, LOOP_CLOSURES, ACTUATED_INDEX, kp=kp, kd=kd, accuracy=accuracy, mu=mu, max_iter=max_iter,
        refinements=refinements, probe=_PROBE, name="whole-machine",
    )
