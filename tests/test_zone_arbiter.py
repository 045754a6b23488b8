"""The shared zone's arbiter, scan by scan on a hand-built signal image: one robot at a time,
the first asker first, the grant held while its robot asks or is still inside."""

from __future__ import annotations

import pytest

from cell.errors import ScenarioError
from cell.signals import SignalImage
from controllers.zone import ZoneArbiter, ZoneConfig

ZONE = ZoneConfig("cv1", ("r1", "r2"))


def _image() -> tuple[SignalImage, ZoneArbiter]:
    img = SignalImage()
    for r in ZONE.robots:
        img.declare(ZONE.in_zone(r), "DO", False)
    arbiter = ZoneArbiter(ZONE)
    arbiter.declare(img)
    img.require(arbiter.signals(), "ZoneArbiter")
    return img, arbiter


def _grants(img: SignalImage) -> tuple[bool, bool]:
    return img["cv1.grant.r1"], img["cv1.grant.r2"]


def test_two_asking_at_once_one_waits_until_the_other_is_out():
    img, arbiter = _image()
    img["cv1.req.r1"] = img["cv1.req.r2"] = True
    arbiter.scan(0.00, img)
    assert _grants(img) == (True, False)          # a tie goes to the first in scenario order
    img["r1.in_zone.cv1"] = True
    arbiter.scan(0.01, img)
    img["cv1.req.r1"] = False                     # r1 has picked and is leaving, still inside
    arbiter.scan(0.02, img)
    assert _grants(img) == (True, False)
    img["r1.in_zone.cv1"] = False                 # r1 out of the zone
    arbiter.scan(0.03, img)
    assert _grants(img) == (False, True)
    assert img["cv1.zone_holder"] == "r2"
    assert arbiter.grants == {"r1": 1, "r2": 1}


def test_the_first_to_ask_is_served_first():
    img, arbiter = _image()
    img["cv1.req.r2"] = True
    arbiter.scan(0.00, img)
    assert _grants(img) == (False, True)
    img["cv1.req.r1"] = True                      # r1 asks later: it waits
    arbiter.scan(0.01, img)
    assert _grants(img) == (False, True)
    img["cv1.req.r2"] = False
    arbiter.scan(0.02, img)
    assert _grants(img) == (True, False)


def test_no_grant_while_a_robot_is_inside_without_one():
    img, arbiter = _image()
    img["r2.in_zone.cv1"] = True                  # e.g. stopped there before a restart
    img["cv1.req.r1"] = True
    arbiter.scan(0.00, img)
    assert _grants(img) == (False, False)
    img["r2.in_zone.cv1"] = False
    arbiter.scan(0.01, img)
    assert _grants(img) == (True, False)


def test_a_zone_needs_two_robots_of_their_own():
    with pytest.raises(ScenarioError, match="two or more robots"):
        ZoneConfig("cv1", ("r1",))
    with pytest.raises(ScenarioError, match="two or more robots"):
        ZoneConfig("cv1", ("r1", "r1"))
