"""One named default per recurring choice, known without importing anything heavy (the command
line's help shows them).

- The evaluation every report uses: `EVAL_ROBOTS` robots, episode k reset with seed
  `EVAL_SEED + k` (the training seeds are 0, 1, 2, ...; evaluation starts elsewhere).
- `DEFAULT_ENV`: the main job's env, `TRAIN_ROBOTS` and `TRAIN_STEPS` a training run's
  robots and env steps (`RunnerConfig`'s defaults).
"""

EVAL_ROBOTS = 64
EVAL_SEED = 1
DEFAULT_ENV = "humanoid_terrain"
TRAIN_ROBOTS = 512
TRAIN_STEPS = 20_000_000
