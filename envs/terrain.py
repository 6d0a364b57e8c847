"""Heightfield terrain: a grid of tiles, one row per difficulty level, one column per type,
inside a flat border.

Tile types follow the paper (up-slopes, down-slopes, random rough up-down ground) plus stairs.
Each tile is a square with a flat platform in its centre where robots start; the terrain around
it rises (`slope_up`, `stairs_up`), falls (`slope_down`, `stairs_down`) or is rough (`rough`),
more steeply in higher rows. As in legged_gym's pyramids, every tile's outer edge is at height
0, so a robot that walks off its tile meets the next one without a cliff: a rising tile's
platform is sunk into a pit, a falling tile's raised on a hill.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import mujoco
import numpy as np

from mademos.envs.builder import GROUND, GROUND_BITS, ground_material

TILE_TYPES = ("slope_up", "slope_down", "rough", "stairs_up", "stairs_down")


@dataclass
class TerrainConfig:
    """The terrain grid.

    Attributes:
        types: tile types, one column each, from TILE_TYPES.
        levels: difficulty rows; row r has difficulty r / (levels - 1).
        tile_size: side of a square tile [m].
        horizontal_scale: heightfield cell size [m].
        platform: side of the flat start platform in each tile's centre [m].
        max_slope: slope gradient at difficulty 1 (rise over run).
        min_rough: rough-ground amplitude at difficulty 0 [m].
        max_rough: rough-ground amplitude at difficulty 1 [m] (heights in ±amplitude).
        rough_cell: horizontal size of one rough-ground bump [m].
        min_step: stair height at difficulty 0 [m]; the first row's stairs, so a small robot
            needs a lower value than legged_gym's 5 cm.
        max_step: stair height at difficulty 1 [m].
        step_width: stair tread [m].
        init_level_max: highest row a robot may start on.
        border: width of the flat ground around the grid [m], so that robots walking out of
            the outer tiles stay on the ground; an env widens it to what its robots can walk
            in an episode (`with_room_to_walk`).
        seed: seed of the rough ground.
    """

    types: list[str] = field(default_factory=lambda: list(TILE_TYPES))
    levels: int = 10
    tile_size: float = 8.0
    horizontal_scale: float = 0.05
    platform: float = 2.0
    max_slope: float = 0.4
    min_rough: float = 0.01
    max_rough: float = 0.06
    rough_cell: float = 0.2
    min_step: float = 0.05
    max_step: float = 0.15
    step_width: float = 0.35
    init_level_max: int = 3
    border: float = 8.0
    seed: int = 0

    def __post_init__(self):
        unknown = [t for t in self.types if t not in TILE_TYPES]
        if unknown:
            raise ValueError(f"unknown tile types {unknown}; choose from {list(TILE_TYPES)}")
        if self.levels < 1 or not self.types:
            raise ValueError("the terrain needs at least one level and one tile type")
        if not 0 < self.horizontal_scale < self.tile_size:
            raise ValueError("horizontal_scale must be positive and smaller than tile_size")
        if self.border < 0:
            raise ValueError("border must be at least 0")
        for low, high in (("min_step", "max_step"), ("min_rough", "max_rough")):
            if not 0 <= getattr(self, low) <= getattr(self, high):
                raise ValueError(f"need 0 <= {low} <= {high}")


def with_room_to_walk(config: TerrainConfig, distance: float) -> TerrainConfig:
    """`config`, its border widened where it must be so that a robot that starts anywhere on
    an outer tile's platform and walks `distance` [m] straight out stays on the ground: past
    the heightfield's edge is nothing, and a robot that walks off it falls, which the episode
    counts as a fall of the policy's."""
    needed = distance + config.platform / 2 - config.tile_size / 2
    if config.border >= needed:
        return config
    return dataclasses.replace(config, border=float(np.ceil(needed)))


class Terrain:
    """A generated heightfield.

    Attributes:
        heights: [ny, nx] heights [m] at grid points x = j * h, y = i * h (h: horizontal scale).
        origins: [levels, types, 3] the centre of each tile's platform (x, y, z) [m].
    """

    def __init__(self, config: TerrainConfig):
        self.config = config
        self.cells = round(config.tile_size / config.horizontal_scale)
        border = round(config.border / config.horizontal_scale)
        rows, cols = config.levels, len(config.types)
        rng = np.random.default_rng(config.seed)
        heights = np.zeros((rows * self.cells + 1 + 2 * border, cols * self.cells + 1 + 2 * border))
        self.origins = np.zeros((rows, cols, 3))
        for level in range(rows):
            difficulty = level / max(rows - 1, 1)
            for col, kind in enumerate(config.types):
                tile = self.tile(kind, difficulty, rng)
                i0, j0 = border + level * self.cells, border + col * self.cells
                heights[i0 : i0 + self.cells, j0 : j0 + self.cells] = tile
                centre = (np.array([col, level]) + 0.5) * config.tile_size
                centre += border * config.horizontal_scale
                self.origins[level, col] = [
                    centre[0],
                    centre[1],
                    tile[self.cells // 2, self.cells // 2],
                ]
        heights[-1, :] = heights[-2, :]
        heights[:, -1] = heights[:, -2]
        self.heights = heights

    @property
    def size(self) -> tuple[float, float]:
        """(x, y) extent [m]."""
        ny, nx = self.heights.shape
        return (nx - 1) * self.config.horizontal_scale, (ny - 1) * self.config.horizontal_scale

    def tile(self, kind: str, difficulty: float, rng: np.random.Generator) -> np.ndarray:
        """Heights [cells, cells] of one tile: 0 at its outer edge (rough ground: within
        ±amplitude of 0), its centre platform flat."""
        c = self.config
        coords = (np.arange(self.cells) + 0.5) * c.horizontal_scale - c.tile_size / 2
        # distance outside the platform, in the max norm: a square pyramid of slope or steps
        out = np.maximum(
            np.maximum(np.abs(coords)[None, :], np.abs(coords)[:, None]) - c.platform / 2, 0
        )
        if kind in ("slope_up", "slope_down", "stairs_up", "stairs_down"):
            if kind.startswith("slope"):
                rise = c.max_slope * difficulty * out
            else:
                step = c.min_step + (c.max_step - c.min_step) * difficulty
                rise = step * np.ceil(out / c.step_width)
            rise = rise - rise.max()
            return rise if kind.endswith("_up") else -rise
        amplitude = c.min_rough + (c.max_rough - c.min_rough) * difficulty
        coarse = max(1, round(c.rough_cell / c.horizontal_scale))
        n = -(-self.cells // coarse)
        bumps = rng.uniform(-amplitude, amplitude, size=(n, n))
        heights = np.kron(bumps, np.ones((coarse, coarse)))[: self.cells, : self.cells]
        centre = np.maximum(np.abs(coords)[None, :], np.abs(coords)[:, None]) <= c.platform / 2
        heights[centre] = 0.0
        return heights

    def height_at(self, xy: np.ndarray) -> np.ndarray:
        """Bilinear terrain height [...] at world positions xy [..., 2]; edges are clamped."""
        h = self.config.horizontal_scale
        ny, nx = self.heights.shape
        x = np.clip(xy[..., 0] / h, 0, nx - 1.000001)
        y = np.clip(xy[..., 1] / h, 0, ny - 1.000001)
        j, i = x.astype(np.int64), y.astype(np.int64)
        fx, fy = x - j, y - i
        z = self.heights
        return (
            z[i, j] * (1 - fx) * (1 - fy)
            + z[i, j + 1] * fx * (1 - fy)
            + z[i + 1, j] * (1 - fx) * fy
            + z[i + 1, j + 1] * fx * fy
        )

    def add_to_spec(self, spec: mujoco.MjSpec, friction: float) -> None:
        """Adds the heightfield asset and the `ground` geom that shows it."""
        low, high = float(self.heights.min()), float(self.heights.max())
        span = max(high - low, 1e-3)
        ny, nx = self.heights.shape
        sx, sy = self.size
        spec.add_hfield(
            name="terrain",
            nrow=ny,
            ncol=nx,
            size=[sx / 2, sy / 2, span, 0.5],
            userdata=((self.heights - low) / span).astype(np.float32).ravel().tolist(),
        )
        spec.worldbody.add_geom(
            name=GROUND,
            type=mujoco.mjtGeom.mjGEOM_HFIELD,
            hfieldname="terrain",
            pos=[sx / 2, sy / 2, low],
            friction=[friction, 0.005, 0.0001],
            contype=GROUND_BITS[0],
            conaffinity=GROUND_BITS[1],
            material=ground_material(spec, 2.0),
        )
