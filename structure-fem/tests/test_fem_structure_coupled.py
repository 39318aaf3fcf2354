"""The fem-beam structure in a coupled run (coupler + fake fluid) and in a standalone
replay of that run's recorded loads.

One coupled run of tests/cases/clamped_plate_static.toml is shared by the tests of
this module: a clamped-clamped plate under a constant uniform pressure must settle at
the exact mid-span deflection q L^4 / (384 E I); the coupler's record of the
structure's RESULT must equal the structure's own output; replaying the recorded
loads standalone must reproduce the coupled displacement history.
"""

from __future__ import annotations

import math
import os
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import h5py
import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
ROOT = Path(os.environ.get("MPSFEM_ROOT", HERE.parents[1]))
BUILD = Path(os.environ.get("MPSFEM_BUILD", ROOT / "build"))
STRUCTURE = BUILD / "structure-fem" / "mpsfem-structure"
COUPLER = BUILD / "coupler" / "mpsfem-coupler"
CASE = HERE / "cases" / "clamped_plate_static.toml"
NONLINEAR_CASE = HERE / "cases" / "two_bodies_nonlinear.toml"

pytestmark = pytest.mark.skipif(
    not (STRUCTURE.exists() and COUPLER.exists()), reason=f"mpsfem-structure / mpsfem-coupler not built in {BUILD}"
)


def _env() -> dict[str, str]:
    env = dict(os.environ)
    paths = [ROOT / "protocol" / "python", ROOT / "coupler" / "python", ROOT / "tests"]
    env["PYTHONPATH"] = os.pathsep.join([*map(str, paths), *filter(None, [env.get("PYTHONPATH")])])
    env.setdefault("MPSFEM_ROOT", str(ROOT))
    env.setdefault("MPSFEM_BUILD", str(BUILD))
    return env


def launch(case: Path, output: Path, timeout: float = 60.0) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "mpsfem_launch", "run", str(case), "--output", str(output)],
        env=_env(), capture_output=True, text=True, timeout=timeout,
    )


def read(file: Path, *datasets: str) -> list[np.ndarray]:
    with h5py.File(file, "r", swmr=True) as f:
        return [f[d][()] for d in datasets]


def run_coupled(case: Path, output: Path) -> Path:
    run = launch(case, output)
    logs = "".join(f"\n--- {p.name}\n{p.read_text()}" for p in sorted((output / "logs").glob("*.log")))
    assert run.returncode == 0, f"coupled run of {case.name} failed:\n{run.stderr}{logs}"
    return output


@pytest.fixture(scope="module")
def coupled(tmp_path_factory) -> Path:
    return run_coupled(CASE, tmp_path_factory.mktemp("coupled"))


def test_coupled_static_deflection(coupled: Path) -> None:
    with open(CASE, "rb") as f:
        case = tomllib.load(f)
    body = case["bodies"][0]
    q, t, E = case["fluid"]["fake"]["mean"], body["thickness"], body["material"]["E"]
    length = math.dist(body["start"], body["end"])
    exact = q * length**4 / (384.0 * E * t**3 / 12.0)

    time, displacement, position = read(
        coupled / "structure.h5", "structure/time", "structure/displacement", "structure/nodes/position"
    )
    mid = int(np.argmin(np.abs(position[:, 0] - 0.5 * length)))
    assert abs(position[mid, 0] - 0.5 * length) < 1e-12
    v = displacement[:, mid, 1]
    assert time[-1] == pytest.approx(case["time"]["end"])
    # Mean over the last 0.1 s (~5 first-mode periods) and the final value.
    last = time >= time[-1] - 0.1
    mean, final = float(np.mean(v[last])), float(v[-1])
    print(f"mid-span deflection: exact {exact:.6e}, final {final:.6e} ({final / exact - 1:+.2e}), "
          f"mean of last 0.1 s {mean:.6e} ({mean / exact - 1:+.2e})")
    assert final == pytest.approx(exact, rel=1e-2)
    assert mean == pytest.approx(exact, rel=1e-2)
    # The plate moved up, symmetrically; its ends stayed clamped.
    assert np.allclose(displacement[-1, :, 1], displacement[-1, ::-1, 1], rtol=1e-6, atol=1e-6 * exact)
    assert np.all(displacement[:, [0, -1], :] == 0.0)


def test_coupler_recorded_the_structure_result(coupled: Path) -> None:
    tick, displacement, velocity = read(
        coupled / "structure.h5", "structure/tick", "structure/displacement", "structure/velocity"
    )
    r_tick, r_displacement, r_velocity, a_tick = read(
        coupled / "interface.h5", "structure/result/tick", "structure/result/displacement",
        "structure/result/velocity", "structure/advance/tick",
    )
    assert len(tick) > 100
    np.testing.assert_array_equal(r_tick, tick)
    np.testing.assert_array_equal(a_tick, tick[1:])
    np.testing.assert_array_equal(r_displacement, displacement)
    np.testing.assert_array_equal(r_velocity, velocity)


def replay(case: Path, coupled: Path, output: Path) -> float:
    """Replays the coupled run's recorded loads standalone; returns the largest difference
    from the coupled displacement history relative to its largest displacement."""
    run = subprocess.run(
        [str(STRUCTURE), "--case", str(case), "--output", str(output), "--loads", str(coupled / "interface.h5")],
        capture_output=True, text=True, timeout=30,
    )
    assert run.returncode == 0, run.stderr
    # Standalone progress for the launcher, ending at the last recorded step.
    progress = [line for line in run.stdout.splitlines() if line.startswith("@progress ")]
    assert progress, run.stdout
    fields = dict(part.split("=", 1) for part in progress[-1].split()[1:])
    assert float(fields["time"]) == pytest.approx(float(fields["end"]))

    recorded_tick, recorded, force = read(
        coupled / "interface.h5", "structure/result/tick", "structure/result/displacement", "structure/advance/force"
    )
    tick, replayed, load = read(output / "structure.h5", "structure/tick", "structure/displacement", "structure/load")
    np.testing.assert_array_equal(tick, recorded_tick)
    np.testing.assert_array_equal(load[1:], force)
    error = float(np.max(np.abs(replayed - recorded)) / np.max(np.abs(recorded)))
    print(f"replay of {case.name}: max |difference| / max |displacement| = {error:.3e}")
    return error


def test_replay_recorded_loads(coupled: Path, tmp_path: Path) -> None:
    assert replay(CASE, coupled, tmp_path) <= 1e-12


def test_replay_recorded_loads_nonlinear(tmp_path: Path) -> None:
    coupled = run_coupled(NONLINEAR_CASE, tmp_path / "coupled")
    (iterations,) = read(coupled / "structure.h5", "structure/newton_iterations")
    assert np.all(iterations[1:] >= 1)  # Newton ran in every step
    assert replay(NONLINEAR_CASE, coupled, tmp_path / "replay") <= 1e-12


def test_bad_beam_key_is_reported(tmp_path: Path) -> None:
    text = CASE.read_text()
    assert "elements = 10" in text
    case = tmp_path / "bad_beam.toml"
    # The launcher stops the others silence_timeout + 2 s after the structure quits.
    case.write_text(text.replace("elements = 10", "elments = 10").replace("[coupling]", "[coupling]\nsilence_timeout = 1.0"))
    run = launch(case, tmp_path / "out", timeout=30)
    assert run.returncode != 0
    output = run.stdout + run.stderr
    assert re.search(r"bad_beam\.toml: bodies\[0\]\.beam\.elments: unknown key", output), output
    assert "structure" in output
