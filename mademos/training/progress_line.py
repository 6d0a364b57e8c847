"""What the training progress bar says after each iteration: the episodes' return and length
(rsl_rl's habit), and a warning when updates slow down because the cores are shared."""

from __future__ import annotations


class EpisodeLine:
    """The bar's text: the mean return and length (control steps) of the episodes that ended
    in the last iteration where any did."""

    def __init__(self):
        self.text = "no episode has ended yet"

    def said(self, row: dict[str, float]) -> str:
        """The text after the iteration of metrics row `row`."""
        if row["episodes"] > 0:
            self.text = (
                f"episode return {row['episode_return']:.2f}, length {row['episode_length']:.0f}"
            )
        return self.text


class SlowUpdates:
    """Notices updates that take far longer than the collections beside them, iteration after
    iteration: torch's threads then wait for cores that other processes hold (the update is
    the part of an iteration that scales with torch's threads; MuJoCo's collection degrades
    gently). Says so once."""

    RATIO = 5.0  # update time over collection time; about 1 on a quiet machine
    ITERATIONS = 3  # in a row

    def __init__(self, threads: int):
        self.threads = threads
        self.in_a_row = 0
        self.said = False

    def check(self, row: dict[str, float]) -> str | None:
        """The warning, the first time `ITERATIONS` iterations in a row were slow; else None."""
        slow = row["update_s"] > self.RATIO * row["collect_s"]
        self.in_a_row = self.in_a_row + 1 if slow else 0
        if self.said or self.in_a_row < self.ITERATIONS:
            return None
        self.said = True
        return (
            f"mademos: the update took {row['update_s']:.1f} s against {row['collect_s']:.1f} s "
            f"of collection for {self.ITERATIONS} iterations: other processes are using the "
            f"cores that torch's {self.threads} threads wait for. Fewer threads keep the speed "
            "beside other work: --set runner.torch_threads=1"
        )
