"""Gymnasium's `VectorEnv` hooks of `LocomotionEnv`: its random generator and `get_attr`,
`set_attr` and `call`, which ask each sub-env and here meet one env that every robot shares."""

from __future__ import annotations

from typing import Any

import numpy as np


class SharedEnvHooks:
    """`VectorEnv`'s per-sub-env hooks for a batch of robots that share one env (`rng`)."""

    @property
    def np_random(self) -> np.random.Generator:
        """The env's random generator (commands, randomization, resets)."""
        return self.rng

    @np_random.setter
    def np_random(self, value: np.random.Generator) -> None:
        self.rng = value

    def get_attr(self, name: str) -> tuple[Any, ...]:
        """Attribute `name` for every robot: one value, as the robots share one env."""
        return (getattr(self, name),) * self.num_envs

    def set_attr(self, name: str, values: Any) -> None:
        """Sets attribute `name`; every robot shares it, so `values` is one value or a list of
        equal ones."""
        if isinstance(values, (list, tuple)):
            if any(v is not values[0] and v != values[0] for v in values):
                raise ValueError(f"the robots share one env: '{name}' takes one value")
            values = values[0]
        setattr(self, name, values)

    def call(self, name: str, *args: Any, **kwargs: Any) -> tuple[Any, ...]:
        """Calls method `name` once (the robots share one env); its result for every robot."""
        attribute = getattr(self, name)
        result = attribute(*args, **kwargs) if callable(attribute) else attribute
        return (result,) * self.num_envs
