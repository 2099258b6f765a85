"""Fit FMU (and replay) parameters to recordings' depth rate and pitch on their glides.

scipy.optimize.least_squares (trust region reflective, within bounds) on the residuals
(depth rate error / 1 cm/s, pitch error / 1 deg) of the scored samples (the glides, see
Recording.glides) inside the training window of every recording, each flown from its own start in
its own water; the depth rate of the flight gets the same central differences as the recording's.
Each parameter is fitted as a multiple of its start value (or of a scale where the start is 0), so
that the problem is well scaled. Without a parameter file the fit starts from the first guess
(harness.first_guess) on the training samples.

A fit cannot fool its user: it is refused (CalibrationError, one line naming the parameters the data
do not determine) when it ends with a parameter on a bound (or nearer to it than its standard error), when the Jacobian at the solution is
singular or ill-conditioned (its columns scaled to unit length, a condition number above
CONDITION_LIMIT; the parameters named are those of the directions whose singular values are that far
below the largest), when a parameter's standard error sqrt(diag((J^T J)^-1) * residual variance)
exceeds its own scale (RELATIVE_ERROR_LIMIT), or when the fit does not improve on its start;
allow_degenerate returns it anyway, saying so in the report. The default fit set is what the
recordings determine: DEFAULT_FIT less the battery's mass where no battery moves, and less, one at a
time, the worst determined of the OPTIONAL parameters while the fit is degenerate (each held at its
start, the report saying why); a degenerate fit of the first guess's own parameters is refused.

The longitudinal fit flies the recordings in the vertical plane (Recording.in_the_plane: the rudder
amidships, level, no current, a symmetric glider), the 2-D model's flight: the depth rate and the pitch are the plane's, and
lateral coefficients it does not fit cannot bend it (a start whose rudder turns the glider at 20 deg/s
otherwise drags the drag and the trim with it). The 3-D replay with the lateral fit then flies the glides
of amadeus-2014-204-05-000 0.09 cm/s and 0.07 deg RMS off its flight in the plane (bench/validate_3d.py).

The heading and the roll (on request: lateral): after the longitudinal fit, the rudder's and the lateral
coefficients are fitted on the heading rate (per 0.1 deg/s: 31 s smoothing of the unwrapped heading,
replay.heading_rate, the same for the flight) and roll (per degree) errors of the same glides, with the
same refusals. DEFAULT_LATERAL is the documented default set; fitting K_MY_delta scales the rudder's
side force K_delta (and its roll moment K_MR_delta, unless that is fitted too) by the same factor: one
rudder, its geometry held (RUDDER).
"""

import math

import numpy as np
from scipy.optimize import least_squares

from .errors import FlightError, HarnessError, UsageError
from .first_guess import first_guess
from .params import CALIBRATE_MARK
from .recordings import Recording
from .replay import Replayer, check_tank, glider, heading_rate, recorded_roll, rms

# The default fit set: the first guess's (ballasting, drag, trim), and OPTIONAL ones a recording may or may not
# determine. The lift slope K_alpha is held at the vehicle's (published) value, as gliderflight holds its
# lift coefficients: without a measured speed through water it trades off against K_D0 and K_M.
DEFAULT_FIT = ("ballast_density", "K_D0", "K_M", "z_CB_h", "x_CB_h", "battery_mass", "hull_compressibility")
OPTIONAL = ("K_M", "battery_mass", "hull_compressibility")
BATTERY_PARAMETERS = ("battery_mass", "battery_x")
# The lateral fit's default set: the rudder's yaw moment, the weathercock stability, the fin's zero and the lift's
# yaw moment (a glider's asymmetry, which turns a dive and a climb opposite ways) for the heading; the roll
# moments of the side-slip and of the rudder and the attitude sensor's offset and mounting (its frame turned
# about the hull's vertical axis, which reads part of the pitch as roll) for the roll.
DEFAULT_LATERAL = ("K_MY_delta", "K_MY", "fin_offset", "K_MR", "K_MR_delta", "roll_offset", "K_MY_alpha",
                   "attitude_misalignment")
LATERAL_OPTIONAL = ("K_MR", "K_MY", "K_MR_delta", "K_MY_alpha")
ROLL_PARAMETERS = ("K_MR", "K_MR_delta", "K_MR_alpha", "K_P", "K_P_linear", "roll_offset", "attitude_misalignment")
# What a held parameter means for the others: their values and standard errors are those of the fit with it held
# (FMU-flown recordings: K_MR held at a start of 3.25 against a true 7.5 left K_MR_delta 10 of its standard errors
# off, and with no roll record K_MY 200; docs/real-gliders.md)
HELD_CAVEAT = "; the other values and their standard errors are as good as this value"
RUDDER_PARAMETERS = ("K_MY_delta", "K_delta", "K_MR_delta", "fin_offset")  # seen only through a recorded fin
# Fitting the first scales the others by the same factor: the rudder's side force and roll moment are its lift
# at its arm and height, which the yaw moment's fit does not change (unless they are fitted themselves).
RUDDER = {"K_MY_delta": ("K_delta", "K_MR_delta")}
LATERAL = {
    "K_MY_delta": (0.0, 500.0, 1.0),
    "K_delta": (0.0, 1000.0, 1.0),
    "K_MR_delta": (-500.0, 500.0, 1.0),
    "K_MR_alpha": (-500.0, 500.0, 1.0),
    "K_MY_alpha": (-500.0, 500.0, 0.1),
    "K_MY": (0.0, 2000.0, 10.0),
    "K_R": (0.0, 5000.0, 10.0),
    "K_R_linear": (0.0, 100.0, 1.0),
    "K_beta": (0.0, 2000.0, 10.0),
    "K_MR": (-500.0, 500.0, 1.0),
    "K_P": (0.0, 2000.0, 10.0),
    "K_P_linear": (0.0, 100.0, 1.0),
    "fin_offset": (-0.2, 0.2, 0.01),
    "roll_offset": (-0.2, 0.2, 0.01),
    "attitude_misalignment": (-0.2, 0.2, 0.01),
}
HEADING_RATE_UNIT = math.radians(0.1)  # rad/s: a lateral residual of 1 is 0.1 deg/s of heading rate
ROLL_UNIT = math.radians(1)            # rad: or 1 degree of roll
# name: (lower, upper, scale where the start value is 0). Only these may be fitted: geometry and
# coefficients that a recording of depth and pitch can tell apart. Mass and volume are not (the
# buoyancy sees their balance, ballast_density), nor the tank water at zero pumped, initial
# conditions or numerics.
TUNABLE = {
    "ballast_density": (990.0, 1100.0, 1025.0),
    "K_D0": (0.0, 100.0, 1.0),
    "K_D": (0.0, 5000.0, 100.0),
    "K_alpha": (1.0, 5000.0, 100.0),
    "K_M": (0.0, 2000.0, 10.0),
    "K_Q": (0.0, 5000.0, 10.0),
    "z_CB_h": (1e-4, 0.1, 0.01),
    "x_CB_h": (-0.1, 0.1, 0.01),
    "x_CB_tank_empty": (-1.0, 1.0, 0.1),
    "x_CB_tank_full": (-1.0, 1.0, 0.1),
    "battery_mass": (0.1, 30.0, 1.0),
    "battery_x": (-1.0, 1.0, 0.1),
    "hull_compressibility": (0.0, 1e-8, 1e-10),
    "added_mass_U": (0.0, 200.0, 1.0),
    "added_mass_W": (0.0, 200.0, 10.0),
    "added_inertia_Q": (0.0, 100.0, 1.0),
    "K_Q_linear": (0.0, 100.0, 1.0),
    **LATERAL,
}
RATE_UNIT = 0.01               # m/s: a residual of 1 is 1 cm/s of depth rate
PITCH_UNIT = math.radians(1)   # rad: or 1 degree of pitch
CONDITION_LIMIT = 1e4          # of the column-normalized Jacobian: beyond it, some combination of parameters is
                               # pinned down 1e4 times worse than the best determined one
RELATIVE_ERROR_LIMIT = 1.0
MAX_FLIGHTS = 2500             # a fit that needs more has not converged (about a minute of flights here)     # a standard error larger than the parameter's own scale: the data do not fix it


class CalibrationError(HarnessError, ValueError):
    """The fit could not be made, did not converge, or ended where the data do not determine it."""


def check_fit_names(names):
    """Refuse unknown or non-tunable names (a one-line message)."""
    from .replay import VEHICLE
    for name in names:
        if name not in TUNABLE:
            if name == "neutral_mass":
                raise CalibrationError(f"--fit neutral_mass: not a tunable parameter (the buoyancy is fitted as "
                                       f"ballast_density); tunable: {', '.join(TUNABLE)}")
            known = name in VEHICLE or name == "v"
            raise CalibrationError(f"--fit {name}: {'not a tunable parameter' if known else 'unknown parameter'}; "
                                   f"tunable: {', '.join(TUNABLE)}")
    if len(set(names)) != len(names):
        raise CalibrationError("--fit names each parameter once")
    if not names:
        raise CalibrationError("--fit needs at least one parameter")


def default_fit(recs, masks=None):
    """The default fit set of what the recordings hold: no battery parameters without a battery that moves on
    the training glides."""
    masks = masks or [np.ones_like(r.time, dtype=bool) for r in recs]
    moves = any(r.battery_recorded and np.ptp(r.battery_position[m]) > 1e-3 for r, m in zip(recs, masks) if m.any())
    return tuple(n for n in DEFAULT_FIT if moves or n not in BATTERY_PARAMETERS)


def check_same_glider(recs):
    names = sorted({r.vehicle for r in recs if r.vehicle})
    if len(names) > 1:
        raise CalibrationError(f"the recordings are of {len(names)} gliders ({', '.join(names)}): one fit is of one "
                               f"glider; calibrate each on its own")


def training_masks(recs, train):
    return [r.glides() & (r.window(*train) if train is not None else True) for r in recs]


class _Budget(Exception):
    pass


class _Degenerate(Exception):
    def __init__(self, line, undetermined, worst, fitted, report):
        super().__init__(line)
        self.line, self.undetermined, self.worst, self.fitted, self.report = line, undetermined, worst, fitted, report


def calibrate(recs, fit=None, train=None, params=None, fmu=None, max_flights=MAX_FLIGHTS, vehicle=None,
              allow_degenerate=False, progress=None, lateral=False):
    """Least-squares fit of one parameter set to one recording or several (each flown from its own start in
    its own water); returns (parameters, fit report). params: the start (over the vehicle, default the
    shallow Slocum); without it, the first guess from the training samples. The default fit set (fit None)
    is DEFAULT_FIT less what the recordings cannot determine: the battery's mass without a battery that
    moves, and then, one at a time, an OPTIONAL parameter the fit leaves undetermined (held at its start,
    said in the report's "held"). Names of LATERAL in fit, or lateral=True (DEFAULT_LATERAL for the names
    fit does not give), are fitted after the longitudinal ones on the heading rate and the roll; a fit of
    lateral names alone holds the longitudinal parameters at their start. progress(phase, flights, rms) is
    told of each flight. Raises CalibrationError (UsageError for a start the fit cannot use)."""
    recs = [recs] if isinstance(recs, Recording) else list(recs)
    check_same_glider(recs)
    masks = training_masks(recs, train)
    chosen = fit is not None
    if chosen:
        check_fit_names(tuple(fit))
    longitudinal = tuple(n for n in fit if n not in LATERAL) if chosen else default_fit(recs, masks)
    sideways = tuple(n for n in fit if n in LATERAL) if chosen else ()
    lateral_chosen = bool(sideways)
    left_out = ()  # the default lateral set's names a recording cannot determine (no roll or no fin record)
    if lateral and not sideways:
        sideways = default_lateral(recs)
        left_out = tuple(n for n in DEFAULT_LATERAL if n not in sideways)
    if sideways:
        check_lateral_recordings(recs, sideways)
    base = glider(base=vehicle)
    n = int(sum(m.sum() for m in masks))
    if n == 0 and train is not None:
        spans = ", ".join(f"{r.name} spans 0..{r.time[-1]:.0f} s" for r in recs)
        raise CalibrationError(f"--train {train[0]:g}:{train[1]:g} holds none of the recordings' glide samples ({spans})")
    most = max(len(longitudinal), len(sideways))
    if n < 2 * most + 2:
        where = "" if train is None else f" between {train[0]:g} and {train[1]:g} s"
        raise CalibrationError(f"{', '.join(r.source for r in recs)}: {n} scored samples{where}; at least "
                               f"{2 * most + 2} are needed for {most} parameters")
    guess_text = None
    if params is None:
        guess, guess_text = first_guess(recs, base, masks)
        start = dict(base, **guess)
    else:
        start = glider(params, base=base)
    for rec in recs:
        check_tank(rec, start)
    for name in longitudinal + sideways:
        low, high, _ = TUNABLE[name]
        if not low <= start[name] <= high:
            raise UsageError(f"the start value {name} = {start[name]:g} is outside its fit range [{low:g}, {high:g}]")
    replayer = Replayer(fmu) if fmu else Replayer()
    flights = [0]
    try:
        fitted, report = start, None
        if longitudinal:
            fitted, report = _stage([r.in_the_plane() for r in recs], masks, longitudinal, start, replayer, flights, max_flights, progress,
                                    LONGITUDINAL_STAGE, chosen, allow_degenerate)
        if sideways:
            fitted, side = _stage(recs, masks, sideways, fitted, replayer, flights, max_flights, progress,
                                  LATERAL_STAGE, lateral_chosen, allow_degenerate)
            for name in (n for n in left_out if n not in side.get("scaled_with_the_rudder", {})):  # (those: one rudder)
                record = "roll" if name in ROLL_PARAMETERS else "fin"
                side.setdefault("held", {})[name] = (f"held at its start {fitted[name]:.6g}: no {record} record to fit it "
                                                     f"on{HELD_CAVEAT}")
            if report is None:
                report = side
                report["longitudinal"] = "held at the start (only lateral parameters were asked for)"
            else:
                report["lateral"] = side
                report["flights"] = flights[0]
    finally:
        replayer.close()
    report.update(train=list(train) if train is not None else "all", recordings=[str(r.source) for r in recs])
    if guess_text:
        report["first_guess"] = guess_text
    return fitted, report


def default_lateral(recs):
    """DEFAULT_LATERAL less the roll's parameters where a recording has no roll record, and less the rudder's
    where one has no fin record (a glider that steers by rolling its battery)."""
    return tuple(n for n in DEFAULT_LATERAL if (n not in ROLL_PARAMETERS or all(r.roll is not None for r in recs))
                 and (n not in RUDDER_PARAMETERS or all(r.fin is not None for r in recs)))


def check_lateral_recordings(recs, names):
    for rec in recs:
        if rec.heading is None or (rec.fin is None and rec.battery_roll is None):
            raise CalibrationError(f"{rec.name} has no {'heading' if rec.heading is None else 'fin or battery roll'} "
                                   f"record: the lateral fit ({', '.join(names)}) needs the heading and the steering")
        roll = [n for n in names if n in ROLL_PARAMETERS]
        if roll and rec.roll is None:
            raise CalibrationError(f"{rec.name} has no roll record: {', '.join(roll)} cannot be fitted")
        rudder = [n for n in names if n in RUDDER_PARAMETERS]
        if rudder and rec.fin is None:
            raise CalibrationError(f"{rec.name} has no fin record: {', '.join(rudder)} cannot be fitted")


def _stage(recs, masks, fit, start, replayer, flights, max_flights, progress, stage, chosen, allow_degenerate):
    """One fit (longitudinal or lateral) with the default set's holding of undetermined OPTIONAL parameters;
    (parameters, report)."""
    held = {}
    optional_names = stage["optional"]
    while True:
        try:
            fitted, report = _fit(recs, masks, fit, start, replayer, flights, max_flights, progress, stage)
            break
        except _Degenerate as d:
            optional = [name for name in d.worst if name in optional_names]
            if chosen or not optional:
                if not allow_degenerate:
                    raise CalibrationError(f"{', '.join(r.name for r in recs)}: {stage['label']}{d.line} (fit fewer "
                                           f"parameters with --fit, or --allow-degenerate to keep it)") from None
                fitted, report = d.fitted, d.report
                report["degenerate"] = d.line
                break
            held[optional[0]] = d.line
            fit = tuple(name for name in fit if name != optional[0])
    if held:
        report["held"] = {name: f"held at its start {start[name]:.6g}: {why}{HELD_CAVEAT}" for name, why in held.items()}
    return fitted, report


def _longitudinal_targets(rec, mask, p):
    return [rec.depth_rate()[mask], rec.pitch[mask]]


def _longitudinal_residuals(rec, mask, flown, targets, p):
    return [(flown["depth_rate"][mask] - targets[0]) / RATE_UNIT, (flown["theta"][mask] - targets[1]) / PITCH_UNIT]


def _lateral_targets(rec, mask, p):
    return [heading_rate(rec.time, rec.heading)[mask]] + ([None] if rec.roll is not None else [])


def _lateral_residuals(rec, mask, flown, targets, p):
    parts = [(flown["heading_rate"][mask] - targets[0]) / HEADING_RATE_UNIT]
    if len(targets) > 1:  # the recorded roll depends on roll_offset and attitude_misalignment, which may be fitted
        parts.append((flown["roll"][mask] - recorded_roll(rec, p)[mask]) / ROLL_UNIT)
    return parts


# what each fit compares: (residual parts' names, their units), the recording's targets and the residuals
# and what the first part is measured against: a glider that never moves it (no model at all), with the
# factor and unit it is said in
LONGITUDINAL_STAGE = dict(label="", optional=OPTIONAL, parts=(("depth_rate_rms", RATE_UNIT), ("pitch_rms", PITCH_UNIT)),
                          targets=_longitudinal_targets, residuals=_longitudinal_residuals,
                          no_model=("depth rate", "a glider that holds its depth", 100.0, "cm/s"))
LATERAL_STAGE = dict(label="the lateral fit: ", optional=LATERAL_OPTIONAL,
                     parts=(("heading_rate_rms", HEADING_RATE_UNIT), ("roll_rms", ROLL_UNIT)),
                     targets=_lateral_targets, residuals=_lateral_residuals,
                     no_model=("heading rate", "a glider that holds its heading", math.degrees(1.0), "deg/s"))


def with_rudder(p, fit, start):
    """p with the rudder's K_delta (and K_MR_delta unless fitted) scaled as K_MY_delta was (RUDDER)."""
    for lead, followers in RUDDER.items():
        if lead in fit and start[lead] != 0:
            factor = p[lead] / start[lead]
            p.update({name: start[name] * factor for name in followers if name not in fit})
    return p


def _fit(recs, masks, fit, start, replayer, flights, max_flights, progress, stage=LONGITUDINAL_STAGE):
    """One least-squares fit of the names `fit` from start; (parameters, report), or _Degenerate."""
    scale = np.array([abs(start[n]) if start[n] != 0 else TUNABLE[n][2] for n in fit])
    lower = np.array([TUNABLE[n][0] for n in fit]) / scale
    upper = np.array([TUNABLE[n][1] for n in fit]) / scale
    x0 = np.array([start[n] for n in fit]) / scale
    targets = [(rec, mask, stage["targets"](rec, mask, start)) for rec, mask in zip(recs, masks)]
    n = int(sum(m.sum() for m in masks))
    failures = []

    def unpack(x):
        return with_rudder(dict(start, **{name: float(v) for name, v in zip(fit, x * scale)}), fit, start)

    def residuals(x):
        if flights[0] >= max_flights:
            raise _Budget
        p = unpack(x)
        parts = []
        for rec, mask, target in targets:
            try:
                flown = replayer.fly(rec, p)
            except FlightError as error:
                failures.append(str(error))
                parts.append(np.full(len(target) * int(mask.sum()), 1e3))  # a flight the FMU refuses is far off
                continue
            parts.append(np.concatenate(stage["residuals"](rec, mask, flown, target, p)))
        flights[0] += 1
        r = np.concatenate(parts)
        if progress is not None:
            progress(stage["label"].rstrip(": ") or "fit", flights[0], math.sqrt(np.mean(r ** 2)))
        return r

    try:
        initial = residuals(x0)
        result = least_squares(residuals, x0, bounds=(lower, upper), method="trf", x_scale="jac", diff_step=1e-4)
        final = residuals(result.x)
    except _Budget:
        raise CalibrationError(f"{recs[0].source}: the fit did not converge within {max_flights} flights (fit "
                               f"fewer parameters with --fit)") from None
    if result.status <= 0:
        raise CalibrationError(f"{recs[0].source}: the fit did not converge ({result.message})")
    if np.any(np.abs(final) >= 1e3) and failures:
        raise CalibrationError(f"{recs[0].source}: the fit ended on a flight the FMU refused: {failures[-1]}")
    fitted = unpack(result.x)
    errors, condition, weak = determination(result.jac, final, fit)
    # on a bound: held there by the fit, or nearer to it than its standard error (the data cannot tell them apart)
    near = np.minimum(result.x - lower, upper - result.x) <= np.maximum(1e-6 * (upper - lower),
                                                                       np.where(np.isfinite(errors), errors, 0.0))
    at_bound = [name for name, held, close in zip(fit, result.active_mask, near) if held != 0 or close]
    loose = [name for name, e in zip(fit, errors) if name not in weak and not e <= RELATIVE_ERROR_LIMIT]
    undetermined = [name for name in fit if name in set(at_bound) | set(weak) | set(loose)]
    report = dict(
        written_by=CALIBRATE_MARK,
        fitted={name: dict(value=fitted[name], start=start[name],
                           standard_error=None if name in at_bound or not math.isfinite(e) else float(e * s),
                           at_bound=name in at_bound)
                for name, e, s in zip(fit, errors, scale)},
        samples=n, flights=flights[0], message=result.message,
        jacobian_condition=condition, condition_limit=CONDITION_LIMIT,
    )
    for k, (name, unit) in enumerate(stage["parts"]):
        if k < len(targets[0][2]):
            report[name] = part_rms(final, targets, k, unit)
            report["start_" + name] = part_rms(initial, targets, k, unit)
    followers = {f: fitted[f] for lead, fs in RUDDER.items() if lead in fit for f in fs if f not in fit}
    if followers:
        report["scaled_with_the_rudder"] = followers
    problems = []
    if not final @ final < initial @ initial:
        problems.append(f"the fit did not improve on its start (RMS {math.sqrt(np.mean(initial ** 2)):.4g})")
        undetermined = list(fit)
    # A fit that ends farther from the record than no model at all is a start far from the glider's or a local
    # minimum, not a result (seen: sebastian-2014-204-05-000's lateral fit from the paper glider's lateral defaults)
    what, still, factor, unit = stage["no_model"]
    ended = part_rms(final, targets, 0, stage["parts"][0][1])
    none = rms(np.concatenate([target[0] for _, _, target in targets]))
    if not ended < none:
        problems.append(f"it ended farther from the record than {still} ({what} RMS {ended * factor:.3g} {unit} "
                        f"against {none * factor:.3g}: start from a vehicle's or a parameter file's values, "
                        f"--vehicle or --params)")
        undetermined = list(fit)
    if at_bound:
        problems.append(f"{', '.join(at_bound)} ended on {'a bound' if len(at_bound) == 1 else 'bounds'}")
    if weak:
        problems.append(f"the Jacobian is {'singular' if not math.isfinite(condition) else 'ill-conditioned'} "
                        f"(condition {condition:.3g} > {CONDITION_LIMIT:g})")
    if loose:
        problems.append(f"standard errors beyond the values' scale for {', '.join(loose)}")
    if problems:
        # the worst determined first: on a bound, then by standard error relative to the parameter's scale
        worst = sorted(undetermined, key=lambda name: (name not in at_bound, -errors[fit.index(name)]))
        raise _Degenerate(f"the data do not determine {', '.join(undetermined)}: {'; '.join(problems)}",
                          undetermined, worst, fitted, report)
    return fitted, report


def determination(jac, residual, names):
    """(standard errors in units of each parameter's scale, condition number of the column-normalized
    Jacobian, the names the ill-determined directions involve). The others' standard errors are those with
    the ill-determined ones held."""
    norms = np.linalg.norm(jac, axis=0)
    weak = [name for name, v in zip(names, norms) if not v > 1e-12 * max(norms.max(), 1e-300)]
    condition = math.inf
    if not weak:
        _, s, vt = np.linalg.svd(jac / norms, full_matrices=False)
        condition = float(s[0] / s[-1]) if s[-1] > 0 else math.inf
        for k in np.flatnonzero(s < s[0] / CONDITION_LIMIT):
            weak += [name for name, c in zip(names, vt[k]) if abs(c) > 0.3 and name not in weak]
    errors = np.full(len(names), np.inf)
    keep = [k for k, name in enumerate(names) if name not in weak]
    if keep:
        j = jac[:, keep]
        dof = max(len(residual) - len(keep), 1)
        try:
            covariance = np.linalg.inv(j.T @ j) * (residual @ residual) / dof
            errors[keep] = np.sqrt(np.abs(np.diag(covariance)))
        except np.linalg.LinAlgError:
            pass
    return errors, condition, weak


def part_rms(r, targets, k, unit):
    """The RMS of the k-th residual part (in its unit) over every recording, out of the concatenated vector."""
    chosen, at = [], 0
    for _, mask, target in targets:
        n = int(mask.sum())
        chosen.append(r[at + k * n:at + (k + 1) * n])
        at += len(target) * n
    return rms(np.concatenate(chosen) * unit)
