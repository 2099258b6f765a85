"""Flying the glider FMU with all its inputs (FMI 2.0 co-simulation through fmpy), for the 3-D tests."""

import math

import numpy as np
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave

from harness import parameter_defaults
from harness.engine import fmi2_callbacks as _callbacks, unzipped

P = parameter_defaults()
NEUTRAL = P["rho"] * P["v"] - P["m_h"]  # water mass at which weight equals buoyancy
NO_HYDRODYNAMICS = dict(K_D0=0.0, K_D=0.0, K_alpha=0.0, K_M=0.0, K_Q=0.0, K_beta=0.0, K_MR=0.0, K_P=0.0, K_MY=0.0,
                        K_R=0.0, K_delta=0.0, K_MY_delta=0.0, K_MR_delta=0.0)
STATES = ("x", "z", "theta", "U", "W", "Q", "tank_mass", "battery_offset", "y", "roll", "yaw", "V", "P", "R",
          "battery_roll_angle")


def ramp(value, rate=0.0, start=0.0):
    """An input that is value + rate (t - start) from start on (and value before)."""
    return lambda t: (value + rate * max(t - start, 0.0), rate if t >= start else 0.0)


def flight(fmu, stop, step, params=None, inputs=None, names=STATES, points=None, messages=None):
    """Fly from 0 to stop with communication points every `step` (or at `points`), recording `names` at
    each. inputs: {name: number, or t -> (value, rate)}, set with its rate (fmi2SetRealInputDerivatives)
    at every point. Returns a structured array with time and names; the FMU's log goes to messages."""
    folder = unzipped(fmu)
    md = read_model_description(str(folder) + "/modelDescription.xml")
    vr = {v.name: v.valueReference for v in md.modelVariables}
    log = messages if messages is not None else []
    slave = FMU2Slave(guid=md.guid, unzipDirectory=str(folder), modelIdentifier="Glider", instanceName="3d")
    slave.instantiate(loggingOn=False, callbacks=_callbacks(log))
    slave.setDebugLogging(True, ["logStatusWarning", "logStatusDiscard"])
    functions = {n: (f if callable(f) else (lambda t, f=f: (f, 0.0))) for n, f in (inputs or {}).items()}
    times = np.asarray(points if points is not None else np.arange(0.0, stop + 0.5 * step, step), dtype=float)
    rows = np.zeros(len(times), dtype=[("time", float)] + [(n, float) for n in names])
    out = [vr[n] for n in names]
    try:
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        if params:
            slave.setReal([vr[n] for n in params], [float(v) for v in params.values()])
        for n, f in functions.items():
            slave.setReal([vr[n]], [f(0.0)[0]])
        slave.exitInitializationMode()
        for k, t in enumerate(times):
            rows[k] = (t, *slave.getReal(out))
            if k == len(times) - 1:
                break
            for n, f in functions.items():
                value, rate = f(t)
                slave.setReal([vr[n]], [value])
                slave.setRealInputDerivatives([vr[n]], [1], [rate])
            slave.doStep(currentCommunicationPoint=t, communicationStepSize=times[k + 1] - t)
        slave.terminate()
    finally:
        slave.freeInstance()
    return rows


def wrapped(angle):
    return math.remainder(angle, 2 * math.pi)


def model_exchange_at(fmu, start, name="me"):
    """The FMI 2.0 Glider in continuous-time mode with these start values set in initialization, with its
    description (as fmpy reads the variable list) and the value references by name."""
    from fmpy.fmi2 import FMU2Model
    from conftest import REPO
    from test_dependencies import declared
    _, _, md = declared(REPO / "modelDescription.xml")
    vr = {v.name: v.valueReference for v in md.modelVariables}
    model = FMU2Model(guid=md.guid, unzipDirectory=str(unzipped(fmu)), modelIdentifier="Glider", instanceName=name)
    model.instantiate()
    model.setupExperiment(startTime=0.0)
    model.enterInitializationMode()
    model.setReal([vr[n] for n in start], list(start.values()))
    model.exitInitializationMode()
    model.enterContinuousTimeMode()
    return model, md, vr
