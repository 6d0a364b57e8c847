"""Training, above the envs and the algorithms: the typed training config (`train_config`), the
rollout collector, the shared-reward trainer, its loggers, checkpoints, stop signals and plots,
and the policies an algorithm's networks make. Nothing here imports the application (CLI,
evaluation, benchmarks)."""
