"""Denavit–Hartenberg chains: tables and chain products (numpy), Pinocchio models built
from a table (RVC ``SerialLink`` style), and URDF export of such models."""

from __future__ import annotations

from .builder import build_model, build_robot
from .table import CONVENTIONS, DHLink, chain_transforms, dh_transform, modified_dh_transform, standard_dh_transform
from .urdf_export import to_urdf

__all__ = [
    "CONVENTIONS",
    "DHLink",
    "build_model",
    "build_robot",
    "chain_transforms",
    "dh_transform",
    "modified_dh_transform",
    "standard_dh_transform",
    "to_urdf",
]
