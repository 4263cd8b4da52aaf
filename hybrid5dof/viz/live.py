"""Live meshcat viewing: start or join a meshcat server and drive the robot in it.

Everything here fails fast with :class:`hybrid5dof.errors.ViewerError` instead of
hanging: a taken port, a server that exits, or a ``zmq_url`` that nobody serves is
reported within a short timeout (meshcat's own client would block forever on the
ZeroMQ request). Works without a display: the server only serves the page; open the
printed URL in any browser, here or through an SSH tunnel.
"""

from __future__ import annotations

import contextlib
import io
import os
import queue
import subprocess
import sys
import threading
import time
from typing import Any

import meshcat
import numpy as np
import zmq

from ..errors import InvalidInput, ViewerError
from ..robot import Robot
from .animation import animate, frame_indices
from .scene import RobotScene

__all__ = ["LOCALHOST", "LiveViewer", "MeshcatServer", "check_port", "connect", "start_server"]

#: The interface a server started here listens on unless asked otherwise.
LOCALHOST = "127.0.0.1"


class MeshcatServer:
    """A meshcat server subprocess (``python -m hybrid5dof.viz.server``); stop it with :meth:`close`.

    Attributes:
        zmq_url: the ZeroMQ URL clients connect to.
        web_url: the page to open in a browser.
    """

    def __init__(self, process: subprocess.Popen[str], zmq_url: str, web_url: str) -> None:
        self.process, self.zmq_url, self.web_url = process, zmq_url, web_url

    def close(self) -> None:
        """Stop the server process (idempotent)."""
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        if self.process.stdout is not None:
            self.process.stdout.close()

    def __enter__(self) -> MeshcatServer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _forward_lines(stream: Any, lines: queue.Queue[str]) -> None:
    """Put every line of ``stream`` on ``lines``, then ``""`` at the end of the stream."""
    for line in iter(stream.readline, ""):
        lines.put(line)
    lines.put("")


def check_port(port: Any, name: str = "port") -> int | None:
    """``port`` as a TCP port number 1..65535 (``None`` kept: the first free one), else :class:`InvalidInput`."""
    if port is None:
        return None
    if isinstance(port, bool) or not isinstance(port, (int, np.integer)) or not 1 <= port <= 65535:
        raise InvalidInput(f"{name} must be a TCP port 1..65535 (or None for the first free one), got {port!r}")
    return int(port)


def start_server(port: int | None = None, zmq_url: str | None = None, timeout: float = 20.0, *,
                 host: str = LOCALHOST) -> MeshcatServer:
    """Start a meshcat server process and wait until it serves.

    The server stops by itself when this process ends, however it ends (it watches its parent),
    so it is never left orphaned and listening; :meth:`MeshcatServer.close` stops it earlier.

    Args:
        port: web port 1..65535; the first free one from 7000 when ``None``.
        zmq_url: ZeroMQ URL to bind; the first free ``tcp://<host>:6000+`` when ``None``.
        timeout: seconds to wait for the server to report its URLs.
        host: interface the server listens on; the loopback only by default (``"0.0.0.0"``: all).

    Raises:
        InvalidInput: a port outside 1..65535, an empty host.
        ViewerError: the port or URL is taken, the process exits, or it does not start in time.
    """
    port = check_port(port)
    if not isinstance(host, str) or not host.strip():
        raise InvalidInput(f"host must be an interface name or address such as '127.0.0.1', got {host!r}")
    command = [sys.executable, "-u", "-m", "hybrid5dof.viz.server", "--host", host, "--parent-pid", str(os.getpid())]
    if port is not None:
        command += ["--port", str(port)]
    if zmq_url is not None:
        command += ["--zmq-url", zmq_url]
    process = subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, start_new_session=True
    )
    lines: queue.Queue[str] = queue.Queue()
    # a reader thread, because select() on a buffered pipe misses lines already read ahead
    threading.Thread(target=_forward_lines, args=(process.stdout, lines), daemon=True).start()
    found: dict[str, str] = {}
    deadline = time.monotonic() + timeout
    while "web_url" not in found:
        try:
            line = lines.get(timeout=max(0.0, deadline - time.monotonic()))
        except queue.Empty:
            MeshcatServer(process, "", "").close()
            raise ViewerError(f"the meshcat server did not start within {timeout} s") from None
        if not line:  # end of output: the process exited
            raise ViewerError(f"the meshcat server exited (code {process.wait()}) before serving")
        key, _, value = line.strip().partition("=")
        if key == "error":
            MeshcatServer(process, "", "").close()
            raise ViewerError(f"cannot start the meshcat server: {value}")
        found[key] = value
    return MeshcatServer(process, found["zmq_url"], found["web_url"])


def connect(zmq_url: str, timeout: float = 3.0) -> meshcat.Visualizer:
    """Join a running meshcat server.

    Args:
        zmq_url: the server's ZeroMQ URL, e.g. ``tcp://127.0.0.1:6000``.
        timeout: seconds to wait for the server's answer (also the limit on every later
            command, so that a server that dies does not hang the client).

    Raises:
        ViewerError: no server answered at ``zmq_url`` within ``timeout``.
    """
    probe: zmq.Socket[bytes] = zmq.Context.instance().socket(zmq.REQ)
    probe.setsockopt(zmq.LINGER, 0)
    try:
        probe.connect(zmq_url)
        probe.send(b"url")
        answered = probe.poll(int(timeout * 1000), zmq.POLLIN)
    except zmq.ZMQError as exc:
        raise ViewerError(f"invalid meshcat ZeroMQ URL {zmq_url!r}: {exc}") from exc
    finally:
        probe.close()
    if not answered:
        raise ViewerError(
            f"no meshcat server answered at {zmq_url} within {timeout} s; "
            "start one (`meshcat-server`, or `hybrid5dof view` without --zmq-url)"
        )
    with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints its URL; callers print it themselves
        viewer = meshcat.Visualizer(zmq_url=zmq_url)
    viewer.window.zmq_socket.setsockopt(zmq.RCVTIMEO, int(timeout * 1000))
    return viewer


class LiveViewer:
    """The robot in a live meshcat server (started here, or joined with ``zmq_url``).

    Args:
        robot: any Robot with a visual model; the whole hybrid machine when ``None``.
        zmq_url: join this server instead of starting one.
        port: web port of the server started here (1..65535).
        timeout: seconds allowed for starting/joining and for each command.
        host: interface the server started here listens on (the loopback by default).

    Raises:
        InvalidInput: a port outside 1..65535.
        ViewerError: see :func:`start_server` and :func:`connect`.
    """

    def __init__(self, robot: Robot | None = None, *, zmq_url: str | None = None, port: int | None = None,
                 timeout: float = 5.0, host: str = LOCALHOST) -> None:
        self.server = start_server(port, host=host) if zmq_url is None else None
        try:
            self.viewer = connect(zmq_url or self.server.zmq_url, timeout)  # type: ignore[union-attr]
            self.scene = self._guard(RobotScene, robot, self.viewer)
        except BaseException:
            self.close()
            raise
        self.url: str = self.server.web_url if self.server is not None else str(self.viewer.url())
        self._framed = False

    def _guard(self, func: Any, *args: Any) -> Any:
        try:
            return func(*args)
        except zmq.ZMQError as exc:
            raise ViewerError(f"the meshcat server stopped answering: {exc}") from exc

    def _frame(self, qs: np.ndarray) -> None:
        if not self._framed:
            self._guard(self.scene.frame_camera, *self.scene.motion_bounds(qs))
            self._framed = True

    def show(self, q: Any) -> None:
        """Show the robot at configuration ``q`` (nq,)."""
        q = self.scene.robot.check_q(q)
        self._frame(q[None])
        self._guard(self.scene.display, q)

    def play(self, t: Any, qs: Any, fps: float = 30.0, max_frames: int = 900) -> None:
        """Send an animation of joint samples ``qs`` (N, nq) at times ``t`` (N,) [s]; it plays in the browser."""
        qs = np.asarray(qs, dtype=float)
        idx, clip_fps = frame_indices(t, fps, max_frames)
        self._frame(qs[idx])
        self._guard(animate, self.scene, qs[idx], clip_fps)

    def close(self) -> None:
        """Stop the server if it was started here."""
        if self.server is not None:
            self.server.close()

    def __enter__(self) -> LiveViewer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
