"""Play mode, headless, driven by synthetic key events."""

import os

import numpy as np
import pytest

pygame = pytest.importorskip("pygame")


@pytest.fixture
def app():
    os.environ["SDL_VIDEODRIVER"] = "dummy"
    from boat_gym.play import PlayApp

    a = PlayApp(width=160, height=120, sea_state=0, wake=False)
    yield a
    a.close()


def key(kind, k):
    return pygame.event.Event(kind, key=k, mod=0, unicode="", scancode=0)


def test_w_drives_forward_and_a_turns_to_port(app):
    p0 = app.info["position"].copy()
    yaw0 = app.heading()
    frame = app.tick([key(pygame.KEYDOWN, pygame.K_w)])
    assert frame.shape == (120, 160, 3) and frame.dtype == np.uint8
    for _ in range(40):
        app.tick([])
    assert app.throttle > 0.9
    assert np.linalg.norm(app.info["position"][:2] - p0[:2]) > 5.0
    app.tick([key(pygame.KEYDOWN, pygame.K_a)])
    for _ in range(20):
        app.tick([])
    assert app.rudder == 1.0
    dyaw = (app.heading() - yaw0 + np.pi) % (2 * np.pi) - np.pi
    assert dyaw > 0.2  # turned to port (counter-clockwise)
    app.tick([key(pygame.KEYUP, pygame.K_a)])
    assert app.rudder == 0.0


def test_space_pauses_and_escape_quits(app):
    app.tick([key(pygame.KEYDOWN, pygame.K_SPACE)])
    steps = app.steps
    app.tick([])
    assert app.paused and app.steps == steps
    app.tick([key(pygame.KEYDOWN, pygame.K_SPACE)])
    assert not app.paused and app.steps == steps + 1
    app.tick([key(pygame.KEYDOWN, pygame.K_ESCAPE)])
    assert not app.running


def test_mouse_orbits_zooms_and_locks(app):
    yaw, dist = app.camera.yaw, app.camera.distance
    app.tick([pygame.event.Event(pygame.MOUSEMOTION, rel=(40, 0), pos=(0, 0), buttons=(0, 0, 0))])
    assert app.camera.yaw != yaw
    app.tick([pygame.event.Event(pygame.MOUSEWHEEL, x=0, y=2)])
    assert app.camera.distance < dist
    app.tick([pygame.event.Event(pygame.MOUSEBUTTONDOWN, button=3, pos=(0, 0))])
    assert app.camera_locked
    yaw = app.camera.yaw
    app.tick([pygame.event.Event(pygame.MOUSEMOTION, rel=(40, 0), pos=(0, 0), buttons=(0, 0, 0))])
    assert app.camera.yaw == yaw


def test_c_cycles_the_cameras_and_f_frames_all(app):
    seen = []
    for _ in range(4):
        seen.append(app.camera.mode)
        frame = app.tick([key(pygame.KEYDOWN, pygame.K_c)])
        assert frame.shape == (120, 160, 3)
    assert seen == ["chase", "side", "top", "orbit"] and app.camera.mode == "chase"
    app.tick([key(pygame.KEYDOWN, pygame.K_f)])
    assert app.camera.frame_all
