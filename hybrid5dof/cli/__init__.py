"""Command-line interface: ``hybrid5dof <command> ...``.

Each command is a module of this package exposing ``register(subparsers)``, which adds
its sub-parser and sets ``func`` (a callable taking the parsed namespace and returning
an exit code). Modules are discovered automatically, so commands stay independent.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import os
import pkgutil
import re
import signal
import sys
import threading
from collections.abc import Iterator, Sequence
from typing import Any

from ..errors import Hybrid5dofError, OutputError

__all__ = ["build_parser", "main"]


class _Parser(argparse.ArgumentParser):
    """argparse with negative numbers as values, not as flags: ``--dt -1e-3``, ``--part-origin -10,0,5``.

    argparse only takes ``-1`` and ``-0.5`` for numbers; ``-1e-3`` or a comma-separated list starting
    with a minus sign (``--initial-offset -0.05,0,0,0,0``) would read as an unknown flag and fail with
    "expected one argument". No flag of the CLI looks like that, so every such word is a value; the
    ``--flag=value`` form works as before. Sub-parsers inherit the class (``add_subparsers``).
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER


#: A negative decimal number (plain or scientific notation, −inf, −nan), alone or first in a
#: comma-separated list; the list's other items are left to the flag's own check (which names it).
_NEGATIVE_NUMBER = re.compile(r"^-(?:(?:\d+\.?\d*|\.\d+)(?:e[-+]?\d+)?|inf(?:inity)?|nan)(?:,[^,]*)*$",
                              re.IGNORECASE)


#: Optional dependencies (top-level module → the pyproject extra that installs it).
_EXTRAS = {"sympy": "symbolic", "dask": "studies", "distributed": "studies", "pandas": "studies",
           "pyarrow": "studies", "mujoco": "bench", "example_robot_data": "examples"}


class _Terminated(BaseException):
    """Raised in the main thread by SIGTERM/SIGHUP so that ``with`` blocks (a viewer's server) clean up."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


def _terminate(signum: int, frame: Any) -> None:
    raise _Terminated(signum)


@contextlib.contextmanager
def _signals_unwind() -> Iterator[None]:
    """SIGTERM and SIGHUP unwind the stack like Ctrl+C (finally blocks run), then restore the handlers."""
    wanted = [getattr(signal, name) for name in ("SIGTERM", "SIGHUP") if hasattr(signal, name)]
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {signum: signal.signal(signum, _terminate) for signum in wanted}
    try:
        yield
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser with every discovered command."""
    from .. import __version__

    parser = _Parser(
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
    """Run the CLI; returns the process exit code.

    Exit codes: 0 success; 2 bad input (a :class:`ValueError` of the toolkit, an output that cannot be
    written: :class:`~hybrid5dof.errors.OutputError`, or argparse's usage errors); 1 any other toolkit
    error, an operating-system error or running out of memory; 130 Ctrl+C; 128 + N signal N (SIGTERM,
    SIGHUP), after cleaning up (a viewer's server is stopped). Errors print one line, no traceback;
    a missing optional dependency names the extra that installs it.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "func", None) is None:
        parser.print_help()
        return 2
    prefix = f"hybrid5dof {args.command}: error:"
    try:
        with _signals_unwind():
            return int(args.func(args) or 0)
    except (ValueError, OutputError) as exc:  # the toolkit's input errors are ValueErrors too
        print(f"{prefix} {exc}", file=sys.stderr)
        return 2
    except Hybrid5dofError as exc:
        print(f"{prefix} {exc}", file=sys.stderr)
        return 1
    except BrokenPipeError:  # stdout closed early (`| head`): stop quietly, as Unix tools do
        with contextlib.suppress(OSError, ValueError):
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except OSError as exc:  # a read or write the command did not name (the writers raise OutputError)
        print(f"{prefix} {exc}", file=sys.stderr)
        return 1
    except MemoryError:
        print(f"{prefix} out of memory (ask for fewer samples or steps; see HYBRID5DOF_MEMORY_LIMIT)",
              file=sys.stderr)
        return 1
    except ModuleNotFoundError as exc:
        extra = _EXTRAS.get((exc.name or "").partition(".")[0])
        if extra is None:  # not an optional dependency: a broken install or a bug, keep the traceback
            raise
        print(f"{prefix} this needs the optional package {exc.name!r}: pip install 'hybrid5dof[{extra}]'",
              file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"hybrid5dof {args.command}: interrupted", file=sys.stderr)
        return 130
    except _Terminated as exc:
        print(f"hybrid5dof {args.command}: stopped by signal {signal.Signals(exc.signum).name}", file=sys.stderr)
        return 128 + exc.signum


if __name__ == "__main__":
    sys.exit(main())
