"""Runs a composed cell as a coroutine that hands control back at every decision of its chooser.

The task controller (controllers.task_controller) asks its chooser inside the PLC scan, at the
point where the built-in sequencer decides, so that a policy's task starts in the very scan the
built-in one would start it. A Gymnasium `step` cannot be called from inside a scan, so the
simulation runs in a worker thread: at a decision the worker posts it and blocks until the env
sends the action; the env's thread waits while the worker runs. Exactly one of the two runs at
any time (a strict hand-over through two queues), so the run is as deterministic as `workcell
run`, and MuJoCo and the cell are only touched by the thread that holds the turn.

Messages from the worker: `("decision", Decision)`, `("end", reason)` with reason "duration"
(the scenario's duration reached), "robot_fault" (the robot controller stopped on a fault: no
job starts again), "parts" (the part count reached), or `("error", exception)`.
"""

from __future__ import annotations

import queue
import threading
from typing import Any

from controllers.task_controller import Decision

# Simulated seconds per `advance` call of the worker: how often it checks the ends of the
# episode (a robot fault, the part count) between decisions.
CHUNK_S = 0.5

Message = tuple[str, Any]


class _Stopped(Exception):
    """Raised in the worker to unwind a run the env no longer wants."""


class CellDriver:
    """One episode of `cell` (a composed cell.runner.Cell whose cell controller calls
    `self.choose`) up to `duration_s`, or `parts` finished parts (0: no limit)."""

    def __init__(self, cell: Any, duration_s: float, parts: int = 0) -> None:
        self.cell = cell
        self.duration_s = float(duration_s)
        self.parts = int(parts)
        self._to_env: queue.SimpleQueue[Message] = queue.SimpleQueue()
        self._to_cell: queue.SimpleQueue[tuple[str, int]] = queue.SimpleQueue()
        self._thread: threading.Thread | None = None
        self.waiting = False          # the worker is blocked at a decision

    def choose(self, decision: Decision) -> int:
        """The chooser of the task controller (runs in the worker): post, wait for the action."""
        self.waiting = True
        self._to_env.put(("decision", decision))
        kind, action = self._to_cell.get()
        self.waiting = False
        if kind == "stop":
            raise _Stopped
        return action

    def start(self) -> Message:
        """Start the episode; returns the first message (normally the first decision)."""
        self._thread = threading.Thread(target=self._run, name="workcell-episode", daemon=True)
        self._thread.start()
        return self._to_env.get()

    def send(self, action: int) -> Message:
        """Give the pending decision its action; returns the next message."""
        if not self.waiting:
            raise RuntimeError("the episode has no decision pending (it has ended)")
        self._to_cell.put(("act", int(action)))
        return self._to_env.get()

    def stop(self) -> None:
        """End the worker (blocked at a decision, or finished) and wait for it."""
        thread = self._thread
        if thread is None:
            return
        if self.waiting:
            self._to_cell.put(("stop", 0))
        thread.join()
        self._thread = None

    def _run(self) -> None:
        sim, ledger = self.cell.sim, self.cell.plant.ledger
        fault = f"{self.cell.scenario.robot.name}.fault"
        try:
            while sim.t < self.duration_s - 1e-9:
                sim.advance(min(self.duration_s, sim.t + CHUNK_S))
                if self.cell.image[fault] is True:
                    self._to_env.put(("end", "robot_fault"))
                    return
                if self.parts and ledger.counts()["parts_completed"] >= self.parts:
                    self._to_env.put(("end", "parts"))
                    return
            self._to_env.put(("end", "duration"))
        except _Stopped:
            return
        except BaseException as exc:   # handed to the env's thread, raised there
            self._to_env.put(("error", exc))
