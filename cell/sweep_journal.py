"""The journal of a sweep (`workcell sweep --journal PATH`): every finished point on disk the
moment it finishes, so a sweep killed part-way (power, out of memory, Ctrl-C) resumes.

A JSON-lines file. The first line names the sweep: the scenario's name and the SHA-256 of its
file's bytes (and of the sweep file's, with `--file`), the grid (each key with its values, and a
sweep file's `[[points]]`), the seeds, parts, duration and workcell's version:

    {"journal": "workcell sweep", "format": 1, "workcell": "0.1.0", "scenario": "robot_centred",
     "scenario_sha256": "9f2c...", "file": null, "file_sha256": null,
     "grid": [["machine.machining_time_s", [4.0, 8.0]]], "points": [], "seeds": [1, 2],
     "parts": null, "duration_s": 5.0}

Then one line per finished point, its row as the sweep's JSON has it, in finishing order, each
written and synced (`os.fsync`) before the next. Opening the journal of the same sweep again
gives back its rows (those points are not run again); a journal of another sweep is one line
saying what differs. A last line cut off while being written is dropped (the file is cut back
to the line before, so appends start clean); any other bad line is one line naming the file and
its line number. The file is locked (`lockf`) while a sweep writes it, so two sweeps never
append to one journal.
"""

from __future__ import annotations

import errno
import hashlib
import json
import os
from pathlib import Path
from typing import Any, Sequence

from cell.errors import CellError

try:
    import fcntl
except ImportError:   # not POSIX: no lock
    fcntl = None  # type: ignore[assignment]

KIND = "workcell sweep"
FORMAT = 1
# The header's fields that name the sweep (the others, e.g. the sweep file's path, inform).
IDENTITY = ("format", "workcell", "scenario", "scenario_sha256", "file_sha256", "grid", "points",
            "seeds", "parts", "duration_s")
# Hex digits of a SHA-256 shown in a message.
SHOWN_HASH_DIGITS = 12


def sha256_of(path: str | Path) -> str:
    """The SHA-256 of the file's bytes, as hex."""
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError as exc:
        raise CellError(f"{path}: cannot read it to name the sweep's journal: "
                        f"{exc.strerror}") from None


def header(*, version: str, scenario: str, scenario_file: str | Path,
           grid: Sequence[tuple[str, list[Any]]], points: Sequence[dict[str, Any]],
           seeds: Sequence[int], parts: int | None, duration_s: float | None,
           file: str | Path | None) -> dict[str, Any]:
    """The journal's first line for this sweep (as JSON reads it back)."""
    h = {"journal": KIND, "format": FORMAT, "workcell": version, "scenario": scenario,
         "scenario_sha256": sha256_of(scenario_file),
         "file": None if file is None else str(file),
         "file_sha256": None if file is None else sha256_of(file),
         "grid": [[k, list(v)] for k, v in grid], "points": list(points), "seeds": list(seeds),
         "parts": parts, "duration_s": duration_s}
    return json.loads(json.dumps(h))


def differences(theirs: dict[str, Any], ours: dict[str, Any]) -> list[str]:
    """What differs between a journal's header and this sweep's, each as "<what> <theirs>,
    this sweep <ours>"."""
    out = []
    for key in IDENTITY:
        a, b = theirs.get(key), ours.get(key)
        if a == b:
            continue
        if key == "seeds":
            out.append(f"seeds {_seeds(a)}, this sweep {_seeds(b)}")
        elif key == "grid":
            out.append(f"grid {_grid(a)}, this sweep {_grid(b)}")
        elif key == "points":
            n_a, n_b = (len(x) if isinstance(x, list) else 0 for x in (a, b))
            out.append(f"[[points]] {n_a}, this sweep {n_b}" if n_a != n_b
                       else "[[points]] of other values")
        elif key.endswith("_sha256"):
            what = "scenario file" if key == "scenario_sha256" else "sweep file"
            out.append(f"{what} sha256 {_hash(a)}, this sweep {_hash(b)}")
        elif key == "parts":
            out.append(f"parts {_or_scenario(a)}, this sweep {_or_scenario(b)}")
        elif key == "duration_s":
            out.append(f"duration {_or_scenario(a, ' s')}, this sweep {_or_scenario(b, ' s')}")
        else:
            out.append(f"{key} {a}, this sweep {b}")
    return out


def _seeds(seeds: Any) -> str:
    """[1, 2, 3, 7] as `1-3,7` (the --seeds syntax)."""
    if not isinstance(seeds, list) or not all(isinstance(s, int) for s in seeds):
        return repr(seeds)
    runs: list[list[int]] = []
    for s in seeds:
        if runs and s == runs[-1][-1] + 1:
            runs[-1].append(s)
        else:
            runs.append([s])
    return ",".join(f"{r[0]}-{r[-1]}" if len(r) > 1 else str(r[0]) for r in runs) or "none"


def _grid(grid: Any) -> str:
    if not isinstance(grid, list):
        return repr(grid)
    if not grid:
        return "none"
    return " ".join(f"{k}=" + ",".join(v if isinstance(v, str) else json.dumps(v) for v in vals)
                    for k, vals in grid)


def _hash(h: Any) -> str:
    return "none" if h is None else str(h)[:SHOWN_HASH_DIGITS]


def _or_scenario(x: Any, unit: str = "") -> str:
    if x is None:
        return "as in the scenario"
    return f"{x:g}{unit}" if isinstance(x, float) else f"{x}{unit}"


class Journal:
    """The finished points of a sweep in a file (or nowhere, with no path): `rows` by index;
    `append` writes one more and syncs it to disk."""

    def __init__(self, path: str | Path | None, rows: dict[int, dict[str, Any]],
                 fd: int | None) -> None:
        self.path = None if path is None else Path(path)
        self.rows = rows
        self._fd = fd

    def append(self, row: dict[str, Any]) -> dict[str, Any]:
        """Write the row as one line and fsync it; the row as the journal reads it back (as it
        is, with no file)."""
        if self._fd is None:
            return row
        line = json.dumps(row)
        _write_all(self._fd, (line + "\n").encode(), self.path)
        return json.loads(line)

    def close(self) -> None:
        if self._fd is not None:
            os.close(self._fd)   # closing the file drops its lock
            self._fd = None

    def __enter__(self) -> "Journal":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def open_journal(path: str | Path | None, head: dict[str, Any] | None,
                 expected: Sequence[tuple[dict[str, Any], int]],
                 row_keys: Sequence[str]) -> Journal:
    """The journal at `path` for the sweep `head` names, made with its header if new or empty
    (none, with no path).

    `expected[i]` is point i's values and seed; `row_keys` the keys every row has. CellError,
    before anything is written, for a journal of another sweep, a bad line, or one in use.
    """
    if path is None or head is None:
        return Journal(None, {}, None)
    path = Path(path)
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    except OSError as exc:
        raise CellError(f"{path}: cannot open the journal: {exc.strerror}") from None
    try:
        _lock(fd, path)
        data = _read_all(fd, path)
        rows, keep = _rows(path, data, head, expected, row_keys)
        if keep < len(data):   # a line cut off mid-write, or nothing yet: start from `keep`
            os.ftruncate(fd, keep)
        os.lseek(fd, 0, os.SEEK_END)
        if keep == 0:
            _write_all(fd, (json.dumps(head) + "\n").encode(), path)
            _sync_dir(path)
        elif not data[:keep].endswith(b"\n"):   # a last row whole but for its newline
            _write_all(fd, b"\n", path)
        return Journal(path, rows, fd)
    except BaseException:
        os.close(fd)
        raise


def _rows(path: Path, data: bytes, head: dict[str, Any],
          expected: Sequence[tuple[dict[str, Any], int]],
          row_keys: Sequence[str]) -> tuple[dict[int, dict[str, Any]], int]:
    """The rows of the journal's bytes, and how many bytes to keep (0: write the header)."""
    lines = data.split(b"\n")
    tail = lines.pop()   # what follows the last newline: b"" unless cut mid-write
    if not lines:
        if _torn_header(tail):
            return {}, 0
        raise CellError(f"{path}: line 1: not a workcell sweep journal (expected its header "
                        "line); use a new --journal path")
    theirs = _json(lines[0])
    if not isinstance(theirs, dict) or theirs.get("journal") != KIND:
        raise CellError(f"{path}: line 1: not a workcell sweep journal (expected its header "
                        "line); use a new --journal path")
    diff = differences(theirs, head)
    if diff:
        raise CellError(f"{path}: journal of a different sweep ({'; '.join(diff)}); use a new "
                        "--journal path")
    rows: dict[int, dict[str, Any]] = {}
    line_of: dict[int, int] = {}
    keep = len(lines[0]) + 1
    for n, raw in enumerate(lines[1:], start=2):
        row = _json(raw)
        wrong = _wrong(row, expected, row_keys, line_of)
        if wrong:
            raise CellError(f"{path}: line {n}: {wrong}; expected a point's row as the sweep "
                            "writes it (or start a new --journal path)")
        rows[row["index"]] = row
        line_of[row["index"]] = n
        keep += len(raw) + 1
    last = _json(tail) if tail.strip(b"\0 \t\r") else None
    if last is not None and not _wrong(last, expected, row_keys, line_of):
        rows[last["index"]] = last   # whole but for its newline (open_journal adds it)
        keep += len(tail)
    return rows, keep


def _torn_header(tail: bytes) -> bool:
    """Whether the bytes are the start of a header cut off mid-write (or blank, or the zeros a
    power cut can leave)."""
    text = tail.rstrip(b"\0")
    start = json.dumps({"journal": KIND, "format": FORMAT})[:-1].encode()
    return not text.strip() or start.startswith(text) or text.startswith(start)


def _json(raw: bytes) -> Any:
    """The line's JSON value, or None where it is none."""
    try:
        return json.loads(raw)
    except (ValueError, UnicodeDecodeError):
        return None


def _wrong(row: Any, expected: Sequence[tuple[dict[str, Any], int]], row_keys: Sequence[str],
           line_of: dict[int, int]) -> str | None:
    """What makes `row` no row of this sweep's journal, or None."""
    if not isinstance(row, dict):
        return "not a JSON object"
    missing = [k for k in row_keys if k not in row]
    if missing:
        return f"no {missing[0]} in it"
    i = row["index"]
    if isinstance(i, bool) or not isinstance(i, int) or not 0 <= i < len(expected):
        return f"index {i!r} is no point of this sweep (0 to {len(expected) - 1})"
    values, seed = expected[i]
    if row["set"] != values or row["seed"] != seed:
        return f"point {i} has other values or another seed than this sweep's point {i}"
    if i in line_of:
        return f"point {i} a second time (first on line {line_of[i]})"
    return None


def _lock(fd: int, path: Path) -> None:
    """A POSIX record lock (`lockf`), the process's own: worker processes forked while the
    journal is open do not hold it, so one that outlives the sweep does not lock its resume."""
    if fcntl is None:
        return
    try:
        fcntl.lockf(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as exc:
        if exc.errno not in (errno.EACCES, errno.EAGAIN):
            raise CellError(f"{path}: cannot lock the journal: {exc.strerror}") from None
        raise CellError(f"{path}: journal in use by another sweep running now; wait for it to "
                        "finish or use a new --journal path") from None


def _read_all(fd: int, path: Path) -> bytes:
    chunks = []
    try:
        while chunk := os.read(fd, 1 << 20):
            chunks.append(chunk)
    except OSError as exc:
        raise CellError(f"{path}: cannot read the journal: {exc.strerror}") from None
    return b"".join(chunks)


def _write_all(fd: int, data: bytes, path: Path | None) -> None:
    """Write every byte and sync the file to disk."""
    try:
        view = memoryview(data)
        while view:
            view = view[os.write(fd, view):]
        os.fsync(fd)
    except OSError as exc:
        raise CellError(f"{path}: cannot write the journal: {exc.strerror}") from None


def _sync_dir(path: Path) -> None:
    """Sync the folder, so a journal just made survives a power cut too (POSIX)."""
    try:
        fd = os.open(path.resolve().parent, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass   # a folder some systems cannot sync; the file itself is synced
    finally:
        os.close(fd)
