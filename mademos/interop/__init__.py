"""mademos in other tools: TorchRL (`torchrl_env`), BenchMARL (`benchmarl_task`) and the
Gymnasium ids that `import mademos` registers (`gymnasium_ids`). PettingZoo and Gymnasium
envs themselves live in `mademos.envs`."""
