"""The algorithms' names and one-line summaries, known without importing torch: what the
command line offers and its help says. `registry.py` holds the algorithms themselves."""

from __future__ import annotations

SUMMARIES = {
    "demos": "DEMOS: per-branch policies over all motors, summed, with lambda * J_de",
    "ppo": "centralized PPO: one MLP from the global observation to every motor",
    "mappo": "MAPPO: per-branch policies over their own motors, the centralized critic",
}
NAMES = tuple(SUMMARIES)
DEFAULT_ALGO = "demos"
