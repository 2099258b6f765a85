"""Fly the glider FMU through fmpy's FMI 2.0 co-simulation interface.

The loop is written out (rather than fmpy.simulate_fmu) because a mission
schedule may be closed-loop: it reads the FMU's outputs at each communication
point and sets the ballast command from them.

The flight does not depend on the communication step: an open-loop schedule
(one with breakpoints()) is flown with extra communication points at its
corners, and over each step the FMU gets the command at the step's start and
the schedule's slope inside the step (fmi2SetRealInputDerivatives), which is
exact for a piecewise-linear schedule.
"""

import atexit
import functools
import math
import shutil
import warnings
from pathlib import Path

import numpy as np
from fmpy import calloc, extract, free
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)

from .errors import FlightError, UsageError
from .fmu import DEFAULT_FMU, glider_model_description, require_fmu
from .validate import check_command, check_parameters, check_work, max_steps

PROGRESS_MIN_STEPS = 100_000  # flights with more communication points than this show a progress bar


class FMUWarning(UserWarning):
    """The FMU answered fmi2Warning; the text is what it logged."""


STATUS_NAMES = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"]


def _callbacks(messages):
    """FMI callbacks that keep the FMU's log messages. Our FMUs pass finished messages with '%'
    escaped as '%%', so no printf formatting is needed (fmpy's native formatting proxy holds one
    logger for the whole process, which a per-flight logger must not replace)."""
    def logger(component, instance_name, status, category, message):
        text = message.decode(errors="replace").replace("%%", "%")
        messages.append(f"[{STATUS_NAMES[status] if 0 <= status < 6 else status}] {text}")
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(logger)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    return callbacks


@functools.lru_cache(maxsize=8)
def _unzipped(fmu_path, mtime):
    folder = extract(fmu_path)
    atexit.register(shutil.rmtree, folder, ignore_errors=True)
    return folder


def unzipped(fmu=DEFAULT_FMU):
    """Extract the FMU once per process and build (cached by modification time)."""
    fmu = require_fmu(fmu)
    if Path(fmu).is_dir():
        return str(fmu)
    return _unzipped(str(fmu), Path(fmu).stat().st_mtime_ns)


def communication_points(schedule, stop_time, step, start_time=0.0, limit=None, others=()):
    """[(time, schedule time, recorded)]: every multiple of `step` (recorded in the results) and every
    corner of an open-loop schedule (schedule.breakpoints, and those of the schedules in `others`,
    such as the battery's) between them. A corner within 1e-9 steps of a
    grid point moves onto it, evaluated at the corner itself (so a step in the schedule is not missed)."""
    n_steps = int(round((stop_time - start_time) / step))
    if n_steps < 1 or not math.isclose(start_time + n_steps * step, stop_time, rel_tol=1e-9, abs_tol=1e-9):
        raise UsageError(f"the stop time {stop_time:g} s is not a whole number of steps of {step:g} s")
    limit = max_steps(limit)
    check_work(n_steps + 1, limit)
    points = [(start_time + i * step, start_time + i * step, True) for i in range(n_steps)]
    points.append((stop_time, stop_time, True))
    sources = [getattr(s, "breakpoints", None) for s in (schedule, *others)]
    sources = [corners for corners in sources if corners is not None]
    if sources:
        extra = []
        found = sorted({c for corners in sources for c in corners(start_time, stop_time, limit=limit - n_steps)})
        for c in found:
            i = int(round((c - start_time) / step))
            if 0 <= i <= n_steps and abs(points[i][0] - c) <= 1e-9 * step:
                points[i] = (points[i][0], c, True)
            elif start_time < c < stop_time:
                extra.append((c, c, False))
        check_work(len(points) + len(extra), limit)
        points = sorted(points + extra)
    return points, n_steps


def fly(schedule, stop_time, step=1.0, params=None, fmu=DEFAULT_FMU, start_time=0.0, stop_when=None,
        progress=False, max_steps=None, on_warning=None, battery=None):
    """Fly from start_time to stop_time and record every `step` seconds.

    schedule(t, outputs) -> ballast command in kg, where outputs is a dict of the
    FMU's outputs at time t. An open-loop schedule may have breakpoints(start, stop,
    limit) (the times where its value or slope changes) and rate(t) (its slope):
    then it is flown exactly, corners as extra communication points, slopes passed
    with fmi2SetRealInputDerivatives (with rate alone, the slope at the middle of each
    step). Without them the command is held over each step.
    stop_when(t, outputs) -> bool ends the flight early (a mission that is done).
    Every command must lie in [0, tank_capacity] (the FMU would clamp it and fly
    something else); parameters must lie within their bounds (harness.validate).
    Warnings the FMU logs go to on_warning(text) (default: warnings.warn, FMUWarning).
    battery(t, outputs) -> battery_position command in m, the second input, flown like the
    schedule (corners, rate(t)); None leaves the input at its parameter value.
    Returns a numpy structured array with time, ballast_mass (the command the FMU
    flew from that time on; battery_position too when battery is given) and every
    output, one row per `step`.
    """
    if not (math.isfinite(start_time) and math.isfinite(stop_time) and stop_time > start_time):
        raise UsageError(f"the stop time {stop_time} s must be after the start time {start_time} s")
    if not (math.isfinite(step) and step > 0):
        raise UsageError(f"the communication step must be a positive number of seconds (got {step})")
    fmu = require_fmu(fmu)
    md = glider_model_description(str(fmu), Path(fmu).stat().st_mtime_ns)
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    out_vrs = [vrs[n] for n in outputs]
    params = check_parameters(dict(params or {}), md)
    starts = {v.name: float(v.start) for v in md.modelVariables if v.causality == "parameter"}
    capacity = params.get("tank_capacity", starts.get("tank_capacity", math.inf))
    points, n_steps = communication_points(schedule, stop_time, step, start_time, max_steps,
                                           (battery,) if battery else ())
    rate = getattr(schedule, "rate", None)
    battery_rate = getattr(battery, "rate", None)
    if getattr(schedule, "breakpoints", None) is not None:  # open loop: every command is known now
        for t, at, _ in points:
            check_command(float(schedule(at, {})), capacity, f" at {at:g} s")
    inputs = [("time", float), ("ballast_mass", float)] + ([("battery_position", float)] if battery else [])
    rows = np.zeros(n_steps + 1, dtype=inputs + [(n, float) for n in outputs])
    messages = []
    slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipped(fmu),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="glider")
    bar = None
    if progress and len(points) > PROGRESS_MIN_STEPS:
        from tqdm import tqdm
        bar = tqdm(total=stop_time - start_time, desc="flight", unit="s", unit_scale=True)
    recorded = 0
    try:
        slave.instantiate(loggingOn=False, callbacks=_callbacks(messages))
        slave.setDebugLogging(True, ["logStatusWarning", "logStatusDiscard"])  # errors are always logged
        slave.setupExperiment(startTime=start_time, stopTime=stop_time)
        slave.enterInitializationMode()
        if params:
            slave.setReal([vrs[n] for n in params], [float(v) for v in params.values()])
        current = dict(zip(outputs, slave.getReal(out_vrs)))
        command = _command(schedule, start_time, current, capacity)
        slave.setReal([vrs["ballast_mass"]], [command])
        if battery:
            slave.setReal([vrs["battery_position"]], [float(battery(start_time, current))])
        slave.exitInitializationMode()
        for k, (t, at, record) in enumerate(points):
            current = dict(zip(outputs, slave.getReal(out_vrs)))
            command = _command(schedule, at, current, capacity)  # from t to the next point
            held = [float(battery(at, current))] if battery else []
            if record:
                rows[recorded] = (t, command, *held, *current.values())
                recorded += 1
                if k == len(points) - 1 or (stop_when is not None and stop_when(t, current)):
                    break
            h = points[k + 1][0] - t
            slave.setReal([vrs["ballast_mass"]], [command])
            if rate is not None:
                slave.setRealInputDerivatives([vrs["ballast_mass"]], [1], [float(rate(at + 0.5 * h))])
            if battery:
                slave.setReal([vrs["battery_position"]], held)
                if battery_rate is not None:
                    slave.setRealInputDerivatives([vrs["battery_position"]], [1], [float(battery_rate(at + 0.5 * h))])
            slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            if bar is not None:
                bar.update(h)
        slave.terminate()
    except FlightError:
        raise
    except Exception as error:  # fmpy raises plain Exceptions for fmi2Error
        said = "; ".join(messages[-3:])
        raise FlightError(f"the FMU stopped the flight: {error}" + (f" {said}" if said else "")) from None
    finally:
        if bar is not None:
            bar.close()
        slave.freeInstance()
        for text in messages:
            if text.startswith("[WARNING]"):
                if on_warning is None:
                    warnings.warn(text, FMUWarning, stacklevel=2)
                else:
                    on_warning(text)
    return rows[:recorded]


def _command(schedule, t, outputs, capacity):
    command = float(schedule(t, outputs))
    if not (math.isfinite(command) and 0.0 <= command <= capacity):
        raise FlightError(f"the schedule commanded {command:g} kg at {t:g} s, outside [0, tank_capacity = "
                          f"{capacity:g} kg]: the tank cannot hold it")
    return command
