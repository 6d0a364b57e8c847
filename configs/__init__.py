"""YAML configs: one file per env (`envs/`) and per algorithm; the paper's values as defaults."""
