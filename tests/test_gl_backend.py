"""Choosing MuJoCo's offscreen OpenGL backend without overriding the user."""

from __future__ import annotations

import pytest

from mademos import gl_backend


def test_a_users_choice_and_a_display_are_left_alone(monkeypatch):
    assert gl_backend.choose_mujoco_gl(env := {"MUJOCO_GL": "glfw"}) == "glfw"
    assert env == {"MUJOCO_GL": "glfw"}
    monkeypatch.setattr(gl_backend, "x_display_opens", lambda name: name == ":0")
    assert gl_backend.choose_mujoco_gl(env := {"DISPLAY": ":0"}) is None
    assert env == {"DISPLAY": ":0"}


def test_a_display_that_does_not_open_counts_as_headless():
    assert not gl_backend.x_display_opens(":987")  # no X server there
    env = {"DISPLAY": ":987"}
    assert gl_backend.choose_mujoco_gl(env) in gl_backend.HEADLESS_BACKENDS
    assert not gl_backend.display_available({"DISPLAY": ":987"})
    assert not gl_backend.display_available({})
    assert gl_backend.display_available({"WAYLAND_DISPLAY": "wayland-0"})


@pytest.mark.parametrize(
    ("available", "expected"),
    [({"egl", "osmesa"}, "egl"), ({"osmesa"}, "osmesa"), (set(), None)],
)
def test_headless_prefers_egl_then_osmesa(available, expected, monkeypatch):
    libraries = {lib: name for name, libs in gl_backend.HEADLESS_BACKENDS.items() for lib in libs}
    monkeypatch.setattr(
        gl_backend, "loadable", lambda names: any(libraries[n] in available for n in names)
    )
    env: dict[str, str] = {}
    assert gl_backend.choose_mujoco_gl(env) == expected
    assert env.get("MUJOCO_GL") == expected


def test_this_machine_has_a_headless_backend():
    # CI installs Mesa's EGL (.ci/run): rendering tests must run there, never skip
    assert any(gl_backend.loadable(libs) for libs in gl_backend.HEADLESS_BACKENDS.values())
