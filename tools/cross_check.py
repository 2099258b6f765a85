"""Write the FMI cross-check tree of the glider: for each interface (cs, me) and platform (linux64, win64)

    build/cross-check/fmus/2.0/<cs|me>/<platform>/GliderFMU/<version>/Glider/
        Glider.fmu  Glider_in.csv  Glider_ref.csv  Glider_ref.opt  README.md

as the FMI Cross-Check rules (4.1, section 9.1.4) ask of an exported FMU. The reference is a real flight
of the paper's saw-tooth by the FMU through fmpy, on that interface; the version is the one build.sh
stamped into the FMU's generationTool. fmpy.cross_check.validate_vendor_repo accepts the tree (tested).
Run by build.sh, or on its own after it: python3 tools/cross_check.py [--fmu build/Glider.fmu] [--out DIR]
"""

import argparse
import shutil
import sys
from pathlib import Path

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.util import write_csv

REPO = Path(__file__).resolve().parent.parent
PLATFORMS = {"2.0": ["linux64", "win64"]}  # FMI 3.0 would add "3.0": ["x86_64-linux", "x86_64-windows"]
INTERFACES = {"cs": "CoSimulation", "me": "ModelExchange"}
STOP_TIME, OUTPUT_INTERVAL, RELATIVE_TOLERANCE = 2000.0, 1.0, 1e-6
REFERENCE = ["x", "z", "theta", "speed", "tank_mass"]  # the rules recommend at most 10 variables


def paper_schedule(model):
    """The paper schedule (harness/data/paper_schedule.csv, its corners) held over each communication step,
    as a co-simulation master gives it: two rows at each step's time, so that every importer, whatever it
    does between rows, and model exchange (an input event at each step) fly the same input. The other
    inputs are held at their start values."""
    corners = np.genfromtxt(REPO / "harness/data/paper_schedule.csv", delimiter=",", names=True)
    starts = np.arange(0.0, STOP_TIME, OUTPUT_INTERVAL)
    values = np.interp(starts, corners["time"], corners["ballast_mass"])
    others = [(v.name, float(v.start)) for v in model.modelVariables
              if v.causality == "input" and v.name != "ballast_mass"]
    rows = [(time, u, *(start for _, start in others))
            for t, u in zip(starts, values) for time in (t, t + OUTPUT_INTERVAL)]
    return np.array(rows, dtype=[("time", float), ("ballast_mass", float)] + [(name, float) for name, _ in others])


def fly(fmu, interface, schedule):
    """The reference flight: co-simulation by the FMU's own integrator, model exchange by fmpy's CVODE.
    Of the two rows fmpy records at each input event, the one after it is kept."""
    result = simulate_fmu(str(fmu), fmi_type=INTERFACES[interface], stop_time=STOP_TIME,
                          output_interval=OUTPUT_INTERVAL, step_size=OUTPUT_INTERVAL if interface == "cs" else None,
                          relative_tolerance=RELATIVE_TOLERANCE, input=schedule, output=REFERENCE)
    return result[np.append(np.diff(result["time"]) > 0, True)]


def readme(model, interface, platform, tool, version):
    how = ("co-simulation, the FMU's own error-controlled integrator (tolerance 1e-6), 1 s communication steps"
           if interface == "cs" else "model exchange, integrated by fmpy's CVODE (relative tolerance 1e-6)")
    return f"""# {model.modelName}

{model.description}.

Exported by {tool} {version} (`build.sh` of the glider FMU repository) on {model.generationDateAndTime}: an
FMI 2.0 FMU, written in C, with binaries for linux64 and win64 (this folder is the {platform} entry) and
its sources.

## Reference

`{model.modelName}_ref.csv` is the paper schedule of `{model.modelName}_in.csv` (the ballast command
`ballast_mass`, kg, held over each {OUTPUT_INTERVAL:g} s step: two rows at each step's time; the other
inputs at their start values) flown from 0 to
{STOP_TIME:g} s by this FMU through fmpy, {how}, sampled every {OUTPUT_INTERVAL:g} s. The co-simulation and
model-exchange references agree to 1e-4 m. It was computed with the linux64 binary; the win64 binary
flies the paper's saw-tooth like it to 1e-9 m (in co-simulation, under Wine, in the repository's
tests). All start values are the defaults of modelDescription.xml.

## Options

`{model.modelName}_ref.opt`: start and stop time, the communication step (0 for model exchange: a
variable-step solver) and the relative tolerance.
"""


def write_tree(fmu, out):
    model = read_model_description(str(fmu))
    tool, _, version = model.generationTool.partition(" ")
    if not version:
        sys.exit(f"cross_check.py: {fmu} has no version in its generationTool ({model.generationTool!r}): build it with build.sh")
    schedule = paper_schedule(model)
    references = {interface: fly(fmu, interface, schedule) for interface in INTERFACES
                  if getattr(model, "coSimulation" if interface == "cs" else "modelExchange")}
    shutil.rmtree(out, ignore_errors=True)
    written = []
    for fmi_version, platforms in PLATFORMS.items():
        for interface, reference in references.items():
            for platform in platforms:
                folder = out / "fmus" / fmi_version / interface / platform / tool / version / model.modelName
                folder.mkdir(parents=True)
                name = model.modelName
                shutil.copy(fmu, folder / f"{name}.fmu")
                write_csv(folder / f"{name}_in.csv", schedule)
                write_csv(folder / f"{name}_ref.csv", reference)
                (folder / f"{name}_ref.opt").write_text(
                    f"StartTime, 0.0\nStopTime, {STOP_TIME}\nStepSize, {OUTPUT_INTERVAL if interface == 'cs' else 0.0}\n"
                    f"RelTol, {RELATIVE_TOLERANCE}\n")
                (folder / "README.md").write_text(readme(model, interface, platform, tool, version))
                written.append(folder)
    return written


def main():
    parser = argparse.ArgumentParser(description="write the FMI cross-check tree of the glider FMU")
    parser.add_argument("--fmu", type=Path, default=REPO / "build" / "Glider.fmu")
    parser.add_argument("--out", type=Path, default=REPO / "build" / "cross-check")
    args = parser.parse_args()
    if not args.fmu.is_file():
        sys.exit(f"cross_check.py: no {args.fmu}: run ./build.sh first")
    for folder in write_tree(args.fmu, args.out):
        print(f"wrote {folder.relative_to(args.out.parent)}")


if __name__ == "__main__":
    main()
