"""Parameter-set transformations for robustness studies: :func:`mass_perturbed`."""

from __future__ import annotations

from ..._checks import as_finite_float
from ...errors import InvalidInput
from .params import Params

__all__ = ["mass_perturbed"]


def mass_perturbed(params: Params, error: float) -> Params:
    """Parameters with every link mass and inertia (and the nut blocks) scaled by ``1 + error``.

    The bodies become uniformly denser, so each stays physically consistent. Used to build a
    wrong *plant* for robustness studies (the controller keeps the nominal model).

    Args:
        params: nominal parameter set.
        error: relative mass error, > −1 (0.2 = 20 % heavier).

    Raises:
        InvalidInput: ``params`` is not a :class:`Params`; ``error`` is not finite or ≤ −1.
    """
    if not isinstance(params, Params):
        raise InvalidInput(f"params must be a hybrid5dof.Params (e.g. robot.params), got {type(params).__name__} "
                           f"{params!r:.60}")
    error = as_finite_float(error, "mass error")
    if error <= -1.0:
        raise InvalidInput(f"mass error must be > -1 (a relative change), got {error!r}")
    factor = 1.0 + error
    inertias = tuple(tuple(tuple(factor * x for x in row) for row in inertia) for inertia in params.link_inertias)
    return params.replace(
        link_masses=tuple(factor * m for m in params.link_masses),
        link_inertias=inertias,
        nut_block_mass=factor * params.nut_block_mass,
    )
