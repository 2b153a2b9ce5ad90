"""The benchmark scripts refuse bad counts and sizes as usage errors (exit 2,
the option and its range named) before they time or write anything; their
JSON-printing modes print JSON only."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

import _common as C  # noqa: E402


def test_argument_types():
    import argparse

    assert C.COUNT("3") == 3 and C.SEED("0") == 0
    assert C.power_of_two(16, 1024)("64") == 64
    assert C.count_list("2, 4,6") == [2, 4, 6]
    assert C.float_list(0.0, 0.05)("0.04, 0.01") == [0.04, 0.01]
    assert C.float_in(0.0, 1.0, closed_low=True)("0") == 0.0
    assert C.image_side("8192") == 8192
    # the copy of the renderer's limit that parses before Taichi is loaded
    from boat_gym.render.renderer import MAX_IMAGE_SIDE

    assert C.MAX_IMAGE_SIDE == MAX_IMAGE_SIDE
    with pytest.raises(argparse.ArgumentTypeError, match="expected comma-separated integers"):
        C.count_list(" , ")
    for parse, text, match in (
        (C.COUNT, "0", "must be an integer >= 1, got 0"),
        (C.COUNT, "x", "expected an integer >= 1, got 'x'"),
        (C.SEED, "-1", "must be an integer >= 0, got -1"),
        (C.power_of_two(16, 1024), "100", r"must be a power of two in \[16, 1024\], got 100"),
        (C.power_of_two(16, 1024), "2048", "must be a power of two"),
        (C.count_list, "2,0", "must be an integer >= 1, got 0"),
        (C.float_list(0.0, 0.05), "0.01,0.1", r"must be in \(0, 0.05\], got 0.1"),
        (C.float_list(0.0, 0.05), ",", "expected comma-separated numbers"),
        (C.float_in(0.0, 50.0), "-5", r"must be in \(0, 50\], got -5"),
        (C.float_in(0.0, 50.0), "nan", "must be in"),
        (C.image_side, "9000", r"must be an integer in \[1, 8192\] px"),
    ):
        with pytest.raises(argparse.ArgumentTypeError, match=match):
            parse(text)


@pytest.mark.parametrize(
    "argv, match",
    [
        (["bench_ocean.py", "--sizes", "100"], "argument --sizes: must be a power of two"),
        (["bench_ocean.py", "--reps", "0"], "argument --reps: must be an integer >= 1, got 0"),
        (["bench_speed.py", "--rounds", "0"], "argument --rounds: must be an integer >= 1"),
        (["bench_envs.py", "--steps", "-5"], "argument --steps: must be an integer >= 1"),
        (["bench_multi.py", "--sizes", "abc"], "argument --sizes: expected an integer >= 1"),
        (["soak.py", "--single-fraction", "2"], r"argument --single-fraction: must be in \[0, 1\]"),
        (["wake_v.py", "--speeds", "-5"], r"argument --speeds: must be in \(0, 50\]"),
        (["validate.py", "--only", "nope"], r"--only: unknown check\(s\) \['nope'\]; allowed"),
        (["bench_render.py", "--width", "96"], "--width and --height go together"),
        (["bench_rllib.py", "--boats", "0"], "argument --boats: must be an integer >= 1, got 0"),
        (["bench_rllib.py", "--steps", "0"], "argument --steps: must be an integer >= 1, got 0"),
        (
            ["bench_rllib.py", "--env", "nope"],
            r"--env: invalid choice: 'nope' \(choose from 'boat_gym/",
        ),
        (
            ["bench_rllib.py", "--env-kwargs", "[1]"],
            "argument --env-kwargs: expected a JSON object",
        ),
        (["run_all.py", "--arch", "nope"], r"--arch: invalid choice: 'nope' \(choose from 'cpu'"),
        (["run_all.py", "--sizes", "0"], "argument --sizes: must be an integer >= 1, got 0"),
        (
            ["lifecycle.py", "--ids", "nope"],
            r"argument --ids: invalid choice: 'nope' \(choose from 'boat_gym/Waypoint-v0'",
        ),
        (["lifecycle.py", "--ids", ""], r"argument --ids: invalid choice: '' \(choose from"),
        (["lifecycle.py", "--ids"], "argument --ids: expected at least one argument"),
        (["lifecycle.py", "--cycles", "0"], "argument --cycles: must be an integer >= 1, got 0"),
        (["bench_convergence.py", "--dts", "0.01,0"], r"argument --dts: must be in \(0, 0.05\]"),
        (["bench_convergence.py", "--dts", "0.0001"], r"substeps must be an integer in \[1, 50\]"),
        (
            ["bench_convergence.py", "nope=1"],
            "key=value: expected key=value with key dts or a Physi",
        ),
        (["bench_convergence.py", "slam_time=x"], "slam_time: the value must be a Python literal"),
        (["bench_convergence.py", "dts=()"], "dts: expected a non-empty tuple of numbers"),
        (["bench_convergence.py", "rho=5"], r"rho must be in \[500, 1100\]"),
    ],
)
def test_scripts_refuse_bad_counts(argv, match):
    proc = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / argv[0]), *argv[1:]],
        capture_output=True, text=True, cwd=ROOT, timeout=120,
    )  # fmt: skip
    assert proc.returncode == 2, proc.stderr
    assert "usage:" in proc.stderr and "Traceback" not in proc.stderr
    assert __import__("re").search(match, proc.stderr), proc.stderr


def test_rollout_digest_prints_json_only():
    proc = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / "rollout_digest.py")],
        capture_output=True, text=True, cwd=ROOT, timeout=300, env={**__import__("os").environ, "PYTHONPATH": str(ROOT)},
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)  # no banner before it
    assert set(data) >= {"digests", "fingerprint"}
    assert (
        data["fingerprint"]["cpu_flags_sha256"] is None
        or len(data["fingerprint"]["cpu_flags_sha256"]) == 16
    )


def test_bench_multi_quick_keeps_explicit_counts():
    import bench_multi

    plain = bench_multi.parse_args([])
    assert (plain.steps, plain.repeats, plain.worlds) == (200, 3, 16)
    quick = bench_multi.parse_args(["--quick"])
    assert (quick.steps, quick.repeats, quick.worlds) == (50, 1, 4)
    mixed = bench_multi.parse_args(["--quick", "--steps", "7", "--worlds", "9"])
    assert (mixed.steps, mixed.repeats, mixed.worlds) == (7, 1, 9)


def test_bench_multi_counts_launches_over_many_steps(capsys):
    """kernel_launches_per_step is a mean over --steps control steps (it had
    counted one step: 3, or 11 when boats were parked in it, or 17 with a
    reset); kernel_launches_per_world_step is what World.step launches."""
    import bench_multi
    import numpy as np

    from boat_gym import multi
    from boat_gym.multi.evaluate import scripted_policy

    assert (
        bench_multi.main(["--sizes", "2", "--steps", "12", "--repeats", "1", "--worlds", "1"]) == 0
    )
    (row,) = json.loads(capsys.readouterr().out)["results"]
    assert row["launch_count_steps"] == 12
    # checked against a count of the env's own steps: World.step alone, and a
    # whole env step in which no boat ends
    env = multi.parallel_env("crossing", num_boats=2)
    obs, _ = env.reset(seed=0)
    with C.count_kernel_launches() as c:
        for _ in range(4):
            env.world.step()
    world_step = c["n"] / 4
    assert world_step >= 1 and world_step == int(world_step)
    assert row["kernel_launches_per_world_step"] == world_step
    ag = list(env.agents)
    act = scripted_policy(np.stack([obs[x] for x in ag])).astype(np.float32)
    with C.count_kernel_launches() as c:
        env.step(dict(zip(ag, act, strict=True)))
    assert len(env.agents) == 2 and c["n"] == world_step
    assert row["kernel_launches_per_step"] >= world_step
    env.close()


def test_bench_wake_quick_keeps_explicit_runs(capsys):
    import bench_wake

    assert bench_wake.parse_args([]).runs == 15
    assert bench_wake.parse_args(["--quick"]).runs == 5
    assert bench_wake.parse_args(["--quick", "--runs", "3"]).runs == 3
    assert bench_wake.parse_args(["--runs", "3", "--quick"]).runs == 3
    with pytest.raises(SystemExit):
        bench_wake.parse_args(["--help"])
    assert "an explicit --runs is kept" in " ".join(capsys.readouterr().out.split())


def test_bench_convergence_command_line(capsys):
    """--help says what it prints; the docs' dts=(...) form still parses; one
    dt runs and prints the JSON (it had no argparse: a bad key=value was a
    traceback)."""
    import bench_convergence as bc

    with pytest.raises(SystemExit) as exc:
        bc.parse_args(["--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert exc.value.code == 0
    assert "Prints one JSON object" in out and "--dts" in out and "slam_time=None" in out
    a = bc.parse_args(["dts=(0.05, 0.03333333333333333, 0.02, 0.01, 0.005)", "slam_time=None"])
    assert a.dts == (0.05, 0.03333333333333333, 0.02, 0.01, 0.005)
    assert a.physics == {"slam_time": None}
    assert bc.parse_args([]).dts == bc.DTS
    assert bc.main(["--dts", "0.05"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["reference_dt"] == 0.05 and list(data["by_dt"]) == ["0.05"]
    assert data["by_dt"]["0.05"]["top_speed"] > 5


def test_mujoco_hint_names_what_to_install_or_set():
    import bench_render_vs_mujoco as rm

    osmesa = rm.mujoco_hint(
        "NullFunctionError: Attempt to call an undefined function OSMesaCreateContextExt", "osmesa"
    )
    assert "apt install libosmesa6" in osmesa and "MUJOCO_GL=egl" in osmesa
    glfw = rm.mujoco_hint("FatalError: an OpenGL platform library has not been loaded", "")
    assert "MUJOCO_GL=egl" in glfw and "MUJOCO_GL=osmesa" in glfw and "libosmesa6" in glfw
    egl = rm.mujoco_hint("ImportError: Cannot initialize a EGL device display", "egl")
    assert "EGL driver" in egl and "libosmesa6" in egl
    bad = rm.mujoco_hint("RuntimeError: invalid value for environment variable MUJOCO_GL: x", "x")
    assert "MUJOCO_GL must be egl, osmesa or glfw" in bad
    missing = rm.mujoco_hint("DependencyNotInstalled: MuJoCo is not installed, run pip", "")
    assert "pip install mujoco" in missing


def _without_osmesa():
    import ctypes.util
    import importlib.util

    if importlib.util.find_spec("mujoco") is None:
        pytest.skip("no mujoco")
    if ctypes.util.find_library("OSMesa") is not None:
        pytest.skip("OSMesa is installed: MuJoCo's osmesa rendering works here")


def test_halfcheetah_without_osmesa_is_a_reason_and_a_hint():
    """MUJOCO_GL=osmesa without libOSMesa: open_halfcheetah gives the error and
    an install hint, and no 'Exception ignored' tracebacks reach stderr."""
    _without_osmesa()
    code = ("import json, bench_render_vs_mujoco as b; env, err, hint = b.open_halfcheetah(1); "
            "print(json.dumps([env is None, err, hint]))")  # fmt: skip
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT / "benchmarks",
        timeout=120, env={**__import__("os").environ, "MUJOCO_GL": "osmesa"},
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    none, err, hint = json.loads(proc.stdout)
    assert none is True and "OSMesa" in err
    assert "apt install libosmesa6" in hint and "MUJOCO_GL=egl" in hint
    assert "Traceback" not in proc.stderr and "Exception ignored" not in proc.stderr


@pytest.mark.slow
def test_render_vs_mujoco_without_osmesa_prints_json_with_null_mujoco_side():
    _without_osmesa()
    proc = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / "bench_render_vs_mujoco.py"),
         "--rounds", "1", "--steps", "1", "--num-envs", "1"],
        capture_output=True, text=True, cwd=ROOT, timeout=300,
        env={**__import__("os").environ, "MUJOCO_GL": "osmesa", "PYTHONPATH": str(ROOT)},
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    assert data["boat_fps_median"] > 0 and data["pixel_obs"]["frames_per_s"] > 0
    for key in ("halfcheetah_ms_median", "halfcheetah_fps_median", "ratio", "ratio_per_round"):
        assert data[key] is None, key
    assert data["mujoco_gl"] == "osmesa" and "OSMesa" in data["halfcheetah_error"]
    assert "libosmesa6" in data["halfcheetah_hint"]
    assert "hint: MUJOCO_GL=osmesa" in proc.stderr and "Traceback" not in proc.stderr


def test_bench_rllib_quick_keeps_explicit_counts():
    import bench_rllib

    plain = bench_rllib.parse_args([])
    assert (plain.steps, plain.repeats, plain.env_kwargs) == (64, 3, {})
    quick = bench_rllib.parse_args(["--quick"])
    assert (quick.steps, quick.repeats) == (16, 1)
    mixed = bench_rllib.parse_args(
        ["--quick", "--repeats", "5", "--env-kwargs", '{"sea_state": 2}']
    )
    assert (mixed.steps, mixed.repeats, mixed.env_kwargs) == (16, 5, {"sea_state": 2})


def test_bench_rllib_without_ray_says_what_to_install():
    import importlib.util

    if importlib.util.find_spec("ray") is not None:
        pytest.skip("ray is installed")
    proc = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / "bench_rllib.py"), "--quick"],
        capture_output=True, text=True, cwd=ROOT, timeout=120,
    )  # fmt: skip
    assert proc.returncode == 1 and proc.stdout == ""
    assert "pip install 'ray[rllib]'" in proc.stderr and "Traceback" not in proc.stderr
