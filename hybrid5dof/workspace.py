"""Workspace of the tool point: joint-space sampling, bounds, voxel volume, membership, slices.

Two routes produce the tool-point cloud from joint samples within the limits:

* ``"closed_form"`` (the hybrid robot): p = [−L1 sin φ2, −φ1 − L1 cos φ2, −φ3 − L0] (SPEC §4)
  depends on φ1, φ2, φ3 only, because the φ4 and φ5 axes meet at the tool point. On a grid
  the φ4 × φ5 sub-grid is therefore skipped: the report's 100×30×25×10×10 = 7.5 M-sample grid
  becomes 75 000 distinct points (each standing for 100 samples) and runs in milliseconds.
* ``"pinocchio"`` (any :class:`~hybrid5dof.Robot`): forward kinematics of every sample, in chunks.

Unlimited joints (±inf limits, the hybrid robot's φ4, φ5) are sampled over (−π, π].
The plot (the report's Fig. 7) is :func:`hybrid5dof.workspace_plot.plot_workspace`.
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
from .machines.hybrid5dof._resolve import resolve_params
from .machines.hybrid5dof.kinematics import inverse_position
from .machines.hybrid5dof.kinematics.forward import tool_point
from .machines.hybrid5dof.params import REFERENCE, Params
from .machines.hybrid5dof.serial import load
from .robot import Robot

__all__ = [
    "METHODS",
    "REPORT_GRID",
    "VOXEL_BYTES_PER_POINT",
    "WorkspaceCloud",
    "contains",
    "cross_section",
    "exact_volume",
    "grid_axes",
    "joint_samples",
    "sample_workspace",
    "volume",
    "voxel_count",
]

Array = NDArray[np.float64]

#: The report's joint grid (φ1, φ2, φ3, φ4, φ5): 7.5 M samples.
REPORT_GRID = (100, 30, 25, 10, 10)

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


def _closed_form_points(q: Array, params: Params) -> Array:
    return np.column_stack(tool_point(q[:, 0], q[:, 1], q[:, 2], params))


def _pinocchio_points(robot: Robot, q: Array) -> Array:
    model, data, frame = robot.model, robot.data, robot.tool_frame_id
    out = np.empty((q.shape[0], 3))
    for i, qi in enumerate(q):
        pin.forwardKinematics(model, data, qi)
        out[i] = pin.updateFramePlacement(model, data, frame).translation
    return out


def sample_workspace(
    robot: Robot | Params | None = None,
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
        robot: a :class:`~hybrid5dof.Robot`, or a hybrid :class:`~hybrid5dof.Params` (closed form
            only), or ``None`` for the reference hybrid robot.
        samples: number of uniform random samples (exclusive with ``grid``).
        grid: values per joint, e.g. :data:`REPORT_GRID` (exclusive with ``samples``).
        seed: random seed for ``samples``.
        method: ``"auto"`` (closed form for the hybrid robot, else Pinocchio), ``"closed_form"``
            or ``"pinocchio"``.
        lower, upper: joint limits overriding the robot's, shape (nq,) (SI).
        chunk: samples per chunk (memory and progress granularity).
        progress: show a tqdm progress bar.

    Returns:
        The :class:`WorkspaceCloud`. With the closed form on a grid, only the (φ1, φ2, φ3)
        sub-grid is evaluated: ``points`` is shorter than ``n_samples``.

    Raises:
        InvalidInput: both or neither of ``samples``/``grid``, bad counts, bad limits, unknown method.
        ModelError: ``"closed_form"`` for a non-hybrid robot; a model with nq ≠ nv.
    """
    if method not in METHODS:
        raise InvalidInput(f"method must be one of {list(METHODS)}, got {method!r}")
    if (samples is None) == (grid is None):
        raise InvalidInput("give exactly one of samples=N (random) or grid=(n1, ..., n_nq)")
    chunk = positive_int(chunk, "chunk")
    robot_obj, params = _resolve(robot)
    if method == "auto":
        method = "closed_form" if params is not None else "pinocchio"
    if method == "closed_form" and params is None:
        raise ModelError("method='closed_form' needs the hybrid robot (robot.params is None for this model)")
    if method == "pinocchio" and robot_obj is None:
        robot_obj = load(params)
    nq = 5 if robot_obj is None else robot_obj.nq
    if robot_obj is not None and robot_obj.nq != robot_obj.nv:
        raise ModelError(
            f"joint-space sampling needs nq == nv (no continuous or free joints), got nq={nq}, nv={robot_obj.nv}"
        )
    default_lo = params.lower if params is not None else robot_obj.q_lower  # type: ignore[union-attr]
    default_hi = params.upper if params is not None else robot_obj.q_upper  # type: ignore[union-attr]
    lo_raw = default_lo if lower is None else limits_arg(lower, nq, "lower")
    hi_raw = default_hi if upper is None else limits_arg(upper, nq, "upper")
    lo, hi = finite_limits(lo_raw, hi_raw, nq)

    if grid is not None:
        axes = grid_axes(lo_raw, hi_raw, grid)
        n_samples = math.prod(len(a) for a in axes)
        if method == "closed_form":
            mesh = np.meshgrid(*axes[:3], indexing="ij")
            q3 = np.column_stack([m.reshape(-1) for m in mesh])
            points = _closed_form_points(q3, params)  # type: ignore[arg-type]
            return WorkspaceCloud(points, n_samples, method, lo, hi)
        shape = tuple(len(a) for a in axes)
        check_memory(n_samples * _POINT_BYTES, f"sample_workspace: a grid of {n_samples:,} samples",
                     "use a coarser grid")
        out = np.empty((n_samples, 3))
        for start, stop in _chunks(n_samples, chunk, progress, "workspace grid"):
            index = np.unravel_index(np.arange(start, stop), shape)
            q = np.column_stack([axes[j][index[j]] for j in range(nq)])
            out[start:stop] = _pinocchio_points(robot_obj, q)  # type: ignore[arg-type]
        return WorkspaceCloud(out, n_samples, method, lo, hi)

    count = positive_int(samples, "samples")
    check_memory(count * _POINT_BYTES, f"sample_workspace: {count:,} samples", "use fewer samples")
    rng = np.random.default_rng(seed)
    out = np.empty((count, 3))
    for start, stop in _chunks(count, chunk, progress, "workspace samples"):
        q = lo + (hi - lo) * rng.random((stop - start, nq))
        if method == "closed_form":
            out[start:stop] = _closed_form_points(q, params)  # type: ignore[arg-type]
        else:
            out[start:stop] = _pinocchio_points(robot_obj, q)  # type: ignore[arg-type]
    return WorkspaceCloud(out, count, method, lo, hi)


def _resolve(robot: Robot | Params | None) -> tuple[Robot | None, Params | None]:
    if robot is None:
        return None, REFERENCE
    if isinstance(robot, Params):
        return None, robot
    if isinstance(robot, Robot):
        return robot, robot.params
    raise InvalidInput(f"robot must be a hybrid5dof.Robot, a hybrid5dof.Params or None, got {type(robot).__name__}")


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


def exact_volume(params: Params | None = None) -> float:
    """Exact tool-point workspace volume of the hybrid robot [m³].

    In the (x, y) plane the tool point runs on an arc of radius L1 about (0, −φ1); the arc is a
    graph over x ∈ [−L1 sin φ2max, −L1 sin φ2min], and φ1 translates it along y, so the swept
    area is that x-width × (φ1 range); φ3 extrudes it along z:
    ``V = L1 (sin φ2max − sin φ2min) · Δφ1 · Δφ3``.
    """
    p = resolve_params(params)
    lo, hi = p.lower, p.upper
    return float(p.L1 * (math.sin(hi[1]) - math.sin(lo[1])) * (hi[0] - lo[0]) * (hi[2] - lo[2]))


def contains(points: Any, params: Params | None = None, *, tol: float = 1e-9) -> Any:
    """Whether the hybrid robot's tool point can reach ``points`` within the joint limits (exact IK).

    The tool point fixes φ1, φ2, φ3 (φ4, φ5 only turn the tool), so membership is decided by
    :func:`hybrid5dof.kinematics.inverse_position` and the φ1..φ3 limits widened by ``tol``
    (absorbs rounding of points computed on the boundary).

    Args:
        points: points in the base frame [m], shape (3,) or (N, 3).
        params: parameter set (reference when ``None``).
        tol: slack on the joint limits [m or rad], ≥ 0.

    Returns:
        A bool, or a bool array of shape (N,).
    """
    p = resolve_params(params)
    slack = as_finite_float(tol, "tol")
    if slack < 0.0:
        raise InvalidInput(f"tol must be ≥ 0, got {tol!r}")
    pts, batched = as_batch(points, 3, "points")
    q, solvable = inverse_position(pts, 0.0, 0.0, p, within_limits=False)
    with np.errstate(invalid="ignore"):
        inside = np.all((q[:, :3] >= p.lower[:3] - slack) & (q[:, :3] <= p.upper[:3] + slack), axis=1)
    result = np.asarray(solvable) & inside
    return result if batched else bool(result[0])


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
