"""The exported HTML rendered by a real headless Chromium (software WebGL).

The machine must be drawn (foreground share plausible, the URDF's part colours present),
two animation times must give different pictures (the ram moved), and the effort panel
must appear when asked for. Without Chromium the tests skip, unless
HYBRID5DOF_REQUIRE_BROWSER=1 (CI), where a missing browser is a failure.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from PIL import Image

from hybrid5dof.viz import export_html, find_chromium, screenshot

URDF = Path(__file__).resolve().parents[1] / "robot" / "hybrid5dof.urdf"
SIZE = (640, 400)
# the exported page's CSS background: linear-gradient(#fbfbfd, #c9d1dc)
BG_TOP, BG_BOTTOM = np.array([0xFB, 0xFB, 0xFD], float), np.array([0xC9, 0xD1, 0xDC], float)


@pytest.fixture(scope="module")
def chromium() -> str:
    path = find_chromium()
    if path is None:
        if os.environ.get("HYBRID5DOF_REQUIRE_BROWSER") == "1":
            pytest.fail("HYBRID5DOF_REQUIRE_BROWSER=1 but no Chromium was found (set HYBRID5DOF_CHROMIUM)")
        pytest.skip("no Chromium found; install chromium or set HYBRID5DOF_CHROMIUM")
    return path


def _urdf_colours() -> dict[str, np.ndarray]:
    """Material name → RGB in 0..255, read from the URDF itself."""
    root = ET.parse(URDF).getroot()
    return {
        m.get("name", ""): 255 * np.array([float(v) for v in m.find("color").get("rgba").split()[:3]])  # type: ignore[union-attr]
        for m in root.findall("material")
    }


@pytest.fixture(scope="module")
def page(tmp_path_factory: pytest.TempPathFactory, chromium: str) -> dict[str, np.ndarray]:
    """Screenshots at t = 0 and t = 2 s of a stand-in History with a large motion."""
    t = np.linspace(0.0, 2.0, 201)
    s = t / 2.0
    q = np.column_stack([0.2 + 1.2 * s, -0.4 + 0.8 * s, 0.3 + 0.6 * s, 2.0 * s, s])
    tau = np.column_stack([np.full_like(t, 1500.0), 40 * np.sin(3 * t), 900 + 0 * t, np.cos(t), -np.sin(t)])
    history = SimpleNamespace(t=t, q=q, tau=tau, screw_forces=tau[:, :2], tool_ref=None, robot_name="stand-in")
    out = tmp_path_factory.mktemp("browser")
    html = export_html(history, out / "anim.html")
    images = {}
    for name, fragment in (("t0", "t=0&panel=0&gui=0"), ("t2", "t=2&panel=0&gui=0"), ("t2_panel", "t=2&gui=0")):
        png = screenshot(html, out / f"{name}.png", fragment=fragment, size=SIZE)
        images[name] = np.asarray(Image.open(png).convert("RGB"), dtype=float)
    return images


def _foreground(image: np.ndarray, threshold: float = 60.0) -> np.ndarray:
    rows = np.linspace(0.0, 1.0, image.shape[0])[:, None]
    background = BG_TOP + (BG_BOTTOM - BG_TOP) * rows
    return np.abs(image - background[:, None, :]).max(axis=2) > threshold


def _matches(image: np.ndarray, rgb: np.ndarray) -> np.ndarray:
    """Pixels of the material's hue: same chromaticity (lighting only scales brightness)."""
    pixel_dir = image / (np.linalg.norm(image, axis=2, keepdims=True) + 1e-9)
    colour_dir = rgb / np.linalg.norm(rgb)
    brightness = np.linalg.norm(image, axis=2) / np.linalg.norm(rgb)
    return (pixel_dir @ colour_dir > 0.995) & (brightness > 0.35) & (brightness < 1.6)


def test_screenshot_is_the_requested_size(page: dict[str, np.ndarray]) -> None:
    assert page["t0"].shape == (SIZE[1], SIZE[0], 3)


def test_machine_is_drawn(page: dict[str, np.ndarray]) -> None:
    for image in (page["t0"], page["t2"]):
        share = _foreground(image).mean()
        assert 0.03 < share < 0.6, f"foreground share {share:.3f}"


def test_part_colours_from_the_urdf_are_present(page: dict[str, np.ndarray]) -> None:
    colours = _urdf_colours()
    # big, saturated parts that are visible from the default camera at every configuration
    for material, min_pixels in (("ram_green", 400), ("carriage_navy", 30), ("nut_orange", 10), ("wrist_purple", 10)):
        count = int(_matches(page["t0"], colours[material]).sum())
        assert count >= min_pixels, f"{material}: {count} pixels of its colour"
    # a colour of no part is absent (the check can fail)
    assert int(_matches(page["t0"], np.array([255.0, 0.0, 255.0])).sum()) < 5


def test_two_animation_times_differ(page: dict[str, np.ndarray]) -> None:
    changed = (np.abs(page["t0"] - page["t2"]).max(axis=2) > 40).mean()
    assert changed > 0.005, f"only {changed:.4f} of the pixels changed"
    green = _urdf_colours()["ram_green"]
    centroids = [np.argwhere(_matches(page[k], green)).mean(axis=0) for k in ("t0", "t2")]
    # φ1 moves the ram 1.2 m along the rails: its image moves by many pixels
    assert np.linalg.norm(centroids[0] - centroids[1]) > 15


def test_effort_panel_is_drawn_when_asked(page: dict[str, np.ndarray]) -> None:
    corner = (slice(SIZE[1] // 2, SIZE[1]), slice(0, SIZE[0] // 2))  # the panel sits bottom-left
    differs = (np.abs(page["t2_panel"][corner] - page["t2"][corner]).max(axis=2) > 40).mean()
    assert differs > 0.02
