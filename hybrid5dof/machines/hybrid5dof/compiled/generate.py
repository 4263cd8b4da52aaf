"""Generate :mod:`._generated` (the closed-form dynamics) from the symbolic model; needs sympy.

``python -m hybrid5dof.machines.hybrid5dof.compiled.generate`` rewrites the committed module;
``--check`` only compares (exit status 1 when it differs). The generated functions are plain
Python on float64 arrays (``math`` functions, common subexpressions as locals) that numba compiles;
every physical number comes from the parameter vector ``p`` (:mod:`.layout`), so a new
:class:`~hybrid5dof.Params` needs no regeneration.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

__all__ = ["TARGET", "generate_source", "main"]

TARGET = Path(__file__).with_name("_generated.py")

_HEADER = '''"""Closed-form dynamics of the hybrid machine's serial chain and closed loop (GENERATED: do not edit).

Written by ``python -m hybrid5dof.machines.hybrid5dof.compiled.generate`` from
:mod:`hybrid5dof.machines.hybrid5dof.symbolic.derive`. Inputs: ``q``, ``v``, ``a`` (5,) float64 and the
parameter vector ``p`` (:mod:`hybrid5dof.machines.hybrid5dof.compiled.layout`); outputs are written into
``out``. No friction (the kernels add it). Efforts [N or N·m], masses [kg, kg·m, kg·m²].
"""

# ruff: noqa
import math

__all__ = [{names}]
'''


def _function(name: str, doc: str, args: list[str], exprs: list[Any], targets: list[str], symbols: dict[str, Any]
              ) -> str:
    import sympy as sp
    from sympy.printing.pycode import PythonCodePrinter

    printer = PythonCodePrinter({"fully_qualified_modules": True, "standard": "python3"})
    replacements, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("x"))
    used = set().union(*(e.free_symbols for e in reduced)) | set().union(*(e.free_symbols for _, e in replacements))
    lines = [f"def {name}({', '.join(args)}):", f'    """{doc}"""']
    for source, table in symbols.items():
        for index, symbol in enumerate(table):
            if symbol in used:
                lines.append(f"    {symbol.name} = {source}[{index}]")
    for symbol, expr in replacements:
        lines.append(f"    {symbol} = {printer.doprint(expr)}")
    for target, expr in zip(targets, reduced, strict=True):
        lines.append(f"    {target} = {printer.doprint(expr)}")
    return "\n".join(lines) + "\n"


def _matrix(M: Any, out: str = "out") -> tuple[list[Any], list[str]]:
    exprs, targets = [], []
    for i in range(5):
        for j in range(i, 5):
            exprs.append(M[i, j])
            targets.append(f"{out}[{i}, {j}]" if i == j else f"{out}[{i}, {j}] = {out}[{j}, {i}]")
    return exprs, targets


def generate_source() -> str:
    """The text of :mod:`._generated` (about two seconds of sympy)."""
    import sympy as sp

    from ..symbolic.derive import derive

    model = derive()
    p = [model.p[name] for name in model.p]
    q, dq, ddq = model.q, model.dq, model.ddq
    zero_a = dict.fromkeys(ddq, 0)
    zero_v = dict.fromkeys(dq, 0)
    rnea = list(model.rnea)
    bias = [e.subs(zero_a) for e in rnea]
    gravity = [e.subs(zero_v) for e in bias]
    # the closed loop adds M_extra q̈ + C_extra q̇ (no potential: the nuts move horizontally)
    extra_m, extra_c = model.loop_extra, model.loop_coriolis_extra
    loop_bias = [b + (extra_c * sp.Matrix(dq))[i] for i, b in enumerate(bias)]
    m_exprs, m_targets = _matrix(model.M)
    lm_exprs, lm_targets = _matrix(model.M + extra_m)
    vec = [f"out[{i}]" for i in range(5)]
    functions = [
        ("mass_matrix", "Serial M(q) (5×5, armature included) into out.", ["q", "p", "out"], m_exprs, m_targets,
         {"q": q, "p": p}),
        ("bias", "Serial h(q, v) = C(q, v) v + g(q) (5,) into out.", ["q", "v", "p", "out"], bias, vec,
         {"q": q, "v": dq, "p": p}),
        ("rnea", "Serial τ = M(q) a + h(q, v) (5,) into out.", ["q", "v", "a", "p", "out"], rnea, vec,
         {"q": q, "v": dq, "a": ddq, "p": p}),
        ("gravity", "Serial g(q) (5,) into out.", ["q", "p", "out"], gravity, vec, {"q": q, "p": p}),
        ("mass_bias", "Serial M(q) into M and h(q, v) into h (shared subexpressions).", ["q", "v", "p", "M", "h"],
         _matrix(model.M, "M")[0] + bias, _matrix(model.M, "M")[1] + [f"h[{i}]" for i in range(5)],
         {"q": q, "v": dq, "p": p}),
        ("loop_mass_matrix", "Closed-loop machine's M(q) in φ (5×5) into out.", ["q", "p", "out"], lm_exprs,
         lm_targets, {"q": q, "p": p}),
        ("loop_bias", "Closed-loop machine's h(q, v) in φ (5,) into out.", ["q", "v", "p", "out"], loop_bias, vec,
         {"q": q, "v": dq, "p": p}),
        ("loop_mass_bias", "Closed-loop M(q) into M and h(q, v) into h (shared subexpressions).",
         ["q", "v", "p", "M", "h"], _matrix(model.M + extra_m, "M")[0] + loop_bias,
         _matrix(model.M + extra_m, "M")[1] + [f"h[{i}]" for i in range(5)], {"q": q, "v": dq, "p": p}),
    ]
    bodies = {name: _function(name, doc, args, exprs, targets, symbols)
              for name, doc, args, exprs, targets, symbols in functions}
    names = ", ".join(f'"{name}"' for name in [*bodies, "ct_stage", "ct_stage_perturbed"])
    parts = [_HEADER.format(names=names)]
    parts += ["\n\n" + text for text in bodies.values()]
    parts.append("\n\n" + _stage("ct_stage", "serial chain", bodies["mass_bias"]))
    parts.append("\n\n" + _perturbed_stage(bodies["rnea"], bodies["mass_bias"]))
    return "".join(parts)


_STAGE_HEAD = '''def {name}(i, q, v, cp, p, fc, fp, rq, rqd, rqdd, M, h, a, tau, acc, L, y, rhs):
    """One stage of computed torque on a model equal to the plant ({what}), all in one function.

    a = (q̈d + Kd q̇d + Kp qd) − (Kp q + Kd q̇) at reference row i (cp = [Kp, Kd]); τ = M a + h + τ_f,model;
    M q̈ = τ − h − τ_f,plant solved by LDLᵀ into acc. The closed form is written out here (not
    called): a call per stage cost more than the arithmetic.
    """
    for j in range(5):
        a[j] = (rqdd[i, j] + cp[5 + j] * rqd[i, j] + cp[j] * rq[i, j]) - (cp[j] * q[j] + cp[5 + j] * v[j])
'''

_STAGE_TAIL = '''    for j in range(5):
        s = 0.0
        for k in range(5):
            s += M[j, k] * a[k]
        model_effort = fc[j] * v[j]
        if fc[5 + j] != 0.0:
            model_effort += fc[5 + j] * math.tanh(v[j] / fc[10])
        plant_effort = fp[j] * v[j]
        if fp[5 + j] != 0.0:
            plant_effort += fp[5 + j] * math.tanh(v[j] / fp[10])
        tau[j] = (s + h[j]) + model_effort
        rhs[j] = (tau[j] - h[j]) - plant_effort
    for j in range(5):
        s = M[j, j]  # LDLᵀ: unit L below the diagonal, L·D above it, 1/D on it (no square roots)
        for k in range(j):
            s -= L[j, k] * L[k, j]
        inv = 1.0 / s
        L[j, j] = inv
        for r in range(j + 1, 5):
            s = M[r, j]
            for k in range(j):
                s -= L[r, k] * L[k, j]
            L[j, r] = s
            L[r, j] = s * inv
    for r in range(5):
        s = rhs[r]
        for k in range(r):
            s -= L[r, k] * y[k]
        y[r] = s
    for r in range(4, -1, -1):
        s = y[r] * L[r, r]
        for k in range(r + 1, 5):
            s -= L[k, r] * acc[k]
        acc[r] = s
'''


_PERTURBED_HEAD = '''def ct_stage_perturbed(i, q, v, cp, pc, pp, fc, fp, rq, rqd, rqdd, M, h, a, tau, acc, L, y, rhs):
    """One stage of computed torque on the serial model ``pc`` driving another serial plant ``pp``.

    τ = RNEA_model(q, q̇, a) + τ_f,model, then M_plant q̈ = τ − h_plant − τ_f,plant (LDLᵀ); both closed
    forms are written out here (a call per stage cost more than the arithmetic).
    """
    for j in range(5):
        a[j] = (rqdd[i, j] + cp[5 + j] * rqd[i, j] + cp[j] * rq[i, j]) - (cp[j] * q[j] + cp[5 + j] * v[j])
'''


def _body(text: str, renames: dict[str, str]) -> str:
    """The body of a generated function (def line and docstring dropped), arrays renamed."""
    import re

    body = "\n".join(text.splitlines()[2:])
    for old, new in renames.items():
        body = re.sub(rf"\b{old}\[", f"{new}[", body)
    return body + "\n"


def _perturbed_stage(rnea_text: str, mass_bias_text: str) -> str:
    """Computed torque on one parameter vector, the plant on another: RNEA and M, h written in sequence."""
    friction = '''    for j in range(5):
        model_effort = fc[j] * v[j]
        if fc[5 + j] != 0.0:
            model_effort += fc[5 + j] * math.tanh(v[j] / fc[10])
        tau[j] += model_effort
'''
    tail = _STAGE_TAIL[_STAGE_TAIL.index("    for j in range(5):\n        s = M[j, j]"):]
    plant = '''    for j in range(5):
        plant_effort = fp[j] * v[j]
        if fp[5 + j] != 0.0:
            plant_effort += fp[5 + j] * math.tanh(v[j] / fp[10])
        rhs[j] = (tau[j] - h[j]) - plant_effort
'''
    return (_PERTURBED_HEAD + _body(rnea_text, {"p": "pc", "out": "tau"}) + friction
            + _body(mass_bias_text, {"p": "pp"}) + plant + tail)


def _stage(name: str, what: str, mass_bias_text: str) -> str:
    """A computed-torque stage with the closed form of ``mass_bias_text`` written into its body."""
    lines = mass_bias_text.splitlines()
    body = "\n".join(lines[2:])  # drop the def line and the one-line docstring
    return _STAGE_HEAD.format(name=name, what=what) + body + "\n" + _STAGE_TAIL


def main(argv: list[str] | None = None) -> int:
    """Write (or with ``--check`` compare) the generated module; returns the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only compare with the committed file")
    args = parser.parse_args(argv)
    source = generate_source()
    if args.check:
        same = TARGET.exists() and TARGET.read_text() == source
        print(f"{TARGET} is {'up to date' if same else 'OUT OF DATE'}")
        return 0 if same else 1
    TARGET.write_text(source)
    print(f"wrote {TARGET}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
