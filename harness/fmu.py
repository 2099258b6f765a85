"""Where the FMU is and what modelDescription.xml says about its variables."""

import functools
import os
from pathlib import Path

from fmpy import read_model_description

REPO = Path(__file__).resolve().parent.parent
DEFAULT_FMU = Path(os.environ.get("GLIDER_FMU", REPO / "build" / "Glider.fmu"))
MODEL_DESCRIPTION = REPO / "modelDescription.xml"


@functools.lru_cache(maxsize=None)
def model_description(path=MODEL_DESCRIPTION):
    return read_model_description(str(path))


def parameter_defaults(path=MODEL_DESCRIPTION):
    """{name: start} of every parameter, as modelDescription.xml declares them."""
    return {v.name: float(v.start) for v in model_description(path).modelVariables
            if v.causality == "parameter"}


def require_fmu(fmu=DEFAULT_FMU):
    fmu = Path(fmu)
    if not fmu.exists():
        raise FileNotFoundError(f"{fmu} does not exist: run ./build.sh first")
    return fmu
