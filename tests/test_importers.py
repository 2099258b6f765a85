"""Other importers and interfaces give the same flight: fmpy's CVODE on the Model Exchange
interface, and the Ecos co-simulation engine (ecospy)."""

import numpy as np
from fmpy import simulate_fmu

from harness import fly
from harness.schedules import PaperSchedule

PROBES = ("x", "z", "theta", "speed", "tank_mass")


def paper_staircase(stop_time, step=1.0):
    """The paper schedule as the co-simulation loop gives it to the FMU: held over each step.
    Two rows at one time are an input event for fmpy, so CVODE restarts at every change."""
    schedule = PaperSchedule()
    rows = []
    for k in range(int(stop_time / step)):
        u = schedule(k * step)
        rows += [(k * step, u), ((k + 1) * step, u)]
    return np.array(rows, dtype=[("time", float), ("ballast_mass", float)])


def test_model_exchange_with_cvode_matches_co_simulation_on_the_paper_sawtooth(fmu):
    me = simulate_fmu(str(fmu), fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-10,
                      stop_time=2000, output_interval=1, input=paper_staircase(2000), output=list(PROBES))
    staircase = PaperSchedule()
    cs = fly(lambda t, outputs: staircase(t), 2000, 1.0, dict(tolerance=1e-10), fmu)  # no rate: held values
    # fmpy records both sides of each input event; the co-simulation rows are the left sides
    first = np.array([np.flatnonzero(me["time"] == t)[0] for t in cs["time"]])
    for name in PROBES:
        error = np.max(np.abs(me[name][first] - cs[name]))
        assert error < 1e-6, (name, error)
    assert cs["x"][-1] > 500


def test_ecos_engine_flies_the_fmu_like_fmpy(fmu):
    from ecospy import EcosSimulation, EcosSimulationStructure
    schedule = PaperSchedule()
    recorded = []
    with EcosSimulationStructure() as structure:
        structure.add_model("glider", str(fmu))
        with EcosSimulation(structure=structure, step_size=1.0) as sim:
            sim.init()
            for k in range(1000):
                recorded.append([sim.get_real(f"glider::{name}") for name in PROBES])
                sim.set_real("glider::ballast_mass", schedule(float(k)))
                sim.step()
            recorded.append([sim.get_real(f"glider::{name}") for name in PROBES])
            assert sim.get_time() == 1000.0
            sim.terminate()
    ecos = np.array(recorded)
    ours = fly(lambda t, outputs: schedule(t), 1000, 1.0, fmu=fmu)  # held over each step, as set above
    for i, name in enumerate(PROBES):
        np.testing.assert_allclose(ecos[:, i], ours[name], rtol=0, atol=1e-12, err_msg=name)
