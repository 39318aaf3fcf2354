"""mpsfem_analysis.wave_analysis on synthetic signals: the harmonic fit recovers height, phase and the second
harmonic, the phase drift the period, and the two-gauge separation a known reflection coefficient;
a wrong gauge distance or a swapped gauge order gives a wrong answer (so the conventions are pinned)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mpsfem_analysis.wave_analysis import (
    PistonWave,
    fit_harmonics,
    phase_error,
    reflection_from_gauges,
    separate_incident_reflected,
    steady_window,
    wavenumber,
    phase_drift_period,
    wrap,
)

T, D, H = 1.2, 1.05, 0.15
W = 2 * math.pi / T


def uneven_times(t_end, dt=2e-3, seed=1):
    # Adaptive steps: between 0.2 and 1.8 times dt, with a burst of very short steps (a splash).
    rng = np.random.default_rng(seed)
    steps = dt * rng.uniform(0.2, 1.8, int(2 * t_end / dt))
    steps[1000:1600] = dt / 50
    t = np.cumsum(steps)
    return t[t <= t_end]


def test_the_paper_tank_theory_matches_case_md():
    k = wavenumber(T, D)
    assert k * D == pytest.approx(2.94, abs=0.015)  # 2.950; CASE.md rounds it down
    # 4 sinh^2(kd) / (sinh 2kd + 2kd) at kd = 2.950 is 1.927 (stroke 0.0778 m); CASE.md's "H/S = 1.99,
    # S = 0.0755 m" does not follow from that formula.
    wave = PistonWave(H, T, D)
    assert wave.height_per_stroke == pytest.approx(1.9268, abs=1e-3)
    assert wave.stroke == pytest.approx(H / 1.9268, rel=1e-3)
    assert PistonWave(H, T, 7.3).height_per_stroke == pytest.approx(2.0, abs=1e-6)  # deep water (kd = 20): H/S -> 2
    assert W**2 == pytest.approx(9.81 * k * math.tanh(k * D), rel=1e-12)
    assert wave.second_harmonic == pytest.approx(k * H**2 / 16 * (3 / math.tanh(k * D) ** 3 - 1 / math.tanh(k * D)))


def test_fit_recovers_height_phase_and_second_harmonic_on_uneven_samples():
    t = uneven_times(12.0)
    phase, a2, phase2 = 1.1, 0.004, -2.0
    eta = 0.03 + H / 2 * np.cos(W * t - phase) + a2 * np.cos(2 * W * t - phase2)
    eta_noisy = eta + np.random.default_rng(2).normal(0, 0.005, len(t))
    fit = fit_harmonics(t, eta_noisy, T, window=(2.4, 2.4 + 8 * T))
    assert fit.height == pytest.approx(H, rel=0.01)
    assert fit.phase == pytest.approx(phase, abs=0.01)
    assert fit.second_amplitude == pytest.approx(a2, abs=5e-4)
    assert fit.second_phase == pytest.approx(phase2, abs=0.15)
    assert fit.mean == pytest.approx(0.03, abs=5e-4)
    exact = fit_harmonics(t, eta, T, window=(2.4, 2.4 + 8 * T))
    assert exact.height == pytest.approx(H, rel=1e-9) and exact.phase == pytest.approx(phase, abs=1e-9)
    assert exact.rms_residual < 1e-10


def test_phase_error_against_the_piston_theory():
    wave = PistonWave(H, T, D, ramp_periods=2)
    x = 3.5
    t = np.arange(0, 20, 2e-3)
    fit = fit_harmonics(t, wave.linear(x, t), T, window=steady_window(20.0, wave, x)[:2])
    assert fit.height == pytest.approx(H, rel=1e-6)
    assert phase_error(fit, wave, x) == pytest.approx(0.0, abs=1e-6)
    # A wave that arrives 0.05 s late lags by w * 0.05.
    late = fit_harmonics(t, wave.linear(x, t - 0.05), T, window=(10.0, 10.0 + 5 * T))
    assert phase_error(late, wave, x) == pytest.approx(W * 0.05, abs=1e-3)
    # The crest passes the gauge at w t = k x (mod 2 pi): eta = H/2 cos(k x - w t).
    crest = (wave.k * x + 20 * math.pi) / W
    assert float(wave.linear(x, np.array([crest]))[0]) == pytest.approx(H / 2, rel=1e-9)
    assert float(wave.stokes(x, np.array([crest]))[0]) == pytest.approx(H / 2 + wave.second_harmonic, rel=1e-9)
    assert wrap(3 * math.pi) == pytest.approx(math.pi) and wrap(-0.5) == -0.5


def test_steady_window_skips_the_ramp_and_the_front():
    wave = PistonWave(H, T, D, ramp_periods=2)
    t0, t1, n = steady_window(13.5, wave, 3.5)
    assert t1 == 13.5 and t0 >= 2 * T + 3.5 / wave.group_speed + T / 2 and n == round((t1 - t0) / T)
    assert steady_window(5.0, wave, 3.5)[2] == 0


def test_phase_drift_period_with_splashes():
    t = uneven_times(14.0, seed=3)
    rng = np.random.default_rng(5)
    for ratio in (1.0, 1.03, 0.97):  # the record's frequency against the nominal one
        w1 = ratio * W
        eta = (H / 2 * np.cos(w1 * t - 0.7) + 0.01 * np.cos(2 * w1 * t) + 0.01 * np.sin(40 * W * t)
               + 0.005 * rng.standard_normal(len(t)))  # a second harmonic, splashing and noise
        period, n = phase_drift_period(t, eta, T, window=(1.0, 14.0))
        assert n == 10 and period == pytest.approx(T / ratio, rel=1e-3)
    assert phase_drift_period(t, eta, T, window=(1.0, 3.0))[1] == 0  # under two periods: no figure


def two_gauge_signals(kr, x1, x2, k, phase_i=0.4, phase_r=-1.3, t=None):
    t = np.arange(0, 15, 2e-3) if t is None else t
    a = H / 2
    def eta(x):
        return a * np.cos(k * x - W * t + phase_i) + kr * a * np.cos(k * x + W * t + phase_r)
    return t, eta(x1), eta(x2)


@pytest.mark.parametrize("kr", [0.0, 0.2, 0.6])
def test_separation_recovers_a_known_reflection_coefficient(kr):
    k = wavenumber(T, D)
    x1, x2 = 3.0, 4.0
    t, e1, e2 = two_gauge_signals(kr, x1, x2, k, t=uneven_times(15.0, seed=4))
    s = reflection_from_gauges(t, e1, x1, t, e2, x2, T, k, window=(3.0, 3.0 + 9 * T))
    assert s.reflection == pytest.approx(kr, abs=1e-6)
    assert s.incident_height == pytest.approx(H, rel=1e-6)
    # Gauges given in the other order (x2 first) are the same measurement.
    assert reflection_from_gauges(t, e2, x2, t, e1, x1, T, k, window=(3.0, 3.0 + 9 * T)).reflection == pytest.approx(kr, abs=1e-6)


def test_separation_fails_with_a_wrong_distance_or_sign_convention():
    k = wavenumber(T, D)
    x1, x2 = 3.0, 4.0
    t, e1, e2 = two_gauge_signals(0.2, x1, x2, k)
    window = (3.0, 3.0 + 9 * T)
    right = reflection_from_gauges(t, e1, x1, t, e2, x2, T, k, window)
    assert right.reflection == pytest.approx(0.2, abs=1e-6)
    # The distance off by 0.1 m (0.04 wavelengths) moves the answer well away from 0.2.
    wrong_distance = reflection_from_gauges(t, e1, x1, t, e2, x2 + 0.1, T, k, window)
    assert abs(wrong_distance.reflection - 0.2) > 0.05
    # Gauges swapped (the signal at 3.0 said to be at 4.0): incident and reflected trade places.
    swapped = reflection_from_gauges(t, e2, x1, t, e1, x2, T, k, window)
    assert swapped.reflection == pytest.approx(5.0, rel=1e-4)
    # The reflected wave travels towards the paddle: a wave travelling away from it has no reflection.
    _, f1, f2 = two_gauge_signals(0.0, x1, x2, k)
    assert reflection_from_gauges(t, f1, x1, t, f2, x2, T, k, window).reflection < 1e-6


def test_separation_refuses_gauges_half_a_wavelength_apart():
    k = wavenumber(T, D)
    with pytest.raises(ValueError, match="singular"):
        separate_incident_reflected(1 + 0j, 3.0, 1 + 0j, 3.0 + math.pi / k, k)
