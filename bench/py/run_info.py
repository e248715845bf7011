"""What a run was measured on: machine, compiler, commit, date, peer
versions. Stored beside the CSV as run-info.json and printed in the page."""
import datetime
import os
import platform
import re
import shutil
import subprocess


def _output(argv, cwd=None):
    try:
        proc = subprocess.run(argv, capture_output=True, text=True, cwd=cwd, timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return ""
    return proc.stdout.strip() if proc.returncode == 0 else ""


def cpu_model():
    found = re.search(r"^Model name:\s*(.+)$", _output(["lscpu"]), re.M)
    return found.group(1).strip() if found else platform.processor() or "unknown"


def compiler(build_dir):
    """The C++ compiler CMake configured the build with, and its version."""
    cache = os.path.join(build_dir, "CMakeCache.txt")
    path = ""
    if os.path.isfile(cache):
        with open(cache, encoding="utf-8", errors="replace") as f:
            found = re.search(r"^CMAKE_CXX_COMPILER:\w+=(.+)$", f.read(), re.M)
        path = found.group(1).strip() if found else ""
    version = _output([path or "c++", "--version"]).splitlines()
    return version[0] if version else path or "unknown"


def build_type(build_dir):
    cache = os.path.join(build_dir, "CMakeCache.txt")
    if not os.path.isfile(cache):
        return "unknown"
    with open(cache, encoding="utf-8", errors="replace") as f:
        found = re.search(r"^CMAKE_BUILD_TYPE:\w+=(.*)$", f.read(), re.M)
    return found.group(1).strip() if found else "unknown"


def commit(source_dir):
    head = _output(["git", "rev-parse", "HEAD"], cwd=source_dir) or "unknown"
    dirty = _output(["git", "status", "--porcelain", "--untracked-files=no"], cwd=source_dir)
    return head + (" (with uncommitted changes)" if dirty else "")


def debian_version(package):
    if not shutil.which("dpkg-query"):
        return ""
    return _output(["dpkg-query", "-W", "-f=${Version}", package])


def collect(source_dir, build_dir, pinned_to, memory_source, plan):
    return {
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "plan": plan,
        "cpu": cpu_model(),
        "cores": os.cpu_count(),
        "pinned_to": pinned_to,
        "load_average_at_start": round(os.getloadavg()[0], 2),
        "kernel": platform.release(),
        "compiler": compiler(build_dir),
        "build_type": build_type(build_dir),
        "commit": commit(source_dir),
        "peak_rss_from": memory_source,
        "draco": debian_version("draco"),
        "pcl": debian_version("libpcl-dev"),
        "python": platform.python_version(),
    }
