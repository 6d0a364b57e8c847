"""Typed configs: building dataclasses from dicts with errors that name the key."""

from __future__ import annotations

from dataclasses import dataclass, field

import pytest

from mademos import ConfigError
from mademos.config import build, merge, parse_assignment, set_dotted


@dataclass
class Inner:
    rate: float = 0.1
    steps: int = 3
    names: list[str] = field(default_factory=list)


@dataclass
class Outer:
    inner: Inner = field(default_factory=Inner)
    flag: bool = False
    label: str | None = None


def test_build_converts_nested_values():
    config = build(Outer, {"inner": {"rate": 1, "names": ["a"]}, "flag": True}, "test")
    assert config.inner == Inner(rate=1.0, steps=3, names=["a"])
    assert isinstance(config.inner.rate, float) and config.flag is True and config.label is None


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"inner": {"speed": 1}}, "test.inner: unknown key 'speed'"),
        ({"inner": {"steps": 2.5}}, "test.inner.steps: expected an integer"),
        ({"inner": {"rate": "fast"}}, "test.inner.rate: expected a number"),
        ({"flag": "yes"}, "test.flag: expected true or false"),
        ({"inner": {"names": "a"}}, "test.inner.names: expected a list"),
        ({"inner": 3}, "test.inner: expected a mapping"),
    ],
)
def test_errors_name_the_key(data, message):
    with pytest.raises(ConfigError, match=message.replace(".", r"\.")):
        build(Outer, data, "test")


def test_merge_and_dotted_assignments():
    base = {"a": {"b": 1, "c": 2}, "d": 3}
    assert merge(base, {"a": {"c": 5}}) == {"a": {"b": 1, "c": 5}, "d": 3}
    assert set_dotted(base, {"a.b": 7, "e.f": 1}) == {"a": {"b": 7, "c": 2}, "d": 3, "e": {"f": 1}}
    assert base == {"a": {"b": 1, "c": 2}, "d": 3}  # inputs are not modified


def test_parse_assignment_reads_yaml_values():
    assert parse_assignment("algo.lr=1e-3") == ("algo.lr", 1e-3)
    assert parse_assignment("flag=true") == ("flag", True)
    assert parse_assignment("xs=[1, 2]") == ("xs", [1, 2])
    with pytest.raises(ConfigError, match="key=value"):
        parse_assignment("nothing")
