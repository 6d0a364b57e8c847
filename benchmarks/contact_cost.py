"""What the terrain's contacts cost, and what the cheaper choices do to a walking policy.

For each variant of the run's env (solver iterations, which links touch the ground, the
heightfield's resolution, the physics step), drives the run's deterministic policy in it:

- cost: 64 robots on the curriculum's starting rows for `--steps` control steps, one physics
  thread; the process's CPU seconds inside MuJoCo's stepping and in the whole env step, per
  1000 robot control steps, and the contacts per robot at the end. CPU time, not wall time,
  so that other work on the machine does not move the figures (much);
- walking: `mademos eval`'s measure on the starting rows and on row 9 (64 robots, one 20 s
  episode, seed 1) of the same policy, not retrained: how far the variant moves the physics
  the policy learned on.

    python benchmarks/contact_cost.py RUN [--steps 200] [--json FILE] [--variants a,b]

Prints a markdown table, one row per variant.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import mujoco
import numpy as np

from mademos.defaults import EVAL_ROBOTS, EVAL_SEED
from mademos.loaded_run import load_run
from mademos.workflows.evaluation import evaluate

HARDEST_ROW = 9
VARIANTS = {
    "today": {},
    "solver 10/10": {"sim": {"solver_iterations": 10, "line_search_iterations": 10}},
    "solver 4/8": {"sim": {"solver_iterations": 4, "line_search_iterations": 8}},
    "feet touch the ground": {"sim": {"ground_contact": "feet"}},
    "heightfield 0.1 m": {"terrain": {"horizontal_scale": 0.1}},
    "feet + solver 4/8": {
        "sim": {"ground_contact": "feet", "solver_iterations": 4, "line_search_iterations": 8}
    },
    "physics 0.01 s x 2 (PD 100 Hz)": {"sim": {"timestep": 0.01, "substeps": 2}},
}


def cost(run, overrides: dict, steps: int) -> dict:
    """CPU milliseconds per 1000 robot steps in physics and in the env step, and contacts."""
    sim_overrides = {**overrides.get("sim", {}), "nthread": 1}
    env = run.make_env(EVAL_ROBOTS, view="agents", **{**overrides, "sim": sim_overrides})
    robots = env.env
    physics = robots.sim.step
    spent = [0.0]

    def timed(ctrl):
        start = time.process_time()
        diverged = physics(ctrl)
        spent[0] += time.process_time() - start
        return diverged

    robots.sim.step = timed
    try:
        obs, _ = env.reset(seed=EVAL_SEED)
        obs, *_ = env.step(run.policy(obs))  # warm-up
        spent[0], start = 0.0, time.process_time()
        for _ in range(steps):
            obs, *_ = env.step(run.policy(obs))
        total = time.process_time() - start
        contacts = contacts_per_robot(robots)
    finally:
        env.close()
    per_thousand = 1000.0 / (steps * EVAL_ROBOTS)
    return {
        "physics_cpu_ms_per_1k": 1000 * spent[0] * per_thousand,
        "step_cpu_ms_per_1k": 1000 * total * per_thousand,
        "contacts_per_robot": contacts,
    }


def contacts_per_robot(robots) -> float:
    """The mean number of MuJoCo contacts of the robots in their current states."""
    model, data = robots.sim.model, mujoco.MjData(robots.sim.model)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    counts = []
    for state in robots.sim.state:
        mujoco.mj_setState(model, data, state, spec)
        mujoco.mj_forward(model, data)
        counts.append(data.ncon)
    return float(np.mean(counts))


def walking(run, overrides: dict) -> dict:
    start = evaluate(run, EVAL_ROBOTS, seed=EVAL_SEED, **overrides)
    hardest = evaluate(run, EVAL_ROBOTS, seed=EVAL_SEED, terrain_level=HARDEST_ROW, **overrides)
    return {
        "velocity_fraction": start["forward_velocity"] / start["target_velocity"],
        "upright": start["survival_rate"],
        "row9_velocity_fraction": hardest["forward_velocity"] / hardest["target_velocity"],
        "row9_upright": hardest["survival_rate"],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run", type=Path)
    parser.add_argument("--steps", type=int, default=200)
    parser.add_argument("--variants", help="comma-separated names (default: all)")
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    names = args.variants.split(",") if args.variants else list(VARIANTS)
    run = load_run(args.run)
    rows = []
    for name in names:
        row = {"variant": name, **cost(run, VARIANTS[name], args.steps)}
        row.update(walking(run, VARIANTS[name]))
        rows.append(row)
        print(json.dumps(row), flush=True)
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2))
    base = rows[0]["step_cpu_ms_per_1k"]
    print(
        "\n| variant | physics CPU ms / 1k robot steps | env step CPU ms / 1k | of today | "
        "contacts / robot | velocity (starting rows) | upright | row 9 velocity | row 9 upright |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(
            f"| {r['variant']} | {r['physics_cpu_ms_per_1k']:.0f} | {r['step_cpu_ms_per_1k']:.0f} "
            f"| {r['step_cpu_ms_per_1k'] / base:.2f} | {r['contacts_per_robot']:.1f} "
            f"| {100 * r['velocity_fraction']:.0f}% | {100 * r['upright']:.0f}% "
            f"| {100 * r['row9_velocity_fraction']:.0f}% | {100 * r['row9_upright']:.0f}% |"
        )


if __name__ == "__main__":
    main()
