"""Denavit–Hartenberg tables: rows, link transforms and chain products (plain numpy).

The chain product is an independent route to the forward kinematics of SPEC §2
(no Pinocchio). Both conventions are supported:

* ``"modified"`` (Craig): ``T(i−1,i) = RotX(α(i−1))·TransX(a(i−1))·RotZ(θi)·TransZ(di)``;
* ``"standard"``: ``T(i−1,i) = RotZ(θi)·TransZ(di)·TransX(ai)·RotX(αi)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from .._checks import as_batch
from ..errors import ModelError

__all__ = [
    "CONVENTIONS",
    "DHLink",
    "chain_transforms",
    "dh_transform",
    "modified_dh_transform",
    "standard_dh_transform",
]

#: The DH conventions understood by this package.
CONVENTIONS = ("modified", "standard")

Array = NDArray[np.float64]
JointType = Literal["revolute", "prismatic", "fixed"]


@dataclass(frozen=True)
class DHLink:
    """One row of a DH table, with the joint's limits and the link's inertial.

    Attributes:
        alpha: twist [rad] (α(i−1) in the modified convention, αi in the standard one).
        a: link length [m] (a(i−1) modified, ai standard).
        d: offset di [m] (added to q for a prismatic joint).
        theta: angle θi [rad] (added to q for a revolute joint).
        joint: ``"revolute"``, ``"prismatic"`` or ``"fixed"``.
        name: joint name (``"joint<i>"`` when empty, for builders).
        lower: lower joint limit [m or rad]; ``-inf`` for none.
        upper: upper joint limit [m or rad]; ``+inf`` for none.
        mass: link mass [kg].
        com: centre of mass in the link's DH frame i [m], 3 values.
        inertia: rotational inertia about the COM, frame-i axes [kg·m²], 3×3 (zeros when ``None``).
    """

    alpha: float
    a: float
    d: float
    theta: float
    joint: JointType
    name: str = ""
    lower: float = -np.inf
    upper: float = np.inf
    mass: float = 0.0
    com: tuple[float, float, float] = (0.0, 0.0, 0.0)
    inertia: tuple[tuple[float, float, float], ...] | None = None

    def __post_init__(self) -> None:
        if self.joint not in ("revolute", "prismatic", "fixed"):
            raise ModelError(f"DH joint type must be 'revolute', 'prismatic' or 'fixed', got {self.joint!r}")
        for field_name in ("alpha", "a", "d", "theta", "mass"):
            value = getattr(self, field_name)
            if not isinstance(value, (int, float, np.floating)) or not np.isfinite(value):
                raise ModelError(f"DH row {self.name!r}: {field_name} must be a finite number, got {value!r}")
        if not isinstance(self.name, str):
            raise ModelError(f"DH row name must be a string, got {self.name!r}")
        if not self.lower < self.upper:
            raise ModelError(f"DH row {self.name!r}: lower limit {self.lower!r} must be < upper limit {self.upper!r}")

    @property
    def inertia_matrix(self) -> NDArray[np.float64]:
        """The rotational inertia about the COM as a 3×3 array [kg·m²]."""
        return np.zeros((3, 3)) if self.inertia is None else np.array(self.inertia, dtype=float)


def modified_dh_transform(alpha: Any, a: Any, theta: Any, d: Any) -> Array:
    """``RotX(α)·TransX(a)·RotZ(θ)·TransZ(d)``, broadcasting over θ and d; shape (..., 4, 4)."""
    alpha, a, theta, d = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (alpha, a, theta, d)))
    ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
    T = np.zeros(theta.shape + (4, 4))
    T[..., 0, 0], T[..., 0, 1], T[..., 0, 3] = ct, -st, a
    T[..., 1, 0], T[..., 1, 1], T[..., 1, 2], T[..., 1, 3] = st * ca, ct * ca, -sa, -sa * d
    T[..., 2, 0], T[..., 2, 1], T[..., 2, 2], T[..., 2, 3] = st * sa, ct * sa, ca, ca * d
    T[..., 3, 3] = 1.0
    return T


def standard_dh_transform(alpha: Any, a: Any, theta: Any, d: Any) -> Array:
    """``RotZ(θ)·TransZ(d)·TransX(a)·RotX(α)``, broadcasting over θ and d; shape (..., 4, 4)."""
    alpha, a, theta, d = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (alpha, a, theta, d)))
    ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
    T = np.zeros(theta.shape + (4, 4))
    T[..., 0, 0], T[..., 0, 1], T[..., 0, 2], T[..., 0, 3] = ct, -st * ca, st * sa, a * ct
    T[..., 1, 0], T[..., 1, 1], T[..., 1, 2], T[..., 1, 3] = st, ct * ca, -ct * sa, a * st
    T[..., 2, 1], T[..., 2, 2], T[..., 2, 3] = sa, ca, d
    T[..., 3, 3] = 1.0
    return T


def dh_transform(convention: str, alpha: Any, a: Any, theta: Any, d: Any) -> Array:
    """The link transform of ``convention`` (``"modified"`` or ``"standard"``)."""
    if convention == "modified":
        return modified_dh_transform(alpha, a, theta, d)
    if convention == "standard":
        return standard_dh_transform(alpha, a, theta, d)
    raise ModelError(f"DH convention must be one of {CONVENTIONS}, got {convention!r}")


def chain_transforms(links: list[DHLink], q: Any, convention: str = "modified") -> Array:
    """Frame poses of a DH chain in frame 0: shape (n_links, 4, 4), or (N, n_links, 4, 4).

    Args:
        links: the DH rows; ``fixed`` rows take no joint coordinate.
        q: joint coordinates of the moving rows, shape (n,) or (N, n).
        convention: ``"modified"`` (Craig) or ``"standard"``.
    """
    n_joints = sum(link.joint != "fixed" for link in links)
    qs, batched = as_batch(q, n_joints, "q")
    poses = np.empty((qs.shape[0], len(links), 4, 4))
    current = np.broadcast_to(np.eye(4), (qs.shape[0], 4, 4))
    column = 0
    for k, link in enumerate(links):
        theta = np.full(qs.shape[0], link.theta)
        d = np.full(qs.shape[0], link.d)
        if link.joint == "revolute":
            theta = theta + qs[:, column]
            column += 1
        elif link.joint == "prismatic":
            d = d + qs[:, column]
            column += 1
        current = current @ dh_transform(convention, link.alpha, link.a, theta, d)
        poses[:, k] = current
    return poses if batched else poses[0]
