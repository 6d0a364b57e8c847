"""OpenMP's wait policy: passive unless the user chose one, set before torch loads."""

from __future__ import annotations

import os
import subprocess
import sys

from mademos.openmp_wait import wait_passively


def test_passive_unless_the_user_chose_a_policy():
    assert wait_passively(env := {}) == "PASSIVE" and env == {"OMP_WAIT_POLICY": "PASSIVE"}
    assert wait_passively(env := {"OMP_WAIT_POLICY": "ACTIVE"}) == "ACTIVE"
    assert env == {"OMP_WAIT_POLICY": "ACTIVE"}


def test_importing_mademos_sets_it_before_torch_loads():
    environment = {k: v for k, v in os.environ.items() if k != "OMP_WAIT_POLICY"}
    probe = "import sys, os, mademos; print('torch' in sys.modules, os.environ['OMP_WAIT_POLICY'])"
    done = subprocess.run(
        [sys.executable, "-c", probe], env=environment, capture_output=True, text=True, check=True
    )
    assert done.stdout.split() == ["False", "PASSIVE"]
