"""Modified (Craig) Denavit–Hartenberg chains: link transforms and chain products.

The chain product is an independent route to the forward kinematics of SPEC §2
(plain numpy, no Pinocchio).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from ._checks import as_batch
from .errors import ModelError
from .params import REFERENCE, Params

__all__ = ["DHLink", "chain_transforms", "hybrid_dh_table", "modified_dh_transform"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class DHLink:
    """One row of a modified-DH table: ``T = RotX(alpha)·TransX(a)·RotZ(theta)·TransZ(d)``.

    Attributes:
        alpha: twist α(i−1) [rad].
        a: link length a(i−1) [m].
        d: offset d(i) [m] (added to q for a prismatic joint).
        theta: angle θ(i) [rad] (added to q for a revolute joint).
        joint: ``"revolute"``, ``"prismatic"`` or ``"fixed"``.
        name: joint name.
    """

    alpha: float
    a: float
    d: float
    theta: float
    joint: Literal["revolute", "prismatic", "fixed"]
    name: str = ""

    def __post_init__(self) -> None:
        if self.joint not in ("revolute", "prismatic", "fixed"):
            raise ModelError(f"DH joint type must be 'revolute', 'prismatic' or 'fixed', got {self.joint!r}")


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


def chain_transforms(links: list[DHLink], q: Any) -> Array:
    """Frame poses of a DH chain in frame 0: shape (n_links, 4, 4), or (N, n_links, 4, 4).

    Args:
        links: the DH rows; ``fixed`` rows take no joint coordinate.
        q: joint coordinates of the moving rows, shape (n,) or (N, n).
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
        current = current @ modified_dh_transform(link.alpha, link.a, theta, d)
        poses[:, k] = current
    return poses if batched else poses[0]


def hybrid_dh_table(params: Params | None = None) -> list[DHLink]:
    """SPEC §2's modified-DH table of the hybrid robot (frames 1..5 and the fixed tool frame 6)."""
    p = REFERENCE if params is None else params
    quarter = np.pi / 4
    return [
        DHLink(np.pi / 2, 0.0, 0.0, 0.0, "prismatic", "phi1"),
        DHLink(np.pi / 2, 0.0, 0.0, 0.0, "revolute", "phi2"),
        DHLink(0.0, 0.0, p.L0, np.pi / 2, "prismatic", "phi3"),
        DHLink(0.0, p.L1, 0.0, 0.0, "revolute", "phi4"),
        DHLink(quarter, 0.0, 0.0, 0.0, "revolute", "phi5"),
        DHLink(-quarter, 0.0, 0.0, 0.0, "fixed", "tool"),
    ]
