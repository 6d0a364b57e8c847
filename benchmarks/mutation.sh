#!/usr/bin/env bash
# Mutation testing of the DEMOS core with cosmic-ray: every mutant of a module is run against
# that module's own test file only, one mutant at a time (see docs/TESTING.md).
#
# cosmic-ray rewrites the module's source file for each mutant (and restores it), so run this
# only in a copy of the repo whose editable install is that copy, never in a checkout that
# others are testing in:
#
#   git worktree add ../mut HEAD
#   python3 -m venv ../venv-mut && . ../venv-mut/bin/activate
#   pip install torch==2.13.0 && pip install -e '../mut[test]' && pip install cosmic-ray
#   cd ../mut && benchmarks/mutation.sh            # all six modules
#   cd ../mut && benchmarks/mutation.sh demos ppo  # some of them
#
# MUTATION_MINUTES=N stops each module's run after N minutes (default: run every mutant).
# cosmic-ray runs the pending mutants in random order, so a stopped run has tested a uniform
# random sample of them; run the script again with MUTATION_RESUME=1 to go on with the rest.
# Sessions and reports go to $MUTATION_OUT (default: $TMPDIR/mademos-mutation, outside the repo).
set -euo pipefail

root=$(git rev-parse --show-toplevel)
cd "$root"
imported=$(python -c 'import mademos.algos.demos as m; print(m.__file__)')
if [[ "$imported" != "$root/algos/demos.py" ]]; then
    echo "mademos is imported from $imported, not from $root: the mutants would not be" \
        "the code under test; install this copy with pip install -e ." >&2
    exit 2
fi

out=${MUTATION_OUT:-${TMPDIR:-/tmp}/mademos-mutation}
mkdir -p "$out"
export MUJOCO_GL=${MUJOCO_GL:-egl}
export OMP_NUM_THREADS=1  # one worker, one thread: the machine is shared

# Definitions left out of a module's session: ppo.py's config checks and constructors are not
# "the PPO losses" that the mutation goal covers (tests/algos/test_ppo.py tests them anyway);
# nor are collector.py's constructors (the wiring of env, policy and storage).
declare -A skip=([ppo]="__post_init__ PPOConfig __init__" [collector]="__init__")

modules=("$@")
[[ ${#modules[@]} -gt 0 ]] || modules=(demos ppo storage curriculum rewards collector)
for name in "${modules[@]}"; do
    config="benchmarks/mutation/$name.toml"
    module=$(python -c "import tomllib; print(tomllib.load(open('$config', 'rb'))['cosmic-ray']['module-path'])")
    session="$out/$name.sqlite"
    if [[ -z "${MUTATION_RESUME:-}" ]]; then
        rm -f "$session"
        cosmic-ray init "$config" "$session"
        python - "$session" ${skip[$name]:-} <<'EOF'
import sys

from cosmic_ray.work_db import WorkDB, use_db
from cosmic_ray.work_item import WorkerOutcome, WorkResult

session, skipped = sys.argv[1], set(sys.argv[2:])
with use_db(session, WorkDB.Mode.open) as db:
    for item in db.pending_work_items:
        if any(m.definition_name in skipped for m in item.mutations):
            db.set_result(item.job_id, WorkResult(worker_outcome=WorkerOutcome.SKIPPED))
EOF
        # the unmutated module must pass its tests, or every mutant would count as killed
        cosmic-ray baseline "$config"
    fi
    if [[ -n "${MUTATION_MINUTES:-}" ]]; then
        timeout --signal=INT "${MUTATION_MINUTES}m" cosmic-ray exec "$config" "$session" || true
    else
        cosmic-ray exec "$config" "$session"
    fi
    # a run stopped in the middle of a mutant leaves that mutant in the source: undo it
    git checkout -- "$module"
    cr-report "$session" --show-pending > "$out/$name.txt"
    tail -n 4 "$out/$name.txt"
done
