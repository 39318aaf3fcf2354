"""Child processes of a run: started with their logs in the output folder, watched,
and stopped together."""

from __future__ import annotations

import ctypes
import resource
import signal
import subprocess
import threading
from collections import deque
from pathlib import Path
from typing import Callable

_PR_SET_PDEATHSIG = 1


def _die_with_parent() -> None:
    # A child must not outlive the launcher, even if the launcher is killed outright.
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)


class Process:
    """One participant: its output goes to logs/<role>.log; lines starting with
    '@progress ' are handed to `on_progress` instead. `program` names it in reports (the case's solver,
    e.g. fem-beam; by default the program's file name)."""

    def __init__(self, role: str, command: list[str], log: Path, on_progress: Callable[[str], None] | None = None,
                 program: str | None = None):
        self.role = role
        self.command = command
        self.program = program or Path(command[0]).name
        # Set when the launcher itself signals the process: its death by that signal is then no fault of its own.
        self.stopped_by_launcher = False
        self.cpu_s: float | None = None  # user + system CPU seconds, once the process has ended
        self.log = log
        self.tail: deque[str] = deque(maxlen=12)
        log.parent.mkdir(parents=True, exist_ok=True)
        self._log_file = open(log, "w", buffering=1)
        self._log_file.write("$ " + " ".join(command) + "\n")
        self.popen = subprocess.Popen(
            command,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
            text=True,
            bufsize=1,
            start_new_session=True,
            preexec_fn=_die_with_parent,
        )
        self._on_progress = on_progress
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        assert self.popen.stdout is not None
        for line in self.popen.stdout:
            if line.startswith("@progress ") and self._on_progress:
                self._on_progress(line)
                continue
            self._log_file.write(line)
            self.tail.append(line.rstrip("\n"))

    def poll(self) -> int | None:
        return self._reap(self.popen.poll)

    def _reap(self, wait: Callable[[], int | None]) -> int | None:
        """Runs `wait` (poll or wait); when it reaps the process, books the CPU time the process used: the
        growth of this launcher's children's total across the call (only this thread reaps children)."""
        if self.popen.returncode is not None:
            return self.popen.returncode
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        code = wait()
        if code is not None:
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            self.cpu_s = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        return code

    def finish_log(self) -> None:
        self._reader.join(timeout=2.0)
        self._log_file.close()

    def stop(self, grace_s: float = 2.0) -> None:
        if self.popen.poll() is not None:
            return
        self.stopped_by_launcher = True
        self.popen.send_signal(signal.SIGTERM)
        # A process that was stopped (SIGSTOP, a debugger, a suspended terminal job) holds the SIGTERM until it runs
        # again: let it run, so that it ends now rather than at the grace period's SIGKILL.
        self.popen.send_signal(signal.SIGCONT)
        try:
            self._reap(lambda: self.popen.wait(timeout=grace_s))
        except subprocess.TimeoutExpired:
            self.popen.kill()
            self._reap(self.popen.wait)

    @property
    def label(self) -> str:
        return f"{self.role} ({self.program})"

    def killed_by_signal(self) -> signal.Signals | None:
        """The signal that ended the process from outside the launcher (a kill, a crash), or None."""
        code = self.popen.returncode
        if code is None or code >= 0 or self.stopped_by_launcher:
            return None
        return signal.Signals(-code)

    def describe_exit(self) -> str:
        code = self.popen.returncode
        if code is None:
            return "still running"
        if code < 0:
            return f"killed by {signal.Signals(-code).name}"
        return f"exit {code}"


def cpu_summary(processes: list[Process]) -> str | None:
    """One line of the CPU seconds each process used and, for a coupled run, the coupler's and the structure's
    share of the three (what the partitioning costs beside the fluid)."""
    if any(p.cpu_s is None for p in processes):
        return None
    line = "cpu: " + ", ".join(f"{p.role} {p.cpu_s:.2f} s" for p in processes)
    total = sum(p.cpu_s for p in processes)
    others = sum(p.cpu_s for p in processes if p.role in ("coupler", "structure"))
    if len(processes) > 1 and total > 0:
        line += f"; the coupler and the structure {others / total:.1%} of it"
    return line


def stop_all(processes: list[Process]) -> None:
    for p in processes:
        p.stop()
    for p in processes:
        p.finish_log()
