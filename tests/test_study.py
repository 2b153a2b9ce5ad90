"""The parameter-study scripts (benchmarks/study/*.py) in their quick modes:
each writes its PNGs and a JSON with the expected keys and finite values."""

from __future__ import annotations

import importlib.util
import json
import math
import sys
from pathlib import Path

import pytest

pytest.importorskip("matplotlib")

ROOT = Path(__file__).resolve().parents[1]
STUDY = ROOT / "benchmarks" / "study"

#: script -> {key its JSON must have (nested: "a.b"): keys of each of its rows}
SIGHTS = ["hs_measured", "tp_measured", "heave_rms", "pitch_rms_deg", "roll_rms_deg"]
MANOEUVRE = ["top_speed", "turning_diameter", "drift_angle_deg"]
WAKE = ["angle_deg", "mach_deg", "ms_per_step", "particles"]
EXPECTED = {
    "sea_state": {"rows": SIGHTS + ["slams_per_minute"]},
    "rao": {"part1.box.heave_rao": [], "part1.box.roll_rao": [], "part1.box.natural.heave": [],
            "wigley.rows": ["heave", "pitch"], "wigley.journee1992.heave": []},
    "drag": {"coefficient_sweep": MANOEUVRE, "falloff_sweep": MANOEUVRE},
    "slamming": {"grid": ["peak_accel_g", "p99_accel_g"], "slamming_off.peak_accel_g": []},
    "wake": {"sweeps.radius": WAKE, "sweeps.speed": WAKE, "sweeps.capacity": WAKE,
             "kelvin_deg": []},
    "convergence": {"ocean": ["advance_ms_per_world", "buoyancy_error", "pitch_moment_error"],
                    "substeps": ["step_ms", "error"], "hull": ["step_ms", "error", "triangles"]},
    "buoyancy": {"rows": ["drift_velocity", "full_vector", "final_y"]},
    "training": {"tasks": [], "without_learning_curve": []},
}  # fmt: skip


def _load(name: str):
    path = STUDY / f"{name}.py"
    spec = importlib.util.spec_from_file_location(f"study_{name}", path)
    mod = importlib.util.module_from_spec(spec)
    sys.path.insert(0, str(STUDY))
    spec.loader.exec_module(mod)
    return mod


def _get(d, dotted: str):
    for part in dotted.split("."):
        d = d[part]
    return d


def _numbers(obj, where=""):
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from _numbers(v, f"{where}.{k}")
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from _numbers(v, f"{where}[{i}]")
    elif isinstance(obj, (int, float)) and not isinstance(obj, bool):
        yield where, obj
    elif obj is None:
        yield where, float("nan")


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    data = {}
    for name in EXPECTED:
        _load(name).main(["--quick", "--out", str(out)])
        data[name] = json.loads((out / f"{name}.json").read_text())
    return out, data


@pytest.mark.parametrize("name", list(EXPECTED))
def test_quick_mode_writes_png_and_json(results, name):
    out, data = results
    d = data[name]
    assert d["study"] == name and d["quick"] is True
    assert d["figures"], "no figure written"
    for fig in d["figures"]:
        p = out / fig
        assert p.suffix == ".png" and p.stat().st_size > 5000
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for key, row_keys in EXPECTED[name].items():
        v = _get(d, key)
        assert v is not None, key
        if row_keys:
            assert isinstance(v, list) and v, key
            for r in v:
                missing = set(row_keys) - set(r)
                assert not missing, (name, key, missing)
    bad = [(w, v) for w, v in _numbers(d) if not math.isfinite(v)]
    assert not bad, bad


def test_analytic_marks(results):
    _, data = results
    # Kelvin's wedge: asin(1/3)
    assert data["wake"]["kelvin_deg"] == pytest.approx(19.4712, abs=1e-3)
    # box 4 x 2 x 1 m, 2000 kg: heave natural frequency sqrt(rho g L B / m)
    nat = data["rao"]["part1"]["box"]["natural"]
    assert nat["heave"] == pytest.approx(math.sqrt(1000 * 9.81 * 8.0 / 2000.0), rel=1e-3)
    # a 15 m wave over a 4 m box: the box follows it (quasi-static heave ~ 1)
    rao = data["rao"]["part1"]["box"]
    assert rao["omega"][0] == 2.0 and 0.85 < rao["heave_rao"][0] < 1.1
    # the measured series read back from the data file, 6 wave lengths
    assert len(data["rao"]["wigley"]["journee1992"]["heave"]) == 6


def test_run_all_quick_section(tmp_path):
    """benchmarks/run_all.py writes its table, JSON and plots (one cheap section)."""
    spec = importlib.util.spec_from_file_location("run_all", ROOT / "benchmarks" / "run_all.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    res = mod.main(["--quick", "--only", "ocean", "--out", str(tmp_path)])
    saved = json.loads((tmp_path / "run_all.json").read_text())
    assert [r["N"] for r in saved["ocean"]["rows"]] == [64, 128, 256]
    assert all(
        r["ocean_advance_ms"] > 0 and r["numpy_fft_2x_ms"] > 0 for r in saved["ocean"]["rows"]
    )
    assert "run_all_water.png" in res["figures"] and (tmp_path / "run_all_water.png").exists()
    assert "| ocean | N = 64 |" in mod.table(res)


def test_train_seeds_quick_keeps_each_seeds_files_and_training_draws_their_band(tmp_path):
    """train_seeds --quick trains two seeds and keeps their files; training.py's
    reader puts them on common bins with the median inside the seeds' range."""
    mod = _load("train_seeds")
    d = mod.main(["--quick", "--out", str(tmp_path)])
    assert [r["seed"] for r in d["runs"]] == [0, 1]
    assert all(r["num_timesteps"] >= 2048 for r in d["runs"])
    kept = tmp_path / "train_seeds_curves" / "waypoint"
    for s in (0, 1):
        for name in ("learning_curve.csv", "train_stats.json", "eval.json"):
            assert (kept / f"seed_{s}" / name).is_file(), (s, name)
        ev = json.loads((kept / f"seed_{s}" / "eval.json").read_text())
        assert ev["episodes"] == 4 and 0.0 <= ev["success_rate"] <= 1.0
    # a band from hand-made curves: seed 0 always fails, seed 1 always succeeds
    for s, ok in ((0, 0), (1, 1)):
        rows = "\n".join(f"{t},1.0,100,{ok},x" for t in range(100, 2001, 100))
        (kept / f"seed_{s}" / "learning_curve.csv").write_text(
            "timesteps,return,length,success,reason\n" + rows + "\n"
        )
    band = _load("training")._seed_curves(kept, bins=10)
    assert band["seeds"] == [0, 1] and len(band["timesteps"]) == 10
    assert band["low"] == [0.0] * 10 and band["high"] == [1.0] * 10
    assert band["median"] == [0.5] * 10


@pytest.mark.parametrize(
    "name, argv, match",
    [
        ("buoyancy", ["--arch", "nope"], r"argument --arch: invalid choice: 'nope' \(choose from 'cpu'"),
        ("wake", ["--out", str(ROOT / "README.md")], "--out: .*README.md exists and is not a folder"),
        ("training", ["--models", str(ROOT / "no_such_folder")], "--models: .*no_such_folder is not a folder"),
        ("train_seeds", ["--tasks", "nope"], r"argument --tasks: invalid choice: 'nope' \(choose from .*'waypoint'"),
        ("train_seeds", ["--tasks", ""], "argument --tasks: invalid choice: ''"),
        ("train_seeds", ["--tasks"], "argument --tasks: expected at least one argument"),
        ("train_seeds", ["--tasks", "waypoint", "waypoint"], r"--tasks: \['waypoint'\] given more than once"),
        ("train_seeds", ["--timesteps", "0"], r"argument --timesteps: must be in \[1, inf\], got 0"),
        ("train_seeds", ["--seeds", "-1"], "argument --seeds: must be an integer >= 0, got -1"),
        ("train_seeds", ["--seeds", "2", "2"], r"--seeds: \[2\] given more than once"),
        ("train_seeds", ["--jobs", "0"], "argument --jobs: must be an integer >= 1, got 0"),
        ("train_seeds", ["--eval-episodes", "0"], "argument --eval-episodes: must be an integer >= 1"),
    ],
)  # fmt: skip
def test_bad_arguments_are_usage_errors(name, argv, match, capsys, monkeypatch):
    """Bad arguments are usage errors naming the argument and what it allows
    (they had been tracebacks from backend.init, os.listdir or a ValueError),
    before anything runs or is written."""
    import re

    from cli_helpers import usage_error

    mod = _load(name)

    def ran(*args, **kwargs):
        pytest.fail(f"{name} {argv} ran instead of refusing its arguments")

    for attr in ("run", "run_all", "run_quick", "read"):  # no training, no study run
        if hasattr(mod, attr):
            monkeypatch.setattr(mod, attr, ran)
    err = usage_error(mod.main, argv, capsys)
    assert re.search(match, " ".join(err.split())), err


def test_training_help_lists_models(capsys):
    with pytest.raises(SystemExit) as exc:
        _load("training").main(["--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert "--models" in out and "--quick" in out and "--arch" in out


def test_train_seeds_quick_defaults_to_the_quick_folder(tmp_path, monkeypatch):
    """train_seeds --quick without --out writes under runs/results_quick, as
    the other studies do (it had written into the shipped docs/img/results)."""
    mod = _load("train_seeds")
    quick, full = tmp_path / "quick", tmp_path / "full"
    monkeypatch.setattr(mod.C, "QUICK_OUT", quick)
    monkeypatch.setattr(mod.C, "DEFAULT_OUT", full)
    monkeypatch.setattr(mod, "run_quick", lambda out: {"runs": [], "budget": 0, "seeds": []})
    mod.main(["--quick"])
    assert json.loads((quick / "train_seeds.json").read_text())["quick"] is True
    assert not full.exists()
