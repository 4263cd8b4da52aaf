"""The record of a simulation run: :class:`History`, with named channels, CSV/NPZ export and metrics.

All arrays are SI: joint positions in m (prismatic) or rad (revolute), efforts in N or N·m,
time in s. ``N`` is the number of recorded instants (steps + 1), ``nv`` the number of joints.
Beside the joint arrays a History holds ``channels``: named extra signals with units
(:class:`hybrid5dof.machine.Channel`) that the robot's machine adds — for the hybrid machine
``"X"`` (nut positions X1, X2 [m]) and ``"F"`` (screw forces F1, F2 [N]).
"""

from __future__ import annotations

import csv
import json
import zipfile
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._io import writing
from .errors import InvalidInput
from .machine import Channel, hooks_of
from .robot import prismatic_joints
from .tool_poses import tool_poses

__all__ = ["History", "effort_unit", "joint_units"]

Array = NDArray[np.float64]

#: Array fields of a :class:`History` (``None`` allowed for the optional ones).
_ARRAYS = ("t", "q", "qd", "qdd", "tau", "q_ref", "qd_ref", "qdd_ref", "tool_pose", "tool_ref")
_OPTIONAL = ("tool_pose", "tool_ref")
_CHANNEL_PREFIX = "channel:"
#: Reference fields that may be given as read-only arrays (e.g. views of a trajectory's remembered rows): copied
#: on first access, so a History's arrays are always its own.
_COPIED_ON_READ = ("q_ref", "qd_ref", "qdd_ref", "tool_ref")


def joint_units(model: Any) -> list[str]:
    """Position unit of each joint of a Pinocchio model: ``"m"`` (prismatic) or ``"rad"``."""
    return ["m" if prismatic else "rad" for prismatic in prismatic_joints(model)]


def effort_unit(unit: str) -> str:
    """Effort unit of a joint whose position unit is ``unit``: ``"N"`` for ``"m"``, else ``"N·m"``."""
    return "N" if unit == "m" else "N·m"


@dataclass
class History:
    """Time histories of one simulation run (shapes with ``N`` samples and ``nv`` joints).

    Attributes:
        t: sample times [s], (N,).
        q, qd, qdd: joint positions, velocities, accelerations (SI per joint), (N, nv).
        tau: joint efforts commanded by the controller [N or N·m], (N, nv).
        q_ref, qd_ref, qdd_ref: the reference trajectory at ``t``, (N, nv).
        tool_pose: tool poses in the base frame, (N, 4, 4); when not given it is computed on first
            access from ``q`` through ``robot`` (its machine's closed form, else Pinocchio).
        tool_ref: reference tool positions [m], (N, 3), or ``None`` (joint trajectories
            of robots without a tool reference).
        channels: named extra signals with units, e.g. the hybrid's ``"X"`` and ``"F"``; ``None``: the
            robot's machine channels (``robot.machine.history_channels(q, qd, tau)``), computed on first access.
        joint_names: joint names, length nv.
        units: position unit of each joint (``"m"`` or ``"rad"``), length nv.
        metadata: trajectory, controller, integrator, dt, plant... (JSON-serialisable).
        robot: the robot of the run (not saved): source of the lazy tool poses and of the viewer's model.
    """

    t: Array
    q: Array
    qd: Array
    qdd: Array
    tau: Array
    q_ref: Array
    qd_ref: Array
    qdd_ref: Array
    tool_pose: Array | None = field(default=None, repr=False, compare=False)
    tool_ref: Array | None = None
    channels: dict[str, Channel] | None = field(default_factory=dict)
    joint_names: list[str] = field(default_factory=list)
    units: list[str] = field(default_factory=list)
    metadata: dict[str, Any] = field(default_factory=dict)
    robot: Any = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        for name in _ARRAYS:
            value = self.__dict__.get("_" + name) if name in ("tool_pose", *_COPIED_ON_READ) else getattr(self, name)
            if value is not None and not isinstance(value, np.ndarray):
                raise InvalidInput(f"History.{name} must be a numpy array, got {type(value).__name__}")
        if self.t.ndim != 1:
            raise InvalidInput(f"History.t must have shape (N,), got {self.t.shape}")
        n = self.t.shape[0]
        nv = self.q.shape[1] if self.q.ndim == 2 else -1
        for name in ("q", "qd", "qdd", "tau", "q_ref", "qd_ref", "qdd_ref"):
            value = self.__dict__["_" + name] if name in _COPIED_ON_READ else getattr(self, name)
            if value.shape[0] != n:
                raise InvalidInput(f"History.{name} must have {n} rows (one per time sample), got shape {value.shape}")
            if value.shape != (n, nv):
                raise InvalidInput(f"History.{name} must have shape ({n}, {nv}), got {value.shape}")
        poses, tool_ref = self.__dict__.get("_tool_pose"), self.__dict__.get("_tool_ref")
        for name, value, shape in (("tool_pose", poses, (n, 4, 4)), ("tool_ref", tool_ref, (n, 3))):
            if value is not None and value.shape != shape:
                raise InvalidInput(f"History.{name} must have shape {shape}, got {value.shape}")
        if poses is None and self.robot is None:
            raise InvalidInput("History.tool_pose is needed when no robot is given to compute it from q")
        channels = self.__dict__.get("_channels")
        if channels is not None:
            _check_channels(channels, n)
        if not self.joint_names:
            self.joint_names = [f"q{i + 1}" for i in range(nv)]
        if not self.units:
            self.units = ["rad"] * nv
        if len(self.joint_names) != nv:
            raise InvalidInput(f"History.joint_names must name the {nv} joints, got {list(self.joint_names)}")
        if len(self.units) != nv or any(u not in ("m", "rad") for u in self.units):
            raise InvalidInput(f"History.units must be {nv} of 'm' or 'rad', got {list(self.units)}")

    # -- derived ------------------------------------------------------------------------
    def channel(self, name: str) -> Array | None:
        """Values (N, k) of the channel ``name``, or ``None`` when this run has no such channel."""
        found = self._channel_map().get(name)
        return None if found is None else found.values

    @property
    def X(self) -> Array | None:
        """Shorthand for :meth:`channel` ``("X")`` (the hybrid machine's nut positions X1, X2 [m], (N, 2))."""
        return self.channel("X")

    @property
    def F(self) -> Array | None:
        """Shorthand for :meth:`channel` ``("F")`` (the hybrid machine's screw forces F1, F2 [N], (N, 2))."""
        return self.channel("F")

    def effort_channels(self) -> dict[str, Channel]:
        """The channels of kind ``"effort"`` (shown beside the joint efforts in plots and the HTML panel)."""
        return {name: c for name, c in self._channel_map().items() if c.kind == "effort"}

    @property
    def error(self) -> Array:
        """Joint tracking error ``q_ref − q``, (N, nv)."""
        return self.q_ref - self.q

    @property
    def tool_position(self) -> Array:
        """Tool positions in the base frame [m], (N, 3)."""
        return self._poses()[:, :3, 3]

    @property
    def tool_error(self) -> Array | None:
        """Tool position error ``tool_ref − tool_position`` [m], (N, 3), or ``None``."""
        return None if self.tool_ref is None else self.tool_ref - self.tool_position

    @property
    def n_steps(self) -> int:
        """Number of integration steps (samples − 1)."""
        return int(self.t.shape[0] - 1)

    def __getstate__(self) -> dict[str, Any]:
        """Pickled (and copied) without its robot (a Pinocchio model with meshes): the tool poses and the
        channels are computed first."""
        self._poses()
        self._channel_map()
        state = dict(self.__dict__)
        state["robot"] = None
        return state

    def _poses(self) -> Array:
        """The tool poses (N, 4, 4), computed from ``q`` through ``robot`` on first use."""
        poses = self.__dict__.get("_tool_pose")
        if poses is None:
            poses = tool_poses(self.robot, self.q)
            if poses.shape != (self.t.shape[0], 4, 4):
                raise InvalidInput(
                    f"the robot's tool poses must have shape ({self.t.shape[0]}, 4, 4), got {poses.shape}"
                )
            self.__dict__["_tool_pose"] = poses
        return poses

    def _channel_map(self) -> dict[str, Channel]:
        """The channels, the robot's machine channels computed from ``q``, ``qd``, ``tau`` on first use."""
        channels = self.__dict__.get("_channels")
        if channels is None:
            channels = {} if self.robot is None else hooks_of(self.robot).history_channels(self.q, self.qd, self.tau)
            _check_channels(channels, self.t.shape[0])
            self.__dict__["_channels"] = channels
        return channels

    # -- metrics ------------------------------------------------------------------------
    def summary(self, after: float = 0.0) -> dict[str, Any]:
        """Tracking and effort metrics, SI, as a JSON-serialisable dict.

        Args:
            after: ignore samples before this time [s] for the error metrics (to skip a
                transient); 0 keeps all.

        Returns:
            Keys ``duration_s``, ``steps``, ``joints``, ``units``, ``rms_error`` and ``max_error``
            (per joint), ``rms_error_overall`` (RMS over joints and time) and ``max_error_overall``,
            ``final_error``, ``rms_tool_error_m`` / ``max_tool_error_m`` (Euclidean, ``None`` without
            a tool reference), ``peak_tau`` (per joint), ``channels`` (per channel: labels, unit, kind,
            peak magnitudes), each channel's ``summary_key`` with its peaks (the hybrid machine's
            ``peak_screw_force_N``: F1, F2), ``error_after_s`` and the run metadata.
        """
        mask = self.t >= after - 1e-12
        if not np.any(mask):
            raise InvalidInput(f"after={after!r} s leaves no sample; the run ends at {self.t[-1]:.6g} s")
        error = self.error[mask]
        tool_error = self.tool_error
        tool_norm = None if tool_error is None else np.linalg.norm(tool_error[mask], axis=1)
        summary: dict[str, Any] = {
            "duration_s": float(self.t[-1] - self.t[0]),
            "steps": self.n_steps,
            "joints": list(self.joint_names),
            "units": list(self.units),
            "error_after_s": float(after),
            "rms_error": np.sqrt(np.mean(error**2, axis=0)).tolist(),
            "max_error": np.max(np.abs(error), axis=0).tolist(),
            "rms_error_overall": float(np.sqrt(np.mean(error**2))),
            "max_error_overall": float(np.max(np.abs(error))),
            "final_error": self.error[-1].tolist(),
            "rms_tool_error_m": None if tool_norm is None else float(np.sqrt(np.mean(tool_norm**2))),
            "max_tool_error_m": None if tool_norm is None else float(np.max(tool_norm)),
            "peak_tau": np.max(np.abs(self.tau), axis=0).tolist(),
            "channels": {name: {"labels": list(c.labels), "unit": c.unit, "kind": c.kind, "peak": c.peaks()}
                         for name, c in self._channel_map().items()},
        }
        for channel in self._channel_map().values():
            if channel.summary_key is not None:
                summary[channel.summary_key] = channel.peaks()
        summary["metadata"] = dict(self.metadata)
        return summary

    def summary_text(self, after: float = 0.0) -> str:
        """:meth:`summary` as a short human-readable report (errors in mm / mrad)."""
        s = self.summary(after)
        meta = s["metadata"]
        lines = [
            f"trajectory {meta.get('trajectory', '?')}, controller {meta.get('controller', '?')}",
            f"integrator {meta.get('integrator', '?')}, dt = {meta.get('dt', float('nan')):.3g} s, "
            f"{s['steps']} steps, {s['duration_s']:.3f} s simulated",
        ]
        if "plant" in meta:
            lines.append(f"plant {meta['plant']}")
        if "controller_model" in meta:
            lines.append(f"controller model {meta['controller_model']}")
        for violation in meta.get("limit_violations", []):
            lines.append(f"limit knowingly ignored: {violation}")
        lines.append(f"joint errors{f' after {after:.3g} s' if after else ''} (RMS / max):")
        rows = zip(s["joints"], s["units"], s["rms_error"], s["max_error"], s["peak_tau"], strict=True)
        for name, unit, rms, peak, tau in rows:
            scale, shown = 1e3, ("mm" if unit == "m" else "mrad")
            lines.append(
                f"  {name:>6}: {rms * scale:10.4g} / {peak * scale:10.4g} {shown:4}  peak effort "
                f"{tau:10.4g} {effort_unit(unit)}"
            )
        if s["rms_tool_error_m"] is not None:
            lines.append(
                f"tool position error RMS / max: {s['rms_tool_error_m'] * 1e3:.4g} / "
                f"{s['max_tool_error_m'] * 1e3:.4g} mm"
            )
        for channel in self.effort_channels().values():
            peaks = " / ".join(f"{p:.4g}" for p in channel.peaks())
            labels = " / ".join(channel.labels)
            lines.append(f"peak {channel.description or 'efforts'} {labels}: {peaks} {channel.unit}")
        return "\n".join(lines)

    # -- export -------------------------------------------------------------------------
    def _columns(self) -> tuple[list[str], list[Array]]:
        names: list[str] = ["t [s]"]
        cols: list[Array] = [self.t[:, None]]
        groups = (("q", self.q, ""), ("qd", self.qd, "/s"), ("qdd", self.qdd, "/s^2"))
        for prefix, values, suffix in groups:
            names += [f"{prefix}_{j} [{u}{suffix}]" for j, u in zip(self.joint_names, self.units, strict=True)]
            cols.append(values)
        names += [f"tau_{j} [{effort_unit(u)}]" for j, u in zip(self.joint_names, self.units, strict=True)]
        cols.append(self.tau)
        for prefix, values, suffix in (("q_ref", self.q_ref, ""), ("qd_ref", self.qd_ref, "/s"),
                                       ("qdd_ref", self.qdd_ref, "/s^2"), ("error", self.error, "")):
            names += [f"{prefix}_{j} [{u}{suffix}]" for j, u in zip(self.joint_names, self.units, strict=True)]
            cols.append(values)
        names += [f"tool_{c} [m]" for c in "xyz"]
        cols.append(self.tool_position)
        if self.tool_ref is not None:
            names += [f"tool_ref_{c} [m]" for c in "xyz"]
            cols.append(self.tool_ref)
        for channel in self._channel_map().values():
            names += [f"{label} [{channel.unit}]" for label in channel.labels]
            cols.append(channel.values)
        return names, cols

    def to_csv(self, path: str | Path) -> Path:
        """Write one row per sample with a header naming each column and its unit; returns the path."""
        path = Path(path)
        names, cols = self._columns()
        table = np.hstack(cols)
        with writing(path, "the History CSV"), path.open("w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(names)
            for row in table:
                writer.writerow([repr(float(x)) for x in row])
        return path

    def to_npz(self, path: str | Path) -> Path:
        """Write every array, the channels and the metadata (as JSON) to a compressed ``.npz``; returns the path."""
        path = Path(path)
        arrays = {name: getattr(self, name) for name in _ARRAYS if getattr(self, name) is not None}
        arrays.update({_CHANNEL_PREFIX + name: c.values for name, c in self._channel_map().items()})
        channels = {name: {"labels": list(c.labels), "unit": c.unit, "kind": c.kind, "description": c.description,
                           "summary_key": c.summary_key} for name, c in self._channel_map().items()}
        info = {"joint_names": self.joint_names, "units": self.units, "metadata": self.metadata, "channels": channels}
        if path.suffix != ".npz":  # numpy would append it, and the returned path would not exist
            path = path.with_name(path.name + ".npz")
        with writing(path, "the History NPZ"):
            np.savez_compressed(path, **arrays, info=np.array(json.dumps(info, default=_json_default)))
        return path

    @classmethod
    def from_npz(cls, path: str | Path) -> History:
        """Read a file written by :meth:`to_npz`.

        Raises:
            InvalidInput: the file is missing or is not a History archive.
        """
        path = Path(path)
        if not path.is_file():
            raise InvalidInput(f"no such History file: {str(path)!r}")
        try:
            loaded = np.load(path, allow_pickle=False)
        except (ValueError, OSError, EOFError, zipfile.BadZipFile) as exc:  # text, pickle, truncated zip...
            raise InvalidInput(f"{str(path)!r} is not a History archive (an .npz written by History.to_npz): "
                               f"numpy cannot read it ({type(exc).__name__})") from exc
        if not isinstance(loaded, np.lib.npyio.NpzFile):  # a bare .npy array
            raise InvalidInput(f"{str(path)!r} is not a History archive (an .npz written by History.to_npz): "
                               f"it holds one {type(loaded).__name__}")
        with loaded as archive:
            missing = [n for n in (*_ARRAYS, "info") if n not in archive.files and n not in _OPTIONAL]
            if missing:
                raise InvalidInput(f"{str(path)!r} is not a History archive (missing {missing})")
            arrays = {n: np.array(archive[n]) for n in _ARRAYS if n in archive.files}
            info = json.loads(str(archive["info"]))
            channels = {name: Channel(np.array(archive[_CHANNEL_PREFIX + name]), tuple(spec["labels"]), spec["unit"],
                                      spec["kind"], spec.get("description", ""), spec.get("summary_key"))
                        for name, spec in info.get("channels", {}).items()}
        return cls(**arrays, channels=channels, joint_names=info["joint_names"], units=info["units"],
                   metadata=info["metadata"])


def _check_channels(channels: Any, n: int) -> None:
    if not isinstance(channels, dict) or not all(isinstance(c, Channel) for c in channels.values()):
        raise InvalidInput(f"History.channels must map names to hybrid5dof.machine.Channel, got {channels!r:.80}")
    for name, channel in channels.items():
        if channel.values.shape[0] != n:
            raise InvalidInput(f"History channel {name!r} must have {n} rows, got shape {channel.values.shape}")


def _own_copy(key: str) -> Callable[[History], Array]:
    def read(self: History) -> Array:
        value: Array = self.__dict__[key]
        if value is not None and not value.flags.writeable:  # shared rows (simulate's compiled path): copy now
            value = self.__dict__[key] = value.copy()
        return value
    return read


def _lazy(key: str, read: Callable[[History], Any]) -> property:
    """A dataclass field stored under ``key`` and read through ``read`` (which computes it on first use)."""
    def store(self: History, value: Any) -> None:
        self.__dict__[key] = None if isinstance(value, property) else value  # a property: the dataclass default
    return property(read, store)


# Fields read through properties, so that what most runs never read costs nothing: the 4×4 tool poses (27 % of a
# History's bytes) and the machine's channels (the hybrid's X1, X2, F1, F2: ~1 ms of a 12 s run at 1 kHz) are
# computed on first access; the references, when given read-only (simulate's compiled path hands views of the
# trajectory's remembered rows, RK4: every other one), are copied on first access.
History.tool_pose = _lazy("_tool_pose", History._poses)  # type: ignore[assignment]
History.channels = _lazy("_channels", History._channel_map)  # type: ignore[assignment]
for _name in _COPIED_ON_READ:
    setattr(History, _name, _lazy("_" + _name, _own_copy("_" + _name)))


def _json_default(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return str(value)
