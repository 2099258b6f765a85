"""What a master's choices do to the flight: its tolerance never loosens the FMU's, and in model
exchange an explicit solver needs the step the README gives (the glider is stiff)."""

from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi2 import FMU2Slave

from harness import parameter_defaults
from harness.fmu import model_description
from harness.engine import fmi2_callbacks as _callbacks, unzipped


def cs_flight(fmu, master_tolerance=None, params=None):
    """300 s at constant ballast through fmpy's co-simulation API, as a master sets it up."""
    md = model_description(Path(unzipped(fmu)) / "modelDescription.xml")
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    messages = []
    slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipped(fmu), modelIdentifier="Glider", instanceName="master")
    slave.instantiate(loggingOn=False, callbacks=_callbacks(messages))
    slave.setupExperiment(tolerance=master_tolerance, startTime=0.0)
    slave.enterInitializationMode()
    for name, value in (params or {}).items():
        slave.setReal([vrs[name]], [value])
    slave.exitInitializationMode()
    x = []
    for i in range(300):
        slave.doStep(currentCommunicationPoint=float(i), communicationStepSize=1.0)
        x.append(slave.getReal([vrs["x"], vrs["z"], vrs["theta"]]))
    evaluations = slave.getReal([vrs["rhs_evaluations"]])[0]
    slave.terminate()
    slave.freeInstance()
    return np.array(x), evaluations, messages


def test_a_looser_master_tolerance_is_ignored_with_one_warning_naming_both(fmu):
    own, own_evaluations, quiet = cs_flight(fmu)
    assert not quiet
    for master in (0.1, 1e-4):  # INTO-CPS Maestro's and OMSimulator's defaults
        flight, evaluations, messages = cs_flight(fmu, master)
        np.testing.assert_array_equal(flight, own)
        assert evaluations == own_evaluations
        assert len(messages) == 1 and messages[0].startswith("[WARNING]"), messages
        assert f"tolerance {master:g} is looser" in messages[0] and "parameter 1e-06" in messages[0], messages


def test_a_tighter_master_tolerance_is_used(fmu):
    tight, evaluations, messages = cs_flight(fmu, 1e-10)
    same, same_evaluations, _ = cs_flight(fmu, params={"tolerance": 1e-10})
    np.testing.assert_array_equal(tight, same)
    own, own_evaluations, _ = cs_flight(fmu)
    assert evaluations == same_evaluations > 1.5 * own_evaluations
    assert np.max(np.abs(tight - own)) > 0  # a different (finer) flight
    assert not messages


def euler(fmu, step):
    return simulate_fmu(str(fmu), fmi_type="ModelExchange", solver="Euler", step_size=step, output_interval=step,
                        stop_time=300, start_values={"ballast_mass": 2.2})


def test_forward_euler_diverges_at_1_s_and_the_fmu_says_so(fmu):
    """The glider is stiff (about -6.8 +- 1.6i per second on a steady dive, -11.5 +- 2.2i at the start)."""
    for step in (1.0, 0.25):
        with pytest.raises(Exception, match="status 3"):
            euler(fmu, step)


def test_forward_euler_at_the_documented_step_converges_to_an_implicit_solver(fmu):
    reference = simulate_fmu(str(fmu), fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-8,
                             stop_time=300, output_interval=1.0, start_values={"ballast_mass": 2.2})

    def error(step):
        every = int(round(1 / step))
        run = euler(fmu, step)[::every]
        return max(np.max(np.abs(run["x"] - reference["x"])), np.max(np.abs(run["z"] - reference["z"])))

    coarse, fine = error(0.1), error(0.05)
    assert coarse < 0.05 and 1.6 < coarse / fine < 2.5, (coarse, fine)  # first order, stable
    assert parameter_defaults()["tolerance"] == 1e-6


def test_forward_euler_out_of_the_plane_needs_a_smaller_step(fmu):
    """Turning, the lateral modes come in: on the default climb their oscillation is -0.78 +- 4.74i per
    second, which forward Euler keeps only below 2 |Re l| / |l|^2 = 0.068 s. A climbing turn at
    0.125 s flies a roll oscillation the glider does not have (measured 0.66 rad peak to peak over
    600 s's last 100 s); at 0.05 s and 0.025 s it converges at first order."""
    start = dict(ballast_mass=0.56, rudder_angle=-0.3)
    run = lambda step: simulate_fmu(str(fmu), fmi_type="ModelExchange", solver="Euler", step_size=step,
                                    output_interval=step, stop_time=400, start_values=start, output=["x", "y", "z", "roll"])
    reference = simulate_fmu(str(fmu), fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-9,
                             stop_time=400, output_interval=1.0, start_values=start, output=["x", "y", "z", "roll"])
    assert np.ptp(reference["roll"][-100:]) < 1e-4
    assert np.ptp(run(0.125)["roll"][-800:]) > 0.1  # the last 100 s

    def error(step):
        r = run(step)[::int(round(1 / step))]
        return max(np.max(np.abs(r[n] - reference[n])) for n in ("x", "y", "z"))

    coarse, fine = error(0.05), error(0.025)
    assert coarse < 0.05 and 1.6 < coarse / fine < 2.5, (coarse, fine)
