"""Animations of joint motions and standalone HTML export.

:func:`export_html` turns a :class:`hybrid5dof.History` (``t``, ``q``, ``tau``, ``tool_pose``,
``tool_ref``, its effort channels — the hybrid robot's screw forces F1, F2 —, ``metadata["robot"]``
and the ``robot`` it ran on) or a plain joint array into one HTML file that opens offline in any
browser: meshcat's viewer with play/pause/scrub controls (a ``meshcat.animation.Animation``), the
reference and actual tool paths as lines, the tool frame triad, and a panel with the efforts at
the current time (τ1..τn, then every effort channel).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import meshcat
import meshcat.geometry as mg
import numpy as np
from meshcat.animation import Animation

from .._io import output_file, write_text
from ..errors import InvalidInput
from ..history import effort_unit, joint_units
from ..robot import Robot
from .overlay import Channel, overlay_html
from .scene import RobotScene

__all__ = ["animate", "export_html", "export_scene_html", "frame_indices"]

_REFERENCE_COLOUR = 0x1060D0
_ACTUAL_COLOUR = 0xD02060
_MAX_PATH_POINTS = 4000


def frame_indices(t: Any, fps: float, max_frames: int) -> tuple[np.ndarray, float]:
    """Samples of the time grid ``t`` (N,) shown as animation frames, and the clip's frame rate.

    Frames are evenly spaced in time at ``fps`` (at most ``max_frames``; fewer, slower-spaced
    frames for long runs) and each shows the nearest sample, so nothing is interpolated.

    Returns:
        (indices into ``t``, frames per second of the clip so that it plays in real time).
    """
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or len(t) == 0 or not np.all(np.isfinite(t)) or np.any(np.diff(t) < 0):
        raise InvalidInput(f"times must be a finite, non-decreasing 1-D array, got shape {t.shape}")
    if not (fps > 0 and np.isfinite(fps)):
        raise InvalidInput(f"fps must be a positive number, got {fps!r}")
    if int(max_frames) < 1:
        raise InvalidInput(f"max_frames must be >= 1, got {max_frames!r}")
    duration = float(t[-1] - t[0])
    n = int(min(int(max_frames), int(np.floor(duration * fps + 1e-9)) + 1))
    if n <= 1 or duration <= 0:
        return np.array([0]), float(fps)
    targets = np.linspace(t[0], t[-1], n)
    right = np.clip(np.searchsorted(t, targets), 1, len(t) - 1)
    nearest = np.where(targets - t[right - 1] <= t[right] - targets, right - 1, right)
    return nearest, (n - 1) / duration


def animate(scene: RobotScene, qs: Any, fps: float, *, play: bool = True, send: bool = True) -> Animation:
    """Send a meshcat animation of the configurations ``qs`` (n_frames, nq) at ``fps`` to the scene.

    Parts that do not move are placed once instead of being keyed in every frame. With
    ``send=False`` the animation is only returned, for the caller to add keyframes and send it.
    """
    qs = np.atleast_2d(np.asarray(qs, dtype=float))
    frames = [scene.placements(q) for q in qs]
    for name, transform in frames[0].items():
        scene.viewer[name].set_transform(transform)
    moving = [name for name in frames[0] if any(not np.allclose(f[name], frames[0][name]) for f in frames[1:])]
    animation = Animation(default_framerate=fps)
    for k, placements in enumerate(frames):
        with animation.at_frame(scene.viewer, k) as frame:
            for name in moving:
                frame[name].set_transform(placements[name])
    if moving and send:
        scene.viewer.set_animation(animation, play=play, repetitions=1)
    return animation


def _effort_channels(robot: Robot, history: Any, idx: np.ndarray) -> list[Channel]:
    channels = []
    tau = getattr(history, "tau", None)
    if tau is not None:
        tau = np.asarray(tau, dtype=float)
        units = joint_units(robot.model)
        for j in range(min(tau.shape[1], len(robot.joint_names))):
            channels.append(Channel(f"τ{j + 1}", effort_unit(units[j]), tau[idx, j]))
    efforts = history.effort_channels() if hasattr(history, "effort_channels") else {}
    for channel in efforts.values():  # what the robot's machine records, e.g. the screw forces F1, F2 [N]
        channels += [Channel(label, channel.unit, channel.values[idx, k]) for k, label in enumerate(channel.labels)]
    return channels


def _write(text: str, path: str | os.PathLike[str]) -> Path:
    return write_text(path, text, "the HTML export")


def _static_html(viewer: meshcat.Visualizer, extra: str, title: str) -> str:
    window = viewer.window
    if hasattr(window, "tree"):  # an offline SceneRecorder: add the panel and seeking script
        return str(window.get_scene(extra_html=extra, title=title))
    return str(viewer.static_html())


def export_scene_html(
    q: Any, path: str | os.PathLike[str], *, robot: Robot | None = None, title: str | None = None
) -> Path:
    """Write a standalone HTML page of the robot at the still configuration ``q`` (nq,).

    Args:
        q: configuration (m, rad).
        path: output file.
        robot: any Robot with a visual model; the package's default robot (the hybrid machine) when ``None``.
        title: page title.
    """
    output_file(path, "the HTML export")  # before any rendering
    scene = RobotScene(robot)
    q = scene.robot.check_q(q)
    scene.display(q)
    scene.frame_camera(*scene.bounds([q]))
    scene.hide_webgl_background()
    name = title or scene.robot.name
    return _write(_static_html(scene.viewer, overlay_html(name, 0.0, 1.0, []), name), path)


def export_html(
    history_or_q: Any,
    path: str | os.PathLike[str],
    *,
    robot: Robot | None = None,
    fps: float = 30.0,
    max_frames: int = 900,
    title: str | None = None,
    decorate: Any = None,
) -> Path:
    """Write a standalone, offline HTML animation of a History (or of joint samples).

    Args:
        history_or_q: a History (``t``, ``q`` and the optional fields of the module
            docstring), a joint array (N, nq) sampled at ``fps``, or one configuration (nq,).
        path: output ``.html`` file.
        robot: the robot the motion belongs to; the History's own ``robot`` (set by ``simulate``), else
            the package's default robot (the hybrid machine), when ``None``.
        fps: animation frame rate [1/s].
        max_frames: cap on the number of frames (long runs get fewer frames, real time kept).
        title: panel heading; the History's ``metadata["robot"]`` (or the robot's name) by default.
        decorate: ``decorate(scene)`` adds drawings to the :class:`RobotScene` before it is written
            (e.g. ``hybrid5dof.viz.toolpath`` draws the tool axis along a path).

    Returns:
        The written path. Open it with ``#t=<seconds>`` to show a given time, stopped.

    Raises:
        InvalidInput: shapes do not match the robot (a History of another robot without ``robot=``),
            non-finite values, bad fps/max_frames.
        OutputError: the file cannot be written (its directory must exist).
    """
    if not hasattr(history_or_q, "q"):
        q = np.asarray(history_or_q, dtype=float)
        if q.ndim == 1:
            return export_scene_html(q, path, robot=robot, title=title)
        history_or_q = _Samples(np.arange(len(q)) / fps, q)
    history = history_or_q
    output_file(path, "the HTML export")  # before any rendering
    ran_with = getattr(history, "robot", None)
    scene = RobotScene(robot if robot is not None else ran_with)
    t = np.asarray(history.t, dtype=float)
    qs = np.asarray(history.q, dtype=float)
    metadata = getattr(history, "metadata", None)
    ran_on = metadata.get("robot") if isinstance(metadata, dict) else None
    if robot is None and ran_with is None and ran_on is not None and str(ran_on) != scene.robot.name:
        raise InvalidInput(
            f"this History was simulated on the robot {ran_on!r}, not on the default {scene.robot.name!r}: "
            "pass robot=<the Robot it ran on> to export_html"
        )
    if qs.ndim != 2 or qs.shape != (len(t), scene.robot.nq) or not np.all(np.isfinite(qs)):
        hint = " (the History of another robot? pass robot=<the Robot it ran on>)" if robot is None else ""
        raise InvalidInput(
            f"history.q must be a finite ({len(t)}, {scene.robot.nq}) array for {scene.robot.name!r}, "
            f"got shape {qs.shape}{hint}"
        )
    idx, clip_fps = frame_indices(t, fps, max_frames)
    step = max(1, len(t) // _MAX_PATH_POINTS)
    poses = getattr(history, "tool_pose", None)
    actual = (
        np.asarray(poses, dtype=float)[::step, :3, 3]
        if poses is not None
        else np.array([scene.tool_pose(q)[:3, 3] for q in qs[::step]])
    )
    lower, upper = scene.motion_bounds(qs[idx])
    if len(actual) >= 2:
        scene.add_path("actual", actual, _ACTUAL_COLOUR)
    reference = getattr(history, "tool_ref", None)
    if reference is not None:
        reference = np.asarray(reference, dtype=float)
        scene.add_path("reference", reference[::step], _REFERENCE_COLOUR)
        lower, upper = np.minimum(lower, reference.min(axis=0)), np.maximum(upper, reference.max(axis=0))
        scene.viewer["reference_point"].set_object(mg.Sphere(0.012), mg.MeshLambertMaterial(color=_REFERENCE_COLOUR))
    animation = animate(scene, qs[idx], clip_fps, send=reference is None)  # else sent once with the marker
    if reference is not None:
        for k, i in enumerate(idx):
            marker = np.eye(4)
            marker[:3, 3] = reference[i]
            with animation.at_frame(scene.viewer, k) as frame:
                frame["reference_point"].set_transform(marker)
        scene.viewer.set_animation(animation, play=True, repetitions=1)
    if decorate is not None:
        decorate(scene)
    scene.frame_camera(lower, upper)
    scene.hide_webgl_background()
    name = title or str(ran_on or scene.robot.name)
    extra = overlay_html(name, float(t[0]), clip_fps, _effort_channels(scene.robot, history, idx))
    return _write(_static_html(scene.viewer, extra, name), path)


class _Samples:
    """A minimal History: joint samples ``q`` (N, nq) at times ``t`` (N,)."""

    def __init__(self, t: np.ndarray, q: np.ndarray) -> None:
        self.t, self.q = t, q
