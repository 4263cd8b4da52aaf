"""Time-optimal retiming of a trajectory along its own path, with TOPP-RA (``toppra``) as the solver.

The path is the trajectory's own joint motion with its time as the path parameter: ``q(s)``,
``q'(s)``, ``q''(s)`` are the trajectory's ``q``, ``q̇``, ``q̈`` at ``t = s`` (exact, analytic). A
new timing ``s(t)`` keeps every configuration and gives ``q̇ = q' ṡ``, ``q̈ = q' s̈ + q'' ṡ²``.

Constraints: joint velocity and acceleration limits, plus any number of :class:`PathConstraint`
(e.g. a machine's motor currents and voltages), each linear in ``(s̈, ṡ²)`` at a path point once its
speed-dependent part (friction, back-EMF) is evaluated at a guess of ``ṡ``; :func:`retime` iterates
that guess on the previous solution. The result, :class:`RetimedTrajectory`, is a normal
:class:`~hybrid5dof.trajectory.Trajectory`: ``s̈`` is constant between grid points, so ``q``, ``q̇``
are continuous and ``q̈`` is piecewise continuous. TOPP-RA enforces the constraints at the grid
points; callers verify between them (e.g. on a dense grid) and slow down uniformly
(:func:`uniformly_slowed`) if needed.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from ._checks import as_finite_float
from .errors import InfeasibleTrajectory, InvalidInput
from .trajectory.base import JointSample, Trajectory

__all__ = ["PathConstraint", "RetimedTrajectory", "UniformlySlowed", "load_retimed", "retime", "save_retimed",
           "uniformly_slowed"]

Array = NDArray[np.float64]


class PathConstraint(Protocol):
    """Limits ``lower ≤ a s̈ + b ṡ² + c ≤ upper`` along a path, and optionally a bound on ``ṡ``."""

    def coefficients(self, s: Array, q: Array, qs: Array, qss: Array, sd_guess: Array) -> tuple[Array, ...]:
        """``(a, b, c, lower, upper, sd_max)`` at path points ``s`` (N,).

        Args:
            s: path parameters (N,). q, qs, qss: the path and its derivatives (N, nq).
            sd_guess: the current guess of ``ṡ`` (N,), for the speed-dependent terms.

        Returns:
            ``a, b, c`` (N, m); ``lower, upper`` (m,); ``sd_max`` (N,) (``inf`` where unbounded).
        """
        ...


class RetimedTrajectory(Trajectory):
    """``source`` along its own path with the timing ``ṡ(s)`` given at grid points (s̈ constant in between).

    Args:
        source: the original trajectory (its time is the path parameter).
        grid: path parameters ``s_0 < … < s_N`` (N + 1,) [s of the source].
        sd: path speeds ``ṡ`` at the grid points (N + 1,) [1], ≥ 0, no two consecutive zeros.
    """

    def __init__(self, source: Trajectory, grid: Array, sd: Array, name: str | None = None) -> None:
        grid, sd = np.asarray(grid, dtype=float), np.maximum(np.asarray(sd, dtype=float), 0.0)
        if grid.ndim != 1 or grid.shape != sd.shape or grid.size < 2 or np.any(np.diff(grid) <= 0.0):
            raise InvalidInput(f"grid and sd must be matching increasing (N + 1,) arrays, got {grid.shape}, {sd.shape}")
        if np.any((sd[:-1] + sd[1:]) <= 0.0):
            raise InvalidInput("sd must not vanish at two consecutive grid points (the motion would stop for ever)")
        self.source, self.grid, self.sd = source, grid, sd
        ds = np.diff(grid)
        self.sdd = (sd[1:] ** 2 - sd[:-1] ** 2) / (2.0 * ds)  # constant s̈ on each segment
        self.knots = np.concatenate([[0.0], np.cumsum(2.0 * ds / (sd[:-1] + sd[1:]))])
        super().__init__(name or f"{source.name} (retimed)", float(self.knots[-1]), source.nq)

    def path_parameter(self, times: Any) -> tuple[Array, Array, Array]:
        """``(s, ṡ, s̈)`` (N,) each at ``times`` (N,) [s]; at rest on the path's ends outside ``[0, duration]``."""
        t = np.atleast_1d(np.asarray(times, dtype=float))
        inside = np.clip(t, 0.0, self.duration)
        k = np.clip(np.searchsorted(self.knots, inside, side="right") - 1, 0, self.sdd.size - 1)
        tau = inside - self.knots[k]
        s = np.minimum(self.grid[k] + self.sd[k] * tau + 0.5 * self.sdd[k] * tau * tau, self.grid[-1])
        sd = np.maximum(self.sd[k] + self.sdd[k] * tau, 0.0)
        sdd = self.sdd[k].copy()
        outside = (t < 0.0) | (t > self.duration)
        sd[outside], sdd[outside] = 0.0, 0.0
        return s, sd, sdd

    def _joint(self, times: Array) -> JointSample:
        s, sd, sdd = self.path_parameter(times)
        path = self.source.joint(s)
        q, qs, qss = (np.atleast_2d(x) for x in path)
        return JointSample(q, qs * sd[:, None], qs * sdd[:, None] + qss * (sd * sd)[:, None])


def save_retimed(path: Any, retimed: RetimedTrajectory) -> Any:
    """Write the timing of ``retimed`` (grid, ṡ, the source's name and duration) to an ``.npz``; returns the path.

    The path itself is not stored: :func:`load_retimed` rebuilds the trajectory on the source.
    """
    from pathlib import Path

    path = Path(path)
    np.savez(path, grid=retimed.grid, sd=retimed.sd, source=np.array(retimed.source.name),
             source_duration=np.array(retimed.source.duration), name=np.array(retimed.name))
    return path


def load_retimed(path: Any, source: Trajectory) -> RetimedTrajectory:
    """The :class:`RetimedTrajectory` saved by :func:`save_retimed`, on ``source`` (the same path).

    Raises:
        InvalidInput: the file is not such an archive, or ``source`` is not the trajectory it was made from.
    """
    try:
        with np.load(path, allow_pickle=False) as archive:
            grid, sd = np.array(archive["grid"]), np.array(archive["sd"])
            name, source_name = str(archive["name"]), str(archive["source"])
            source_duration = float(archive["source_duration"])
    except (OSError, KeyError, ValueError) as exc:
        raise InvalidInput(f"{str(path)!r} is not a retimed-trajectory archive (save_retimed): {exc}") from exc
    if source.name != source_name or abs(source.duration - source_duration) > 1e-9 * max(1.0, source_duration):
        raise InvalidInput(f"{str(path)!r} retimes {source_name!r} ({source_duration:g} s), not {source.name!r} "
                           f"({source.duration:g} s)")
    return RetimedTrajectory(source, grid, sd, name)


class UniformlySlowed(Trajectory):
    """``source`` played ``factor`` times slower: ``q(t) = q_s(t/k)``, ``q̇ = q̇_s/k``, ``q̈ = q̈_s/k²``."""

    def __init__(self, source: Trajectory, factor: float) -> None:
        self.source, self.factor = source, float(factor)
        super().__init__(f"{source.name} ×{self.factor:.4g} slower", source.duration * self.factor, source.nq)

    def _joint(self, times: Array) -> JointSample:
        q, qd, qdd = (np.atleast_2d(x) for x in self.source.joint(times / self.factor))
        return JointSample(q, qd / self.factor, qdd / self.factor**2)


def uniformly_slowed(trajectory: Trajectory, factor: float) -> Trajectory:
    """``trajectory`` slowed by ``factor`` ≥ 1 (a retimed one keeps its form, with ṡ / factor).

    Raises:
        InvalidInput: ``factor`` is not a finite number ≥ 1.
    """
    factor = as_finite_float(factor, "factor")
    if factor < 1.0:
        raise InvalidInput(f"factor must be ≥ 1 (a slow-down), got {factor!r}")
    if isinstance(trajectory, RetimedTrajectory):
        return RetimedTrajectory(trajectory.source, trajectory.grid, trajectory.sd / factor, trajectory.name)
    return UniformlySlowed(trajectory, factor)


class _SourcePath:
    """The source trajectory as a toppra geometric path (``s`` = the source's time)."""

    def __init__(self, source: Trajectory) -> None:
        self.source = source

    def __call__(self, s: Any, order: int = 0) -> Array:
        sample = self.source.joint(np.atleast_1d(np.asarray(s, dtype=float)))
        value = np.atleast_2d(sample[order])
        return value if np.ndim(s) else value[0]

    @property
    def dof(self) -> int:
        return int(self.source.nq)

    @property
    def path_interval(self) -> Array:
        return np.array([0.0, self.source.duration])


def _toppra_constraint(a: Array, b: Array, c: Array, lower: Array, upper: Array, sd_max: Array) -> Any:
    import toppra.constraint as tc

    class _Fixed(tc.LinearConstraint):
        def __init__(self) -> None:
            super().__init__()
            self.identical = True
            m = a.shape[1]
            self._F = np.vstack([np.eye(m), -np.eye(m)])
            self._g = np.concatenate([upper, -lower])
            bound = np.where(np.isfinite(sd_max), sd_max**2, 1e12)
            self._xbound = np.column_stack([np.zeros_like(bound), bound])

        def compute_constraint_params(self, path: Any, gridpoints: Any, *args: Any, **kwargs: Any) -> tuple:
            return a, b, c, self._F, self._g, None, self._xbound

    return _Fixed()


def retime(trajectory: Trajectory, *, velocity_limits: Any, acceleration_limits: Any,
           constraints: Sequence[PathConstraint] = (), grid_points: int = 400, iterations: int = 4,
           name: str | None = None) -> RetimedTrajectory:
    """The fastest timing of ``trajectory``'s path within the limits, rest to rest (TOPP-RA).

    Args:
        trajectory: any joint trajectory (its time is the path parameter).
        velocity_limits, acceleration_limits: per joint (nq,), > 0 (``inf`` allowed for velocities).
        constraints: further :class:`PathConstraint` (their speed-dependent terms are iterated).
        grid_points: path grid size (≥ 10): constraints hold exactly at these points.
        iterations: passes re-evaluating the speed-dependent terms at the previous solution (≥ 1).

    Raises:
        InvalidInput: bad limits, grid size or iterations.
        InfeasibleTrajectory: no timing satisfies the limits (e.g. gravity alone exceeds a motor).
    """
    import toppra
    import toppra.algorithm as ta
    import toppra.constraint as tc

    nq = trajectory.nq
    vlim = np.asarray(velocity_limits, dtype=float)
    alim = np.asarray(acceleration_limits, dtype=float)
    if vlim.shape != (nq,) or alim.shape != (nq,) or np.any(~(vlim > 0)) or np.any(~(alim > 0)) or \
            not np.all(np.isfinite(alim)):
        raise InvalidInput(f"velocity_limits and acceleration_limits must be {nq} values > 0 (finite accelerations), "
                           f"got {velocity_limits!r}, {acceleration_limits!r}")
    if not isinstance(grid_points, int) or grid_points < 10 or not isinstance(iterations, int) or iterations < 1:
        raise InvalidInput(f"grid_points must be an integer ≥ 10 and iterations ≥ 1, got {grid_points!r}, "
                           f"{iterations!r}")
    logging.getLogger("toppra").setLevel(logging.ERROR)
    path = _SourcePath(trajectory)
    grid = np.linspace(0.0, trajectory.duration, grid_points + 1)
    q, qs, qss = (np.atleast_2d(x) for x in trajectory.joint(grid))
    still = np.linalg.norm(qs, axis=1) <= 1e-9 * max(1.0, float(np.max(np.linalg.norm(qs, axis=1))))
    if np.any(still):  # there ṡ is undetermined (any timing keeps q): TOPP-RA's sets degenerate
        where = float(grid[np.argmax(still)])
        raise InvalidInput(
            f"trajectory {trajectory.name!r} stands still at t = {where:.6g} s (q̇ = 0): retiming needs a path that "
            "moves at every point; trim its rests or give it a path parameter that never stops"
        )
    joint_limits = [tc.JointVelocityConstraint(np.column_stack([-np.minimum(vlim, 1e12), np.minimum(vlim, 1e12)])),
                    tc.JointAccelerationConstraint(np.column_stack([-alim, alim]))]
    # the speed-dependent terms start at rest (ṡ = 0) and follow the solutions, half-damped: a guess
    # above the solution over-counts the back-EMF, one below under-counts it; the caller's dense
    # check and uniform slow-down absorb what is left
    sd_guess = np.zeros_like(grid)
    result = None
    for _ in range(iterations):
        extra = [_toppra_constraint(*c.coefficients(grid, q, qs, qss, sd_guess)) for c in constraints]
        solver = ta.TOPPRA(joint_limits + extra, path, gridpoints=grid, solver_wrapper="seidel")
        _, sd_vec, _ = solver.compute_parameterization(0.0, 0.0)
        if sd_vec is None or not np.all(np.isfinite(sd_vec)):
            if result is not None:  # a later guess over-counted the speed terms: keep the last solution
                break
            raise InfeasibleTrajectory(
                f"trajectory {trajectory.name!r} cannot be retimed within the limits: TOPP-RA found no feasible "
                "path speed (a limit is exceeded even at rest, e.g. a motor cannot hold the machine against gravity)"
            )
        result = np.maximum(np.asarray(sd_vec, dtype=float), 0.0)
        sd_guess = result if sd_guess is None else 0.5 * (sd_guess + result) if np.any(sd_guess) else result
    assert result is not None
    _ = toppra  # the package import configures its logging
    return RetimedTrajectory(trajectory, grid, result, name)
