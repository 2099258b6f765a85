"""Command line of `replay` and `calibrate`, registered with harness.cli (its error boundary, and for replay
its whole-or-nothing output folder)."""

import math
import re
import sys
from pathlib import Path

from .cli import Subcommand, UsageError, add_fmu_options, fmu_of, register
from .fmu import REPO
from .vehicles import DEFAULT_VEHICLE, add_vehicle_option

RECORDING_HELP = ("a CSV file (time,depth,pitch,ballast_pumped[,battery_position,density,pressure,m_speed] in s, m, "
                  "rad, cc, inches, kg/m3, dbar, m/s) or a quoted glob of Slocum dbd/ebd files")
# --train -100:-1 is a value, not an option (argparse takes what starts with '-' and is not a number for one)
TRAIN_VALUE = re.compile(r"^-\d+$|^-\d*\.\d+$|^[-+.\deE]*:[-+.\deE]*$")


def replay_arguments(p):
    p.add_argument("recording", help=RECORDING_HELP)
    add_recording_options(p)
    p.add_argument("--params", type=Path, metavar="FILE", help="fly these parameters (JSON name -> value, as "
                                                                "calibrate writes them; default: the first guess "
                                                                "from the recording)")


def calibrate_arguments(p):
    p._negative_number_matcher = TRAIN_VALUE
    p.add_argument("recordings", nargs="+", metavar="recording",
                   help=RECORDING_HELP + "; several recordings of one glider are fitted together")
    add_recording_options(p)
    p.add_argument("--params", type=Path, metavar="FILE", help="start from these parameters (default: the first "
                                                                "guess from the recordings)")
    p.add_argument("--fit", help="comma-separated names to fit (default: ballast_density,K_D0,K_M,z_CB_h,x_CB_h,"
                                 "battery_mass,hull_compressibility; battery_mass only with a battery record); "
                                 "lateral names (K_MY_delta, K_MY, K_R, ...) are fitted on the heading rate and roll")
    p.add_argument("--lateral", action="store_true",
                   help="after the longitudinal fit, fit the rudder and the lateral coefficients on the heading rate "
                        "and the roll (default set K_MY_delta,K_MY,fin_offset,K_MR,K_MR_delta,roll_offset,K_MY_alpha,"
                        "attitude_misalignment)")
    p.add_argument("--train", metavar="T0:T1", help="fit on the samples between these times, s since each "
                                                    "recording's first (default: the whole recording)")
    p.add_argument("--output", type=output_file, help="the parameter file to write: a new file, or one calibrate "
                                                      "wrote (default out/calibrated.json)")
    p.add_argument("--allow-degenerate", action="store_true",
                   help="write the fit even where the data do not determine it (the file says so)")
    p.add_argument("--no-progress", action="store_true", help="no progress on the terminal")


def output_file(text):
    if not text.strip():
        import argparse
        raise argparse.ArgumentTypeError("must name a file (an empty name is no file)")
    return Path(text)


def add_recording_options(p):
    p.add_argument("--cache-dir", type=Path, help="dbdreader's .cac files (default: cac/ beside the recording)")
    add_vehicle_option(p, default=DEFAULT_VEHICLE)
    add_fmu_options(p, "the FMU to replay through")


REPLAY_DESCRIPTION = ("Fly the FMU through a recorded Slocum mission (its pumped volume, battery position, fin, "
                      "battery roll and in-situ density) from the recorded start, depth, pitch, heading and roll; "
                      "write replay.csv, replay.png (with the map of the track) and rms.csv (depth rate, pitch, "
                      "heading rate and roll over the glides: depth between 15 % and 85 % of the recording's "
                      "range); print each surfacing's distance from its GPS fix. "
                      "Without --params the glider is the vehicle's, ballasted, drag and trim guessed from the "
                      "recording's steady glides.")
CALIBRATE_DESCRIPTION = ("Fit parameters to the depth rate and pitch of recordings' glides with "
                         "scipy.optimize.least_squares, from the first guess (--lateral: then the rudder and "
                         "lateral coefficients to the heading rate and roll), and write a parameter file that fly, "
                         "replay, trim and sweep take with --params. A fit that ends on a bound, with an "
                         "ill-conditioned Jacobian or no better than its start is refused (exit 1).")


def note(text):
    print(f"harness: note: {text}", file=sys.stderr)


def start_params(args):
    """--params FILE as a dict, or None."""
    from .params import ParamsError, load_params
    if args.params is None:
        return None
    try:
        return load_params(args.params)
    except ParamsError as error:
        raise UsageError(str(error)) from None


def vehicle_of(args):
    from .replay import glider
    from .vehicles import load_vehicle
    name = args.vehicle or DEFAULT_VEHICLE
    vehicle = load_vehicle(name)
    return glider(vehicle, base=vehicle, source=f"--vehicle {name}")


def check_fmu_bounds(params, fmu, source):
    """The FMU's parameters of a glider within modelDescription.xml's bounds (before anything flies)."""
    from .fmu import glider_model_description
    from .params import fmu_params
    from .replay import with_volume
    from .validate import check_parameters
    md = glider_model_description(str(fmu), Path(fmu).stat().st_mtime_ns)
    check_parameters(fmu_params(with_volume(params)), md, option=source)


def note_inert_battery_roll(rec, params):
    """A recorded battery roll on a glider whose battery it cannot move off the long axis: say so in one line (the
    replay feeds it, and it turns nothing)."""
    from .fmu import parameter_defaults
    p = dict(parameter_defaults(), **params)
    if rec.battery_roll is None or (p["battery_mass"] > 0 and p["battery_z"] != 0):
        return
    why = "battery_mass is 0" if not p["battery_mass"] > 0 else "battery_z is 0 (the battery on the long axis)"
    note(f"{Path(rec.source).name}'s battery roll is fed to the FMU, but the glider's {why}: the roll moves no mass "
         f"and turns nothing")


def read(specs, cache_dir):
    from .recordings import load_recording
    recs = [load_recording(spec, cache_dir) for spec in specs]
    for rec in recs:
        for text in rec.notes:
            note(text)
    return recs


def cmd_replay(args):
    from .first_guess import first_guess
    from .navigation import format_surfacings
    from .replay import format_scores, glider, replay_to_folder
    vehicle = vehicle_of(args)
    user = start_params(args)
    fmu = fmu_of(args)
    rec, = read([args.recording], args.cache_dir)
    if user is None:
        guess, text = first_guess([rec], vehicle)
        params = dict(vehicle, **guess)
        print(text)
        title = "first guess"
    else:
        params = glider(user, base=vehicle, source=f"--params {args.params}")
        title = f"--params {args.params.name}"
    check_fmu_bounds(params, fmu, "--params" if user is not None else f"--vehicle {args.vehicle or DEFAULT_VEHICLE}")
    note_inert_battery_roll(rec, params)
    rows, surfaced = replay_to_folder(rec, params, args.output, fmu, title)
    print(format_scores(rows))
    if surfaced:
        print(format_surfacings(surfaced))
    print(f"wrote {args.output_target}/replay.csv, rms.csv and replay.png")
    return 0


def parse_train(text):
    start, sep, stop = (text or "").partition(":")
    try:
        window = (float(start), float(stop))
    except ValueError:
        raise UsageError(f"--train expects T0:T1 in seconds, got {text!r}") from None
    if not sep or not all(map(math.isfinite, window)) or not window[0] < window[1]:
        raise UsageError(f"--train expects T0:T1 with T0 < T1, got {text!r}")
    return window


class Progress:
    """What calibrate is doing, on one line of a terminal (nothing when stderr is not one)."""

    def __init__(self, enabled):
        self.enabled = enabled and sys.stderr.isatty()
        self.shown = False

    def __call__(self, phase, flights=None, rms=None):
        if not self.enabled:
            return
        text = phase if flights is None else f"{phase}: {flights} flights, RMS {rms:.3f}"
        sys.stderr.write(f"\r\033[K{text}")
        sys.stderr.flush()
        self.shown = True

    def done(self):
        if self.shown:
            sys.stderr.write("\r\033[K")
            sys.stderr.flush()


def cmd_calibrate(args):
    from .calibrate import CalibrationError, calibrate, check_fit_names
    from .params import ParameterFile
    from .replay import glider, with_volume
    fit = tuple(n.strip() for n in args.fit.split(",")) if args.fit is not None else None
    if fit is not None:
        try:
            check_fit_names(fit)
        except CalibrationError as error:
            raise UsageError(str(error)) from None
    train = parse_train(args.train) if args.train is not None else None
    vehicle = vehicle_of(args)
    user = start_params(args)
    fmu = fmu_of(args)
    if user is not None:
        check_fmu_bounds(glider(user, base=vehicle, source=f"--params {args.params}"), fmu, "--params")
    output = ParameterFile(args.output or REPO / "out" / "calibrated.json").prepare()
    progress = Progress(not args.no_progress)
    try:
        progress(f"reading {len(args.recordings)} recording(s)")
        recs = read(args.recordings, args.cache_dir)
        progress("first guess" if user is None else "starting")
        fitted, report = calibrate(recs, fit, train, user, fmu, vehicle=vehicle,
                                   allow_degenerate=args.allow_degenerate, progress=progress, lateral=args.lateral)
        progress(f"writing {output.target}")
        output.commit(with_volume(fitted), fit=report)
    except BaseException:
        progress.done()
        output.discard()
        raise
    progress.done()
    names = ", ".join(r.name for r in recs)
    if "first_guess" in report:
        print(report["first_guess"])
    print_stage(report, f"fitted on {report['samples']} samples of {names} in {report['flights']} flights")
    if "lateral" in report:
        print_stage(report["lateral"], "then the lateral fit")
    print(f"wrote {output.target}")
    return 0


def print_stage(report, what):
    """One fit's line (its RMS before and after, the Jacobian's condition) and a line per fitted parameter."""
    parts = []
    for name, scale, unit, digits in (("depth_rate_rms", 100.0, "cm/s", 2), ("pitch_rms", 180 / math.pi, "deg", 2),
                                      ("heading_rate_rms", 180 / math.pi, "deg/s", 3), ("roll_rms", 180 / math.pi, "deg", 2)):
        if name in report:
            label = name[:-4].replace("_", " ")
            parts.append(f"{label} RMS {scale * report[name]:.{digits}f} {unit} (start {scale * report['start_' + name]:.{digits}f})")
    print(f"{what}: {', '.join(parts)}; Jacobian condition {report['jacobian_condition']:.3g}")
    for name, row in report["fitted"].items():
        error = ("at a bound" if row["at_bound"] else "undetermined" if row["standard_error"] is None
                 else f"+- {row['standard_error']:.3g}")
        print(f"  {name:22s} {row['value']:12.6g}  {error}  (start {row['start']:.6g})")
    for name, value in report.get("scaled_with_the_rudder", {}).items():
        print(f"  {name:22s} {value:12.6g}  scaled with K_MY_delta (one rudder)")
    for name, why in report.get("held", {}).items():
        print(f"  {name:22s} {why}")
    if "degenerate" in report:
        print(f"  degenerate (kept with --allow-degenerate): {report['degenerate']}")


register(Subcommand("replay", "fly a recorded mission's pump, battery and fin; recorded vs simulated, RMS errors",
                    replay_arguments, cmd_replay, output=lambda args: REPO / "out" / "replay",
                    description=REPLAY_DESCRIPTION))
register(Subcommand("calibrate", "fit parameters to recordings' depth rate and pitch (least squares)",
                    calibrate_arguments, cmd_calibrate, description=CALIBRATE_DESCRIPTION))
