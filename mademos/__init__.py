"""mademos: DEMOS (decentralized motor skill learning) for legged robots, on PettingZoo."""

from mademos.errors import ConfigError, MademosError, UrdfError
from mademos.gl_backend import choose_mujoco_gl
from mademos.robot import Motor, Robot

# before anything imports MuJoCo, which reads MUJOCO_GL once (nothing above imports it)
choose_mujoco_gl()

from mademos.catalog import register_gymnasium_ids  # noqa: E402 (after MUJOCO_GL, as the rest)

register_gymnasium_ids()  # gymnasium.make("mademos/NAME-v0"); the envs load on first make


def load_run(run_dir, checkpoint="last"):
    """Loads a training run: its config, `make_env(num_envs, view=...)`, `parallel_env()` and a
    deterministic `policy(obs)` that answers each env in its own form. See `mademos.run`."""
    from mademos.run import load_run as load  # imports torch: only when a run is loaded

    return load(run_dir, checkpoint)


__all__ = ["ConfigError", "MademosError", "Motor", "Robot", "UrdfError", "load_run"]
__version__ = "0.1.0"
