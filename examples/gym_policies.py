"""Evaluate policies on the WorkCell Gymnasium env: the built-in sequencer and a random masked one.

    python examples/gym_policies.py [SCENARIO] [--duration S] [--episodes N] [--seed N]
                                    [--json PATH]

Each policy runs `--episodes` episodes of `--duration` simulated seconds (episode k with seed
`--seed` + k); a row per policy gives the parts finished per episode, the throughput over the
episode (parts per hour of simulated time), the return, the decisions and the wall time.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from typing import Any

import gymnasium

import cell  # noqa: F401  (registers workcell/WorkCell-v0)
from cell.gym import ENV_ID, MaskedRandomPolicy, SequencerPolicy, run_episode

SECONDS_PER_HOUR = 3600.0


def evaluate(scenario: str, policy_name: str, duration_s: float, episodes: int,
             seed: int) -> dict[str, Any]:
    """Mean figures of `policy_name` ("sequencer" or "random") over `episodes` episodes."""
    env = gymnasium.make(ENV_ID, scenario=scenario, duration_s=duration_s)
    policy = (SequencerPolicy.for_env(env) if policy_name == "sequencer"
              else MaskedRandomPolicy(seed))
    wall0 = time.perf_counter()
    runs = [run_episode(env, policy, seed=seed + k) for k in range(episodes)]
    wall = time.perf_counter() - wall0
    env.close()
    parts = [r["parts_completed"] for r in runs]
    sim = sum(r["sim_time_s"] for r in runs)
    return {"policy": policy_name, "scenario": scenario, "episodes": episodes,
            "parts_per_episode": sum(parts) / episodes,
            "throughput_per_hour": sum(parts) / sim * SECONDS_PER_HOUR,
            "return_per_episode": sum(r["return"] for r in runs) / episodes,
            "decisions_per_episode": sum(r["decisions"] for r in runs) / episodes,
            "wall_s": wall}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", nargs="?", default="robot_centred_2mc")
    ap.add_argument("--duration", type=float, default=300.0, help="simulated s per episode")
    ap.add_argument("--episodes", type=int, default=2)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--json", help="write the rows as JSON to this path")
    args = ap.parse_args(argv)
    rows = [evaluate(args.scenario, name, args.duration, args.episodes, args.seed)
            for name in ("sequencer", "random")]
    print(f"{args.scenario}: {args.episodes} episodes of {args.duration:g} s")
    print(f"{'policy':<10} {'parts/episode':>13} {'parts/h':>8} {'return':>8} "
          f"{'decisions':>9} {'wall s':>7}")
    for r in rows:
        print(f"{r['policy']:<10} {r['parts_per_episode']:>13.1f} {r['throughput_per_hour']:>8.1f} "
              f"{r['return_per_episode']:>8.2f} {r['decisions_per_episode']:>9.1f} "
              f"{r['wall_s']:>7.1f}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
