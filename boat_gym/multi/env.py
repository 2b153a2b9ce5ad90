"""PettingZoo ParallelEnv: several boats on one simulated sea."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
from pettingzoo import ParallelEnv
from pettingzoo.utils.conversions import parallel_to_aec_wrapper

from boat_gym.envs.base import validate_actions
from boat_gym.envs.env import numeric_actions
from boat_gym.multi.core import MultiCore, check_reset_options, check_seed, make_spec
from boat_gym.world import check_count

__all__ = ["MultiBoatParallelEnv", "MultiBoatAECEnv"]

#: default truncation length per task (control steps)
MAX_CYCLES = {"crossing": 400, "race": 700}
#: the reset option PettingZoo's API tests (``parallel_api_test``,
#: ``api_test``) pass to see that reset takes ``options``: ignored with a
#: warning; any other unknown key raises
API_TEST_OPTION = "options"


class MultiBoatParallelEnv(ParallelEnv):
    """
    ## Description

    K boats (agents ``boat_0`` .. ``boat_{K-1}``) on one sea: one
    :class:`boat_gym.world.World` with one FFT ocean and one pool of wake
    particles, so every boat's wake acts on every hull, stepped in one set of
    kernel launches. The tasks (``task=``):

    * ``"crossing"`` (K = 2-6, :class:`boat_gym.multi.crossing.CrossingTask`):
      the boats come in pairs whose goals make them meet head-on, cross at
      45-135 deg or overtake (the overtaken boat has ``overtaken_thrust`` of
      the thrust); an odd boat crosses the meeting area alone. Each boat
      drives to its own goal.
    * ``"race"`` (K = 1-8, :class:`boat_gym.multi.race.RaceTask`): the boats
      start abreast ``start_spacing`` m apart and race round ``num_buoys``
      buoys to the finish at the start line. Close together they sail in
      each other's wakes: the wave particles act on the hull through the
      hull-water forces (heave, roll, drag; no reward term), so choosing a
      line out of, or riding, the others' wakes is part of the race.

    ## Action Space

    Per agent, the single-agent space: ``Box(-1, 1, (2,), float32)``
    ``[throttle, rudder]`` (rudder +1 turns the bow to port), or
    ``Discrete(15)`` with ``action_type="discrete"``. ``step`` takes an
    action for every agent in ``env.agents`` (ValueError naming the missing
    ones, or the agent whose action is invalid).

    ## Observation Space

    Per agent ``Box(-inf, inf, (D,), float32)``:

    | idx | observation | unit |
    |-----|-------------|------|
    | 0-11 | own state as in the single-agent tasks: body velocities u, v, w, rates p, q, r, sin/cos of roll, pitch, heading | m/s, rad/s, - |
    | 12-14 | crossing: goal in the body frame (x forward, y port), distance | m |
    | 12-17 | race: next buoy x, y, distance; the buoy after it x, y (0 at the finish); fraction of the course done | m, - |
    | next 2 | applied throttle and rudder | - |
    | then 7 per neighbour | the ``num_neighbors`` nearest other boats in ``sensor_range`` (nearest first): relative position and velocity in the own heading frame, sin/cos of their heading minus the own, mask (1 = a boat, 0 = padding, all zeros); with ``neighbor_cpa``, 2 more: the time to the predicted closest point of approach at the present velocities (clipped to [0, ``cpa_horizon``]; 0 for an opening pair) and the distance at it | m, m/s, -, s, m |

    D = 12 + 3 + 2 + f n (crossing), 12 + 6 + 2 + f n (race); n = 3 by default, f = 7
    (9 with ``neighbor_cpa``).

    ## Rewards

    Per agent and step, each term also in ``infos[agent]["reward_<term>"]``:
    ``progress`` (m towards the goal or next buoy x ``progress_weight``),
    ``arrival`` (``arrival_bonus`` at the goal / a buoy), ``collision``
    (``-collision_penalty`` on hull contact), ``cpa`` (``-cpa_weight (1 -
    dcpa / safe_distance)`` per other boat whose predicted closest point of
    approach within ``cpa_horizon`` s is under ``safe_distance``),
    ``action`` (``-action_cost |a|^2``), ``time`` (``-time_cost``),
    ``failure`` (``-failure_penalty`` on capsize, leaving ``area_radius``, a
    physics blow-up). Crossing adds ``colregs``: per resolved encounter
    ``+colregs_bonus`` when the boat kept its rule, ``-colregs_penalty``
    when it broke it (rules 13-17, :mod:`boat_gym.multi.colregs`). Race adds
    ``finish``: ``finish_bonus + rank_bonus (K - rank) / (K - 1)``.

    ## Starting State

    Crossing: every boat level at its floating height at its start, heading
    for its goal, at ``initial_speed``. Race: abreast 5 m behind the start
    line, heading for the first buoy, at rest. ``reset(options=...)`` takes
    the single-agent randomisation options and explicit scenarios
    (crossing: ``starts``, ``headings``, ``goals``, ``speeds``, ``thrust``;
    race: ``buoys``; another task's key raises ValueError). Starts, goals and
    buoys lie within ``area_radius``, speeds in ``initial_speed``'s declared
    range, crossing starts at least ``min_separation`` apart; ``seed`` is
    None or an int >= 0.

    ## Episode End

    An agent terminates on reaching its goal / the finish
    (``infos[agent]["is_success"]``), on hull contact with another boat
    (both are terminated, ``termination_reason = "collision"``: contact is
    the overlap of the hulls' oriented bounding boxes,
    :mod:`boat_gym.multi.collision`; no contact impulse is applied, the
    boats leave the sea), capsizing, leaving the area or a physics blow-up
    (``"capsized"``, ``"out_of_area"``, ``"physics_error"``). A finished
    agent's boat is parked far away, engine off. All agents are truncated
    after ``max_cycles`` steps (crossing 400, race 700: 40 / 70 s).
    ``step`` before ``reset`` raises ``gymnasium.error.ResetNeeded``, and so
    does ``step`` with actions once every agent is done; ``step({})`` then
    returns empty dicts and simulates nothing (SuperSuit's ``black_death_v3``
    makes that call).

    ## Arguments

    ``task`` (``"crossing"``, ``"race"``), ``num_boats`` (K),
    ``render_mode`` (``"rgb_array"``: one frame of all boats, each hull in
    its own colour, with their wakes and the goals or buoys),
    ``max_cycles``, ``config`` (YAML) and every single-agent keyword (sea,
    boat, ``physics``, ``randomization``, ``action_type``, render size) plus
    the task's (:class:`~boat_gym.multi.crossing.CrossingConfig`,
    :class:`~boat_gym.multi.race.RaceConfig`).
    """

    metadata = {
        "render_modes": ["rgb_array"],
        "name": "boat_gym_multi_v0",
        "render_fps": 10,
        "is_parallelizable": True,
    }

    def __init__(
        self,
        task: str = "crossing",
        num_boats: int = 4,
        render_mode: str | None = None,
        max_cycles: int | None = None,
        config=None,
        **kwargs,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}"
            )
        if isinstance(num_boats, bool) or not isinstance(num_boats, (int, np.integer)):
            raise ValueError(f"num_boats must be an integer, got {num_boats!r}")
        self._init_args = dict(
            task=task, num_boats=num_boats, render_mode=render_mode, max_cycles=max_cycles,
            config=config, **kwargs,
        )  # fmt: skip
        spec = make_spec(task, config, **kwargs)
        self.max_cycles = check_count(
            "max_cycles", max_cycles if max_cycles is not None else MAX_CYCLES[task]
        )
        self.core = MultiCore(task, 1, int(num_boats), spec)
        self.spec_cfg = spec
        self.task_name = task
        self.render_mode = render_mode
        self.metadata = dict(
            self.metadata,
            name=f"boat_gym_multi_{task}_v0",
            render_fps=round(1.0 / spec.physics.control_dt),
        )
        self.possible_agents = [f"boat_{k}" for k in range(self.core.K)]
        self.agents: list[str] = []
        self._was_reset = False
        self._index = {a: k for k, a in enumerate(self.possible_agents)}
        self._cycles = 0
        discrete = spec.options.action_type == "discrete"
        self._obs_spaces = {
            a: gym.spaces.Box(-np.inf, np.inf, (self.core.obs_dim,), np.float32)
            for a in self.possible_agents
        }
        self._act_spaces = {
            a: gym.spaces.Discrete(15) if discrete else gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
            for a in self.possible_agents
        }

    def __reduce__(self):
        """Pickling (SuperSuit's vector constructors copy envs so) gives a
        fresh env made with the same arguments; the simulation state (Taichi
        arrays) is not copied."""
        return (_rebuild, (self._init_args,))

    def observation_space(self, agent):
        return self._obs_spaces[agent]

    def action_space(self, agent):
        return self._act_spaces[agent]

    @property
    def world(self):
        return self.core.world

    @property
    def task(self):
        return self.core.task

    def reset(self, seed: int | None = None, options: dict | None = None):
        self.core.world  # noqa: B018  (raises if closed)
        if isinstance(options, dict) and API_TEST_OPTION in options:
            warnings.warn(
                f"reset option {API_TEST_OPTION!r} (PettingZoo's API test) ignored", stacklevel=2
            )
            options = {k: v for k, v in options.items() if k != API_TEST_OPTION}
        # ValueError on a typo or another task's option, before the seed is used
        options = check_reset_options(options, self.task_name)
        seed = check_seed(seed)
        # a reset that fails part way (a bad scenario value) leaves no episode to step
        self._was_reset, self.agents = False, []
        if seed is not None:
            self.core.seed([seed])
        self.core.reset_worlds([0], options)
        self.agents = list(self.possible_agents)
        self._was_reset = True
        self._cycles = 0
        obs = self.core.observations()
        infos = self._infos(self.core.zero_terms(), np.zeros(self.core.B, dtype=np.int64))
        return {a: obs[k] for a, k in self._index.items()}, infos

    def check_action(self, agent: str, action) -> np.ndarray:
        """``agent``'s action as ``[throttle, rudder]`` (float64), or
        ValueError naming the agent and its action space."""
        t = self.spec_cfg.options.action_type
        try:
            act = numeric_actions(action, t, self._act_spaces[agent])
            return validate_actions(act, t, 1)[0]
        except ValueError as exc:
            raise ValueError(f"agent {agent!r}: {exc}") from None

    def step(self, actions: dict):
        self.core.world  # noqa: B018  (raises if closed)
        if not self._was_reset:
            raise gym.error.ResetNeeded("Cannot call step() before reset(): call reset() first")
        if not isinstance(actions, dict):
            raise TypeError(f"actions must be a dict agent -> action, got {type(actions).__name__}")
        if not self.agents:
            if actions:
                raise gym.error.ResetNeeded(
                    f"the episode is over (every agent terminated or truncated), got actions "
                    f"for {sorted(actions, key=str)}: call reset() first"
                )
            # SuperSuit's black_death_v3 steps an env whose agents all ended
            # in one step once more, with no actions: nothing is simulated
            return {}, {}, {}, {}, {}
        unknown = sorted(set(actions) - set(self.agents), key=str)
        if unknown:
            raise ValueError(
                f"actions for agents not in the episode: {unknown}; live: {self.agents}"
            )
        a = np.zeros((self.core.B, 2))
        for agent, act in actions.items():
            a[self._index[agent]] = self.check_action(agent, act)
        missing = [ag for ag in self.agents if ag not in actions]
        if missing:
            raise ValueError(
                f"actions missing for live agent(s) {missing}: step() takes an action for "
                f"every agent in env.agents ({self.agents})"
            )
        live = list(self.agents)
        obs, reward, terms, success, done, reason = self.core.step(a)
        self._cycles += 1
        trunc = self._cycles >= self.max_cycles
        infos_all = self._infos(terms, reason)
        out_obs, rew, term, tr, infos = {}, {}, {}, {}, {}
        for agent in live:
            k = self._index[agent]
            out_obs[agent] = obs[k]
            rew[agent] = float(reward[k])
            term[agent] = bool(done[k])
            tr[agent] = bool(trunc and not done[k])
            infos[agent] = infos_all[agent]
        self.agents = [ag for ag in live if not (term[ag] or tr[ag])]
        return out_obs, rew, term, tr, infos

    def _infos(self, terms, reason) -> dict:
        info = self.core.infos(terms, reason)
        out = {}
        for agent, k in self._index.items():
            d = {}
            for key, v in info.items():
                x = v[k]
                d[key] = (
                    x.item()
                    if isinstance(x, np.generic)
                    else (x.copy() if isinstance(x, np.ndarray) else x)
                )
            out[agent] = d
        return out

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        o = self.spec_cfg.options
        return self.core.render_frame(0, o.render_width, o.render_height)

    def close(self) -> None:
        self.core.close()


def _rebuild(args: dict) -> MultiBoatParallelEnv:
    return MultiBoatParallelEnv(**args)


class MultiBoatAECEnv(parallel_to_aec_wrapper):
    """The AEC form of a :class:`MultiBoatParallelEnv` (PettingZoo's
    ``parallel_to_aec`` wrapper), which checks each agent's action at that
    agent's own ``step()`` (ValueError naming it), not when the last agent's
    step runs the parallel step."""

    def step(self, action) -> None:
        agent = self.agent_selection
        if not (self.terminations[agent] or self.truncations[agent]):
            self.env.check_action(agent, action)
        super().step(action)
