"""mademos.algos: policies, critics, PPO and DEMOS losses, rollout storage."""
