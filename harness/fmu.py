"""Where the FMU is and what modelDescription.xml says about its variables."""

import functools
import os
import zipfile
from pathlib import Path

from fmpy import read_model_description

from .errors import UsageError

REPO = Path(__file__).resolve().parent.parent
DEFAULT_FMU = Path(os.environ.get("GLIDER_FMU", REPO / "build" / "Glider.fmu"))
MODEL_DESCRIPTION = REPO / "modelDescription.xml"
# What the harness reads and sets: an FMU without these is not the glider.
GLIDER_INPUT = "ballast_mass"
GLIDER_OUTPUTS = ("x", "z", "theta", "speed", "alpha", "glide_path_angle", "tank_mass", "tank_mass_rate",
                  "net_buoyancy")


@functools.lru_cache(maxsize=None)
def model_description(path=MODEL_DESCRIPTION):
    return read_model_description(str(path))


def parameter_defaults(path=MODEL_DESCRIPTION):
    """{name: start} of every parameter, as modelDescription.xml declares them."""
    return {v.name: float(v.start) for v in model_description(path).modelVariables
            if v.causality == "parameter"}


def require_fmu(fmu=DEFAULT_FMU):
    """The path of a glider FMU (a .fmu archive or an unzipped folder), or UsageError saying what it is not."""
    fmu = Path(fmu)
    if not fmu.exists():
        raise UsageError(f"{fmu} does not exist: run ./build.sh first")
    if fmu.is_file() and not zipfile.is_zipfile(fmu):
        raise UsageError(f"{fmu} is not an FMU (not a zip archive): give --fmu build/Glider.fmu")
    glider_model_description(str(fmu), fmu.stat().st_mtime_ns)
    return fmu


@functools.lru_cache(maxsize=8)
def glider_model_description(fmu, mtime=None):
    description = Path(fmu) / "modelDescription.xml" if Path(fmu).is_dir() else fmu
    try:
        md = read_model_description(str(description))
    except Exception as error:  # fmpy raises whatever its XML and zip readers raise
        raise UsageError(f"{fmu} is not an FMU: {error}") from None
    variables = {v.name: v for v in md.modelVariables}
    if md.coSimulation is None:
        raise UsageError(f"{fmu} ({md.modelName}) has no co-simulation interface: give --fmu build/Glider.fmu")
    if GLIDER_INPUT not in variables or variables[GLIDER_INPUT].causality != "input":
        inputs = [v.name for v in md.modelVariables if v.causality == "input"]
        raise UsageError(f"{fmu} ({md.modelName}) has no input {GLIDER_INPUT!r} (its inputs: "
                         f"{', '.join(inputs) or 'none'}): it is not the glider; give --fmu build/Glider.fmu")
    missing = [n for n in GLIDER_OUTPUTS if n not in variables]
    if missing:
        raise UsageError(f"{fmu} ({md.modelName}) has no output(s) {', '.join(missing)}: it is not the glider")
    return md
