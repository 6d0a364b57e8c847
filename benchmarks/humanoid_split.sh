#!/usr/bin/env bash
# Issue 35's evaluation-only experiments on one humanoid DEMOS run (docs/RESULTS.md, "Why the
# humanoid's legs keep acting on its arms"): the last policy, the paper's eta rule, the
# per-connection ablation and the paper's removal (every connection but leg <-> leg cut), each
# evaluated (64 robots, one 20 s episode, seed 1, return by term); the paper's removal also on
# the three transfer tasks. Each decouple rewrites RUN/checkpoints/decoupled.pt, so the
# evaluations follow their decouple. JSON into OUT (default RUN/split).
#
#   bash benchmarks/humanoid_split.sh RUN [OUT] [P]
#
# P measures the connection strengths with that p instead of the run's demos.p (to compare
# runs trained with different p on one scale).
set -euo pipefail
run=$1
out=${2:-$run/split}
p=${3:+--p $3}
mkdir -p "$out"
mademos eval "$run" --by-term --json > "$out/last-eval.json"
rule() {  # NAME DECOUPLE-ARGS...: decouple by a rule, then evaluate the decoupled policy
  local name=$1
  shift
  mademos decouple "$run" "$@" $p --json > "$out/$name.json"
  mademos eval "$run" --checkpoint decoupled --by-term --json > "$out/$name-eval.json"
}
rule eta
rule ablation --criterion ablation
rule paper --keep "left_leg->right_leg,right_leg->left_leg"
for task in humanoid_move_box humanoid_move_stick humanoid_hold_cup; do
  mademos transfer "$run" --task "$task" --checkpoint decoupled --json > "$out/paper-$task.json"
done
