"""The subcommands of `mademos`, one module each: `add(commands)` declares its arguments,
`run(args)` does its work (importing the heavy layers only then). `COMMANDS` is the order
`mademos --help` lists them in."""

COMMANDS = (
    "play",
    "envs",
    "branches",
    "describe",
    "train",
    "config",
    "eval",
    "decouple",
    "render",
    "transfer",
    "export",
    "compare",
    "robustness",
    "plot",
    "bench",
)
