"""The training progress bar's text and the warning about a busy machine."""

from __future__ import annotations

from mademos.training.progress_line import EpisodeLine, SlowUpdates


def row(episodes=0.0, ret=float("nan"), length=float("nan"), collect=1.0, update=1.0):
    return {
        "episodes": episodes,
        "episode_return": ret,
        "episode_length": length,
        "collect_s": collect,
        "update_s": update,
    }


def test_the_bar_says_the_last_finished_episodes_return_and_length():
    line = EpisodeLine()
    assert line.said(row()) == "no episode has ended yet"
    assert line.said(row(3, 12.345, 201.4)) == "episode return 12.35, length 201"
    # an iteration in which no episode ended keeps the last figures, not NaN
    assert line.said(row()) == "episode return 12.35, length 201"


def test_slow_updates_are_said_once_after_several_in_a_row():
    slow = SlowUpdates(threads=2)
    said = [slow.check(row(update=6.0, collect=1.0)) for _ in range(SlowUpdates.ITERATIONS - 1)]
    assert said == [None] * (SlowUpdates.ITERATIONS - 1)
    assert slow.check(row(update=1.0)) is None  # a normal update starts the count again
    said = [slow.check(row(update=6.0)) for _ in range(SlowUpdates.ITERATIONS)]
    assert said[:-1] == [None] * (SlowUpdates.ITERATIONS - 1)
    assert "torch's 2 threads" in said[-1] and "runner.torch_threads=1" in said[-1]
    assert all(slow.check(row(update=6.0)) is None for _ in range(5))


def test_a_quiet_machine_is_never_warned_about():
    slow = SlowUpdates(threads=2)
    assert all(slow.check(row(update=2.0, collect=1.0)) is None for _ in range(20))
