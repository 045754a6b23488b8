"""Safety controller: a table-driven monitor with priority over the cell controller.

It scans before the cell controller and overrides its robot commands:

  state            cause                                 r1.stop  r1.reduced_speed  stop category
  normal           none                                  False    False             -1 (none)
  reduced_speed    warning zone (floor mat, SSM outer)   False    True              -1
  protective_stop  danger zone (gate, light curtain, SSM) True    True              2
  emergency_stop   safety.estop_ok False                 True    True              0 or 1

Priority: emergency stop over protective stop over reduced speed (transition order in the table).
Leaving a stop needs the zone clear (no danger cause, e-stop released) AND a reset: a rising edge
of `safety.reset` seen while clear, or, for protective stops where the scenario allows it, the
zone staying clear for `auto_reset_delay_s`. A reset while the zone is occupied is ignored.
Reduced speed ends by itself when the warning zone is clear (ISO 10218-2 speed reduction is not a
stop). Category 1: `safety.power_on` drops `stop1_delay_s` after the stop begins (SS1-t);
category 0: at once. Speed and separation monitoring (ISO/TS 15066), when configured, writes
`r<k>.speed_override` = allowed speed / nominal speed from the sensed operator distance.
"""

from __future__ import annotations

import math

from cell.safety_distance import allowed_robot_speed_mps
from cell.signals import SignalImage
from controllers.safety_config import NO_STOP, SafetyConfig, signal_declarations
from controllers.statemachine import Condition, StateMachine
from controllers.table import State, Table, Transition

NORMAL = "normal"
REDUCED = "reduced_speed"
PROTECTIVE = "protective_stop"
EMERGENCY = "emergency_stop"
STATES: tuple[str, ...] = (NORMAL, REDUCED, PROTECTIVE, EMERGENCY)


def _leave_stop(source: str, on: str, reset: str) -> tuple[Transition, Transition]:
    return (
        Transition(source, REDUCED, on, guards=(reset, "warning")),
        Transition(source, NORMAL, on, guards=(reset, "no_warning")),
    )


SAFETY_TABLE = Table(
    name="safety",
    initial=NORMAL,
    doc="Safety monitor; transitions in priority order, first enabled one fires each scan.",
    states=(
        State(NORMAL, "busy", "full speed"),
        State(REDUCED, "busy", "TCP <= 250 mm/s (ISO 10218-1)"),
        State(PROTECTIVE, "blocked", "category 2 stop, power kept (IEC 60204-1)"),
        State(EMERGENCY, "blocked", "category 0 or 1 stop (IEC 60204-1)"),
    ),
    transitions=(
        Transition(NORMAL, EMERGENCY, "estop_pressed"),
        Transition(NORMAL, PROTECTIVE, "danger"),
        Transition(NORMAL, REDUCED, "warning"),
        Transition(REDUCED, EMERGENCY, "estop_pressed"),
        Transition(REDUCED, PROTECTIVE, "danger"),
        Transition(REDUCED, NORMAL, "no_warning"),
        Transition(PROTECTIVE, EMERGENCY, "estop_pressed"),
        *_leave_stop(PROTECTIVE, "zone_clear", "reset_or_auto"),
        *_leave_stop(EMERGENCY, "zone_clear", "reset_given"),
    ),
)


class SafetyController:
    """The safety monitor; call `scan(t, image)` every PLC scan before the cell controller."""

    def __init__(self, config: SafetyConfig = SafetyConfig()) -> None:
        self.config = config
        self._estop = False
        self._danger = False
        self._warning = False
        self._reset_edge = False
        self._reset_last = False
        self._clear_since: float | None = None
        self._auto_due = False
        self._override = 1.0
        self._causes: tuple[str, ...] = ()
        self._t_last: float | None = None
        self.time_by_cause_s: dict[str, float] = {}
        self.events: list[tuple[float, str, str, str]] = []  # (t, from, to, causes)
        conds = {
            "estop_pressed": Condition("estop_pressed", lambda _: self._estop,
                                       "emergency stop pressed", interlock=False),
            "danger": Condition("danger", lambda _: self._danger, "danger zone violated",
                                interlock=False),
            "warning": Condition("warning", lambda _: self._warning, "person in warning zone",
                                 interlock=False),
            "no_warning": Condition("no_warning", lambda _: not self._warning,
                                    "warning zone clear"),
            "zone_clear": Condition("zone_clear", lambda _: not (self._estop or self._danger),
                                    "e-stop released and danger zone clear"),
            "reset_given": Condition("reset_given", lambda _: self._reset_edge,
                                     "reset pressed (rising edge) while clear"),
            "reset_or_auto": Condition("reset_or_auto",
                                       lambda _: self._reset_edge or self._auto_due,
                                       "reset pressed, or clear for the auto-reset delay"),
        }
        self.machine = StateMachine(SAFETY_TABLE, conds, {}, state_signal="safety.state")

    # --- wiring ------------------------------------------------------------------------------
    def declare(self, image: SignalImage) -> None:
        """Declare every signal this controller reads or writes in `image`."""
        for name, kind, initial, doc in signal_declarations(self.config):
            image.declare(name, kind, initial, doc)

    @property
    def state(self) -> str:
        """The current state name."""
        return self.machine.state

    # --- scan --------------------------------------------------------------------------------
    def scan(self, t: float, image: SignalImage) -> None:
        """Read the safety inputs, step the state table, write the robots' safety outputs."""
        cfg = self.config
        if self._t_last is not None and t > self._t_last:
            for cause in self._causes:
                self.time_by_cause_s[cause] = self.time_by_cause_s.get(cause, 0.0) + t - self._t_last
        self._t_last = t
        image.set_time(t)
        causes: list[str] = []
        self._estop = not bool(image[cfg.estop_input])
        if self._estop:
            causes.append("estop")
        for name in cfg.danger_clear_inputs:
            if not bool(image[name]):
                causes.append(name)
        for name in cfg.warning_inputs:
            if bool(image[name]):
                causes.append(name)
        ssm_stop, ssm_warning = self._speed_and_separation(image)
        if ssm_stop:
            causes.append("ssm_stop")
        elif ssm_warning:
            causes.append("ssm_warning")
        self._danger = ssm_stop or any(not bool(image[n]) for n in cfg.danger_clear_inputs)
        self._warning = ssm_warning or ssm_stop or any(bool(image[n]) for n in cfg.warning_inputs)
        self._causes = tuple(causes)
        reset = bool(image[cfg.reset_input])
        self._reset_edge = reset and not self._reset_last
        self._reset_last = reset
        clear = not (self._estop or self._danger)
        if not clear:
            self._clear_since = None
        elif self._clear_since is None:
            self._clear_since = t
        delay = cfg.auto_reset_delay_s
        self._auto_due = (delay is not None and self._clear_since is not None
                          and t - self._clear_since >= delay - 1e-12)
        before = self.machine.state
        self.machine.scan(image)
        if self.machine.state != before:
            self.events.append((t, before, self.machine.state, ",".join(causes)))
            if self.machine.state in (PROTECTIVE, EMERGENCY):
                self._clear_since = None  # the auto-reset delay runs from the stop onward
                self._auto_due = False
        self._write_outputs(t, image)

    def _speed_and_separation(self, image: SignalImage) -> tuple[bool, bool]:
        """(stop, warning) from the sensed operator distance; sets the speed override."""
        ssm = self.config.ssm
        if ssm is None:
            self._override = 1.0
            return False, False
        distance = float(image[ssm.distance_input])
        v = allowed_robot_speed_mps(distance, ssm.separation) if math.isfinite(distance) else math.inf
        self._override = min(1.0, v / ssm.nominal_tcp_speed_mps)
        return v < ssm.min_speed_mps, distance < ssm.warning_distance_m

    def _write_outputs(self, t: float, image: SignalImage) -> None:
        """Outputs as a function of the state (a Moore machine): always consistent with it."""
        state = self.machine.state
        stopping = state in (PROTECTIVE, EMERGENCY)
        if state == EMERGENCY:
            category = self.config.estop_category
            power = category == 1 and self.machine.time_in_state(t) < self.config.stop1_delay_s
        elif state == PROTECTIVE:
            category, power = 2, True
        else:
            category, power = NO_STOP, True
        for r in self.config.robots:
            request = f"{r}.stop_request"   # the cell controller's fault stop (cell_faults)
            image[f"{r}.stop"] = stopping or (request in image and bool(image[request]))
            image[f"{r}.reduced_speed"] = state != NORMAL
            image[f"{r}.speed_override"] = self._override
        image["safety.stop_category"] = category
        image["safety.power_on"] = power
        image["safety.state"] = state
        image["safety.cause"] = ",".join(self._causes)

    # --- report ------------------------------------------------------------------------------
    def time_in_state_s(self) -> dict[str, float]:
        """Seconds spent in each state so far."""
        return dict(self.machine.state_time_s)

    def report(self) -> dict[str, object]:
        """The `safety` section of the JSON report: times lost and the state changes."""
        times = self.time_in_state_s()
        return {
            "time_in_state_s": times,
            "time_lost_s": {k: times[k] for k in (REDUCED, PROTECTIVE, EMERGENCY)},
            "time_by_cause_s": dict(self.time_by_cause_s),
            "stops": sum(1 for e in self.events if e[2] in (PROTECTIVE, EMERGENCY)),
            "events": [{"t": t, "kind": f"safety.{to}", "detail": f"{frm} -> {to} ({why})"}
                       for t, frm, to, why in self.events],
        }

    def describe(self) -> str:
        """The safety table as text."""
        return self.machine.describe()
