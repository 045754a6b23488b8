"""The intermittent transfer's controller: one index of the walking beam per request.

Inputs  tf1.index_request (INT, from the line controller), tf1.beam_up, tf1.beam_down,
        tf1.beam_forward, tf1.beam_back (limit switches).
Outputs tf1.lift, tf1.advance (the beam's drive), tf1.in_position (INT: the index is over and
        every part rests registered on its nest), tf1.indexes (INT counter of indexes done).
States  at_rest -> lifting -> advancing -> lowering -> settling -> returning -> at_rest: the beam
        lifts every part off its rests, carries it one pitch forward, sets it down on the next
        nest against its locating stops, and returns under the parts while the stations work.
`index_times_s` keeps each index's time from the request to the parts in position.
"""

from __future__ import annotations

from dataclasses import dataclass

from cell.signals import SignalImage
from controllers.statemachine import Action, Condition, RunsTable, StateMachine
from controllers.table import State, Table, Transition

# The parts rest this long on their nests after the beam is down before they count as in
# position (a set-down settles in a few ms in the MuJoCo line; chosen, one scan and more).
SETTLE_S = 0.05

TRANSFER_TABLE = Table(
    name="intermittent transfer",
    initial="at_rest",
    states=(
        State("at_rest", "idle", "beam down and back, parts registered on their nests"),
        State("lifting", "busy", "beam rising, lifting every part off its rests"),
        State("advancing", "busy", "beam carrying the parts one pitch forward"),
        State("lowering", "busy", "beam lowering, setting every part on the next nest"),
        State("settling", "busy", "parts settling against their locating stops"),
        State("returning", "busy", "beam returning under the parts (stations may work)"),
    ),
    transitions=(
        Transition("at_rest", "lifting", "index_requested", ("beam_down", "beam_back"),
                   ("raise_beam",)),
        Transition("lifting", "advancing", "beam_up", (), ("advance_beam",)),
        Transition("advancing", "lowering", "beam_forward", (), ("lower_beam",)),
        Transition("lowering", "settling", "beam_down", (), ()),
        Transition("settling", "returning", "settled", (), ("parts_in_position",)),
        Transition("returning", "at_rest", "beam_back", (), ()),
    ),
)


@dataclass(frozen=True)
class TransferConfig:
    """One intermittent transfer by device name."""
    name: str = "tf1"


class IntermittentTransfer(RunsTable):
    """Runs `TRANSFER_TABLE` once per PLC scan; see the module docstring."""

    timeline_role = "transfer"    # its lane in the timeline (cell.timeline)

    def __init__(self, config: TransferConfig) -> None:
        self.config = config
        n = config.name
        self.sig = {k: f"{n}.{k}" for k in (
            "index_request", "beam_up", "beam_down", "beam_forward", "beam_back", "lift",
            "advance", "in_position", "indexes", "state")}
        self.index_times_s: list[float] = []
        self._requested_at: float | None = None
        sig = self.sig

        def on(name: str):
            return lambda img: img[sig[name]] is True

        conds = {
            "index_requested": Condition("index_requested", lambda img: img[sig["index_request"]]
                                         is True, f"{sig['index_request']} (line controller)",
                                         interlock=False),
            "beam_down": Condition("beam_down", on("beam_down"), sig["beam_down"]),
            "beam_back": Condition("beam_back", on("beam_back"), sig["beam_back"]),
            "beam_up": Condition("beam_up", on("beam_up"), sig["beam_up"], interlock=False),
            "beam_forward": Condition("beam_forward", on("beam_forward"), sig["beam_forward"],
                                      interlock=False),
            "settled": Condition("settled", self._settled, f"beam down for {SETTLE_S:g} s",
                                 interlock=False),
        }
        acts = {
            "raise_beam": Action("raise_beam", self._raise, (), f"{sig['lift']} on, "
                                 f"{sig['in_position']} off"),
            "advance_beam": Action("advance_beam", lambda img: img.__setitem__(sig["advance"],
                                   True), (), f"{sig['advance']} on"),
            "lower_beam": Action("lower_beam", lambda img: img.__setitem__(sig["lift"], False),
                                 (), f"{sig['lift']} off"),
            "parts_in_position": Action("parts_in_position", self._in_position, (),
                                        f"{sig['in_position']} on, {sig['indexes']} + 1, "
                                        f"{sig['advance']} off"),
        }
        self.sm = StateMachine(TRANSFER_TABLE, conds, acts, sig["state"])

    def declare(self, image: SignalImage) -> None:
        """Declare the INT signals this controller owns."""
        s = self.sig
        image.declare(s["index_request"], "INT", False, "the line asks for one index")
        image.declare(s["in_position"], "INT", True, "index over, parts registered on the nests")
        image.declare(s["indexes"], "INT", 0, "indexes done (counter)")
        image.declare(s["state"], "INT", TRANSFER_TABLE.initial, "transfer controller state")

    def signals(self) -> tuple[str, ...]:
        """Every signal this controller reads or writes."""
        return tuple(self.sig.values())

    def scan(self, t: float, image: SignalImage) -> None:
        """One PLC scan."""
        if self._requested_at is None and image[self.sig["index_request"]] is True \
                and self.sm.state == "at_rest":
            self._requested_at = t
        self.sm.scan(image)

    def _settled(self, image: SignalImage) -> bool:
        return image.t - self.sm.entered_at >= SETTLE_S - 1e-9

    def _raise(self, image: SignalImage) -> None:
        image[self.sig["in_position"]] = False
        image[self.sig["lift"]] = True

    def _in_position(self, image: SignalImage) -> None:
        s = self.sig
        image[s["in_position"]] = True
        image[s["indexes"]] = int(image[s["indexes"]]) + 1
        image[s["advance"]] = False
        if self._requested_at is not None:
            self.index_times_s.append(image.t - self._requested_at)
            self._requested_at = None
