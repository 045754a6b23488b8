"""Safety controller: causes -> states and outputs, priority, reset rules, time accounting."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cell.safety_distance import SeparationParameters, allowed_robot_speed_mps
from cell.signals import SignalImage
from controllers.safety import (
    EMERGENCY,
    NORMAL,
    PROTECTIVE,
    REDUCED,
    SAFETY_TABLE,
    STATES,
    SafetyController,
)
from controllers.safety_config import NO_STOP, SafetyConfig, SsmConfig
from controllers.table import check

SCAN_S = 0.01
CLEAR = {"safety.estop_ok": True, "safety.gate_closed": True, "safety.curtain_clear": True,
         "safety.mat_pressed": False, "safety.reset": False}


class Rig:
    """A safety controller on its own signal image, scanned every SCAN_S."""

    def __init__(self, config: SafetyConfig = SafetyConfig()) -> None:
        self.c = SafetyController(config)
        self.img = SignalImage()
        self.c.declare(self.img)
        self.t = 0.0
        self.c.scan(self.t, self.img)

    def scan(self, n: int = 1, **inputs: bool | float) -> str:
        for name, value in inputs.items():
            self.img[name.replace("__", ".")] = value
        for _ in range(n):
            self.t = round(self.t + SCAN_S, 9)
            self.c.scan(self.t, self.img)
        return self.c.state

    def reset(self) -> str:
        self.scan(safety__reset=True)
        return self.scan(safety__reset=False)

    def outputs(self) -> tuple[object, ...]:
        i = self.img
        return (i["r1.stop"], i["r1.reduced_speed"], i["safety.stop_category"],
                i["safety.power_on"], i["safety.state"])


def test_table_is_sound_and_prints_every_state() -> None:
    assert check(SAFETY_TABLE) == []
    text = SafetyController().describe()
    assert all(s in text for s in STATES)


def test_starts_normal_at_full_speed() -> None:
    r = Rig()
    assert r.outputs() == (False, False, NO_STOP, True, NORMAL)
    assert r.img["r1.speed_override"] == 1.0


@pytest.mark.parametrize(
    ("signal", "value", "outputs"),
    [
        ("safety.mat_pressed", True, (False, True, NO_STOP, True, REDUCED)),
        ("safety.curtain_clear", False, (True, True, 2, True, PROTECTIVE)),
        ("safety.gate_closed", False, (True, True, 2, True, PROTECTIVE)),
        ("safety.estop_ok", False, (True, True, 1, True, EMERGENCY)),
    ],
)
def test_each_cause_gives_its_state_and_outputs(signal: str, value: bool, outputs: tuple) -> None:
    r = Rig()
    r.scan(**{signal.replace(".", "__"): value})
    assert r.outputs() == outputs


def test_estop_category_0_cuts_power_at_once() -> None:
    r = Rig(SafetyConfig(estop_category=0))
    r.scan(safety__estop_ok=False)
    assert r.outputs() == (True, True, 0, False, EMERGENCY)


def test_estop_category_1_cuts_power_after_the_controlled_stop() -> None:
    r = Rig(SafetyConfig(estop_category=1, stop1_delay_s=0.5))
    r.scan(safety__estop_ok=False)
    t0 = r.t
    powered = []
    for _ in range(70):
        r.scan()
        powered.append((round(r.t - t0, 6), r.img["safety.power_on"]))
    assert all(on for dt, on in powered if dt < 0.5)
    assert not any(on for dt, on in powered if dt >= 0.5)


@pytest.mark.parametrize(
    ("inputs", "state"),
    [
        ({"safety__estop_ok": False, "safety__curtain_clear": False, "safety__mat_pressed": True},
         EMERGENCY),
        ({"safety__gate_closed": False, "safety__mat_pressed": True}, PROTECTIVE),
        ({"safety__curtain_clear": False, "safety__gate_closed": False}, PROTECTIVE),
    ],
)
def test_priority_estop_over_protective_over_reduced(inputs: dict, state: str) -> None:
    assert Rig().scan(**inputs) == state


def test_estop_preempts_a_protective_stop() -> None:
    r = Rig()
    assert r.scan(safety__curtain_clear=False) == PROTECTIVE
    assert r.scan(safety__estop_ok=False) == EMERGENCY


def test_reduced_speed_ends_when_the_warning_zone_clears() -> None:
    r = Rig()
    assert r.scan(safety__mat_pressed=True) == REDUCED
    assert r.scan(safety__mat_pressed=False) == NORMAL


def test_no_resume_without_reset_while_the_zone_is_clear() -> None:
    r = Rig()
    r.scan(safety__curtain_clear=False)
    assert r.scan(500, safety__curtain_clear=True) == PROTECTIVE
    assert r.img["r1.stop"] is True
    assert r.reset() == NORMAL
    assert r.img["r1.stop"] is False


def test_no_resume_while_the_zone_is_occupied_even_with_reset() -> None:
    r = Rig()
    r.scan(safety__gate_closed=False)
    assert r.reset() == PROTECTIVE
    r.scan(safety__reset=True)  # held down while the gate closes: no new edge
    assert r.scan(50, safety__gate_closed=True) == PROTECTIVE
    assert r.scan(safety__reset=False) == PROTECTIVE
    assert r.reset() == NORMAL


def test_resume_into_reduced_speed_when_the_mat_is_still_pressed() -> None:
    r = Rig()
    r.scan(safety__curtain_clear=False, safety__mat_pressed=True)
    r.scan(safety__curtain_clear=True)
    assert r.reset() == REDUCED


def test_estop_needs_release_zone_clear_and_reset() -> None:
    r = Rig(SafetyConfig(auto_reset_delay_s=0.1))
    r.scan(safety__estop_ok=False, safety__gate_closed=False)
    assert r.reset() == EMERGENCY  # still pressed
    r.scan(safety__estop_ok=True)
    assert r.reset() == EMERGENCY  # gate still open
    assert r.scan(100, safety__gate_closed=True) == EMERGENCY  # no automatic reset of an e-stop
    assert r.reset() == NORMAL


def test_automatic_reset_after_the_delay_when_enabled() -> None:
    r = Rig(SafetyConfig(auto_reset_delay_s=2.0))
    r.scan(safety__curtain_clear=False)
    r.scan(100)  # 1 s occupied
    r.scan(safety__curtain_clear=True)
    t_clear = r.t
    states = []
    for _ in range(300):
        state = r.scan()
        states.append((round(r.t - t_clear, 6), state))
    assert all(s == PROTECTIVE for dt, s in states if dt < 2.0)
    assert all(s == NORMAL for dt, s in states if dt >= 2.0)


def test_automatic_reset_timer_restarts_when_the_zone_is_entered_again() -> None:
    r = Rig(SafetyConfig(auto_reset_delay_s=1.0))
    r.scan(safety__curtain_clear=False)
    r.scan(80, safety__curtain_clear=True)  # clear 0.8 s
    r.scan(safety__curtain_clear=False)
    assert r.scan(80, safety__curtain_clear=True) == PROTECTIVE  # 0.8 s again, not 1.6
    assert r.scan(30) == NORMAL


def test_time_in_each_state_adds_up_to_the_run() -> None:
    r = Rig()
    # a state's time runs from the scan that enters it to the scan that leaves it
    r.scan(100, safety__mat_pressed=True)  # reduced from 0.01 to 1.01
    r.scan(200, safety__curtain_clear=False)  # protective from 1.01 ...
    r.scan(50, safety__curtain_clear=True, safety__mat_pressed=False)
    r.reset()  # ... to the reset at 3.51, then normal
    r.scan(100, safety__estop_ok=False)  # emergency from 3.53 to the end at 4.52
    times = r.c.time_in_state_s()
    assert sum(times.values()) == pytest.approx(r.t)
    assert times[REDUCED] == pytest.approx(1.0, abs=1e-9)
    assert times[PROTECTIVE] == pytest.approx(2.5, abs=1e-9)
    assert times[EMERGENCY] == pytest.approx(1.0 - SCAN_S, abs=1e-9)
    report = r.c.report()
    assert report["stops"] == 2
    assert report["time_by_cause_s"]["safety.curtain_clear"] == pytest.approx(2.0, abs=1e-9)


SSM = SsmConfig(
    separation=SeparationParameters(reaction_time_s=0.1, braking_decel_mps2=3.0,
                                    intrusion_m=0.2, human_uncertainty_m=0.1),
    nominal_tcp_speed_mps=1.5, warning_distance_m=2.5, min_speed_mps=0.05,
)


@pytest.mark.parametrize("distance", [3.0, 2.0, 1.2, 0.8, 0.5])
def test_ssm_override_is_the_allowed_speed_from_iso_ts_15066(distance: float) -> None:
    r = Rig(SafetyConfig(ssm=SSM))
    state = r.scan(safety__operator_distance_m=distance)
    v = allowed_robot_speed_mps(distance, SSM.separation)
    assert r.img["r1.speed_override"] == pytest.approx(min(1.0, v / 1.5))
    if v < SSM.min_speed_mps:
        assert state == PROTECTIVE
    elif distance < SSM.warning_distance_m:
        assert state == REDUCED
    else:
        assert state == NORMAL


def test_ssm_stop_distance_is_the_standing_separation() -> None:
    # v_r = 0: S_p = v_h T_r + C + Z_d = 0.16 + 0.3 = 0.46 m
    r = Rig(SafetyConfig(ssm=SSM))
    assert r.scan(safety__operator_distance_m=0.45) == PROTECTIVE
    assert r.img["r1.speed_override"] == 0.0


# --- property test: random event sequences ----------------------------------------------------
# An event toggles one input (press/release the e-stop, open/close the gate, break/clear the
# curtain, step on/off the mat) or pulses the reset for one scan; then n scans pass.
TOGGLES = ("safety.estop_ok", "safety.gate_closed", "safety.curtain_clear", "safety.mat_pressed")
EVENTS = (*TOGGLES, "reset_pulse", "reset_hold")
STEP = st.tuples(st.sampled_from(EVENTS), st.integers(min_value=1, max_value=40))


@settings(derandomize=True, max_examples=200, deadline=None)
@given(steps=st.lists(STEP, min_size=1, max_size=30), category=st.sampled_from([0, 1]),
       auto=st.sampled_from([None, 0.05, 0.3]))
def test_random_sequences_keep_outputs_consistent_and_never_normal_with_a_cause(
    steps: list, category: int, auto: float | None
) -> None:
    cfg = SafetyConfig(estop_category=category, stop1_delay_s=0.2, auto_reset_delay_s=auto)
    r = Rig(cfg)
    inputs = dict(CLEAR)
    reset_last = False
    for event, n in steps:
        if event in TOGGLES:
            inputs[event] = not inputs[event]
        for k in range(n):
            inputs["safety.reset"] = (event == "reset_pulse" and k == 0) or event == "reset_hold"
            prev = r.c.state
            r.scan(**{name.replace(".", "__"): v for name, v in inputs.items()})
            edge = inputs["safety.reset"] and not reset_last
            reset_last = inputs["safety.reset"]
            state = r.c.state
            danger = not (inputs["safety.gate_closed"] and inputs["safety.curtain_clear"])
            clear = inputs["safety.estop_ok"] and not danger
            stop, reduced, cat, power, shown = r.outputs()
            # outputs are those of the state
            assert state in STATES and shown == state
            assert stop == (state in (PROTECTIVE, EMERGENCY))
            assert reduced == (state != NORMAL)
            assert cat == {NORMAL: NO_STOP, REDUCED: NO_STOP, PROTECTIVE: 2,
                           EMERGENCY: category}[state]
            assert power or state == EMERGENCY
            if state == EMERGENCY and category == 0:
                assert not power
            # never a weaker state than the active causes ask for
            if not inputs["safety.estop_ok"]:
                assert state == EMERGENCY
            elif danger:
                assert state in (PROTECTIVE, EMERGENCY)
            elif inputs["safety.mat_pressed"]:
                assert state != NORMAL
            # a stop ends only with the zone clear and a reset (or the enabled auto reset)
            if prev in (PROTECTIVE, EMERGENCY) and state not in (PROTECTIVE, EMERGENCY):
                assert clear
                assert edge or (prev == PROTECTIVE and auto is not None)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [({"estop_category": 2}, "0 or 1"), ({"stop1_delay_s": -1.0}, "stop1_delay_s"),
     ({"auto_reset_delay_s": -0.5}, "auto_reset_delay_s"), ({"robots": ()}, "robot")],
)
def test_bad_safety_config_is_a_scenario_error(kwargs: dict, match: str) -> None:
    from cell.errors import ScenarioError

    with pytest.raises(ScenarioError, match=match):
        SafetyConfig(**kwargs)


def test_shares_the_robot_signals_with_the_robot_controller() -> None:
    """Both declare r1.stop, r1.reduced_speed, r1.speed_override: same kinds and types."""
    import numpy as np

    from cell.kinematics import arm6_robot
    from cell.kinematics.arm6 import ARM6
    from controllers.robot import RobotController

    img = SignalImage()
    RobotController("r1", arm6_robot(), ARM6.vmax, ARM6.amax, {"home": np.zeros(6)}, {}).declare(img)
    SafetyController().declare(img)  # raises ScenarioError on a kind or type mismatch
    assert img.kind("r1.stop") == "DO" and img.kind("r1.speed_override") == "AO"
