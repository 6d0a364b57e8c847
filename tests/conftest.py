"""Shared test helpers: hand-written URDFs with a few lines of Python."""

from __future__ import annotations

from pathlib import Path

import pytest

# MuJoCo picks its OpenGL backend when first imported, and test modules may import it before
# mademos: importing mademos first chooses the headless backend (mademos.gl_backend)
import mademos  # noqa: F401

INERTIAL = (
    '<inertial><mass value="{mass}"/>'
    '<inertia ixx="{i}" ixy="0" ixz="0" iyy="{i}" iyz="0" izz="{i}"/></inertial>'
)
SPHERE = '<collision><geometry><sphere radius="0.05"/></geometry></collision>'


def urdf_text(joints: list[tuple[str, str, str, str]], links: list[str] | None = None, **kw) -> str:
    """A URDF with the given joints (name, type, parent, child); links are inferred.

    Every link gets mass 1 and a sphere collision, unless `mass` or `inertia` is overridden
    per link via `link_xml={name: xml}`.
    """
    link_xml: dict[str, str] = kw.get("link_xml", {})
    names = links or list(dict.fromkeys([j[2] for j in joints] + [j[3] for j in joints]))
    parts = []
    for name in names:
        body = link_xml.get(name, INERTIAL.format(mass=1.0, i=0.01) + SPHERE)
        parts.append(f'<link name="{name}">{body}</link>')
    for name, kind, parent, child in joints:
        limit = '<limit lower="-1" upper="1" effort="10" velocity="10"/>' if kind != "fixed" else ""
        axis = '<axis xyz="0 1 0"/>' if kind != "fixed" else ""
        parts.append(
            f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="0 0 -0.1"/>{axis}{limit}</joint>'
        )
    return (
        f'<?xml version="1.0"?>\n<robot name="{kw.get("name", "test")}">{"".join(parts)}</robot>\n'
    )


@pytest.fixture
def write_urdf(tmp_path: Path):
    """write_urdf(joints, **kw) -> Path of a URDF file built by `urdf_text`, or of raw text."""

    def write(joints_or_text, filename: str = "robot.urdf", **kw) -> Path:
        text = (
            joints_or_text if isinstance(joints_or_text, str) else urdf_text(joints_or_text, **kw)
        )
        path = tmp_path / filename
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        return path

    return write


# the training config of the shared runs and of most trainer tests: float32 networks, so that
# results do not depend on whether this CPU has bfloat16 (bfloat16 is tested on its own)
FLOAT32 = {"runner.precision": "float32"}


@pytest.fixture(scope="session")
def finished_run(tmp_path_factory):
    """finished_run(algo, env="quadruped_flat") -> the directory of a finished one-iteration
    run of `algo` (demos, ppo or mappo) on `env` with 16 robots, trained once per test
    session. Read only: a test that changes a run copies it first."""
    from mademos.training import train_config
    from mademos.training.trainer import Trainer

    runs: dict[tuple[str, str], Path] = {}

    def get(algo: str, env: str = "quadruped_flat") -> Path:
        if (algo, env) not in runs:
            flags = {"runner.num_envs": 16, "runner.total_steps": 384, "runner.progress": False}
            config = train_config.resolve(algo, env, flags=flags, assignments=FLOAT32)
            trainer = Trainer(config, tmp_path_factory.mktemp(f"{algo}-{env}") / "run")
            trainer.train()
            trainer.close()
            runs[algo, env] = trainer.run_dir
        return runs[algo, env]

    return get
