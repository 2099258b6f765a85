import subprocess
from pathlib import Path

import fmpy
import pytest

REPO = Path(__file__).resolve().parent.parent
FMU = REPO / "build" / "Glider.fmu"
FMI_HEADERS = str(Path(fmpy.__file__).parent / "c-code")


@pytest.fixture(scope="session")
def fmu():
    """Build the FMU from the current sources once per test session."""
    subprocess.run(["bash", str(REPO / "build.sh")], check=True, cwd=REPO, capture_output=True)
    return FMU
