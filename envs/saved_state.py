"""Saving and restoring a `LocomotionEnv`: `state_dict` / `load_state_dict`, for a resumed run
to continue exactly, and pickling (deepcopy, subprocess vector envs), which rebuilds the env
and restores its state. A state saved by an earlier version is upgraded first by
`mademos.training.old_records`."""

from __future__ import annotations

from typing import Any


class SavedState:
    """The state of everything that evolves while the env runs: the physics, every part's
    state (`parts()`) and the random generator."""

    def parts(self) -> dict[str, Any]:
        """The parts that hold state, by name: each has `state_dict` and `load_state_dict`."""
        parts = {
            "episode": self.episode,
            "commands": self.commands,
            "randomization": self.randomization,
            "malfunctions": self.malfunctions,
        }
        if self.curriculum is not None:
            parts["curriculum"] = self.curriculum
        if self.held_object is not None:
            parts["held_object"] = self.held_object
        return parts

    def state_dict(self) -> dict[str, Any]:
        """Everything that evolves while the env runs, so that a resumed run continues
        exactly: the physics, every part's state and the random generator."""
        return {
            "sim": {"state": self.sim.state.copy(), "sensordata": self.sim.sensordata.copy()},
            **{name: part.state_dict() for name, part in self.parts().items()},
            "rng": self.rng.bit_generator.state,
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restores a `state_dict` taken from an env with the same config and num_envs (an
        older layout is upgraded first, by `mademos.training.old_records`)."""
        sim = state["sim"]
        if sim["state"].shape != self.sim.state.shape:
            raise ValueError(
                f"saved env state is for {sim['state'].shape[0]} robots with state size "
                f"{sim['state'].shape[1]}, this env has {self.sim.state.shape}"
            )
        if sim["sensordata"].shape != self.sim.sensordata.shape:
            # the model's sensors changed (e.g. a state saved before torque sensors existed)
            raise ValueError(
                f"saved env state has {sim['sensordata'].shape[1]} sensor values per robot, "
                f"this env's model has {self.sim.sensordata.shape[1]}"
            )
        self.sim.state[:] = sim["state"]
        self.sim.sensordata[:] = sim["sensordata"]
        for name, part in self.parts().items():
            part.load_state_dict(state[name])
        self.rng.bit_generator.state = state["rng"]

    def __getstate__(self) -> dict[str, Any]:
        """What pickling and deepcopy keep: how to build the env again, and everything it has
        done since (`state_dict`); MuJoCo's rollout threads are rebuilt on load."""
        build = (
            self.config,
            self.num_envs,
            None,
            self.name,
            self.render_mode,
            self.metadata["autoreset_mode"],
        )
        return {"build": build, "state": self.state_dict(), "closed": self.closed}

    def __setstate__(self, saved: dict[str, Any]) -> None:
        self.__init__(*saved["build"])
        self.load_state_dict(saved["state"])
        if saved["closed"]:
            self.close()
