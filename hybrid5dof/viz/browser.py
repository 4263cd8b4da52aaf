"""Screenshots of exported HTML scenes in headless Chromium (software WebGL, no display).

Used by ``scripts/make_screenshots.py`` and the browser tests. The browser runs with a
fresh profile directory, no network services and SwiftShader WebGL, so it works on
servers and CI runners without a GPU or an X display.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

from .._io import output_file, writing
from ..errors import InvalidInput, ViewerError

__all__ = ["CHROMIUM_ENV", "find_chromium", "screenshot"]

#: Environment variable naming the Chromium/Chrome executable to use.
CHROMIUM_ENV = "HYBRID5DOF_CHROMIUM"
_CANDIDATES = ("/usr/bin/chromium", "chromium", "chromium-browser", "google-chrome", "google-chrome-stable")


def find_chromium() -> str | None:
    """Path of a Chromium/Chrome executable, or ``None``.

    ``$HYBRID5DOF_CHROMIUM``, when set, is the only candidate (so a wrong value is noticed).
    """
    override = os.environ.get(CHROMIUM_ENV)
    for candidate in (override,) if override else _CANDIDATES:
        found = shutil.which(candidate)
        if found:
            return found
    return None


def screenshot(
    html_path: str | os.PathLike[str],
    png_path: str | os.PathLike[str],
    *,
    size: tuple[int, int] = (1280, 800),
    fragment: str = "",
    wait_ms: int = 3000,
    timeout: float = 60.0,
) -> Path:
    """Render a local HTML file in headless Chromium and save a PNG screenshot.

    Args:
        html_path: the page (a file; opened as ``file://``).
        png_path: where to write the PNG.
        size: window size (width, height) in pixels.
        fragment: URL fragment without ``#`` (the exported pages read ``t=<seconds>``).
        wait_ms: virtual time given to the page's scripts before the capture [ms].
        timeout: wall-clock limit for the browser process [s].

    Returns:
        The PNG path.

    Raises:
        ViewerError: no Chromium, the browser failed or timed out, or wrote no image.
        InvalidInput: the HTML file does not exist or the size is not positive.
        OutputError: ``png_path`` cannot be written (its directory must exist).
    """
    html = Path(html_path).resolve()
    if not html.is_file():
        raise InvalidInput(f"no HTML file at {html}")
    if min(size) <= 0:
        raise InvalidInput(f"window size must be positive, got {size}")
    chromium = find_chromium()
    if chromium is None:
        raise ViewerError(f"no Chromium found (tried ${CHROMIUM_ENV} and {', '.join(_CANDIDATES)})")
    png = output_file(Path(png_path).resolve(), "the screenshot")  # into an existing directory (hybrid5dof._io)
    with writing(png, "the screenshot"):
        png.unlink(missing_ok=True)
    url = html.as_uri() + (f"#{fragment}" if fragment else "")
    with tempfile.TemporaryDirectory(prefix="hybrid5dof-chromium-") as profile:
        command = [
            chromium,
            "--headless",
            "--no-sandbox",
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-default-apps",
            "--no-first-run",
            "--hide-scrollbars",
            f"--user-data-dir={profile}",
            f"--window-size={size[0]},{size[1]}",
            f"--virtual-time-budget={wait_ms}",
            f"--screenshot={png}",
            url,
        ]
        try:
            result = subprocess.run(command, capture_output=True, text=True, timeout=timeout, check=False)
        except subprocess.TimeoutExpired as exc:
            raise ViewerError(f"Chromium did not finish the screenshot of {html.name} within {timeout} s") from exc
    if not png.is_file() or png.stat().st_size == 0:
        tail = (result.stderr or "").strip().splitlines()[-5:]
        raise ViewerError(f"Chromium (exit code {result.returncode}) wrote no screenshot of {html.name}: {tail}")
    return png
