import os
import subprocess
import sys
import tempfile
from pathlib import Path

import fmpy
import pytest

REPO = Path(__file__).resolve().parent.parent
FMU = REPO / "build" / "Glider.fmu"
FMI_HEADERS = str(Path(fmpy.__file__).parent / "c-code")


def harness(*args, cwd=REPO, timeout=300, **kwargs):
    """python3 -m harness with these arguments, its output captured."""
    return subprocess.run([sys.executable, "-m", "harness", *map(str, args)], cwd=cwd, capture_output=True,
                          text=True, timeout=timeout, **kwargs)


def one_line_error(run, status, *words):
    """Exit status as given, exactly one line on stderr containing the words, and no traceback."""
    assert run.returncode == status, (run.stdout, run.stderr)
    lines = [line for line in run.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, run.stderr
    for word in words:
        assert word in lines[0], lines[0]
    assert "Traceback" not in run.stderr + run.stdout


def build():
    subprocess.run(["bash", str(REPO / "build.sh")], check=True, cwd=REPO, capture_output=True)


def pytest_configure(config):
    """A run on workers (pytest-xdist, pyproject.toml) builds the FMUs once, here in its controller, before any
    worker starts: build.sh clears the folders that the tests read, so no worker may build while others run."""
    if not hasattr(config, "workerinput") and getattr(config.option, "numprocesses", None):
        build()


@pytest.fixture(scope="session", autouse=True)
def temporary_folder(tmp_path_factory):
    """The run's temporary files (the FMUs fmpy unzips, which it leaves behind when a flight raises; the
    tests' own; the subprocesses') in a folder of pytest's, which pytest prunes, not in the machine's."""
    folder, before = tmp_path_factory.mktemp("tmp"), os.environ.get("TMPDIR")
    os.environ["TMPDIR"] = str(folder)
    tempfile.tempdir = None  # gettempdir() reads TMPDIR again
    yield folder
    if before is None:
        del os.environ["TMPDIR"]
    else:
        os.environ["TMPDIR"] = before
    tempfile.tempdir = None


@pytest.fixture(scope="session")
def fmu(request):
    """The FMUs built from the current sources once per test run (by pytest_configure on workers)."""
    if not hasattr(request.config, "workerinput"):  # no workers (-n 0, -p no:xdist): this session is the run
        build()
    return FMU
