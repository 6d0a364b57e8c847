"""The registered envs as BenchMARL tasks ([interop] extra): the specs BenchMARL reads, and a
one-iteration MAPPO experiment on the batched robots."""

from __future__ import annotations

import pytest

pytest.importorskip("benchmarl")

from benchmarl.algorithms import MappoConfig
from benchmarl.experiment import Experiment, ExperimentConfig
from benchmarl.models.mlp import MlpConfig

from mademos.env_names import registered
from mademos.errors import ConfigError
from mademos.interop.benchmarl_task import MademosTask

LEGS = ["FL_leg", "FR_leg", "RL_leg", "RR_leg"]


def test_every_registered_env_is_a_task():
    assert sorted(task.name.lower() for task in MademosTask) == sorted(registered())


def test_specs_have_one_group_per_branch_with_its_agent_dimension_and_the_state():
    task = MademosTask.QUADRUPED_FLAT.get_task({"action_mode": "local"})
    env = task.get_env_fun(num_envs=3, continuous_actions=True, seed=0, device="cpu")()
    assert env.batch_size == (3,)
    assert task.group_map(env) == {leg: [leg] for leg in LEGS}
    observation = task.observation_spec(env)
    assert set(observation.keys()) == set(LEGS)
    assert observation["FL_leg", "observation"].shape[0] == 1  # the agent dimension
    assert task.action_spec(env)["FL_leg", "action"].shape == (1, 3)
    assert task.state_spec(env)["state"].shape == (env.env.env.state_dim,)
    assert task.max_steps(env) == env.env.env.max_episode_steps
    env.close()


@pytest.mark.parametrize(
    ("config", "message"),
    [({"action_mode": "joint"}, "action_mode"), ({"robots": 3}, "unknown config keys")],
)
def test_a_bad_task_config_is_one_clear_error(config, message):
    with pytest.raises(ConfigError, match=message):
        MademosTask.QUADRUPED_FLAT.get_task(config)


@pytest.mark.filterwarnings("ignore::UserWarning", "ignore::DeprecationWarning")
def test_a_mappo_experiment_trains_an_iteration_on_the_batched_robots(tmp_path):
    config = ExperimentConfig.get_from_yaml()
    config.max_n_iters = 1
    config.on_policy_collected_frames_per_batch = 160
    config.on_policy_n_envs_per_worker = 8  # robots in one batched env
    config.on_policy_minibatch_size = 80
    config.on_policy_n_minibatch_iters = 1
    config.evaluation = False
    config.render = False
    config.loggers = []
    config.create_json = False
    config.save_folder = str(tmp_path)
    task = MademosTask.QUADRUPED_FLAT.get_task({"overrides": {"episode_length_s": 0.2}})
    experiment = Experiment(
        task,
        algorithm_config=MappoConfig.get_from_yaml(),
        model_config=MlpConfig.get_from_yaml(),
        critic_model_config=MlpConfig.get_from_yaml(),
        seed=0,
        config=config,
    )
    experiment.run()
    assert experiment.n_iters_performed == 1
    assert experiment.total_frames == 160
