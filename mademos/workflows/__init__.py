"""What the commands do with trained runs: evaluate, decouple, break motors, transfer to a
task, compare algorithms over seeds, render and export. Each module is usable from Python."""
