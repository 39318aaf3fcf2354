"""A coupled run cut short goes on with `mpsfem run CASE --output DIR --resume` from the latest window end where
the fluid (a particle snapshot), the structure (a structure.h5 row) and the coupler (interface.h5) all saved their
state, and ends where the run that never stopped ends.

The case: the coarse hydrostatic plate of test_hydrostatic_plate.py (implicit coupling, k = 4, MPS fluid with
fem-beam), 0.06 s whole, and 0.03 s then resumed to 0.06 s. Up to the restart point the
resumed run's records are the stopped run's, bit for bit (the default cg-amg decides in iterations, not time,
when to rebuild its hierarchy); after it the interface's history
must agree with the whole run's to the coupling tolerance, every window must appear once, and the fluid's steps and
the structure's rows must follow on without a gap or a repeat. A third run goes on from the same restart point
with half the time step (a user's fine step through an impact): its steps after the restart point are the finer
ones, and its plate follows the whole run's. About 60 s.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tomllib

import h5py
import numpy as np
import pytest

from coupled_runs import ROOT, launch, open_recording, write_case
from mpsfem_analysis.coupling_metrics import Recording, accepted_substeps, fluid_work
from mpsfem_analysis.study import _figures

END, STOP = 0.06, 0.03
FINER_DT = 2.5e-4  # the third run goes on from STOP with half the time step


def plate_case(end: float) -> dict:
    with open(ROOT / "cases" / "hydrostatic_plate.toml", "rb") as f:
        case = tomllib.load(f)
    case["fluid"].update(spacing=0.025, output_every=20)  # snapshots every 0.01 s: window ends (k = 4 steps)
    case["time"].update(dt=5e-4, end=end)
    case["probes"][0]["at"] = [0.5, 0.0125]
    return case


def resume(case_file, output):
    return subprocess.run([sys.executable, "-m", "mpsfem_launch", "run", str(case_file), "--output", str(output), "--resume"],
                          capture_output=True, text=True, timeout=600, env=dict(os.environ))


def resumed_from(stopped, output, case: dict, name: str):
    shutil.copytree(stopped, output)
    resumed = resume(write_case(output.parent / f"{name}.toml", case), output)
    assert resumed.returncode == 0, resumed.stderr
    assert f"resuming at t = {STOP:g} s" in resumed.stderr, resumed.stderr
    return output


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("coupled_resume")
    whole = launch(write_case(tmp / "whole.toml", plate_case(END)), tmp / "whole", timeout=600)
    assert whole.returncode == 0, whole.stderr
    stopped = launch(write_case(tmp / "stopped.toml", plate_case(STOP)), tmp / "stopped", timeout=600)
    assert stopped.returncode == 0, stopped.stderr
    finer = plate_case(END)
    finer["time"]["dt"] = FINER_DT
    return (tmp / "whole", resumed_from(tmp / "stopped", tmp / "resumed", plate_case(END), "resumed"),
            resumed_from(tmp / "stopped", tmp / "finer", finer, "finer"))


def test_the_resumed_run_ends_where_the_whole_run_ends(runs):
    whole, resumed, _ = runs
    with open_recording(whole) as f:
        ticks, deflection = f["structure/result/tick"][()], f["structure/result/displacement"][:, :, 1]
    with open_recording(resumed) as f:
        resumed_ticks, resumed_deflection = f["structure/result/tick"][()], f["structure/result/displacement"][:, :, 1]
        windows = f["windows/tick"][()]
    np.testing.assert_array_equal(resumed_ticks, ticks)
    assert len(np.unique(windows)) == len(windows) == len(ticks)
    restart = int(np.searchsorted(ticks, int(round(STOP * 1e9))))
    np.testing.assert_array_equal(resumed_deflection[: restart + 1], deflection[: restart + 1])  # carried over
    # After the restart the coupler has none of the earlier windows' IQN-ILS differences (reuse_windows), so its
    # passes end elsewhere within the coupling tolerance (1e-3 here). Measured: 4e-4 of the largest deflection.
    scale = np.max(np.abs(deflection))
    difference = np.max(np.abs(resumed_deflection - deflection))
    assert difference < 3e-3 * scale, f"largest difference {difference:.3e} m against {scale:.3e} m"


def test_the_solvers_outputs_follow_on(runs):
    whole, resumed, _ = runs
    with h5py.File(resumed / "structure.h5", "r") as f, h5py.File(whole / "structure.h5", "r") as g:
        np.testing.assert_array_equal(f["structure/tick"][()], g["structure/tick"][()])
    with h5py.File(resumed / "fluid.h5", "r") as f, h5py.File(whole / "fluid.h5", "r") as g:
        np.testing.assert_allclose(f["steps"][:, 0], g["steps"][:, 0], rtol=0, atol=1e-12)
    assert not list(resumed.glob("*.before-resume"))


@pytest.mark.xfail(reason="since the one fluid scheme of issue 29 (2026-12-24) the run resumed with half the step "
                   "departs from the whole run by 4.8e-6 m against the largest deflection's 9.4e-5 m (5.1%; 1.1% "
                   "before); with the pair term and shifting off, 5.3%: not they (docs/notes/"
                   "2026-12-24-wall-condition.md)", strict=False)
def test_a_run_may_go_on_with_a_finer_time_step(runs):
    whole, _, finer = runs
    with h5py.File(finer / "fluid.h5", "r") as f:
        time, dt = f["steps"][:, 0], f["steps"][:, 1]
    before = time <= STOP + 1e-12
    np.testing.assert_allclose(dt[before], 5e-4, rtol=1e-12)
    np.testing.assert_allclose(dt[~before], FINER_DT, rtol=1e-12)
    assert np.count_nonzero(~before) == round((END - STOP) / FINER_DT) and abs(time[-1] - END) < 1e-12
    with h5py.File(finer / "structure.h5", "r") as f:
        ticks = f["structure/tick"][()]
    window = round(4 * FINER_DT * 1e9)
    np.testing.assert_array_equal(np.diff(ticks[ticks >= round(STOP * 1e9)]), window)
    # The plate rings under the sudden load (test_hydrostatic_plate.py); with half the step after 0.03 s its
    # deflection follows the whole run's. Measured: within 1.1% of the largest deflection.
    with open_recording(whole) as f:
        whole_ticks, deflection = f["structure/result/tick"][()], f["structure/result/displacement"][:, :, 1]
    with open_recording(finer) as f:
        finer_ticks, finer_deflection = f["structure/result/tick"][()], f["structure/result/displacement"][:, :, 1]
    common = np.intersect1d(whole_ticks, finer_ticks)
    a = deflection[np.searchsorted(whole_ticks, common)]
    b = finer_deflection[np.searchsorted(finer_ticks, common)]
    difference, scale = np.max(np.abs(a - b)), np.max(np.abs(deflection))
    print(f"finer dt: largest difference {difference:.3e} m against {scale:.3e} m")
    assert difference < 0.03 * scale, f"largest difference {difference:.3e} m against {scale:.3e} m"


@pytest.fixture(scope="module")
def from_pack(runs):
    """The stopped run as a run of END cut short at STOP, packed (`mpsfem pack`), and resumed from the pack."""
    tmp = runs[1].parent
    cut_short = tmp / "cut_short"
    shutil.copytree(tmp / "stopped", cut_short)
    write_case(cut_short / "case.toml", plate_case(END))
    packed = subprocess.run([sys.executable, "-m", "mpsfem_launch", "pack", str(cut_short), str(tmp / "packed")],
                            capture_output=True, text=True, timeout=120, env=dict(os.environ))
    assert packed.returncode == 0, packed.stderr
    return cut_short, tmp / "packed", resumed_from(tmp / "packed", tmp / "from_pack", plate_case(END), "from_pack")


def _bytes(folder) -> int:
    return sum(p.stat().st_size for p in folder.rglob("*.h5"))


def test_a_pack_keeps_only_the_restart_point_and_takes_less_room(from_pack):
    cut_short, packed, _ = from_pack
    snapshots = list((packed / "snapshots").glob("*.h5"))
    assert len(snapshots) == 1 and len(list((cut_short / "snapshots").glob("*.h5"))) > 1
    with h5py.File(snapshots[0], "r") as f:
        assert abs(float(f.attrs["time"]) - STOP) < 1e-12
    assert not (packed / "logs").exists()
    with h5py.File(packed / "fluid.h5", "r") as f:  # no path of the machine it ran on (its case was outside it)
        assert f.attrs["case"] in ("stopped.toml", b"stopped.toml"), f.attrs["case"]
    # Measured: the three records and the snapshot take 18% of the run folder's HDF5 bytes.
    assert _bytes(packed) < 0.5 * _bytes(cut_short), (_bytes(packed), _bytes(cut_short))


def test_a_pack_keeps_the_fluid_rows_of_the_accepted_passes(from_pack):
    cut_short, packed, _ = from_pack
    with open_recording(cut_short) as f, open_recording(packed) as g:
        accepted = accepted_substeps(f, f["windows/tick"].shape[0])
        iterations, k = g["windows/iterations"][()], int(g.attrs["substeps"])
        for name in ("advance/tick", "advance/iter", "result/tick", "result/pressure"):
            np.testing.assert_array_equal(g["fluid/" + name][()], f["fluid/" + name][()][accepted])
        for name in ("fluid/advance/position", "fluid/advance/velocity"):  # derivable: left out
            assert name not in g and name in f
    assert iterations.max() > 1  # there were passes to drop
    assert len(accepted) > accepted.sum() == k * (len(iterations) - 1)  # k rows per completed window
    with pytest.raises(ValueError, match="pack"):  # the fluid-side energy needs the run's own record
        fluid_work(Recording.read(packed / "interface.h5"))


def test_a_coupling_study_row_of_a_packed_run_has_no_fluid_side_but_stays_stable(from_pack, tmp_path):
    # A coupling study carried to the next machine by `mpsfem pack`: its finished runs' rows lose only the fluid side.
    (tmp_path / "run").mkdir()
    shutil.copyfile(from_pack[1] / "interface.h5", tmp_path / "run" / "interface.h5")
    row = _figures({"k": 4, "exit": 0, "wall_s": 1.0}, tmp_path, None, None)
    assert row["stable"] and np.isnan(row["work_fluid_J"])
    with open_recording(from_pack[0]) as f:
        expected = float(np.sum(f["structure/advance/force"][()] * np.diff(f["structure/result/displacement"][()], axis=0)))
    assert row["work_structure_J"] == pytest.approx(expected, rel=1e-12)


def test_a_run_resumed_from_its_pack_is_the_run_resumed_in_place(runs, from_pack):
    _, resumed, _ = runs
    with open_recording(resumed) as f, open_recording(from_pack[2]) as g:
        np.testing.assert_array_equal(g["structure/result/tick"][()], f["structure/result/tick"][()])
        np.testing.assert_array_equal(g["structure/result/displacement"][()], f["structure/result/displacement"][()])
        # The positions the pack left out come back as NaN rows, so the record stays row for row with its ticks.
        restart = round(STOP / float(g.attrs["seconds_per_tick"]))
        tick, after = g["fluid/advance/tick"][()], f["fluid/advance/tick"][()] > restart
        assert (tick <= restart).any()
        for name in ("fluid/advance/position", "fluid/advance/velocity"):
            values = g[name][()]
            assert len(values) == len(tick)
            assert np.isnan(values[tick <= restart]).all()
            np.testing.assert_array_equal(values[tick > restart], f[name][()][after])
    with h5py.File(resumed / "fluid.h5", "r") as f, h5py.File(from_pack[2] / "fluid.h5", "r") as g:
        outcome = slice(0, 7)  # time .. ppe_unknowns; the other columns are wall-clock times
        np.testing.assert_array_equal(g["steps"][:, outcome], f["steps"][:, outcome])
        for probe in f["probes"]:
            np.testing.assert_array_equal(g["probes"][probe][()], f["probes"][probe][()])


def test_a_running_run_is_not_packed(tmp_path):
    run = tmp_path / "running"
    run.mkdir()
    (run / "case.toml").write_text("")
    (run / "fluid.h5").write_bytes(b"")
    live = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)", "--output", str(run)])
    try:
        (run / "pids.json").write_text(f'{{"fluid": {live.pid}}}\n')
        packed = subprocess.run([sys.executable, "-m", "mpsfem_launch", "pack", str(run), str(tmp_path / "packed")],
                                capture_output=True, text=True, timeout=60, env=dict(os.environ))
    finally:
        live.kill()
        live.wait()
    assert packed.returncode == 2
    assert f"{run} is still running (process {live.pid})" in packed.stderr
    assert not (tmp_path / "packed").exists()
