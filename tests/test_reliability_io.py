"""Issue 16, class 1: one output rule for every writer, a named error naming the path, no traceback.

The rule (hybrid5dof._io): a directory named as an output is created with its parents; a file is
only written into an existing directory (its parents are never created); every failure is an
``OutputError`` (an ``OSError`` and a ``Hybrid5dofError``) naming the path; the CLI prints one
line ``hybrid5dof <cmd>: error: cannot …`` and exits with 2.

Tests run as root, where permissions do not stop writes: the unwritable cases are a path under a
regular file, a directory where the file should go, a missing parent, and ``/sys`` (read-only even
for root).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers import BAD_OUTPUT_CASES, bad_output_paths

from hybrid5dof import _io
from hybrid5dof.errors import Hybrid5dofError, OutputError

#: sysfs refuses new files even to root (Linux).
_SYS_READ_ONLY = Path("/sys/kernel").is_dir()


def _history():
    """A three-sample History of a five-joint robot built by hand (no simulation)."""
    from hybrid5dof.history import History

    n, nv = 3, 5
    t = np.linspace(0.0, 0.02, n)
    q = np.tile([0.6, 0.1, 0.6, 0.0, 0.0], (n, 1))
    poses = np.tile(np.eye(4), (n, 1, 1))
    zeros = np.zeros((n, nv))
    return History(t=t, q=q, qd=zeros, qdd=zeros, tau=zeros, q_ref=q, qd_ref=zeros, qdd_ref=zeros,
                   tool_pose=poses, joint_names=["phi1", "phi2", "phi3", "phi4", "phi5"],
                   units=["m", "rad", "m", "rad", "rad"], metadata={"trajectory": "t", "controller": "c"})


def _csv(path):
    return _history().to_csv(path)


def _npz(path):
    return _history().to_npz(path)


def _figure(path):
    from hybrid5dof import plots

    return plots.plot_tracking_errors(_history(), path)


def _workspace_plot(path):
    from hybrid5dof.workspace_plot import plot_workspace

    return plot_workspace(np.random.default_rng(0).random((50, 3)), path)


def _text(path):
    return _io.write_text(path, "hello", "the note")


WRITERS = {"History.to_csv": (_csv, ".csv"), "History.to_npz": (_npz, ".npz"), "plots figure": (_figure, ".png"),
           "plot_workspace": (_workspace_plot, ".png"), "_io.write_text": (_text, ".txt")}


@pytest.mark.parametrize("case", BAD_OUTPUT_CASES)
@pytest.mark.parametrize("writer", list(WRITERS))
def test_every_file_writer_raises_output_error_naming_the_path(tmp_path, writer, case):
    function, suffix = WRITERS[writer]
    path, reason = bad_output_paths(tmp_path, suffix)[case]
    with pytest.raises(OutputError, match=reason) as info:
        function(path)
    assert str(path) in str(info.value)
    assert isinstance(info.value, OSError) and isinstance(info.value, Hybrid5dofError)
    assert not (tmp_path / "missing").exists()  # the rule: a file's missing parent is never created


@pytest.mark.skipif(not _SYS_READ_ONLY, reason="needs the read-only /sys")
@pytest.mark.parametrize("writer", ["History.to_csv", "History.to_npz", "_io.write_text"])
def test_a_read_only_location_is_an_output_error(writer):
    function, suffix = WRITERS[writer]
    with pytest.raises(OutputError, match=f"/sys/h16_out{suffix}"):
        function(Path(f"/sys/h16_out{suffix}"))


@pytest.mark.parametrize("writer", list(WRITERS))
def test_every_file_writer_writes_into_an_existing_directory(tmp_path, writer):
    function, suffix = WRITERS[writer]
    written = Path(function(tmp_path / f"out{suffix}"))
    assert written.is_file() and written.stat().st_size > 0 and written.parent == tmp_path


def test_npz_path_is_the_file_written(tmp_path):
    """numpy appends .npz to other names: the returned path must be the file that exists."""
    written = _npz(tmp_path / "run.data")
    assert written == tmp_path / "run.data.npz" and written.is_file()


def test_directory_outputs_are_created_with_their_parents(tmp_path, monkeypatch):
    from hybrid5dof import plots

    def save(fig, path):  # no PNG encoding (slow): the directory rule is what is tested
        import matplotlib.pyplot as plt

        plt.close(fig)
        return _io.write_text(path, "figure", "the figure")

    monkeypatch.setattr(plots, "_save", save)
    out = tmp_path / "a" / "b" / "figures"
    files = plots.save_all(_history(), out)
    assert out.is_dir() and len(files) >= 3 and all(Path(f).parent == out for f in files)


@pytest.mark.parametrize("make", ["under a file", "a file"])
def test_a_directory_output_that_cannot_be_created_is_an_output_error(tmp_path, make):
    from hybrid5dof import plots

    blocker = tmp_path / "a_file"
    blocker.write_text("in the way")
    out = blocker / "figures" if make == "under a file" else blocker
    with pytest.raises(OutputError, match="cannot create the figure directory") as info:
        plots.save_all(_history(), out)
    assert str(out) in str(info.value)


def test_export_html_follows_the_rule_before_rendering(tmp_path):
    from hybrid5dof.viz import export_html

    with pytest.raises(OutputError, match="does not exist"):
        export_html(np.array([0.6, 0.1, 0.6, 0.0, 0.0]), tmp_path / "missing" / "page.html")
    with pytest.raises(OutputError, match="is a directory"):
        export_html(_history(), tmp_path)
