"""Command line: python -m harness {fly,check,trim,golden} ..."""

import argparse
import json
import math
import sys
from pathlib import Path

from . import analysis, checks, params as params_io, replay_cli, results as results_io
from .fmu import DEFAULT_FMU, REPO, parameter_defaults
from .schedules import CsvSchedule, DepthSchedule, PaperSchedule
from .simulate import FlightError, fly
from .trim import steady_glide

GOLDEN = REPO / "tests" / "data" / "golden_paper.csv"
DEPTH_STOP_CAP = 20000.0  # s: the depth mission ends when its cycles are done, or here

DESCRIPTION = """\
Fly the glider FMU through a ballast schedule, summarize and plot the flight, and check it.

Scenarios:
  paper  Section 4's open-loop saw-tooth from U0 = 0.5 m/s, W0 = 0.25 m/s, theta0 = pi/8:
         hold 2.2 kg for 140 s, ramp to 0.56 kg in 50 s, hold 260 s, ramp back in 50 s
         (period 500 s; default stop time 2000 s = 4 cycles).
  depth  closed loop: dive heavy (2.2 kg) to --target-depth, pump to light (0.56 kg), climb to
         --surface-depth, pump back, for --cycles cycles; the harness reads the FMU's depth at
         every communication step and sets the ballast input.
  csv    your own schedule, --schedule-csv FILE with the header 'time,ballast_mass'
         (linear between rows, two rows at one time make a step, held after the last row).
"""


class UsageError(Exception):
    pass


def parse_param(text):
    name, sep, value = text.partition("=")
    name = name.strip()
    if not sep or not name:
        raise UsageError(f"--param expects NAME=VALUE, got {text!r}")
    defaults = parameter_defaults()
    if name not in defaults:
        raise UsageError(f"unknown parameter {name!r}; the FMU's parameters are: {', '.join(defaults)}")
    try:
        number = float(value)
    except ValueError:
        raise UsageError(f"--param {name}: {value!r} is not a number") from None
    if not math.isfinite(number):
        raise UsageError(f"--param {name}: the value must be finite, got {value!r}")
    return name, number


def file_params(args):
    """--params FILE: the FMU parameters of a parameter file (calibrate writes them); --param overrides."""
    if getattr(args, "params", None) is None:
        return {}
    try:
        return params_io.fmu_params(params_io.load_params(args.params))
    except params_io.ParamsError as error:
        raise UsageError(str(error)) from None


def add_flight_options(p):
    p.add_argument("--scenario", choices=("paper", "depth", "csv"), default=None,
                   help="which mission to fly (default paper, or csv when --schedule-csv is given)")
    p.add_argument("--schedule-csv", type=Path, help="a ballast schedule of your own (time,ballast_mass)")
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                   help="override an FMU parameter (repeatable), e.g. --param K_D0=8")
    p.add_argument("--params", type=Path, metavar="FILE", help="FMU parameters from a JSON file (name -> value)")
    p.add_argument("--stop-time", type=float, help="s (paper: 2000; depth: a cap of 20000, the mission ends "
                                                    "when its cycles are done; csv: the last time in the file)")
    p.add_argument("--step", type=float, default=1.0, help="communication step, s (default 1)")
    p.add_argument("--fmu", type=Path, default=DEFAULT_FMU, help="the FMU to fly (default build/Glider.fmu)")
    g = p.add_argument_group("paper schedule")
    g.add_argument("--dive-hold", type=float, default=PaperSchedule.dive_hold, help="s at 2.2 kg (default 140)")
    g.add_argument("--climb-hold", type=float, default=PaperSchedule.climb_hold, help="s at 0.56 kg (default 260)")
    g.add_argument("--ramp", type=float, default=PaperSchedule.ramp, help="s per ramp (default 50)")
    g = p.add_argument_group("depth mission")
    g.add_argument("--target-depth", type=float, default=30.0, help="m, where the dive inflects (default 30)")
    g.add_argument("--surface-depth", type=float, default=5.0, help="m, where the climb inflects (default 5)")
    g.add_argument("--cycles", type=int, default=3, help="dive-climb cycles (default 3)")


def mission(args):
    """Validate the flight options; returns a dict that describes the flight and a schedule factory."""
    params = {**file_params(args), **dict(parse_param(text) for text in args.param)}
    scenario = args.scenario or ("csv" if args.schedule_csv else "paper")
    if scenario == "csv" and not args.schedule_csv:
        raise UsageError("--scenario csv needs --schedule-csv FILE")
    if args.schedule_csv and scenario != "csv":
        raise UsageError(f"--schedule-csv goes with --scenario csv, not {scenario}")
    if not (math.isfinite(args.step) and args.step > 0):
        raise UsageError(f"--step must be a positive number of seconds, got {args.step}")
    capacity = params.get("tank_capacity", parameter_defaults()["tank_capacity"])
    if scenario == "paper":
        for name in ("dive_hold", "climb_hold", "ramp"):
            value = getattr(args, name)
            if not (math.isfinite(value) and value >= 0):
                raise UsageError(f"--{name.replace('_', '-')} must be a non-negative number of seconds")
        schedule = PaperSchedule(dive_hold=args.dive_hold, climb_hold=args.climb_hold, ramp=args.ramp)
        if schedule.period <= 0:
            raise UsageError("the paper schedule needs a positive period")
        factory = lambda: schedule  # noqa: E731
        stop_time = 2000.0
    elif scenario == "depth":
        try:
            DepthSchedule(args.target_depth, args.surface_depth, args.cycles)
        except ValueError as error:
            raise UsageError(str(error)) from None
        factory = lambda: DepthSchedule(args.target_depth, args.surface_depth, args.cycles)  # noqa: E731
        stop_time = DEPTH_STOP_CAP
    else:
        try:
            schedule = CsvSchedule(args.schedule_csv, capacity=capacity)
        except ValueError as error:
            raise UsageError(str(error)) from None
        factory = lambda: schedule  # noqa: E731
        stop_time = float(schedule.times[-1])
    if args.stop_time is not None:
        stop_time = args.stop_time
    if not (math.isfinite(stop_time) and stop_time > 0):
        raise UsageError(f"--stop-time must be a positive number of seconds, got {stop_time}")
    n = round(stop_time / args.step)
    if n < 1 or not math.isclose(n * args.step, stop_time, rel_tol=1e-9, abs_tol=1e-9):
        raise UsageError(f"--stop-time {stop_time} s is not a whole number of --step {args.step} s")
    if not Path(args.fmu).exists():
        raise UsageError(f"{args.fmu} does not exist: run ./build.sh first")
    flight = dict(scenario=scenario, schedule=factory().describe(), params=params,
                  step=args.step, stop_time=stop_time)
    return flight, factory


def run_flight(flight, factory, fmu):
    schedule = factory()
    stop_when = getattr(schedule, "done", None)
    data = fly(schedule, flight["stop_time"], flight["step"], flight["params"], fmu, stop_when=stop_when)
    if flight["scenario"] == "depth":
        flight["mission_complete"] = bool(schedule.finished)
    return data


def summarize(flight, data):
    return dict(flight=flight, totals=analysis.mission_totals(data),
                glides=analysis.summarize_glides(data, flight["params"]))


def golden_for(flight):
    """The golden result if this flight is the one it was made from, else None."""
    if not GOLDEN.exists():
        return None
    with open(GOLDEN) as f:
        meta = json.loads(f.readline().lstrip("# "))
    return results_io.read_csv(GOLDEN) if meta == golden_flight_key(flight) else None


def golden_flight_key(flight):
    return dict(scenario=flight["scenario"], schedule=flight["schedule"], params=flight["params"],
                step=flight["step"], stop_time=flight["stop_time"])


def print_summary(summary, out=sys.stdout):
    totals = summary["totals"]
    print(f"flew {totals['duration']:.0f} s: {totals['horizontal_distance']:.1f} m forward, "
          f"depth {totals['min_depth']:.1f} .. {totals['max_depth']:.1f} m, "
          f"pumped {totals['pumped_water_mass']:.2f} kg of water", file=out)
    print(f"{'glide':6} {'start s':>8} {'length s':>8} {'dz m':>8} {'dx m':>8} {'speed m/s':>10} "
          f"{'trim':>8} {'path deg':>9} {'trim':>7} {'pitch deg':>9} {'trim':>7}", file=out)
    for g in summary["glides"]:
        row = f"{g['kind']:6} {g['start']:8.0f} {g['duration']:8.0f} {g['depth_change']:8.2f} {g['horizontal_distance']:8.2f}"
        if "steady" in g and "speed" in g.get("trim", {}):
            s, t = g["steady"], g["trim"]
            row += (f" {s['speed']['mean']:10.4f} {t['speed']:8.4f} {math.degrees(s['glide_path_angle']['mean']):9.2f} "
                    f"{math.degrees(t['glide_path_angle']):7.2f} {math.degrees(s['theta']['mean']):9.2f} "
                    f"{math.degrees(t['theta']):7.2f}")
        else:
            row += "   (no steady part)"
        print(row, file=out)


def cmd_fly(args):
    flight, factory = mission(args)
    out_dir = args.output_dir or REPO / "out" / flight["scenario"]
    data = run_flight(flight, factory, args.fmu)
    summary = summarize(flight, data)
    # Write only after the flight succeeded, so that a failed run leaves nothing misleading.
    from .plots import make_plots
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    results_io.write_csv(out_dir / "results.csv", data)
    results_io.write_summary(out_dir / "summary.json", summary)
    plots = make_plots(data, out_dir, flight["scenario"])
    print_summary(summary)
    print(f"wrote {out_dir}/results.csv, summary.json and {len(plots)} plots")
    return 0


def cmd_check(args):
    if args.results_dir is not None:
        folder = Path(args.results_dir)
        if not (folder / "results.csv").exists() or not (folder / "summary.json").exists():
            raise UsageError(f"{folder} has no results.csv and summary.json (write them with 'fly')")
        data = results_io.read_csv(folder / "results.csv")
        flight = results_io.read_summary(folder / "summary.json")["flight"]
    else:
        flight, factory = mission(args)
        data = run_flight(flight, factory, args.fmu)
    summary = summarize(flight, data)
    if args.golden:
        golden = results_io.read_csv(args.golden)
    elif args.no_golden:
        golden = None
    else:
        golden = golden_for(flight)
    found = checks.check_flight(data, summary["glides"], golden)
    if flight.get("mission_complete") is False:
        found.append(checks.Check("depth mission completes", False,
                                  f"the {flight['schedule']['cycles']} cycles were not done by {flight['stop_time']} s"))
    print_summary(summary)
    print()
    print(checks.report(found))
    if golden is None:
        print("(no golden comparison: this is not the flight tests/data/golden_paper.csv was made from)")
    return 0 if all(c.passed for c in found) else 1


def cmd_trim(args):
    params = {**file_params(args), **dict(parse_param(text) for text in args.param)}
    try:
        glide = steady_glide(args.ballast_mass, params)
    except ValueError as error:
        print(f"harness trim: {error}", file=sys.stderr)
        return 1
    kind = "dive" if glide.vertical_speed > 0 else "climb"
    print(f"steady {kind} at ballast_mass = {glide.ballast_mass} kg:")
    print(f"  speed             {glide.speed:.6f} m/s")
    print(f"  angle of attack   {glide.alpha:+.6f} rad ({math.degrees(glide.alpha):+.3f} deg)")
    print(f"  pitch             {glide.theta:+.6f} rad ({math.degrees(glide.theta):+.3f} deg)")
    print(f"  glide-path angle  {glide.glide_path_angle:+.6f} rad ({math.degrees(glide.glide_path_angle):+.3f} deg)")
    print(f"  horizontal speed  {glide.horizontal_speed:.6f} m/s")
    print(f"  vertical speed    {glide.vertical_speed:+.6f} m/s (positive down)")
    return 0


def cmd_golden(args):
    """Regenerate tests/data/golden_paper.csv from the current FMU, on purpose."""
    args.scenario, args.schedule_csv, args.param, args.stop_time, args.step = "paper", None, [], None, 1.0
    args.dive_hold, args.climb_hold, args.ramp = PaperSchedule.dive_hold, PaperSchedule.climb_hold, PaperSchedule.ramp
    flight, factory = mission(args)
    data = run_flight(flight, factory, args.fmu)
    GOLDEN.parent.mkdir(parents=True, exist_ok=True)
    partial = GOLDEN.with_suffix(".partial")
    results_io.write_csv(partial, data, ["time", "ballast_mass", *checks.GOLDEN_TOLERANCE], precision=12,
                         comment=json.dumps(golden_flight_key(flight)))
    partial.replace(GOLDEN)
    print(f"wrote {GOLDEN} ({len(data)} rows)")
    return 0


def cmd_sweep(args):
    from . import sweep
    try:
        ranges = [sweep.parse_range(text) for text in args.vary]
    except ValueError as error:
        raise UsageError(str(error)) from None
    if not ranges:
        raise UsageError("sweep needs at least one --vary NAME=LOW:HIGH")
    if len({r.name for r in ranges}) != len(ranges):
        raise UsageError("each parameter may be varied once")
    if args.grid is not None:
        if args.grid < 1:
            raise UsageError("--grid needs at least 1 point per parameter")
        samples = sweep.grid_samples(ranges, args.grid)
    else:
        if args.samples < 1:
            raise UsageError("--samples must be at least 1")
        samples = sweep.random_samples(ranges, args.samples, args.seed)
    samples = [{**file_params(args), **sample} for sample in samples]
    if not Path(args.fmu).exists():
        raise UsageError(f"{args.fmu} does not exist: run ./build.sh first")
    out_dir = args.output_dir or REPO / "out" / "sweep"
    rows = sweep.sweep_to_folder(out_dir, ranges, samples, scheduler=args.scheduler, workers=args.workers,
                                 serial=args.serial, progress=not args.no_progress, cycles=args.cycles,
                                 step=args.step, fmu=str(args.fmu))
    failed = [r for r in rows if r["status"] != "ok"]
    print(f"{len(rows)} missions, {len(failed)} failed; wrote {out_dir}/sweep.csv and trade_offs.png")
    for r in failed:
        print(f"  sample {r['sample']} failed: {r['error']}")
    return 0


def build_parser():
    parser = argparse.ArgumentParser(prog="python -m harness", description=DESCRIPTION,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("fly", help="fly one mission; write results.csv, summary.json and plots",
                       description=DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_flight_options(p)
    p.add_argument("--output-dir", type=Path, help="where to write (default out/<scenario>/)")
    p.set_defaults(func=cmd_fly)
    p = sub.add_parser("check", help="check a results folder, or a fresh flight; exit 1 if a check fails",
                       description=DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("results_dir", nargs="?", type=Path, help="a folder written by fly (else fly afresh)")
    add_flight_options(p)
    p.add_argument("--golden", type=Path, help="compare with this golden file (default: tests/data/golden_paper.csv "
                                               "when the flight is the one it was made from)")
    p.add_argument("--no-golden", action="store_true", help="skip the golden comparison")
    p.set_defaults(func=cmd_check)
    p = sub.add_parser("trim", help="the steady glide at a ballast mass, from the force and moment balances")
    p.add_argument("--ballast-mass", type=float, required=True, help="kg of water in the tank")
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUE", help="override a parameter")
    p.add_argument("--params", type=Path, metavar="FILE", help="parameters from a JSON file (name -> value)")
    p.set_defaults(func=cmd_trim)
    p = sub.add_parser("sweep", help="one depth mission per sample of parameters, on Dask; a table and trade-off plots",
                       description="Sweep FMU parameters (and the mission's heavy, light, target_depth and "
                                   "surface_depth) over closed-loop depth missions. Each row of sweep.csv holds a "
                                   "sample and its mean horizontal speed (m/s), mean steady glide-path angle (rad), "
                                   "distance per cycle (m) and pumped water per km (L/km); a failed mission is "
                                   "recorded with its error. The same --seed gives the same table.")
    p.add_argument("--vary", action="append", default=[], metavar="NAME=LOW:HIGH|NAME=+-P%",
                   help="a parameter and its range, e.g. --vary heavy=1.8:2.4 --vary K_D=+-20%% (repeatable)")
    p.add_argument("--samples", type=int, default=20, help="random samples, uniform in the ranges (default 20)")
    p.add_argument("--grid", type=int, help="instead: this many points per parameter, every combination")
    p.add_argument("--seed", type=int, default=0, help="seed of the random samples (default 0)")
    p.add_argument("--cycles", type=int, default=2, help="dive-climb cycles per mission (default 2)")
    p.add_argument("--step", type=float, default=1.0, help="communication step, s (default 1)")
    p.add_argument("--scheduler", help="address of an existing Dask scheduler (default: a local cluster)")
    p.add_argument("--workers", type=int, default=2, help="workers of the local cluster (default 2)")
    p.add_argument("--serial", action="store_true", help="no Dask: fly the missions one after another here")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--output-dir", type=Path, help="where to write (default out/sweep/)")
    p.add_argument("--params", type=Path, metavar="FILE", help="base FMU parameters from a JSON file (name -> value)")
    p.add_argument("--fmu", type=Path, default=DEFAULT_FMU)
    p.set_defaults(func=cmd_sweep)
    p = sub.add_parser("golden", help="regenerate tests/data/golden_paper.csv from the current FMU, on purpose")
    p.add_argument("--fmu", type=Path, default=DEFAULT_FMU)
    p.set_defaults(func=cmd_golden)
    replay_cli.add_commands(sub)
    return parser


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except UsageError as error:
        parser.error(str(error))  # exits with status 2
    except (FlightError, FileNotFoundError, ValueError) as error:
        print(f"harness: {error}", file=sys.stderr)
        return 1
