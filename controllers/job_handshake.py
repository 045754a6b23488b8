"""The cell controller's side of the robot job interface (select job, start, busy / done).

Handshake, as between a PLC and a robot controller:
1. the cell writes `r1.job` = name and raises `r1.start`;
2. the robot acknowledges by changing `r1.busy` or `r1.done` (it raises `busy` and drops `done` on
   every accepted start, even for a job with nothing to move); the cell then drops `r1.start`;
3. the job is done when the acknowledgement was seen and `r1.done` is True with `r1.busy` False.
The acknowledgement is read from the change log of the signal image, so a job shorter than one
scan is not missed.
"""

from __future__ import annotations

from cell.signals import SignalImage


class JobHandshake:
    """Starts named robot jobs and tells when the current one is done."""

    __slots__ = ("job_sig", "start_sig", "busy_sig", "done_sig", "fault_sig", "_mark", "acked",
                 "job", "jobs_started")

    def __init__(self, robot: str) -> None:
        self.job_sig = f"{robot}.job"
        self.start_sig = f"{robot}.start"
        self.busy_sig = f"{robot}.busy"
        self.done_sig = f"{robot}.done"
        self.fault_sig = f"{robot}.fault"
        self._mark = 0
        self.acked = True
        self.job = ""
        self.jobs_started = 0

    def signals(self) -> tuple[str, ...]:
        """Robot signals this handshake reads or writes."""
        return (self.job_sig, self.start_sig, self.busy_sig, self.done_sig, self.fault_sig)

    def start(self, image: SignalImage, job: str) -> None:
        """Select `job` and raise start (the robot acts on the rising edge)."""
        image[self.job_sig] = job
        image[self.start_sig] = True
        self._mark = len(image.changes)
        self.acked = False
        self.job = job
        self.jobs_started += 1

    def update(self, image: SignalImage) -> None:
        """Once per scan before the sequence: look for the acknowledgement, then drop start."""
        if self.acked:
            return
        changes = image.changes
        busy, done = self.busy_sig, self.done_sig
        for i in range(self._mark, len(changes)):
            name = changes[i][1]
            if name == busy or name == done:
                self.acked = True
                image[self.start_sig] = False
                return
        self._mark = len(changes)

    def done(self, image: SignalImage) -> bool:
        """The started job has finished (acknowledged, done, not busy, no fault)."""
        return (self.acked and image[self.done_sig] is True and image[self.busy_sig] is False
                and image[self.fault_sig] is False)

    def ready(self, image: SignalImage) -> bool:
        """The robot can take a new job: the last one is done (or none was started), no fault."""
        return self.acked and image[self.busy_sig] is False and image[self.fault_sig] is False
