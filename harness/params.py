"""Parameter files (--params FILE): a JSON object of name -> number, as `calibrate` writes them.

Names are those --param takes (the FMU's parameters and the inputs a flight holds, harness.validate's
parameter_bounds), or the replay's own (REPLAY_PARAMETERS), which only `replay` and `calibrate` use;
`fly`, `trim` and `sweep` take the FMU's and leave the replay's aside. The keys "fit" (what calibrate
adds: RMS, standard errors) and "vehicle" (a vehicle file's name and sources) are not parameters and are
skipped. A name given twice is refused.
"""

import json
import math
import os
import tempfile
from pathlib import Path

from .errors import OutputError, UsageError
from .output import make_folders, remove_folders

REPLAY_PARAMETERS = {
    "neutral_mass": "kg: water in the tank when the pump reports zero pumped volume",
    "ballast_density": "kg/m3: the water in which the glider is neutral with the pump at ballast_pumped (v follows)",
    "ballast_pumped": "m3: the pumped volume at which the glider was trimmed neutral (positive: lighter)",
    "hull_compressibility": "1/Pa: the hull's volume shrinks as v (1 - hull_compressibility p)",
    "fin_offset": "rad: the recorded fin angle at which the glider holds its heading (rudder_angle = m_fin - fin_offset)",
    "roll_offset": "rad: what the glider's attitude sensor reads with the glider level (its roll is m_roll - roll_offset)",
    "attitude_misalignment": "rad: the attitude sensor's frame turned about the hull's vertical axis (it reads roll + "
                             "attitude_misalignment * tan(pitch), to first order)",
}
METADATA_KEYS = ("fit", "vehicle")  # calibrate's report; a vehicle file's name, description and sources


class ParamsError(ValueError):
    """A parameter file that cannot be used; the message names the file and the problem."""


def load_params(path):
    """{name: float} from a parameter file, every name known and every value a finite number."""
    from .validate import parameter_bounds
    path = Path(path)

    def no_duplicates(pairs):
        names = [name for name, _ in pairs]
        repeated = sorted({name for name in names if names.count(name) > 1})
        if repeated:
            raise ParamsError(f"{path}: {', '.join(repeated)} is given more than once (JSON would keep the last "
                              f"silently): keep one")
        return dict(pairs)
    try:
        data = json.loads(path.read_text(), object_pairs_hook=no_duplicates)
    except OSError as error:
        raise ParamsError(f"{path}: cannot read it ({error.strerror})") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise ParamsError(f"{path}: not a JSON file ({error})") from None
    if not isinstance(data, dict):
        raise ParamsError(f"{path}: expected a JSON object of parameter name -> number")
    known = set(parameter_bounds()) | set(REPLAY_PARAMETERS)  # the names --param takes, and the replay's own
    params = {}
    for name, value in data.items():
        if name in METADATA_KEYS:
            continue
        if name not in known:
            raise ParamsError(f"{path}: unknown parameter {name!r}")
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ParamsError(f"{path}: {name} must be a finite number, got {value!r}")
        params[name] = float(value)
    return params


def fmu_params(params):
    """The FMU's parameters of a parameter set (without the replay's own)."""
    return {name: value for name, value in params.items() if name not in REPLAY_PARAMETERS}


def written_by_calibrate(path):
    """Whether path is a parameter file calibrate wrote: a JSON object whose "fit" entry is calibrate's report
    (marked written_by since ballast_density; before that, the report's own keys)."""
    try:
        data = json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return False
    fit = data.get("fit") if isinstance(data, dict) else None
    if not isinstance(fit, dict):
        return False
    return fit.get("written_by") == CALIBRATE_MARK or {"fitted", "train", "samples", "recording"} <= set(fit)


CALIBRATE_MARK = "python -m harness calibrate"


class ParameterFile:
    """The parameter file calibrate writes (--output): checked before any work (a new file, or one calibrate
    wrote before, in a folder it can write), then written whole: a temporary file beside it, renamed into
    place; nothing is left behind when the work fails."""

    def __init__(self, path, option="--output"):
        self.target = Path(path)
        self.option = option
        self._made = []

    def _refuse(self, why):
        raise UsageError(f"{self.option} {self.target}: {why}")

    def prepare(self):
        target = self.target
        if target.is_dir():
            self._refuse("is a folder: give the name of a file to write")
        if target.exists() or target.is_symlink():
            if not target.is_file():
                self._refuse("exists and is not a regular file")
            if not written_by_calibrate(target):
                self._refuse("exists and is not a parameter file calibrate wrote (its \"fit\" entry says so): "
                             "choose a new file")
            self.target = target.resolve()  # write where a link points, not over the link
        parent = self.target.parent
        for folder in (parent, *parent.parents):
            if folder.exists():
                if not folder.is_dir():
                    self._refuse(f"{folder} is a file, not a folder")
                break
        try:
            make_folders(parent, self._made)
            handle, probe = tempfile.mkstemp(prefix=f".{self.target.name}.partial-", dir=parent)
            os.close(handle)
            os.unlink(probe)
        except OSError as error:
            self.discard()
            self._refuse(f"cannot write there ({error.strerror or error})")
        return self

    def commit(self, params, fit=None):
        """Write the file (params, and calibrate's report as "fit"); OutputError if it cannot be written."""
        data = dict(params)
        if fit is not None:
            data["fit"] = fit
        partial = None
        try:
            handle, partial = tempfile.mkstemp(prefix=f".{self.target.name}.partial-", dir=self.target.parent)
            with os.fdopen(handle, "w") as f:
                f.write(json.dumps(data, indent=2) + "\n")
            os.replace(partial, self.target)
            partial = None
        except OSError as error:
            raise OutputError(f"could not write {self.target}: {error.strerror or error}; nothing was written") from None
        finally:
            if partial is not None:
                Path(partial).unlink(missing_ok=True)
        self._made = []

    def discard(self):
        remove_folders(self._made)
        self._made = []


def write_params(path, params, fit=None):
    """Write a parameter file whole (a temporary file renamed into place)."""
    ParameterFile(path).commit(params, fit)
