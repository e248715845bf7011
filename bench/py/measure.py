"""Runs one step of a codec (an encoder or a decoder process) pinned to the
bench cores and measures its wall time and peak resident memory."""
import os
import re
import shutil
import subprocess
import time
from dataclasses import dataclass

GNU_TIME = "/usr/bin/time"


class BenchError(RuntimeError):
    pass


@dataclass
class StepCost:
    seconds: float
    peak_rss_kib: int


def run_checked(argv, what, capture=True):
    """Runs argv unpinned and untimed (metrics, info, synth); returns stdout."""
    proc = subprocess.run(argv, stdout=subprocess.PIPE if capture else subprocess.DEVNULL,
                          stderr=subprocess.PIPE, text=True)
    if proc.returncode != 0:
        raise BenchError(f"{what}: `{' '.join(argv)}` exited {proc.returncode}: {proc.stderr.strip()[-1500:]}")
    return proc.stdout if capture else ""


class PinnedRunner:
    """Wall seconds come from the monotonic clock around the process (GNU
    time's own clock has 10 ms steps, too coarse for the small clouds); peak
    RSS from GNU time -v, which reports the kernel's maxrss of the process."""

    def __init__(self, cores, scratch):
        self.prefix = ["taskset", "-c", cores] if cores and shutil.which("taskset") else []
        self.pinned_to = cores if self.prefix else "not pinned (no taskset)"
        self.log = os.path.join(scratch, "gnu-time.log")
        self.memory_source = "GNU time -v" if os.access(GNU_TIME, os.X_OK) else "wait4 rusage"

    def run(self, argv, what):
        if self.memory_source == "GNU time -v":
            return self._run_gnu_time(argv, what)
        return self._run_wait4(argv, what)

    def _run_gnu_time(self, argv, what):
        command = [GNU_TIME, "-v", "-o", self.log] + self.prefix + list(argv)
        start = time.perf_counter()
        proc = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        seconds = time.perf_counter() - start
        if proc.returncode != 0:
            raise BenchError(f"{what}: `{' '.join(argv)}` exited {proc.returncode}: "
                             f"{proc.stderr.strip()[-1500:]}")
        with open(self.log, encoding="utf-8") as log:
            found = re.search(r"Maximum resident set size \(kbytes\): (\d+)", log.read())
        if not found:
            raise BenchError(f"{what}: GNU time wrote no peak RSS to {self.log}")
        return StepCost(seconds, int(found.group(1)))

    def _run_wait4(self, argv, what):
        # Without GNU time the same kernel figure comes from wait4 directly.
        start = time.perf_counter()
        proc = subprocess.Popen(self.prefix + list(argv), stdout=subprocess.DEVNULL,
                                stderr=subprocess.PIPE, text=True)
        stderr = proc.stderr.read()
        _, status, usage = os.wait4(proc.pid, 0)
        seconds = time.perf_counter() - start
        code = os.waitstatus_to_exitcode(status)
        if code != 0:
            raise BenchError(f"{what}: `{' '.join(argv)}` exited {code}: {stderr.strip()[-1500:]}")
        return StepCost(seconds, int(usage.ru_maxrss))
