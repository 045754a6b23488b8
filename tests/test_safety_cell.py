"""The safety half of the running cell, checked from the simulated physics.

Each scenario of scenarios/safety_*.toml runs once per module (the TCP position is traced at every
PLC scan from MuJoCo's `site_xpos` of the `tcp` site); the invariants are the issue's: TCP speed
<= 250 mm/s while the operator is on the mat (after the reaction time), standstill within the
stopping time of a protective or emergency stop, no motion before the reset, the cycle resumes,
every part accounted for, no contact of the robot with the machine, the fence or the operator.
A hypothesis property test (derandomized) drives random sequences of safety events.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cell.build.assemble import device_spec
from cell.build.safety_layout import CURTAIN, add_safety, curtain_geometry
from cell.errors import ScenarioError
from cell.runner import Cell, build_cell, run_cell, scenario_with
from cell.scenario import load
from cell.scenario.events import EventSpec
from cell.sim.parts import FINISHED, IN_PROCESS, SCRAPPED, WAITING
from cell.sim.safety_beams import BeamCaster
from cell.sim.blocks.floor_mat import MAT_RELEASE_DELAY_S
from cell.sim.blocks.safety_scanner import OPERATOR_HALF_BREADTH_M

REDUCED_MPS = 0.250        # ISO 10218-1 5.6
STANDSTILL_MPS = 0.001     # the brief's standstill: TCP below 1 mm/s
MOVING_MPS = 0.05          # clearly moving again
STOPS = ("protective_stop", "emergency_stop")


@dataclass
class Trace:
    """Per scan: time, TCP position, safety state and inputs."""
    t: list[float] = field(default_factory=list)
    tcp: list[np.ndarray] = field(default_factory=list)
    state: list[str] = field(default_factory=list)
    mat: list[bool] = field(default_factory=list)
    on_mat: list[bool] = field(default_factory=list)    # a foot wholly on the plate (MuJoCo)
    near_mat: list[bool] = field(default_factory=list)  # any foot over the plate at all

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        t = np.array(self.t)
        p = np.array(self.tcp)
        speed = np.r_[0.0, np.linalg.norm(np.diff(p, axis=0), axis=1) / np.diff(t)]
        return t, speed, np.array(self.state), np.array(self.mat)


FEET = ("op1/foot_l", "op1/foot_r")
PLATE = "mat1/plate"
STANDING_M = 0.01   # a foot's sole within 1 cm of the plate's top counts as standing on it


def _feet_on_plate(m, d) -> tuple[bool, bool]:
    """From the operator's and the mat's true geometry in MuJoCo, not from the mat's signal:
    (some foot stands wholly on the plate, some foot is over the plate at all). A foot is a
    capsule: its axis segment, widened by its radius, is its footprint."""
    plate = d.geom(PLATE)
    half = m.geom(PLATE).size
    R = plate.xmat.reshape(3, 3)
    top = float(plate.xpos[2] + half[2])
    wholly = over = False
    for name in FEET:
        g, mg = d.geom(name), m.geom(name)
        r, h = float(mg.size[0]), float(mg.size[1])
        axis = g.xmat.reshape(3, 3)[:, 2]
        ends = [R.T @ (g.xpos + k * h * axis - plate.xpos) for k in (-1.0, 1.0)]
        sole = float(min(e[2] for e in ends)) + float(plate.xpos[2]) - r
        inside = all(abs(e[0]) <= half[0] - r and abs(e[1]) <= half[1] - r for e in ends)
        touching = any(abs(e[0]) <= half[0] + r and abs(e[1]) <= half[1] + r for e in ends)
        wholly |= inside and sole <= top + STANDING_M
        over |= touching
    return wholly, over


@dataclass
class Run:
    cell: Cell
    report: dict[str, Any]
    trace: Trace


def _run(scenario, duration_s: float) -> Run:
    cell = build_cell(scenario_with(scenario, 0, duration_s, None))
    trace = Trace()
    d, site, img = cell.plant.d, cell.cmap.tcp_site, cell.image

    def on_scan(t: float) -> None:
        trace.t.append(t)
        trace.tcp.append(d.site_xpos[site].copy())
        trace.state.append(str(img["safety.state"]))
        trace.mat.append(bool(img["safety.mat_pressed"]))
        on, near = _feet_on_plate(cell.plant.m, d)
        trace.on_mat.append(on)
        trace.near_mat.append(near)

    cell.sim.on_scan = on_scan
    return Run(cell, run_cell(cell, 0, duration_s), trace)


def _reaction_s(run: Run) -> float:
    """ISO 13855 T of the cell (measured robot stop + sensor + controller) plus one scan."""
    return run.cell.safety.curtain_check.stopping_time_s + run.cell.scenario.run.scan_s


def _intervals(t: np.ndarray, flags: np.ndarray) -> list[tuple[float, float]]:
    """(start, end) times of the runs of True in `flags`."""
    out, start = [], None
    for ti, f in zip(t, flags):
        if f and start is None:
            start = ti
        elif not f and start is not None:
            out.append((start, ti))
            start = None
    if start is not None:
        out.append((start, float(t[-1])))
    return out


def check_invariants(run: Run) -> None:
    """The issue's invariants on one run (asserts)."""
    t, speed, state, mat = run.trace.arrays()
    react = _reaction_s(run)
    on_mat, near_mat = np.array(run.trace.on_mat), np.array(run.trace.near_mat)
    # reduced speed whenever the operator stands on the mat (the operator's and the plate's true
    # positions in MuJoCo), after the reaction time
    for a, b in _intervals(t, on_mat):
        sel = (t >= a + react) & (t < b)
        assert np.all(speed[sel] <= REDUCED_MPS), (a, b, float(speed[sel].max()))
    # and the mat's output never sees an operator who is nowhere over it (release delay allowed)
    for a, b in _intervals(t, mat & ~near_mat):
        assert b - a <= MAT_RELEASE_DELAY_S + 2 * run.cell.scenario.run.scan_s, (a, b)
    # standstill within the stopping time, and until the stop ends (no motion before reset)
    for a, b in _intervals(t, np.isin(state, STOPS)):
        sel = (t >= a + react) & (t < b)
        assert np.all(speed[sel] < STANDSTILL_MPS), (a, b, float(speed[sel].max()))
    # a stop ends only while a reset pulse is held (no automatic reset configured)
    sc = run.cell.scenario
    resets = [e.t_s for e in sc.events if e.kind == "reset"]
    for tt, frm, to, _ in run.cell.safety.controller.events:
        if frm in STOPS:
            assert any(r - 1e-9 <= tt <= r + sc.safety.reset_pulse_s for r in resets), (tt, frm, to)
    # every part accounted for, none lost to the safety stops
    parts = run.cell.plant.ledger.parts
    assert all(p.state in (WAITING, IN_PROCESS, FINISHED, SCRAPPED) for p in parts)
    assert not [p for p in parts if p.state == SCRAPPED]
    counts = run.report
    assert counts["parts_released"] == len(parts) == sum(
        counts[k] for k in ("parts_completed", "parts_in_process", "parts_waiting", "parts_scrapped"))
    # no contact of the robot with anything (machine, conveyor, fence, operator, curtain, mat)
    assert run.report["contacts"] == []


SCENARIO_S = {"safety_intrusion": 32.0, "safety_warning_zone": 34.0, "safety_estop": 30.0}


@pytest.fixture(scope="module", params=sorted(SCENARIO_S))
def scenario_run(request) -> Run:
    return _run(load(request.param), SCENARIO_S[request.param])


def test_invariants_hold_in_each_safety_scenario(scenario_run: Run) -> None:
    check_invariants(scenario_run)


def test_each_scenario_reaches_its_safety_state_and_resumes(scenario_run: Run) -> None:
    t, speed, state, mat = scenario_run.trace.arrays()
    name = scenario_run.cell.scenario.name
    expected = {"safety_intrusion": "protective_stop", "safety_warning_zone": "reduced_speed",
                "safety_estop": "emergency_stop"}[name]
    assert expected in set(state)
    last = float(t[state == expected][-1])
    after = t > last
    assert np.any(speed[after] > MOVING_MPS)        # the robot moves again
    done = [e["t"] for e in scenario_run.report["events"] if e["kind"] == "part_completed"]
    assert any(x > last for x in done)               # and parts keep completing
    section = scenario_run.report["safety"]
    assert section["time_lost_total_s"] > 0.0
    assert section["throughput_without_losses_parts_per_h"] >= section["throughput_parts_per_h"]
    # category 1 e-stop: the drives' power is cut once, after the controlled stop; never otherwise
    assert section["power_cuts"] == (1 if name == "safety_estop" else 0)


def test_reduced_speed_is_slower_than_the_unguarded_cycle(scenario_run: Run) -> None:
    """Reduced speed really limits the arm: the same moves run at up to ~1 m/s otherwise."""
    t, speed, state, mat = scenario_run.trace.arrays()
    assert speed[state == "normal"].max() > 2.0 * REDUCED_MPS


def test_category_0_stop_brakes_and_resumes() -> None:
    sc = load("safety_estop")
    sc = dataclasses.replace(sc, safety=dataclasses.replace(sc.safety, estop_category=0))
    run = _run(sc, 12.0)
    check_invariants(run)
    t, speed, state, _ = run.trace.arrays()
    assert run.report["safety"]["power_cuts"] == 1
    assert speed[np.searchsorted(t, 5.15)] > 1.0   # braked from a full-speed slew
    assert np.any(speed[t > 8.5] > MOVING_MPS)


@pytest.mark.parametrize("x", [-0.35, 0.0, 0.3, 1.5])
def test_cast_beams_equal_mujoco_rangefinders(x: float) -> None:
    """The per-scan rays read what the curtain model's own rangefinder sensors read."""
    sc = load("safety_intrusion")
    spec = mujoco.MjSpec()
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[5, 5, 0.1])
    add_safety(spec, sc, device_spec("operator"), rangefinders=True)
    m = spec.compile()
    d = mujoco.MjData(m)
    d.qpos[m.jnt_qposadr[m.joint("op1/x").id]] = x
    d.qpos[m.jnt_qposadr[m.joint("op1/y").id]] = 2.0   # in the fence plane, the curtain's line
    mujoco.mj_forward(m, d)
    geometry = curtain_geometry(sc.safety)
    sensors = d.sensordata[[m.sensor(f"{CURTAIN}beam{k}").adr[0] for k in range(geometry.n_beams)]]
    cast = BeamCaster(m, d, CURTAIN, geometry.n_beams, geometry.width_m).readings()
    np.testing.assert_allclose(cast, sensors, atol=1e-9)
    assert (np.min(sensors) < geometry.width_m - 0.01) == (abs(x) < 0.8)


@pytest.mark.parametrize("severity", ["error", "warning"])
def test_curtain_too_close_to_the_hazard(severity: str) -> None:
    sc = load("safety_intrusion")
    sc = dataclasses.replace(sc, safety=dataclasses.replace(
        sc.safety, hazard_distance_m=0.3, iso13855_severity=severity))
    if severity == "error":
        with pytest.raises(ScenarioError, match=r"S = K T \+ C = \d+ mm .* 300 mm: too close"):
            build_cell(sc)
    else:
        cell = build_cell(sc)
        warn = [e for e in cell.events if e["kind"] == "iso13855"]
        assert warn and warn[0]["level"] == "WARN" and "too close (warning)" in warn[0]["detail"]


def test_safety_events_need_the_safety_devices() -> None:
    sc = load("robot_centred")
    sc = dataclasses.replace(sc, events=(EventSpec(t_s=1.0, kind="estop_press"),))
    with pytest.raises(ScenarioError, match="enabled = true"):
        build_cell(sc)


def test_ssm_override_follows_the_sensed_distance() -> None:
    """ISO/TS 15066 SSM: the override is the allowed speed at the sensed distance / nominal."""
    sc = load("safety_intrusion")
    ssm = dataclasses.replace(sc.safety.ssm, enabled=True)
    sc = dataclasses.replace(sc, events=(), safety=dataclasses.replace(
        sc.safety, ssm=ssm, operator_xy=(0.0, 2.6)))
    cell = build_cell(scenario_with(sc, 0, 0.5, None))
    cell.sim.advance(0.5)
    img, d = cell.image, cell.plant.d
    p = d.body("op1/operator").xpos[:2]   # the operator body's true position in MuJoCo
    pts = np.vstack([d.xpos[sorted(cell.cmap.robot_bodies)][:, :2], d.site_xpos[cell.cmap.tcp_site][:2]])
    distance = float(np.min(np.hypot(*(pts - p).T))) - OPERATOR_HALF_BREADTH_M
    assert float(img["safety.operator_distance_m"]) == pytest.approx(distance, abs=0.01)
    # ISO/TS 15066 5.5.4, written out: S_p(v_r) = v_h (T_r + T_s) + v_r T_r + S_s + C + Z_d + Z_r
    # with T_s = v_r / a and S_s = v_r^2 / (2 a); the commanded speed is the largest v_r whose
    # S_p fits in the sensed distance (or the nominal speed when that fits).
    sp = cell.safety.controller.config.ssm.separation
    v = float(img["r1.speed_override"]) * ssm.nominal_tcp_speed_mps
    a = sp.braking_decel_mps2

    def s_p(v_r: float) -> float:
        return (sp.human_speed_mps * (sp.reaction_time_s + v_r / a) + v_r * sp.reaction_time_s
                + v_r ** 2 / (2 * a) + sp.intrusion_m + sp.human_uncertainty_m + sp.robot_uncertainty_m)

    if v < ssm.nominal_tcp_speed_mps - 1e-9:
        assert s_p(v) == pytest.approx(distance, abs=0.01)
    else:
        assert s_p(v) <= distance + 0.01
    assert str(img["safety.state"]) == ("reduced_speed" if distance < ssm.warning_distance_m
                                        else "normal")


# ---------------------------------------------------------------------- property test
WALK_IN = ((0.0, 2.5, 0.2), (0.0, 1.6, 1.0), (0.0, 2.5, 0.0), (1.0, 3.2, 0.0))
WALK_MAT = ((0.0, 2.5, 2.0), (1.0, 3.2, 0.0))


def _incident(kind: str, t: float, hold: float) -> tuple[list[EventSpec], float]:
    """The events of one incident from t, and the time it is over (reset given)."""
    if kind == "estop":
        return [EventSpec(t_s=t, kind="estop_press"), EventSpec(t_s=t + hold, kind="estop_release"),
                EventSpec(t_s=t + hold + 0.5, kind="reset")], t + hold + 0.5
    if kind == "gate":
        return [EventSpec(t_s=t, kind="gate_open", duration_s=hold),
                EventSpec(t_s=t + hold + 1.0, kind="reset")], t + hold + 1.0
    if kind == "curtain":   # in and out through the curtain takes 4.1 s at 1.6 m/s
        return [EventSpec(t_s=t, kind="operator_walk", waypoints=WALK_IN),
                EventSpec(t_s=t + 4.5, kind="reset")], t + 4.5
    return [EventSpec(t_s=t, kind="operator_walk", waypoints=WALK_MAT)], t + 3.6


@settings(max_examples=3, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(kinds=st.lists(st.sampled_from(["estop", "gate", "curtain", "mat"]), min_size=1, max_size=2),
       start=st.floats(4.0, 10.0), hold=st.floats(0.5, 2.0), category=st.sampled_from([0, 1]))
def test_random_safety_events_keep_the_invariants(kinds, start, hold, category) -> None:
    events: list[EventSpec] = []
    t = start
    for kind in kinds:
        ev, t = _incident(kind, t, hold)
        events += ev
        t += 0.5
    sc = load("safety_intrusion")
    sc = dataclasses.replace(sc, events=tuple(events),
                             safety=dataclasses.replace(sc.safety, estop_category=category))
    run = _run(sc, t + 3.0)
    check_invariants(run)
    states = set(run.trace.state)
    expect = {"estop": "emergency_stop", "gate": "protective_stop", "curtain": "protective_stop",
              "mat": "reduced_speed"}
    assert {expect[k] for k in kinds} <= states


def test_opening_the_gate_is_a_protective_stop_until_closed_and_reset() -> None:
    """The gate leaf swings open in MuJoCo; its angle sensor (the gate switch) stops the robot."""
    sc = dataclasses.replace(load("safety_intrusion"), events=(
        EventSpec(t_s=0.5, kind="gate_open", duration_s=1.0), EventSpec(t_s=1.5, kind="reset"),
        EventSpec(t_s=2.5, kind="reset")))
    cell = build_cell(scenario_with(sc, 0, 3.0, None))
    seen: list[tuple[float, bool, str]] = []
    cell.sim.on_scan = lambda t: seen.append(
        (t, bool(cell.image["safety.gate_closed"]), str(cell.image["safety.state"])))
    cell.sim.advance(3.0)
    opened = [t for t, closed, _ in seen if not closed]
    assert opened and 0.5 <= opened[0] < 0.6            # the switch opens within 0.1 s
    at = {round(t, 2): state for t, _, state in seen}
    assert at[1.6] == "protective_stop"                 # reset while still open: ignored
    assert at[2.6] == "normal"                          # closed, then reset


def test_every_safety_event_kind_is_declared_and_handled() -> None:
    from cell.scenario.events import EVENT_KINDS
    from cell.sim.safety_events import HANDLED_KINDS
    assert set(HANDLED_KINDS) <= set(EVENT_KINDS)
    assert {"operator_walk", "estop_press", "estop_release", "reset", "gate_open",
            "gate_close"} == set(HANDLED_KINDS)
