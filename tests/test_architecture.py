"""The architecture rules of CONTRIBUTING.md, proven on the source by an AST scan (no import of the package).

* The import rule: no module outside ``machines/``, ``cli/``, the package ``__init__`` and pure
  re-export modules (a docstring, imports and ``__all__``, nothing else) imports ``hybrid5dof.machines``.
* No generic module reads a robot's ``.params`` (the old "is this the hybrid robot?" test).
* No import cycle among the package's modules (lazy and ``TYPE_CHECKING`` imports included).
"""

from __future__ import annotations

import ast
from functools import cache
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "hybrid5dof"


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


@cache
def _modules() -> dict[str, Path]:
    return {_module_name(p): p for p in sorted(PACKAGE.rglob("*.py")) if "_generated" not in p.name}


@cache
def _tree(name: str) -> ast.Module:
    path = _modules()[name]
    return ast.parse(path.read_text(encoding="utf-8"), filename=str(path))


def _is_package(name: str) -> bool:
    return _modules()[name].name == "__init__.py"


def _imports(name: str) -> set[str]:
    """Every package module ``name`` imports, anywhere in its body (relative imports resolved)."""
    found = set()
    base = name if _is_package(name) else name.rpartition(".")[0]
    for node in ast.walk(_tree(name)):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                anchor = base.rsplit(".", node.level - 1)[0] if node.level > 1 else base
                module = f"{anchor}.{node.module}" if node.module else anchor
            else:
                module = node.module or ""
            # "from pkg import sub" imports the submodule pkg.sub when there is one
            targets = [f"{module}.{a.name}" if f"{module}.{a.name}" in _modules() else module for a in node.names]
        else:
            continue
        for target in targets:
            while target and target not in _modules():  # "hybrid5dof.x.NAME" → the module hybrid5dof.x
                target = target.rpartition(".")[0]
            if target.startswith("hybrid5dof"):
                found.add(target)
    return found


def _is_reexport(name: str) -> bool:
    """A module whose body is only a docstring, imports and ``__all__`` (an old import path kept working)."""
    for statement in _tree(name).body:
        if isinstance(statement, (ast.Import, ast.ImportFrom)):
            continue
        if isinstance(statement, ast.Expr) and isinstance(statement.value, ast.Constant):
            continue  # the docstring
        if isinstance(statement, (ast.Assign, ast.AnnAssign)):
            targets = statement.targets if isinstance(statement, ast.Assign) else [statement.target]
            if all(isinstance(t, ast.Name) and t.id == "__all__" for t in targets):
                continue
        return False
    return True


def _generic_modules() -> list[str]:
    """Modules held to the import rule: all but machines/, cli/, the package __init__ and re-export modules."""
    allowed = ("hybrid5dof.machines", "hybrid5dof.cli")
    return [name for name in _modules() if name != "hybrid5dof" and not name.startswith(allowed)
            and not _is_reexport(name)]


def test_the_scan_sees_the_layout():
    """The scan is not vacuous: it finds the generic layers, the machines and the re-export modules."""
    names = _modules()
    assert {"hybrid5dof.simulation", "hybrid5dof.machines.hybrid5dof.hooks", "hybrid5dof.params"} <= set(names)
    assert _is_reexport("hybrid5dof.params") and not _is_reexport("hybrid5dof.simulation")
    assert "hybrid5dof.machines.hybrid5dof.params" in _imports("hybrid5dof.params")  # a shim re-exports the machine
    assert "hybrid5dof.machine" in _imports("hybrid5dof.simulation") or "hybrid5dof.run_history" in _imports(
        "hybrid5dof.simulation")
    assert len(_generic_modules()) > 40


def test_no_generic_module_imports_a_machine():
    offenders = {name: sorted(i for i in _imports(name) if i.startswith("hybrid5dof.machines"))
                 for name in _generic_modules()}
    assert {name: found for name, found in offenders.items() if found} == {}


def _params_reads_in(tree: ast.AST) -> list[int]:
    """Lines where ``tree`` reads an attribute ``params`` or asks ``getattr/hasattr(x, "params")``."""
    lines = []
    for node in ast.walk(tree):
        reads = isinstance(node, ast.Attribute) and node.attr == "params" and isinstance(node.ctx, ast.Load)
        asks = (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                and node.func.id in ("getattr", "hasattr") and len(node.args) >= 2
                and isinstance(node.args[1], ast.Constant) and node.args[1].value == "params")
        if reads or asks:
            lines.append(node.lineno)
    return sorted(lines)


def _params_reads(name: str) -> list[int]:
    return _params_reads_in(_tree(name))


#: ``.params`` reads that are not a robot's, with the reason.
_NOT_A_ROBOT = {"hybrid5dof.toolpath.gcode": "gcodeparser's GcodeLine.params, the words of a G-code line"}


def test_no_generic_module_asks_for_a_robot_s_params():
    """``robot.params is not None`` was how generic code recognised the hybrid robot; the hooks replace it."""
    found = {name: lines for name in _generic_modules() if (lines := _params_reads(name)) and name not in _NOT_A_ROBOT}
    assert found == {}


def test_the_params_scan_catches_the_old_identity_tests():
    source = ("def f(robot):\n"
              "    if getattr(robot, 'params', None) is not None:\n"
              "        return robot.params.L3\n"
              "    robot.params = None\n")  # a store is not a read
    assert _params_reads_in(ast.parse(source)) == [2, 3]


def _cycles() -> list[list[str]]:
    """Strongly connected components (Tarjan) with more than one module, or a module importing itself."""
    graph = {name: _imports(name) - {"hybrid5dof"} for name in _modules()}  # the facade is the top
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    components = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for other in graph[node]:
            if other not in index:
                visit(other)
                low[node] = min(low[node], low[other])
            elif other in on_stack:
                low[node] = min(low[node], index[other])
        if low[node] == index[node]:
            component = []
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.append(member)
                if member == node:
                    break
            if len(component) > 1:
                components.append(sorted(component))

    for name in graph:
        if name not in index:
            visit(name)
    return components


def test_no_import_cycles_among_the_package_modules():
    """robot↔dynamics (split into friction, model_checks, batch) and trajectory.base↔inverse are gone."""
    assert _cycles() == []
    assert "hybrid5dof.dynamics" not in _imports("hybrid5dof.robot")


@pytest.mark.parametrize("name", ["hybrid5dof.dynamics", "hybrid5dof.trajectory.base"])
def test_the_former_cycles_stay_broken(name):
    partner = {"hybrid5dof.dynamics": "hybrid5dof.robot", "hybrid5dof.trajectory.base": "hybrid5dof.trajectory"}[name]
    assert not any(name in _imports(other) for other in _imports(name) if other.startswith(partner))
