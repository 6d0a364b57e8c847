#!/usr/bin/env bash
# The evaluation-only experiments on one DEMOS run (docs/results/claim-3.md, "Why the humanoid's
# legs keep acting on its arms"): the last policy, the paper's eta rule, the per-connection
# ablation and the paper's subsets made by hand, each evaluated (64 robots, one 20 s episode,
# seed 1, return by term); the paper's subsets also on the transfer tasks. Each decouple
# rewrites RUN/checkpoints/decoupled.pt, so the evaluations follow their decouple. JSON into
# OUT (default RUN/split); `python benchmarks/split_report.py OUT` makes the tables.
#
#   bash benchmarks/split.sh RUN [OUT] [P]
#
# P measures the connection strengths with that p instead of the run's demos.p (to compare
# runs trained with different p on one scale). The defaults are the humanoid's; for another
# robot set, in the environment:
#   KEEP   the connections between branches that the paper's subsets keep (`decouple --keep`);
#          "none" skips the paper's subsets (a robot the paper keeps whole: nothing to cut)
#   TASKS  the transfer tasks, space-separated ("" for none)
#   CRITERIA  the criteria beside eta that decouple and evaluate, space-separated (default
#          "ablation"; "ablation joint" adds the joint criterion, "" neither)
#   MAX_LOSS  their --max-loss (default: decouple's 1%)
set -euo pipefail
run=$1
out=${2:-$run/split}
p=${3:+--p $3}
keep=${KEEP-left_leg->right_leg,right_leg->left_leg}
tasks=${TASKS-humanoid_move_box humanoid_move_stick humanoid_hold_cup}
criteria=${CRITERIA-ablation}
max_loss=${MAX_LOSS:+--max-loss $MAX_LOSS}
mkdir -p "$out"
mademos eval "$run" --by-term --json > "$out/last-eval.json"
rule() {  # NAME DECOUPLE-ARGS...: decouple by a rule, then evaluate the decoupled policy
  local name=$1
  shift
  mademos decouple "$run" "$@" $p --json > "$out/$name.json"
  mademos eval "$run" --checkpoint decoupled --by-term --json > "$out/$name-eval.json"
}
rule eta
for criterion in $criteria; do
  rule "$criterion" --criterion "$criterion" $max_loss
done
if [ "$keep" != none ]; then
  rule paper --keep "$keep"
  for task in $tasks; do
    mademos transfer "$run" --task "$task" --checkpoint decoupled --json > "$out/paper-$task.json"
  done
fi
