"""Drive a boat yourself: ``python -m boat_gym.play`` (needs the ``play`` extra, pygame).

Controls (as in the source thesis, table 5.1):

| key / mouse | action |
|-------------|--------|
| W / S | more forward / reverse throttle (held) |
| A / D | rudder to port (left) / starboard (right) while held |
| mouse motion | orbit the camera around the boat |
| mouse wheel | zoom in / out |
| right click | lock / unlock the camera |
| C | next camera: chase, side, top, orbit (a free camera, world-fixed) |
| F | frame all boats on / off |
| Space | pause / resume |
| Escape | quit |

A HUD shows speed, heading, throttle and rudder. Without a display (no X11
or Wayland session: SDL falls back to its ``offscreen`` or ``dummy`` driver,
which shows nothing) ``python -m boat_gym.play`` says so and exits with
status 2; :class:`PlayApp` itself runs headless with
``SDL_VIDEODRIVER=dummy`` (for tests).
"""

from __future__ import annotations

import argparse
import math
import sys

import numpy as np

__all__ = ["PlayApp", "main", "display_problem"]

#: the keys and mouse actions (``--help``'s epilog)
CONTROLS = """controls:
  W / S          more forward / reverse throttle (held)
  A / D          rudder to port (left) / starboard (right) while held
  mouse motion   orbit the camera around the boat
  mouse wheel    zoom in / out
  right click    lock / unlock the camera
  C              next camera: chase, side, top, orbit
  F              frame all boats on / off
  Space          pause / resume
  Escape         quit"""

#: SDL video drivers that open no window
HEADLESS_DRIVERS = ("offscreen", "dummy")


def _min_zoom() -> float:
    """The mouse wheel's closest camera distance, m: ``EnvOptions.camera_distance``'s
    minimum (which keeps the eye outside the default hull)."""
    from boat_gym.configlang import field_meta
    from boat_gym.envs.spec import EnvOptions

    return float(field_meta(EnvOptions, "camera_distance")["lo"])


class PlayApp:
    """A pygame window around one boat_gym env.

    Args:
        env_id: a boat_gym id.
        width, height: window size, px.
        throttle_rate: throttle change per second while W / S are held, 1/s.
        **env_kwargs: passed to ``gymnasium.make``.
    """

    def __init__(
        self,
        env_id: str = "boat_gym/Waypoint-v0",
        width: int = 960,
        height: int = 540,
        throttle_rate: float = 1.0,
        seed: int | None = 0,
        **env_kwargs,
    ) -> None:
        try:
            import pygame
        except ImportError as exc:  # pragma: no cover - depends on the extra
            raise ImportError("play mode needs pygame: pip install 'boat_gym[play]'") from exc
        import gymnasium as gym

        import boat_gym  # noqa: F401
        from boat_gym.registration import ENV_IDS
        from boat_gym.render import Camera
        from boat_gym.render.renderer import MAX_IMAGE_SIDE
        from boat_gym.world import is_int

        for name, v in (("width", width), ("height", height)):
            if not (is_int(v) and 1 <= v <= MAX_IMAGE_SIDE):
                raise ValueError(f"{name} must be an int in [1, {MAX_IMAGE_SIDE}] px, got {v!r}")
        if env_id not in ENV_IDS:
            raise ValueError(
                f"env_id must be a single-boat boat_gym id (e.g. boat_gym/Waypoint-v0), got {env_id!r}"
            )
        # the env first: a bad id, keyword or seed is refused before a window opens
        self.env = gym.make(env_id, **env_kwargs)
        try:
            self.obs, self.info = self.env.reset(seed=seed)
            self.pg = pygame
            pygame.init()
            self.screen = pygame.display.set_mode((int(width), int(height)))
            pygame.display.set_caption(f"boat_gym - {env_id}")
        except BaseException:
            self.env.close()
            raise
        self.width, self.height = int(width), int(height)
        self.camera = Camera(mode="chase", yaw=0.0, pitch=0.35, distance=14.0)
        self.camera_modes = ("chase", "side", "top", "orbit")
        self.throttle = 0.0
        self.rudder = 0.0
        self.throttle_rate = float(throttle_rate)
        self.paused = False
        self.camera_locked = False
        self.running = True
        self.steps = 0
        self.dt = self.env.unwrapped.spec_cfg.physics.control_dt
        self._held: set[int] = set()

    # ------------------------------------------------------------- input
    def handle_event(self, event) -> None:
        pg = self.pg
        if event.type == pg.QUIT:
            self.running = False
        elif event.type == pg.KEYDOWN:
            if event.key == pg.K_ESCAPE:
                self.running = False
            elif event.key == pg.K_SPACE:
                self.paused = not self.paused
            elif event.key == pg.K_c:
                self.next_camera()
            elif event.key == pg.K_f:
                self.camera.frame_all = not self.camera.frame_all
            else:
                self._held.add(event.key)
        elif event.type == pg.KEYUP:
            self._held.discard(event.key)
        elif event.type == pg.MOUSEBUTTONDOWN and event.button == 3:
            self.camera_locked = not self.camera_locked
        elif event.type == pg.MOUSEWHEEL:
            self.camera.distance = float(
                np.clip(self.camera.distance * (0.9**event.y), _min_zoom(), 200.0)
            )
        elif event.type == pg.MOUSEMOTION and not self.camera_locked:
            dx, dy = event.rel
            self.camera.yaw -= 0.005 * dx
            self.camera.pitch = float(np.clip(self.camera.pitch + 0.005 * dy, 0.02, 1.5))

    def next_camera(self) -> None:
        """Switch to the next camera mode; the orbit camera starts where the
        chase camera was, world-fixed (the boat drives away under it)."""
        from boat_gym.render import heading

        modes = self.camera_modes
        mode = modes[(modes.index(self.camera.mode) + 1) % len(modes)]
        if mode == "orbit":
            s = self.env.unwrapped.core.world.state_np[0]
            self.camera.yaw += heading(s)
            self.camera.relative = False
        else:
            self.camera.relative = True
        self.camera.mode = mode

    def _update_controls(self) -> None:
        pg = self.pg
        if pg.K_w in self._held:
            self.throttle = min(1.0, self.throttle + self.throttle_rate * self.dt)
        if pg.K_s in self._held:
            self.throttle = max(-1.0, self.throttle - self.throttle_rate * self.dt)
        left, right = pg.K_a in self._held, pg.K_d in self._held
        self.rudder = 1.0 if left and not right else -1.0 if right and not left else 0.0

    # ------------------------------------------------------------- loop
    def tick(self, events=None) -> np.ndarray:
        """Handle events, advance one control step (unless paused), draw; returns the frame."""
        for event in self.pg.event.get() if events is None else events:
            self.handle_event(event)
        self._update_controls()
        if not self.paused and self.running:
            action = np.array([self.throttle, self.rudder], dtype=np.float32)
            self.obs, _, term, trunc, self.info = self.env.step(action)
            self.steps += 1
            if term or trunc:
                self.obs, self.info = self.env.reset()
        frame = self.env.unwrapped.render_frame(
            self.width, self.height, camera=self.camera, hud=True
        )
        if self.paused:
            frame[:24, -90:] = 0
        surf = self.pg.surfarray.make_surface(np.ascontiguousarray(frame.swapaxes(0, 1)))
        self.screen.blit(surf, (0, 0))
        self.pg.display.flip()
        return frame

    def run(self, max_steps: int | None = None) -> None:
        clock = self.pg.time.Clock()
        fps = round(1.0 / self.dt)
        while self.running and (max_steps is None or self.steps < max_steps):
            self.tick()
            clock.tick(fps)
        self.close()

    def close(self) -> None:
        self.env.close()
        self.pg.quit()

    def heading(self) -> float:
        """Current heading, rad (from world +x towards +y)."""
        return math.atan2(self.obs[10], self.obs[11])


def display_problem() -> str | None:
    """Why no window can be shown here (pygame missing, or SDL's video driver
    is a headless one), or None when a display is available."""
    try:
        import pygame
    except ImportError:
        return "play mode needs pygame: pip install 'boat_gym[play]'"
    try:
        pygame.display.init()
        driver = pygame.display.get_driver()
    except pygame.error as exc:
        return f"no display: pygame cannot open one ({exc})"
    finally:
        pygame.display.quit()
    if driver in HEADLESS_DRIVERS:
        return (
            f"no display: SDL's video driver is {driver!r}, which shows no window (run "
            "python -m boat_gym.play in a desktop session, or with DISPLAY / WAYLAND_DISPLAY "
            "set; for a video without a display use train/record.py)"
        )
    return None


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(
        description="Drive a boat_gym boat with the keyboard and mouse.",
        epilog=CONTROLS,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument(
        "--env", default="boat_gym/Waypoint-v0", help="single-boat env id (default: %(default)s)"
    )
    parser.add_argument(
        "--width", type=int, default=960, help="window width, px, 1-8192 (default: %(default)s)"
    )
    parser.add_argument(
        "--height", type=int, default=540, help="window height, px, 1-8192 (default: %(default)s)"
    )
    parser.add_argument(
        "--sea-state", type=int, default=None, help="WMO sea-state code 0-6 (default: the env's)"
    )
    parser.add_argument("--no-wake", action="store_true", help="switch the wake off")
    parser.add_argument(
        "--seed", type=int, default=0, help="reset seed, an int >= 0 (default: %(default)s)"
    )
    args = parser.parse_args(argv)
    import gymnasium as gym

    from boat_gym.registration import ENV_IDS
    from boat_gym.render.renderer import MAX_IMAGE_SIDE

    for name, v in (("--width", args.width), ("--height", args.height)):
        if not 1 <= v <= MAX_IMAGE_SIDE:
            parser.error(f"{name} must be in [1, {MAX_IMAGE_SIDE}] px, got {v}")
    if args.seed < 0:
        parser.error(f"--seed must be an int >= 0, got {args.seed}")
    if args.sea_state is not None and not 0 <= args.sea_state <= 6:
        parser.error(f"--sea-state must be a WMO sea-state code in [0, 6], got {args.sea_state}")
    if args.env not in ENV_IDS:
        parser.error(
            f"--env must be a single-boat boat_gym id, one of {sorted(ENV_IDS)}; got {args.env!r}"
        )
    problem = display_problem()
    if problem is not None:
        print(f"boat_gym.play: {problem}", file=sys.stderr)
        raise SystemExit(2)
    kwargs = {}
    if args.sea_state is not None:
        kwargs["sea_state"] = args.sea_state
    if args.no_wake:
        kwargs["wake"] = False
    try:
        app = PlayApp(args.env, args.width, args.height, seed=args.seed, **kwargs)
    except (ValueError, TypeError, gym.error.Error) as exc:
        parser.error(str(exc))
    app.run()


if __name__ == "__main__":
    main()
