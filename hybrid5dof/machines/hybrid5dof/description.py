"""The machine description: xacro rendered from :class:`~hybrid5dof.params.Params`.

``robot/hybrid5dof.urdf.xacro`` takes every physical number as a xacro argument;
:func:`render_urdf` builds those arguments from a parameter set, so the Python
parameters stay the only source of truth. ``robot/hybrid5dof.urdf`` is the committed
render of the reference set (regenerate it with ``python -m hybrid5dof.description``).
"""

from __future__ import annotations

import functools
import math
from pathlib import Path

import numpy as np

from ..._resources import robot_description_dir
from ...dh.urdf_export import UNLIMITED_URDF_BOUND
from ...errors import ModelError
from ._resolve import resolve_params
from .params import REFERENCE, Params

__all__ = [
    "DESCRIPTION_DIR",
    "UNLIMITED_URDF_BOUND",
    "URDF_PATH",
    "XACRO_PATH",
    "render_urdf",
    "write_reference_urdf",
    "xacro_arguments",
]


DESCRIPTION_DIR = robot_description_dir("hybrid5dof.urdf.xacro")
XACRO_PATH = DESCRIPTION_DIR / "hybrid5dof.urdf.xacro"
URDF_PATH = DESCRIPTION_DIR / "hybrid5dof.urdf"



def _num(value: float) -> str:
    return repr(float(value))


def _inertial_rows(params: Params) -> str:
    bodies: list[tuple[str, float, np.ndarray, np.ndarray]] = []
    for index, name in enumerate(("carriage", "turntable", "ram", "wrist_4", "wrist_5"), start=1):
        mass, com, inertia = params.link(index)
        bodies.append((name, mass, com, inertia))
    for side in (1, 2):
        bodies.append((f"nut_{side}", params.nut_mass, np.zeros(3), params.nut_inertia))
        bodies.append((f"block_{side}", params.block_mass, np.zeros(3), params.block_inertia))
    rows = []
    for name, mass, com, inertia in bodies:
        values = [mass, *com, inertia[0, 0], inertia[0, 1], inertia[0, 2], inertia[1, 1], inertia[1, 2], inertia[2, 2]]
        rows.append(" ".join([name, *(_num(v) for v in values)]))
    return ";".join(rows)


def xacro_arguments(params: Params | None = None) -> dict[str, str]:
    """The xacro arguments (all strings) that render ``params`` into a URDF."""
    p = resolve_params(params)
    lower = [v if math.isfinite(v) else -UNLIMITED_URDF_BOUND for v in p.q_lower]
    upper = [v if math.isfinite(v) else UNLIMITED_URDF_BOUND for v in p.q_upper]
    phi2_max = max(abs(p.q_lower[1]), abs(p.q_upper[1]))
    return {
        "L0": _num(p.L0),
        "L1": _num(p.L1),
        "L3": _num(p.L3),
        "q_lower": " ".join(_num(v) for v in lower),
        "q_upper": " ".join(_num(v) for v in upper),
        "screw_min": _num(p.screw_stroke[0]),
        "screw_max": _num(p.screw_stroke[1]),
        # the slide reaches L3 / (2 cos φ2) at the φ2 limit; leave margin for the solver
        "slide_max": _num(p.L3 / (2.0 * math.cos(phi2_max)) + 0.1),
        "block_limit": _num(math.pi / 2),
        "effort": " ".join(_num(v) for v in p.effort_limits),
        "velocity": " ".join(_num(v) for v in p.velocity_limits),
        "block_size": " ".join(_num(v) for v in p.block_size),
        "inertials": _inertial_rows(p),
    }


def render_urdf(params: Params | None = None) -> str:
    """Render the xacro for ``params`` (reference set by default) into a URDF string.

    Renders are cached per parameter set (``Params`` is frozen and hashable): the serial
    model, the closed-loop model and the viewer of one set share one ~25 ms render.
    """
    return _render(resolve_params(params))


@functools.lru_cache(maxsize=16)
def _render(params: Params) -> str:
    from xacrodoc import XacroDoc  # heavy import, only needed when rendering

    try:
        doc = XacroDoc.from_file(str(XACRO_PATH), subargs=xacro_arguments(params))
        return str(doc.to_urdf_string())
    except Exception as exc:  # xacro raises bare Exceptions with the reason in the text
        raise ModelError(f"rendering {XACRO_PATH.name} failed: {exc}") from exc


def write_reference_urdf(path: Path | None = None) -> Path:
    """Write the reference render to ``path`` (the committed URDF by default)."""
    target = URDF_PATH if path is None else Path(path)
    target.write_text(render_urdf(REFERENCE))
    return target


if __name__ == "__main__":
    print(f"wrote {write_reference_urdf()}")
