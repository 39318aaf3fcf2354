"""`./mpsfem run CASE`: start the processes a scene needs and see them through."""

from __future__ import annotations

import json
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

from mpsfem_protocol import SECONDS_PER_TICK

from .overrides import OverrideError, write_variant
from .processes import Process, cpu_summary, stop_all
from .progress import Progress
from .restart_point import common_restart_tick
from .scene import COUPLER, ROOT, CaseError, Scene, load_scene

DEFAULT_CASE = ROOT / "cases" / "small_wave_plate.toml"  # what `./mpsfem run` runs when given no case
DEMO = ROOT / "cases" / "demo.toml"  # the analytic participants: the tests' and `study coupling`'s case


def say(text: str) -> None:
    print(f"mpsfem: {text}", file=sys.stderr, flush=True)


def _wait_for_participants_file(path: Path, coupler: Process, timeout_s: float = 30.0) -> dict:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if path.exists():
            return json.loads(path.read_text())
        if coupler.poll() is not None:
            return {}
        time.sleep(0.02)
    return {}


def _clear_h5_flags(output: Path) -> None:
    # A writer that died leaves its SWMR flag set; clear it so every HDF5 tool opens the file.
    if shutil.which("h5clear") is None:
        return
    for file in output.glob("*.h5"):
        subprocess.run(["h5clear", "-s", str(file)], capture_output=True)


def _start(scene: Scene, progress: Progress, resume: bool = False, start_tick: int = 0) -> tuple[list[Process], float]:
    logs = scene.output / "logs"
    base = ["--case", str(scene.case), "--output", str(scene.output)]
    if not scene.coupled:
        resume_flag = ["--resume"] if resume else []
        return [Process("fluid", [*scene.fluid, *base, *resume_flag], logs / "fluid.log", progress.update,
                        scene.fluid_solver)], 3.0
    participants_file = scene.output / "participants.json"
    participants_file.unlink(missing_ok=True)
    resume_at = ["--start-tick", str(start_tick)] if start_tick > 0 else []
    coupler = Process("coupler", [*COUPLER, *base, "--participants-file", str(participants_file), *resume_at],
                      logs / "coupler.log", progress.update)
    settings = _wait_for_participants_file(participants_file, coupler)
    if not settings:
        return [coupler], 0.0
    flags = [
        "--endpoint", settings["endpoint"],
        "--heartbeat", str(settings["heartbeat"]),
        "--silence", str(settings["silence_timeout"]),
        "--step-timeout", str(settings["step_timeout"]),
    ]
    fluid = Process("fluid", [*scene.fluid, *base, *flags], logs / "fluid.log", program=scene.fluid_solver)
    structure = Process("structure", [*scene.structure, *base, *flags], logs / "structure.log",
                        program=scene.structure_solver)
    return [coupler, fluid, structure], float(settings["silence_timeout"])


def _reported_disconnected(processes: list[Process]) -> Process | None:
    """The participant the coupler's last lines report as gone ("coupler: structure failed: disconnected ...")."""
    coupler = next((p for p in processes if p.role == "coupler"), None)
    if coupler is None:
        return None
    for line in reversed(coupler.tail):
        for p in processes:
            if f"{p.role} failed: disconnected" in line:
                return p
    return None


def _cause(processes: list[Process], first: Process) -> Process:
    """The process whose failure stopped the run. When one dies the others react within milliseconds (the
    coupler exits 3 on a lost participant, a participant it aborted exits 1), often before the launcher's next
    look, so the first one seen stopped is often not the cause. In order: a process ended by a signal that the
    launcher did not send (a kill, a crash); the participant the coupler reports as disconnected; the coupler,
    when the first seen is a participant it aborted; else the first seen."""
    killed = [p for p in processes if p.killed_by_signal() is not None]
    if killed:
        return first if first in killed else killed[0]
    lost = _reported_disconnected(processes)
    if lost is not None:
        return lost
    coupler = next((p for p in processes if p.role == "coupler"), None)
    aborted = any("aborted by the coupler" in line for line in first.tail)
    return coupler if aborted and coupler is not None and coupler.popen.returncode != 0 else first


def _failure_headline(cause: Process) -> str:
    killed = cause.killed_by_signal()
    if killed is not None:
        return f"run failed: {cause.label} was killed by {killed.name}"
    return f"run failed: {cause.role} stopped first ({cause.describe_exit()})"


def _report_failure(processes: list[Process], cause: Process, scene: Scene) -> None:
    say(_failure_headline(cause))
    for p in processes:
        last = next((line for line in reversed(p.tail) if line.strip()), "")
        say(f"  {p.role:9s} {p.describe_exit():18s} {last}")
    if cause.tail:
        say(f"last lines of {cause.log}:")
        for line in list(cause.tail)[-10:]:
            print(f"    {line}", file=sys.stderr)
    say(f"outputs written so far are in {scene.output}")


INTERRUPTED = 130  # the exit status of a run stopped from outside (Ctrl-C, SIGTERM): resumable


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def run_case(case: Path | None, output: Path | None = None, resume: bool = False, overrides: list[str] = ()) -> int:
    """Runs case (the default case when None) into output. With overrides (`section.key=value`), runs the variant that
    they make of it, written to output/case.toml; output must then be given, so the variant cannot overwrite
    the case's own run."""
    case = case or DEFAULT_CASE
    try:
        if overrides:
            if output is None:
                raise CaseError("--set makes a variant of the case: name its output folder with --output")
            case = write_variant(case, list(overrides), output / "case.toml")
        scene = load_scene(case, output)
    except (CaseError, OverrideError) as e:
        say(str(e))
        return 2
    start_tick = 0
    if resume and scene.coupled:
        _clear_h5_flags(scene.output)
        start_tick = common_restart_tick(scene.case, scene.output)
        if start_tick > 0:
            say(f"resuming at t = {start_tick * SECONDS_PER_TICK:.6g} s, the latest window end where every process saved its state")
        else:
            say(f"no window end in {scene.output} where every process saved its state: starting from t = 0")
    scene.output.mkdir(parents=True, exist_ok=True)
    if scene.case != (scene.output / "case.toml").resolve():
        shutil.copyfile(scene.case, scene.output / "case.toml")
    kind = "coupled: coupler + fluid + structure" if scene.coupled else "fluid only"
    say(f"running {scene.name} ({kind}); outputs in {scene.output}")

    progress = Progress(scene.name)
    processes: list[Process] = []
    signal.signal(signal.SIGTERM, _interrupt)
    try:
        processes, silence_s = _start(scene, progress, resume, start_tick)
        (scene.output / "pids.json").write_text(json.dumps({p.role: p.popen.pid for p in processes}) + "\n")
        first_failure, failed_at = None, 0.0
        while True:
            codes = [p.poll() for p in processes]
            if first_failure is None:
                first_failure = next((p for p, c in zip(processes, codes) if c not in (None, 0)), None)
                failed_at = time.monotonic()
            if all(c is not None for c in codes):
                break
            # Exit code 2 is bad input: nothing to wait for. Otherwise the others notice a
            # failure within the liveness timeout; past that, stop them.
            if first_failure is not None and (
                first_failure.popen.returncode == 2 or time.monotonic() - failed_at > silence_s + 2.0
            ):
                break
            time.sleep(0.05)
    except KeyboardInterrupt:
        progress.close()
        stop_all(processes)
        _clear_h5_flags(scene.output)
        say(f"interrupted; stopped {', '.join(p.role for p in processes)}; outputs so far are in {scene.output}")
        return INTERRUPTED
    stop_all(processes)
    progress.close()
    failed = [p for p in processes if p.popen.returncode != 0]
    if failed:
        _clear_h5_flags(scene.output)
        _report_failure(processes, _cause(processes, first_failure or failed[0]), scene)
        return 1
    say(f"done in {time.monotonic() - progress.started:.1f} s; outputs in {scene.output}")
    cpu = cpu_summary(processes)
    if cpu is not None:
        say(cpu)
    _point_at_results(scene.output)
    return 0


def _point_at_results(output: Path) -> None:
    """The first things to look at: the summary figure (written now) and the particles for ParaView."""
    from mpsfem_analysis.summary import write_summary  # matplotlib: loaded only once a run is done

    try:
        summary = write_summary(output)
    except (OSError, KeyError, ValueError) as e:
        say(f"could not write the summary figure: {e}")
        summary = None
    if summary is not None:
        say(f"summary figure (gauges, pressure, deflection against time): {summary}")
    if (output / "snapshots.xdmf").exists():
        say(f"particles over time, for ParaView: {output / 'snapshots.xdmf'}")
