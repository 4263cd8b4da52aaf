"""Issue 16, class 5: ``hybrid5dof view`` refuses bad ports, binds to localhost, leaves no orphan.

The orphan tests start ``view`` as a real subprocess, wait (bounded) until it serves, stop it with
SIGTERM, SIGHUP or SIGKILL, and check that its meshcat server process is gone and nothing listens
on its web port any more. Every wait has a deadline.
"""

from __future__ import annotations

import os
import queue
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from hybrid5dof.cli import main
from hybrid5dof.errors import InvalidInput

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("port", ["0", "-1", "65536", "99999"])
def test_view_refuses_a_port_outside_the_tcp_range(capsys, port):
    assert main(["view", "--once", "--port", port]) == 2
    err = capsys.readouterr().err
    assert f"--port must be a TCP port 1..65535 (or None for the first free one), got {port}" in err
    assert "Traceback" not in err


@pytest.mark.parametrize("port", [0, 65536, 99999, -5, True, 7000.0, "7000"])
def test_start_server_refuses_a_bad_port_before_starting_anything(port):
    from hybrid5dof.viz.live import start_server

    with pytest.raises(InvalidInput, match="port must be a TCP port 1..65535"):
        start_server(port=port)


def test_server_entry_point_refuses_a_bad_port():
    from hybrid5dof.viz.server import port_number

    for bad in ("0", "65536", "x"):
        with pytest.raises(Exception, match="1..65535"):
            port_number(bad)
    assert port_number("65535") == 65535


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _servers_of(parent: int) -> list[int]:
    """PIDs of live meshcat server processes started by ``parent`` (from their command lines)."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            cmdline = (entry / "cmdline").read_bytes().split(b"\0")
            state = (entry / "stat").read_text().split()[2]
        except OSError:
            continue
        if b"hybrid5dof.viz.server" in cmdline and str(parent).encode() in cmdline and state != "Z":
            found.append(int(entry.name))
    return found


def _listening(port: int) -> list[str]:
    """Local addresses (hex, as in /proc/net/tcp*) listening on ``port``."""
    addresses = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            rows = Path(table).read_text().splitlines()[1:]
        except OSError:
            continue
        for row in rows:
            fields = row.split()
            address, hex_port = fields[1].rsplit(":", 1)
            if int(hex_port, 16) == port and fields[3] == "0A":  # 0A: LISTEN
                addresses.append(address)
    return addresses


def _start_view(port: int) -> tuple[subprocess.Popen[str], queue.Queue[str]]:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    process = subprocess.Popen(
        [sys.executable, "-u", "-m", "hybrid5dof", "view", "--port", str(port), "--timeout", "20"],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, cwd=ROOT, env=env,
    )
    lines: queue.Queue[str] = queue.Queue()

    def forward() -> None:
        assert process.stdout is not None
        for line in iter(process.stdout.readline, ""):
            lines.put(line)
        lines.put("")

    threading.Thread(target=forward, daemon=True).start()
    deadline = time.monotonic() + 60.0
    seen = []
    while True:
        try:
            line = lines.get(timeout=max(0.1, deadline - time.monotonic()))
        except queue.Empty:
            process.kill()
            pytest.fail(f"view did not start serving within 60 s: {seen}")
        seen.append(line)
        if "serving" in line:
            return process, lines
        if not line or time.monotonic() > deadline:
            process.kill()
            pytest.fail(f"view exited or stalled before serving: {seen}")


def _wait_until(condition, timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.1)
    return condition()


@pytest.mark.skipif(not Path("/proc/net/tcp").exists(), reason="needs Linux /proc")
@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGKILL])  # SIGHUP: the same handler, tested below
def test_a_stopped_view_leaves_no_server_listening(signum):
    port = _free_port()
    process, _ = _start_view(port)
    try:
        servers = _servers_of(process.pid)
        assert len(servers) == 1, servers
        # bound to the loopback only: 0100007F is 127.0.0.1 in /proc/net/tcp
        assert _listening(port) == ["0100007F"]
        process.send_signal(signum)
        code = process.wait(timeout=20)
        if signum != signal.SIGKILL:
            assert code == 128 + signum  # it unwound and cleaned up, then reported the signal
        assert _wait_until(lambda: not _servers_of(process.pid), 10.0), "the meshcat server was left running"
        assert _wait_until(lambda: not _listening(port), 10.0), f"port {port} still listening"
    finally:
        if process.poll() is None:
            process.kill()
            process.wait(timeout=10)
        for pid in _servers_of(process.pid):
            os.kill(pid, signal.SIGKILL)


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP])
def test_termination_signals_unwind_the_command_and_restore_the_handlers(signum):
    """The CLI turns SIGTERM/SIGHUP into an exception in the main thread, so ``with`` blocks close."""
    from hybrid5dof.cli import _signals_unwind, _Terminated

    before = signal.getsignal(signum)
    closed = []
    with pytest.raises(_Terminated) as info, _signals_unwind():
        try:
            os.kill(os.getpid(), signum)
            time.sleep(5.0)  # interrupted at once by the handler
        finally:
            closed.append(True)
    assert info.value.signum == signum and closed == [True]
    assert signal.getsignal(signum) == before
