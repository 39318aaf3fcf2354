"""The opensees structure (structure-opensees/) against fem-beam (structure-fem) on the same recorded loads, against
the elastica, and in coupled runs through the launcher (staggered and implicit).

Agreement with fem-beam: a coupled run of the opensees structure records its nodal loads (interface.h5); fem-beam
replays them (`mpsfem-structure --loads`), and the two displacement histories must agree within 1e-6 of the peak
(linear bodies) and 1e-4 (corotational). Measured: 4e-14 (linear) and 3e-9 (corotational).
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
ROOT = Path(os.environ.get("MPSFEM_ROOT", HERE.parents[1]))
BUILD = Path(os.environ.get("MPSFEM_BUILD", ROOT / "build"))
FEM = BUILD / "structure-fem" / "mpsfem-structure"
COUPLER = BUILD / "coupler" / "mpsfem-coupler"
LINEAR_CASE = HERE / "cases" / "clamped_plate.toml"
NONLINEAR_CASE = ROOT / "structure-fem" / "tests" / "cases" / "two_bodies_nonlinear.toml"

sys.path.insert(0, str(HERE.parent))
pytest.importorskip("openseespy.opensees", reason="openseespy not installed (requirements.txt)")
from mpsfem_opensees.case import CaseError, read_case  # noqa: E402
from mpsfem_opensees.model import EnergyGrowth, Energies, OpenSeesBeams, check_energy_growth  # noqa: E402

needs_build = pytest.mark.skipif(not (FEM.exists() and COUPLER.exists()),
                                 reason=f"mpsfem-structure / mpsfem-coupler not built in {BUILD}")


def _env() -> dict[str, str]:
    env = dict(os.environ)
    paths = [ROOT / "protocol" / "python", ROOT / "coupler" / "python", ROOT / "structure-opensees", ROOT / "tests"]
    env["PYTHONPATH"] = os.pathsep.join([*map(str, paths), *filter(None, [env.get("PYTHONPATH")])])
    env.setdefault("MPSFEM_ROOT", str(ROOT))
    env.setdefault("MPSFEM_BUILD", str(BUILD))
    return env


def with_solver(source: Path, target: Path, solver: str, extra: str = "") -> Path:
    text = source.read_text()
    for name in ("fem-beam", "opensees"):
        text = text.replace(f'solver = "{name}"', f'solver = "{solver}"')
    target.write_text(text + extra)
    return target


def run_coupled(case: Path, output: Path, timeout: float = 120.0) -> Path:
    run = subprocess.run([sys.executable, "-m", "mpsfem_launch", "run", str(case), "--output", str(output)],
                         env=_env(), capture_output=True, text=True, timeout=timeout)
    logs = "".join(f"\n--- {p.name}\n{p.read_text()}" for p in sorted((output / "logs").glob("*.log")))
    assert run.returncode == 0, f"coupled run of {case.name} failed:\n{run.stderr}{logs}"
    return output


def read(file: Path, *datasets: str) -> list[np.ndarray]:
    with h5py.File(file, "r", swmr=True) as f:
        return [f[d][()] for d in datasets]


def fem_replay(run: Path, tmp: Path) -> Path:
    """fem-beam on the loads the opensees run recorded."""
    case = with_solver(run / "case.toml", tmp / "fem_case.toml", "fem-beam")
    out = tmp / "fem_replay"
    subprocess.run([str(FEM), "--case", str(case), "--output", str(out), "--loads", str(run / "interface.h5")],
                   check=True, stdout=subprocess.DEVNULL)
    return out / "structure.h5"


def relative_difference(a: np.ndarray, b: np.ndarray) -> float:
    assert a.shape == b.shape
    return float(np.max(np.abs(a - b)) / np.max(np.abs(a)))


# ---- coupled runs and the replay by fem-beam ----------------------------------------------------------------------

@pytest.fixture(scope="module")
def linear_run(tmp_path_factory) -> Path:
    return run_coupled(LINEAR_CASE, tmp_path_factory.mktemp("opensees_linear"))


@needs_build
def test_coupled_run_records_what_the_structure_wrote(linear_run: Path) -> None:
    recorded, = read(linear_run / "interface.h5", "structure/result/displacement")
    written, tick, iterations = read(linear_run / "structure.h5", "structure/displacement", "structure/tick",
                                     "structure/newton_iterations")
    np.testing.assert_array_equal(recorded, written)
    assert tick[0] == 0 and np.all(np.diff(tick) == 2_000_000) and written.shape == (51, 11, 3)
    with h5py.File(linear_run / "structure.h5", "r") as f:
        text = lambda name: f.attrs[name].decode() if isinstance(f.attrs[name], bytes) else f.attrs[name]
        assert text("solver") == "opensees" and text("mode") == "coupled"  # fixed-length UTF-8, as fem-beam's
        assert abs(f["structure/energy/balance_error"][-1]) < 1e-9 * f["structure/energy/external"][-1]
    # The plate rises under the constant pressure (spring term included): q L^4 / (384 EI (1 + ...)) order.
    assert 1e-4 < written[-1, 5, 1] < 4e-4


@needs_build
def test_linear_agrees_with_fem_beam_on_the_same_loads(linear_run: Path, tmp_path: Path) -> None:
    fem, = read(fem_replay(linear_run, tmp_path), "structure/displacement")
    opensees, = read(linear_run / "structure.h5", "structure/displacement")
    assert relative_difference(fem, opensees) < 1e-6


@needs_build
def test_replay_of_its_own_run_is_the_same(linear_run: Path) -> None:
    run = subprocess.run([sys.executable, "-m", "mpsfem_launch", "replay", "structure", str(linear_run)],
                         env=_env(), capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stdout + run.stderr


@needs_build
def test_corotational_agrees_with_fem_beam_on_the_same_loads(tmp_path: Path) -> None:
    # Two corotational bodies (a clamped plate and a cantilever gate bending to ~0.2 m at its tip), k = 5,
    # loads that depend on the motion; the first 0.15 s.
    case = with_solver(NONLINEAR_CASE, tmp_path / "nonlinear.toml", "opensees")
    case.write_text(case.read_text().replace("end = 0.3\n", "end = 0.15\n", 1))
    run = run_coupled(case, tmp_path / "run")
    fem, = read(fem_replay(run, tmp_path), "structure/displacement")
    opensees, = read(run / "structure.h5", "structure/displacement")
    assert np.max(np.abs(opensees[:, 19, 0])) > 0.05  # the gate's tip moves visibly
    assert relative_difference(fem, opensees) < 1e-4


@needs_build
def test_implicit_coupling_repeats_windows(tmp_path: Path) -> None:
    """Repeated windows go back to the window's start: the accepted steps are the plain equation of motion under
    the accepted loads (fem-beam replaying them agrees), and only accepted steps are written."""
    case = with_solver(LINEAR_CASE, tmp_path / "implicit.toml", "opensees")
    text = case.read_text().replace("[coupling]\nsubsteps = 1\n", "[coupling]\nsubsteps = 2\nscheme = \"implicit\"\n")
    case.write_text(text.replace("end = 0.1 ", "end = 0.04 "))
    run = run_coupled(case, tmp_path / "run")
    passes, = read(run / "interface.h5", "windows/iterations")
    assert passes[1:].max() > 1
    recorded, = read(run / "interface.h5", "structure/result/displacement")
    written, = read(run / "structure.h5", "structure/displacement")
    np.testing.assert_array_equal(recorded, written)
    fem, = read(fem_replay(run, tmp_path), "structure/displacement")
    assert relative_difference(fem, written) < 1e-6


# ---- in-process ------------------------------------------------------------------------------------------------

def _case(tmp_path: Path, beam: str, structure: str = "", body: str = "") -> Path:
    path = tmp_path / "case.toml"
    path.write_text(f"""
[structure]
solver = "opensees"
{structure}
[[bodies]]
name = "beam"
flexible = true
start = [0.0, 0.0]
end = [1.0, 0.0]
thickness = 0.001
{body}
[bodies.material]
E = 1.2e10
nu = 0.3
density = 1000.0

[bodies.beam]
plane = "stress"
{beam}
""")
    return path


def elastica(alpha: float) -> tuple[float, float]:
    """Cantilever under a dead tip load P normal to it, alpha = P L^2 / EI: the tip's (x / L, deflection / L) from
    the elliptic integrals (Bisshopp & Drucker 1945): sqrt(alpha) = K(k) - F(phi1, k), phi1 = asin(1 / (k sqrt 2)),
    x / L = sqrt(2 (2 k^2 - 1) / alpha), deflection / L = 1 - 2 (E(k) - E(phi1, k)) / sqrt(alpha); the integrals by
    Gauss-Legendre (smooth integrands), k by bisection."""
    x, w = np.polynomial.legendre.leggauss(400)

    def integrals(k: float) -> tuple[float, float]:
        a, b = math.asin(1.0 / (k * math.sqrt(2.0))), math.pi / 2
        s = np.sqrt(1.0 - (k * np.sin(0.5 * (b - a) * x + 0.5 * (b + a)))**2)
        return 0.5 * (b - a) * float(np.sum(w / s)), 0.5 * (b - a) * float(np.sum(w * s))

    lo, hi = 1.0 / math.sqrt(2.0) + 1e-15, 1.0 - 1e-15
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if integrals(mid)[0] > math.sqrt(alpha) else (mid, hi)
    k = 0.5 * (lo + hi)
    return math.sqrt(2.0 * (2.0 * k * k - 1.0) / alpha), 1.0 - 2.0 * integrals(k)[1] / math.sqrt(alpha)


def test_elastica_reference_values() -> None:
    # Bisshopp & Drucker's table: deflection / L = 0.30172, 0.49346, 0.71379 at alpha = 1, 2, 5.
    for alpha, deflection in ((1, 0.30172), (2, 0.49346), (5, 0.71379)):
        assert abs(elastica(alpha)[1] - deflection) < 1e-5


@pytest.mark.parametrize("alpha", [1.0, 2.0, 5.0])
def test_corotational_cantilever_against_the_elastica(tmp_path: Path, alpha: float) -> None:
    elements = 100
    case = read_case(_case(tmp_path, f'elements = {elements}\nstart = "clamped"\nend = "free"\nnonlinear = true'))
    beams = OpenSeesBeams(case)
    EI = 1.2e10 * 0.001**3 / 12.0
    load = np.zeros(3 * beams.model.nodes)
    load[3 * elements + 1] = -alpha * EI  # P = alpha EI / L^2, L = 1, downwards (dead load)
    y = beams.solve_static(load, steps=20)
    x_tip, deflection = elastica(alpha)
    assert abs((1.0 + y[3 * elements]) / x_tip - 1.0) < 1e-4
    assert abs(-y[3 * elements + 1] / deflection - 1.0) < 1e-4


def test_stiffness_damping_leaves_a_rotation_undamped(tmp_path: Path) -> None:
    # A cantilever suddenly loaded at its tip (P L^2 / EI = 1), damped at 90% of critical at 1 and 20 Hz, settles
    # to its static large-rotation answer: the stiffness part acts on the current tangent, nearly the deformation
    # rates only. On the reference stiffness it damped the tip's rotation too: 20% of the deflection after 20 s.
    elements = 10
    case = read_case(_case(tmp_path, f'elements = {elements}\nstart = "clamped"\nend = "free"\nnonlinear = true\n'
                                     'damping_ratios = [0.9, 0.9]\ndamping_frequencies = [1.0, 20.0]'))
    beams = OpenSeesBeams(case)
    load = np.zeros(3 * beams.model.nodes)
    load[3 * elements + 1] = -1.0  # EI = 1 N m^2, L = 1 m
    static = beams.solve_static(load, steps=20)[3 * elements + 1]
    beams = OpenSeesBeams(case)
    dt = 0.002  # at 0.01 s Newton does not converge on the first step, a large rotation at once
    beams.start(dt, load)
    for _ in range(10000):
        beams.advance(dt, load)
    assert abs(beams.displacement[3 * elements + 1] / static - 1.0) < 1e-3
    assert abs(beams.balance_error) < 1e-4 * beams.energies.strain  # measured 4e-6


def test_repeat_returns_to_the_window_start(tmp_path: Path) -> None:
    case = read_case(_case(tmp_path, 'elements = 6\nstart = "clamped"\nend = "free"\nnonlinear = true\nalpha1 = 2.0',
                           body=""))
    beams = OpenSeesBeams(case)
    load = np.zeros(3 * beams.model.nodes)
    load[-2] = -0.5
    beams.start(1e-3, np.zeros_like(load))
    for _ in range(5):
        beams.advance(1e-3, load)
    saved = beams.checkpoint()
    beams.advance(1e-3, 3 * load)
    first = beams.displacement.copy()
    beams.restore(saved)
    beams.advance(1e-3, 0.2 * load)  # a rejected pass under another load
    beams.restore(saved)
    beams.advance(1e-3, 3 * load)
    np.testing.assert_array_equal(beams.displacement, first)


@pytest.mark.parametrize("beam, structure, key", [
    ('elements = 4\nstart = "clamped"\nend = "free"\nadded_mass = 100.0', "", "bodies[0].beam.added_mass"),
    ('elements = 4\nstart = "clamped"\nend = "free"\nelments = 3', "", "bodies[0].beam.elments"),
    ('elements = 4\nstart = "clamped"\nend = "free"', "newmark_alpha = 0.1", "structure.newmark_alpha"),
    ('elements = 4\nstart = "glued"\nend = "free"', "", "bodies[0].beam.start"),
])
def test_keys_it_cannot_honour_are_errors(tmp_path: Path, beam: str, structure: str, key: str) -> None:
    with pytest.raises(CaseError, match=f"case.toml: {key.replace('[', '.').replace(']', '.')}"):
        read_case(_case(tmp_path, beam, structure))


def test_only_its_own_solver_name(tmp_path: Path) -> None:
    path = _case(tmp_path, 'elements = 4\nstart = "clamped"\nend = "free"')
    path.write_text(path.read_text().replace('"opensees"', '"fem-beam"'))
    with pytest.raises(CaseError, match="structure.solver"):
        read_case(path)


def test_resume_from_a_row_of_structure_h5(tmp_path: Path) -> None:
    """CONFIG start_ticks: back to the state of that row; the steps after it are those of the run that went on."""
    from mpsfem_opensees.__main__ import CoupledStructure
    from mpsfem_protocol import Message, Time

    case = read_case(_case(tmp_path, 'elements = 6\nstart = "clamped"\nend = "free"\nnonlinear = true\nalpha1 = 2.0'))
    dt = 1_000_000
    config = lambda start=0: Message("CONFIG", data={"dt": 1e-3, "dt_ticks": dt, "substeps": 1, "end_ticks": 10 * dt,
                                                      **({"start_ticks": start} if start else {})})

    def run(structure: CoupledStructure, windows: range) -> list[np.ndarray]:
        out = []
        for w in windows:
            force = np.zeros((7, 3))
            force[6, 1] = -0.5 * math.sin(w)
            structure.begin_window()
            out.append(structure.advance(Message("ADVANCE", time=Time(w, 0, 0, w * dt), data={"force": force}))
                       ["displacement"])
            structure.accept_window()
        return out

    whole = CoupledStructure(case, tmp_path / "whole.h5")
    whole.configure(config())
    expected = run(whole, range(1, 9))
    whole.finish()
    cut = CoupledStructure(case, tmp_path / "cut.h5")
    cut.configure(config())
    run(cut, range(1, 7))  # rows to window 6 on disk; the run is resumed at window 4
    cut.finish()
    resumed = CoupledStructure(case, tmp_path / "cut.h5")
    resumed.configure(config(4 * dt))
    again = run(resumed, range(5, 9))
    resumed.finish()
    np.testing.assert_allclose(np.array(again), np.array(expected[4:]), rtol=0, atol=1e-12 * np.abs(expected).max())
    ticks, = read(tmp_path / "cut.h5", "structure/tick")
    np.testing.assert_array_equal(ticks, np.arange(9) * dt)
    with pytest.raises(Exception, match="start_ticks"):
        CoupledStructure(case, tmp_path / "none.h5").configure(config(4 * dt))


def test_energy_guard_stops_energy_no_load_put_in_and_lets_losses_pass() -> None:
    """Issue 33: the same guard as fem-beam's, on the same figures of the account."""
    with pytest.raises(EnergyGrowth, match=r"the energy of the structure grew 0.02 J/m .*\[structure\] energy_growth_limit"):
        check_energy_growth(Energies(kinetic=0.52, strain=0.5, external=1.0), 0.0, 0.01)  # 2% of 1 J/m moved
    check_energy_growth(Energies(kinetic=0.5, strain=0.505, external=1.0), 0.0, 0.01)  # 0.5%: within the limit
    check_energy_growth(Energies(kinetic=0.1, strain=0.2, external=1.0), 0.0, 0.01)  # lost energy is never growth
