"""``hybrid5dof figures``: regenerate every figure of the report the toolkit can draw, with ``DIR/index.md``.

Example::

    hybrid5dof figures --out out/figures
    hybrid5dof figures --out out/figures --only 2,3,7
"""

from __future__ import annotations

import argparse
from typing import Any

__all__ = ["register"]


def _numbers(text: str) -> list[int]:
    try:
        return [int(part) for part in text.split(",") if part.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated figure numbers, e.g. 2,3,7; got {text!r}") from None


def _run(args: argparse.Namespace) -> int:
    from ..machines.hybrid5dof.report.figures import make_figures

    records = make_figures(args.out, only=args.only, workspace_samples=args.workspace_samples,
                           progress=not args.no_progress)
    files = [name for record in records for name in record.files]
    print(f"wrote {len(files)} figures and {args.out}/index.md ({len(records)} report figures listed)")
    return 0


def register(subparsers: Any) -> None:
    """Add the ``figures`` command."""
    parser = subparsers.add_parser("figures", help="regenerate the report's figures (PNG) and an index.md")
    parser.add_argument("--out", required=True, metavar="DIR", help="output directory (created if needed)")
    parser.add_argument("--only", type=_numbers, default=None, metavar="N,N,..",
                        help="only these report figures (2, 3, 4, 5, 7, 10, 11, 12, 13, 16, 19)")
    parser.add_argument("--workspace-samples", type=int, default=100_000,
                        help="random joint samples of the Fig. 7 workspace (default 100000)")
    parser.add_argument("--no-progress", action="store_true", help="no progress lines")
    parser.set_defaults(func=_run)
