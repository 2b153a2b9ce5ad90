"""Sea spectra as value objects: Phillips, Pierson-Moskowitz, JONSWAP, with
directional spreading, and sums of them (a wind sea plus a swell).

A :class:`SeaSpectrum` is a directional wave spectrum of deep water. Its
frequency part ``S(omega)`` (m^2 s/rad, one-sided) and its spreading
``D(theta)`` (1/rad, integrating to 1 over a full turn) give the density over
wave number and direction::

    F(k, theta) = S(omega(k)) domega/dk D(theta),   omega = sqrt(g k)

(m^3/rad: the variance of the surface is the integral of F over k and
theta). ``theta`` is the direction the waves travel *towards*, counter-
clockwise from +x (east), as the wind direction of
:mod:`boat_gym.water.spectrum`. Spectral moments ``m_n = int omega^n S``
give ``Hs = 4 sqrt(m0)``; ``Tp`` is the period at the peak of ``S``.

Formulas (DNV-RP-C205, 2019, sec. 3.5):

- **Pierson-Moskowitz**: ``S(w) = 5/16 Hs^2 wp^4 w^-5 exp(-5/4 (wp/w)^4)``;
  from a wind speed U10 the fully developed sea has
  ``Hs = 0.21 U19.5^2 / g`` and ``wp = 0.877 g / U19.5`` (``U19.5 = 1.026 U10``).
- **JONSWAP**: ``S(w) = A S_PM(w) gamma^exp(-(w - wp)^2 / (2 sigma^2 wp^2))``
  with ``sigma = 0.07`` for ``w <= wp`` and ``0.09`` above; ``A`` is
  computed so that the spectrum has exactly the Hs it is given (DNV's
  ``1 - 0.287 ln gamma`` is the approximation of it).
- **Phillips** (Tessendorf; the thesis's): defined over wave vectors,
  ``P(k) = A exp(-1 / (k l)^2) / k^4 cos^2(theta - theta_w)`` for waves
  running downwind, ``l = U^2 / g``, scaled to the PM Hs of the wind.
- **Spreading**: ``"cos2s"`` (Longuet-Higgins / Mitsuyasu)
  ``D = Gamma(s + 1) / (2 sqrt(pi) Gamma(s + 1/2)) cos^(2s)((theta - theta0) / 2)``;
  ``"cos2"``: ``D = 2 / pi cos^2(theta - theta0)`` within 90 degrees of
  ``theta0``.

On the ocean's grid of wave vectors ``k = 2 pi (n, m) / L`` a spectrum gives
each mode its share of the variance, ``F(k, theta) / k (2 pi / L)^2``
(:meth:`SeaSpectrum.grid_variance`); the ocean then scales the grid so that
its variance is exactly ``(Hs / 4)^2``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.special import gammaln

from boat_gym.config import (
    GRAVITY,
    PEAK_PERIOD,
    SEA_STATE,
    WAVE_HEIGHT,
    WIND_DIRECTION,
    WIND_SPEED,
    check_number,
)
from boat_gym.configlang import is_real
from boat_gym.water.spectrum import (
    MIN_PATCH_SIZE,
    PATCH_WAVELENGTHS,
    U195_PER_U10,
    pm_significant_wave_height,
    wave_vectors,
    wind_speed_for_hs,
)
from boat_gym.water.spectrum import peak_wavelength as phillips_peak_wavelength

__all__ = [
    "SeaSpectrum",
    "Spreading",
    "PM_PEAK_COEFFICIENT",
    "SEA_STATE_NAMES",
    "SEA_STATE_HS_BANDS",
    "check_sea_state",
    "sea_state_hs",
    "sea_state_wind_speed",
    "patch_size_for",
]

#: Pierson-Moskowitz peak frequency: wp = PM_PEAK_COEFFICIENT g / U19.5
PM_PEAK_COEFFICIENT = 0.877


def patch_size_for(spectra=(), wind_speeds=(), peak_periods=(), gravity: float = GRAVITY) -> float:
    """The default ocean patch L (m) for seas of these spectra (None entries
    ignored), Phillips seas of these wind speeds (m/s) and spectra of these
    peak periods (s): ``max(MIN_PATCH_SIZE, PATCH_WAVELENGTHS * the longest
    design wavelength)`` (:attr:`SeaSpectrum.design_wavelength`; a wind's is
    its Phillips peak, a period's ``g Tp^2 / (2 pi)``)."""
    lengths = [sp.design_wavelength for sp in spectra if sp is not None]
    lengths += [phillips_peak_wavelength(u, gravity) for u in wind_speeds]
    lengths += [gravity * tp**2 / (2.0 * math.pi) for tp in peak_periods]
    return max([MIN_PATCH_SIZE] + [PATCH_WAVELENGTHS * w for w in lengths])


# ---------------------------------------------------------------- the sea-state table
#: WMO sea-state code -> name
SEA_STATE_NAMES = ("calm", "rippled", "smooth", "slight", "moderate", "rough", "very rough")
#: WMO sea-state code -> (lowest, highest) significant wave height, m
SEA_STATE_HS_BANDS = (
    (0.0, 0.0),
    (0.0, 0.1),
    (0.1, 0.5),
    (0.5, 1.25),
    (1.25, 2.5),
    (2.5, 4.0),
    (4.0, 6.0),
)


def check_sea_state(code) -> int:
    """A WMO sea-state code, an int from 0 to 6 (``boat_gym.config.SEA_STATE``).

    Raises:
        ValueError: naming ``sea_state`` and the allowed range.
    """
    return SEA_STATE.check(code)


def sea_state_hs(code) -> float:
    """Significant wave height (m) at the middle of a WMO sea state's band.

    0 calm 0, 1 rippled 0.05, 2 smooth 0.3, 3 slight 0.875, 4 moderate 1.875,
    5 rough 3.25, 6 very rough 5.0.
    """
    lo, hi = SEA_STATE_HS_BANDS[check_sea_state(code)]
    return 0.5 * (lo + hi)


def sea_state_wind_speed(code, gravity: float = GRAVITY) -> float:
    """U10 (m/s) whose fully developed PM sea has the Hs of :func:`sea_state_hs`.

    0: 0, 1: 1.49, 2: 3.65, 3: 6.23, 4: 9.12, 5: 12.0, 6: 14.9 m/s.
    """
    return wind_speed_for_hs(sea_state_hs(code), gravity)


_SPREADINGS = ("cos2s", "cos2", "none")

#: the keys of each spectrum in a ``sea`` mapping (besides ``spectrum`` and ``swell``)
_SEA_KEYS = (
    ("jonswap", ("hs", "tp", "gamma", "direction", "spreading")),
    ("pm", ("hs", "tp", "wind_speed", "direction", "spreading")),
    ("phillips", ("wind_speed", "direction", "against_wind", "hs")),
)


#: the params each kind of SeaSpectrum needs
_PARAM_KEYS = {
    "phillips": ("wind_speed", "hs", "against_wind"),
    "pm": ("hs", "tp"),
    "jonswap": ("hs", "tp", "gamma"),
    "sum": (),
}


@dataclass(frozen=True)
class Spreading:
    """Directional spreading about a mean direction.

    kind: ``"cos2s"`` (``s`` its exponent, > 0; larger is narrower),
    ``"cos2"``, or ``"none"`` (long-crested: all energy along ``direction``;
    on a grid the nearest directions take it).
    direction: mean direction of travel, rad (from +x towards +y).
    """

    kind: str = "cos2s"
    s: float = 10.0
    direction: float = 0.0

    def __post_init__(self):
        if self.kind not in _SPREADINGS:
            raise ValueError(f"spreading must be one of {list(_SPREADINGS)}, got {self.kind!r}")
        object.__setattr__(
            self, "s", check_number("spreading exponent s", self.s, 0.0, 1e4, lo_open=True)
        )
        object.__setattr__(self, "direction", WIND_DIRECTION.check(self.direction, "direction"))

    def density(self, theta) -> np.ndarray:
        """D(theta), 1/rad (integrates to 1 over a turn; ``"none"`` is
        approximated by cos-2s with s = 1e4)."""
        d = np.asarray(theta, dtype=np.float64) - self.direction
        if self.kind == "cos2":
            c = np.cos(d)
            return np.where(c > 0.0, 2.0 / math.pi * c * c, 0.0)
        s = self.s if self.kind == "cos2s" else 1e4
        log_c = gammaln(s + 1.0) - gammaln(s + 0.5) - math.log(2.0 * math.sqrt(math.pi))
        c = np.abs(np.cos(0.5 * d))
        with np.errstate(divide="ignore"):
            return np.exp(log_c + 2.0 * s * np.log(c))

    def mean_direction_and_width(self, n: int = 4096) -> tuple[float, float]:
        """Circular mean direction (rad) and circular spread
        ``sqrt(2 (1 - |<e^{i theta}>|))`` (rad) of D, by quadrature."""
        th = np.linspace(-math.pi, math.pi, n, endpoint=False) + self.direction
        d = self.density(th)
        z = np.sum(d * np.exp(1j * th)) / np.sum(d)
        return float(np.angle(z)), float(math.sqrt(2.0 * max(0.0, 1.0 - abs(z))))


@dataclass(frozen=True)
class SeaSpectrum:
    """A directional deep-water wave spectrum (see the module docstring).

    Build one with :meth:`phillips`, :meth:`pierson_moskowitz`,
    :meth:`jonswap` or :meth:`sum`; ``a + b`` sums two spectra.

    kind: ``"phillips"``, ``"pm"``, ``"jonswap"`` or ``"sum"``.
    params: the constructor's values (SI units): ``wind_speed``, ``hs`` and
        ``against_wind`` (Phillips), ``hs`` and ``tp`` (PM), and ``gamma``
        (JONSWAP); none for a sum.
    parts: the summed spectra (``kind == "sum"``), all of one ``gravity``.

    Built directly, the fields are checked (ValueError naming the field; a
    part or spreading of the wrong class is a TypeError).
    """

    kind: str
    params: dict = field(default_factory=dict)
    spreading: Spreading = field(default_factory=Spreading)
    parts: tuple = ()
    gravity: float = GRAVITY

    def __post_init__(self):
        if self.kind not in _PARAM_KEYS:
            raise ValueError(
                f"SeaSpectrum kind must be one of {sorted(_PARAM_KEYS)}, got {self.kind!r}"
            )
        if not isinstance(self.params, dict):
            raise ValueError(f"SeaSpectrum params must be a dict, got {self.params!r}")
        missing = sorted(set(_PARAM_KEYS[self.kind]) - set(self.params))
        if missing:
            raise ValueError(
                f"SeaSpectrum params of a {self.kind!r} spectrum need {list(_PARAM_KEYS[self.kind])}, "
                f"missing {missing}"
            )
        for k in _PARAM_KEYS[self.kind]:
            v = self.params[k]
            if not is_real(v) or not math.isfinite(v):
                raise ValueError(f"SeaSpectrum params[{k!r}] must be a finite number, got {v!r}")
        if not isinstance(self.spreading, Spreading):
            raise TypeError(
                f"SeaSpectrum spreading must be a Spreading, got {type(self.spreading).__name__}"
            )
        check_number("gravity", self.gravity, 0.0, 100.0, "m/s^2", lo_open=True)
        if self.kind == "sum":
            if not isinstance(self.parts, tuple) or not self.parts:
                raise ValueError("a SeaSpectrum sum needs a tuple of one or more parts")
            for p in self.parts:
                if not isinstance(p, SeaSpectrum) or p.kind == "sum":
                    raise TypeError(
                        "the parts of a SeaSpectrum sum must be single SeaSpectrum "
                        f"spectra, got {p!r}"
                    )
            gravities = sorted({p.gravity for p in self.parts} | {self.gravity})
            if len(gravities) > 1:
                raise ValueError(
                    f"the parts of a SeaSpectrum sum must share one gravity, got {gravities} m/s^2"
                )
        elif self.parts:
            raise ValueError(f"a {self.kind!r} SeaSpectrum has no parts, got {self.parts!r}")

    # ------------------------------------------------------------ constructors
    @classmethod
    def pierson_moskowitz(
        cls,
        hs: float | None = None,
        tp: float | None = None,
        wind_speed: float | None = None,
        direction: float = 0.0,
        spreading: str = "cos2s",
        s: float = 10.0,
        gravity: float = GRAVITY,
    ) -> SeaSpectrum:
        """A Pierson-Moskowitz sea: by ``hs`` (m) and ``tp`` (s), or fully
        developed by ``wind_speed`` (U10, m/s), which sets both."""
        g = check_number("gravity", gravity, 0.0, 100.0, "m/s^2", lo_open=True)
        if wind_speed is not None:
            if hs is not None or tp is not None:
                raise ValueError("give either wind_speed or hs and tp, not both")
            u = WIND_SPEED.check(wind_speed)
            if u == 0.0:
                raise ValueError("wind_speed of a Pierson-Moskowitz sea must be > 0 m/s, got 0")
            hs = pm_significant_wave_height(u, g)
            tp = 2.0 * math.pi / (PM_PEAK_COEFFICIENT * g / (U195_PER_U10 * u))
        if hs is None or tp is None:
            raise ValueError("a Pierson-Moskowitz spectrum needs hs and tp (or wind_speed)")
        return cls(
            "pm",
            {
                "hs": WAVE_HEIGHT.check(hs),
                "tp": PEAK_PERIOD.check(tp),
            },
            Spreading(spreading, s, direction),
            gravity=g,
        )

    @classmethod
    def jonswap(
        cls,
        hs: float,
        tp: float,
        gamma: float = 3.3,
        direction: float = 0.0,
        spreading: str = "cos2s",
        s: float = 10.0,
        gravity: float = GRAVITY,
    ) -> SeaSpectrum:
        """A JONSWAP sea of significant wave height ``hs`` (m), peak period
        ``tp`` (s) and peak enhancement ``gamma`` (1 .. 7; 1 is PM)."""
        return cls(
            "jonswap",
            {
                "hs": WAVE_HEIGHT.check(hs),
                "tp": PEAK_PERIOD.check(tp),
                "gamma": check_number("gamma", gamma, 1.0, 7.0),
            },
            Spreading(spreading, s, direction),
            gravity=check_number("gravity", gravity, 0.0, 100.0, "m/s^2", lo_open=True),
        )

    @classmethod
    def phillips(
        cls,
        wind_speed: float,
        direction: float = 0.0,
        against_wind: float = 0.0,
        hs: float | None = None,
        gravity: float = GRAVITY,
    ) -> SeaSpectrum:
        """The thesis's Phillips spectrum for a wind of ``wind_speed`` (U10,
        m/s) blowing towards ``direction`` (rad), scaled to the PM ``hs`` of
        that wind unless ``hs`` (m) is given; ``against_wind`` (0 .. 1) is
        the fraction of energy kept by waves running upwind."""
        g = check_number("gravity", gravity, 0.0, 100.0, "m/s^2", lo_open=True)
        u = WIND_SPEED.check(wind_speed)
        if u == 0.0:
            raise ValueError("wind_speed of a Phillips sea must be > 0 m/s, got 0")
        if hs is None:
            hs = pm_significant_wave_height(u, g)
        return cls(
            "phillips",
            {
                "wind_speed": u,
                "hs": WAVE_HEIGHT.check(hs),
                "against_wind": check_number("against_wind", against_wind, 0.0, 1.0),
            },
            Spreading("cos2", 1.0, direction),
            gravity=g,
        )

    @classmethod
    def from_sea_state(
        cls,
        sea_state: int,
        direction: float = 0.0,
        against_wind: float = 0.0,
        gravity: float = GRAVITY,
    ) -> SeaSpectrum | None:
        """The sea of a WMO sea-state code (the one place a code becomes
        waves): the Phillips spectrum of the wind whose fully developed PM sea
        has the middle Hs of the code's band (:func:`sea_state_wind_speed`),
        holding exactly that Hs (:func:`sea_state_hs`). None for code 0, calm
        water."""
        hs = sea_state_hs(sea_state)
        if hs == 0.0:
            return None
        return cls.phillips(
            wind_speed_for_hs(hs, gravity), direction, against_wind, hs=hs, gravity=gravity
        )

    @classmethod
    def sum(cls, *parts: SeaSpectrum) -> SeaSpectrum:
        """The sum of spectra (for example a wind sea and a swell from
        another direction): their variances add. The parts must share one
        ``gravity`` (ValueError)."""
        flat = []
        for p in parts:
            if not isinstance(p, SeaSpectrum):
                raise TypeError(f"SeaSpectrum.sum takes SeaSpectrum parts, got {type(p).__name__}")
            flat.extend(p.parts if p.kind == "sum" else (p,))
        if not flat:
            raise ValueError("SeaSpectrum.sum needs at least one part")
        # one gravity for the parts: checked by the constructor
        return cls("sum", {}, Spreading(), tuple(flat), flat[0].gravity)

    @classmethod
    def from_dict(cls, data: dict, gravity: float = GRAVITY) -> SeaSpectrum:
        """A spectrum from a mapping, as the envs' ``sea=`` keyword takes it::

            {"spectrum": "jonswap", "hs": 2.0, "tp": 7.5, "gamma": 3.3,
             "direction": 0.5, "spreading": 10,
             "swell": {"spectrum": "pm", "hs": 1.0, "tp": 12.0, "direction": 2.0}}

        ``spectrum``: ``"jonswap"``, ``"pm"`` (Pierson-Moskowitz) or
        ``"phillips"``. ``hs`` m, ``tp`` s, ``gamma`` (JONSWAP), ``wind_speed``
        m/s (PM instead of hs and tp; Phillips), ``direction`` rad (where the
        waves travel towards), ``spreading``: the cos-2s exponent s (a number
        > 0), ``"cos2"`` or ``"none"`` (long-crested), ``against_wind``
        (Phillips); ``swell``: a second mapping, summed.

        Raises:
            ValueError: an unknown key (named, with the allowed ones) or value.
        """
        if not isinstance(data, dict):
            raise ValueError(f"sea must be a mapping (spectrum, hs, tp, ...), got {data!r}")
        kind = data.get("spectrum")
        allowed = dict(_SEA_KEYS)
        if kind not in allowed:
            raise ValueError(f"sea spectrum must be one of {sorted(allowed)}, got {kind!r}")
        unknown = sorted(set(data) - set(allowed[kind]) - {"spectrum", "swell"})
        if unknown:
            raise ValueError(
                f"unknown sea key(s) {unknown} for spectrum {kind!r}; allowed: "
                f"{sorted(set(allowed[kind]) | {'spectrum', 'swell'})}"
            )
        kw = {k: v for k, v in data.items() if k not in ("spectrum", "swell", "spreading")}
        if kind != "phillips":
            spread = data.get("spreading", 10.0)
            if isinstance(spread, str):
                kw["spreading"] = spread
            else:
                kw["spreading"], kw["s"] = "cos2s", spread
        build = {"jonswap": cls.jonswap, "pm": cls.pierson_moskowitz, "phillips": cls.phillips}
        try:
            out = build[kind](gravity=gravity, **kw)
        except (ValueError, TypeError) as e:
            raise ValueError(f"sea ({kind}): {e}") from None
        if data.get("swell") is not None:
            out = out + cls.from_dict(data["swell"], gravity)
        return out

    def __add__(self, other: SeaSpectrum) -> SeaSpectrum:
        return SeaSpectrum.sum(self, other)

    # ------------------------------------------------------------ densities
    def _shape(self, omega: np.ndarray) -> np.ndarray:
        """The unscaled frequency shape of a single spectrum."""
        w = np.maximum(np.asarray(omega, dtype=np.float64), 1e-9)
        if self.kind == "phillips":
            # P(k) dkx dky = P k dk dtheta; with k = w^2 / g, dk = 2 w / g dw
            g = self.gravity
            u = self.params["wind_speed"]
            k = w * w / g
            ell = u * u / g
            return np.exp(-1.0 / (k * ell) ** 2) / k**4 * k * (2.0 * w / g)
        wp = 2.0 * math.pi / self.params["tp"]
        pm = w**-5 * np.exp(-1.25 * (wp / w) ** 4)
        if self.kind == "pm":
            return pm
        sigma = np.where(w <= wp, 0.07, 0.09)
        return pm * self.params["gamma"] ** np.exp(-((w - wp) ** 2) / (2 * sigma**2 * wp**2))

    def _omega_grid(self) -> np.ndarray:
        if self.kind == "phillips":
            u = self.params["wind_speed"]
            wp = math.sqrt(self.gravity / (math.sqrt(2.0) * u * u / self.gravity))
        else:
            wp = 2.0 * math.pi / self.params["tp"]
        return np.linspace(0.05 * wp, 20.0 * wp, 20000)

    def _scale(self) -> float:
        """Factor on :meth:`_shape` that gives the spectrum its Hs."""
        cached = self.__dict__.get("_scale_cache")
        if cached is None:
            w = self._omega_grid()
            m0 = np.trapezoid(self._shape(w), w)
            cached = (self.params["hs"] / 4.0) ** 2 / m0
            object.__setattr__(self, "_scale_cache", cached)
        return cached

    def frequency_density(self, omega) -> np.ndarray:
        """S(omega), m^2 s/rad, one-sided (omega in rad/s)."""
        if self.kind == "sum":
            return sum(p.frequency_density(omega) for p in self.parts)
        return self._scale() * self._shape(omega)

    def _directional(self, omega: np.ndarray, theta: np.ndarray) -> np.ndarray:
        """S(omega) D(theta) of a single spectrum (Phillips keeps its upwind fraction)."""
        d = self.spreading.density(theta)
        if self.kind == "phillips":
            c = np.cos(np.asarray(theta) - self.spreading.direction)
            a = self.params["against_wind"]
            d = 2.0 / math.pi * c * c * np.where(c >= 0.0, 1.0, a) / (1.0 + a)
        return self.frequency_density(omega) * d

    def density(self, k, theta) -> np.ndarray:
        """F(k, theta) = S(omega) domega/dk D(theta), m^3/rad, at wave numbers
        ``k`` (rad/m) and directions of travel ``theta`` (rad)."""
        k = np.maximum(np.asarray(k, dtype=np.float64), 1e-12)
        theta = np.asarray(theta, dtype=np.float64)
        g = self.gravity
        w = np.sqrt(g * k)
        dwdk = 0.5 * g / w
        if self.kind == "sum":
            return sum(p._directional(w, theta) for p in self.parts) * dwdk
        return self._directional(w, theta) * dwdk

    # ------------------------------------------------------------ figures
    def moment(self, n: int) -> float:
        """Spectral moment m_n = int omega^n S(omega) domega (m^2 (rad/s)^n)."""
        parts = self.parts if self.kind == "sum" else (self,)
        total = 0.0
        for p in parts:
            w = p._omega_grid()
            total += float(np.trapezoid(w**n * p.frequency_density(w), w))
        return total

    @property
    def hs(self) -> float:
        """Significant wave height 4 sqrt(m0), m."""
        if self.kind == "sum":
            return 4.0 * math.sqrt(sum((p.hs / 4.0) ** 2 for p in self.parts))
        return float(self.params["hs"])

    @property
    def tp(self) -> float:
        """Peak period, s: the period at the maximum of S(omega)."""
        parts = self.parts if self.kind == "sum" else (self,)
        w = np.concatenate([p._omega_grid() for p in parts])
        w.sort()
        return float(2.0 * math.pi / w[np.argmax(self.frequency_density(w))])

    @property
    def peak_wavelength(self) -> float:
        """Deep-water wavelength at the peak period, g Tp^2 / (2 pi), m."""
        return self.gravity * self.tp**2 / (2.0 * math.pi)

    @property
    def design_wavelength(self) -> float:
        """The wavelength (m) a default ocean patch holds
        ``spectrum.PATCH_WAVELENGTHS`` of: :attr:`peak_wavelength`; for a
        Phillips sea the peak of P(k), ``2 pi sqrt(2) U^2 / g``
        (:func:`boat_gym.water.spectrum.peak_wavelength`); the longest of a sum's."""
        if self.kind == "sum":
            return max(p.design_wavelength for p in self.parts)
        if self.kind == "phillips":
            return phillips_peak_wavelength(self.params["wind_speed"], self.gravity)
        return self.peak_wavelength

    @property
    def mean_direction(self) -> float:
        """Direction of travel of the energy (circular mean over the spectrum), rad."""
        parts = self.parts if self.kind == "sum" else (self,)
        z = sum(
            (p.hs / 4.0) ** 2 * np.exp(1j * p.spreading.mean_direction_and_width()[0])
            for p in parts
        )
        return float(np.angle(z))

    # ------------------------------------------------------------ on a grid
    def grid_variance(self, n: int, patch_size: float) -> np.ndarray:
        """``(N, N)`` float64, natural FFT order: the variance each wave vector
        of an N x N grid over an L x L patch stands for (half of it for the
        pair of waves along +-k that the ocean's h0(k) terms hold), zero at
        k = 0 and on the Nyquist row and column. Its sum (over k and -k) is
        the part of m0 the grid resolves."""
        kx, ky = wave_vectors(n, patch_size)
        k = np.hypot(kx, ky)
        theta = np.arctan2(ky, kx)
        dk = 2.0 * math.pi / patch_size
        with np.errstate(divide="ignore", invalid="ignore"):
            p = 0.5 * self.density(k, theta) / np.maximum(k, 1e-12) * dk * dk
        p[0, 0] = 0.0
        p[n // 2, :] = 0.0
        p[:, n // 2] = 0.0
        return np.nan_to_num(p, nan=0.0, posinf=0.0)
