"""A new run that starts from another run's policy (`init.from_run`): its networks and
normalizers loaded, some branches given fresh policies."""

from __future__ import annotations

import copy

from mademos.algos.actors import BranchActor
from mademos.algos.freezing import reinitialize
from mademos.algos.ppo import ActorCritic
from mademos.errors import ConfigError
from mademos.training import checkpoint
from mademos.training.old_records import upgrade_policy_state
from mademos.training.run_dir import RunDir
from mademos.training.train_config import TrainConfig, from_record


def start_from(actor_critic: ActorCritic, config: TrainConfig) -> None:
    """Loads the policy of `config.init.from_run` into `actor_critic` (freshly built for this
    run) and re-initializes the branches of `config.init.reinit`.

    The source must be a run of the same algorithm whose networks fit this run's (the same
    robot, observations and sizes); anything else is one ConfigError."""
    init = config.init
    source = RunDir(init.from_run)
    source.require("init.from_run:")
    path = source.checkpoint(init.checkpoint)
    payload = checkpoint.load(path)
    with checkpoint.reading(path):
        trained = from_record(payload["config"], where=str(path))
    if trained.algo != config.algo:
        raise ConfigError(
            f"init.from_run: {path} is a {trained.algo} run; this run trains {config.algo}"
        )
    actor = actor_critic.actor
    if init.reinit and not isinstance(actor, BranchActor):
        raise ConfigError(f"init.reinit: {config.algo} has no branch policies to start afresh")
    fresh = copy.deepcopy(actor) if init.reinit else None
    with checkpoint.reading(path):
        actor_critic.load_state_dict(upgrade_policy_state(payload["policy"]))
    if fresh is not None:
        reinitialize(actor, fresh, init.reinit, init.reinit_std)
