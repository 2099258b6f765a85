import subprocess
import sys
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


@pytest.fixture(scope="session")
def fmu():
    """Build the FMU from the current sources once per test session."""
    subprocess.run(["bash", str(REPO / "build.sh")], check=True, cwd=REPO, capture_output=True)
    return FMU
