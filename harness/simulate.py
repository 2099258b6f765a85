"""Fly the glider FMU through fmpy's FMI 2.0 co-simulation interface.

The loop is written out (rather than fmpy.simulate_fmu) because a mission
schedule may be closed-loop: it reads the FMU's outputs at each communication
point and sets the ballast command from them.
"""

import atexit
import functools
import math
import shutil
from pathlib import Path

import numpy as np
from fmpy import calloc, extract, free
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)

from .fmu import DEFAULT_FMU, model_description, require_fmu


class FlightError(RuntimeError):
    """The FMU refused a value or a step; the message includes what the FMU logged."""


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


def fly(schedule, stop_time, step=1.0, params=None, fmu=DEFAULT_FMU, start_time=0.0, stop_when=None,
        battery=None):
    """Fly from start_time to stop_time with communication step `step`.

    schedule(t, outputs) -> ballast command in kg, where outputs is a dict of the
    FMU's outputs at time t (the initial command is schedule(start_time, initial
    outputs)). If the schedule has a rate(t) method, its slope is passed with
    fmi2SetRealInputDerivatives, so that the FMU follows ramps exactly instead of
    a staircase of communication steps.
    stop_when(t, outputs) -> bool ends the flight early (a mission that is done).
    battery(t, outputs) -> battery_position command in m, the second input, flown like the
    schedule (with its rate(t) if it has one); None leaves the input at its parameter value.
    Returns a numpy structured array with time, ballast_mass (and battery_position when
    battery is given) and every output.
    """
    if not (stop_time > start_time):
        raise ValueError(f"stop time {stop_time} must be after the start time {start_time}")
    if not (step > 0 and math.isfinite(step)):
        raise ValueError(f"the communication step must be positive (got {step})")
    md = model_description(Path(unzipped(fmu)) / "modelDescription.xml")
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    out_vrs = [vrs[n] for n in outputs]
    params = dict(params or {})
    unknown = sorted(set(params) - set(vrs))
    if unknown:
        raise ValueError(f"unknown parameter(s): {', '.join(unknown)}")

    n_steps = int(round((stop_time - start_time) / step))
    if not math.isclose(start_time + n_steps * step, stop_time, rel_tol=1e-9, abs_tol=1e-9):
        raise ValueError(f"the stop time {stop_time} is not a whole number of steps of {step} s")
    slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipped(fmu),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="glider")
    rate = getattr(schedule, "rate", None)
    battery_rate = getattr(battery, "rate", None)
    inputs = [("time", float), ("ballast_mass", float)] + ([("battery_position", float)] if battery else [])
    rows = np.zeros(n_steps + 1, dtype=inputs + [(n, float) for n in outputs])
    messages = []
    callbacks = _callbacks(messages)
    try:
        slave.instantiate(loggingOn=False, callbacks=callbacks)
        slave.setDebugLogging(True, ["logStatusWarning", "logStatusDiscard"])  # errors are always logged
        slave.setupExperiment(startTime=start_time, stopTime=stop_time)
        slave.enterInitializationMode()
        if params:
            slave.setReal([vrs[n] for n in params], [float(v) for v in params.values()])
        current = dict(zip(outputs, slave.getReal(out_vrs)))
        command = float(schedule(start_time, current))
        slave.setReal([vrs["ballast_mass"]], [command])
        if battery:
            slave.setReal([vrs["battery_position"]], [float(battery(start_time, current))])
        slave.exitInitializationMode()
        for i in range(n_steps + 1):
            t = start_time + i * step
            current = dict(zip(outputs, slave.getReal(out_vrs)))
            command = float(schedule(t, current))  # held from t to t + step
            held = [float(battery(t, current))] if battery else []
            rows[i] = (t, command, *held, *current.values())
            if i == n_steps or (stop_when is not None and stop_when(t, current)):
                rows = rows[:i + 1]
                break
            slave.setReal([vrs["ballast_mass"]], [command])
            if rate is not None:
                slave.setRealInputDerivatives([vrs["ballast_mass"]], [1], [float(rate(t))])
            if battery:
                slave.setReal([vrs["battery_position"]], held)
                if battery_rate is not None:
                    slave.setRealInputDerivatives([vrs["battery_position"]], [1], [float(battery_rate(t))])
            slave.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        slave.terminate()
    except Exception as error:  # fmpy raises plain Exceptions for fmi2Error
        said = "; ".join(messages[-3:])
        raise FlightError(f"the FMU stopped the flight: {error}" + (f" {said}" if said else "")) from error
    finally:
        slave.freeInstance()
    return rows
