"""Benchmarks of the library, behind `mademos bench`: the physics against the env step
(`env_steps`) and whole training iterations against env-only stepping (`training`). The
scripts in the repository's `benchmarks/` build on them."""

DEFAULT_ENVS = ("quadruped_flat", "humanoid_flat", "quadruped_arm_flat")
DEFAULT_SIZES = (256, 1024)
