"""HTML/JS appended to exported pages: URL-fragment time seeking and the effort panel.

The panel is plain HTML over the 3D canvas (it works in any static page, no server):
per animation frame it shows the time and, for each channel (joint efforts, screw
forces, ...), the value with its unit and a bar whose length is |value| / max |value|
over the run (orange for positive, blue for negative). It follows the animation time
whether playing, paused or scrubbed.

Fragment keys (``page.html#t=2.5&panel=0``): ``t`` stops the animation at that time
[s, the History's clock]; ``panel=0`` hides the panel; ``gui=0`` hides meshcat's controls.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["Channel", "overlay_html"]


@dataclass(frozen=True)
class Channel:
    """One row of the effort panel.

    Attributes:
        label: row name (e.g. ``"τ1"``).
        unit: unit text (e.g. ``"N"``).
        values: one value per animation frame, shape (n_frames,).
    """

    label: str
    unit: str
    values: np.ndarray


_SCRIPT = """
<div id="h5-panel" style="position:absolute; left:12px; bottom:12px; padding:8px 10px;
  background:rgba(255,255,255,0.85); border:1px solid #999; border-radius:6px;
  font:12px/1.35 monospace; color:#222; min-width:290px; display:none"></div>
<script>
(function () {
  var DATA = __DATA__;
  var params = {};
  location.hash.replace(/^#/, "").split("&").forEach(function (kv) {
    var pair = kv.split("=");
    if (pair[0]) params[decodeURIComponent(pair[0])] = decodeURIComponent(pair[1] || "");
  });
  var animator = viewer.animator;
  if (params.t !== undefined && animator.actions.length > 0) {
    animator.play();
    animator.seek(parseFloat(params.t) - DATA.t0);
    animator.pause();
  }
  if (params.gui === "0") viewer.gui.domElement.style.display = "none";
  var panel = document.getElementById("h5-panel");
  if (params.panel === "0" || (DATA.channels.length === 0 && !DATA.title)) return;
  panel.style.display = "block";
  function fmt(v, scale) {
    if (Math.abs(v) <= 1e-9 * scale) v = 0;  // rounding noise of an effort that is really zero
    return (v >= 0 ? "+" : "") + v.toPrecision(4);
  }
  function draw() {
    var time = animator.actions.length > 0 ? animator.actions[0].time : 0;
    var k = Math.max(0, Math.min(DATA.n - 1, Math.round(time * DATA.fps)));
    var html = "<b>" + DATA.title + "</b><br>t = " + (DATA.t0 + time).toFixed(3) + " s";
    DATA.channels.forEach(function (ch) {
      var v = ch.values[k], width = ch.scale > 0 ? Math.round(90 * Math.abs(v) / ch.scale) : 0;
      html += "<br><span style='display:inline-block;width:34px'>" + ch.label + "</span>" +
        "<span style='display:inline-block;width:120px;text-align:right'>" +
        fmt(v, ch.scale) + " " + ch.unit + "</span> " +
        "<span style='display:inline-block;height:9px;width:" + width + "px;background:" +
        (v >= 0 ? "#e07b00" : "#2d6cdf") + "'></span>";
    });
    panel.innerHTML = html;
    requestAnimationFrame(draw);
  }
  draw();
})();
</script>
"""


def overlay_html(title: str, t0: float, fps: float, channels: Sequence[Channel]) -> str:
    """The markup and script appended to an exported page.

    Args:
        title: panel heading (robot / trajectory name).
        t0: History time of animation frame 0 [s].
        fps: animation frames per second (frame k is at t0 + k / fps).
        channels: panel rows, all with the same number of frames.
    """
    n = len(channels[0].values) if channels else 1
    data = {
        "title": title.replace("<", "&lt;"),
        "t0": float(t0),
        "fps": float(fps),
        "n": int(n),
        "channels": [
            {
                "label": ch.label,
                "unit": ch.unit,
                "values": [float(f"{v:.5g}") for v in np.asarray(ch.values, dtype=float)],
                "scale": float(np.max(np.abs(ch.values))) if len(ch.values) else 0.0,
            }
            for ch in channels
        ],
    }
    return _SCRIPT.replace("__DATA__", json.dumps(data).replace("</", "<\\/"))
