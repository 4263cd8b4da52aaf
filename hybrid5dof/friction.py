"""Joint friction of a serial model: :class:`JointFriction`, viscous + smooth Coulomb.

Friction model (per joint, applied in both directions so that
``forward_dynamics(q, v, inverse_dynamics(q, v, a)) == a``)::

    τ_f(v) = b ⊙ v + F_c ⊙ tanh(v / v_s)

``b`` viscous coefficients [N·s/m or N·m·s/rad], ``F_c`` Coulomb levels [N or N·m],
``v_s`` the Coulomb velocity scale [m/s or rad/s]. The smooth ``tanh`` sign keeps
forward dynamics a smooth ODE right-hand side (exact ``sign`` makes it discontinuous
at v = 0 and needs an event-driven stick–slip integrator). Below ``|v| ≈ v_s`` the
Coulomb part behaves like a steep viscous term of slope ``F_c / v_s``: an explicit
integrator needs ``dt ≲ 2 v_s m_eff / F_c`` there (``m_eff`` the effective joint
inertia), so raise ``v_s`` for coarse steps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._checks import as_vector
from .errors import InvalidParameters

__all__ = ["DEFAULT_COULOMB_VELOCITY_SCALE", "JointFriction"]

Array = NDArray[np.float64]

#: Default Coulomb velocity scale v_s of the tanh sign [m/s or rad/s].
DEFAULT_COULOMB_VELOCITY_SCALE = 1e-2


def _nonnegative_vector(value: Any, size: int, name: str) -> Array:
    array = as_vector(value, size, name)
    if np.any(array < 0.0):
        raise InvalidParameters(f"{name} entries must be ≥ 0, got {array.tolist()}")
    return array


@dataclass(frozen=True)
class JointFriction:
    """Viscous + smooth-Coulomb joint friction, ``τ_f = b ⊙ v + F_c ⊙ tanh(v / v_s)``.

    Attributes:
        viscous: viscous coefficients ``b``, shape (nv,) [N·s/m or N·m·s/rad], ≥ 0.
        coulomb: Coulomb levels ``F_c``, shape (nv,) [N or N·m], ≥ 0.
        velocity_scale: ``v_s`` of the smooth sign [m/s or rad/s], > 0.
    """

    viscous: Array
    coulomb: Array
    velocity_scale: float = DEFAULT_COULOMB_VELOCITY_SCALE
    is_zero: bool = field(init=False)

    def __post_init__(self) -> None:
        nv = np.asarray(self.viscous).size
        object.__setattr__(self, "viscous", _nonnegative_vector(self.viscous, nv, "viscous friction"))
        object.__setattr__(self, "coulomb", _nonnegative_vector(self.coulomb, nv, "Coulomb friction"))
        scale = self.velocity_scale
        if not (isinstance(scale, (int, float)) and math.isfinite(scale) and scale > 0.0):
            raise InvalidParameters(f"Coulomb velocity scale must be a finite number > 0, got {scale!r}")
        object.__setattr__(self, "is_zero", not (np.any(self.viscous) or np.any(self.coulomb)))

    @classmethod
    def zero(cls, nv: int) -> JointFriction:
        """No friction on ``nv`` joints."""
        return cls(np.zeros(nv), np.zeros(nv))

    @classmethod
    def from_params(cls, params: Any, velocity_scale: float = DEFAULT_COULOMB_VELOCITY_SCALE) -> JointFriction:
        """Friction from any parameter set with ``viscous_friction`` and ``coulomb_friction`` sequences (nv,)."""
        return cls(np.array(params.viscous_friction, float), np.array(params.coulomb_friction, float), velocity_scale)

    @property
    def nv(self) -> int:
        """Number of joints."""
        return int(self.viscous.size)

    def torque(self, v: Array) -> Array:
        """Friction efforts at joint velocities ``v``, shape (nv,) or (N, nv); opposes motion."""
        return self.viscous * v + self.coulomb * np.tanh(v / self.velocity_scale)
