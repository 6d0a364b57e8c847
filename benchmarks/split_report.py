"""The tables of docs/results/claim-3.md's "Why the humanoid's legs keep acting on its arms"
from the JSON that `benchmarks/split.sh` (or the same commands by hand) wrote into one
directory per run:

    python benchmarks/split_report.py SPLIT_DIR [SPLIT_DIR ...]

For each: the connection strengths C_ij and C_ij / C_jj as `mademos decouple` measured them,
the subsets at eta, one evaluation row per policy (last, eta's removal, the ablation
criterion's, the joint criterion's, the paper's subsets), the return by term where the paper's
subsets differ from the last policy, each connection's ablation cost beside its relative
strength, the joint criterion's trials, and the transfers of the paper's subsets.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

POLICIES = {
    "last-eval": "as trained",
    "eta-eval": "eta = 0.04 (the paper's rule)",
    "ablation-eval": "ablation criterion (each cut alone under --max-loss)",
    "joint-eval": "joint criterion (all the cuts together under --max-loss)",
    "paper-eval": "the paper's subsets (made by hand)",
}


def load(path: Path) -> dict | None:
    return json.loads(path.read_text()) if path.is_file() else None


def subsets_text(record: dict) -> str:
    return ", ".join("{" + ", ".join(s) + "}" for s in record["subsets"])


def strengths(record: dict) -> None:
    branches = record["branches"]
    for title, key in (("C_ij / C_jj", "relative_strength"), ("C_ij", "strength")):
        values = np.asarray(record[key])
        print(f"\n{title} (p = {record.get('p')}; row i = from, column j = to):\n")
        print("| from \\ to | " + " | ".join(branches) + " |")
        print("|---|" + "---|" * len(branches))
        for i, source in enumerate(branches):
            print(f"| {source} | " + " | ".join(f"{v:.3f}" for v in values[i]) + " |")
    print(f"\nAt eta = {record['eta']}: subsets {subsets_text(record)}")


def evaluations(directory: Path) -> None:
    print("\n| policy | velocity [m/s] | upright | return |")
    print("|---|---|---|---|")
    for name, label in POLICIES.items():
        row = load(directory / f"{name}.json")
        if row is None:
            continue
        print(
            f"| {label} | {row['forward_velocity']:.3f} ± {row['forward_velocity_ci95']:.3f} | "
            f"{row['survival_rate']:.2f} ± {row['survival_rate_ci95']:.2f} | "
            f"{row['episode_return']:.2f} ± {row['episode_return_ci95']:.2f} |"
        )
    last, paper = load(directory / "last-eval.json"), load(directory / "paper-eval.json")
    if last and paper:
        terms = sorted(k for k in last if k.startswith("return_"))
        moved = sorted(terms, key=lambda k: paper[k] - last[k])[:4]
        print(
            "\nThe terms that move most under the paper's subsets (return, last -> paper): "
            + "; ".join(f"{k[7:]} {last[k]:.2f} -> {paper[k]:.2f}" for k in moved)
        )


def ablation(directory: Path) -> None:
    record = load(directory / "ablation.json")
    if record is None or not record.get("connection_costs"):
        return
    branches, relative = record["branches"], np.asarray(record["relative_strength"])
    print("\n| connection | C_ij / C_jj | C_ij | return lost when cut alone | % |")
    print("|---|---|---|---|---|")
    strength = np.asarray(record["strength"])
    for cost in sorted(record["connection_costs"], key=lambda c: -c["return_lost"]):
        i, j = branches.index(cost["from"]), branches.index(cost["to"])
        print(
            f"| {cost['from']} -> {cost['to']} | {relative[i, j]:.3f} | {strength[i, j]:.3f} | "
            f"{cost['return_lost']:.3f} ± {cost['return_lost_ci95']:.3f} | "
            f"{100 * cost['fraction_lost']:.1f} |"
        )
    print(
        f"\nThe ablation criterion (< {record['max_loss']:.0%} each) leaves {subsets_text(record)}"
    )


def joint(directory: Path) -> None:
    record = load(directory / "joint.json")
    if record is None or not record.get("connection_costs"):
        return
    branches, relative = record["branches"], np.asarray(record["relative_strength"])
    print(
        "\n| trial (weakest first) | C_ij / C_jj | cut before it "
        "| return lost, all together | % | kept cut |"
    )
    print("|---|---|---|---|---|---|")
    for trial in record["connection_costs"]:
        i, j = branches.index(trial["from"]), branches.index(trial["to"])
        print(
            f"| {trial['from']} -> {trial['to']} | {relative[i, j]:.3f} | {trial['with_cut']} | "
            f"{trial['return_lost']:.3f} ± {trial['return_lost_ci95']:.3f} | "
            f"{100 * trial['fraction_lost']:.1f} | {'yes' if trial['cut'] else 'no'} |"
        )
    print(
        f"\nThe joint criterion (all cuts < {record['max_loss']:.0%}) leaves {subsets_text(record)}"
    )


def transfers(directory: Path) -> None:
    rows = [
        (path.stem.removeprefix("paper-"), load(path))
        for path in sorted(directory.glob("paper-*.json"))
        if path.name != "paper-eval.json"
    ]
    if not rows:
        return
    print("\n| task (paper's subsets) | velocity [m/s] | upright | object held |")
    print("|---|---|---|---|")
    for task, row in rows:
        if row is None:
            continue
        composed = row.get("composed", row)
        print(
            f"| {task} | {composed['forward_velocity']:.3f} ± "
            f"{composed['forward_velocity_ci95']:.3f} | {composed['survival_rate']:.2f} | "
            f"{composed.get('object_held_rate', float('nan')):.2f} |"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dirs", nargs="+", type=Path)
    args = parser.parse_args()
    for directory in args.dirs:
        print(f"\n### {directory.name}")
        eta = load(directory / "eta.json")
        if eta is not None:
            strengths(eta)
        evaluations(directory)
        ablation(directory)
        joint(directory)
        transfers(directory)


if __name__ == "__main__":
    main()
