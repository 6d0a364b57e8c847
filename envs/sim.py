"""N robots stepped together in C threads with `mujoco.rollout`, no Python loop over robots.

The whole batch lives in one array of MuJoCo physics states [N, nstate]; each control step is
one rollout call of `substeps` physics steps with the control held (a single robot calls
`mj_step` itself: the same physics without the rollout's set-up). Domain randomization of
model fields (friction, added mass) uses a few model variants that robots are assigned to.
Which equality constraints are active (a stuck motor, a hand's grip on an object) is per robot:
rollout sets it with every control, as MuJoCo's physics state does not carry it.
"""

from __future__ import annotations

import copy

import mujoco
import numba
import numpy as np
from mujoco import rollout

FULL = mujoco.mjtState.mjSTATE_FULLPHYSICS
CONTROL = mujoco.mjtState.mjSTATE_CTRL | mujoco.mjtState.mjSTATE_EQ_ACTIVE
COMPONENTS = sorted(
    (
        c
        for c in mujoco.mjtState.__members__.values()
        if int(c) & int(FULL) and int(c).bit_count() == 1
    ),
    key=int,
)
BAD_STATE = slice(  # MuJoCo's warnings that it reset a state with bad qpos, qvel or qacc
    int(mujoco.mjtWarning.mjWARN_BADQPOS), int(mujoco.mjtWarning.mjWARN_BADQACC) + 1
)
MAX_SPEED = 1e3  # |qvel| above this (rad/s or m/s) is treated as a diverged simulation


def state_slices(model: mujoco.MjModel) -> dict[str, slice]:
    """Where each component (`time`, `qpos`, `qvel`, ...) sits in a full physics state."""
    slices, start = {}, 0
    for component in COMPONENTS:
        size = mujoco.mj_stateSize(model, component)
        name = component.name.removeprefix("mjSTATE_").lower()
        slices[name] = slice(start, start + size)
        start += size
    return slices


class BatchedSim:
    """N copies of one model, each in its own physics state.

    Attributes:
        model: the compiled model (variant 0); its sizes hold for every variant.
        variants: [V] models that differ only in randomized fields; variants[0] is `model`.
        variant: [N] index into `variants` per robot.
        state: [N, nstate] the full physics states (time, qpos, qvel, act, ...).
        sensordata: [N, nsensordata] the sensors after the last step.
        eq_active: [N, neq] whether each equality constraint is on, per robot.
        substeps: physics steps per control step.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        num_envs: int,
        substeps: int,
        nthread: int,
        num_variants: int = 1,
    ):
        self.model = model
        self.variants = [model] + [copy.deepcopy(model) for _ in range(num_variants - 1)]
        self.num_envs, self.substeps = num_envs, substeps
        self.slices = state_slices(model)
        self.nstate = mujoco.mj_stateSize(model, FULL)
        self.variant = np.zeros(num_envs, dtype=np.int64)
        data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, 0)
        self.home_state = np.empty(self.nstate)
        mujoco.mj_getState(model, data, self.home_state, FULL)
        self.state = np.tile(self.home_state, (num_envs, 1))
        self.sensordata = np.zeros((num_envs, model.nsensordata))
        self._threads = max(1, min(nthread, num_envs))
        self._runner = rollout.Rollout(nthread=self._threads)
        self._datas = [mujoco.MjData(model) for _ in range(self._threads)]
        # MuJoCo counts the states it found bad and reset (a view of robot 0's data's counters)
        self._bad_state_warnings = self._datas[0].warning.number[BAD_STATE]
        self._out_state = np.empty((num_envs, substeps, self.nstate))
        self._out_sensors = np.empty((num_envs, substeps, model.nsensordata))
        self._models = [self.variants[0]] * num_envs
        self.eq_active = np.tile(model.eq_active0.astype(np.float64), (num_envs, 1))
        self._control = np.empty((num_envs, substeps, model.nu + model.neq))
        self._time = self.slices["time"].start
        self._advance = (substeps - 0.5) * model.opt.timestep

    def randomize_variants(
        self,
        rng: np.random.Generator,
        friction: tuple[float, float] | None,
        added_mass: tuple[float, float] | None,
        body: int = 1,
    ) -> None:
        """Re-draws every variant but the first: friction and mass added to `body` at random.

        Variant 0 stays the nominal model; variants are edited in place (no recompile).
        """
        for variant in self.variants[1:]:
            variant.geom_friction[:, 0] = self.model.geom_friction[:, 0]
            variant.body_mass[body] = self.model.body_mass[body]
            if friction is not None:
                variant.geom_friction[:, 0] = rng.uniform(*friction)
            if added_mass is not None:
                variant.body_mass[body] += rng.uniform(*added_mass)

    def assign_variants(self, ids: np.ndarray, variants: np.ndarray) -> None:
        """Puts robots `ids` [K] on model variants `variants` [K]."""
        self.variant[ids] = variants
        for i, v in zip(ids.tolist(), variants.tolist(), strict=True):
            self._models[i] = self.variants[v]

    def view(self, name: str, ids: np.ndarray | slice = slice(None)) -> np.ndarray:
        """The `name` component (`time`, `qpos`, `qvel`, ...) of robots `ids`: [K, size]."""
        return self.state[ids, self.slices[name]]

    def step(self, ctrl: np.ndarray) -> np.ndarray:
        """Advances every robot by `substeps` physics steps holding ctrl [N, nu].

        Returns:
            diverged: [N] bool, robots whose state became non-finite, too fast, or was reset
            by MuJoCo's own instability check (its clock jumped back).
        """
        # the clock a robot should reach, less half a step of slack
        expected = self.state[:, self._time] + self._advance
        reset_by_mujoco = False
        if self.num_envs == 1:
            reset_by_mujoco = self._step_one(ctrl[0])
        else:
            self._rollout(ctrl)
        qvel = self.slices["qvel"]
        diverged = _diverged(self.state, expected, self._time, qvel.start, qvel.stop)
        diverged[0] |= reset_by_mujoco
        return diverged

    def _rollout(self, ctrl: np.ndarray) -> None:
        nu = self.model.nu
        self._control[:, :, :nu] = ctrl[:, None, :]
        self._control[:, :, nu:] = self.eq_active[:, None, :]
        self._runner.rollout(
            self._models,
            self._datas,
            self.state,
            self._control,
            control_spec=int(CONTROL),
            nstep=self.substeps,
            state=self._out_state,
            sensordata=self._out_sensors,
            skip_checks=True,
        )
        self.state[:] = self._out_state[:, -1]
        self.sensordata[:] = self._out_sensors[:, -1]

    def _step_one(self, ctrl: np.ndarray) -> bool:
        """One robot: `mj_step` on its own data, the same physics as a rollout without the
        rollout's per-call set-up (a fifth of a single robot's step). Returns whether MuJoCo
        found the state bad and reset it (a rollout stops there, so its clock shows it; after
        a reset to time 0 the clock of `mj_step`'s further substeps would not)."""
        model, data = self._models[0], self._datas[0]
        self._bad_state_warnings[:] = 0
        mujoco.mj_setState(model, data, self.state[0], FULL)
        data.qacc_warmstart[:] = 0.0  # as a rollout starts (the state does not carry it)
        data.ctrl[:] = ctrl
        data.eq_active[:] = self.eq_active[0]
        mujoco.mj_step(model, data, self.substeps)
        mujoco.mj_getState(model, data, self.state[0], FULL)
        self.sensordata[0] = data.sensordata
        return bool(self._bad_state_warnings.any())

    def reset(self, ids: np.ndarray) -> None:
        """Puts robots `ids` back in the home keyframe state (callers then move them)."""
        self.state[ids] = self.home_state
        self.sensordata[ids] = 0.0

    def equality(self, name: str) -> int:
        """The id of equality constraint `name` (KeyError if the model has none)."""
        eq = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_EQUALITY, name)
        if eq < 0:
            raise KeyError(name)
        return eq

    def set_equality(self, name: str, active: bool, value: float = 0.0) -> None:
        """Switches joint equality `name` on (holding its joint at `value`) or off, for all robots.

        The value lives in the model, so every variant gets it.
        """
        eq = self.equality(name)
        for variant in self.variants:
            variant.eq_data[eq, :] = 0.0
            variant.eq_data[eq, 0] = value
        self.eq_active[:, eq] = active

    def set_active(self, eqs: np.ndarray, ids: np.ndarray, active: np.ndarray | bool) -> None:
        """Switches equalities `eqs` [E] of robots `ids` [K] on or off (`active` [K] or one
        value for all)."""
        self.eq_active[np.ix_(ids, eqs)] = np.asarray(active, dtype=np.float64).reshape(-1, 1)

    def close(self) -> None:
        """Stops the worker threads."""
        self._runner.close()


@numba.njit(cache=True)
def _diverged(state, expected, time, qvel_start, qvel_stop):
    """[N] bool: robots whose speed passed MAX_SPEED or is NaN, or whose clock fell short of
    `expected` [N] (MuJoCo resets a robot whose qpos/qvel/qacc went bad, and its clock jumps
    back)."""
    diverged = np.empty(state.shape[0], dtype=np.bool_)
    for k in range(state.shape[0]):
        bad = state[k, time] < expected[k]
        for j in range(qvel_start, qvel_stop):
            bad |= not abs(state[k, j]) <= MAX_SPEED  # NaN compares False: too fast
        diverged[k] = bad
    return diverged
