"""Pallet handling: the slot to fill next, and the swap of a full pallet.

Slots are filled in order 0..n-1. When the last slot has been placed, the handler raises
`pal1.swap` (once the robot has left the pallet) and holds it until a pallet with every slot free
is present (`pal1.present` and no `pal1.slot<k>`); then it drops the request and restarts at slot
0. The swap runs while the robot fetches and loads the next part; the sequence waits at
`pallet_present` / `slot_free` only if the new pallet is not there when it comes to place.
"""

from __future__ import annotations

from cell.signals import SignalImage
from controllers.job_handshake import JobHandshake
from controllers.statemachine import Action, Condition, StateMachine
from controllers.table import State, Table, Transition

PALLET_TABLE = Table(
    name="pallet handling",
    initial="in_use",
    states=(
        State("in_use", "busy", "filling slots in order"),
        State("swapping", "blocked", "swap requested, waiting for an empty pallet"),
    ),
    transitions=(
        Transition("in_use", "swapping", "pallet_full", ("robot_off_pallet",), ("swap_on",)),
        Transition("swapping", "in_use", "empty_pallet_present", (), ("swap_off", "first_slot")),
    ),
)


class PalletHandler:
    """Tracks the next slot of pallet `pallet` with `n_slots` slots and requests swaps."""

    def __init__(self, pallet: str, n_slots: int, jobs: JobHandshake,
                 state_signal: str | None = None) -> None:
        self.pallet = pallet
        self.n_slots = n_slots
        self.next_slot = 0
        self.swaps = 0
        self.present_sig = f"{pallet}.present"
        self.swap_sig = f"{pallet}.swap"
        self.slot_sigs = tuple(f"{pallet}.slot{k}" for k in range(n_slots))
        self._jobs = jobs
        conds = {
            "pallet_full": Condition("pallet_full", self._full, "every slot has been placed",
                                     interlock=False),
            "robot_off_pallet": Condition(
                "robot_off_pallet", self._robot_off,
                "the robot's job is not a pallet job, or its retract from the pallet is done"),
            "empty_pallet_present": Condition(
                "empty_pallet_present", self.empty_pallet_present,
                "a pallet is in place and every slot is free", interlock=False),
        }
        acts = {
            "swap_on": Action("swap_on", self._swap_on, ("robot_off_pallet",),
                              f"request a pallet swap ({self.swap_sig})"),
            "swap_off": Action("swap_off", self._swap_off, ("empty_pallet_present",),
                               f"drop the swap request ({self.swap_sig})"),
            "first_slot": Action("first_slot", self._first_slot, (), "next slot = 0"),
        }
        self.sm = StateMachine(PALLET_TABLE, conds, acts, state_signal)

    def signals(self) -> tuple[str, ...]:
        """Pallet signals read or written."""
        return (self.present_sig, self.swap_sig, *self.slot_sigs)

    def slot_free(self, image: SignalImage) -> bool:
        """The next slot exists on a pallet in place and its presence sensor is off."""
        k = self.next_slot
        return k < self.n_slots and image[self.present_sig] is True and not image[self.slot_sigs[k]]

    def empty_pallet_present(self, image: SignalImage) -> bool:
        """A pallet is in place and every slot sensor is off."""
        if not image[self.present_sig]:
            return False
        for s in self.slot_sigs:
            if image[s]:
                return False
        return True

    def placed(self) -> int:
        """Count a part placed on the slot in use; returns that slot's index."""
        k = self.next_slot
        self.next_slot = k + 1
        return k

    def scan(self, image: SignalImage) -> None:
        """One scan of the swap logic."""
        self.sm.scan(image)

    # --- conditions and actions -------------------------------------------------------------
    def _full(self, image: SignalImage) -> bool:
        return self.next_slot >= self.n_slots

    def _robot_off(self, image: SignalImage) -> bool:
        job = self._jobs.job
        if job.startswith("place."):
            return False
        if job.startswith("place_retract."):
            return self._jobs.done(image)
        return True

    def _swap_on(self, image: SignalImage) -> None:
        image[self.swap_sig] = True
        self.swaps += 1

    def _swap_off(self, image: SignalImage) -> None:
        image[self.swap_sig] = False

    def _first_slot(self, image: SignalImage) -> None:
        self.next_slot = 0
