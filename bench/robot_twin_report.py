"""The figures and verdict of bench/robot_twin.py, and its printed table.

Verdict: the physics a twin could save is, per moving phase, the CPU of the eligible calls'
`mj_step` times (1 - twin cost / cell cost), the cost ratio measured on the sampled calls (the
twin's step and its write-back against the cell's step from the same state); from it go the
test's own CPU (the stillness check and the clearance at every moving call, and the look-ahead
of the calls that then were not eligible: on an eligible call the look-ahead is the twin's step).
As a share of the run's CPU (less this script's probes), and the real-time factor the run would
have had (simulated seconds over CPU seconds), against the targets.
"""

from __future__ import annotations

from typing import Any

from rich.console import Console
from rich.table import Table

MOVING = ("moving_held", "moving_empty")
# The speed targets, real-time factor over a whole shift (README, Speed).
TARGET_RTF = {"robot_centred": 100.0, "robot_centred_double": 60.0, "robot_centred_2mc": 50.0}


def verdict(scenario: str, sim: Any, sc: Any, acc: dict, totals: dict, one_call: dict,
            stretches: list[dict], cpu: float, wall: float, cpu_phys: float, probe: float,
            variants: dict, events: int, exact_tol: float) -> dict[str, Any]:
    """The JSON record (module docstring)."""
    dt = float(sim.plant.m.opt.timestep)
    base_cpu = cpu - probe
    phases, saved, test_cpu, saved_raw = {}, 0.0, 0.0, 0.0
    for p, a in acc.items():
        n = max(a["steps"], 1)
        f = {"sim_s": a["steps"] * dt, "steps": int(a["steps"]),
             "physics_share": a["cpu_s"] / max(cpu_phys, 1e-12),
             "us_per_step_cpu": a["cpu_s"] / n * 1e6}
        if p in MOVING:
            cell_s, twin_s = totals[f"{p}_cell_s"], totals[f"{p}_twin_s"]
            ratio = twin_s / cell_s if cell_s else None
            test = a["still_cpu_s"] + a["clear_cpu_s"] + a["ahead_wasted_cpu_s"]
            gain = a["eligible_cpu_s"] * (1.0 - ratio) if ratio is not None else 0.0
            # The bound: the twin's mj_step alone (no write-back), the test free.
            raw = (twin_s - totals[f"{p}_writeback_s"]) / cell_s if cell_s else None
            gain_raw = a["eligible_cpu_s"] * (1.0 - raw) if raw is not None else 0.0
            saved += gain
            saved_raw += gain_raw
            test_cpu += test
            ns = max(totals[f"{p}_sample_steps"], 1)
            f.update({"eligible_steps": int(a["eligible_steps"]),
                      "eligible_share_of_steps": a["eligible_steps"] / n,
                      "eligible_share_of_physics_cpu": a["eligible_cpu_s"] / max(a["cpu_s"], 1e-12),
                      "rest_moving_share": a["rest_moving_steps"] / n,
                      "not_clear_share": a["not_clear_steps"] / n,
                      "cell_us_per_step_sampled": cell_s / ns * 1e6,
                      "twin_us_per_step_sampled": twin_s / ns * 1e6,
                      "twin_over_cell": ratio, "twin_step_only_over_cell": raw,
                      "saved_cpu_s_step_only_test_free": gain_raw,
                      "writeback_us_per_step_sampled": totals[f"{p}_writeback_s"] / ns * 1e6,
                      "sampled_steps": int(totals[f"{p}_sample_steps"]),
                      "test_cpu_s": test, "test_us_per_call": test / max(a["tested_calls"], 1) * 1e6,
                      "clear_us_per_test": a["clear_cpu_s"] / max(a["tests"], 1) * 1e6,
                      "still_us_per_call": a["still_cpu_s"] / max(a["tested_calls"], 1) * 1e6,
                      "ahead_us_per_test": a["ahead_cpu_s"] / max(a["tests"], 1) * 1e6,
                      "saved_cpu_s": gain})
        phases[p] = f
    scans = round(sim.t / sc.run.scan_s)
    net = saved - test_cpu
    tested = sum(acc[p]["tested_calls"] for p in MOVING)
    rtf_now = sim.t / max(base_cpu, 1e-9)
    rtf_twin = sim.t / max(base_cpu - net, 1e-9)
    drift = {k: max((s[k] for s in stretches), default=0.0)
             for k in ("max_robot_qpos", "max_tcp_mm", "end_robot_qpos", "end_robot_qvel",
                       "end_part_qpos", "end_part_qvel", "end_tcp_mm")}
    exact_stretches = sum(1 for s in stretches if s["max_robot_qpos"] <= exact_tol
                          and s["end_robot_qpos"] <= exact_tol and s["end_robot_qvel"] <= exact_tol
                          and s["end_part_qpos"] <= exact_tol)
    clears = [v.clear for v in variants.values()]
    return {"scenario": scenario, "sim_s": sim.t, "cpu_s": cpu, "wall_s": wall,
            "probe_cpu_s": probe, "run_cpu_s": base_cpu, "physics_cpu_s": cpu_phys,
            "physics_share_cpu": cpu_phys / max(base_cpu, 1e-9), "scans": scans,
            "coasted_s": sim.quiet.skipped_s if sim.quiet is not None else 0.0,
            "phases": phases, "events": events,
            "twins": {str(list(k)): {"nbody": v.twin.model.nbody, "nv": v.twin.model.nv,
                                      "nu": v.twin.model.nu, "ngeom": v.twin.model.ngeom,
                                      "candidate_pairs": v.clear.n_pairs}
                      for k, v in list(variants.items())[:3]},
            "twin_variants": len(variants), "twin_build_cpu_s": totals["build_cpu_s"],
            "clearance": {"near_pairs_per_test": sum(c.near_pairs for c in clears)
                          / max(sum(acc[p]["tests"] for p in MOVING), 1),
                          "pose_checks": sum(c.pose_checks for c in clears),
                          "missed_contacts_sampled": int(totals["missed_contacts"]),
                          "missed_contacts_live": int(totals["missed_contacts_live"]),
                          "samples": int(totals["samples"])},
            "exactness": {"one_call_max": one_call, "tolerance": exact_tol,
                          "stretches": len(stretches), "exact_stretches": exact_stretches,
                          "longest_stretch_steps": max((s["steps"] for s in stretches), default=0),
                          "mean_stretch_steps": sum(s["steps"] for s in stretches)
                          / max(len(stretches), 1), "drift_max": drift},
            "verdict": {"saved_physics_cpu_s": saved, "test_cpu_s": test_cpu,
                        "test_us_per_scan": test_cpu / max(scans, 1) * 1e6,
                        "test_us_per_moving_call": test_cpu / max(tested, 1) * 1e6,
                        "net_cpu_s": net, "net_share_of_run_cpu": net / max(base_cpu, 1e-9),
                        "rtf_cpu_now": rtf_now, "rtf_cpu_with_twin": rtf_twin,
                        "bound_saved_cpu_s": saved_raw,
                        "bound_share_of_run_cpu": saved_raw / max(base_cpu, 1e-9),
                        "rtf_cpu_bound": sim.t / max(base_cpu - saved_raw, 1e-9),
                        "target_rtf": TARGET_RTF.get(scenario)}}


def print_report(r: dict[str, Any]) -> None:
    """The rich table of one cell's record."""
    con = Console(width=170)
    v = r["verdict"]
    con.print(f"[bold]{r['scenario']}[/]: {r['sim_s']:.0f} s simulated, run CPU {r['run_cpu_s']:.1f} s "
              f"(probes {r['probe_cpu_s']:.1f} s apart), physics {100 * r['physics_share_cpu']:.0f} % "
              f"of it, coasted {r['coasted_s']:.0f} s; {r['twin_variants']} twin variants")
    t = Table(title="robot twin: eligible share, cost and saving by phase (CPU)")
    for c in ("phase", "simulated s", "share of physics", "eligible (steps)", "eligible (physics CPU)",
              "rest moving", "not clear", "cell us/step", "twin us/step", "twin/cell", "test us/call",
              "saved CPU s"):
        t.add_column(c, justify="right")
    for p, f in r["phases"].items():
        if "eligible_steps" not in f:
            t.add_row(p, f"{f['sim_s']:.0f}", f"{100 * f['physics_share']:.0f} %", *["-"] * 9)
            continue
        ratio = f["twin_over_cell"]
        t.add_row(p, f"{f['sim_s']:.0f}", f"{100 * f['physics_share']:.0f} %",
                  f"{100 * f['eligible_share_of_steps']:.0f} %",
                  f"{100 * f['eligible_share_of_physics_cpu']:.0f} %",
                  f"{100 * f['rest_moving_share']:.0f} %", f"{100 * f['not_clear_share']:.0f} %",
                  f"{f['cell_us_per_step_sampled']:.1f}", f"{f['twin_us_per_step_sampled']:.1f}",
                  "-" if ratio is None else f"{ratio:.2f}", f"{f['test_us_per_call']:.0f}",
                  f"{f['saved_cpu_s']:.2f}")
    con.print(t)
    e, c = r["exactness"], r["clearance"]
    con.print(f"exactness: one call max |twin - cell| robot qpos {e['one_call_max']['robot_qpos']:.1e}, "
              f"qvel {e['one_call_max']['robot_qvel']:.1e}, part qpos {e['one_call_max']['part_qpos']:.1e}; "
              f"{e['exact_stretches']} of {e['stretches']} stretches within {e['tolerance']:.0e} "
              f"(mean {e['mean_stretch_steps']:.0f} steps, longest {e['longest_stretch_steps']}); "
              f"worst drift: robot qpos {e['drift_max']['max_robot_qpos']:.1e} rad, "
              f"tcp {e['drift_max']['max_tcp_mm']:.1e} mm")
    con.print("not still outside the twin (steps, by the body that moved most): " + ", ".join(
        f"{k} {int(x)}" for k, x in list(r.get("rest_moving_by_body_steps", {}).items())[:6]))
    for p in MOVING:
        f = r["phases"][p]
        con.print(f"{p}: twin {f['twin_us_per_step_sampled']:.1f} us per step of which write-back "
                  f"{f['writeback_us_per_step_sampled']:.1f}; test per call: stillness "
                  f"{f['still_us_per_call']:.0f} us, clearance {f['clear_us_per_test']:.0f} us, "
                  f"look-ahead {f['ahead_us_per_test']:.0f} us")
    con.print(f"clearance: {c['near_pairs_per_test']:.1f} pairs per test to mj_geomDistance, "
              f"{c['pose_checks']} pose-by-pose checks; contacts the test missed: "
              f"{c['missed_contacts_sampled']} of {c['samples']} sampled calls, "
              f"{c['missed_contacts_live']} live")
    tgt = v["target_rtf"]
    con.print(f"[bold]verdict[/]: saved physics {v['saved_physics_cpu_s']:.2f} s - test "
              f"{v['test_cpu_s']:.2f} s ({v['test_us_per_scan']:.0f} us per scan) = "
              f"{v['net_cpu_s']:.2f} s, {100 * v['net_share_of_run_cpu']:.1f} % of the run's CPU; "
              f"real-time factor {v['rtf_cpu_now']:.1f} -> {v['rtf_cpu_with_twin']:.1f}"
              + (f" (target {tgt:.0f})" if tgt else ""))
    con.print(f"bound (the twin's mj_step alone, no write-back, the test free): "
              f"{v['bound_saved_cpu_s']:.2f} s, {100 * v['bound_share_of_run_cpu']:.1f} % of the run's "
              f"CPU, real-time factor {v['rtf_cpu_bound']:.1f}")
