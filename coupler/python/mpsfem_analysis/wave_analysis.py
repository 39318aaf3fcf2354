"""Regular-wave analysis of level-gauge records and the piston-wavemaker theory they are checked against.

Conventions (used everywhere in this module, the plots and `./mpsfem study waves`):

- x is the distance from the paddle's rest face, increasing towards the far end of the tank; t is the
  solver's time; eta is the free-surface elevation above the still water level [m].
- A harmonic fit writes the first harmonic as A1 cos(w t - phase): `phase` [rad] is the phase *lag* of the
  crest behind t = 0 (the crest passes at w t = phase). A progressive linear wave eta = H/2 cos(k x - w t)
  has phase = k x at gauge x (mod 2 pi), so a numerical wave that travels too slowly has phase > k x.
- The two-gauge separation writes eta(x, t) = Re{(Z_I e^{-i k x} + Z_R e^{+i k x}) e^{i w t}}: Z_I the
  incident wave (travelling to +x, away from the paddle), Z_R the reflected one (travelling back to the
  paddle); the reflection coefficient is |Z_R| / |Z_I|.

Samples may be unevenly spaced (adaptive time steps): every least-squares fit weights each sample by the
time it stands for (trapezoid weights), so a burst of short steps during a splash does not dominate.
"""

from __future__ import annotations

import functools
import json
import math
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import tomli_w
from mpsfem_launch.scene import FLUID_SOLVERS

GRAVITY = 9.81
# The theory's one owner is the solver's (fluid-mps/src/wave_theory.cpp, the depth rule in scene.cpp): asked here.
FLUID = FLUID_SOLVERS["mps"][0]


@functools.lru_cache(maxsize=256)
def _ask_solver(*arguments: str) -> dict:
    """`mpsfem-fluid wave-theory ARGUMENTS` read as JSON (wave_theory_report.hpp)."""
    try:
        done = subprocess.run([FLUID, "wave-theory", *arguments], capture_output=True, text=True, timeout=60)
    except FileNotFoundError:
        raise RuntimeError(f"wave theory: {FLUID} is not built (./mpsfem setup)") from None
    if done.returncode != 0:
        raise ValueError(done.stderr.strip() or f"{FLUID} wave-theory {' '.join(arguments)}: exit {done.returncode}")
    return json.loads(done.stdout)


def _theory(period: float, depth: float, height: float = 0.0, gravity: float = GRAVITY) -> dict:
    return _ask_solver("--period", repr(float(period)), "--depth", repr(float(depth)), "--height", repr(float(height)),
                       "--gravity", repr(float(gravity)))


# ----------------------------------------------------------------------------------------------------------
# Theory (the solver's): dispersion relation, Biesel's transfer function, Stokes second order, the piston's wave.

def wavenumber(period: float, depth: float, gravity: float = GRAVITY) -> float:
    """k [1/m] with (2 pi / T)^2 = g k tanh(k d)."""
    return _theory(period, depth, gravity=gravity)["wavenumber"]


@dataclass
class PistonWave:
    """The wave a piston wavemaker makes, from linear (Biesel) and second-order Stokes theory.

    The paddle moves as X(t) = f(t) S/2 sin(w t), f the fade-in (1 - cos(pi t / t_r))/2 for t < t_r
    (t_r = ramp_periods T) and 1 after (fluid-mps/src/wave_theory.cpp). Linear wavemaker theory (Dean &
    Dalrymple, section 6.3) with u(0, z, t) = X'(t) = S/2 w cos(w t): the progressive mode's potential is
    phi = A cosh(k(z + d)) sin(k x - w t) with A > 0 (its horizontal velocity at x = 0, A k cosh(k(z+d))
    cos(w t), carries the projection of the uniform paddle velocity onto cosh(k(z + d)), which is positive;
    the evanescent modes decay within about a depth of the paddle). The surface elevation
    eta = -(1/g) d(phi)/dt at z = 0 = (A w cosh(kd) / g) cos(k x - w t), so

        eta_1(x, t) = H/2 cos(k x - w t),   H = S (H/S)_Biesel:

    a crest leaves the paddle when it passes its rest position moving forward (w t = 0 mod 2 pi), and
    crests travel at the phase speed c = w / k (from w^2 = g k tanh(kd)). The fade-in is an envelope: it
    travels at the group speed c_g, so with the ramp eta_1 = f(t - x / c_g) H/2 cos(k x - w t) (0 before the
    front, t < x / c_g). The second-order Stokes elevation adds the bound harmonic

        eta_2(x, t) = f(t - x / c_g)^2 A2 cos(2 (k x - w t)),   A2 = (k H^2 / 16)(3 coth^3 kd - coth kd),

    which sharpens crests and flattens troughs. (A first-order paddle also makes a free second harmonic
    travelling at its own speed, which this theory leaves out; `second_order = true` in [wavemaker] is
    Madsen's correction that suppresses it.) k, c, c_g, H/S, S and A2 are the solver's (`mpsfem-fluid
    wave-theory`), asked once per wave.
    """

    height: float        # H [m], crest to trough
    period: float        # T [s]
    depth: float         # d [m]
    ramp_periods: float = 2.0
    gravity: float = GRAVITY

    @property
    def _solved(self) -> dict:
        return _theory(self.period, self.depth, self.height, self.gravity)

    @property
    def omega(self) -> float:
        return 2 * math.pi / self.period

    @property
    def k(self) -> float:
        return self._solved["wavenumber"]

    @property
    def phase_speed(self) -> float:
        return self._solved["phase_speed"]

    @property
    def group_speed(self) -> float:
        return self._solved["group_speed"]

    @property
    def wavelength(self) -> float:
        return self._solved["wavelength"]

    @property
    def height_per_stroke(self) -> float:
        """Biesel's H / S: 4 sinh^2(kd) / (sinh 2kd + 2kd)."""
        return self._solved["height_per_stroke"]

    @property
    def stroke(self) -> float:
        return self._solved["stroke"]

    @property
    def second_harmonic(self) -> float:
        return self._solved["stokes_second_harmonic"]

    def envelope(self, t: np.ndarray) -> np.ndarray:
        ramp = self.ramp_periods * self.period
        t = np.asarray(t, dtype=float)
        if ramp <= 0:
            return (t >= 0).astype(float)
        return np.where(t <= 0, 0.0, np.where(t >= ramp, 1.0, 0.5 * (1 - np.cos(math.pi * np.clip(t, 0, ramp) / ramp))))

    def linear(self, x: float, t: np.ndarray) -> np.ndarray:
        """eta_1(x, t) = f(t - x/c_g) H/2 cos(k x - w t)."""
        t = np.asarray(t, dtype=float)
        return self.envelope(t - x / self.group_speed) * self.height / 2 * np.cos(self.k * x - self.omega * t)

    def stokes(self, x: float, t: np.ndarray) -> np.ndarray:
        """eta_1 + f(t - x/c_g)^2 A2 cos(2 (k x - w t))."""
        t = np.asarray(t, dtype=float)
        f = self.envelope(t - x / self.group_speed)
        theta = self.k * x - self.omega * t
        return f * self.height / 2 * np.cos(theta) + f**2 * self.second_harmonic * np.cos(2 * theta)

    def full_amplitude_from(self, x: float) -> float:
        """The time from which the gauge at x sees the fully faded-in wave: t_r + x / c_g."""
        return self.ramp_periods * self.period + x / self.group_speed


def wave_from_case(case: dict) -> PistonWave | None:
    """The [wavemaker] of a case (fluid-mps/CASE.md) as the solver reads it: its depth (by default the top of the
    highest water block that touches the paddle and the bottom) and the case's gravity; None without one."""
    if not case.get("wavemaker"):
        return None
    solved = _theory_of_case(tomli_w.dumps(case))
    return PistonWave(solved["height"], solved["period"], solved["depth"], solved["ramp_periods"], solved["gravity"])


@functools.lru_cache(maxsize=64)
def _theory_of_case(case_text: str) -> dict:
    with tempfile.TemporaryDirectory() as folder:
        case_file = Path(folder) / "case.toml"
        case_file.write_text(case_text)
        return _ask_solver.__wrapped__("--case", str(case_file))


# ----------------------------------------------------------------------------------------------------------
# Analysis of a record.

def sample_weights(t: np.ndarray) -> np.ndarray:
    """Trapezoid weights: the time each sample stands for."""
    t = np.asarray(t, dtype=float)
    if len(t) < 2:
        return np.ones_like(t)
    d = np.diff(t)
    w = np.empty_like(t)
    w[0], w[-1] = d[0] / 2, d[-1] / 2
    w[1:-1] = (d[:-1] + d[1:]) / 2
    return w


@dataclass
class HarmonicFit:
    mean: float              # a0 [m]
    amplitude: float         # |A1| [m]
    phase: float             # rad, in (-pi, pi]: the first harmonic is |A1| cos(w t - phase)
    second_amplitude: float  # |A2| [m]
    second_phase: float      # rad: the second harmonic is |A2| cos(2 w t - second_phase)
    rms_residual: float      # [m], of the fit over the window
    samples: int
    complex_amplitude: complex  # C1 = a1 - i b1: the first harmonic is Re{C1 e^{i w t}}

    @property
    def height(self) -> float:
        """Wave height of the first harmonic, 2 |A1|."""
        return 2 * self.amplitude


def fit_harmonics(t, eta, period: float, window: tuple[float, float] | None = None) -> HarmonicFit:
    """Weighted least squares of eta = a0 + a1 cos wt + b1 sin wt + a2 cos 2wt + b2 sin 2wt over the window
    [t0, t1] (default: the whole record). The window should span a whole number of periods."""
    t, eta = np.asarray(t, dtype=float), np.asarray(eta, dtype=float)
    if window is not None:
        inside = (t >= window[0]) & (t <= window[1])
        t, eta = t[inside], eta[inside]
    if len(t) < 5:
        raise ValueError(f"fit_harmonics: {len(t)} samples in the window, need at least 5")
    w = 2 * math.pi / period
    basis = np.column_stack([np.ones_like(t), np.cos(w * t), np.sin(w * t), np.cos(2 * w * t), np.sin(2 * w * t)])
    root = np.sqrt(sample_weights(t))
    coef, *_ = np.linalg.lstsq(basis * root[:, None], eta * root, rcond=None)
    a0, a1, b1, a2, b2 = coef
    residual = eta - basis @ coef
    rms = math.sqrt(float(np.sum(sample_weights(t) * residual**2) / np.sum(sample_weights(t))))
    return HarmonicFit(float(a0), math.hypot(a1, b1), math.atan2(b1, a1), math.hypot(a2, b2), math.atan2(b2, a2),
                       rms, len(t), complex(a1, -b1))


def wrap(angle: float) -> float:
    """The angle in (-pi, pi]."""
    return -((-angle + math.pi) % (2 * math.pi) - math.pi)


def phase_error(fit: HarmonicFit, wave: PistonWave, x: float) -> float:
    """Measured minus linear-theory phase lag at gauge x [rad] in (-pi, pi]: positive when the numerical
    crest passes later than eta = H/2 cos(k x - w t) says."""
    return wrap(fit.phase - wave.k * x)


def phase_drift_period(t, eta, period: float, window: tuple[float, float]) -> tuple[float, int]:
    """The record's period from the drift of its first-harmonic phase, and the number of periods it spans.

    The window is cut into whole periods of the nominal `period`; fitting the harmonics at that period in each
    gives a phase phi_j, and a record eta = A cos(w1 t - phi1) of another frequency w1 drifts as phi(t) =
    (w - w1) t + phi1, so the slope of the unwrapped phases against the periods' mid-times gives w1. Every sample
    counts, so one splash moves it far less than it moves a zero crossing. NaN with fewer than 2 periods."""
    n = int(math.floor((window[1] - window[0]) / period + 1e-9))
    if n < 2:
        return float("nan"), 0
    starts = window[0] + period * np.arange(n)
    phases = np.unwrap([fit_harmonics(t, eta, period, (a, a + period)).phase for a in starts])
    slope = np.polyfit(starts + 0.5 * period, phases, 1)[0]
    return float(2 * math.pi / (2 * math.pi / period - slope)), n


@dataclass
class Separation:
    incident: complex   # Z_I, at x = 0
    reflected: complex  # Z_R, at x = 0

    @property
    def incident_height(self) -> float:
        return 2 * abs(self.incident)

    @property
    def reflected_height(self) -> float:
        return 2 * abs(self.reflected)

    @property
    def reflection(self) -> float:
        return abs(self.reflected) / abs(self.incident) if abs(self.incident) > 0 else float("inf")


def separate_incident_reflected(c1: complex, x1: float, c2: complex, x2: float, k: float) -> Separation:
    """Goda & Suzuki (1976) at one frequency: from the first-harmonic complex amplitudes C_j (eta_j =
    Re{C_j e^{i w t}}) at two gauges x1, x2 (any order, x increasing away from the paddle), solve
    C_j = Z_I e^{-i k x_j} + Z_R e^{i k x_j}. Ill-conditioned when k |x2 - x1| is near a multiple of pi;
    Goda & Suzuki keep the spacing within 0.05..0.45 wavelengths."""
    s = math.sin(k * (x2 - x1))
    if abs(s) < 0.05:
        raise ValueError(f"separate_incident_reflected: gauges {abs(x2 - x1):.3g} m apart are near a multiple of half a "
                         f"wavelength ({math.pi / k:.3g} m): the separation is singular")
    m = np.array([[np.exp(-1j * k * x1), np.exp(1j * k * x1)], [np.exp(-1j * k * x2), np.exp(1j * k * x2)]])
    zi, zr = np.linalg.solve(m, np.array([c1, c2]))
    return Separation(complex(zi), complex(zr))


def reflection_from_gauges(t1, eta1, x1: float, t2, eta2, x2: float, period: float, k: float,
                           window: tuple[float, float] | None = None) -> Separation:
    """Fit each gauge's first harmonic over the window, then separate (see separate_incident_reflected)."""
    f1 = fit_harmonics(t1, eta1, period, window)
    f2 = fit_harmonics(t2, eta2, period, window)
    return separate_incident_reflected(f1.complex_amplitude, x1, f2.complex_amplitude, x2, k)


def steady_window(t_end: float, wave: PistonWave, x: float, t_start: float | None = None) -> tuple[float, float, int]:
    """The analysis window at gauge x: the latest whole number of periods ending at t_end that starts no
    earlier than t_start (default: the fully faded-in wave at x, t_r + x / c_g, plus half a period).
    Returns (t0, t1, periods); periods = 0 when not even one fits."""
    start = wave.full_amplitude_from(x) + 0.5 * wave.period if t_start is None else t_start
    n = int(math.floor((t_end - start) / wave.period + 1e-9))
    if n < 1:
        return start, t_end, 0
    return t_end - n * wave.period, t_end, n
