"""Issue 16, class 10: messages that tell what to do, and figures of different runs told apart.

* ``export_html`` of another robot's History without ``robot=`` says to pass it (a History read
  back from NPZ has no robot object, only its name in the metadata).
* Plot titles name a perturbed plant (``--mass-error``), so figures of two runs differ in the title.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hybrid5dof import plots
from hybrid5dof.errors import InvalidInput


def _history(nv=5, metadata=None):
    from hybrid5dof.history import History

    n = 4
    t = np.linspace(0.0, 0.03, n)
    q = np.tile(np.linspace(0.1, 0.5, nv), (n, 1))
    zeros = np.zeros((n, nv))
    return History(t=t, q=q, qd=zeros, qdd=zeros, tau=zeros, q_ref=q, qd_ref=zeros, qdd_ref=zeros,
                   tool_pose=np.tile(np.eye(4), (n, 1, 1)), units=["rad"] * nv,
                   metadata={"trajectory": "saddle", "controller": "computed torque", **(metadata or {})})


@pytest.mark.parametrize(("nv", "metadata", "message"), [
    (6, {"robot": "ur5"}, "simulated on the robot 'ur5'.*pass robot=<the Robot it ran on>"),
    (6, {}, r"must be a finite \(4, 5\) array.*got shape \(4, 6\).*pass robot=<the Robot it ran on>"),
])
def test_export_html_of_another_robot_says_to_pass_it(tmp_path, nv, metadata, message):
    from hybrid5dof.viz import export_html

    with pytest.raises(InvalidInput, match=message):
        export_html(_history(nv, metadata), tmp_path / "run.html")
    assert not (tmp_path / "run.html").exists()


@pytest.fixture
def titles(monkeypatch):
    """The titles of every figure the plot functions save (kept instead of written)."""
    kept: list[str] = []

    def keep(fig, path):
        texts = [ax.get_title() for ax in fig.axes] + [text.get_text() for text in fig.texts]
        if getattr(fig, "_suptitle", None) is not None:
            texts.append(fig._suptitle.get_text())
        kept.append(" | ".join(t for t in texts if t))
        import matplotlib.pyplot as plt

        plt.close(fig)
        return Path(path)

    monkeypatch.setattr(plots, "_save", keep)
    return kept


@pytest.mark.parametrize(("metadata", "named"), [
    ({"mass_error": 0.2, "plant": "link masses and inertias ×1.2 (controller nominal)"}, "plant mass error +20%"),
    ({"mass_error": -0.35}, "plant mass error -35%"),
    ({"plant": "ur5 (perturbed plant)"}, "(plant: ur5 (perturbed plant))"),
])
def test_titles_name_a_perturbed_plant(metadata, named):
    assert named in plots._title(_history(metadata=metadata))
    assert plots._title(_history(metadata={"plant": "nominal model"})) == "saddle — computed torque"
    assert plots._title(_history(metadata={"mass_error": 0.0})) == "saddle — computed torque"


@pytest.mark.parametrize("plot", ["plot_joint_tracking", "plot_efforts"])
def test_the_figures_carry_the_plant_in_their_title(tmp_path, titles, plot):
    getattr(plots, plot)(_history(metadata={"mass_error": 0.2}), tmp_path / "f.png")
    assert "saddle — computed torque (plant mass error +20%)" in titles[-1]
