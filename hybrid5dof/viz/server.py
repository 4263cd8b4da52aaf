"""A meshcat server process with a chosen web port: ``python -m hybrid5dof.viz.server``.

meshcat 0.3.2's own ``meshcat-server`` cannot be given the web port, so this thin entry
point builds meshcat's ``ZMQWebSocketBridge`` itself. On success it prints
``zmq_url=...`` and ``web_url=...`` (the lines meshcat's launcher reads); when a port is
taken it prints ``error=...`` and exits with status 3 instead of searching further.
"""

from __future__ import annotations

import argparse
import contextlib
import sys

__all__ = ["main"]


def main(argv: list[str] | None = None) -> int:
    """Run the server until killed; returns 3 when it cannot bind its ports."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--zmq-url", default=None, help="ZeroMQ URL to bind (default: first free from tcp://127.0.0.1:6000)")
    parser.add_argument("--port", type=int, default=None, help="web port (default: first free from 7000)")
    args = parser.parse_args(argv)
    import zmq
    from meshcat.servers.zmqserver import ZMQWebSocketBridge

    try:
        bridge = ZMQWebSocketBridge(zmq_url=args.zmq_url, port=args.port)
    except zmq.ZMQError as exc:
        print(f"error=cannot bind ZeroMQ URL {args.zmq_url}: {exc}", flush=True)
        return 3
    except OSError as exc:
        print(f"error=cannot listen on web port {args.port}: {exc}", flush=True)
        return 3
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    with contextlib.suppress(KeyboardInterrupt):
        bridge.run()
    return 0


if __name__ == "__main__":
    sys.exit(main())
