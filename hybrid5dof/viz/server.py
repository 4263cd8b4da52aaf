"""A meshcat server process with a chosen web port: ``python -m hybrid5dof.viz.server``.

meshcat 0.3.2's own ``meshcat-server`` cannot be given the web port, and its web server listens
on every interface while the URL it prints says 127.0.0.1; this thin entry point builds meshcat's
``ZMQWebSocketBridge`` itself and binds both the ZeroMQ socket and the web port to ``--host``
(127.0.0.1 unless asked). On success it prints ``zmq_url=...`` and ``web_url=...`` (the lines
meshcat's launcher reads); when a port is taken it prints ``error=...`` and exits with status 3
instead of searching further.

With ``--parent-pid`` the server stops by itself once that process is gone (killed, crashed,
terminated by a signal it could not handle): a viewer never leaves an orphaned server listening.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
import threading
import time
from typing import Any

__all__ = ["main", "port_number"]

#: Seconds between two checks that the parent process is still alive.
_PARENT_POLL = 0.25


def port_number(text: str) -> int:
    """argparse type: a TCP port 1..65535."""
    try:
        port = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer port 1..65535, got {text!r}") from None
    if not 1 <= port <= 65535:
        raise argparse.ArgumentTypeError(f"must be a port in 1..65535, got {port}")
    return port


def _watch_parent(parent: int) -> None:
    """Exit this process as soon as ``parent`` is no longer its parent (it died; we were re-parented)."""
    while os.getppid() == parent:
        time.sleep(_PARENT_POLL)
    os._exit(0)  # no clean-up needed: the sockets close with the process


def _bridge(host: str, zmq_url: str | None, port: int | None) -> Any:
    from meshcat.servers.zmqserver import ZMQWebSocketBridge

    class LocalBridge(ZMQWebSocketBridge):
        """meshcat's bridge with its web server bound to ``host`` (meshcat binds every interface)."""

        def make_app(self) -> Any:
            app = super().make_app()
            listen = app.listen
            app.listen = lambda web_port, **kwargs: listen(web_port, address=self.host, **kwargs)
            return app

    return LocalBridge(zmq_url=zmq_url, host=host, port=port)


def main(argv: list[str] | None = None) -> int:
    """Run the server until killed; returns 3 when it cannot bind its ports."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--zmq-url", default=None, help="ZeroMQ URL to bind (default: first free from tcp://HOST:6000)")
    parser.add_argument("--port", type=port_number, default=None, help="web port (default: first free from 7000)")
    parser.add_argument("--host", default="127.0.0.1", help="interface to listen on (default 127.0.0.1)")
    parser.add_argument("--parent-pid", type=int, default=None, help="stop when this process is gone")
    args = parser.parse_args(argv)
    if args.parent_pid is not None:
        if os.getppid() != args.parent_pid:  # already gone before we started
            return 0
        threading.Thread(target=_watch_parent, args=(args.parent_pid,), daemon=True).start()
    import zmq

    try:
        bridge = _bridge(args.host, args.zmq_url, args.port)
    except zmq.ZMQError as exc:
        print(f"error=cannot bind ZeroMQ URL {args.zmq_url or args.host}: {exc}", flush=True)
        return 3
    except OSError as exc:
        print(f"error=cannot listen on web port {args.port} of {args.host}: {exc}", flush=True)
        return 3
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    with contextlib.suppress(KeyboardInterrupt):
        bridge.run()
    return 0


if __name__ == "__main__":
    sys.exit(main())
