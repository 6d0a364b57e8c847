#!/usr/bin/env bash
# The defaults rule for a DEMOS setting that splits the humanoid: train it over seeds on the
# three terrain robots and examine claims 1-3 on each run with split.sh (the last policy, the
# paper's eta rule and the paper's subsets, each evaluated; the humanoid's subsets also on its
# transfer tasks). Claim 1 reads the last policies against the comparison's PPO and MAPPO.
#
#   SET="demos.weight=0.05" benchmarks/examine_setting.sh RUNS_DIR [ENV:STEPS ...]
#
# SET: the setting, space-separated KEY=VALUE training overrides (with the run lanes'
# "runner.torch_threads=1 env.sim.nthread=1" when two run side by side); SEEDS (default
# "0 1 2"); default envs and budgets those of the comparison, quadruped_arm_terrain:10000000
# quadruped_terrain:10000000 humanoid_terrain:20000000. Resumable like decoupling_runs.sh: a
# stopped run resumes, a run whose RUN/split/done exists is not examined again.
# Wall times go to RUNS_DIR/costs.tsv; `python benchmarks/split_report.py RUN/split ...`
# makes the tables.
set -euo pipefail
here=$(dirname "$0")
runs=${1:?usage: SET="KEY=VALUE ..." examine_setting.sh RUNS_DIR [ENV:STEPS ...]}
shift
budgets=("$@")
if [[ ${#budgets[@]} -eq 0 ]]; then
    budgets=(quadruped_arm_terrain:10000000 quadruped_terrain:10000000 humanoid_terrain:20000000)
fi
read -r -a sets <<<"${SET:-}"
mkdir -p "$runs"

# The connections the paper's subsets keep on each quadruped (split.sh's KEEP); the transfer
# tasks are the humanoid's alone.
legs=(FL_leg FR_leg RL_leg RR_leg)
arm_keep=()
for from in "${legs[@]}"; do
    for to in "${legs[@]}" arm; do
        [[ $from == "$to" ]] || arm_keep+=("$from->$to")
    done
done
declare -A keep=([quadruped_terrain]=none [quadruped_arm_terrain]=$(IFS=,; echo "${arm_keep[*]}"))

for budget in "${budgets[@]}"; do
    env=${budget%%:*}
    steps=${budget##*:}
    for seed in ${SEEDS:-0 1 2}; do
        run="$runs/$env-demos-s$seed"
        bash "$here/train_or_resume.sh" "$run" "$env" "$seed" "$steps" "$runs/costs.tsv" "${sets[@]}"
        [[ -f "$run/split/done" ]] && continue
        start=$(date +%s)
        (
            [[ -v "keep[$env]" ]] && export KEEP=${keep[$env]} TASKS=
            CRITERIA=${CRITERIA-} bash "$here/split.sh" "$run" "$run/split"
        )
        touch "$run/split/done"
        printf '%s\t%s\t%s\n' "$run/split" 0 "$(($(date +%s) - start))" >>"$runs/costs.tsv"
    done
done
