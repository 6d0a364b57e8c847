#!/usr/bin/env bash
# The runs behind docs/results/claim-2.md and claim-3.md: DEMOS on each terrain robot over seeds,
# then `mademos decouple` at the paper's eta = 0.04 and `mademos eval` of the last and the
# decoupled checkpoint on the same 64 robots.
#
#   benchmarks/decoupling_runs.sh RUNS_DIR [ENV:STEPS ...]
#
# Default envs and budgets: quadruped_terrain:10000000 quadruped_arm_terrain:10000000
# humanoid_terrain:20000000 (the main job's), seeds $SEEDS (default "0 1 2"), 512 robots.
# Every step is resumable: a finished run (plots/learning_curve.png) is not trained again, an
# unfinished one is resumed (SIGTERM stops a run at an iteration boundary with a checkpoint),
# and decoupling and evaluation are redone only when their JSON is missing. Each run's wall
# time goes to RUNS_DIR/costs.tsv. Keep RUNS_DIR outside the repo. MADEMOS overrides the
# command (e.g. "python -m mademos.cli" with PYTHONPATH on a fixed copy of the code).
set -euo pipefail
mademos() { ${MADEMOS:-command mademos} "$@"; }

runs=${1:?usage: decoupling_runs.sh RUNS_DIR [ENV:STEPS ...]}
shift
budgets=("$@")
if [[ ${#budgets[@]} -eq 0 ]]; then
    budgets=(quadruped_terrain:10000000 quadruped_arm_terrain:10000000 humanoid_terrain:20000000)
fi
seeds=${SEEDS:-0 1 2}
mkdir -p "$runs"

for budget in "${budgets[@]}"; do
    env=${budget%%:*}
    steps=${budget##*:}
    for seed in $seeds; do
        run="$runs/$env-demos-s$seed"
        bash "$(dirname "$0")/train_or_resume.sh" "$run" "$env" "$seed" "$steps" "$runs/costs.tsv"
        [[ -f "$run/decoupling.json" ]] || mademos decouple "$run" --json >/dev/null
        for checkpoint in last decoupled; do
            report="$run/eval_$checkpoint.json"
            if [[ ! -f "$report" ]]; then
                mademos eval "$run" --checkpoint "$checkpoint" --json >"$report.tmp"
                mv "$report.tmp" "$report"
            fi
        done
    done
done
