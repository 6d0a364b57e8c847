# DEMOS: one MLP per branch, local observation -> all motors, outputs summed; plus lambda * J_de
# pushing each branch's off-branch outputs to zero (paper, Methods: lambda = 0.01, p = 2).
actor_hidden: [256, 128, 64]
ppo:
  demos_lambda: 0.01
  demos_p: 2.0
