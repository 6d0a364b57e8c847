"""Survey: does every URDF in a folder load as a robot and build as an env?

For each `.urdf` file under FOLDER, two checks run in their own subprocess with a timeout:

- `branches`: `mademos branches PATH` (the CLI);
- `env`: `make("terrain", urdf=PATH, num_envs=2)`, reset, five zero-action steps (only for
  files whose `branches` check loaded).

Each check ends as `ok`, `clean error` (exit 2 with one `mademos: error:` line on stderr) or
`FAILURE` (a traceback, another exit status, or a timeout). Prints a Markdown summary.

    python benchmarks/urdf_survey.py FOLDER [--timeout 60]
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import time
from pathlib import Path

ENV_CHECK = """
import sys
import numpy as np
from mademos.envs import make
from mademos.errors import MademosError
try:
    env = make("terrain", urdf=sys.argv[1], num_envs=2)
    env.reset(seed=0)
    for _ in range(5):
        env.step(np.zeros((2, env.robot.num_motors)))
except MademosError as err:
    print(f"mademos: error: {err}", file=sys.stderr)
    sys.exit(2)
print(f"{env.model.nbody} bodies, {env.model.nu} actuators")
"""


def run(command: list[str], timeout: float) -> tuple[str, str]:
    """Runs one check; returns (outcome, detail): detail is the summary line or the error."""
    try:
        done = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return "FAILURE", f"timed out after {timeout:.0f} s"
    errors = [line for line in done.stderr.splitlines() if line.startswith("mademos: error:")]
    if done.returncode == 0:
        return "ok", done.stdout.strip().splitlines()[0] if done.stdout.strip() else ""
    if done.returncode == 2 and len(errors) == 1 and "Traceback" not in done.stderr:
        return "clean error", errors[0].removeprefix("mademos: error: ")
    last = done.stderr.strip().splitlines()[-1:] or [f"exit status {done.returncode}"]
    return "FAILURE", f"exit {done.returncode}: {last[0]}"


def summary_of_branches(line: str) -> str:
    """`robot X: 12 motors, 4 branches (...)` -> `12 motors, 4 branches`."""
    match = re.search(r"(\d+ motors, \d+ branches)", line)
    return match.group(1) if match else line


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", type=Path)
    parser.add_argument("--timeout", type=float, default=60.0, help="seconds per check")
    args = parser.parse_args()
    mademos = str(Path(sys.executable).with_name("mademos"))
    rows = []
    for path in sorted(args.folder.rglob("*.urdf")):
        start = time.perf_counter()
        outcome, detail = run([mademos, "branches", str(path)], args.timeout)
        if outcome == "ok":
            detail = summary_of_branches(detail)
            env_outcome, env_detail = run(
                [sys.executable, "-c", ENV_CHECK, str(path)], args.timeout
            )
        else:
            env_outcome, env_detail = "-", ""
        seconds = time.perf_counter() - start
        rows.append((path.relative_to(args.folder), outcome, detail, env_outcome, env_detail))
        print(
            f"{path.relative_to(args.folder)}: {outcome} / {env_outcome} ({seconds:.1f} s)",
            file=sys.stderr,
        )
    print_table(rows)


def print_table(rows: list[tuple]) -> None:
    for column, title in ((1, "branches"), (3, "env")):
        counts: dict[str, int] = {}
        for row in rows:
            counts[row[column]] = counts.get(row[column], 0) + 1
        print(f"- `{title}`: " + ", ".join(f"{n} {k}" for k, n in sorted(counts.items())))
    print(f"- files: {len(rows)}\n")
    print("| file | branches | detail | env | detail |")
    print("|---|---|---|---|---|")
    for path, outcome, detail, env_outcome, env_detail in rows:
        cells = [f"`{path}`", outcome, detail, env_outcome, env_detail]
        print("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")


if __name__ == "__main__":
    main()
