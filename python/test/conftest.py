"""Shared fixtures of the argus Python tests: the build's binaries, a DDS domain of the
test's own (the same lock files as the C++ tests' DomainLease, so the two never share one),
and a scenario recording made once per session."""

import fcntl
import os
import random
import shutil
import signal
import subprocess
import tempfile
from pathlib import Path

import pytest

BIN = Path(os.environ.get("ARGUS_BIN_DIR", Path(__file__).resolve().parents[2] / "build" / "bin"))
SOURCE = Path(os.environ.get("ARGUS_SOURCE_DIR", Path(__file__).resolve().parents[2]))
LOCK_DIR = Path("/tmp/argus-test-domains")  # tests/support/domain.cpp: ids 1..100


def binary(name: str) -> str:
    path = BIN / name
    if not path.exists():
        pytest.fail(f"{path} is missing: build first (deploy/run.sh build)")
    return str(path)


@pytest.fixture(scope="session")
def domain():
    """A domain id no other test uses while this session runs (flock on its lock file)."""
    if not LOCK_DIR.exists():
        LOCK_DIR.mkdir(mode=0o1777, exist_ok=True)
        os.chmod(LOCK_DIR, 0o1777)
    start = random.randrange(100)
    for i in range(100):
        ident = 1 + (start + i) % 100
        path = LOCK_DIR / f"domain_{ident}.lock"
        try:
            fd = os.open(path, os.O_RDONLY | os.O_CREAT, 0o444)
        except OSError:
            continue
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(fd)
            continue
        try:
            yield ident
        finally:
            os.close(fd)
        return
    pytest.fail("no free DDS domain among 1..100")


@pytest.fixture(scope="session")
def workdir():
    d = Path(tempfile.mkdtemp(prefix="argus_py_"))
    yield d
    shutil.rmtree(d, ignore_errors=True)


def run(args, timeout=300, **kw):
    """Runs a command in a process group of its own; on a timeout the whole group goes."""
    p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                         start_new_session=True, **kw)
    try:
        out, _ = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        out, _ = p.communicate()
        pytest.fail(f"{args[0]} did not finish in {timeout} s:\n{out}")
    return p.returncode, out


@pytest.fixture(scope="session")
def scenario_recording(domain, workdir):
    """The surveillance scenario (lockstep: wide camera, tracker, gaze, stereo eyes, head plant,
    recorder) run once; its recording's path."""
    code, out = run([binary("argus"), "launch", str(SOURCE / "deploy/surveillance/launch.pbtxt"),
                     "--domain", str(domain), "--run-root", str(workdir / "runs")])
    assert code == 0, out
    found = sorted((workdir / "runs").rglob("*.mcap"))
    assert found, f"no recording under {workdir / 'runs'}:\n{out}"
    return found[0]
