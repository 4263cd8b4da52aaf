"""An in-process meshcat "window" that records the scene instead of sending it to a server.

``meshcat.Visualizer(window=SceneRecorder())`` behaves like a visualizer connected to a
meshcat server (Pinocchio's ``MeshcatVisualizer`` drives it unchanged), but every command
is kept in a scene tree with the server's own semantics (``set_object`` resets the
node's properties, ``delete`` drops a sub-tree, the last ``set_transform`` wins). Its
``get_scene()`` — what ``Visualizer.static_html()`` calls — returns one self-contained
HTML page: meshcat's viewer JavaScript is inlined and the commands are embedded as
base64 msgpack and decoded *synchronously*, in order, so that scripts appended after
them (time seeking, the effort panel) run on a complete scene. No server, no port, no
network: exporting works on any machine and in tests.
"""

from __future__ import annotations

import base64
from pathlib import Path
from typing import Any

import meshcat
import umsgpack

__all__ = ["VIEWER_JS_PATH", "SceneRecorder", "offline_visualizer"]

#: meshcat's bundled viewer (three.js + msgpack + dat.gui), inlined into every page.
VIEWER_JS_PATH = Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js"

_PAGE = """<!DOCTYPE html>
<html>
<head><meta charset="utf-8"><title>{title}</title>
<style>
body {{ margin: 0; background: linear-gradient(#fbfbfd, #c9d1dc); }}
#meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}
</style>
</head>
<body>
<div id="meshcat-pane"></div>
<script>
{viewer_js}
</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
(function () {{
  var commands = [{commands}];
  for (var i = 0; i < commands.length; i++) {{
    var raw = atob(commands[i]);
    var bytes = new Uint8Array(raw.length);
    for (var j = 0; j < raw.length; j++) bytes[j] = raw.charCodeAt(j);
    viewer.handle_command_bytearray(bytes);
  }}
}})();
</script>
{extra}
</body>
</html>
"""


class _Node(dict):  # type: ignore[type-arg,unused-ignore]
    """A node of the recorded scene tree: children by name plus the node's last commands."""

    def __init__(self) -> None:
        super().__init__()
        self.object: bytes | None = None
        self.transform: bytes | None = None
        self.properties: list[bytes] = []
        self.animation: bytes | None = None

    def find(self, path: list[str]) -> _Node:
        node = self
        for name in path:
            node = node.setdefault(name, _Node())
        return node

    def walk(self) -> Any:
        yield self
        for child in self.values():
            yield from child.walk()


class SceneRecorder:
    """A meshcat window stand-in that records commands; see the module docstring."""

    def __init__(self) -> None:
        self.tree = _Node()
        self.web_url = "(offline scene recorder: no server)"
        self.zmq_url = ""
        self.commands_received = 0

    def send(self, command: Any) -> None:
        """Record one meshcat command (anything with ``lower()`` → dict with ``type``/``path``)."""
        data = command.lower()
        kind = data["type"]
        path = [p for p in data.get("path", "").split("/") if p]
        packed = umsgpack.packb(data)
        self.commands_received += 1
        if kind == "set_object":
            node = self.tree.find(path)
            node.object, node.properties = packed, []
        elif kind == "set_transform":
            self.tree.find(path).transform = packed
        elif kind == "set_property":
            self.tree.find(path).properties.append(packed)
        elif kind == "set_animation":
            self.tree.find(path).animation = packed
        elif kind == "delete":
            if not path:
                self.tree = _Node()
            else:
                self.tree.find(path[:-1]).pop(path[-1], None)
        # capture_image and other browser-only commands have nothing to record.

    def recorded_commands(self) -> list[bytes]:
        """The msgpack blobs that rebuild the scene, in the server's replay order.

        Animations come last so that every object they target already exists.
        """
        blobs: list[bytes] = []
        animations: list[bytes] = []
        for node in self.tree.walk():
            if node.object is not None:
                blobs.append(node.object)
            blobs.extend(node.properties)
            if node.transform is not None:
                blobs.append(node.transform)
            if node.animation is not None:
                animations.append(node.animation)
        return blobs + animations

    def get_scene(self, extra_html: str = "", title: str = "hybrid5dof") -> str:
        """The standalone HTML page of the recorded scene (what ``static_html()`` returns).

        Args:
            extra_html: markup/scripts appended after the scene is built (it may use ``viewer``).
            title: the page title.
        """
        encoded = ",\n".join(f'"{base64.b64encode(b).decode("ascii")}"' for b in self.recorded_commands())
        viewer_js = VIEWER_JS_PATH.read_text(encoding="utf-8").replace("</script", "<\\/script")
        return _PAGE.format(title=title, viewer_js=viewer_js, commands=encoded, extra=extra_html)

    # -- the rest of meshcat's ViewerWindow interface -------------------------------------
    def open(self) -> SceneRecorder:
        """No browser to open: the scene is only recorded."""
        return self

    def wait(self) -> str:
        """Nothing to wait for."""
        return "ok"

    def get_image(self) -> Any:
        """Images need a browser: use :func:`hybrid5dof.viz.browser.screenshot` on the export."""
        from ..errors import ViewerError

        raise ViewerError("an offline scene has no browser to capture; export it and use viz.browser.screenshot")

    def close(self) -> None:
        """Nothing to close."""


def offline_visualizer() -> meshcat.Visualizer:
    """A ``meshcat.Visualizer`` backed by a fresh :class:`SceneRecorder` (no server)."""
    return meshcat.Visualizer(window=SceneRecorder())
