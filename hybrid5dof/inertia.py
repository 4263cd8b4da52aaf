"""Physical consistency of rigid-body inertials (Pinocchio never checks them).

A body is consistent when its mass is ≥ 0, its rotational inertia about the COM is symmetric,
positive semi-definite and satisfies the triangle inequality, and its 4×4 pseudo-inertia is
positive semi-definite (Wensing et al., 2017).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from .errors import InvalidParameters

__all__ = ["check_inertia", "check_model_inertias", "massless_joints", "pseudo_inertia"]


def pseudo_inertia(mass: float, com: NDArray[np.float64], inertia_com: NDArray[np.float64]) -> NDArray[np.float64]:
    """4×4 pseudo-inertia ``[[Σ, h], [hᵀ, m]]`` of a body about its frame origin.

    Args:
        mass: body mass [kg].
        com: centre of mass in the body frame, shape (3,) [m].
        inertia_com: rotational inertia about the COM, body axes, shape (3, 3) [kg·m²].

    Returns:
        The pseudo-inertia, shape (4, 4); it is positive semi-definite exactly when
        the body is physically consistent (Wensing et al., 2017).
    """
    com = np.asarray(com, dtype=float)
    inertia_origin = np.asarray(inertia_com, dtype=float) + mass * (com @ com * np.eye(3) - np.outer(com, com))
    sigma = 0.5 * np.trace(inertia_origin) * np.eye(3) - inertia_origin
    top = np.hstack([sigma, mass * com[:, None]])
    bottom = np.append(mass * com, mass)
    return np.vstack([top, bottom])


def check_inertia(name: str, mass: float, com: Any, inertia_com: Any, *, allow_massless: bool = True) -> None:
    """Raise :class:`InvalidParameters` unless the body is physically consistent.

    Checks: finite numbers, mass ≥ 0 (> 0 unless ``allow_massless``), a massless body
    carries no inertia, the tensor is symmetric, positive semi-definite, satisfies the
    triangle inequality, and the 4×4 pseudo-inertia is positive semi-definite.
    """
    try:
        mass = float(mass)
        com_a = np.asarray(com, dtype=float)
        inertia = np.asarray(inertia_com, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidParameters(
            f"{name}: mass, COM and inertia must be numeric, got mass={mass!r}, com={com!r}, inertia={inertia_com!r}"
        ) from exc
    if com_a.shape != (3,) or inertia.shape != (3, 3):
        raise InvalidParameters(
            f"{name}: COM must be shape (3,) and inertia (3, 3), got {com_a.shape}, {inertia.shape}"
        )
    if not (math.isfinite(mass) and np.all(np.isfinite(com_a)) and np.all(np.isfinite(inertia))):
        raise InvalidParameters(f"{name}: mass, COM and inertia must be finite (mass={mass!r})")
    if mass < 0.0 or (mass == 0.0 and not allow_massless):
        need = "≥ 0" if allow_massless else "> 0"
        raise InvalidParameters(f"{name}: mass must be {need} kg, got {mass!r}")
    scale = max(1.0, float(np.max(np.abs(inertia))))
    tol = 1e-9 * scale
    if not np.allclose(inertia, inertia.T, rtol=0.0, atol=tol):
        raise InvalidParameters(f"{name}: inertia tensor is not symmetric: {inertia.tolist()}")
    if mass == 0.0:
        if np.any(np.abs(inertia) > tol):
            raise InvalidParameters(f"{name}: a massless body cannot have rotational inertia {inertia.tolist()}")
        return
    principal = np.linalg.eigvalsh(0.5 * (inertia + inertia.T))
    if principal[0] < -tol:
        raise InvalidParameters(
            f"{name}: inertia tensor is not positive semi-definite (principal moments {principal.tolist()} kg·m²)"
        )
    a, b, c = principal
    slack = 1e-9 * max(float(np.max(principal)), 1e-300)
    if a + b < c - slack:
        raise InvalidParameters(
            f"{name}: principal moments {principal.tolist()} kg·m² violate the triangle inequality "
            f"(I1 + I2 ≥ I3 required, {a + b:.6g} < {c:.6g})"
        )
    eig = np.linalg.eigvalsh(pseudo_inertia(mass, com_a, inertia))
    if eig[0] < -1e-9 * max(float(eig[-1]), 1.0):
        raise InvalidParameters(f"{name}: pseudo-inertia is not positive semi-definite (eigenvalues {eig.tolist()})")


def check_model_inertias(model: pin.Model) -> None:
    """Raise :class:`InvalidParameters` naming the joint if a body's inertia is not physical.

    Pinocchio never validates inertias; a negative mass or an indefinite tensor gives an
    indefinite mass matrix and garbage accelerations, a NaN mass NaN everywhere.
    """
    for joint_id in range(1, model.njoints):
        inertia = model.inertias[joint_id]
        name = f"body of joint {model.names[joint_id]!r}"
        check_inertia(name, float(inertia.mass), np.array(inertia.lever), np.array(inertia.inertia))


def massless_joints(model: pin.Model) -> list[tuple[str, list[str]]]:
    """The moving joints that carry no mass and no rotor inertia, each with the links it moves.

    Such a joint makes the mass matrix singular: forward dynamics is undefined (Pinocchio's ABA then
    returns NaN/inf). Legitimate in a kinematics-only model, or for the loop-closing sliders of a
    closed-loop machine whose motion the constraints fix.

    Returns:
        ``[(joint name, [link names]), ...]``, empty when every moving joint carries mass.
    """
    found = []
    for joint in range(1, model.njoints):
        nv, idx_v = model.joints[joint].nv, model.joints[joint].idx_v
        if nv == 0 or np.any(np.asarray(model.armature)[idx_v:idx_v + nv] > 0.0):
            continue
        subtree = list(model.subtrees[joint])
        if sum(model.inertias[j].mass for j in subtree) > 0.0:
            continue
        links = sorted({f.name for f in model.frames if f.parentJoint in subtree and f.type == pin.FrameType.BODY})
        found.append((str(model.names[joint]), links))
    return found
