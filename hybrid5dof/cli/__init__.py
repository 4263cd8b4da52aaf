"""Command-line interface: ``hybrid5dof <command> ...``.

Each command is a module of this package exposing ``register(subparsers)``, which adds
its sub-parser and sets ``func`` (a callable taking the parsed namespace and returning
an exit code). Modules are discovered automatically, so commands stay independent.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys
from collections.abc import Sequence

from ..errors import Hybrid5dofError

__all__ = ["build_parser", "main"]


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser with every discovered command."""
    from .. import __version__

    parser = argparse.ArgumentParser(
        prog="hybrid5dof",
        description="Kinematics, dynamics, simulation and control of the 5-DOF hybrid machining robot.",
    )
    parser.add_argument("--version", action="version", version=f"hybrid5dof {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{__name__}.{info.name}")
        module.register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the process exit code (2 for bad input, 1 for other toolkit errors)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "func", None) is None:
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except ValueError as exc:  # the toolkit's input errors are ValueErrors too
        print(f"hybrid5dof {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except Hybrid5dofError as exc:
        print(f"hybrid5dof {args.command}: error: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
