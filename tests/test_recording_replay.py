"""Replay of a recording: clear errors, and Rerun's web viewer served on 127.0.0.1 only."""

from __future__ import annotations

import contextlib
import io
import os
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import mujoco
import pytest

from cell.errors import CellError, RecordingError
from cell.recording import Recorder
from cell.recording.replay import LOCALHOST, has_display, port_in_use, replay, web_address

LISTEN_TIMEOUT_S = 30.0   # the viewer listens within about a second; a loaded machine is slower
STOP_TIMEOUT_S = 15.0     # the command stops its viewer (terminate, up to 5 s, then kill)

SCENE_XML = """
<mujoco><worldbody><geom type="plane" size="1 1 0.1"/>
<body name="b"><joint type="hinge"/><geom type="box" size="0.1 0.1 0.1"/></body>
</worldbody></mujoco>
"""


@pytest.fixture(scope="module")
def rrd(tmp_path_factory: pytest.TempPathFactory) -> Path:
    model = mujoco.MjModel.from_xml_string(SCENE_XML)
    data = mujoco.MjData(model)
    rec = Recorder(model, recording_id_seed="replay")
    rec.log_static_geometry()
    mujoco.mj_forward(model, data)
    rec.frame(0.0, data)
    return rec.save(tmp_path_factory.mktemp("replay") / "run.rrd")


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind((LOCALHOST, 0))
        return sock.getsockname()[1]


def outside_address() -> str | None:
    """This machine's address on its default route (no packet is sent), if not loopback."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        try:
            sock.connect(("10.255.255.255", 1))
        except OSError:
            return None
        address = sock.getsockname()[0]
    return None if address.startswith("127.") or address == "0.0.0.0" else address


def test_missing_file_names_the_file(tmp_path: Path) -> None:
    missing = tmp_path / "nowhere.rrd"
    with pytest.raises(RecordingError, match="nowhere.rrd"):
        replay(missing, env={"DISPLAY": ":0"})


def test_not_a_recording(tmp_path: Path) -> None:
    bogus = tmp_path / "notes.rrd"
    bogus.write_text("not a recording")
    with pytest.raises(RecordingError, match="not a readable Rerun recording"):
        replay(bogus, web=True)


def test_no_display_says_what_to_do(rrd: Path) -> None:
    with pytest.raises(RecordingError) as info:
        replay(rrd, env={})
    message = str(info.value)
    assert "--web" in message and "display" in message and isinstance(info.value, CellError)


@pytest.mark.parametrize("env, expected", [({}, False), ({"DISPLAY": ":0"}, True),
                                           ({"WAYLAND_DISPLAY": "wayland-0"}, True),
                                           ({"DISPLAY": ""}, False)])
def test_has_display(env: dict, expected: bool) -> None:
    assert has_display(env) is expected


def test_broken_display_fails_clearly(rrd: Path) -> None:
    """A DISPLAY that no X server answers: the viewer exits and we say so, suggesting --web."""
    with pytest.raises(RecordingError, match="--web"):
        replay(rrd, env={"DISPLAY": ":97"}, wait=False, grpc_port=free_port())


def test_web_viewer_serves_on_localhost_only(rrd: Path) -> None:
    port, grpc_port = free_port(), free_port()
    out = io.StringIO()
    handle = replay(rrd, web=True, port=port, grpc_port=grpc_port, wait=False, out=out)
    try:
        assert handle.address == web_address(port, grpc_port)
        assert handle.address in out.getvalue() and f"http://{LOCALHOST}:{port}" in handle.address
        with urllib.request.urlopen(f"http://{LOCALHOST}:{port}/", timeout=10) as response:
            assert response.status == 200 and b"Rerun" in response.read()
        assert port_in_use(grpc_port)
        outside = outside_address()
        if outside is not None:
            with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
                sock.settimeout(1.0)
                assert sock.connect_ex((outside, port)) != 0
    finally:
        handle.stop()
    assert handle.process.poll() is not None
    assert not port_in_use(port)


def test_web_port_in_use_is_reported(rrd: Path) -> None:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as busy:
        busy.bind((LOCALHOST, 0))
        busy.listen(1)
        port = busy.getsockname()[1]
        with pytest.raises(RecordingError, match=f"port {port}"):
            replay(rrd, web=True, port=port, grpc_port=free_port(), wait=False)


def _descendants(pid: int) -> set[int]:
    """Every process below `pid`, read from /proc (Linux)."""
    found: set[int] = set()
    for task in Path(f"/proc/{pid}/task").glob("*"):
        children = (task / "children").read_text().split() if (task / "children").exists() else []
        for child in map(int, children):
            found |= {child} | _descendants(child)
    return found


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


@pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="reads child processes from /proc")
@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP, signal.SIGINT],
                         ids=lambda s: signal.Signals(s).name)
def test_stopping_the_command_stops_the_viewer(rrd: Path, signum: int) -> None:
    """`workcell replay --web` stopped by a signal leaves no viewer and no port behind."""
    port, grpc_port = free_port(), free_port()
    command = [sys.executable, "-m", "cell", "replay", str(rrd), "--web", "--port", str(port),
               "--grpc-port", str(grpc_port)]
    # The command starts with the signal's default action, as from a shell, whatever this
    # suite inherited (under `nohup` SIGHUP is ignored, and the command keeps an ignored one).
    proc = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE,
                            preexec_fn=lambda: signal.signal(signum, signal.SIG_DFL))
    try:
        deadline = time.monotonic() + LISTEN_TIMEOUT_S
        while not (port_in_use(port) and port_in_use(grpc_port)):
            assert proc.poll() is None, proc.stderr.read() if proc.stderr else ""
            assert time.monotonic() < deadline, "the viewer did not listen"
            time.sleep(0.05)
        started = _descendants(proc.pid)
        assert started, "the viewer is a child process of the command"
        proc.send_signal(signum)
        code = proc.wait(timeout=STOP_TIMEOUT_S)
    finally:
        if proc.poll() is None:   # the test failed: leave no viewer running behind it
            left = _descendants(proc.pid)
            proc.kill()
            proc.wait()
            for pid in left:
                with contextlib.suppress(ProcessLookupError):
                    os.kill(pid, signal.SIGKILL)
    # Ctrl-C ends as KeyboardInterrupt does in the CLI (exit 130); TERM and HUP as the signal
    assert code == (130 if signum == signal.SIGINT else -signum)
    assert not [pid for pid in started if _alive(pid)]
    assert not port_in_use(port) and not port_in_use(grpc_port)
