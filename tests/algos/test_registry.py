"""The algorithm registry: each entry builds its actor and says truly how it behaves; a new
entry is all a fourth algorithm needs to train."""

from __future__ import annotations

import pytest
import torch

from mademos import ConfigError
from mademos.algos.actors import LocalActors
from mademos.algos.demos import DemosConfig
from mademos.algos.registry import ALGORITHMS, Algorithm, algorithm
from mademos.envs.multiagent import ACTION_MODES
from mademos.training import train_config
from mademos.training.train_config import TrainConfig
from mademos.training.trainer import Trainer
from tests.conftest import FLOAT32

# two agents: A sees inputs 0-2 and owns motor 0; B sees 3-4 and owns motors 1-2
OBS_INDEX = {"A": [0, 1, 2], "B": [3, 4]}
MOTORS = {"A": [0], "B": [1, 2]}


def actor_of(name):
    torch.manual_seed(0)
    return algorithm(name).make_actor(OBS_INDEX, MOTORS, 5, 3, (16,), 1.0)


def test_the_three_algorithms_are_registered_with_valid_action_modes():
    assert list(ALGORITHMS) == ["demos", "ppo", "mappo"]
    for entry in ALGORITHMS.values():
        assert entry.action_mode in ACTION_MODES
        assert entry.summary


def test_an_unknown_algorithm_names_the_choices():
    with pytest.raises(ConfigError, match="unknown algorithm 'sac'; choose one of demos, ppo"):
        algorithm("sac")


@pytest.mark.parametrize("name", list(ALGORITHMS))
def test_each_actor_acts_on_every_motor_in_the_agents_action_spaces(name):
    actor = actor_of(name)
    means = actor.agent_means(torch.randn(4, 5))
    assert list(means) == ["A", "B"]
    width = {"A": 1, "B": 2} if algorithm(name).action_mode == "local" else {"A": 3, "B": 3}
    assert {a: m.shape for a, m in means.items()} == {a: (4, w) for a, w in width.items()}


@pytest.mark.parametrize("name", list(ALGORITHMS))
def test_local_inputs_says_whether_an_agent_reads_only_its_own_observation(name):
    actor = actor_of(name)
    with torch.no_grad():  # the branches' last layers start tiny: make them count
        for parameter in actor.parameters():
            parameter.mul_(30.0)
    obs = torch.randn(4, 5)
    others = obs.clone()
    others[:, 3:] += 1.0  # only B's inputs change
    a_before, a_after = actor.agent_means(obs)["A"], actor.agent_means(others)["A"]
    assert torch.equal(a_before, a_after) is algorithm(name).local_inputs


def test_only_demos_brings_the_decentralization_term_weighted_by_lambda():
    assert algorithm("demos").settings is DemosConfig
    term = algorithm("demos").extra_loss(DemosConfig(weight=0.3))
    assert term.name == "decentralization" and term.weight == 0.3
    assert algorithm("ppo").settings is None and algorithm("mappo").settings is None
    assert algorithm("ppo").extra_loss(None) is None
    assert [a.name for a in ALGORITHMS.values() if a.measures_connections] == ["demos"]
    assert algorithm("ppo").connection_meter(actor_of("ppo"), None) is None
    meter = algorithm("demos").connection_meter(actor_of("demos"), DemosConfig(p=3.0))
    assert meter.p == 3.0 and meter.membership.tolist() == [[1, 0, 0], [0, 1, 1]]


@pytest.mark.parametrize("name", list(ALGORITHMS))
def test_a_config_built_without_the_cascade_gets_its_algorithms_actor_sizes(name):
    assert TrainConfig(algo=name).actor_hidden == list(algorithm(name).actor_hidden)
    assert TrainConfig(algo=name, actor_hidden=[8]).actor_hidden == [8]
    resolved = train_config.resolve(name, "quadruped_flat")
    assert resolved.actor_hidden == list(algorithm(name).actor_hidden)


def test_a_fourth_algorithm_is_one_registry_entry(tmp_path, monkeypatch):
    """Independent learners with their own motors and a tiny network: registered, it
    resolves, trains and draws no connection plot, with nothing else changed."""
    solo = Algorithm("solo", "independent branch policies", LocalActors, "local", (8,), True)
    monkeypatch.setitem(ALGORITHMS, "solo", solo)
    flags = {"runner.num_envs": 8, "runner.total_steps": 8 * 24, "runner.progress": False}
    config = train_config.resolve("solo", "quadruped_flat", flags=flags, assignments=FLOAT32)
    assert config.actor_hidden == [8]
    trainer = Trainer(config, tmp_path / "run")
    trainer.train()
    trainer.close()
    assert isinstance(trainer.actor_critic.actor, LocalActors)
    assert trainer.env.action_mode == "local"
    assert (tmp_path / "run" / "plots" / "learning_curve.png").exists()
    assert not (tmp_path / "run" / "plots" / "connection_strength.png").exists()
