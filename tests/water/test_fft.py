"""The Taichi Stockham FFT against numpy.fft (the analytic DFT to f32 rounding)."""

import numpy as np
import pytest

from boat_gym import backend
from boat_gym.water import fft

# f32 rounding of a length-N^2 transform: ~1e-7 * sqrt(log2 N); f64 runs are far below
TOL = 1e-5


def _rel(a, b):
    return np.linalg.norm(a - b) / np.linalg.norm(b)


@pytest.mark.parametrize("n", [16, 32, 64, 128, 256, 512])
def test_ifft2_equals_numpy(n):
    rng = np.random.default_rng(n)
    x = rng.standard_normal((2, n, n)) + 1j * rng.standard_normal((2, n, n))
    assert _rel(fft.ifft2(x), np.fft.ifft2(x)) < TOL


def test_fft2_and_norms_equal_numpy():
    rng = np.random.default_rng(7)
    x = rng.standard_normal((3, 32, 32)) + 1j * rng.standard_normal((3, 32, 32))
    for norm in ("backward", "forward", "ortho"):
        assert _rel(fft.fft2(x, norm=norm), np.fft.fft2(x, norm=norm)) < TOL
        assert _rel(fft.ifft2(x, norm=norm), np.fft.ifft2(x, norm=norm)) < TOL


def test_input_not_modified_and_batch_shape_kept():
    x = (np.arange(2 * 16 * 16).reshape(1, 2, 16, 16) % 5).astype(np.complex64)
    before = x.copy()
    y = fft.ifft2(x)
    assert y.shape == x.shape
    np.testing.assert_array_equal(x, before)


def test_single_mode_is_exact_exponential():
    """One delta at wave number (3, 5): ifft2 is exp(2 pi i (3 x + 5 y) / N)."""
    n = 64
    x = np.zeros((n, n), complex)
    x[3, 5] = 1.0
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    expect = np.exp(2j * np.pi * (3 * i + 5 * j) / n)
    np.testing.assert_allclose(fft.ifft2(x, norm="forward"), expect, atol=1e-5)


def test_hermitian_input_gives_real_output():
    n = 128
    rng = np.random.default_rng(3)
    x = rng.standard_normal((n, n)) + 1j * rng.standard_normal((n, n))
    x = x + np.conj(np.roll(np.flip(x, (0, 1)), 1, (0, 1)))  # X(-k) = conj X(k)
    y = fft.ifft2(x, norm="forward")
    tol = 2e-6 if backend.active().precision == "f32" else 1e-12
    assert np.max(np.abs(y.imag)) < tol * np.max(np.abs(y.real))


def test_stage_plan():
    assert fft.radices(4) == (4, 4)
    assert fft.radices(7) == (2, 4, 4, 4)
    assert fft.radices(10) == (4,) * 5
    tw = fft.twiddle_table(8)
    np.testing.assert_allclose(tw[2], [0.0, 1.0], atol=1e-15)


@pytest.mark.parametrize("n", [8, 24, 2048, 100, 16.0, "64", True])
def test_bad_size_raises(n):
    with pytest.raises(ValueError, match="power of two from 16 to 1024"):
        fft.check_size(n)


def test_bad_shape_raises():
    with pytest.raises(ValueError, match="N"):
        fft.ifft2(np.zeros((16, 32), complex))
    with pytest.raises(ValueError, match="power of two"):
        fft.ifft2(np.zeros((12, 12), complex))
    with pytest.raises(ValueError, match="norm"):
        fft.ifft2(np.zeros((16, 16), complex), norm="bad")
