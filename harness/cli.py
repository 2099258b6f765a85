"""Command line: python -m harness (or glider) {fly,check,trim,sweep,golden,replay,calibrate} ...

Every subcommand runs inside one error boundary (main): a known failure (harness.errors) becomes one
line on stderr, exit 2 for a usage error (nothing was run) and 1 for failed work; an interrupt exits
130; a closed stdout (`| head`) ends quietly; anything unexpected is still one line, naming the error
(HARNESS_DEBUG=1 shows the traceback).

Adding a subcommand (e.g. `replay` or `calibrate`, or a shared option such as `--params FILE`): in its own
module, call

    from harness.cli import Subcommand, register
    register(Subcommand(name="replay", help="...", arguments=add_options, run=run,
                        output=lambda args: REPO / "out" / "replay"))

and add the module's name to SUBCOMMAND_MODULES. `arguments(parser)` adds the options (use the argparse
types below, add_fmu_options for --fmu and --fmi, and harness.validate for parameters and work limits, so
that the checks are the ones every command shares); `run(args)` does the work and returns the exit
status, raising harness.errors for what goes wrong; it flies the FMU (fmu_of(args)) through the flight
engine, harness.engine, with its own input sources. With `output` set, the subcommand gets `--output-dir` (default output(args)), the folder is
checked before run() starts, and run() writes into `args.output` (a temporary folder): it replaces the
target only if run() returns, so a failure leaves the old folder as it was (harness.output).
"""

import argparse
import importlib
import json
import math
import os
import re
import signal
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Optional

# Only light modules here: numpy, scipy, fmpy and matplotlib are imported by the commands that use them, so that
# --help answers at once and a Ctrl-C while the harness starts is the one line of main's boundary.
from .analysis import SUMMARY_STEP
from .errors import FlightError, HarnessError, UsageError
from .fmu import BUILDS, REPO, choose_fmu, fmi_version, glider_model_description, parameter_defaults
from .output import OutputFolder, folder_argument, write_error
from .schedules import CsvSchedule, DepthSchedule, PaperSchedule
from .validate import (MAX_MISSIONS, MAX_STEPS, MAX_STEPS_ENV, check_command, check_parameter, check_parameters,
                       check_steering, check_with_fmu, check_work, number, parse_number, parse_numbers,
                       steering_limits)
from .vehicles import add_vehicle_option

GOLDEN = REPO / "tests" / "data" / "golden_paper.csv"
DEPTH_STOP_CAP = 20000.0  # s: the depth mission ends when its cycles are done, or here
DEEPEST_OCEAN = 11000.0  # m: a flight deeper than the Challenger Deep (10 935 m) is no glider's flight
SUBCOMMAND_MODULES = ("harness.replay_cli", "harness.mission_cli")  # modules that register further subcommands when imported

DESCRIPTION = """\
Fly the glider FMU through a ballast schedule, summarize and plot the flight, and check it.

Scenarios:
  paper  Section 4's open-loop saw-tooth from U0 = 0.5 m/s, W0 = 0.25 m/s, theta0 = pi/8:
         hold 2.2 kg for 140 s, ramp to 0.56 kg in 50 s, hold 260 s, ramp back in 50 s
         (period 500 s; default stop time 2000 s = 4 cycles).
  depth  closed loop: dive heavy (2.2 kg) to --target-depth, pump to light (0.56 kg), climb to
         --surface-depth, pump back, for --cycles cycles; the harness reads the FMU's depth at
         every communication step and sets the ballast input.
  csv    your own schedule, --schedule-csv FILE with the header 'time,ballast_mass', optionally
         followed by rudder_angle and battery_roll (rad) (linear between rows, two rows at one time
         make a step, held after the last row).

Out of the plane (fly): --rudder DEG, --battery-roll DEG and --current N,E[,D] hold the steering and a
uniform current over the whole flight; a flight that leaves the plane also plots its track from above.

The flight does not depend on --step: the schedule's corners are communication points too.
"""

# Flight options and their defaults; which scenario each belongs to (None: every scenario).
FLIGHT_DEFAULTS = dict(schedule_csv=None, stop_time=None, step=1.0, fmu=None, fmi=None, max_steps=None,
                       dive_hold=PaperSchedule.dive_hold, climb_hold=PaperSchedule.climb_hold,
                       ramp=PaperSchedule.ramp, target_depth=30.0, surface_depth=5.0, cycles=3,
                       heavy=DepthSchedule().heavy, light=DepthSchedule().light)
SCENARIO_OPTIONS = dict(dive_hold="paper", climb_hold="paper", ramp="paper", target_depth="depth", heavy="depth",
                        light="depth",
                        surface_depth="depth", cycles="depth", schedule_csv="csv")


@dataclass
class Subcommand:
    name: str
    help: str
    arguments: Callable  # arguments(parser): add the options
    run: Callable        # run(args) -> exit status
    output: Optional[Callable] = None  # output(args) -> default folder; None: the command writes no folder
    description: Optional[str] = None


SUBCOMMANDS = {}


def register(command):
    SUBCOMMANDS[command.name] = command
    return command


# ---- argparse types: one place for what a number on the command line may be

def _number(kind, test, what):
    def parse(text):
        try:
            value = parse_number(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
        if kind is int:
            if value != int(value):
                raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}")
            value = int(value)
        if not test(value):
            raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}")
        return value + 0 if kind is int else value + 0.0  # -0.0 is 0
    return parse


positive_float = _number(float, lambda v: v > 0, "a positive number")
non_negative_float = _number(float, lambda v: v >= 0, "a non-negative number")
finite_float = _number(float, lambda v: True, "a finite number")
positive_int = _number(int, lambda v: v >= 1, "a positive whole number")
non_negative_int = _number(int, lambda v: v >= 0, "a non-negative whole number")


def fly(*args, **kwargs):
    """harness.simulate.fly, imported when the first flight starts."""
    from .simulate import fly as fly_schedule
    return fly_schedule(*args, **kwargs)


def parse_param(text, md=None):
    name, sep, value = text.partition("=")
    name = name.strip()
    if not sep or not name:
        raise UsageError(f"--param expects NAME=VALUE, got {text!r}")
    return name, check_parameter(name, value, md)


def file_params(args, md=None):
    """--vehicle NAME and over it --params FILE: the FMU parameters of a vehicle and of a parameter file
    (calibrate writes them), within their bounds."""
    from .vehicles import vehicle_fmu_params
    base = check_parameters(vehicle_fmu_params(args), md, option=f"--vehicle {getattr(args, 'vehicle', None)}")
    if getattr(args, "params", None) is None:
        return base
    from . import params as params_io
    try:
        loaded = params_io.fmu_params(params_io.load_params(args.params))
    except params_io.ParamsError as error:
        raise UsageError(str(error)) from None
    return dict(base, **check_parameters(loaded, md, option=f"--params {args.params}"))


def parse_params(texts, md=None, args=None, fmu=None):
    """--param NAME=VALUE over the --params FILE of args (if any); with fmu, the FMU's own verdict on them
    too (validate.check_with_fmu), before anything flies."""
    params = file_params(args, md) if args is not None else {}
    given = set()
    for text in texts:
        name, value = parse_param(text, md)
        if name in given:
            raise UsageError(f"--param {name} is given twice")
        given.add(name)
        params[name] = value
    if args is not None:
        params.update(steering_params(args, given, params, md))
    if fmu is not None:
        options = [o for o, used in (("--params", getattr(args, "params", None)), ("--param", texts)) if used]
        check_with_fmu(params, fmu, " and ".join(options) or "--param")
    return params


# The options that hold inputs of the third dimension: (option's attribute, the FMU inputs it sets, how).
STEERING_OPTIONS = (("rudder", ("rudder_angle",), math.radians), ("battery_roll", ("battery_roll",), math.radians),
                    ("current", ("current_north", "current_east", "current_down"), None))


def steering_params(args, given, params, md=None):
    """The inputs held by --rudder DEG, --battery-roll DEG (in rad) and --current N,E[,D] (m/s), over the
    --params file's as --param's are (an input set by --param too is refused); every held rudder and battery
    roll within its limit (validate.check_steering: beyond it the FMU would clamp it)."""
    held = {}
    for option, names, convert in STEERING_OPTIONS:
        value = getattr(args, option, None)
        if value is None:
            continue
        values = (convert(value),) if convert else value
        for name, v in zip(names, values):
            if name in given:
                raise UsageError(f"{_option(option)} and --param {name} both set {name}: give one")
            held[name] = check_parameter(name, v + 0.0, md, option=_option(option))
    limits = steering_limits({**params, **held}, md)
    for name in limits:
        if name in held:
            option = next(o for o, names, _ in STEERING_OPTIONS if name in names)
            check_steering(name, held[name], limits, said=f"{_option(option)} {number(getattr(args, option))} deg")
        elif name in params:
            check_steering(name, params[name], limits, " (held by --param or --params)")
    return held


def current_vector(text):
    """--current N,E[,D]: the water's velocity north, east (and down), m/s."""
    try:
        return tuple(parse_numbers(text, (2, 3)))
    except ValueError as error:
        raise argparse.ArgumentTypeError(f"expected N,E or N,E,D in m/s: {error}") from None


def add_steering_options(p, what="held over the flight"):
    """--rudder DEG and --battery-roll DEG (fly, trim)."""
    p.add_argument("--rudder", type=finite_float, metavar="DEG",
                   help=f"rudder angle {what}, degrees, positive turns to starboard (within +-rudder_limit: "
                        f"25.78 deg by default; the FMU would clamp it)")
    p.add_argument("--battery-roll", type=finite_float, metavar="DEG",
                   help=f"battery roll {what}, degrees, positive rolls starboard down (within "
                        f"+-battery_roll_limit: 29.79 deg by default)")


def add_flight_options(p):
    p.add_argument("--scenario", choices=("paper", "depth", "csv"), default=None,
                   help="which mission to fly (default paper, or csv when --schedule-csv is given)")
    p.add_argument("--schedule-csv", type=Path, help="a ballast schedule of your own (time,ballast_mass)")
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                   help="override an FMU parameter (repeatable), e.g. --param K_D0=8; its bounds are "
                        "modelDescription.xml's")
    p.add_argument("--params", type=Path, metavar="FILE", help="FMU parameters from a JSON file (name -> value, as "
                                                              "calibrate writes it); --param overrides")
    add_vehicle_option(p)
    p.add_argument("--stop-time", type=positive_float, help="s (paper: 2000; depth: a cap of 20000, the mission "
                                                             "ends when its cycles are done; csv: the last time "
                                                             "in the file)")
    p.add_argument("--step", type=positive_float, help="communication step, s (default 1)")
    p.add_argument("--max-steps", type=positive_int, help=f"most communication steps a flight may take (default "
                                                          f"{MAX_STEPS:,}, or ${MAX_STEPS_ENV})")
    add_fmu_options(p)
    p.add_argument("--no-progress", action="store_true", help="no progress bar for long flights")
    g = p.add_argument_group("paper schedule")
    g.add_argument("--dive-hold", type=non_negative_float, help="s at 2.2 kg (default 140)")
    g.add_argument("--climb-hold", type=non_negative_float, help="s at 0.56 kg (default 260)")
    g.add_argument("--ramp", type=non_negative_float, help="s per ramp (default 50)")
    g = p.add_argument_group("depth mission")
    g.add_argument("--target-depth", type=finite_float, help="m, where the dive inflects (default 30)")
    g.add_argument("--surface-depth", type=finite_float, help="m, where the climb inflects (default 5; the sea "
                                                               "surface is 0)")
    g.add_argument("--cycles", type=positive_int, help="dive-climb cycles (default 3)")
    g.add_argument("--heavy", type=non_negative_float, help="kg of water while diving (default 2.2)")
    g.add_argument("--light", type=non_negative_float, help="kg of water while climbing (default 0.56)")


def add_fmu_options(p, what="the FMU to fly"):
    """--fmu PATH and --fmi 2|3, which every subcommand takes (harness.fmu.choose_fmu resolves them)."""
    p.add_argument("--fmu", type=Path, help=f"{what} (default: the build of --fmi, or $GLIDER_FMU)")
    p.add_argument("--fmi", type=int, choices=sorted(BUILDS),
                   help=f"fly the FMI 2.0 or 3.0 build ({BUILDS[2].relative_to(REPO)} or {BUILDS[3].relative_to(REPO)}; "
                        f"default 2); with --fmu the version is the file's")


def fmu_of(args):
    """The FMU the command line names (--fmu, --fmi), checked to be the glider."""
    return choose_fmu(getattr(args, "fmu", None), getattr(args, "fmi", None))


def _option(name):
    return "--" + name.replace("_", "-")


def given_flight_options(args):
    """The flight options given on the command line (their defaults are None)."""
    given = [n for n in FLIGHT_DEFAULTS if getattr(args, n, None) is not None]
    given += [n for n in ("scenario",) if args.scenario is not None]
    given += ["param"] if args.param else []
    given += ["params"] if getattr(args, "params", None) is not None else []
    given += ["vehicle"] if getattr(args, "vehicle", None) is not None else []
    return given


def mission(args):
    """Validate the flight options; returns a dict that describes the flight and a schedule factory."""
    scenario = args.scenario or ("csv" if args.schedule_csv else "paper")
    for name, belongs in SCENARIO_OPTIONS.items():
        if getattr(args, name) is not None and belongs != scenario:
            if name == "schedule_csv":
                raise UsageError(f"--schedule-csv goes with --scenario csv, not {scenario}")
            raise UsageError(f"{_option(name)} belongs to the {belongs} scenario and does nothing in the {scenario} "
                             f"scenario: drop it, or give --scenario {belongs}")
    o = {n: (getattr(args, n) if getattr(args, n) is not None else d) for n, d in FLIGHT_DEFAULTS.items()}
    if scenario == "csv" and not o["schedule_csv"]:
        raise UsageError("--scenario csv needs --schedule-csv FILE")
    fmu = choose_fmu(o["fmu"], o["fmi"])
    md = glider_model_description(str(fmu), fmu.stat().st_mtime_ns)
    params = parse_params(args.param, md, args, fmu)
    capacity = params.get("tank_capacity", parameter_defaults()["tank_capacity"])
    step = o["step"]
    if scenario == "paper":
        schedule = PaperSchedule(dive_hold=o["dive_hold"], climb_hold=o["climb_hold"], ramp=o["ramp"])
        if not 0 < schedule.period < math.inf:
            raise UsageError(f"the paper schedule needs a positive, finite period (--dive-hold + --climb-hold + 2 "
                             f"--ramp = {number(schedule.period)} s)")
        for mass in (schedule.heavy, schedule.light):
            check_command(mass, capacity, " of the paper schedule")
        factory = lambda: schedule  # noqa: E731
        stop_time, whence = 2000.0, "the paper flight's default --stop-time of 2000 s"
    elif scenario == "depth":
        depth_options = (o["target_depth"], o["surface_depth"], o["cycles"], o["heavy"], o["light"])
        try:
            DepthSchedule(*depth_options)
        except ValueError as error:
            raise UsageError(str(error)) from None
        for option, mass in (("--heavy", o["heavy"]), ("--light", o["light"])):
            check_command(mass, capacity, f" of the depth mission ({option})")
        factory = lambda: DepthSchedule(*depth_options)  # noqa: E731
        stop_time = DEPTH_STOP_CAP
        whence = f"the depth mission's cap of {number(DEPTH_STOP_CAP)} s (--stop-time's default)"
    else:
        try:
            schedule = CsvSchedule(o["schedule_csv"], capacity=capacity, limits=steering_limits(params, md))
        except ValueError as error:
            raise UsageError(str(error)) from None
        both = [name for name in schedule.inputs if name in params]
        if both:
            raise UsageError(f"{both[0]} is both held (--rudder, --battery-roll, --param or --params) and scheduled "
                             f"by {o['schedule_csv']}'s column: give one")
        factory = lambda: schedule  # noqa: E731
        stop_time = float(schedule.times[-1])
        whence = f"{o['schedule_csv']}'s last row, at {number(stop_time)} s (--stop-time's default)"
        if o["stop_time"] is None and not stop_time > 0:
            raise UsageError(f"{o['schedule_csv']}: the schedule ends at {number(stop_time)} s, so the flight would be "
                             f"empty: add rows or give --stop-time")
    if o["stop_time"] is not None:
        stop_time, whence = o["stop_time"], f"--stop-time {number(o['stop_time'])} s"
    steps = stop_time / step
    check_work(steps + 1 if math.isfinite(steps) else math.inf, o["max_steps"])
    n = round(steps)
    if n < 1 or not math.isclose(n * step, stop_time, rel_tol=1e-9, abs_tol=1e-9):
        raise UsageError(f"{whence} is not a whole number of --step {number(step)} s: give a --stop-time that is "
                         f"(e.g. {number(max(1, math.ceil(steps)) * step)}) or a --step that divides it")
    flight = dict(scenario=scenario, schedule=factory().describe(), params=params, step=step, stop_time=stop_time,
                  fmi=fmi_version(fmu), summary_step=SUMMARY_STEP)
    return flight, factory, dict(fmu=fmu, max_steps=o["max_steps"], progress=not args.no_progress)


def warn(text):
    print(f"harness: warning: {text}", file=sys.stderr)


def run_flight(flight, factory, how):
    """Fly: (the results on the output grid, the same flight on the summary grid). A flight deeper than any
    ocean is refused (exit 1): no glider flies there, and a schedule in milliseconds does."""
    every = SUMMARY_STEP
    schedule = factory()
    stop_when = getattr(schedule, "done", None)
    summary_every = None if flight["step"] == every else every
    flown = fly(schedule, flight["stop_time"], flight["step"], flight["params"], how["fmu"], stop_when=stop_when,
                progress=how["progress"], max_steps=how["max_steps"], summary_every=summary_every,
                on_warning=lambda text: warn(f"the FMU: {text}"), commands=getattr(schedule, "inputs", None))
    data, summary_grid = flown if summary_every else (flown, flown)
    deepest = int(summary_grid["z"].argmax())
    if summary_grid["z"][deepest] > DEEPEST_OCEAN:
        unit = (f" Are {flight['schedule']['path']}'s times in seconds? In milliseconds a schedule flies 1000 "
                f"times too long." if flight["scenario"] == "csv" else " Give a shorter --stop-time.")
        raise FlightError(f"the flight reaches {summary_grid['z'][deepest] / 1000:.1f} km deep at "
                          f"{summary_grid['time'][deepest]:.0f} s, deeper than any ocean ({DEEPEST_OCEAN / 1000:g} km): "
                          f"it is no glider's flight, and nothing was written.{unit}")
    if flight["scenario"] == "depth":
        flight["mission_complete"] = bool(schedule.finished)
        if not schedule.finished:
            warn(f"the depth mission did not complete its {schedule.cycles} cycles by {number(flight['stop_time'])} s "
                 f"({schedule.completed} done): give a longer --stop-time")
    return data, summary_grid


def long_work(flight, how):
    """Whether the phases after the flight show progress bars: as the flight's own bar does (a long flight,
    progress not turned off)."""
    from .simulate import PROGRESS_MIN_STEPS
    return how["progress"] and flight["stop_time"] / min(flight["step"], SUMMARY_STEP) > PROGRESS_MIN_STEPS


def summarize(flight, flown, fmu, progress=False):
    """The summary of a flight (on the summary grid): its totals and every glide against trim."""
    from . import analysis
    return dict(flight=flight, totals=analysis.mission_totals(flown),
                glides=analysis.summarize_glides(flown, flight["params"], fmu, progress, scheduled_steering(flight)))


def scheduled_steering(flight):
    """The steering inputs (rudder_angle, battery_roll) the flight's schedule drives: its summary claims no
    steady motion then (they may change within a steady part)."""
    return tuple((flight.get("schedule") or {}).get("inputs", ()))


def golden_for(flight):
    """The golden result if this flight is the one it was made from, else None."""
    if not GOLDEN.exists():
        return None
    with open(GOLDEN) as f:
        meta = json.loads(f.readline().lstrip("# "))
    return read_golden(GOLDEN) if meta == golden_flight_key(flight) else None


def read_golden(path):
    from . import checks, results as results_io
    golden = results_io.read_csv(path, min_rows=2)
    missing = [c for c in ("time", *checks.GOLDEN_TOLERANCE) if c not in golden.dtype.names]
    if missing:
        raise UsageError(f"{path} is not a golden results table: it has no column(s) {', '.join(missing)} "
                         f"(write one with 'python -m harness golden' or 'fly')")
    return golden


def golden_flight_key(flight):
    return dict(scenario=flight["scenario"], schedule=flight["schedule"], params=flight["params"],
                step=flight["step"], stop_time=flight["stop_time"])


def print_summary(summary, out=None, verb="flew"):
    from .analysis import wrap_angle
    out = out or sys.stdout
    totals, flight = summary["totals"], summary["flight"]
    print(f"{verb} {totals['duration']:.0f} s: {totals['horizontal_distance']:.1f} m over ground, "
          f"depth {totals['min_depth']:.2f} .. {totals['max_depth']:.2f} m, "
          f"pumped {totals['pumped_water_mass']:.2f} kg of water", file=out)
    every = flight.get("summary_step")
    if every is not None and every != flight["step"]:
        print(f"(summarized from the flight every {number(every)} s; results.csv holds every "
              f"{number(flight['step'])} s)", file=out)
    print(f"{'glide':6} {'start s':>8} {'length s':>8} {'dz m':>8} {'dist m':>8} {'speed m/s':>10} "
          f"{'trim':>8} {'path deg':>9} {'trim':>7} {'pitch deg':>9} {'trim':>7}", file=out)
    deg = lambda a: math.degrees(wrap_angle(a))  # noqa: E731
    for g in summary["glides"]:
        row = f"{g['kind']:6} {g['start']:8.0f} {g['duration']:8.0f} {g['depth_change']:8.2f} {g['horizontal_distance']:8.2f}"
        if "steady" in g and "speed" in g.get("trim", {}):
            s, t = g["steady"], g["trim"]
            row += (f" {s['speed']['mean']:10.4f} {t['speed']:8.4f} {deg(s['glide_path_angle']['mean']):9.2f} "
                    f"{deg(t['glide_path_angle']):7.2f} {deg(s['theta']['mean']):9.2f} {deg(t['theta']):7.2f}")
        elif "steady" in g:
            row += f"   (steady part; trim: {g.get('trim', {}).get('error', 'none')})"
        else:
            row += "   (no steady part)"
        print(row, file=out)


def write_flight(out_dir, flight, data, summary, target=None, progress=False):
    """results.csv, summary.json and the plots into out_dir (the temporary folder that becomes target)."""
    from . import results as results_io
    from .plots import make_plots
    try:
        results_io.write_csv(out_dir / "results.csv", data, progress=progress)
        results_io.write_summary(out_dir / "summary.json", summary)
        return make_plots(data, out_dir, flight_label(flight), progress=progress)
    except OSError as error:
        raise write_error(target or out_dir, error) from None


def flight_label(flight):
    """What a plot title says about the flight: the scenario and every parameter changed from Table 1."""
    changed = ", ".join(f"{k} = {v:g}" for k, v in flight["params"].items())
    return f"{flight['scenario']} schedule; {changed or 'Table 1 parameters'}"


def print_track(data, out=None):
    """Where a flight that left the vertical plane went, seen from above (nothing for one that stayed in it)."""
    from .plots import left_the_plane
    if not left_the_plane(data):
        return
    end = data[-1]
    turned = math.degrees(end["yaw"] - data[0]["yaw"])
    print(f"left the plane: ended {end['north']:.1f} m north and {end['east']:.1f} m east of the start, heading "
          f"{math.degrees(end['heading']):.1f} deg, turned {turned:+.1f} deg, roll {math.degrees(end['roll']):+.2f} "
          f"deg at the end", file=out or sys.stdout)


def cmd_fly(args):
    flight, factory, how = mission(args)
    data, flown = run_flight(flight, factory, how)
    progress = long_work(flight, how)
    summary = summarize(flight, flown, how["fmu"], progress)
    plots = write_flight(args.output, flight, data, summary, args.output_target, progress)
    print_summary(summary)
    print_track(data)
    print(f"wrote {args.output_target}/results.csv, summary.json and {len(plots)} plots")
    return 0


RESULTS_COLUMNS = ("time", "x", "z", "theta", "speed", "alpha", "glide_path_angle", "tank_mass", "tank_mass_rate",
                   "net_buoyancy")


def read_results_folder(folder, fmu):
    """(flight, results, summary) of a folder fly wrote; the summary's glides (made by fly from the flight,
    whatever its --step) compared with trim afresh. UsageError naming the file and what is wrong with it."""
    from . import analysis, results as results_io
    if not folder.exists():
        raise UsageError(f"{folder} does not exist")
    if not folder.is_dir():
        raise UsageError(f"{folder} is a file, not a folder written by fly")
    if not (folder / "results.csv").exists() or not (folder / "summary.json").exists():
        raise UsageError(f"{folder} has no results.csv and summary.json (write them with 'fly')")
    data = results_io.read_csv(folder / "results.csv", required=RESULTS_COLUMNS, min_rows=2)
    path = folder / "summary.json"
    summary_file = results_io.read_summary(path)
    flight = summary_file.get("flight") if isinstance(summary_file, dict) else None
    if not isinstance(flight, dict) or not {"scenario", "params", "step", "stop_time"} <= set(flight):
        raise UsageError(f"{path} does not describe a flight (write it with 'fly')")
    if flight["scenario"] not in ("paper", "depth", "csv") or not isinstance(flight["params"], dict):
        raise UsageError(f"{path} does not describe a flight: its scenario or params are not what fly writes")
    for name in ("step", "stop_time", "summary_step"):
        value = flight.get(name, 1.0)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0 < value < math.inf:
            raise UsageError(f"{path}: the flight's {name} is {value!r}, not a positive number of seconds")
    md = glider_model_description(str(fmu), fmu.stat().st_mtime_ns)
    wrong = [k for k, v in flight["params"].items() if isinstance(v, bool) or not isinstance(v, (int, float))]
    if wrong:
        raise UsageError(f"{path}: the flight's params {', '.join(wrong)} are not numbers (write it again with 'fly')")
    flight["params"] = check_parameters(flight["params"], md, option=f"{path}: params")
    try:
        totals, glides = analysis.read_summary(summary_file)
    except ValueError as error:
        raise UsageError(f"{path} is not a summary fly wrote: {error}") from None
    # results.csv and summary.json must be the same flight (a copy of one folder's file into another is not)
    t, step = data["time"], flight["step"]
    spacing = float(t[1] - t[0])
    if (abs(t[-1] - t[0] - totals["duration"]) > 1e-6 * max(1.0, totals["duration"])
            or abs(spacing - step) > 1e-9 * max(1.0, step)):
        raise UsageError(f"{folder}: results.csv spans {t[-1] - t[0]:g} s every {spacing:g} s, summary.json's flight "
                         f"{totals['duration']:g} s every {step:g} s: they are not one flight (write them again "
                         f"with 'fly')")
    scheduled = scheduled_steering(flight) if isinstance(flight.get("schedule"), dict) else ()
    if not (isinstance(scheduled, tuple) and set(scheduled) <= set(CsvSchedule.STEERING)):
        raise UsageError(f"{path}: the flight's scheduled inputs are not what fly writes")
    return flight, data, dict(flight=flight, totals=totals,
                              glides=analysis.compare_with_trim(glides, flight["params"], fmu, scheduled))


def cmd_check(args):
    from . import checks
    if args.results_dir is not None:
        given = given_flight_options(args)
        if given:
            raise UsageError(f"check {args.results_dir} reads a finished flight, so {_option(given[0])} does nothing: "
                             f"drop it, or leave out the folder to fly afresh")
        fmu = fmu_of(args)
        flight, data, summary = read_results_folder(Path(args.results_dir), fmu)
        verb = f"read {args.results_dir}:"
    else:
        flight, factory, how = mission(args)
        data, flown = run_flight(flight, factory, how)
        summary = summarize(flight, flown, how["fmu"], long_work(flight, how))
        verb = "flew"
    if args.golden:
        golden = read_golden(args.golden)
    elif args.no_golden:
        golden = None
    else:
        golden = golden_for(flight)
    found = checks.check_flight(data, summary["glides"], golden)
    if flight.get("mission_complete") is False:
        found.append(checks.Check("depth mission completes", False,
                                  f"the {flight['schedule']['cycles']} cycles were not done by {flight['stop_time']} s"))
    print_summary(summary, verb=verb)
    print()
    print(checks.report(found))
    if golden is None and not args.no_golden:
        print("(no golden comparison: this is not the flight tests/data/golden_paper.csv was made from)")
    return 0 if all(c.passed for c in found) else 1


def _degrees(angle):
    return f"{angle:+.6f} rad ({math.degrees(angle):+.3f} deg)"


def _describe_kind(glide):
    return glide.kind + (", upside down (|pitch| > 90 deg: the glider has capsized)" if glide.upside_down else "")


def cmd_trim(args):
    from .analysis import wrap_angle
    from .trim import STEERING, plane_params, trim, turns
    fmu = fmu_of(args)
    md = glider_model_description(str(fmu), fmu.stat().st_mtime_ns)
    params = parse_params(args.param, md, args, fmu)
    rudder, roll = (params.get(name, 0.0) for name in STEERING)
    if turns(params):
        return report_spiral(args.ballast_mass, rudder, roll, plane_params(params), fmu)
    params = plane_params(params)  # the rudder amidships, the battery unrolled: the glide in the plane, exactly
    found = trim(args.ballast_mass, params, fmu)
    glide = found.glide or found.roots[0][0]  # the glide it settles into, else the gentlest root
    stability = found.stability(glide)
    p = {**parameter_defaults(), **params}
    print(f"{'stable' if stability.stable else 'UNSTABLE'} steady {_describe_kind(glide)} at ballast_mass = "
          f"{number(glide.ballast_mass)} kg:")
    print(f"  speed             {glide.speed:.6f} m/s")
    print(f"  angle of attack   {_degrees(glide.alpha)}")
    print(f"  pitch             {_degrees(glide.theta)}")
    print(f"  glide-path angle  {_degrees(glide.glide_path_angle)}")
    print(f"  horizontal speed  {glide.horizontal_speed:.6f} m/s")
    print(f"  vertical speed    {glide.vertical_speed:+.6f} m/s (positive down)")
    print(f"  eigenvalues       {stability.describe()}")
    print(f"  linearized at     z = {number(found.depth)} m, under water (the sea surface is at surface_z = "
          f"{p['surface_z']:g} m)")
    if not stability.stable:
        print("  the glider does not settle into this glide: a small disturbance grows")
    others = [(g, s) for g, s in found.roots if g is not glide]
    if others:
        print(f"the balances have {len(others)} more root(s) with |angle of attack| <= 20 deg:")
    for g, s in others:
        print(f"  {'stable' if s.stable else 'UNSTABLE'} {_describe_kind(g)}: speed {g.speed:.6f} m/s, angle of "
              f"attack {math.degrees(g.alpha):+.3f} deg, pitch {math.degrees(wrap_angle(g.theta)):+.3f} deg; "
              f"eigenvalues {s.describe()}")
    return 0


def report_spiral(ballast_mass, rudder, roll, params, fmu):
    """trim --rudder / --battery-roll: the steady spiral (harness.spiral, apart from the C code) and its stability
    (the FMU linearized about it)."""
    from .spiral import ASYMMETRY, steady_spiral
    from .trim import linearization_depth, spiral_stability
    spiral = steady_spiral(ballast_mass, rudder, roll, params, fmu)
    stability = spiral_stability(spiral, params, fmu)
    p = {**parameter_defaults(), **params}
    # a rudder, or a roll of a battery off the long axis, turns the glider however little; below what the
    # balances resolve (1e-11) the glide in the plane is their root, and that is what is said then
    inert = rudder == 0 and (roll == 0 or p["battery_mass"] * p["battery_z"] == 0) and not any(p[n] for n in ASYMMETRY)
    way = ("turning to starboard" if spiral.turn_rate > 0 else "turning to port" if spiral.turn_rate < 0 else
           "no turn: the commands move nothing that turns it, the glide in the plane" if inert else
           "no turn the balances resolve: a turn this small leaves them within 1e-11 in the plane")
    print(f"{'stable' if stability.stable else 'UNSTABLE'} steady spiral ({_describe_kind(spiral)}, {way}) at "
          f"ballast_mass = {number(ballast_mass)} kg, rudder {_degrees(rudder)}, battery roll {_degrees(roll)}:")
    print(f"  speed             {spiral.speed:.6f} m/s (through the water)")
    print(f"  angle of attack   {_degrees(spiral.alpha)}")
    print(f"  side-slip         {_degrees(spiral.side_slip)}")
    print(f"  roll              {_degrees(spiral.roll)} (starboard down positive)")
    print(f"  pitch             {_degrees(spiral.pitch)}")
    print(f"  glide-path angle  {_degrees(spiral.glide_path_angle)}")
    period = f", a full turn in {2 * math.pi / abs(spiral.turn_rate):.1f} s" if spiral.turn_rate else ""
    print(f"  turn rate         {spiral.turn_rate:+.6g} rad/s ({math.degrees(spiral.turn_rate):+.4f} deg/s{period})")
    radius = f"{spiral.turn_radius:.3f} m" if math.isfinite(spiral.turn_radius) else "infinite (no turn)"
    print(f"  turn radius       {radius} (the CB's horizontal circle through the water)")
    print(f"  horizontal speed  {spiral.horizontal_speed:.6f} m/s")
    print(f"  descent rate      {spiral.descent_rate:+.6f} m/s (positive down)")
    print(f"  eigenvalues       {stability.describe()}")
    print(f"  linearized at     z = {number(linearization_depth(params))} m, under water (the sea surface is at "
          f"surface_z = {p['surface_z']:g} m), about the turn: roll, pitch, the six momenta, the battery's offset "
          f"and roll")
    if not stability.stable:
        print("  the glider does not settle into this spiral: a small disturbance grows")
    return 0


def cmd_golden(args):
    """Regenerate tests/data/golden_paper.csv from the current FMU, on purpose."""
    from . import checks, results as results_io
    fmu, fmi = args.fmu, args.fmi
    for name in FLIGHT_DEFAULTS:
        setattr(args, name, None)
    args.fmu, args.fmi, args.scenario, args.param, args.no_progress = fmu, fmi, "paper", [], True
    flight, factory, how = mission(args)
    data, _ = run_flight(flight, factory, how)
    GOLDEN.parent.mkdir(parents=True, exist_ok=True)
    partial = GOLDEN.with_suffix(".partial")
    try:
        results_io.write_csv(partial, data, ["time", "ballast_mass", *checks.GOLDEN_TOLERANCE], precision=12,
                             comment=json.dumps(golden_flight_key(flight)))
        partial.replace(GOLDEN)
    except OSError as error:
        partial.unlink(missing_ok=True)
        raise write_error(GOLDEN, error) from None
    print(f"wrote {GOLDEN} ({len(data)} rows)")
    return 0


def cmd_sweep(args):
    from . import sweep
    from .mission_cli import route_options
    route, current, options = route_options(args, without="give --waypoints FILE (without one a sweep flies the "
                                                           "depth mission)")
    waypoints = None
    if route is not None:
        from . import system
        if args.cycles is not None:
            raise UsageError("--cycles counts a depth mission's yos: a waypoint mission ends at its last waypoint's "
                             "surfacing (or --stop-time)")
        if args.fmu is not None:
            raise UsageError("--fmu is the depth mission's: a waypoint mission flies systems/mission.ssp, its glider "
                             "the Glider.fmu inside it (--fmi 2 or 3 picks the system)")
        if not system.SYSTEMS[args.fmi or 2].exists():
            raise UsageError(f"{system.SYSTEMS[args.fmi or 2]} does not exist: run ./build.sh first")
        waypoints = sweep.WaypointMission(route, current, fmi=args.fmi or 2, **options)
    else:
        given = [o for o, v in (("--current", args.current), ("--current-profile", args.current_profile),
                                ("--stop-time", args.stop_time)) if v is not None]
        if given:
            raise UsageError(f"{' and '.join(given)} {'is an option' if len(given) == 1 else 'are options'} of a "
                             f"waypoint mission: give --waypoints FILE (the depth mission flies in still water until "
                             f"its cycles are done)")
    ranges = [sweep.parse_range(text, *(waypoints.variables() if waypoints else ())) for text in args.vary]
    if not ranges:
        raise UsageError("sweep needs at least one --vary NAME=LOW:HIGH")
    if len({r.name for r in ranges}) != len(ranges):
        raise UsageError("each parameter may be varied once")
    if args.grid is not None:
        if args.samples is not None or args.seed is not None:
            raise UsageError("--grid takes every combination: --samples and --seed do nothing with it")
        check_work(args.grid ** len(ranges), args.max_missions or MAX_MISSIONS, what="missions")
        samples = sweep.grid_samples(ranges, args.grid)
    else:
        n = 20 if args.samples is None else args.samples
        check_work(n, args.max_missions or MAX_MISSIONS, what="missions")
        samples = sweep.random_samples(ranges, n, 0 if args.seed is None else args.seed)
    if args.serial and (args.scheduler is not None or args.workers is not None):
        raise UsageError("--serial flies here without Dask: --scheduler and --workers do nothing with it")
    if args.scheduler is not None and args.workers is not None:
        raise UsageError("--workers sizes the local cluster: it does nothing with --scheduler")
    if args.scheduler is not None:
        sweep.check_scheduler_address(args.scheduler)
    if args.workers is not None:
        sweep.check_workers(args.workers)
    fmu = fmu_of(args)
    md = glider_model_description(str(fmu), fmu.stat().st_mtime_ns)
    base = file_params(args, md)  # the sampled values over the parameter file's
    if base:
        check_with_fmu(base, fmu, f"--params {args.params}")
    samples = [{**base, **sample} for sample in samples]
    if waypoints is None:
        sweep.check_mission_step(args.step)
        kind = dict(cycles=args.cycles or 2, fmu=str(fmu))
    else:
        waypoints.check_step(args.step)
        kind = dict(waypoints=waypoints)
    result = sweep.sweep_to_folder(args.output, ranges, samples, scheduler=args.scheduler, workers=args.workers,
                                   serial=args.serial, progress=not args.no_progress, step=args.step,
                                   target=args.output_target, **kind)
    rows = result.rows
    failed = [r for r in rows if r["status"] == "failed"]
    done = [r for r in rows if r["status"] != "not run"]
    if result.interrupted is not None:
        how = "terminated (SIGTERM)" if isinstance(result.interrupted, Terminated) else "interrupted"
        print(f"{how}: {len(done)} of {len(rows)} missions done ({len(failed)} failed); wrote "
              f"{args.output_target}/sweep.csv with the rest marked 'not run'", file=sys.stderr)
        return 143 if isinstance(result.interrupted, Terminated) else 130
    print(f"{len(rows)} missions, {len(failed)} failed; wrote {args.output_target}/sweep.csv and trade_offs.png "
          f"({result.where})")
    for r in failed:
        print(f"  sample {r['sample']} failed: {r['error']}")
    if len(failed) == len(rows):
        print("harness sweep: every mission failed (see above)", file=sys.stderr)
        return 1
    return 0


def fly_arguments(p):
    add_flight_options(p)
    g = p.add_argument_group("three dimensions")
    add_steering_options(g)
    g.add_argument("--current", type=current_vector, metavar="N,E[,D]",
                   help="the water's velocity north, east (and down), m/s, uniform and held (the glider flies "
                        "through the water; its track over ground drifts)")


def check_arguments(p):
    p.add_argument("results_dir", nargs="?", type=Path, help="a folder written by fly (else fly afresh)")
    add_flight_options(p)
    g = p.add_mutually_exclusive_group()
    g.add_argument("--golden", type=Path, help="compare with this golden file (default: tests/data/golden_paper.csv "
                                               "when the flight is the one it was made from)")
    g.add_argument("--no-golden", action="store_true", help="skip the golden comparison")


def trim_arguments(p):
    p.add_argument("--ballast-mass", type=finite_float, required=True, help="kg of water in the tank, "
                                                                            "within [0, tank_capacity]")
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUE", help="override a parameter")
    p.add_argument("--params", type=Path, metavar="FILE", help="parameters from a JSON file (name -> value, as "
                                                              "calibrate writes it); --param overrides")
    add_vehicle_option(p)
    add_steering_options(p, "held")
    add_fmu_options(p, "the FMU whose linearized motion gives the stability")


def sweep_arguments(p):
    p.add_argument("--vary", action="append", default=[], metavar="NAME=LOW:HIGH|NAME=+-P%",
                   help="a parameter and its range, e.g. --vary heavy=1.8:2.4 --vary K_D=+-20%% (repeatable)")
    p.add_argument("--samples", type=positive_int, help="random samples, uniform in the ranges (default 20)")
    p.add_argument("--grid", type=positive_int, help="instead: this many points per parameter, every combination")
    p.add_argument("--seed", type=non_negative_int, help="seed of the random samples (default 0)")
    p.add_argument("--params", type=Path, metavar="FILE", help="base FMU parameters from a JSON file (name -> value)")
    add_vehicle_option(p)
    p.add_argument("--max-missions", type=positive_int, help=f"most missions a sweep may fly (default {MAX_MISSIONS:,})")
    p.add_argument("--cycles", type=positive_int, help="dive-climb cycles per depth mission (default 2)")
    p.add_argument("--step", type=positive_float, default=1.0, help="communication step, s (default 1)")
    p.add_argument("--scheduler", help="address of an existing Dask scheduler, e.g. tcp://host:8786 (default: here, "
                                       "or a local cluster when it pays)")
    p.add_argument("--workers", type=positive_int, help="fly on a local Dask cluster of this many workers, at most one "
                                                        "per core (default: here, or on a local cluster of one "
                                                        "worker per core when the missions pay for its start-up)")
    p.add_argument("--serial", action="store_true", help="no Dask: fly the missions one after another here")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_fmu_options(p)
    from .mission_cli import add_route_options  # registered by now (build_parser imports it first)
    add_route_options(p.add_argument_group("waypoint mission (instead of the depth mission)"))


def golden_arguments(p):
    add_fmu_options(p)


SWEEP_DESCRIPTION = ("Sweep FMU parameters (and the mission's heavy, light, target_depth and surface_depth) over "
                     "closed-loop depth missions. Each row of sweep.csv holds a sample and its mean horizontal speed "
                     "(m/s), mean steady glide-path angle (rad), distance per cycle (m) and pumped water per km "
                     "(L/km); a failed mission is recorded with its error. The same --seed gives the same table. "
                     "Ctrl-C saves the missions done so far. With --waypoints FILE each sample flies that waypoint "
                     "mission of the mission system instead (harness mission's route, --current, --guidance, ...), "
                     "and --vary also takes the controller's parameters and the glider's held inputs "
                     "(battery_position); its row holds the waypoints reached, the time to each (s), the distance "
                     "(m) and mean speed (m/s) over ground, the pumped water (L), the yos and the largest distance "
                     "off the line after the first fix (m).")

register(Subcommand("fly", "fly one mission; write results.csv, summary.json and plots", fly_arguments, cmd_fly,
                    output=lambda args: REPO / "out" / (args.scenario or ("csv" if args.schedule_csv else "paper")),
                    description=DESCRIPTION))
register(Subcommand("check", "check a results folder, or a fresh flight; exit 1 if a check fails", check_arguments,
                    cmd_check, description=DESCRIPTION))
register(Subcommand("trim", "the steady glide at a ballast mass, from the force and moment balances, and its "
                            "stability", trim_arguments, cmd_trim))
register(Subcommand("sweep", "one depth or waypoint mission per sample of parameters, on Dask; a table and trade-off "
                             "plots",
                    sweep_arguments, cmd_sweep, output=lambda args: REPO / "out" / "sweep",
                    description=SWEEP_DESCRIPTION))
register(Subcommand("golden", "regenerate tests/data/golden_paper.csv from the current FMU, on purpose",
                    golden_arguments, cmd_golden))


class _Once(argparse._StoreAction):
    """An option that takes one value, given once: twice is ambiguous (argparse keeps the last without a word),
    and refused as --param NAME given twice is."""

    def __call__(self, parser, namespace, values, option_string=None):
        seen = namespace.__dict__.setdefault("_options_given", set())
        if self.dest in seen:
            parser.error(f"argument {'/'.join(self.option_strings)}: given twice: give it once")
        seen.add(self.dest)
        super().__call__(parser, namespace, values, option_string)


class Parser(argparse.ArgumentParser):
    """argparse, with its errors in one line and no abbreviations (--stop is not --stop-time); an option of one
    value refused when given twice."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)
        # every plain option, in argument groups too (they share this registry), stores once
        self.register("action", None, _Once)
        self.register("action", "store", _Once)
        # a negative number in any form is a value, not an option: argparse's own rule takes -1 and -.5 but not
        # -1e-3, and `--rudder -1e-3` was refused as "expected one argument"
        self._negative_number_matcher = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")

    def error(self, message):
        # named as every other refusal names the command (harness fly: ...), not by the interpreter's invocation
        name = " ".join(self.prog.split()[2:]) if self.prog.startswith("python -m ") else self.prog
        self.exit(2, f"{name}: {message} (see {self.prog} --help)\n")


def build_parser(prog="python -m harness"):
    for module in SUBCOMMAND_MODULES:
        importlib.import_module(module)
    parser = Parser(prog=prog, description=DESCRIPTION,
                    formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    for command in SUBCOMMANDS.values():
        p = sub.add_parser(command.name, help=command.help, description=command.description or command.help,
                           formatter_class=argparse.RawDescriptionHelpFormatter)
        command.arguments(p)
        if command.output is not None:
            p.add_argument("--output-dir", type=folder_argument,
                           help="where to write (a new or empty folder, or one the harness wrote; replaced only "
                                "when every file is written)")
        p.set_defaults(subcommand=command)
    return parser


def run(command, args):
    """Run one subcommand, its output folder written whole or not at all."""
    if command.output is None:
        return command.run(args)
    target = args.output_dir or command.output(args)
    folder = OutputFolder(target)
    args.output, args.output_target = folder.prepare(), folder.target
    try:
        status = command.run(args)
    except BrokenPipeError:
        folder.commit()  # the reader of stdout went away after the files were written (they print last)
        raise
    except BaseException:
        folder.discard()
        raise
    try:
        folder.commit()
    except KeyboardInterrupt as interrupt:  # delivered once the folder was in place: it is written
        interrupt.written = folder.target
        raise
    return status


class Terminated(KeyboardInterrupt):
    """SIGTERM (kill, timeout, a batch system's end of time): handled as Ctrl-C is, so that the temporary folder
    is removed and a sweep keeps the missions done; exit 143."""


def _terminate(signum, frame):
    raise Terminated()


def main(argv=None, prog="python -m harness"):
    name = prog.split()[-1]
    handles_signals = _main_thread()  # signal handlers belong to the main thread
    previous = signal.signal(signal.SIGTERM, _terminate) if handles_signals else None
    try:
        parser = build_parser(prog)
        args = parser.parse_args(argv)
        name = f"{name} {args.command}"  # harness fly: ..., or glider fly: ...
        status = run(args.subcommand, args)
        sys.stdout.flush()
        return status
    except HarnessError as error:
        print(f"{name}: {error}", file=sys.stderr)
        return error.exit_status
    except KeyboardInterrupt as interrupt:
        how = "terminated (SIGTERM)" if isinstance(interrupt, Terminated) else "interrupted"
        written = getattr(interrupt, "written", None)
        print(f"{name}: {how}; " + (f"{written} was written whole before" if written else "nothing was written"),
              file=sys.stderr)
        return 143 if isinstance(interrupt, Terminated) else 130
    except BrokenPipeError:
        # the reader (e.g. `| head`) has gone: say nothing more, and let Python not complain at exit
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except MemoryError:
        print(f"{name}: out of memory: ask for less work (a larger --step, a shorter --stop-time)", file=sys.stderr)
        return 1
    except Exception as error:  # a bug: still one line, and the traceback on request
        if os.environ.get("HARNESS_DEBUG"):
            raise
        print(f"{name}: internal error: {type(error).__name__}: {error} (HARNESS_DEBUG=1 shows where)",
              file=sys.stderr)
        return 1
    finally:
        if handles_signals:
            signal.signal(signal.SIGTERM, previous if previous is not None else signal.SIG_DFL)


def _main_thread():
    import threading
    return threading.current_thread() is threading.main_thread()


def console():
    """The console command `glider` (pyproject.toml): the same subcommands as python -m harness."""
    sys.exit(main(prog="glider"))


__all__ = ["main", "console", "register", "Subcommand", "FlightError", "UsageError"]
