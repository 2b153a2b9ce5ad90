"""boat_gym/Waypoint-v1: Waypoint on a rough sea with a current, scored by
time, propulsive energy and slamming; -v0 unchanged."""

import gymnasium as gym
import numpy as np
import pytest

import boat_gym  # noqa: F401
from boat_gym.baselines import TASK_GAINS, make_baseline
from boat_gym.registration import WAYPOINT_V1

CALM = dict(sea_state=0, wake=False)


def test_v1_defaults_over_v0():
    v0 = gym.make("boat_gym/Waypoint-v0").unwrapped.spec_cfg
    v1 = gym.make("boat_gym/Waypoint-v1").unwrapped.spec_cfg
    assert v0.sea.sea_state == 4 and v1.sea.sea_state == WAYPOINT_V1["sea_state"] == 5
    assert v0.task.energy_cost == 0.0 and v0.task.slamming_weight == 0.0
    assert (
        v1.task.energy_cost == 0.1
        and v1.task.arrival_bonus == 25.0
        and v1.task.slamming_weight == 0.5
    )
    assert v1.task.time_cost == 0.1 and v0.task.time_cost == 0.01
    assert v1.task.throttle_change_cost == 0.5 and v0.task.throttle_change_cost == 0.0
    assert tuple(v1.randomization.current_speed) == (0.3, 1.0)
    assert tuple(v0.randomization.current_speed) == (0.0, 0.0)


def test_v1_has_crossflow_drag_and_keywords_merge_into_its_defaults():
    assert gym.make("boat_gym/Waypoint-v0").unwrapped.spec_cfg.physics.crossflow_drag == 0.0
    v1 = gym.make("boat_gym/Waypoint-v1").unwrapped.spec_cfg
    assert v1.physics.crossflow_drag == WAYPOINT_V1["physics"]["crossflow_drag"] == 0.6
    # a physics / randomization keyword adds to the id's section, it does not replace it
    c = gym.make(
        "boat_gym/Waypoint-v1", physics={"dt": 0.02}, randomization={"mass_scale": (0.9, 1.1)}
    ).unwrapped.spec_cfg
    assert c.physics.dt == 0.02 and c.physics.crossflow_drag == 0.6
    assert tuple(c.randomization.current_speed) == (0.3, 1.0)
    assert tuple(c.randomization.mass_scale) == (0.9, 1.1)
    # and overrides what it names, in the native vector env too
    venv = gym.make_vec(
        "boat_gym/Waypoint-v1",
        num_envs=2,
        vectorization_mode="vector_entry_point",
        physics={"crossflow_drag": 0.0},
    )
    assert venv.unwrapped.spec_cfg.physics.crossflow_drag == 0.0
    venv.close()
    with pytest.raises(ValueError, match="env_defaults"):
        gym.make("boat_gym/Waypoint-v1", env_defaults=3)


def test_v1_draws_a_current_in_its_range():
    venv = gym.make_vec(
        "boat_gym/Waypoint-v1", num_envs=8, vectorization_mode="vector_entry_point", **CALM
    )
    venv.reset(seed=3)
    cur = venv.unwrapped.core.world.boat_params()["current"]
    speed = np.linalg.norm(cur, axis=1)
    assert np.all((speed >= 0.3 - 1e-9) & (speed <= 1.0 + 1e-9))
    # random directions: not all the same
    assert np.ptp(np.arctan2(cur[:, 1], cur[:, 0])) > 0.5
    venv.close()


def test_energy_is_the_propulsive_work_and_matches_thrust_times_speed():
    env = gym.make("boat_gym/Waypoint-v1", leg_min=400.0, leg_max=400.0, area_radius=1000.0,
                   **CALM)  # fmt: skip
    env.reset(seed=0, options={"current": (0.0, 0.0)})
    dt = env.unwrapped.spec_cfg.physics.control_dt
    thrust_max = env.unwrapped.spec_cfg.boat.thrust_max
    energy, steps = 0.0, []
    for _ in range(400):  # 40 s: the boat reaches its top speed
        obs, r, term, trunc, info = env.step(np.array([1.0, 0.0], np.float32))
        assert not (term or trunc)
        work = abs(float(np.dot(info["forces"]["thrust"][:2], info["velocity"][:2])))
        energy += work * dt * 1e-3
        terms = sum(v for k, v in info.items() if k.startswith("reward_"))
        assert r == pytest.approx(terms, abs=1e-9)
        assert info["reward_energy"] == pytest.approx(-0.1 * work * dt * 1e-3, rel=1e-9, abs=1e-12)
        steps.append((work, float(np.hypot(*info["velocity"][:2]))))
    assert info["energy"] == pytest.approx(energy, rel=1e-9)
    # at the top speed the engine's power is its full thrust times the speed
    work, speed = steps[-1]
    assert speed > 5.0
    assert work == pytest.approx(thrust_max * speed, rel=0.03)
    env.close()


def test_v1_energy_counts_the_speed_through_the_water():
    """Drifting with the current at zero throttle costs no energy; pushing
    against it costs the thrust times the speed through the water."""
    env = gym.make("boat_gym/Waypoint-v1", **CALM)
    env.reset(seed=0, options={"current": (1.0, 0.0)})
    for _ in range(30):
        obs, r, term, trunc, info = env.step(np.array([0.0, 0.0], np.float32))
    assert info["energy"] == pytest.approx(0.0, abs=1e-6)
    assert info["reward_energy"] == 0.0
    assert np.hypot(*info["velocity"][:2]) > 0.2  # the current carries it along (0.39 m/s)
    # under full throttle in the same current, each step's charge is the
    # thrust times the velocity through the water (over ground less the
    # current), which differs from the thrust times the speed over ground
    current = np.array([1.0, 0.0])
    env.reset(seed=0, options={"current": tuple(current)})
    dt = env.unwrapped.spec_cfg.physics.control_dt
    energy, gap = 0.0, 0.0
    for _ in range(30):
        obs, r, term, trunc, info = env.step(np.array([1.0, 0.0], np.float32))
        assert not (term or trunc)
        thrust, v = info["forces"]["thrust"][:2], info["velocity"][:2]
        work = abs(float(np.dot(thrust, v - current))) * dt * 1e-3  # kJ
        over_ground = abs(float(np.dot(thrust, v))) * dt * 1e-3
        assert info["reward_energy"] == pytest.approx(-0.1 * work, rel=1e-9, abs=1e-12)
        energy += work
        gap = max(gap, abs(work - over_ground))
    assert info["energy"] == pytest.approx(energy, rel=1e-9)
    assert gap > 0.05  # kJ per step: the current's share is not negligible
    env.close()


def test_v0_rewards_have_no_energy_or_slamming_cost():
    env = gym.make("boat_gym/Waypoint-v0")
    env.reset(seed=0)
    for _ in range(20):
        obs, r, term, trunc, info = env.step(np.array([1.0, 0.0], np.float32))
    assert info["reward_energy"] == 0.0 and info["reward_slamming"] == 0.0
    assert info["energy"] > 0.0  # measured, not charged
    env.close()


def test_v1_slamming_cost_is_the_normalised_slamming_force():
    env = gym.make("boat_gym/Waypoint-v1")
    env.reset(seed=0)
    mg = env.unwrapped.core.world.boat_mass()[0] * 9.81
    seen = 0
    for _ in range(60):
        obs, r, term, trunc, info = env.step(np.array([1.0, 0.0], np.float32))
        slam = np.linalg.norm(info["forces"]["slamming"]) / mg
        assert info["reward_slamming"] == pytest.approx(-0.5 * slam, rel=1e-3, abs=1e-9)
        seen += slam > 0
        if term or trunc:
            break
    assert seen > 0  # full ahead on a WMO 5 sea slams
    env.close()


def test_v1_baseline_is_los_with_its_tuned_cruise_speed():
    ctrl = make_baseline("baseline", "boat_gym/Waypoint-v1")
    assert ctrl.name == "los" and ctrl.waypoint_mode
    assert ctrl.config.cruise_speed == TASK_GAINS["boat_gym/Waypoint-v1"]["cruise_speed"]
    assert make_baseline("los", "boat_gym/Waypoint-v0").config.cruise_speed == 12.0
    # explicit gains win over the task's
    assert (
        make_baseline("baseline", "boat_gym/Waypoint-v1", cruise_speed=3.0).config.cruise_speed
        == 3.0
    )


def test_v1_braking_with_the_engine_costs_energy():
    """Full astern while running ahead is work the engine does: charged, not free."""
    env = gym.make("boat_gym/Waypoint-v1", leg_min=400.0, leg_max=400.0, area_radius=1000.0,
                   **CALM)  # fmt: skip
    env.reset(seed=0, options={"current": (0.0, 0.0)})
    for _ in range(150):
        env.step(np.array([1.0, 0.0], np.float32))
    costs = []
    for _ in range(20):
        obs, r, term, trunc, info = env.step(np.array([-1.0, 0.0], np.float32))
        along = float(np.dot(info["forces"]["thrust"][:2], info["velocity"][:2]))
        if along < 0.0:  # thrust astern, boat still running ahead
            costs.append(info["reward_energy"])
    assert costs and all(c < 0.0 for c in costs)
    env.close()


def test_v1_throttle_change_cost_charges_swings_not_settings():
    """-throttle_change_cost x |change of the applied throttle|: the slew-rate
    limited ramp to full ahead costs its change, holding full ahead nothing,
    and swinging to astern costs again; -v0 charges nothing."""
    env = gym.make("boat_gym/Waypoint-v1", **CALM)
    obs, _ = env.reset(seed=2)
    prev, costs = float(obs[17]), []
    for a in [1.0] * 8 + [-1.0] * 12:
        obs, *_, info = env.step(np.array([a, 0.0], np.float32))
        th = float(obs[17])
        assert info["reward_throttle_change"] == pytest.approx(-0.5 * abs(th - prev), abs=1e-6)
        costs.append(info["reward_throttle_change"])
        prev = th
    # ramp 0 -> 1 (0.5), hold (0), ramp 1 -> -1 (1.0)
    assert sum(costs[:8]) == pytest.approx(-0.5, abs=1e-6)
    assert costs[6:8] == [pytest.approx(0.0, abs=1e-12)] * 2
    assert sum(costs[8:]) == pytest.approx(-1.0, abs=1e-6)
    env.close()
    v0 = gym.make("boat_gym/Waypoint-v0", **CALM)
    v0.reset(seed=2)
    for a in (1.0, -1.0):
        info = v0.step(np.array([a, 0.0], np.float32))[4]
        assert info["reward_throttle_change"] == 0.0
    v0.close()


def test_sternway_cost_charges_running_stern_first_only():
    """-sternway_cost x max(-u, 0), u the forward speed through the water:
    nothing running ahead, the sternway's speed backing; 0 by default."""
    env = gym.make("boat_gym/Waypoint-v0", sternway_cost=2.0, **CALM)
    env.reset(seed=3)
    seen = {"ahead": 0, "astern": 0}
    for a in [-1.0] * 40 + [1.0] * 40:
        obs, *_, info = env.step(np.array([a, 0.0], np.float32))
        u = float(obs[0])  # body-frame forward speed (no current: through the water)
        assert info["reward_sternway"] == pytest.approx(-2.0 * max(-u, 0.0), abs=1e-5)
        seen["ahead" if u > 0.1 else "astern" if u < -0.1 else "ahead"] += 1
    assert seen["astern"] > 10 and seen["ahead"] > 10
    env.close()
    v0 = gym.make("boat_gym/Waypoint-v0", **CALM)
    v0.reset(seed=3)
    for _ in range(40):
        info = v0.step(np.array([-1.0, 0.0], np.float32))[4]
        assert info["reward_sternway"] == 0.0
    v0.close()


def test_braking_cost_charges_astern_throttle_while_making_headway_only():
    """-braking_cost x max(-throttle, 0) x max(u, 0): nothing at full ahead,
    the astern throttle times the headway while braking, nothing once the
    boat backs; 0 by default."""
    env = gym.make("boat_gym/Waypoint-v0", braking_cost=0.5, **CALM)
    env.reset(seed=4)
    seen = {"ahead": 0, "braking": 0, "backing": 0}
    for a in [1.0] * 40 + [-1.0] * 140:
        obs, *_, info = env.step(np.array([a, 0.0], np.float32))
        u, throttle = float(obs[0]), float(obs[17])  # through the water (no current)
        expected = -0.5 * max(-throttle, 0.0) * max(u, 0.0)
        assert info["reward_braking"] == pytest.approx(expected, abs=1e-5)
        if throttle >= 0.0:
            seen["ahead"] += 1
            assert info["reward_braking"] == 0.0
        elif u > 0.1:
            seen["braking"] += 1
            assert info["reward_braking"] < 0.0
        elif u < -0.1:
            seen["backing"] += 1
            assert info["reward_braking"] == 0.0
    assert seen["ahead"] > 10 and seen["braking"] > 5 and seen["backing"] > 5, seen
    env.close()
    v0 = gym.make("boat_gym/Waypoint-v0", **CALM)
    v0.reset(seed=4)
    for a in [1.0] * 30 + [-1.0] * 30:
        info = v0.step(np.array([a, 0.0], np.float32))[4]
        assert info["reward_braking"] == 0.0
    v0.close()


def test_policy_behaviour_tells_stern_first_running_from_forward_running():
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))
    from policy_behaviour import behaviour

    ctrl = make_baseline("baseline", "boat_gym/Waypoint-v1")
    fwd = behaviour(ctrl.act, "boat_gym/Waypoint-v1", 1, 10000, ctrl.reset)
    assert fwd["astern_share"] == 0.0 and fwd["episodes_stern_first"] == 0
    assert fwd["drift_mean_deg"] < 45.0
    back = behaviour(lambda o: np.array([-1.0, 0.0]), "boat_gym/Waypoint-v1", 1, 10000)
    assert back["astern_share"] == 1.0 and back["episodes_stern_first_over_20pct"] == 1
    assert back["drift_mean_deg"] > 120.0


@pytest.mark.parametrize("task", ["PathFollow", "StationKeeping", "Seakeeping"])
def test_other_v1_ids_are_their_v0_task_on_the_marine_physics(task):
    """Nothing but the physics differs (and Seakeeping-v1's error costs)."""
    from boat_gym.config import PhysicsConfig
    from boat_gym.registration import MARINE_PHYSICS

    v0 = gym.make(f"boat_gym/{task}-v0").unwrapped.spec_cfg
    v1 = gym.make(f"boat_gym/{task}-v1").unwrapped.spec_cfg
    assert v1.physics == PhysicsConfig(**{**vars(v0.physics), **MARINE_PHYSICS})
    assert v1.physics.crossflow_drag == 0.6 and v1.physics.transom_drag == 1.0
    assert v0.physics.crossflow_drag == 0.0 and v0.physics.transom_drag == 0.0
    extra = {"speed_error_cost": 0.25, "course_error_cost": 0.5} if task == "Seakeeping" else {}
    assert vars(v1.task) == vars(v0.task) | extra  # Seakeeping-v1 adds the errors' linear costs
    assert v1.sea == v0.sea and v1.randomization == v0.randomization
    assert WAYPOINT_V1["physics"] == MARINE_PHYSICS
