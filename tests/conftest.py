"""Session-wide Taichi runtime: initialised once, on the arch given by --arch."""

import pytest


def pytest_addoption(parser):
    parser.addoption("--arch", default="cpu", help="Taichi arch for the tests: cpu, gpu, cuda")


@pytest.fixture(scope="session", autouse=True)
def taichi_backend(request):
    from boat_gym import backend

    arch = request.config.getoption("--arch")
    try:
        info = backend.init(arch=arch)
    except RuntimeError as exc:  # pragma: no cover - only without the device
        pytest.skip(f"arch {arch} unavailable: {exc}")
    return info
