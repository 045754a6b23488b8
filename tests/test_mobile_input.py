"""Bad input for the mobile cell (layout = "mobile", [rail]): one line naming the file, the key
and what was expected, exit code 2 (`workcell check`)."""

from __future__ import annotations

import pytest

from cell.cli import main
from cell.scenario.loader import SCENARIOS_DIR
from cli_helpers import check_edited_scenario

NAME = "mobile_rail"

# (case, edits of mobile_rail.toml, words the one error line must contain)
BAD_RAILS = [
    ("a negative travel", (("length_m = 3.0", "length_m = -1.0"),),
     ("rail.length_m", "expected a number in [0.5, 20.0]")),
    ("a speed of zero", (("speed_mps = 1.0", "speed_mps = 0"),), ("rail.speed_mps", "expected")),
    ("a start with one number", (("start_xy = [0.0, 0.0]", "start_xy = [0.0]"),),
     ("rail.start_xy", "expected a list of 2 numbers")),
    ("coordinated not a boolean", (("coordinated = true", 'coordinated = "yes"'),),
     ("rail.coordinated", "expected true or false")),
    ("an unknown rail key", (("[rail]\n", "[rail]\ntravel = 2\n"),), ("rail.travel", "unknown key")),
    ("home beyond the travel", (("home_m = 0.0", "home_m = 4.0"),),
     ("rail.home_m", "expected a track position in [0, 3]")),
    ("a rail in a robot-centred cell", (('layout = "mobile"', 'layout = "robot_centred"'),),
     ("rail", 'belongs to layout = "mobile"')),
    ("a base on the track", (('base_yaw_deg = 0.0', 'base_xyz = [0.0, 0.0, 0.45]'),),
     ("robot.base_xyz", "stands on the carriage of rail 'tr1'")),
    ("another rail named", (('kind = "arm6"', 'kind = "arm6"\nrail = "tr9"'),),
     ("robot.rail", "expected 'tr1'")),
    ("a fixed fence size on the track", (("[gripper]", "[safety]\nenabled = true\n"
                                                       "fence_side_m = 4.0\n\n[gripper]"),),
     ("safety.fence_side_m", "sized from the track's travel and the arm's reach")),
    ("a machine on the track", (("xyz = [0.6, -0.80, 0.0]", "xyz = [0.6, -0.40, 0.0]"),),
     ("machines[0].xyz", "overlaps rail tr1")),
]


@pytest.mark.parametrize("case,edits,words", BAD_RAILS, ids=[c[0] for c in BAD_RAILS])
def test_bad_rail_input_is_one_line_and_exit_2(case, edits, words, tmp_path, capsys):
    check_edited_scenario(NAME, edits, words, tmp_path, capsys)


def test_a_mobile_layout_without_a_rail_table(tmp_path, capsys):
    text = (SCENARIOS_DIR / f"{NAME}.toml").read_text()
    start, end = text.index("[rail]"), text.index("[robot]")
    path = tmp_path / "cell.toml"
    path.write_text(text[:start] + text[end:])
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "rail: expected a [rail] table" in err[0], err
