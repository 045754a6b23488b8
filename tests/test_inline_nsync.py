"""The non-synchronous (power-and-free) in-line cell, scenarios/in_line_nonsync.toml, run whole.

Hand-worked from the scenario: part types A and B, half each; st1 seals A round the lid
(`lid_round`, 0.413 m) and B along the bead (`edge_bead`, 0.16 m), st2 the other way round; a
carrier exchange at a station takes h = 2 x 0.3 s (lift down, up) + 2 x 0.08 s (gate down, up)
+ 0.24 m / 0.30 m/s (the next carrier up one pitch) = 1.56 s. The intermittent line of
scenarios/in_line_intermittent.toml has the same seams, robots and stations (st1 `lid_round`,
st2 `edge_bead`), so its run measures the station times of both seams and its index time; a
station's time for a seam does not depend on which station (each robot stands alike before its
station). On the same sequence of part types, the intermittent line's cycle at each index is
the longest station time of the parts present plus the index time (st1 works part i while st2
works part i - 2: nest 1 and nest 3); the non-synchronous line's is about the bottleneck's mean
over the mix, max over stations of sum(share x (t + h)), as the buffers let each station work at
its own pace.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from report_contract import schema_problems

from cell.runner import build_cell, run_cell, run_scenario
from cell.scenario import load
from cell.scenario.loader import SCENARIOS_DIR

NAME = "in_line_nonsync"
PARTS = 10
H_S = 2 * 0.3 + 2 * 0.08 + 0.24 / 0.30
TOL_M = 0.0015                      # the stations' seam tolerance
LID_HALF_Y_M, BEAD_HALF_X_M, SEAM_Z_M = 0.065, 0.08, 0.025
PROGRAMS = {"st1": {"A": "lid_round", "B": "edge_bead"},
            "st2": {"A": "edge_bead", "B": "lid_round"}}


@pytest.fixture(scope="module")
def nsync():  # type: ignore[no-untyped-def]
    """A run of PARTS parts, the tcp sampled in the located part's frame while sealing."""
    sc = load(str(SCENARIOS_DIR / f"{NAME}.toml"))
    sc = dataclasses.replace(sc, run=dataclasses.replace(sc.run, parts=PARTS, duration_s=400.0))
    cell = build_cell(sc)
    loop, d = cell.loop, cell.plant.d
    tcp = {st.spec.name: cell.cmap.robots[i].tcp_site for i, st in enumerate(cell.stations)}
    passes: dict[str, list[dict]] = {"st1": [], "st2": []}

    def sample(t: float) -> None:
        for st in ("st1", "st2"):
            if cell.image[f"{st}.process_on"] is not True:
                if passes[st] and passes[st][-1]["open"]:
                    passes[st][-1]["open"] = False
                continue
            k = loop.carrier_at(st)
            if not passes[st] or not passes[st][-1]["open"]:
                passes[st].append({"open": True, "carrier": k, "type": loop.tag_type[k],
                                   "tag": cell.image[f"tf1.{st}.tag"], "points": []})
            s = loop.part_site(k)
            R = d.site_xmat[s].reshape(3, 3)
            passes[st][-1]["points"].append(R.T @ (d.site_xpos[tcp[st]] - d.site_xpos[s]))
    cell.sim.on_scan = sample
    report = run_cell(cell, PARTS, 400.0)
    return cell, report, passes


@pytest.fixture(scope="module")
def intermittent() -> dict:
    return run_scenario(str(SCENARIOS_DIR / "in_line_intermittent.toml"), parts=4)


def test_every_part_is_accounted_for_and_the_report_validates(nsync) -> None:  # type: ignore[no-untyped-def]
    _, r, _ = nsync
    assert r["parts_completed"] >= PARTS
    assert r["parts_released"] == (r["parts_completed"] + r["parts_in_process"]
                                   + r["parts_waiting"] + r["parts_scrapped"] + r["parts_missed"])
    assert r["parts_scrapped"] == 0
    assert schema_problems(r) == []
    tf = r["transfer"]
    assert tf["kind"] == "non_synchronous"
    assert sum(tf["parts_by_type"].values()) == r["parts_released"]
    for st in ("st1", "st2"):
        assert set(r["stations"][st]) >= {"robot", "busy_share", "parts_done", "parts_missed",
                                          "parts_rejected", "seam_rms_mm", "seam_max_mm"}
        assert r["stations"][st]["seam_max_mm"] < 1.5


def test_buffers_stay_within_capacity(nsync) -> None:  # type: ignore[no-untyped-def]
    _, r, _ = nsync
    for st, buf in r["transfer"]["buffers"].items():
        counts = [n for _, n in buf["occupancy"]]
        assert max(counts) == buf["max"] <= buf["capacity"] == 3
        times = [t for t, _ in buf["occupancy"]]
        assert times == sorted(times)
    assert r["transfer"]["buffers"]["st1"]["max"] >= 1     # the line queued before st1


def test_the_tag_picks_the_program_and_the_tcp_traces_its_seam(nsync) -> None:  # type: ignore[no-untyped-def]
    _, _, passes = nsync
    for st, runs in passes.items():
        done = [run for run in runs if not run["open"]]     # the run may end mid-seam
        assert len(done) >= PARTS
        for run in done:
            assert run["tag"] == run["type"] in ("A", "B")
            p = np.array(run["points"])
            assert np.all(np.abs(p[:, 2] - SEAM_Z_M) < TOL_M)
            if PROGRAMS[st][run["type"]] == "lid_round":
                # the lid's rounded rectangle: both long sides, 65 mm either side of the centre
                assert p[:, 1].min() == pytest.approx(-LID_HALF_Y_M, abs=TOL_M)
                assert p[:, 1].max() == pytest.approx(LID_HALF_Y_M, abs=TOL_M)
                assert p[:, 0].max() == pytest.approx(0.085, abs=TOL_M)
            else:
                # the bead: along x on the centreline, 80 mm either side
                assert np.all(np.abs(p[:, 1]) < TOL_M)
                assert p[:, 0].min() == pytest.approx(-BEAD_HALF_X_M, abs=TOL_M)
                assert p[:, 0].max() == pytest.approx(BEAD_HALF_X_M, abs=TOL_M)


def _intermittent_mix_cycle(types: list[str], t_lid: float, t_bead: float,
                            t_index: float) -> float:
    """Mean cycle of the intermittent line over `types`: st1 works part i, st2 part i - 2."""
    t1 = {"A": t_lid, "B": t_bead}
    t2 = {"A": t_bead, "B": t_lid}
    cycles = [max(t1[types[i]], t2[types[i - 2]]) + t_index for i in range(2, len(types))]
    return float(np.mean(cycles))


def test_the_non_synchronous_line_beats_the_intermittent_on_the_same_mix(nsync, intermittent) -> None:  # type: ignore[no-untyped-def]
    cell, r, _ = nsync
    im = intermittent["transfer"]
    t_lid, t_bead = im["station_times_s"]["st1"], im["station_times_s"]["st2"]
    t_index = im["index_time_s"]
    # the intermittent line's own cycle is its slowest station plus the index (st1's lid)
    assert im["cycle_s"] == pytest.approx(t_lid + t_index, abs=0.05)
    types = cell.load.loaded_types[:PARTS]
    assert set(types) == {"A", "B"}
    intermittent_mix = _intermittent_mix_cycle(types, t_lid, t_bead, t_index)
    share = {k: types.count(k) / len(types) for k in ("A", "B")}
    nsync_hand = max(share["A"] * (t_lid + H_S) + share["B"] * (t_bead + H_S),
                     share["A"] * (t_bead + H_S) + share["B"] * (t_lid + H_S))
    measured = r["transfer"]["cycle_s"]
    assert measured == pytest.approx(nsync_hand, rel=0.15)
    assert measured < intermittent_mix
    # the station robots' measured times by part type are the intermittent line's for the seam
    work = r["transfer"]["stations"]
    assert work["st1"]["work_by_type_s"]["A"] == pytest.approx(t_lid, abs=0.15)
    assert work["st2"]["work_by_type_s"]["A"] == pytest.approx(t_bead, abs=0.15)


# The intermittent line on the same mix (scenarios/in_line_intermittent_mix.toml): per index,
# its cycle runs past the hand-worked figure from the planned program times by what the plan
# leaves out: each of a program's five moves ends one path sample (4 ms) after its last point,
# the two fine points (approach, home) settle within IN_POSITION_TOL_RAD (servo lag), and the
# start and done handshakes take a scan each. Bounded here by SETTLE_MARGIN_S; against the
# robots' own measured program times the cycle is the handshakes' two scans at most.
SCAN_S = 0.010
SETTLE_MARGIN_S = 0.10


@pytest.fixture(scope="module")
def intermittent_mix():  # type: ignore[no-untyped-def]
    """The intermittent line on in_line_nonsync's mix and seed, PARTS parts, run whole."""
    sc = load(str(SCENARIOS_DIR / "in_line_intermittent_mix.toml"))
    cell = build_cell(sc)
    report = run_cell(cell, PARTS, 400.0)
    return cell, report


def test_the_intermittent_line_runs_the_mix_and_each_index_waits_for_the_slower_part(
        nsync, intermittent_mix) -> None:  # type: ignore[no-untyped-def]
    ncell, _, _ = nsync
    cell, r = intermittent_mix
    assert r["parts_completed"] >= PARTS and r["parts_scrapped"] == 0
    assert r["parts_released"] == (r["parts_completed"] + r["parts_in_process"]
                                   + r["parts_waiting"] + r["parts_scrapped"] + r["parts_missed"])
    assert schema_problems(r) == []
    types = cell.line.loaded_types
    assert types[:PARTS] == ncell.load.loaded_types[:PARTS]      # same seed, same sequence
    for st in cell.stations:                  # each part's program by its type, every seam good
        assert st.robot.runs_by_type == {t: types[:sum(st.robot.runs_by_type.values())].count(t)
                                         for t in ("A", "B")}
        assert all(not g.rejected and g.max_mm < 1.5 for g in st.gauge.results)
    planned = cell.type_times_s()
    c, idx = cell.line.cycle_starts_s, cell.line.index_times_s
    p1, p2 = (s.robot.program_times_s for s in cell.stations)
    assert len(c) > PARTS
    for k in range(len(c) - 1):      # st1 (nest 1) works part k, st2 (nest 3) part k - 2
        present = [("st1", k)] + ([("st2", k - 2)] if k >= 2 else [])
        hand = max(planned[st][types[i]] for st, i in present) + idx[k]
        assert 0.0 <= c[k + 1] - c[k] - hand <= SETTLE_MARGIN_S
        measured = max([p1[k]] + ([p2[k - 2]] if k >= 2 else [])) + idx[k]
        assert c[k + 1] - c[k] == pytest.approx(measured + SCAN_S, abs=SCAN_S + 1e-6)


def test_the_non_synchronous_line_beats_the_simulated_intermittent_line_on_the_same_mix(
        nsync, intermittent_mix) -> None:  # type: ignore[no-untyped-def]
    _, r, _ = nsync
    _, ri = intermittent_mix
    assert r["transfer"]["cycle_s"] < ri["transfer"]["cycle_s"]
    # the mix costs the intermittent line: the longer seam turns up at one station or the other
    assert ri["transfer"]["cycle_s"] > max(ri["transfer"]["station_times_analytic_s"].values()) \
        + ri["transfer"]["index_time_s"]
