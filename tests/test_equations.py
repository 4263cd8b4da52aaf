"""``hybrid5dof equations``: the generated document is complete, well-formed and compiles with pdflatex."""

from __future__ import annotations

import re
import shutil
import subprocess

import pytest

from hybrid5dof import InvalidInput
from hybrid5dof.cli import main

pytest.importorskip("sympy")
from hybrid5dof.machines.hybrid5dof.symbolic.document import equations_document


@pytest.fixture(scope="module")
def latex() -> str:
    return equations_document("latex", simplify=False)


def _balanced(text: str) -> bool:
    depth = 0
    for char in re.sub(r"\\[{}]", "", text):
        depth += (char == "{") - (char == "}")
        if depth < 0:
            return False
    return depth == 0


def test_latex_document_has_every_entry_and_is_balanced(latex):
    assert latex.startswith("\\documentclass") and latex.rstrip().endswith("\\end{document}")
    for i in range(1, 6):
        for j in range(i, 6):
            assert f"M_{{{i}{j}}} = " in latex
        assert f"g_{{{i}}} = " in latex and f"(C\\dot q)_{{{i}}} = " in latex
    for name in ("T_{14}", "T_{24}", "T_{34}", "X_1", "X_2", "\\Delta M_{11}", "\\Delta M_{22}"):
        assert f"{name} = " in latex
    assert _balanced(latex)
    assert latex.count("\\begin{multline*}") == latex.count("\\end{multline*}")
    assert latex.count("\\[") == latex.count("\\]")
    # every inertial parameter the dynamics depend on is named (link 5's full tensor, the legs, gravity)
    for name in ("m_{5}", "mx_{5}", "Jxy_{5}", "Jzz_{2}", "Ia_{3}", "m_{leg}", "Izz_{block}", "Ia_{screw}", "g"):
        assert name in latex
    assert not re.search(r"[^\x00-\x7f]", latex), "pdflatex's default fonts lack non-ASCII glyphs"


def test_markdown_document_carries_the_same_equations(latex):
    markdown = equations_document("markdown", simplify=False)
    assert markdown.startswith("# Hybrid 5-DOF machine")
    equations = re.findall(r"^(M_\{\d\d\}) = ", markdown, flags=re.M)
    assert len(equations) == 15


@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="pdflatex is not installed")
def test_latex_document_compiles(latex, tmp_path):
    source = tmp_path / "equations.tex"
    source.write_text(latex)
    result = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", source.name], cwd=tmp_path,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stdout[-2000:]
    assert (tmp_path / "equations.pdf").stat().st_size > 10_000


def test_cli_writes_the_file(tmp_path, capsys):
    out = tmp_path / "eq.md"
    assert main(["equations", "--format", "markdown", "--no-simplify", "--out", str(out)]) == 0
    assert "## Mass matrix" in out.read_text()
    assert "wrote" in capsys.readouterr().err


def test_unknown_format_is_refused():
    with pytest.raises(InvalidInput, match="format must be one of"):
        equations_document("html")
