#!/usr/bin/env bash
# The real robots' training runs, in two lanes side by side on a 2-core machine
# (one torch thread and one simulation thread each), every run resumable: run this again after
# a stop and each lane goes on where it was. Costs go to RUNS/costs.tsv.
#
#   benchmarks/real_robot_runs.sh RUNS
#
# Lane 1: G1 DEMOS seed 0, G1 PPO seed 0, G1 DEMOS seeds 1 and 2, then seed 2 on to 40M.
# Lane 2: Go1 DEMOS seed 0, B1+Z1 DEMOS seed 0, G1 DEMOS with p = 1 seed 0 (p = 2 keeps G1
# whole), then G1 DEMOS seeds 0 and 1 on to 40M.
# Every run at 20M steps on its env's defaults; G1's DEMOS seeds then train on, in a copy
# RUN-40M, to the 40M its env asks for since (nothing in training depends on the total).
set -euo pipefail
here=$(dirname "$0")
runs=$1
mkdir -p "$runs"
costs=$runs/costs.tsv
side=(runner.torch_threads=1 env.sim.nthread=1)
steps=20000000
one() { # ALGO ENV SEED [NAME-SUFFIX KEY=VALUE...]
    local algo=$1 env=$2 seed=$3 suffix=${4:-}
    shift $(($# < 4 ? $# : 4))
    ALGO=$algo bash "$here/train_or_resume.sh" "$runs/$env-$algo$suffix-s$seed" "$env" "$seed" \
        "$steps" "$costs" "${side[@]}" "$@"
}
onward() { # RUN: RUN's copy RUN-40M trained on to 40M steps (resumed where it stopped)
    local from=$runs/$1 to=$runs/$1-40M
    [[ -f "$to/plots/learning_curve.png" ]] && return 0
    if [[ ! -f "$to/checkpoints/last.pt" ]]; then
        mkdir -p "$to" && cp -r "$from/checkpoints" "$from/config.yaml" "$from/metrics.csv" "$to/"
        rm -f "$to/checkpoints/decoupled.pt"
    fi
    local start
    start=$(date +%s)
    ${MADEMOS:-mademos} train --resume "$to" --steps 40000000 --set runner.progress=false
    printf '%s\t%s\t%s\n' "$to" "20000000->40000000" "$(($(date +%s) - start))" >>"$costs"
}
(one demos g1_terrain 0 && one ppo g1_terrain 0 && one demos g1_terrain 1 &&
    one demos g1_terrain 2 && onward g1_terrain-demos-s2) >>"$runs/lane1.log" 2>&1 &
(one demos go1_terrain 0 && one demos b1_z1_terrain 0 &&
    one demos g1_terrain 0 -p1 demos.p=1 && onward g1_terrain-demos-s0 &&
    onward g1_terrain-demos-s1) >>"$runs/lane2.log" 2>&1 &
wait
