"""Export the whole machine and the saddle motion as standalone HTML pages (open them offline).

    python examples/view_machine.py [OUT_DIR]

Writes ``machine.html`` (a still configuration) and ``saddle.html`` (the saddle path's
joint motion with play controls and the tool path). For a live viewer run
``hybrid5dof view --trajectory saddle`` and open the printed URL.
"""

from __future__ import annotations

import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from hybrid5dof import trajectory
from hybrid5dof.viz import export_html, export_scene_html


def main(out_dir: str = "out/view") -> None:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)  # the exports write files into an existing directory
    q = np.array([0.8, np.radians(20.0), 0.7, np.radians(30.0), np.radians(40.0)])
    print(export_scene_html(q, out / "machine.html"))
    saddle = trajectory.saddle()
    t = saddle.times(1.0 / 30.0)
    motion = SimpleNamespace(t=t, q=saddle.joint(t).q, tool_ref=saddle.task(t).p, robot_name="saddle")
    print(export_html(motion, out / "saddle.html"), "(append #t=6 to the URL to stop at t = 6 s)")


if __name__ == "__main__":
    main(*sys.argv[1:])
