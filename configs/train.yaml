# Training defaults shared by every algorithm: the paper's PPO hyperparameters (its table)
# and a runner sized for a 2-core CPU. Override with --config FILE or --set key=value.
runner:
  num_envs: 512          # the paper used 4096 robots on a GPU simulator
  total_steps: 20000000
  save_interval: 50
  keep_checkpoints: 3
ppo:
  steps_per_env: 24
  epochs: 5
  minibatches: 4
  learning_rate: 5.0e-4
  weight_decay: 0.01
  gamma: 0.99
  lam: 0.95
  clip: 0.2
  entropy_coef: 0.005
  desired_kl: 0.01
  max_grad_norm: 1.0
critic_hidden: [512, 256, 128]
connection_threshold: 0.04
