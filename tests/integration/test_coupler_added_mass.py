"""The coupler's added-mass stabilisation ([coupling.implicit] added_mass, coupler/src/added_mass_relaxation.hpp):
the same light plate as test_structure_added_mass.py (50 kg/m^2 under the fake fluid's added mass of 150 kg/m^2),
stabilised by the coupler instead of the structure, so that any structure program gets it: the converged answer
is the plain IQN-ILS run's, with fem-beam and with the OpenSees structure, which has no added mass of its own.

Measured here: 3.9 passes per window against plain IQN-ILS's 3.5 (this fake fluid does not defeat plain IQN-ILS;
the default run does: without a stabilisation a window at 3.8 s does not converge). Plain fixed-point passes
(constant relaxation 1) with the coupler's model reach 1e-6 in 40 passes where the structure's consistent added
mass needs 11-19 to 1e-8: W is a lumped m_s / (m_s + m_a), and the beam's higher modes see other ratios.
"""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest

from test_structure_added_mass import FLUID_ADDED_MASS, case_with, run_variant


def run(tmp_path, name: str, coupler_added_mass: float | None, solver: str = "fem-beam"):
    case = case_with(None, {} if coupler_added_mass is None else {"added_mass": coupler_added_mass})
    case["structure"]["solver"] = solver
    run_dir, midspan, passes = run_variant(tmp_path, name, case)
    return midspan, passes, (run_dir / "logs" / "coupler.log").read_text()


@pytest.fixture(scope="module")
def plain(tmp_path_factory):
    return run(tmp_path_factory.mktemp("coupler_added_mass"), "plain", None)


def test_it_drops_out_of_the_converged_answer(tmp_path, plain):
    midspan, passes, log = run(tmp_path, "iqn", FLUID_ADDED_MASS)
    assert "added-mass stabilisation of 'plate'" in log and "normal step 0.25" in log, log
    assert np.max(np.abs(midspan - plain[0])) / np.max(np.abs(plain[0])) < 1e-5
    assert passes.mean() < 1.5 * plain[1].mean(), (passes.mean(), plain[1].mean())


@pytest.mark.skipif(importlib.util.find_spec("openseespy") is None, reason="openseespy not installed")
def test_a_structure_without_added_mass_of_its_own_is_stabilised(tmp_path, plain):
    midspan, _, _ = run(tmp_path, "opensees", FLUID_ADDED_MASS, solver="opensees")
    assert np.max(np.abs(midspan - plain[0])) / np.max(np.abs(plain[0])) < 1e-5
