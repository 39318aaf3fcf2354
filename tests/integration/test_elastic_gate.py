"""Benchmark 2, short: the first 0.03 s of the dam break through the elastic gate (cases/elastic_gate.toml,
implicit coupling, k = 10). In that time the gate starts to open under the water's weight; its tip's horizontal
displacement must lie within the spread of the experiment and the two codes of cases/reference/elastic_gate/
(Antoci et al. 2007; Khayyer et al. 2018; Yang et al. 2012), widened by 25%.

Measured: 3.98 mm at 0.02 s and 8.80 mm at 0.03 s (the references: 2.6-3.9 mm and 6.6-8.6 mm), the same to 0.01 mm
with the PPE solvers cg-amg, cg-ic and cg-jacobi. A wrong load sign or mapping moves the tip the other way or not at
all; the staggered scheme, or the implicit one with a loose tolerance (1e-2), rings it by tens of mm; without the
gate's added mass (structure-fem/CASE.md) the passes fail to converge on some machines and the run stops. About
1.5 min on 1 thread.
"""

from __future__ import annotations

import tomllib

import numpy as np
import pytest

from coupled_runs import ROOT, launch, open_recording, write_case
from mpsfem_analysis.compare_tip import load_reference  # the figures' own reading

DATA = ROOT / "cases" / "reference" / "elastic_gate"
TIMES = (0.02, 0.03)
MARGIN = 0.25


def reference_curves() -> dict[str, np.ndarray]:
    return {path.stem: load_reference(str(path), False) for path in sorted(DATA.glob("*_x*"))}


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    if not DATA.exists():
        pytest.fail(f"reference data not found: {DATA}")
    with open(ROOT / "cases" / "elastic_gate.toml", "rb") as f:
        case = tomllib.load(f)
    case["time"]["end"] = max(TIMES)
    out = tmp_path_factory.mktemp("elastic_gate")
    result = launch(write_case(out / "case.toml", case), out / "run", timeout=900)
    assert result.returncode == 0, result.stderr
    return out / "run"


def test_the_gate_opens_as_the_experiment_and_the_codes_say(run):
    with open_recording(run) as f:
        t = f["structure/result/tick"][()] * 1e-9
        tip_x = f["structure/result/displacement"][:, -1, 0]  # the gate's free end is its last node
    curves = reference_curves()
    assert len(curves) == 3
    for when in TIMES:
        ours = float(np.interp(when, t, tip_x))
        theirs = [float(np.interp(when, c[:, 0], c[:, 1])) for c in curves.values()]
        low, high = (1 - MARGIN) * min(theirs), (1 + MARGIN) * max(theirs)
        assert low <= ours <= high, f"t = {when} s: tip x {ours * 1e3:.2f} mm, references {np.round(np.array(theirs) * 1e3, 2)} mm"


# Measured: all 60 windows converge, 6.7 passes on average (without the gate's added mass: 10.4, and the second
# window stopped at the pass limit with a change of 0.05).
def test_nearly_every_window_converged(run):
    with open_recording(run) as f:
        change = f["windows/change"][1:]
        text = f.attrs["case"]
        tolerance = tomllib.loads(text.decode() if isinstance(text, bytes) else text)["coupling"]["implicit"]["tolerance"]
    assert np.mean(change > tolerance) <= 0.05 and change.max() < 0.1, change
