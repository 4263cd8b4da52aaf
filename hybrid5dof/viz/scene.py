"""The robot in a meshcat scene: geometry, placements at any configuration, camera, markers.

:class:`RobotScene` loads a robot's visual ``GeometryModel`` into meshcat through
Pinocchio's ``MeshcatVisualizer`` (colours from the URDF materials, meshes from their
files). A robot whose machine has its own display (``robot.machine.display()``, a
:class:`hybrid5dof.machine.Display`) is drawn through it: the hybrid robot as the *whole
machine* (gantry, screws, nuts, blocks, swing rod, turntable, ram, arm, wrist, tool) with the
parallel pair closed, so the nuts and blocks travel with X1, X2. Any other
:class:`hybrid5dof.Robot` with a visual model is shown as it is.

The scene is moved so that the robot's centre sits at meshcat's world origin: the
viewer's orbit controls always turn about the world origin, so this keeps the machine
centred while the user rotates it (meshcat 0.3.2's ``set_cam_*`` are unusable; the
camera is placed through the ``/Cameras/default/rotated/<object>`` properties).
"""

from __future__ import annotations

from typing import Any

import meshcat
import meshcat.geometry as mg
import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from pinocchio.visualize import MeshcatVisualizer
from pinocchio.visualize.meshcat_visualizer import applyScalingOnHomegeneousTransform

from ..errors import InvalidInput, ViewerError
from ..machine import hooks_of
from ..robot import Robot
from .recorder import offline_visualizer

__all__ = ["DEFAULT_VIEW_DIRECTION", "RobotScene", "default_robot"]

Array = NDArray[np.float64]

#: Direction from the scene centre to the camera (base frame): front-right, from above.
DEFAULT_VIEW_DIRECTION = (1.0, 0.75, 1.2)
_FOV_DEG = 40.0
_TRIAD_COLOURS = (0xE02020, 0x20B020, 0x2040E0)


def default_robot() -> Robot:
    """The package's default robot, ``hybrid5dof.load()`` (the reference hybrid machine), for ``robot=None``."""
    from .. import load  # the package facade names the default; this module stays machine-free

    return load()


def _box_corners(lower: Array, upper: Array) -> Array:
    """The 8 corners (8, 3) of the axis-aligned box [lower, upper]."""
    xs, ys, zs = zip(lower, upper, strict=True)
    return np.array([[x, y, z] for x in xs for y in ys for z in zs])


class RobotScene:
    """A robot loaded into a meshcat visualizer (offline recorder by default).

    Args:
        robot: any :class:`hybrid5dof.Robot` with a ``visual_model`` (or whose machine hooks give
            a display); :func:`default_robot` when ``None``.
        viewer: a ``meshcat.Visualizer`` (live server or :func:`offline_visualizer`).
        root: name of the robot's node in the scene.

    Raises:
        ViewerError: the robot has no visual model.
    """

    def __init__(self, robot: Robot | None = None, viewer: meshcat.Visualizer | None = None, *, root: str = "robot"):
        robot = default_robot() if robot is None else robot
        self.robot = robot
        display = hooks_of(robot).display()
        self._configuration = robot.check_q if display is None else display.configuration
        if display is not None:
            model, visual = display.model, display.visual_model
        else:
            if robot.visual_model is None:
                raise ViewerError(f"robot {robot.name!r} has no visual_model to draw; load it with its geometry")
            model, visual = robot.model, robot.visual_model
        self.model, self.visual_model = model, visual
        self.data, self.visual_data = model.createData(), pin.GeometryData(visual)
        self.viewer = offline_visualizer() if viewer is None else viewer
        self._pin_viz = MeshcatVisualizer(model, None, visual)
        self._pin_viz.initViewer(viewer=self.viewer, loadModel=False)
        self._pin_viz.loadViewerModel(rootNodeName=root)
        self.node_names = [self._pin_viz.getViewerNodeName(g, pin.GeometryType.VISUAL) for g in visual.geometryObjects]
        self._add_triad("tool_frame", 0.15)
        self._add_triad("base_frame", 0.25)

    # -- configurations and placements -----------------------------------------------------
    def display_configuration(self, q: Any) -> Array:
        """The configuration of the drawn model for the robot configuration ``q`` (nq,).

        Raises:
            InvalidInput: ``q`` is not a finite (nq,) vector, or the machine cannot draw it (e.g. the
                hybrid's parallel pair at its singularity).
        """
        return np.asarray(self._configuration(q), dtype=float)

    def placements(self, q: Any) -> dict[str, Array]:
        """Node name → 4×4 transform (base frame, m) of every visual at configuration ``q``."""
        pin.forwardKinematics(self.model, self.data, self.display_configuration(q))
        pin.updateGeometryPlacements(self.model, self.data, self.visual_model, self.visual_data)
        result = {}
        for name, geometry, placement in zip(
            self.node_names, self.visual_model.geometryObjects, self.visual_data.oMg, strict=True
        ):
            result[name] = applyScalingOnHomegeneousTransform(placement.homogeneous.copy(), geometry.meshScale)
        result["tool_frame"] = self.tool_pose(q)
        return result

    def tool_pose(self, q: Any) -> Array:
        """Tool pose (4×4, base frame) at ``q``, from the robot's own model."""
        return np.array(self.robot.fk(q).homogeneous)

    def display(self, q: Any) -> None:
        """Place every part at configuration ``q``."""
        for name, transform in self.placements(q).items():
            self.viewer[name].set_transform(transform)

    def bounds(self, qs: Any) -> tuple[Array, Array]:
        """Axis-aligned box (lower, upper corners, m) around the robot over the configurations ``qs`` (N, nq)."""
        qs = np.atleast_2d(np.asarray(qs, dtype=float))
        corners = []
        for q in qs:
            self.placements(q)
            for geometry, placement in zip(self.visual_model.geometryObjects, self.visual_data.oMg, strict=True):
                shape = geometry.geometry
                shape.computeLocalAABB()
                box = _box_corners(np.array(shape.aabb_local.min_), np.array(shape.aabb_local.max_))
                corners.append(box @ placement.rotation.T + placement.translation)
        points = np.vstack(corners)
        return points.min(axis=0), points.max(axis=0)

    def motion_bounds(self, qs: Any, samples: int = 12) -> tuple[Array, Array]:
        """:meth:`bounds` over about ``samples`` evenly spaced configurations of ``qs`` (N, nq): the box to frame."""
        qs = np.atleast_2d(np.asarray(qs, dtype=float))
        return self.bounds(qs[:: max(1, len(qs) // samples)])

    # -- scene dressing ---------------------------------------------------------------------
    def _add_triad(self, name: str, length: float) -> None:
        """Three thin bars (x red, y green, z blue): 1-pixel WebGL lines are too faint."""
        width = length / 15.0
        for axis, colour in enumerate(_TRIAD_COLOURS):
            size = [width] * 3
            size[axis] = length
            offset = np.eye(4)
            offset[axis, 3] = length / 2
            bar = self.viewer[f"{name}/{'xyz'[axis]}"]
            bar.set_object(mg.Box(size), mg.MeshLambertMaterial(color=colour))
            bar.set_transform(offset)

    def add_path(self, name: str, points: Any, colour: int) -> None:
        """Draw a polyline through ``points`` (N, 3) [m, base frame] under ``paths/<name>``."""
        points = np.asarray(points, dtype=float)
        if points.ndim != 2 or points.shape[1] != 3 or len(points) < 2 or not np.all(np.isfinite(points)):
            raise InvalidInput(f"path {name!r} must be a finite (N >= 2, 3) array, got shape {points.shape}")
        geometry = mg.PointsGeometry(points.T.astype(np.float32))
        self.viewer[f"paths/{name}"].set_object(mg.Line(geometry, mg.LineBasicMaterial(color=colour, linewidth=3)))

    def frame_camera(
        self, lower: Any, upper: Any, direction: Any = DEFAULT_VIEW_DIRECTION, margin: float = 0.92, aspect: float = 1.3
    ) -> None:
        """Centre the scene on the box [lower, upper] and place the camera so that all of it is seen.

        Args:
            lower, upper: box corners (3,) [m, base frame].
            direction: from the box centre towards the camera (3,), base frame.
            margin: distance factor (> 1 leaves a border).
            aspect: the narrowest window width/height ratio the framing must fit.
        """
        lower, upper = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
        centre = 0.5 * (lower + upper)
        backward = np.asarray(direction, dtype=float)
        backward = backward / np.linalg.norm(backward)
        right = np.cross([0.0, 0.0, 1.0], backward)
        right /= np.linalg.norm(right)
        up = np.cross(backward, right)
        relative = _box_corners(lower, upper) - centre
        tan_v = np.tan(np.radians(_FOV_DEG) / 2)
        # pinhole camera at distance D on `backward` looking at the centre: each corner at depth
        # D - (c·backward) must satisfy |c·up| <= tan_v * depth and |c·right| <= aspect * tan_v * depth
        half_extent = np.maximum(np.abs(relative @ up) / tan_v, np.abs(relative @ right) / (aspect * tan_v))
        need = relative @ backward + half_extent
        distance = margin * float(np.max(need))
        shift = np.eye(4)
        shift[:3, 3] = -centre
        self.viewer.set_transform(shift)  # the robot's root node: the centre goes to the orbit pivot
        grid = np.eye(4)
        grid[2, 3] = lower[2] - centre[2]  # the floor grid under the robot's lowest point
        self.viewer["/Grid"].set_transform(grid)
        self.viewer["/Axes"].set_property("visible", False)  # replaced by base_frame, which moves with the shift
        offset = distance * backward
        camera = self.viewer["/Cameras/default/rotated/<object>"]
        # the camera node is rotated so that three.js's y-up maps to z-up: local = (x, z, -y)
        camera.set_property("position", [float(offset[0]), float(offset[2]), float(-offset[1])])
        camera.set_property("fov", _FOV_DEG)
        camera.set_property("far", float(10 * distance))
        self.viewer["/Cameras/default"].set_transform(np.eye(4))

    def hide_webgl_background(self) -> None:
        """Make the WebGL background transparent, so that the page's own background shows.

        meshcat 0.3.2 paints its gradient with an RGB ``DataTexture`` that software WebGL
        (SwiftShader, headless browsers) renders black; the exported pages use a CSS gradient.
        """
        self.viewer["/Background"].set_property("visible", False)
