"""Envs pickle and deep-copy and go on with the same episode, so multiprocess vectorization
(SuperSuit's concat_vec_envs with worker processes) works."""

from __future__ import annotations

import copy
import pickle

import numpy as np
import pytest

from mademos.envs import BatchedMultiAgentEnv, make, parallel_env


def stepped(env, rng, steps):
    for _ in range(steps):
        env.step(rng.uniform(-1.0, 1.0, size=env.action_space.shape))


@pytest.mark.parametrize("clone", [lambda e: pickle.loads(pickle.dumps(e)), copy.deepcopy])
def test_a_pickled_or_copied_env_continues_the_same_episode(clone):
    env = make("quadruped_terrain", num_envs=3, seed=0, sim={"nthread": 1})
    env.reset(seed=0)
    env.motor_stuck("FL_calf_joint", -1.5)  # state set after construction comes along too
    rng = np.random.default_rng(0)
    stepped(env, rng, 7)
    twin = clone(env)
    for _ in range(30):  # past episode ends and pushes: the random streams continue alike
        actions = rng.uniform(-1.0, 1.0, size=env.action_space.shape)
        ours, theirs = env.step(actions), twin.step(actions)
        for a, b in zip(ours[:4], theirs[:4], strict=True):
            np.testing.assert_array_equal(a, b)
    assert twin.malfunctions.stuck[env.robot.motors.index("FL_calf_joint")]
    env.close()
    twin.close()


def test_the_multi_agent_and_pettingzoo_views_pickle():
    view = BatchedMultiAgentEnv(make("humanoid_flat", num_envs=2, seed=0), "local")
    view.reset(seed=0)
    again = pickle.loads(pickle.dumps(view))
    assert again.agents == view.agents and again.action_mode == "local"
    single = parallel_env("quadruped_flat", render_mode="rgb_array")
    single.reset(seed=0)
    single.render()  # an OpenGL context: not pickled, made again on use
    copied = pickle.loads(pickle.dumps(single))
    assert copied.render().shape == (480, 640, 3)
    for env in (view, again, single, copied):
        env.close()


def test_supersuit_concatenates_the_env_in_two_worker_processes():
    supersuit = pytest.importorskip("supersuit")
    env = parallel_env("quadruped_flat", max_cycles=10)
    vec = supersuit.pettingzoo_env_to_vec_env_v1(env)
    vec = supersuit.concat_vec_envs_v1(vec, 2, num_cpus=2, base_class="gymnasium")
    obs, _ = vec.reset(seed=0)
    assert obs.shape == (8, 14)  # 2 robots x 4 leg agents, each its local observation
    ended = 0
    for _ in range(12):
        obs, reward, _, truncated, _ = vec.step(np.zeros((8, 12)))
        ended += int(truncated.sum())
    assert ended == 8 and np.isfinite(obs).all() and reward.shape == (8,)
    vec.close()
