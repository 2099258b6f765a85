"""The depth mission as a system of FMUs: systems/mission.ssp (SSP 1.0) holds the glider and the
BallastController, depth wired to the controller and its command to the glider's ballast input.
Two engines fly it: fmpy's SSP support and the Ecos engine (ecospy). Both return the same columns,
sampled at the end of every communication step, with the start as the first row."""

import numpy as np

from .fmu import REPO

MISSION_SSP = REPO / "systems" / "mission.ssp"
PARAMETER_SET = "mission"
COLUMNS = {"x": "glider.x", "z": "glider.z", "theta": "glider.theta", "tank_mass": "glider.tank_mass",
           "ballast_command": "controller.ballast_command"}


def _table(times, values):
    dtype = [("time", float)] + [(name, float) for name in COLUMNS]
    return np.array([(t, *row) for t, row in zip(times, values)], dtype=dtype)


def ssd_parameter_set(ssp=MISSION_SSP):
    """The component parameter bindings of the SSD as one fmpy ParameterSet with full names
    (fmpy's simulate_ssp applies only a parameter set it is given)."""
    from fmpy.ssp.ssd import Parameter, ParameterSet, read_ssd
    ssd = read_ssd(str(ssp))
    merged = ParameterSet(name=PARAMETER_SET)
    for element in ssd.system.elements:
        for binding in element.parameterBindings:
            for parameter_set in binding.parameterValues:
                for p in parameter_set.parameters:
                    merged.parameters.append(Parameter(name=f"{element.name}.{p.name}", type=p.type, value=p.value))
    return merged


def fly_fmpy(stop_time, step=1.0, ssp=MISSION_SSP):
    from fmpy.ssp.simulation import simulate_ssp
    rows = simulate_ssp(str(ssp), stop_time=stop_time, step_size=step, parameter_set=ssd_parameter_set(ssp))
    # fmpy labels each row with the start of the step it has just taken
    initial = _initial_state()
    times = np.concatenate([[0.0], rows["time"] + step])
    values = [initial] + [[row[c] for c in COLUMNS.values()] for row in rows]
    return _table(times, values)


def fly_ecos(stop_time, step=1.0, ssp=MISSION_SSP):
    from ecospy import EcosSimulation
    names = [column.replace(".", "::") for column in COLUMNS.values()]
    times, values = [], []
    with EcosSimulation(ssp_path=str(ssp), step_size=step) as sim:
        sim.init(parameter_set=PARAMETER_SET)
        for _ in range(int(round(stop_time / step)) + 1):
            times.append(sim.get_time())
            values.append([sim.get_real(name) for name in names])
            if len(times) > stop_time / step:
                break
            sim.step()
        sim.terminate()
    return _table(times, values)


def _initial_state():
    from .fmu import parameter_defaults
    p = parameter_defaults()
    return [p["x0"], p["z0"], p["theta0"], 2.2, 2.2]

