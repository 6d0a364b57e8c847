"""The README and the documentation site kept true: every Python example runs as written, every
`mademos` command line in them parses and the quick ones run, the site builds with `mkdocs
build --strict`, and its generated pages follow the code."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mademos.envs.locomotion import LocomotionEnv

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
DOCS = ROOT / "docs"
# the pages whose examples the tests below run, in this order
EXAMPLES = [README, DOCS / "python.md", DOCS / "decoupling.md", DOCS / "ecosystem.md"]


def blocks(path: Path, language: str) -> list[str]:
    return re.findall(rf"```{language}\n(.*?)```", path.read_text(), flags=re.DOTALL)


def python_blocks() -> list[str]:
    """[the README's PettingZoo example, python.md's envs and run examples, decoupling.md's,
    ecosystem.md's]."""
    return [block for path in EXAMPLES for block in blocks(path, "python")]


def pages() -> list[Path]:
    return [README, *sorted(DOCS.glob("*.md"))]


def test_the_pages_have_their_python_examples():
    found = python_blocks()
    assert len(found) == 5
    assert "parallel_env(" in found[0] and "parallel_env(" in found[1]
    assert "load_run(" in found[2] and "decouple_run(" in found[3]
    assert "TorchRLEnv(" in found[4]


def test_the_readme_example_runs():
    namespace: dict = {}
    exec(python_blocks()[0], namespace)
    assert set(namespace["obs"]) == {"left_arm", "right_arm", "left_leg", "right_leg"}


def command_lines(text: str) -> list[list[str]]:
    """The `mademos ...` command lines of a page's bash blocks, comments and continuations
    joined, as argument lists."""
    import shlex

    found = []
    for block in re.findall(r"```bash\n(.*?)```", text, flags=re.DOTALL):
        for line in block.replace("\\\n", " ").splitlines():
            line = re.split(r" #| > | \| ", line)[0].strip()  # no comment, redirect or pipe
            for part in line.split("&&"):
                words = shlex.split(part, comments=True)
                if words[:1] == ["mademos"]:
                    found.append(words[1:])
    return found


@pytest.mark.parametrize("page", pages(), ids=lambda p: p.name)
def test_every_command_line_on_the_page_parses(page):
    from mademos.cli import build_parser

    parser = build_parser()
    for words in command_lines(page.read_text()):
        shortened = "..." in " ".join(words)  # an argument list cut short, not one to run
        if shortened or any(word.isupper() for word in words):  # or with placeholders (ALGO)
            continue
        parser.parse_args(words)  # an unknown option or a bad value exits here


# the commands that answer in seconds, read-only: the pages' lines of them run as written
QUICK_COMMANDS = {"envs", "describe", "branches", "config"}


def runnable_lines(page: Path) -> list[list[str]]:
    return [
        words
        for words in command_lines(page.read_text())
        if words[:1] and words[0] in QUICK_COMMANDS and not any(w.isupper() for w in words)
    ]


def test_the_pages_show_quick_commands_to_run():
    shown = {words[0] for page in pages() for words in runnable_lines(page)}
    assert shown == QUICK_COMMANDS


@pytest.mark.parametrize(
    "page", [page for page in pages() if runnable_lines(page)], ids=lambda p: p.name
)
def test_the_quick_command_lines_on_the_page_run(page, capsys):
    from mademos.cli import main

    for words in runnable_lines(page):
        assert main(words) == 0, words
        assert capsys.readouterr().out.strip(), words  # it answered something


def test_the_site_builds_strictly_with_the_generated_pages(tmp_path):
    pytest.importorskip("mkdocs")
    site = tmp_path / "site"
    done = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "-d", str(site)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
        env={**os.environ, "NO_MKDOCS_2_WARNING": "1"},
    )
    assert done.returncode == 0, done.stderr[-3000:]
    envs_page = (site / "envs" / "index.html").read_text()
    from mademos.env_names import registered

    for name in registered():  # an env added to the registry appears without an edit
        assert f"<code>{name}</code>" in envs_page, name
    cli_page = (site / "cli" / "index.html").read_text()
    from mademos.commands import COMMANDS

    for command in COMMANDS:
        assert f"mademos {command}" in cli_page, command


def test_the_readme_examples_step_a_loaded_run_for_full_episodes(
    finished_run, tmp_path, monkeypatch
):
    monkeypatch.chdir(tmp_path)
    shutil.copytree(finished_run("demos"), tmp_path / "runs" / "quadruped_flat-demos")
    _, first, second, *_ = python_blocks()
    exec(first, {})
    steps, episodes_ended = {1: 0, 16: 0}, {1: 0, 16: 0}
    step = LocomotionEnv.step

    def counting_step(env, actions):
        result = step(env, actions)
        if env.num_envs in steps:
            steps[env.num_envs] += 1
            episodes_ended[env.num_envs] += int(np.count_nonzero(result[2] | result[3]))
        return result

    monkeypatch.setattr(LocomotionEnv, "step", counting_step)
    namespace: dict = {}
    exec(second, namespace)
    assert steps[16] == 2000 and episodes_ended[16] >= 2 * 16  # every robot, both loops
    assert episodes_ended[1] == 1 and namespace["env"].agents == []  # PettingZoo: one episode


def test_the_readme_decoupling_example_writes_the_decoupled_run(
    finished_run, tmp_path, monkeypatch
):
    monkeypatch.chdir(tmp_path)
    run = shutil.copytree(finished_run("demos"), tmp_path / "runs" / "quadruped_flat-demos")
    namespace: dict = {}
    exec(python_blocks()[3], namespace)
    assert (run / "checkpoints" / "decoupled.pt").is_file()
    assert namespace["run"].subsets == namespace["record"]["subsets"]
    assert namespace["robot_action"].shape == (16, 12)


def test_the_readme_example_of_other_tools_runs():
    pytest.importorskip("supersuit")
    pytest.importorskip("stable_baselines3")
    namespace: dict = {}
    exec(python_blocks()[4], namespace)
    assert namespace["obs"].shape == (8, 14)
    assert namespace["rollout"]["left_leg", "observation"].shape == (256, 10, 1, 20)


def test_the_readme_example_of_other_tools_runs_as_a_script(tmp_path):
    """Saved as a file and run in a fresh interpreter, without a `__main__` guard, as a user
    would: SuperSuit's worker processes must not re-import the script (they did, and hung,
    once importing torchrl had switched the process to spawn)."""
    pytest.importorskip("supersuit")
    pytest.importorskip("stable_baselines3")
    script = tmp_path / "example.py"
    script.write_text(python_blocks()[4])
    done = subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stderr[-3000:]
