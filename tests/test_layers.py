"""The layers: every module imports only from its own layer and the ones below it.

Lowest first: errors and config tools; the robot model (no MuJoCo, no torch); envs (MuJoCo,
no torch) and algos (torch, no MuJoCo), side by side and blind to each other; training; a
loaded run; the workflows on runs and the interop adapters, side by side; the commands. Imports
inside functions count too.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SOURCES = {
    "mademos": ROOT / "mademos",
    "mademos.envs": ROOT / "envs",
    "mademos.algos": ROOT / "algos",
}
# (layer, module prefixes, third-party packages it must not import), lowest first
LAYERS = [
    (
        "base",
        (
            "mademos.errors",
            "mademos.config",
            "mademos.gl_backend",
            "mademos.env_names",
            "mademos.defaults",
            "mademos.openmp_wait",
            "mademos.pretrained",  # names to paths: what ships, and its copy in the cache
        ),
        ("mujoco", "torch"),
    ),
    ("robot", ("mademos.robot",), ("mujoco", "torch")),
    ("envs", ("mademos.envs",), ("torch",)),
    ("algos", ("mademos.algos",), ("mujoco",)),
    ("training", ("mademos.training",), ()),
    ("runs", ("mademos.loaded_run",), ()),
    ("workflows", ("mademos.workflows",), ()),
    ("interop", ("mademos.interop",), ()),
    ("commands", ("mademos.commands", "mademos.cli", "mademos.__main__"), ()),
    ("application", ("mademos",), ()),
]
RANK = {
    "base": 0,
    "robot": 1,
    "envs": 2,
    "algos": 2,
    "training": 3,
    "runs": 4,
    "application": 4,
    "workflows": 5,
    "interop": 5,
    "commands": 6,
}


def layer_of(module: str) -> str:
    for name, prefixes, _ in LAYERS:
        if any(module == p or module.startswith(p + ".") for p in prefixes):
            return name
    raise AssertionError(f"{module} is in no layer")


def modules() -> dict[str, Path]:
    found = {}
    for package, folder in SOURCES.items():
        for path in folder.rglob("*.py"):
            parts = path.relative_to(folder).with_suffix("").parts
            if parts[0] in ("envs", "algos") and package == "mademos":
                continue
            name = ".".join((package, *parts)).removesuffix(".__init__")
            found[name] = path
    return found


def imports(path: Path, module: str) -> set[str]:
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:  # relative: resolve against this module's package
                base = module.rsplit(".", node.level)[0]
                names.add(f"{base}.{node.module}" if node.module else base)
            elif node.module == "mademos":  # from mademos import errors, Robot, ...
                names |= {f"mademos.{alias.name}" for alias in node.names}
            else:
                names.add(node.module)
    return names


def known(name: str, all_modules: dict[str, Path]) -> str:
    """`name` as one of mademos's modules (`mademos.Robot` -> `mademos`)."""
    while name not in all_modules and "." in name:
        name = name.rsplit(".", 1)[0]
    return name


@pytest.mark.parametrize("module", sorted(modules()))
def test_a_module_imports_nothing_above_its_layer(module):
    all_modules = modules()
    layer = layer_of(module)
    forbidden = next(third for name, _, third in LAYERS if name == layer)
    for name in imports(all_modules[module], module):
        top = name.split(".")[0]
        assert top not in forbidden, f"{module} ({layer}) imports {name}"
        if top != "mademos":
            continue
        target = layer_of(known(name, all_modules))
        if module == "mademos" or target == layer:
            continue  # the package's own __init__ re-exports; a layer uses itself
        assert RANK[target] < RANK[layer], f"{module} ({layer}) imports {name} ({target})"


def test_the_help_of_every_command_imports_no_heavy_layer():
    """`mademos --help` and `mademos X --help` build every parser and import neither MuJoCo,
    torch, the URDF parser nor the envs: they answer at once."""
    code = (
        "import sys\n"
        "from mademos.cli import build_parser\n"
        "from mademos.commands import COMMANDS\n"
        "parser = build_parser()\n"
        "parser.format_help()\n"
        "for name in COMMANDS:\n"
        "    try:\n"
        "        parser.parse_args([name, '--help'])\n"
        "    except SystemExit:\n"
        "        pass\n"
        "heavy = {'mujoco', 'torch', 'yourdfpy', 'trimesh', 'mademos.envs', 'mademos.robot'}\n"
        "print(sorted(heavy & set(sys.modules)), file=sys.stderr)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stderr.strip().splitlines()[-1] == "[]"
    assert "usage: mademos bench" in done.stdout  # every command's help was printed


def test_the_robot_model_loads_without_mujoco_or_torch():
    code = (
        "import sys, mademos; mademos.Robot.bundled('humanoid'); "
        "print(sorted({'mujoco', 'torch', 'mademos.envs'} & set(sys.modules)))"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "[]"
