"""Open a workcell recording in the Rerun viewer: the native viewer when a display exists, or
Rerun's bundled web viewer served on 127.0.0.1 only (`rerun --serve-web --bind 127.0.0.1`).

The viewer is the `rerun` binary shipped inside the rerun-sdk wheel (package `rerun_cli`); it is
started directly, not through the `rerun` console script, because stopping that wrapper leaves the
viewer running (MUJOCO-NOTES.md). Nothing is downloaded: the web viewer's files are in the binary.
When `replay` waits (the CLI), a SIGTERM or SIGHUP (a service manager, a notebook's stop, a
closed terminal) and a SIGINT (Ctrl-C, KeyboardInterrupt) stop the viewer it started before the
command ends; the signal then goes on as it would have (SIGTERM and SIGHUP are delivered again
to the previous handler, KeyboardInterrupt propagates). SIGKILL cannot be caught: the viewer
outlives it.
"""

from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.parse
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import IO

from rerun.chunk import RrdReader

from cell.errors import RecordingError

LOCALHOST = "127.0.0.1"
DEFAULT_WEB_PORT = 9090      # rerun --help: default --web-viewer-port
DEFAULT_GRPC_PORT = 9876     # rerun --help: default --port of the gRPC proxy
STARTUP_TIMEOUT_S = 10.0     # how long the web viewer may take to listen, s
NATIVE_STARTUP_CHECK_S = 2.0 # a native viewer that dies within this time failed to start, s
POLL_S = 0.05
# Signals that end the command: the viewer started is stopped first (SIGINT is KeyboardInterrupt).
TERMINATING_SIGNALS = tuple(getattr(signal, name) for name in ("SIGTERM", "SIGHUP")
                            if hasattr(signal, name))


@dataclass
class ReplayHandle:
    """A viewer process started by `replay`, and the address it serves (web only)."""

    process: subprocess.Popen
    address: str | None
    log_path: Path

    def stop(self, timeout_s: float = 5.0) -> None:
        """Terminate the viewer process (only this one, by its pid), wait, drop its log."""
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=timeout_s)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        self.log_path.unlink(missing_ok=True)


def rerun_binary() -> Path:
    """The real viewer binary of the installed rerun-sdk (not the console-script wrapper)."""
    try:
        import rerun_cli
    except ImportError as exc:
        raise RecordingError("the Rerun viewer is not installed: pip install rerun-sdk") from exc
    binary = Path(rerun_cli.__file__).parent / ("rerun.exe" if sys.platform == "win32" else "rerun")
    if binary.is_file():
        return binary
    found = shutil.which("rerun")
    if found is None:
        raise RecordingError(f"the Rerun viewer binary is missing ({binary}); reinstall rerun-sdk")
    return Path(found)


def has_display(env: Mapping[str, str] | None = None) -> bool:
    """True when an X11 or Wayland display is available (DISPLAY or WAYLAND_DISPLAY set)."""
    env = os.environ if env is None else env
    return bool(env.get("DISPLAY") or env.get("WAYLAND_DISPLAY"))


def check_recording(path: str | Path) -> Path:
    """The path of a readable .rrd holding a recording, or RecordingError naming the file."""
    target = Path(path)
    if not target.exists():
        raise RecordingError(f"recording not found: {target}")
    if not target.is_file():
        raise RecordingError(f"recording is not a file: {target}")
    try:
        recordings = RrdReader(str(target)).recordings()
    except Exception as exc:  # the reader raises plain exceptions for any malformed file
        raise RecordingError(f"{target} is not a readable Rerun recording (.rrd): {exc}") from exc
    if not recordings:
        raise RecordingError(f"{target} holds no recording (only blueprints?)")
    return target


def web_address(port: int, grpc_port: int) -> str:
    """The URL a browser opens to see the served recording."""
    proxy = f"rerun+http://{LOCALHOST}:{grpc_port}/proxy"
    return f"http://{LOCALHOST}:{port}/?url={urllib.parse.quote(proxy, safe='')}"


def port_in_use(port: int) -> bool:
    """True when something already listens on 127.0.0.1:`port`."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.settimeout(0.2)
        return sock.connect_ex((LOCALHOST, port)) == 0


def _tail(log_path: Path, lines: int = 5) -> str:
    """The last lines of a viewer's log, on one line; the log file is removed."""
    text = log_path.read_text(errors="replace").strip().splitlines() if log_path.exists() else []
    log_path.unlink(missing_ok=True)
    return " | ".join(line.strip() for line in text[-lines:])


def _start(command: list[str]) -> tuple[subprocess.Popen, Path]:
    log = tempfile.NamedTemporaryFile(prefix="workcell-rerun-", suffix=".log", delete=False)
    process = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=log, stderr=log)
    log.close()
    return process, Path(log.name)


def _serve_web(target: Path, port: int, grpc_port: int) -> ReplayHandle:
    for p, flag in ((port, "--port"), (grpc_port, "--grpc-port")):
        if port_in_use(p):
            raise RecordingError(f"port {p} on {LOCALHOST} is already in use; "
                                 f"choose another with {flag}")
    command = [str(rerun_binary()), "--serve-web", "--bind", LOCALHOST,
               "--web-viewer-port", str(port), "--port", str(grpc_port), str(target)]
    process, log_path = _start(command)
    handle = ReplayHandle(process, web_address(port, grpc_port), log_path)
    try:
        deadline = time.monotonic() + STARTUP_TIMEOUT_S
        while not port_in_use(port):
            if process.poll() is not None:
                raise RecordingError(f"the Rerun web viewer exited (code {process.returncode}): "
                                     f"{_tail(log_path)}")
            if time.monotonic() > deadline:
                raise RecordingError(f"the Rerun web viewer did not listen on {LOCALHOST}:{port} "
                                     f"within {STARTUP_TIMEOUT_S:.0f} s: {_tail(log_path)}")
            time.sleep(POLL_S)
    except BaseException:   # a failed start, Ctrl-C or a stop signal while starting
        handle.stop()
        raise
    return handle


def _open_native(target: Path, grpc_port: int) -> ReplayHandle:
    # --bind: the native viewer also opens a gRPC port, on 0.0.0.0 unless told otherwise
    process, log_path = _start([str(rerun_binary()), "--bind", LOCALHOST, "--port", str(grpc_port),
                                str(target)])
    handle = ReplayHandle(process, None, log_path)
    try:
        deadline = time.monotonic() + NATIVE_STARTUP_CHECK_S
        while time.monotonic() < deadline:
            code = process.poll()
            if code is not None and code != 0:
                raise RecordingError(f"the Rerun viewer failed to start (code {code}): "
                                     f"{_tail(log_path)}; try --web")
            if code is not None:
                break
            time.sleep(POLL_S)
    except BaseException:
        handle.stop()
        raise
    return handle


class _StopSignal(Exception):
    """Raised in the waiting thread by a terminating signal (SIGTERM, SIGHUP)."""


class _StopSignals:
    """While the block runs, SIGTERM/SIGHUP raise `_StopSignal`; on leaving, the first is re-delivered.

    Only the first signal raises, and none after `disarm()` (the clean-up), so the viewer is always
    stopped. A signal the caller ignores (SIG_IGN, as `nohup` sets SIGHUP) stays ignored. Outside
    the main thread Python takes no signals; the block then runs unchanged.
    """

    def __init__(self) -> None:
        self.received: int | None = None
        self._armed = False
        self._previous: dict[int, object] = {}

    def __enter__(self) -> _StopSignals:
        if threading.current_thread() is threading.main_thread():
            for sig in TERMINATING_SIGNALS:
                if signal.getsignal(sig) is not signal.SIG_IGN:
                    self._previous[sig] = signal.signal(sig, self._on_signal)
        self._armed = True
        return self

    def _on_signal(self, signum: int, frame: object) -> None:
        if self.received is None:
            self.received = signum
        if self._armed:
            self._armed = False
            raise _StopSignal(signal.Signals(signum).name)

    def disarm(self) -> None:
        """From here on a signal is only remembered, so the clean-up runs to its end."""
        self._armed = False

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: object) -> bool:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)
        if self.received is not None:
            signal.raise_signal(self.received)
        return exc_type is _StopSignal


def replay(path: str | Path, web: bool = False, port: int = DEFAULT_WEB_PORT, *,
           grpc_port: int = DEFAULT_GRPC_PORT, wait: bool = True,
           env: Mapping[str, str] | None = None, out: IO[str] | None = None) -> ReplayHandle:
    """Show a recording: native viewer with a display, web viewer on 127.0.0.1 with `web`.

    With `wait` (the CLI) it blocks until the viewer exits, Ctrl-C, SIGTERM or SIGHUP, then stops
    the viewer it started (a terminating signal is then re-delivered, see the module docstring).
    Without a display and without `web` it raises RecordingError saying what to do.
    """
    target = check_recording(path)
    out = sys.stdout if out is None else out
    if not web and not has_display(env):
        raise RecordingError(
            f"no display to open {target} (DISPLAY and WAYLAND_DISPLAY are unset): use "
            f"`workcell replay {target} --web` to serve Rerun's web viewer on {LOCALHOST}, or "
            f"copy the file to a machine with a display and open it with `rerun {target.name}`")
    if not wait:
        return _open(target, web, port, grpc_port, out)
    handle: ReplayHandle | None = None
    with _StopSignals() as stop_signals:
        handle = _open(target, web, port, grpc_port, out)
        try:
            handle.process.wait()
        finally:
            stop_signals.disarm()
            handle.stop()
    if handle is None:  # a stop signal came while the viewer started, and its handler returned
        raise RecordingError(f"stopped by a signal before the viewer of {target} started")
    return handle


def _open(target: Path, web: bool, port: int, grpc_port: int, out: IO[str]) -> ReplayHandle:
    """Start the web viewer (and say where it is) or the native viewer."""
    if not web:
        return _open_native(target, grpc_port)
    handle = _serve_web(target, port, grpc_port)
    print(f"Rerun web viewer for {target}: {handle.address}", file=out)
    print(f"(served on {LOCALHOST} only; press Ctrl-C to stop)", file=out, flush=True)
    return handle
