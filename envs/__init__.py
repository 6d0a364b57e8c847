"""mademos.envs: robot assets, MuJoCo model building, terrains, tasks and batched simulation.

`make(name, num_envs=N, seed=S, **overrides)` builds a registered batched env; `registered()`
lists them; `parallel_env(name, action_mode=...)` is one robot as a PettingZoo ParallelEnv;
`BatchedMultiAgentEnv(make(...), action_mode)` is the batched dict-of-agents view.
"""

from mademos.envs.multiagent import BatchedMultiAgentEnv
from mademos.envs.pettingzoo_env import MademosParallelEnv, parallel_env
from mademos.envs.registry import make, registered

__all__ = ["BatchedMultiAgentEnv", "MademosParallelEnv", "make", "parallel_env", "registered"]
