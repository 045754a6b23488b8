"""The infeed conveyor's controller: run the belt until a part reaches the pick position.

The belt runs (`cv1.run`) while the photo-eye `cv1.part_present` sees nothing; it stops when the
eye sees a part and stays stopped until that part has been picked: the cell controller counts
each pick in `cv1.parts_taken`, and the belt restarts once that counter has passed its value at
the stop and the eye is clear again. Parts behind the stop accumulate on the stopped belt.
The belt also restarts when the eye has been clear for `EYE_CLEAR_RESTART_S` with no pick
counted: the part left the pick position some other way (removed by hand, a stuck eye released),
and waiting for a pick that cannot come would starve the cell for good.
"""

from __future__ import annotations

from dataclasses import dataclass

from cell.signals import SignalImage
from controllers.statemachine import Action, Condition, RunsTable, StateMachine
from controllers.table import State, Table, Transition

# Eye clear this long in `holding` without a pick: restart the belt, s (a pick clears the eye
# and restarts the belt within 0.1 s in the MuJoCo cell).
EYE_CLEAR_RESTART_S = 2.0

CONVEYOR_TABLE = Table(
    name="conveyor",
    initial="stopped",
    states=(
        State("stopped", "idle", "after power on"),
        State("running", "busy", "belt running, no part at the pick position"),
        State("holding", "blocked", "belt stopped, part waiting at the pick position"),
    ),
    transitions=(
        Transition("stopped", "holding", "part_at_pick", (), ("belt_stop",)),
        Transition("stopped", "running", "pick_clear", (), ("belt_run",)),
        Transition("running", "holding", "part_at_pick", (), ("belt_stop",)),
        Transition("holding", "running", "part_taken", ("pick_clear",), ("belt_run",)),
        Transition("holding", "running", "pick_clear_long", (), ("belt_run",)),
    ),
)


@dataclass(frozen=True)
class ConveyorConfig:
    """One conveyor by device name."""

    name: str = "cv1"


class ConveyorController(RunsTable):
    """Runs `CONVEYOR_TABLE` for one conveyor once per PLC scan."""

    def __init__(self, config: ConveyorConfig) -> None:
        self.config = config
        n = config.name
        self.present_sig = f"{n}.part_present"
        self.run_sig = f"{n}.run"
        self.taken_sig = f"{n}.parts_taken"
        self.state_sig = f"{n}.state"
        self._taken_at_stop = 0
        self._clear_since: float | None = None
        conds = {
            "part_at_pick": Condition("part_at_pick", lambda img: img[self.present_sig] is True,
                                      f"{self.present_sig}", interlock=False),
            "pick_clear": Condition("pick_clear", lambda img: img[self.present_sig] is False,
                                    f"not {self.present_sig}: no part at the pick position"),
            "part_taken": Condition(
                "part_taken", lambda img: img[self.taken_sig] > self._taken_at_stop,  # type: ignore[operator]
                f"{self.taken_sig} counted a pick since the belt stopped", interlock=False),
            "pick_clear_long": Condition(
                "pick_clear_long", self._clear_long,
                f"not {self.present_sig} for {EYE_CLEAR_RESTART_S:g} s", interlock=False),
        }
        acts = {
            "belt_run": Action("belt_run", self._run, ("pick_clear",), f"{self.run_sig} on"),
            "belt_stop": Action("belt_stop", self._stop, (), f"{self.run_sig} off"),
        }
        self.sm = StateMachine(CONVEYOR_TABLE, conds, acts, self.state_sig)

    def declare(self, image: SignalImage) -> None:
        """Declare the INT signals this controller owns or listens to."""
        image.declare(self.taken_sig, "INT", 0, "picks from the conveyor (counter, by the cell)")
        image.declare(self.state_sig, "INT", CONVEYOR_TABLE.initial, "conveyor controller state")

    def signals(self) -> tuple[str, ...]:
        """Every signal this controller reads or writes."""
        return (self.present_sig, self.run_sig, self.taken_sig, self.state_sig)

    @property
    def state(self) -> str:
        """Current state."""
        return self.sm.state

    def scan(self, t: float, image: SignalImage) -> None:
        """One PLC scan."""
        if image[self.present_sig] is True:
            self._clear_since = None
        elif self._clear_since is None:
            self._clear_since = t
        self.sm.scan(image)


    def _clear_long(self, image: SignalImage) -> bool:
        return (self._clear_since is not None
                and image.t - self._clear_since >= EYE_CLEAR_RESTART_S - 1e-9)

    def _run(self, image: SignalImage) -> None:
        image[self.run_sig] = True

    def _stop(self, image: SignalImage) -> None:
        image[self.run_sig] = False
        self._taken_at_stop = image[self.taken_sig]  # type: ignore[assignment]
