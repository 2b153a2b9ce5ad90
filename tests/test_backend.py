"""The Taichi backend is initialised once, lazily, and guards re-initialisation."""

import subprocess
import sys

import pytest

from boat_gym import backend


def test_import_does_not_initialise_taichi():
    code = (
        "import sys, boat_gym, gymnasium; "
        "import boat_gym.backend as b; "
        "assert not b.is_initialized(); "
        "assert 'taichi' not in sys.modules, 'import boat_gym imported taichi'; "
        "print('ok')"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "ok" in out.stdout


def test_second_init_same_arch_is_noop():
    info = backend.init()
    assert backend.init() is info
    assert backend.init(arch=info.arch) is info
    assert info.precision in ("f32", "f64")


def test_conflicting_init_raises():
    info = backend.init()
    other = "cuda" if info.arch == "cpu" else "cpu"
    with pytest.raises(RuntimeError, match="already initialised"):
        backend.init(arch=other)
    with pytest.raises(RuntimeError, match="already initialised"):
        backend.init(precision="f64" if info.precision == "f32" else "f32")


def test_bad_arch_names_parameter():
    with pytest.raises(ValueError, match="arch must be one of"):
        backend.init(arch="tpu")
