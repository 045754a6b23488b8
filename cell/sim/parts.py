"""The part ledger and the infeed's arrival schedule.

Every released part is accounted for: waiting (on the conveyor), in process (robot or
machine), finished (on the pallet or swapped out with a full pallet), scrapped with a reason, or
missed (an in-line part that a station let pass unserved).
The pool of MuJoCo part bodies is reused: a part swapped out or scrapped goes back to the store.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from cell.scenario import ArrivalSpec

WAITING, IN_PROCESS, FINISHED, SCRAPPED = "waiting", "in_process", "finished", "scrapped"
MISSED = "missed"    # an in-line part that passed a station unserved and left the line so


@dataclass
class Part:
    """One released part."""
    id: int
    body: int                      # pool index (not the MuJoCo body id)
    released_s: float
    state: str = WAITING
    where: str = "conveyor"        # conveyor, robot:<robot>.<tool>, fixture:<mc>, pallet:<pallet>:<k>, out, floor
    machined: bool = False
    machining_s: float = 0.0
    completed_s: float | None = None
    scrap_reason: str = ""


@dataclass
class Ledger:
    """All released parts, by id, and the free pool bodies."""
    pool_size: int
    parts: list[Part] = field(default_factory=list)
    free: list[int] = field(default_factory=list)
    by_body: dict[int, Part] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.free = list(range(self.pool_size))

    def release(self, t: float) -> Part | None:
        """Take a pool body for a new raw part, or None when the pool is exhausted."""
        if not self.free:
            return None
        part = Part(id=len(self.parts), body=self.free.pop(0), released_s=t)
        self.parts.append(part)
        self.by_body[part.body] = part
        return part

    def retire(self, part: Part) -> None:
        """The part's body leaves the cell (pallet swapped out, scrap removed): back to the store."""
        self.by_body.pop(part.body, None)
        self.free.append(part.body)
        self.free.sort()

    def counts(self) -> dict[str, int]:
        """Released, completed, in process, waiting, scrapped and missed part counts."""
        states = [p.state for p in self.parts]
        return {"parts_released": len(states),
                "parts_completed": states.count(FINISHED),
                "parts_in_process": states.count(IN_PROCESS),
                "parts_waiting": states.count(WAITING),
                "parts_scrapped": states.count(SCRAPPED),
                "parts_missed": states.count(MISSED)}


class ArrivalSchedule:
    """Release times of raw parts: periodic, random (exponential gaps, seeded) or a list."""

    def __init__(self, spec: ArrivalSpec, seed: int) -> None:
        self.spec = spec
        self._rng = np.random.default_rng(seed)
        self._index = 0
        self._next = self._first()

    def _first(self) -> float:
        if self.spec.kind == "list":
            return self.spec.times_s[0] if self.spec.times_s else float("inf")
        return self.spec.start_s

    @property
    def next_s(self) -> float:
        """Time of the next scheduled release (inf when the list is used up)."""
        return self._next

    def pop(self) -> float:
        """Consume the next release and schedule the one after."""
        t = self._next
        self._index += 1
        kind = self.spec.kind
        if kind == "periodic":
            self._next = self.spec.start_s + self._index * self.spec.period_s
        elif kind == "random":
            gap = max(self.spec.min_gap_s, float(self._rng.exponential(self.spec.mean_s)))
            self._next = t + gap
        else:
            times = self.spec.times_s
            self._next = times[self._index] if self._index < len(times) else float("inf")
        return t
