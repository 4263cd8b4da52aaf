"""How the reporting commands print their result: JSON on request, else text, then the files written."""

from __future__ import annotations

import json
import sys
from typing import Any

__all__ = ["print_report"]


def print_report(report: dict[str, Any], as_json: bool, text: str) -> int:
    """Print ``report`` as JSON (``as_json``) or ``text`` and the ``report["files"]`` written; exit code 0."""
    if as_json:
        print(json.dumps(report, indent=2))
    else:
        print(text)
        for path in report.get("files", []):
            print(f"wrote {path}")
    sys.stdout.flush()
    return 0
