"""Workspace of the tool point, for any robot: joint-space sampling, bounds, voxel volume, slices.

Two routes produce the tool-point cloud from joint samples within the limits:

* ``"closed_form"``: the robot's machine gives its tool points in closed form
  (:meth:`hybrid5dof.machine.MachineHooks.tool_points`); when only its first
  ``tool_point_joints`` joints place the tool point (the hybrid robot: φ1, φ2, φ3, because the
  φ4 and φ5 axes meet at the tool point), a grid skips the others: the report's
  100×30×25×10×10 = 7.5 M-sample grid becomes 75 000 distinct points (each standing for 100
  samples) and runs in milliseconds.
* ``"pinocchio"`` (any :class:`~hybrid5dof.Robot`): forward kinematics of every sample, in chunks.

Unlimited joints (±inf limits, the hybrid robot's φ4, φ5) are sampled over (−π, π].
The hybrid machine's exact volume, membership test and the report's grid are in
:mod:`hybrid5dof.machines.hybrid5dof.workspace`; the plot (the report's Fig. 7) is
:func:`hybrid5dof.workspace_plot.plot_workspace`.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from tqdm.auto import tqdm

from ._checks import as_batch, as_finite_float, positive_int
from ._memory import check_memory
from .errors import InvalidInput, ModelError
from .joint_grid import finite_limits, grid_axes, joint_samples, limits_arg
from .machine import hooks_of
from .robot import Robot

__all__ = [
    "METHODS",
    "VOXEL_BYTES_PER_POINT",
    "WorkspaceCloud",
    "cross_section",
    "grid_axes",
    "joint_samples",
    "sample_workspace",
    "volume",
    "voxel_count",
]

Array = NDArray[np.float64]

#: Routes accepted by ``method=`` of :func:`sample_workspace`.
METHODS = ("auto", "closed_form", "pinocchio")

_AXES = {"x": 0, "y": 1, "z": 2}

# voxel indices stay below this in magnitude (int64 holds ±9.2e18)
_MAX_VOXEL_INDEX = 2.0**62


@dataclass(frozen=True)
class WorkspaceCloud:
    """Tool points of a joint-space sampling.

    Attributes:
        points: tool points in the base frame [m], shape (M, 3).
        n_samples: joint samples the points stand for (M, or more when the closed form
            skipped joints that do not move the tool point).
        method: ``"closed_form"`` or ``"pinocchio"``.
        lower: joint lower limits used, shape (nq,) (finite: unlimited joints as −π).
        upper: joint upper limits used, shape (nq,).
    """

    points: Array
    n_samples: int
    method: str
    lower: Array
    upper: Array

    def bounds(self) -> tuple[Array, Array]:
        """Axis-aligned bounds ``(min, max)`` of the points [m], each shape (3,)."""
        return self.points.min(axis=0), self.points.max(axis=0)


#: Bytes of one tool point (3 floats) in a :class:`WorkspaceCloud`.
_POINT_BYTES = 24
#: Working memory of :func:`voxel_count` per point [bytes]: scaled (3 floats), index (3 int64), key.
VOXEL_BYTES_PER_POINT = 56


def _chunks(total: int, chunk: int, progress: bool, desc: str) -> Iterator[tuple[int, int]]:
    with tqdm(total=total, disable=not progress, desc=desc, unit="sample", unit_scale=True) as bar:
        for start in range(0, total, chunk):
            stop = min(start + chunk, total)
            yield start, stop
            bar.update(stop - start)


def _closed_form_points(robot: Robot, q: Array) -> Array:
    points = hooks_of(robot).tool_points(q)
    assert points is not None  # sample_workspace picked the closed form because the hooks have one
    return np.asarray(points, dtype=float)


def _pinocchio_points(robot: Robot, q: Array) -> Array:
    model, data, frame = robot.model, robot.data, robot.tool_frame_id
    out = np.empty((q.shape[0], 3))
    for i, qi in enumerate(q):
        pin.forwardKinematics(model, data, qi)
        out[i] = pin.updateFramePlacement(model, data, frame).translation
    return out


def sample_workspace(
    robot: Robot,
    *,
    samples: int | None = None,
    grid: Any = None,
    seed: int | None = None,
    method: str = "auto",
    lower: Any = None,
    upper: Any = None,
    chunk: int = 200_000,
    progress: bool = False,
) -> WorkspaceCloud:
    """Tool-point cloud of a joint-space sampling (random or grid) within the limits.

    Args:
        robot: a :class:`~hybrid5dof.Robot` (for the hybrid machine by parameter set or ``None``:
            :func:`hybrid5dof.machines.hybrid5dof.workspace.sample_workspace`).
        samples: number of uniform random samples (exclusive with ``grid``).
        grid: values per joint, e.g. the hybrid's ``REPORT_GRID`` (exclusive with ``samples``).
        seed: random seed for ``samples``.
        method: ``"auto"`` (the closed form when the robot's machine has one, else Pinocchio),
            ``"closed_form"`` or ``"pinocchio"``.
        lower, upper: joint limits overriding the robot's, shape (nq,) (SI).
        chunk: samples per chunk (memory and progress granularity).
        progress: show a tqdm progress bar.

    Returns:
        The :class:`WorkspaceCloud`. With the closed form on a grid, only the sub-grid of the
        machine's ``tool_point_joints`` is evaluated: ``points`` is shorter than ``n_samples``.

    Raises:
        InvalidInput: both or neither of ``samples``/``grid``, bad counts, bad limits, unknown method.
        ModelError: ``"closed_form"`` for a robot whose machine has no closed form; a model with nq ≠ nv.
    """
    if method not in METHODS:
        raise InvalidInput(f"method must be one of {list(METHODS)}, got {method!r}")
    if (samples is None) == (grid is None):
        raise InvalidInput("give exactly one of samples=N (random) or grid=(n1, ..., n_nq)")
    chunk = positive_int(chunk, "chunk")
    if not isinstance(robot, Robot):
        raise InvalidInput(f"robot must be a hybrid5dof.Robot, got {type(robot).__name__} {robot!r:.60}")
    nq = robot.nq
    if robot.nq != robot.nv:
        raise ModelError(
            f"joint-space sampling needs nq == nv (no continuous or free joints), got nq={nq}, nv={robot.nv}"
        )
    hooks = hooks_of(robot)
    has_closed_form = hooks.tool_points(robot.neutral()[None]) is not None
    if method == "auto":
        method = "closed_form" if has_closed_form else "pinocchio"
    if method == "closed_form" and not has_closed_form:
        raise ModelError(f"method='closed_form' needs a machine with closed-form tool points; {robot.name!r} has none")
    default_lo, default_hi = robot.q_lower, robot.q_upper
    lo_raw = default_lo if lower is None else limits_arg(lower, nq, "lower")
    hi_raw = default_hi if upper is None else limits_arg(upper, nq, "upper")
    lo, hi = finite_limits(lo_raw, hi_raw, nq)

    if grid is not None:
        axes = grid_axes(lo_raw, hi_raw, grid)
        n_samples = math.prod(len(a) for a in axes)
        if method == "closed_form":
            # only the joints that place the tool point; the others stand at their first grid value
            moving = nq if hooks.tool_point_joints is None else hooks.tool_point_joints
            mesh = np.meshgrid(*axes[:moving], indexing="ij")
            rest = [np.full(mesh[0].size, axis[0]) for axis in axes[moving:]]
            points = _closed_form_points(robot, np.column_stack([m.reshape(-1) for m in mesh] + rest))
            return WorkspaceCloud(points, n_samples, method, lo, hi)
        shape = tuple(len(a) for a in axes)
        check_memory(n_samples * _POINT_BYTES, f"sample_workspace: a grid of {n_samples:,} samples",
                     "use a coarser grid")
        out = np.empty((n_samples, 3))
        for start, stop in _chunks(n_samples, chunk, progress, "workspace grid"):
            index = np.unravel_index(np.arange(start, stop), shape)
            q = np.column_stack([axes[j][index[j]] for j in range(nq)])
            out[start:stop] = _pinocchio_points(robot, q)
        return WorkspaceCloud(out, n_samples, method, lo, hi)

    count = positive_int(samples, "samples")
    check_memory(count * _POINT_BYTES, f"sample_workspace: {count:,} samples", "use fewer samples")
    rng = np.random.default_rng(seed)
    out = np.empty((count, 3))
    for start, stop in _chunks(count, chunk, progress, "workspace samples"):
        q = lo + (hi - lo) * rng.random((stop - start, nq))
        if method == "closed_form":
            out[start:stop] = _closed_form_points(robot, q)
        else:
            out[start:stop] = _pinocchio_points(robot, q)
    return WorkspaceCloud(out, count, method, lo, hi)


def _as_points(points: Any) -> Array:
    if isinstance(points, WorkspaceCloud):
        return points.points
    pts, _ = as_batch(points, 3, "points")
    return pts


def voxel_count(points: Any, voxel: float) -> int:
    """Number of cubic voxels of edge ``voxel`` [m] (grid anchored at the origin) holding a point.

    Args:
        points: a :class:`WorkspaceCloud` or points [m], shape (M, 3).
        voxel: voxel edge length [m], > 0 and large enough that every voxel index fits in int64.

    Raises:
        InvalidInput: bad points, voxel ≤ 0, NaN/inf, or a voxel so small that the indices overflow.
    """
    h = as_finite_float(voxel, "voxel")
    if h <= 0.0:
        raise InvalidInput(f"voxel must be a positive edge length in m, got {voxel!r}")
    pts = _as_points(points)
    if pts.shape[0] == 0:
        return 0
    check_memory(pts.shape[0] * VOXEL_BYTES_PER_POINT, f"voxel_count: {pts.shape[0]:,} points", "use fewer points")
    largest = float(np.max(np.abs(pts)))
    with np.errstate(over="ignore"):
        scaled = pts / h
    if not np.all(np.isfinite(scaled)) or largest / h >= _MAX_VOXEL_INDEX:
        raise InvalidInput(
            f"voxel = {h!r} m is too small for points up to {largest:.6g} m from the origin: the voxel "
            f"indices overflow; voxel must be > {largest / _MAX_VOXEL_INDEX:.3g} m"
        )
    index = np.floor(scaled).astype(np.int64)
    index -= index.min(axis=0)
    extent = [int(e) + 1 for e in index.max(axis=0)]
    cells = extent[0] * extent[1] * extent[2]  # Python int: no overflow
    if cells <= 200_000_000:  # occupancy array: linear time, ≤ 200 MB
        key = (index[:, 0] * extent[1] + index[:, 1]) * extent[2] + index[:, 2]
        occupied = np.zeros(cells, dtype=bool)
        occupied[key] = True
        return int(np.count_nonzero(occupied))
    if cells < 2**63:
        return int(np.unique((index[:, 0] * extent[1] + index[:, 1]) * extent[2] + index[:, 2]).size)
    return int(np.unique(index, axis=0).shape[0])  # a flat key would overflow int64


def volume(points: Any, voxel: float) -> float:
    """Workspace volume estimate [m³]: occupied voxels × voxel³.

    It over-estimates by about half a voxel layer over the boundary surface S (≈ S·voxel/2)
    when the sampling is dense (several samples per voxel) and under-estimates when sparse.

    Args:
        points: a :class:`WorkspaceCloud` or points [m], shape (M, 3).
        voxel: voxel edge length [m], > 0.
    """
    h = as_finite_float(voxel, "voxel")
    return voxel_count(points, h) * h**3


def cross_section(points: Any, axis: str | int, value: float, thickness: float) -> Array:
    """Points inside the slab ``|p[axis] − value| ≤ thickness/2``, shape (K, 3).

    Args:
        points: a :class:`WorkspaceCloud` or points [m], shape (M, 3).
        axis: ``"x"``, ``"y"``, ``"z"`` or 0, 1, 2.
        value: slab centre [m].
        thickness: slab thickness [m], > 0.
    """
    if isinstance(axis, str) and axis in _AXES:
        column = _AXES[axis]
    elif isinstance(axis, (int, np.integer)) and not isinstance(axis, bool) and axis in (0, 1, 2):
        column = int(axis)
    else:
        raise InvalidInput(f"axis must be one of 'x', 'y', 'z' or 0, 1, 2, got {axis!r}")
    centre = as_finite_float(value, "value")
    width = as_finite_float(thickness, "thickness")
    if width <= 0.0:
        raise InvalidInput(f"thickness must be > 0 m, got {thickness!r}")
    pts = _as_points(points)
    return pts[np.abs(pts[:, column] - centre) <= 0.5 * width]
