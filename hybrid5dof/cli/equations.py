"""``hybrid5dof equations``: the machine's kinematics and dynamics as a LaTeX or Markdown document."""

from __future__ import annotations

import argparse
import sys
from typing import Any

__all__ = ["register"]


def _run(args: argparse.Namespace) -> int:
    from .._io import output_file, write_text
    from ..machines.hybrid5dof.symbolic.document import equations_document

    if args.out is not None:
        output_file(args.out, "the document --out")  # before the minute of sympy: its directory must exist
    print("hybrid5dof: deriving and simplifying the equations (sympy, up to a minute)…", file=sys.stderr)
    text = equations_document(args.format, simplify=not args.no_simplify)
    if args.out is None:
        sys.stdout.write(text)
    else:
        write_text(args.out, text, "the document --out")
        print(f"wrote {args.out} ({len(text):,} characters)", file=sys.stderr)
    return 0


def register(subparsers: Any) -> None:
    """Add the ``equations`` command."""
    parser = subparsers.add_parser("equations",
                                   help="the symbolic kinematics and dynamics as a LaTeX/Markdown document")
    parser.add_argument("--format", choices=("latex", "markdown"), default="latex", help="document format")
    parser.add_argument("--out", metavar="FILE", help="write to FILE (default: standard output)")
    parser.add_argument("--no-simplify", action="store_true",
                        help="skip the trigonometric simplification (seconds instead of ~half a minute)")
    parser.set_defaults(func=_run)
