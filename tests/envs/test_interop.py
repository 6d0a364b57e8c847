"""Other MARL tools consume our PettingZoo env: TorchRL's PettingZooWrapper ([interop] extra)."""

from __future__ import annotations

import pytest

torchrl_pettingzoo = pytest.importorskip("torchrl.envs.libs.pettingzoo")

from mademos.envs import parallel_env  # noqa: E402


@pytest.mark.filterwarnings("ignore::UserWarning")
@pytest.mark.parametrize(("mode", "action_size"), [("global", 16), ("local", 5)])
def test_torchrl_wraps_and_steps_the_env(mode, action_size):
    env = torchrl_pettingzoo.PettingZooWrapper(
        env=parallel_env("humanoid_flat", action_mode=mode, seed=0),
        use_mask=True,
        categorical_actions=False,
    )
    assert set(env.group_map) == {"left_arm", "right_arm", "left_leg", "right_leg"}
    rollout = env.rollout(6)
    assert rollout.batch_size == (6,)
    assert rollout["left_leg", "observation"].shape == (6, 1, 20)
    assert rollout["left_leg", "action"].shape == (6, 1, action_size)
    rewards = rollout["next", "left_leg", "reward"]
    assert rewards.shape == (6, 1, 1)
    assert (rewards == rollout["next", "right_arm", "reward"]).all()  # shared reward
    env.close()
