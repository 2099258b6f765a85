"""Model exchange in the masters people use, against co-simulation: python bench/model_exchange.py
[--fmusim PATH] [--quick]

fmpy 0.3.32 and fmusim set each input at the output points only and hold it in between, so the
reference of their model-exchange flights is the co-simulation fed the input the same way: a
communication step per output interval, the value at its start, no rate (fmpy's CoSimulation, the
FMU's tolerance 1e-12). The target of issue 19: within max(10 x rtol x distance flown, 1e-6 m),
distance flown along the reference track (x, y and z). Four missions: the issue's input file (a 30 s ramp
the pump cannot follow), the paper's saw-tooth (harness/data/paper_schedule.csv), a battery ramp (a
9 kg pitch battery driven 5 cm in 5 s, faster than its 5 mm/s, and back) and the manoeuvre out of the
plane (the paper's saw-tooth with the rudder at +10 deg on the dives and -10 deg on the climbs, the
battery, 9 kg 5 cm below the axis, rolled to +0.2 and -0.2 rad, both ramping with the ballast, and a
0.2 m/s current across the start heading: bench/c_driver.c's manoeuvring hour, its first 2000 s). Also: fmpy's forward Euler
at fixed steps against the co-simulation held at the same step; masters that give the input's rate
(fmpy on the FMI 3.0 FMU with the `<input>_rate` column; a master that sets u(t) before every
derivative evaluation, scipy's LSODA) against the co-simulation given the rate; and the cost (wall
time, FMU calls) of model exchange in fmpy beside the co-simulation's. fmusim is not part of this
repository: pass a binary built elsewhere (docs/model-exchange.md says how it was built) with --fmusim
or FMUSIM. Prints Markdown tables; bench/run.py includes them in bench/results.json.
"""

import argparse
import contextlib
import copy
import io
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from ctypes import POINTER, c_double
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Model, FMU2Slave

REPO = Path(__file__).resolve().parent.parent
FMUS = {"2.0": REPO / "build" / "Glider.fmu", "3.0": REPO / "build" / "fmi3" / "Glider.fmu"}
RTOLS = [10.0 ** -k for k in range(4, 11)]
BATTERY = dict(battery_mass=9.0, battery_x=0.1, battery_z=0.04)
RUDDER, ROLL, CROSS_CURRENT = 0.17453292519943295, 0.2, 0.2  # bench/c_driver.c's manoeuvre


def table(name, rows):
    return np.array(rows, dtype=[("time", float), (name, float)])


def manoeuvre(paper):
    """The rudder and the battery roll linear in the ballast (+RUDDER and +ROLL at the dives' 2.2 kg, minus
    them at the climbs' 0.56 kg), so that they ramp and hold with it; the current held."""
    middle, half = (2.2 + 0.56) / 2, (2.2 - 0.56) / 2
    rows = [(t, b, RUDDER * (b - middle) / half, ROLL * (b - middle) / half, CROSS_CURRENT) for t, b in paper]
    return np.array(rows, dtype=[("time", float), ("ballast_mass", float), ("rudder_angle", float),
                                 ("battery_roll", float), ("current_east", float)])


def missions():
    paper = np.genfromtxt(REPO / "harness" / "data" / "paper_schedule.csv", delimiter=",", names=True)
    return {
        "ramp": (table("ballast_mass", [(0, 2.2), (150, 2.2), (180, 0.56), (1000, 0.56)]), 1000.0, {}),
        "paper": (table("ballast_mass", [tuple(r) for r in paper]), 2000.0, {}),
        "battery": (table("battery_position", [(0, 0), (100, 0), (105, 0.05), (400, 0.05), (405, 0), (800, 0)]),
                    800.0, BATTERY),
        "manoeuvre": (manoeuvre([tuple(r) for r in paper]), 2000.0, dict(battery_mass=9.0, battery_z=0.05)),
    }


MISSIONS = missions()


def on_grid(t, x, y, z, interval):
    """(t, x, y, z): the last row at each output point (masters also record both sides of an event, and events)."""
    keep = np.isclose(t / interval, np.round(t / interval), rtol=0, atol=1e-9)
    t, x, y, z = t[keep], x[keep], y[keep], z[keep]
    _, first_of_reversed = np.unique(t[::-1], return_index=True)
    rows = len(t) - 1 - first_of_reversed
    return t[rows], x[rows], y[rows], z[rows]


def fmpy_flight(version, mission, interface, interval=1.0, inputs=None, **options):
    inp, stop, params = MISSIONS[mission]
    start_values = dict(params, **options.pop("start_values", {}))
    with contextlib.redirect_stdout(io.StringIO()):  # fmpy prints a warning for each input not in the table
        r = simulate_fmu(str(FMUS[version]), fmi_type=interface, stop_time=stop, output_interval=interval,
                         input=inp if inputs is None else inputs, start_values=start_values, output=["x", "y", "z"],
                         **options)
    return on_grid(r["time"], r["x"], r["y"], r["z"], interval)


def held_reference(version, mission, interval=1.0):
    return fmpy_flight(version, mission, "CoSimulation", interval, start_values={"tolerance": 1e-12})


def rate_table(mission):
    """The mission's inputs with their `<input>_rate` columns: the slope of each piece, at both its ends."""
    inp = MISSIONS[mission][0]
    names = inp.dtype.names[1:]
    rows = []
    for a, b in zip(inp[:-1], inp[1:]):
        if b["time"] == a["time"]:
            continue  # a step: the pieces on either side give its two rows
        slopes = [(b[name] - a[name]) / (b["time"] - a["time"]) for name in names]
        for row in a, b:
            rows.append((row["time"], *(row[name] for name in names), *slopes))
    return np.array(rows, dtype=[("time", float)] + [(name, float) for name in names]
                    + [(name + "_rate", float) for name in names])


def rate_reference(mission):
    """FMI 3.0 co-simulation given the rate column: the piecewise-linear input exactly."""
    return fmpy_flight("3.0", mission, "CoSimulation", inputs=rate_table(mission), start_values={"tolerance": 1e-12})


def distance(flight):
    return float(np.sum(np.linalg.norm(np.diff(np.array(flight[1:]), axis=1), axis=0)))


def error(flight, reference):
    if len(flight[0]) != len(reference[0]) or not np.allclose(flight[0], reference[0]):
        raise RuntimeError(f"stopped at t = {flight[0][-1]:g} s")
    return float(np.max(np.linalg.norm(np.array(flight[1:]) - np.array(reference[1:]), axis=0)))


def fmusim_flight(fmusim, version, mission, rtol):
    inp, stop, params = MISSIONS[mission]
    with tempfile.TemporaryDirectory() as folder:
        inputs, output = Path(folder) / "input.csv", Path(folder) / "output.csv"
        inputs.write_text(",".join(inp.dtype.names) + "\n" + "".join(",".join(repr(float(v)) for v in r) + "\n"
                                                                     for r in inp))
        command = [fmusim, "--interface-type", "me", "--solver", "cvode", "--tolerance", repr(rtol), "--input-file",
                   str(inputs), "--output-interval", "1", "--stop-time", repr(stop), "--output-variable", "x",
                   "--output-variable", "y", "--output-variable", "z", "--output-file", str(output)]
        for name, value in params.items():
            command += ["--start-value", name, repr(value)]
        run = subprocess.run(command + [str(FMUS[version])], capture_output=True, text=True)
        failure = [line for line in (run.stdout + run.stderr).splitlines() if "ERROR" in line]
        data = np.genfromtxt(output, delimiter=",", names=True)
    flight = on_grid(*(np.atleast_1d(data[name]) for name in ("time", "x", "y", "z")), 1.0)
    if failure:
        raise RuntimeError(f"stopped at t = {flight[0][-1]:g} s: {failure[0].split(']')[-1].strip()}")
    return flight


def accuracy(fmusim=None, rtols=RTOLS):
    """Model exchange (CVODE) against the held-input co-simulation, per FMI version, mission, master, rtol."""
    rows = []
    for version in FMUS:
        for mission in MISSIONS:
            reference = held_reference(version, mission)
            flown = distance(reference)
            masters = {"fmpy": lambda rtol: fmpy_flight(version, mission, "ModelExchange", solver="CVode",
                                                        relative_tolerance=rtol, record_events=False)}
            if fmusim:
                masters["fmusim"] = lambda rtol: fmusim_flight(fmusim, version, mission, rtol)
            for master, fly in masters.items():
                for rtol in rtols:
                    target = max(10 * rtol * flown, 1e-6)
                    row = dict(fmi=version, mission=mission, master=master, rtol=rtol, target=target, distance=flown)
                    try:
                        row["error"] = error(fly(rtol), reference)
                    except Exception as failure:  # a solver failure is a result here
                        row["error"], row["failure"] = None, str(failure).splitlines()[0][:160]
                    rows.append(row)
    return rows


def euler(steps=(0.2, 0.1, 0.05, 0.02)):
    """fmpy's forward Euler (its step is the output interval) against the co-simulation held at that step."""
    rows = []
    for mission in MISSIONS:
        for step in steps:
            reference = held_reference("2.0", mission, step)
            row = dict(mission=mission, step=step)
            try:
                row["error"] = error(fmpy_flight("2.0", mission, "ModelExchange", step, solver="Euler", step_size=step,
                                                 record_events=False), reference)
            except Exception as failure:
                row["error"], row["failure"] = None, str(failure).splitlines()[-1][:160]
            rows.append(row)
    return rows


def per_evaluation_master(mission, rtol=1e-10, method="LSODA"):
    """A master that interpolates its inputs: u(t) set before every derivative evaluation (scipy's
    solve_ivp through fmpy's low-level FMI 2.0 API, piece by piece between the input's corners)."""
    from scipy.integrate import solve_ivp
    inp, stop, params = MISSIONS[mission]
    names = inp.dtype.names[1:]
    md = read_model_description(str(FMUS["2.0"]))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Model(guid=md.guid, unzipDirectory=extract(str(FMUS["2.0"])), modelIdentifier="Glider",
                    instanceName="per_evaluation")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    for key, value in params.items():
        fmu.setReal([vr[key]], [value])
    fmu.setReal([vr[name] for name in names], [float(inp[name][0]) for name in names])
    fmu.exitInitializationMode()
    fmu.newDiscreteStates()
    fmu.enterContinuousTimeMode()
    n = md.numberOfContinuousStates
    x = np.zeros(n)
    fmu.getContinuousStates(x.ctypes.data_as(POINTER(c_double)), n)

    def rhs(t, y):
        fmu.setTime(t)
        fmu.setReal([vr[name] for name in names], [float(np.interp(t, inp["time"], inp[name])) for name in names])
        y, dy = np.ascontiguousarray(y, dtype=float), np.zeros(n)
        fmu.setContinuousStates(y.ctypes.data_as(POINTER(c_double)), n)
        fmu.getDerivatives(dy.ctypes.data_as(POINTER(c_double)), n)
        return dy

    edges = [0.0] + [float(t) for t in inp["time"] if 0 < t < stop] + [stop]
    t_out, y_out = [0.0], [x]
    for a, b in zip(edges[:-1], edges[1:]):
        points = np.arange(np.ceil(a), b + 0.5)
        solution = solve_ivp(rhs, (a, b), y_out[-1], method=method, rtol=rtol, atol=rtol, t_eval=points)
        for t, y in zip(solution.t, solution.y.T):
            if t > t_out[-1]:
                t_out.append(t)
                y_out.append(y)
    fmu.terminate()
    fmu.freeInstance()
    shutil.rmtree(fmu.unzipDirectory, ignore_errors=True)
    y_out = np.array(y_out)
    states = [derivative.variable.derivative.name for derivative in md.derivatives]
    return (np.array(t_out), *(y_out[:, states.index(name)] for name in ("x", "y", "z")))


def interpolated(rtols=(1e-4, 1e-6, 1e-8, 1e-10)):
    """Masters that give the input's rate, against the co-simulation given the rate."""
    rows = []
    for mission in MISSIONS:
        reference = rate_reference(mission)
        flown = distance(reference)
        held = held_reference("3.0", mission)
        rows.append(dict(mission=mission, master="co-simulation held over 1 s (no rate)", rtol=None,
                         error=error(held, reference), target=None))
        for rtol in rtols:
            flight = fmpy_flight("3.0", mission, "ModelExchange", inputs=rate_table(mission), relative_tolerance=rtol,
                                 record_events=False)
            rows.append(dict(mission=mission, master="fmpy ME, FMI 3.0, rate column", rtol=rtol,
                             error=error(flight, reference), target=max(10 * rtol * flown, 1e-6)))
        rows.append(dict(mission=mission, master="scipy LSODA, u(t) at every evaluation, FMI 2.0", rtol=1e-10,
                         error=error(per_evaluation_master(mission), reference), target=max(1e-9 * flown, 1e-6)))
    return rows


class CallCounter:
    """fmpy's fmi_call_logger: counts the FMU calls by function."""

    def __init__(self):
        self.calls = {}

    def __call__(self, message):
        name = message.split("(", 1)[0]
        self.calls[name] = self.calls.get(name, 0) + 1

    def count(self, *names):
        return sum(n for key, n in self.calls.items() if key.endswith(names))


def best_wall_time(run, repeat):
    best = np.inf
    for _ in range(repeat):
        start = time.perf_counter()
        run()
        best = min(best, time.perf_counter() - start)
    return best


def cost(repeat=5, mission="paper"):
    """Wall time and FMU calls of fmpy's model exchange beside its co-simulation, FMI 2.0, 1 s outputs."""
    runs = [("co-simulation, default tolerance 1e-6", "CoSimulation", 1.0, dict(start_values={"tolerance": 1e-6})),
            ("co-simulation, tolerance 1e-10", "CoSimulation", 1.0, dict(start_values={"tolerance": 1e-10}))]
    runs += [(f"model exchange, CVODE rtol {rtol:.0e}", "ModelExchange", 1.0, dict(solver="CVode", relative_tolerance=rtol))
             for rtol in (1e-4, 1e-6, 1e-8, 1e-10)]
    runs += [("model exchange, forward Euler 0.1 s", "ModelExchange", 0.1, dict(solver="Euler", step_size=0.1))]
    rows = []
    for label, interface, interval, options in runs:
        def fly(**extra):
            return fmpy_flight("2.0", mission, interface, interval, record_events=False, **copy.deepcopy(options),
                               **extra)
        wall = best_wall_time(fly, repeat)
        counter = CallCounter()
        flight = fly(fmi_call_logger=counter)
        rows.append(dict(run=label, wall_time=wall, fmu_calls=sum(counter.calls.values()),
                         derivative_evaluations=counter.count("GetDerivatives"), steps=counter.count("DoStep"),
                         events=counter.count("EnterEventMode"), error=error(flight, held_reference("2.0", mission, interval))))
    return dict(mission=mission, rows=rows)


def measure(fmusim=None, quick=False):
    return dict(fmusim=fmusim, accuracy=accuracy(fmusim, RTOLS[::3] if quick else RTOLS),
                euler=euler((0.1,) if quick else (0.2, 0.1, 0.05, 0.02)), interpolated=interpolated(),
                cost=cost(repeat=2 if quick else 5))


def markdown(r):
    lines = ["Model exchange (CVODE) against the co-simulation fed the input as the master feeds it (held over each "
             "1 s output interval): largest position error over the flight, and its ratio to the target "
             "max(10 x rtol x distance flown, 1e-6 m).", ""]
    acc = r["accuracy"]
    masters = sorted({a["master"] for a in acc}, key=["fmpy", "fmusim"].index)
    rtols = sorted({a["rtol"] for a in acc}, reverse=True)
    header = "| FMI | mission | master | " + " | ".join(f"rtol {t:.0e}" for t in rtols) + " |"
    lines += [header, "|" + "---|" * (3 + len(rtols))]
    for version in FMUS:
        for mission in MISSIONS:
            for master in masters:
                cells = []
                for rtol in rtols:
                    a = next(a for a in acc if (a["fmi"], a["mission"], a["master"], a["rtol"]) == (version, mission, master, rtol))
                    cells.append("failed" if a["error"] is None else f"{a['error']:.1e} m ({a['error'] / a['target']:.3f})")
                lines.append(f"| {version} | {mission} | {master} | " + " | ".join(cells) + " |")
    failures = [a for a in acc if a["error"] is None]
    for a in failures:
        lines.append(f"\n{a['fmi']} {a['mission']} {a['master']} rtol {a['rtol']:.0e}: {a['failure']}")
    lines += ["", "fmpy's forward Euler (step = output interval) against the co-simulation held at the same step:", "",
              "| mission | " + " | ".join(f"{s:g} s" for s in sorted({e['step'] for e in r['euler']}, reverse=True)) + " |",
              "|---|" + "---|" * len({e["step"] for e in r["euler"]})]
    for mission in MISSIONS:
        cells = [("diverged" if e["error"] is None else f"{e['error']:.2e} m") for e in r["euler"] if e["mission"] == mission]
        lines.append(f"| {mission} | " + " | ".join(cells) + " |")
    lines += ["", "Masters that give the input's rate, against the co-simulation given the rate (the piecewise-linear "
                  "input exactly):", "", "| mission | master | rtol | error | ÷ target |", "|---|---|---|---|---|"]
    for i in r["interpolated"]:
        lines.append(f"| {i['mission']} | {i['master']} | {'' if i['rtol'] is None else format(i['rtol'], '.0e')} "
                     f"| {i['error']:.2e} m | {'' if i['target'] is None else format(i['error'] / i['target'], '.3f')} |")
    c = r["cost"]
    lines += ["", f"Cost in fmpy 0.3.32 (FMI 2.0, {c['mission']} mission, {MISSIONS[c['mission']][1]:.0f} s, outputs "
                  "every 1 s, Euler every 0.1 s; wall time the best of several runs, calls counted in a separate run "
                  "by fmpy's fmi_call_logger):", "",
              "| run | wall time | FMU calls | doStep | derivative evaluations | events | error against the held co-simulation |",
              "|---|---|---|---|---|---|---|"]
    for row in c["rows"]:
        lines.append(f"| {row['run']} | {row['wall_time'] * 1e3:.0f} ms | {row['fmu_calls']} | {row['steps']} "
                     f"| {row['derivative_evaluations']} | {row['events']} | {row['error']:.1e} m |")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--fmusim", default=os.environ.get("FMUSIM"), help="an fmusim binary (built elsewhere)")
    parser.add_argument("--quick", action="store_true", help="fewer tolerances and repeats (a smoke test)")
    parser.add_argument("--json", help="also write the results to this file")
    args = parser.parse_args()
    results = measure(args.fmusim, args.quick)
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2) + "\n")
    print(markdown(results))


if __name__ == "__main__":
    sys.exit(main())
