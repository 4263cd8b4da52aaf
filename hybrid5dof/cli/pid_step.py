"""``hybrid5dof pid-step``: the report's DC-motor PID step with a 1 N·m load step (Fig. 16)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

__all__ = ["metrics", "register"]


def metrics(response: Any) -> dict[str, Any]:
    """The step-response metrics as JSON-ready values (poles as ``[re, im]`` pairs)."""
    summary = dict(response.summary())
    summary["poles"] = [[float(complex(p).real), float(complex(p).imag)] for p in summary.get("poles", [])]
    return summary


def _run(args: argparse.Namespace) -> int:
    from .._io import write_text
    from ..control import pid_step_scenario
    from ..outputs import prepare_output_dir

    if args.out is not None:
        prepare_output_dir(args.out)
    response = pid_step_scenario(load_torque=args.load, prefilter=not args.no_prefilter)
    info = metrics(response)
    if args.out is not None:
        from ..plots import plot_step_response

        out = Path(args.out)
        info["files"] = [str(plot_step_response(response, out / "pid_step.png")), str(out / "pid_step.json")]
        write_text(out / "pid_step.json", json.dumps(info, indent=2), "the metrics")
    if args.json:
        print(json.dumps(info, indent=2))
        return 0
    print(f"DC-motor PID, reference step 1 rad{'' if args.no_prefilter else ' through the 25/(s+25) prefilter'}, "
          f"{args.load:g} N·m load step at t = {response.load_step_time:g} s")
    print(f"  overshoot          {info['overshoot_percent']:.3g} %")
    print(f"  rise time 10-90 %  {info['rise_time_s']:.4g} s")
    print(f"  settling time 2 %  {info['settling_time_s']:.4g} s")
    print(f"  steady-state error {info['steady_state_error_rad']:.3g} rad")
    deviation, deviation_deg = info["load_peak_deviation_rad"], info["load_peak_deviation_deg"]
    print(f"  load peak deviation {deviation:.4g} rad ({deviation_deg:.3f} deg)")
    print(f"  load recovery (2 % of the peak) {info['load_recovery_time_s']:.3g} s")
    poles = ", ".join(f"{re:.4g}{im:+.4g}j" if im else f"{re:.4g}" for re, im in info["poles"])
    print(f"  closed-loop poles  {poles}")
    for path in info.get("files", []):
        print(f"wrote {path}")
    return 0


def register(subparsers: Any) -> None:
    """Add the ``pid-step`` command."""
    parser = subparsers.add_parser("pid-step", help="the report's motor PID step response with a load step (Fig. 16)")
    parser.add_argument("--load", type=float, default=1.0, help="load torque step [N·m] (default 1)")
    parser.add_argument("--no-prefilter", action="store_true", help="drop the 25/(s+25) reference prefilter")
    parser.add_argument("--json", action="store_true", help="print the metrics as JSON")
    parser.add_argument("--out", default=None, metavar="DIR", help="write pid_step.png and pid_step.json here")
    parser.set_defaults(func=_run)
