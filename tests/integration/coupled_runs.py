"""Helpers for integration tests that run real processes through the launcher."""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import tomllib
from pathlib import Path

import h5py
import numpy as np
import tomli_w

ROOT = Path(__file__).resolve().parents[2]
DEMO = ROOT / "cases" / "demo.toml"


def write_case(path: Path, case: dict) -> Path:
    path.write_bytes(tomli_w.dumps(case).encode())
    return path


def demo_case(**sections) -> dict:
    """The demo case with some sections' keys overridden: demo_case(time={"end": 1.0})."""
    with open(DEMO, "rb") as f:
        case = tomllib.load(f)
    for section, overrides in sections.items():
        case.setdefault(section, {})
        for key, value in overrides.items():
            if isinstance(value, dict):
                case[section].setdefault(key, {}).update(value)
            else:
                case[section][key] = value
    return case


def launch(case_file: Path, output: Path, timeout: float = 120.0) -> subprocess.CompletedProcess:
    env = dict(os.environ)
    return subprocess.run(
        [sys.executable, "-m", "mpsfem_launch", "run", str(case_file), "--output", str(output)],
        capture_output=True, text=True, timeout=timeout, env=env,
    )


def start(case_file: Path, output: Path) -> subprocess.Popen:
    # SIGINT as on a terminal, even where the suite itself was started in the background with SIGINT ignored
    # (which Python, and so the launcher, would inherit and keep).
    return subprocess.Popen(
        [sys.executable, "-m", "mpsfem_launch", "run", str(case_file), "--output", str(output)],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=dict(os.environ),
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )


def forced_oscillator(times, mass: float, damping: float, stiffness: float, load: float, omega: float) -> np.ndarray:
    """Exact response from rest of m v'' + c v' + k v = load sin(omega t) at `times`: RK4 with a step far below
    any coupling step (error ~1e-12), the reference of the analytic fake pair."""

    def rate(t, y):
        return np.array([y[1], (load * math.sin(omega * t) - damping * y[1] - stiffness * y[0]) / mass])

    h, y, t, out = 1e-5, np.zeros(2), 0.0, []
    for target in times:
        while t < target - 1e-15:
            step = min(h, target - t)
            k1 = rate(t, y)
            k2 = rate(t + step / 2, y + step / 2 * k1)
            k3 = rate(t + step / 2, y + step / 2 * k2)
            k4 = rate(t + step, y + step * k3)
            y, t = y + step / 6 * (k1 + 2 * k2 + 2 * k3 + k4), t + step
        out.append(y[0])
    return np.array(out)


def open_recording(output: Path) -> h5py.File:
    return h5py.File(output / "interface.h5", "r", swmr=True)
