"""A carrier loop's transfer elevator: takes one carrier from the stop before it, carries it to the
other lane's level and drives it off onto that lane (the loop's two ends: `end` lowers carriers
from the forward lane to the return lane, `start` raises them back).

Inputs: `<tf>.<stop>.arrival` (a carrier waiting at the stop before the unit), `.gate_closed`,
`<tf>.unit_<u>.at_top` / `.at_bottom`, `.home` (carrier against the end wall), `.edge`, and the
landing beam of the lane it discharges onto (`<tf>.landing_occupied` / `entry_occupied`).
Outputs: the stop's `.gate_open` and `released` counter, `<tf>.unit_<u>.lower`, `.belt`.
States: `power_on`, `ready` (at the receiving level, strands running inward), `receiving` (gate
down until the lug has left), `filling` (until the carrier is home), `loaded` (blocked until the
landing is clear), `moving`, `discharging` (strands running outward until the platform is clear),
`returning`. Alarms: none.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from cell.signals import SignalImage
from controllers.statemachine import Action, Condition, RunsTable, StateMachine
from controllers.table import State, Table, Transition

UNIT_TABLE = Table(
    name="carrier_unit",
    initial="power_on",
    doc="transfer elevator between the forward and the return lane",
    states=(
        State("power_on", "idle", "after power on"),
        State("ready", "starved", "at the receiving level, waiting for a carrier"),
        State("receiving", "busy", "stop gate down, the carrier runs onto the unit"),
        State("filling", "busy", "gate closed, the carrier runs to the end wall"),
        State("loaded", "blocked", "carrier on the unit, the landing is occupied"),
        State("moving", "busy", "travelling to the other lane"),
        State("discharging", "busy", "strands driving the carrier off"),
        State("returning", "busy", "travelling back to the receiving level"),
    ),
    transitions=(
        Transition("power_on", "returning", "always", (), ("go_receive",)),
        Transition("returning", "ready", "at_receive", (), ("belt_in",)),
        Transition("ready", "receiving", "carrier_waiting", ("unit_empty",), ("open_gate",)),
        Transition("receiving", "filling", "lug_gone", (), ("close_gate",)),
        Transition("filling", "loaded", "carrier_home", ("gate_is_closed",), ("belt_off",)),
        Transition("loaded", "moving", "landing_clear", (), ("go_deliver",)),
        Transition("moving", "discharging", "at_deliver", (), ("belt_out",)),
        Transition("discharging", "returning", "unit_empty", (), ("belt_off", "go_receive")),
    ),
)


@dataclass(frozen=True)
class UnitConfig:
    """Unit `unit` of loop `loop`, fed by stop `stop`; `receive_at_top` where it takes carriers;
    `belt_in` the strand direction that pulls a carrier on (+1 / -1 along x); `landing` the
    presence signal of the lane it discharges onto."""

    loop: str
    unit: str
    stop: str
    receive_at_top: bool
    belt_in: int
    landing: str

    @property
    def name(self) -> str:
        """Device name of the unit (`tf1.unit_end`)."""
        return f"{self.loop}.unit_{self.unit}"


class UnitController(RunsTable):
    """Runs `UNIT_TABLE` for one elevator once per PLC scan."""

    timeline_role = "transfer"    # its lane in the timeline (cell.timeline)

    def __init__(self, config: UnitConfig) -> None:
        self.config = c = config
        u, s = c.name, f"{c.loop}.{c.stop}"
        self.sig = {"arrival": f"{s}.arrival", "gate_open": f"{s}.gate_open",
                    "gate_closed": f"{s}.gate_closed", "released": f"{s}.released",
                    "lower": f"{u}.lower", "belt": f"{u}.belt", "at_top": f"{u}.at_top",
                    "at_bottom": f"{u}.at_bottom", "home": f"{u}.home", "edge": f"{u}.edge",
                    "landing": c.landing, "state": f"{u}.state"}
        self.carried = 0
        g = self.sig
        recv, deliv = (g["at_top"], g["at_bottom"]) if c.receive_at_top else (g["at_bottom"], g["at_top"])
        i = lambda n: lambda img: img[n] is True  # noqa: E731
        conds = {
            "always": Condition("always", lambda img: True, "after power on", interlock=False),
            "at_receive": Condition("at_receive", i(recv), recv, interlock=False),
            "at_deliver": Condition("at_deliver", i(deliv), deliv, interlock=False),
            "carrier_waiting": Condition("carrier_waiting", i(g["arrival"]), g["arrival"],
                                         category="starved", interlock=False),
            "unit_empty": Condition(
                "unit_empty", lambda img: img[g["home"]] is False and img[g["edge"]] is False,
                f"not {g['home']} and not {g['edge']}"),
            "lug_gone": Condition("lug_gone", lambda img: img[g["arrival"]] is False,
                                  f"not {g['arrival']}", interlock=False),
            "carrier_home": Condition("carrier_home", i(g["home"]), g["home"], interlock=False),
            "gate_is_closed": Condition("gate_is_closed", i(g["gate_closed"]), g["gate_closed"],
                                        interlock=False),
            "landing_clear": Condition("landing_clear", lambda img: img[g["landing"]] is False,
                                       f"not {g['landing']}", category="blocked"),
        }
        lower_receive = not c.receive_at_top
        acts = {
            "go_receive": Action("go_receive", lambda img: img.__setitem__(g["lower"], lower_receive),
                                 (), f"{g['lower']} := {lower_receive}"),
            "go_deliver": Action("go_deliver",
                                 lambda img: img.__setitem__(g["lower"], not lower_receive), (),
                                 f"{g['lower']} := {not lower_receive}"),
            "belt_in": Action("belt_in", lambda img: img.__setitem__(g["belt"], c.belt_in), (),
                              f"{g['belt']} := {c.belt_in}"),
            "belt_out": Action("belt_out", lambda img: img.__setitem__(g["belt"], -c.belt_in), (),
                               f"{g['belt']} := {-c.belt_in}"),
            "belt_off": Action("belt_off", lambda img: img.__setitem__(g["belt"], 0), (),
                               f"{g['belt']} := 0"),
            "open_gate": Action("open_gate", self._open, ("unit_empty",),
                                f"{g['gate_open']} on; {g['released']} += 1"),
            "close_gate": Action("close_gate", lambda img: img.__setitem__(g["gate_open"], False),
                                 (), f"{g['gate_open']} off"),
        }
        self.sm = StateMachine(dataclasses.replace(UNIT_TABLE, name=f"{UNIT_TABLE.name} {c.name}"), conds, acts, g["state"])

    def declare(self, image: SignalImage) -> None:
        """Declare the stop's counter and the unit's state."""
        image.declare(self.sig["released"], "INT", 0, "carriers released onto the unit (counter)")
        image.declare(self.sig["state"], "INT", UNIT_TABLE.initial, "transfer unit state")

    def signals(self) -> tuple[str, ...]:
        """Every signal this controller reads or writes."""
        return tuple(self.sig.values())

    @property
    def state(self) -> str:
        """Current state."""
        return self.sm.state

    def scan(self, t: float, image: SignalImage) -> None:
        """One PLC scan."""
        self.sm.scan(image)

    def _open(self, image: SignalImage) -> None:
        image[self.sig["gate_open"]] = True
        image[self.sig["released"]] = image[self.sig["released"]] + 1  # type: ignore[operator]
        self.carried += 1
