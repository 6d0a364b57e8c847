#!/usr/bin/env bash
# Trains one run (DEMOS, or ALGO=ppo / mappo) to its budget, or resumes it where a stopped
# run left it; a finished run (plots/learning_curve.png) is left alone. Appends "RUN STEPS
# SECONDS" to COSTS (a TSV) when it trained.
#
#   benchmarks/train_or_resume.sh RUN ENV SEED STEPS COSTS [KEY=VALUE ...]
#
# KEY=VALUE are training config overrides (`--set`), kept by the run's config.yaml on resume.
# MADEMOS overrides the command, as in decoupling_runs.sh.
set -euo pipefail
mademos() { ${MADEMOS:-command mademos} "$@"; }

run=$1 env=$2 seed=$3 steps=$4 costs=$5
shift 5
sets=(--set runner.progress=false)
for kv in "$@"; do sets+=(--set "$kv"); done
[[ -f "$run/plots/learning_curve.png" ]] && exit 0
start=$(date +%s)
if [[ -f "$run/checkpoints/last.pt" ]]; then
    mademos train --resume "$run" --set runner.progress=false
else
    mademos train --algo "${ALGO:-demos}" --env "$env" --seed "$seed" --steps "$steps" --run-dir "$run" \
        "${sets[@]}"
fi
printf '%s\t%s\t%s\n' "$run" "$steps" "$(($(date +%s) - start))" >>"$costs"
