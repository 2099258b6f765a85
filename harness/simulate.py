"""Fly the glider FMU (FMI 2.0 or 3.0, co-simulation) through a ballast schedule: the harness's fly, check,
golden and sweep, over the flight engine (harness.engine).

A mission schedule may be closed-loop: it reads the FMU's outputs at each communication point and sets
the ballast command from them. The flight does not depend on the communication step: an open-loop
schedule (one with breakpoints()) is flown with extra communication points at its corners, and over
each step the FMU gets the command at the step's start and the schedule's slope inside the step,
which is exact for a piecewise-linear schedule.
"""

import math
from pathlib import Path

from .engine import FMUWarning, Schedule, communication_points, fly as fly_fmu  # noqa: F401 (FMUWarning: the API)
from .errors import FlightError, UsageError
from .fmu import DEFAULT_FMU, glider_model_description, require_fmu
from .validate import check_command, check_parameters, check_steering, number, steering_limits

PROGRESS_MIN_STEPS = 100_000  # flights with more communication points than this show a progress bar


def fly(schedule, stop_time, step=1.0, params=None, fmu=DEFAULT_FMU, start_time=0.0, stop_when=None,
        progress=False, max_steps=None, on_warning=None, battery=None, summary_every=None, commands=None):
    """Fly from start_time to stop_time and record every `step` seconds.

    schedule(t, outputs) -> ballast command in kg, where outputs is a dict of the
    FMU's outputs at time t. An open-loop schedule may have breakpoints(start, stop,
    limit) (the times where its value or slope changes) and rate(t) (its slope):
    then it is flown exactly, corners as extra communication points, slopes passed
    as the input's rate (with rate alone, the slope at the middle of each step).
    Without them the command is held over each step.
    stop_when(t, outputs) -> bool ends the flight early (a mission that is done).
    Every command must lie in [0, tank_capacity] (the FMU would clamp it and fly
    something else); parameters must lie within their bounds (harness.validate).
    Warnings the FMU logs go to on_warning(text) (default: warnings.warn, FMUWarning).
    battery(t, outputs) -> battery_position command in m, the second input, flown like the
    schedule (corners, rate(t)); None leaves the input at its parameter value.
    Returns a numpy structured array with time, ballast_mass (the command the FMU
    flew from that time on; battery_position too when battery is given) and every
    output, one row per `step`. With summary_every, (that array, the same flight's
    analysis.SUMMARY_OUTPUTS every summary_every seconds: what summaries are made of,
    whatever the step).
    """
    if not (math.isfinite(start_time) and math.isfinite(stop_time) and stop_time > start_time):
        raise UsageError(f"the stop time {stop_time} s must be after the start time {start_time} s")
    if not (math.isfinite(step) and step > 0):
        raise UsageError(f"the communication step must be a positive number of seconds (got {step})")
    fmu = require_fmu(fmu)
    md = glider_model_description(str(fmu), Path(fmu).stat().st_mtime_ns)
    params = check_parameters(dict(params or {}), md)
    starts = {v.name: float(v.start) for v in md.modelVariables if v.causality == "parameter"}
    capacity = params.get("tank_capacity", starts.get("tank_capacity", math.inf))
    ballast = Schedule("ballast_mass", lambda t, outputs: _command(schedule, t, outputs, capacity),
                       getattr(schedule, "rate", None), getattr(schedule, "breakpoints", None))
    commands = dict(commands or {}, **({"battery_position": battery} if battery else {}))
    limits = steering_limits(params, md)
    for name in limits:
        if name in params:
            check_steering(name, params[name], limits, " held over the flight")
    inputs = [ballast] + [Schedule.of(name, command) for name, command in commands.items()]
    points = communication_points(inputs, stop_time, step, start_time, max_steps, also_every=summary_every)
    open_loop = {"ballast_mass": schedule, **commands}
    open_loop = {n: c for n, c in open_loop.items() if getattr(c, "breakpoints", None) is not None}
    if open_loop:  # every command is known now
        for t, at, _ in points:
            if "ballast_mass" in open_loop:
                check_command(float(schedule(at, {})), capacity, f" at {number(at)} s")
            for name in limits.keys() & open_loop.keys():
                check_steering(name, float(open_loop[name](at, {})), limits, f" at {number(at)} s")
    from .analysis import SUMMARY_OUTPUTS
    return fly_fmu(fmu, inputs, points=points, start_values=params, stop_when=stop_when,
                   progress=PROGRESS_MIN_STEPS if progress else None, on_warning=on_warning,
                   also_every=summary_every, also_outputs=SUMMARY_OUTPUTS if summary_every else None)


def _command(schedule, t, outputs, capacity):
    command = float(schedule(t, outputs))
    if not (math.isfinite(command) and 0.0 <= command <= capacity):
        raise FlightError(f"the schedule commanded {number(command)} kg at {number(t)} s, outside [0, tank_capacity = "
                          f"{number(capacity)} kg]: the tank cannot hold it")
    return command
