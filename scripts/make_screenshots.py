"""Regenerate the documentation images in docs/images/.

* ``machine.png`` — the whole machine at a characteristic configuration, rendered from the
  exported standalone HTML in headless Chromium (the same path users get).
* ``saddle.png`` — the saddle path's joint motion half-way (t = 6 s) with its tool path.
* ``demo_<plot>.png`` — copies of the demo's matplotlib figures (hybrid5dof.plots) of a
  short computed-torque run on the saddle path; skipped with a message if unavailable.

    .venv/bin/python scripts/make_screenshots.py [OUT_DIR]
"""

from __future__ import annotations

import shutil
import sys
import tempfile
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from hybrid5dof.viz import export_html, export_scene_html, find_chromium, screenshot

#: φ1 = 0.8 m along the rails, turntable at 20°, ram 0.7 m down, wrist turned.
CHARACTERISTIC_Q = np.array([0.8, np.radians(20.0), 0.7, np.radians(30.0), np.radians(40.0)])


def _saddle_samples() -> SimpleNamespace | None:
    try:
        from hybrid5dof import trajectory
    except ImportError as exc:
        print(f"skipping saddle.png: hybrid5dof.trajectory unavailable ({exc})")
        return None
    path = trajectory.saddle()
    t = path.times(1.0 / 30.0)
    return SimpleNamespace(t=t, q=path.joint(t).q, tool_ref=path.task(t).p, robot_name="saddle path (joint motion)")


def _demo_plots(out: Path) -> list[Path]:
    try:
        from hybrid5dof import control, plots, trajectory
        from hybrid5dof.robot import load
        from hybrid5dof.simulation import simulate
    except ImportError as exc:
        print(f"skipping demo plots: {exc}")
        return []
    robot = load()
    history = simulate(robot, trajectory.saddle(), control.ComputedTorque(robot), dt=2e-3)
    with tempfile.TemporaryDirectory() as tmp:
        written = []
        for figure in plots.save_all(history, tmp):
            target = out / f"demo_{figure.stem}.png"
            shutil.copyfile(figure, target)
            written.append(target)
    return written


def main(out_dir: str = "docs/images") -> int:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    if find_chromium() is None:
        print("no Chromium found: cannot render the 3D screenshots (set HYBRID5DOF_CHROMIUM)", file=sys.stderr)
        return 1
    with tempfile.TemporaryDirectory() as tmp:
        html = export_scene_html(CHARACTERISTIC_Q, Path(tmp) / "machine.html", title="hybrid5dof")
        print(screenshot(html, out / "machine.png", fragment="gui=0&panel=0", size=(1280, 800)))
        samples = _saddle_samples()
        if samples is not None:
            html = export_html(samples, Path(tmp) / "saddle.html")
            print(screenshot(html, out / "saddle.png", fragment="t=6&gui=0", size=(1280, 800)))
    for path in _demo_plots(out):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
