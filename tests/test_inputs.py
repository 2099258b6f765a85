"""The FMU's second and third inputs through FMI itself: ramps as input derivatives, refused values."""

import numpy as np
import pytest
from fmpy import extract
from fmpy.fmi2 import FMU2Slave

from harness import model_description


@pytest.fixture
def slave(fmu, tmp_path):
    folder = extract(str(fmu), str(tmp_path / "fmu"))
    md = model_description(str(tmp_path / "fmu" / "modelDescription.xml"))
    s = FMU2Slave(guid=md.guid, unzipDirectory=folder, modelIdentifier="Glider", instanceName="inputs")
    s.instantiate()
    s.vrs = {v.name: v.valueReference for v in md.modelVariables}
    yield s
    s.freeInstance()


def start(s, params):
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setReal([s.vrs[n] for n in params], list(params.values()))
    s.exitInitializationMode()


def outputs(s, names):
    return np.array(s.getReal([s.vrs[n] for n in names]))


@pytest.mark.parametrize("name, slope", [("battery_position", 2e-4), ("density_offset", 0.02)])
def test_a_ramp_given_as_input_derivative_is_the_same_in_one_step_as_in_many(slave, name, slope):
    params = dict(battery_mass=9.0, battery_speed=0.01, tolerance=1e-10)
    names = ["z", "theta", "speed", "battery_offset"]
    s = slave
    start(s, params)
    s.setRealInputDerivatives([s.vrs[name]], [1], [slope])
    s.doStep(0.0, 100.0)
    one = outputs(s, names)
    s.reset()
    start(s, params)
    for i in range(100):  # the value at each point and the slope on: the same ramp
        s.setReal([s.vrs[name]], [slope * i])
        s.setRealInputDerivatives([s.vrs[name]], [1], [slope])
        s.doStep(float(i), 1.0)
    many = outputs(s, names)
    np.testing.assert_allclose(one, many, rtol=0, atol=1e-7)
    s.reset()
    start(s, params)
    s.doStep(0.0, 100.0)  # no ramp: a different flight
    assert np.max(np.abs(outputs(s, names) - one)) > 1e-3


def test_bad_values_of_the_new_inputs_are_refused_and_change_nothing(slave):
    s = slave
    start(s, {})
    with pytest.raises(Exception):
        s.setReal([s.vrs["density_offset"]], [-2000.0])  # the water's density would not be positive
    with pytest.raises(Exception):
        s.setReal([s.vrs["battery_position"]], [float("nan")])
    with pytest.raises(Exception):
        s.setRealInputDerivatives([s.vrs["density_offset"]], [1], [float("inf")])
    with pytest.raises(Exception):
        s.setRealInputDerivatives([s.vrs["battery_offset"]], [1], [1.0])  # an output, not an input
    assert list(s.getReal([s.vrs["density_offset"], s.vrs["battery_position"]])) == [0.0, 0.0]
    s.doStep(0.0, 10.0)
    assert np.isfinite(s.getReal([s.vrs["z"]])[0])
