"""Plant side of the safety devices: beams, mat, gate, e-stop -> `safety.*` inputs; operator; power.

A PlantIO block (cell.sim.loop): `read(t, img)` runs right after the plant samples its inputs,
`write(t, img)` right after it applies its outputs, once per scan each.
- read: applies the scenario's safety events that are due (`HANDLED_KINDS`), then samples the
  light curtain's beams (`safety.curtain_clear`, rays cast by cell.sim.safety_beams), the floor mat's touch force
  (`safety.mat_pressed`), the gate's angle (`safety.gate_closed`), the e-stop button
  (`safety.estop_ok`), the reset button (`safety.reset`) and, for SSM, the sensed operator
  distance (`safety.operator_distance_m`).
- write: the operator's servo targets along its walking path, the gate actuator, and the drives'
  power from `safety.power_on` (cell.sim.safety_power), and logs the safety controller's state
  changes.
The losses of the `safety` report section are integrated here per scan (`report`);
`disabled_safety_section` is the same section, with the same keys, for a cell without safety
devices.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable

import mujoco
import numpy as np

from cell.build.cellmap import CellMap
from cell.build.safety_layout import CURTAIN, FENCE, MAT, OPERATOR, curtain_geometry
from cell.devices.fence import GATE_OPEN_RAD, gate_closed
from cell.devices.floor_mat import mat_pressed
from cell.devices.light_curtain import curtain_clear
from cell.devices.operator import SERVO_ACTUATORS, OperatorPath
from cell.errors import ScenarioError
from cell.scenario import Scenario
from cell.scenario.events import EventSpec
from cell.sim.safety_beams import BeamCaster
from cell.sim.safety_power import DrivePower

HANDLED_KINDS: tuple[str, ...] = ("operator_walk", "estop_press", "estop_release", "reset",
                                  "gate_open", "gate_close")
# Half the operator's overall breadth with the arms (models/operator/README.md: 0.55 m): the sensed
# distance is to the person's outline, not to the pelvis, m.
OPERATOR_HALF_BREADTH_M = 0.275
# Off-delay of the mat output: a foot landing on the mat's edge bounces the force around the
# threshold for a few steps; the output is held pressed this long after the force drops (a
# release delay errs on the safe side; the mat's detection itself is not delayed), s.
MAT_RELEASE_DELAY_S = 0.1
STOP_STATES = ("protective_stop", "emergency_stop")
REDUCED_STATE = "reduced_speed"
NORMAL_STATE = "normal"
SECONDS_PER_HOUR = 3600.0


@dataclass(frozen=True)
class _Action:
    t_s: float
    kind: str
    event: EventSpec


def safety_events(scenario: Scenario) -> list[EventSpec]:
    """The scenario's safety events; ScenarioError if there are any without `[safety]` enabled."""
    events = [e for e in scenario.events if e.kind in HANDLED_KINDS]
    if events and not scenario.safety.enabled:
        kinds = ", ".join(sorted({e.kind for e in events}))
        raise ScenarioError(f"{scenario.source or scenario.name}: events {kinds}: expected "
                            "[safety] enabled = true (no safety devices in the cell)")
    for e in events:
        if e.kind == "operator_walk" and not e.waypoints:
            raise ScenarioError(f"{scenario.source or scenario.name}: operator_walk at t_s = "
                                f"{e.t_s}: expected waypoints [[x, y, dwell_s], ...]")
    return events


def _adr(m: mujoco.MjModel, name: str) -> int:
    return int(m.sensor_adr[m.sensor(name).id])


class SafetyIO:
    """The safety devices' sensors and actuators; see the module docstring."""

    def __init__(self, cmap: CellMap, scenario: Scenario, d: mujoco.MjData, robot: Any,
                 log: Callable[[float, str, str, str], None]) -> None:
        m = cmap.model
        self.m, self.d, self.robot, self.log = m, d, robot, log
        self.sc = scenario
        sf = scenario.safety
        self.curtain = curtain_geometry(sf)
        self.beams = BeamCaster(m, d, CURTAIN, self.curtain.n_beams, self.curtain.width_m)
        self.mat_adr = _adr(m, f"{MAT}mat")
        self.gate_adr = _adr(m, f"{FENCE}gate_pos")
        self.gate_act = m.actuator(f"{FENCE}gate").id
        self.op_act = np.array([m.actuator(f"{OPERATOR}{a}").id for a in SERVO_ACTUATORS])
        self.op_qpos = np.array([m.jnt_qposadr[m.joint(f"{OPERATOR}{j}").id] for j in ("x", "y", "yaw")])
        self.op_site = m.site(f"{OPERATOR}pelvis").id
        self.robot_points = np.array(sorted(cmap.robot_bodies))
        self.tcp_site = cmap.tcp_site
        self.power = DrivePower(m, cmap)
        self.scan_s = scenario.run.scan_s
        actions = []
        for e in safety_events(scenario):
            actions.append(_Action(e.t_s, e.kind, e))
            if e.kind == "gate_open" and e.duration_s > 0.0:
                actions.append(_Action(e.t_s + e.duration_s, "gate_close", e))
        self.actions = sorted(actions, key=lambda a: a.t_s)   # stable: file order at equal times
        self._next = 0
        self.estop_pressed = False
        self.gate_open = False
        self._reset_until = -math.inf
        self._mat_until = -math.inf
        self.path: OperatorPath | None = None
        x0, y0 = sf.operator_xy
        self._hold = np.array([x0, y0, 0.0, 0.0, 0.0, 0.0])
        d.qpos[self.op_qpos] = (x0, y0, 0.0)
        d.ctrl[self.op_act] = self._hold
        mujoco.mj_forward(m, d)
        self._state = "normal"
        self.lost_s = {REDUCED_STATE: 0.0, "protective_stop": 0.0, "emergency_stop": 0.0}
        self.log_events: list[dict[str, Any]] = []
        self._has_distance: bool | None = None

    # ------------------------------------------------------------------ PlantIO
    def read(self, t: float, img) -> None:
        """Due events, then the safety inputs from the simulated devices."""
        while self._next < len(self.actions) and self.actions[self._next].t_s <= t + 1e-9:
            self._apply(t, self.actions[self._next])
            self._next += 1
        s = self.d.sensordata
        img["safety.curtain_clear"] = curtain_clear(self.beams.readings(), self.curtain.width_m)
        if mat_pressed(float(s[self.mat_adr])):
            self._mat_until = t + MAT_RELEASE_DELAY_S
        img["safety.mat_pressed"] = t < self._mat_until
        img["safety.gate_closed"] = gate_closed(float(s[self.gate_adr]))
        img["safety.estop_ok"] = not self.estop_pressed
        img["safety.reset"] = t < self._reset_until
        if self._has_distance is None:
            self._has_distance = "safety.operator_distance_m" in img.names()
        if self._has_distance:
            img["safety.operator_distance_m"] = self.operator_distance_m()
        self._account(str(img["safety.state"]))

    def write(self, t: float, img) -> None:
        """Operator and gate actuators, drive power, and the log of safety state changes."""
        d = self.d
        d.ctrl[self.op_act] = self.path.servo_targets(t) if self.path is not None else self._hold
        d.ctrl[self.gate_act] = GATE_OPEN_RAD if self.gate_open else 0.0
        self.power.set(bool(img["safety.power_on"]))
        state = str(img["safety.state"])
        if state != self._state:
            cause = str(img["safety.cause"]) or ("reset" if self._state in STOP_STATES
                                                 else "warning zone clear")
            level = "WARN" if state in STOP_STATES else "INFO"
            self._note(t, level, f"safety.{state}", f"{self._state} -> {state} ({cause})")
            self._state = state

    # ------------------------------------------------------------------ events
    def _apply(self, t: float, a: _Action) -> None:
        e = a.event
        if a.kind == "operator_walk":
            here = self.d.qpos[self.op_qpos]
            waypoints = [(float(here[0]), float(here[1]), 0.0)] + [tuple(w) for w in e.waypoints]
            self.path = OperatorPath(waypoints, speed_mps=self.sc.safety.operator_speed_mps,
                                     mode="dwell", start_s=t, initial_yaw=float(here[2]))
            end = self.path.position(self.path.end_s)
            self._hold = np.array([end[0], end[1], self.path.yaw(self.path.end_s), 0.0, 0.0, 0.0])
            detail = f"operator walks {len(e.waypoints)} waypoints until t = {self.path.end_s:.2f} s"
        elif a.kind == "estop_press":
            self.estop_pressed, detail = True, "emergency stop pressed"
        elif a.kind == "estop_release":
            self.estop_pressed, detail = False, "emergency stop released"
        elif a.kind == "reset":
            self._reset_until = t + self.sc.safety.reset_pulse_s
            detail = "reset pressed"
        elif a.kind == "gate_open":
            self.gate_open, detail = True, "gate opened"
        else:
            self.gate_open, detail = False, "gate closed"
        self._note(t, "INFO", f"event.{a.kind}", detail)

    def _note(self, t: float, level: str, kind: str, detail: str) -> None:
        self.log_events.append({"t": round(float(t), 6), "kind": kind, "detail": detail})
        self.log(t, level, kind, detail)

    # ------------------------------------------------------------------ sensing
    def operator_position(self) -> np.ndarray:
        """World (x, y) of the operator's pelvis, m."""
        return self.d.site_xpos[self.op_site][:2].copy()

    def operator_distance_m(self) -> float:
        """Sensed horizontal distance from the operator's outline to the nearest robot point, m.

        The robot points are its bodies' origins and the TCP, as a scanner's protective field
        around the robot would be drawn; the uncertainty terms of SSM cover the link radii.
        """
        p = self.d.site_xpos[self.op_site][:2]
        pts = np.vstack([self.d.xpos[self.robot_points][:, :2], self.d.site_xpos[self.tcp_site][:2]])
        return max(0.0, float(np.min(np.linalg.norm(pts - p, axis=1))) - OPERATOR_HALF_BREADTH_M)

    # ------------------------------------------------------------------ report
    def _account(self, state: str) -> None:
        """Per scan: a stop loses the scan; reduced speed loses the path time not run."""
        if state in STOP_STATES:
            self.lost_s[state] += self.scan_s
        elif state == REDUCED_STATE and getattr(self.robot, "moving", False):
            rate = float(self.robot.scaler.rate)
            self.lost_s[REDUCED_STATE] += max(0.0, 1.0 - rate) * self.scan_s

    def report(self, controller: Any, sim_time_s: float, parts_completed: int) -> dict[str, Any]:
        """The `safety` section of the JSON report (the ISO 13855 verdict is CellSafety's)."""
        return {"enabled": True, **controller.report(),
                **loss_figures(self.lost_s, self.log_events, self.power.cuts, sim_time_s,
                               parts_completed)}


def loss_figures(lost_s: dict[str, float], log_events: list[dict[str, Any]], power_cuts: int,
                 sim_time_s: float, parts_completed: int) -> dict[str, Any]:
    """Time lost by state, throughput with and without it, the safety log and its counts."""
    lost = {k: round(v, 3) for k, v in lost_s.items()}
    total = sum(lost_s.values())
    hours = sim_time_s / SECONDS_PER_HOUR
    with_losses = parts_completed / hours if hours > 0 else 0.0
    productive_h = max(sim_time_s - total, 1e-9) / SECONDS_PER_HOUR
    counts: dict[str, int] = {}
    for e in log_events:
        counts[e["kind"]] = counts.get(e["kind"], 0) + 1
    return {
        "time_lost_s": lost,
        "time_lost_total_s": round(total, 3),
        "throughput_parts_per_h": round(with_losses, 3),
        "throughput_without_losses_parts_per_h": round(parts_completed / productive_h, 3)
        if hours > 0 else 0.0,
        "counts": counts,
        "log": list(log_events),
        "power_cuts": power_cuts,
    }


def disabled_safety_section(sim_time_s: float, parts_completed: int) -> dict[str, Any]:
    """The `safety` section of a cell without safety devices: the keys of an enabled one, the
    whole run in the normal state, nothing lost, no ISO 13855 check (its figures None)."""
    lost = {REDUCED_STATE: 0.0, **{state: 0.0 for state in STOP_STATES}}
    return {"enabled": False,
            "time_in_state_s": {NORMAL_STATE: sim_time_s, **lost}, "time_lost_s": lost,
            "time_by_cause_s": {}, "stops": 0, "events": [],
            **loss_figures(lost, [], 0, sim_time_s, parts_completed),
            "iso13855": {"required_mm": None, "distance_mm": None, "stopping_time_s": None,
                         "ok": None, "message": "no light curtain: [safety] is not enabled"}}
