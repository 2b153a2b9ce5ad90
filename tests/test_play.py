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


@pytest.mark.parametrize(
    "argv, match",
    [
        (["--sea-state", "9"], "--sea-state must be a WMO sea-state code in [0, 6], got 9"),
        (["--width", "0"], "--width must be in [1, 8192] px, got 0"),
        (["--height", "-5"], "--height must be in [1, 8192] px, got -5"),
        (["--seed", "-1"], "--seed must be an int >= 0, got -1"),
        (["--env", "boat_gym/Nope-v0"], "--env must be a single-boat boat_gym id, one of"),
        (["--env", "CartPole-v1"], "--env must be a single-boat boat_gym id"),
    ],
)
def test_play_refuses_bad_arguments_before_a_window(argv, match, capsys, monkeypatch):
    """A usage error (exit 2) before the display check or a window: the
    arguments are checked even where a display is present."""
    import boat_gym.play as play

    monkeypatch.setattr(play, "display_problem", lambda: None)

    def no_window(*args, **kwargs):
        raise AssertionError("a window was opened")

    monkeypatch.setattr(play, "PlayApp", no_window)
    with pytest.raises(SystemExit) as exc:
        play.main(argv)
    assert exc.value.code == 2
    assert match in capsys.readouterr().err


def test_play_app_refuses_a_bad_size_or_id_before_a_window():
    os.environ["SDL_VIDEODRIVER"] = "dummy"
    from boat_gym.play import PlayApp

    with pytest.raises(ValueError, match=r"width must be an int in \[1, 8192\] px, got 0"):
        PlayApp(width=0)
    with pytest.raises(ValueError, match="env_id must be a single-boat boat_gym id"):
        PlayApp("CartPole-v1")


def test_play_help_lists_the_controls(capsys):
    import boat_gym.play as play

    with pytest.raises(SystemExit):
        play.main(["--help"])
    out = capsys.readouterr().out
    for key in ("W / S", "A / D", "Space", "Escape", "window width, px"):
        assert key in out
