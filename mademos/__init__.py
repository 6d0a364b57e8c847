"""mademos: DEMOS (decentralized motor skill learning) for legged robots, on PettingZoo.

Importing it is light (the command line's help needs no MuJoCo, torch or URDF parser): `Robot`
and `Motor` load the robot model on first use, `load_run` torch and the envs.
"""

from mademos.errors import ConfigError, MademosError, UrdfError
from mademos.gl_backend import choose_mujoco_gl
from mademos.openmp_wait import wait_passively

# before anything imports MuJoCo, which reads MUJOCO_GL once, and torch, which reads
# OMP_WAIT_POLICY once (nothing above imports either)
choose_mujoco_gl()
wait_passively()

from mademos.interop.gymnasium_ids import register_gymnasium_ids  # noqa: E402 (after MUJOCO_GL)

register_gymnasium_ids()  # gymnasium.make("mademos/NAME-v0"); the envs load on first make


def load_run(run_dir, checkpoint="last"):
    """Loads a training run: its config, `make_env(num_envs, view=...)`, `parallel_env()` and a
    deterministic `policy(obs)` that answers each env in its own form. See `mademos.loaded_run`."""
    from mademos.loaded_run import load_run as load  # imports torch: only when a run is loaded

    return load(run_dir, checkpoint)


def __getattr__(name: str):
    # the robot model imports yourdfpy and trimesh, which take a second: only when used
    if name in ("Motor", "Robot"):
        from mademos import robot

        return getattr(robot, name)
    raise AttributeError(f"module 'mademos' has no attribute '{name}'")


__all__ = ["ConfigError", "MademosError", "Motor", "Robot", "UrdfError", "load_run"]
__version__ = "0.1.0"
