"""`mpsfem study tradeoff` (issue 33): the speed-accuracy map. Its pieces against hand-made figures, and a small gate
study (the reference and the case, a few steps) that tabulates, measures the case's error against the reference and
keeps its finished runs."""

from __future__ import annotations

import csv
import json
import math
import os
import subprocess
import sys
import tomllib

import numpy as np
import pytest
import tomli_w

from mpsfem_analysis.tradeoff_study import (GATE, KNOBS, TARGETS, WAVES, adopt_reference, noise, pareto,
                                            recommend, setting_case, tip_rms)

END = 0.002  # s: 40 fluid steps of the gate, enough to couple and to load it


def test_the_front_keeps_the_points_no_other_beats_in_both_cost_and_error():
    points = [(10.0, 5.0), (20.0, 2.0), (30.0, 2.5), (40.0, 1.0), (15.0, 5.0), (10.0, 6.0)]
    assert pareto(points) == [True, True, False, True, False, False]


def test_the_recommendations_are_the_cheapest_the_cheapest_within_the_scatter_and_the_least_error():
    rows = [{"name": n, "wall_s": c, "error": e, "pareto": p}
            for n, c, e, p in [("a", 10.0, 8.0, True), ("b", 20.0, 2.0, True), ("c", 100.0, 1.0, True),
                               ("d", 5.0, 50.0, False)]]
    best = recommend(rows, 1.5)
    assert (best["fast"]["name"], best["balanced"]["name"], best["accurate"]["name"]) == ("a", "b", "c")
    assert recommend(rows, math.nan)["balanced"]["name"] == "c"  # no scatter known: the least error
    assert recommend(rows, 10.0)["balanced"]["name"] == "a"
    assert recommend([], 1.0) == {}


def test_the_scatter_is_the_spread_over_the_base_and_its_tolerance_only_variants():
    errors = {"case": 1.8, "ppe_tolerance1e-06": 1.7, "coupling_tolerance0.001": 1.5, "coupling_tolerance1e-05": 1.9,
              "dt0.0001": 0.2, "k2": 9.0}  # a step and k are knobs of their own: not in the scatter
    assert noise(GATE, errors) == pytest.approx(0.4)
    waves = {"spacing0.025": 14.0, "spacing0.025-ppe_tolerance0.0001": 11.0, "spacing0.025-ppe_tolerance1e-08": 13.0,
             "spacing0.03": 50.0, "spacing0.025-dt0.002": 0.0}
    assert noise(WAVES, waves) == pytest.approx(3.0)
    assert math.isnan(noise(GATE, {"case": 1.0}))


def test_the_tip_rms_is_the_distance_between_the_two_tips_over_the_reference_times():
    t = np.linspace(0.0, 1.0, 101)
    reference = np.column_stack([t, np.sin(t), np.zeros_like(t)])
    shifted = np.column_stack([t, np.sin(t) + 3e-3, np.full_like(t, 4e-3)])  # 5 mm away everywhere
    assert tip_rms(shifted, reference) == pytest.approx(5e-3, rel=1e-12)
    # A coarser record is interpolated linearly onto the reference's times: exact for a tip moving at constant speed.
    straight = np.column_stack([t, 0.02 * t, np.zeros_like(t)])
    coarse = np.column_stack([t, 0.02 * t + 3e-3, np.full_like(t, 4e-3)])[::10]
    assert tip_rms(coarse, straight) == pytest.approx(5e-3, rel=1e-9)


def test_each_setting_changes_only_its_knobs_and_every_name_is_distinct():
    for target in TARGETS.values():
        with open(target.case, "rb") as f:
            base = tomllib.load(f)
        names = [s.name for s in target.settings]
        assert len(set(names)) == len(names) and sum(s.reference for s in target.settings) == 1
        for s in target.settings:
            case = setting_case(base, s, target.end)
            assert case["time"]["end"] == target.end
            for knob, value in s.changes:
                section, *rest = KNOBS[knob].split(".")
                node = case[section]
                for part in rest[:-1]:
                    node = node[part]
                assert node[rest[-1]] == value
    assert WAVES.settings[0].name == "reference-case"
    assert GATE.settings[0].name == "reference-spacing0.00125-coupling_tolerance1e-05"


def test_a_reference_run_whose_case_differs_is_refused_with_the_key(tmp_path):
    with open(GATE.case, "rb") as f:
        base = tomllib.load(f)
    wanted = setting_case(base, GATE.settings[0], END)
    earlier = tmp_path / "earlier"
    earlier.mkdir()
    theirs = setting_case(base, GATE.settings[0], 0.4)
    theirs["coupling"]["substeps"] = 5
    (earlier / "case.toml").write_bytes(tomli_w.dumps(theirs).encode())
    with pytest.raises(SystemExit, match=r"coupling\.substeps \(5 against 10\)"):
        adopt_reference(earlier, tmp_path / "study", wanted, END)
    theirs["coupling"]["substeps"] = 10
    (earlier / "case.toml").write_bytes(tomli_w.dumps(theirs).encode())
    adopt_reference(earlier, tmp_path / "study", wanted, END)  # the end and the snapshots may differ
    assert json.loads((tmp_path / "study" / "done.json").read_text())["exit"] == 0


def study(output, *extra):
    command = [sys.executable, "-m", "mpsfem_launch", "study", "tradeoff", "--targets", "gate", "--settings", "case",
               "--end", str(END), "--output", str(output), *extra]
    return subprocess.run(command, capture_output=True, text=True, timeout=900, env=dict(os.environ))


def test_a_small_gate_study_measures_the_case_against_the_reference_and_keeps_its_runs(tmp_path):
    first = study(tmp_path)
    assert first.returncode == 0, first.stderr
    with open(tmp_path / "tradeoff_gate.csv") as f:
        rows = list(csv.DictReader(f))
    assert [r["name"] for r in rows] == [GATE.settings[0].name, "case"]
    reference, case = rows
    assert reference["outcome"] == "reference" and reference["error"] == "" and float(reference["peak_mm"]) > 0
    assert case["outcome"] == "reached the end" and case["pareto"] == "True"
    # 40 steps into the dam break the tip has barely moved; the two spacings differ, but by less than a millimetre.
    assert 0.0 < float(case["error"]) < 1.0
    assert float(case["wall_s"]) > 0 and case["spacing"] == "0.0025" and reference["spacing"] == "0.00125"
    assert (tmp_path / "tradeoff_gate.png").stat().st_size > 0
    assert "| fast | case |" in (tmp_path / "tradeoff.md").read_text()
    done = tmp_path / "gate" / "case" / "done.json"
    stamp = done.stat().st_mtime_ns
    second = study(tmp_path)
    assert second.returncode == 0, second.stderr
    assert "0 to run" in second.stderr and done.stat().st_mtime_ns == stamp
    assert not math.isnan(float(case["wall_s"]))
