"""Model exchange as the common masters fly it (issue 19). fmpy (and fmusim) set the inputs only at
output points and run CVODE in its normal mode, which steps past them: before the FMU asked for event
mode when an input had jumped since the derivatives were last evaluated, the input file below flew up
to 4.8 m off the co-simulation and CVODE stopped at rtol 1e-9 and 1e-10. Now model exchange is held to
the co-simulation fed the input the way the master feeds it (each value held over an output
interval), within 10 x rtol x the distance flown (or 1e-6 m), from rtol 1e-4 to 1e-10, in FMI 2.0 and
3.0; and a master that gives the ramp's rate (FMI 3.0's ballast_mass_rate) flies the ramp itself.
docs/model-exchange.md has the measurements (bench/model_exchange.py)."""

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import REPO

FMUS = {"fmi2": REPO / "build" / "Glider.fmu", "fmi3": REPO / "build" / "fmi3" / "Glider.fmu"}
# The input file of the issue: a 30 s ramp that the 0.05 kg/s pump cannot follow, outputs every 1 s.
RAMP = np.array([(0, 2.2), (150, 2.2), (180, 0.56), (1000, 0.56)], dtype=[("time", float), ("ballast_mass", float)])
STOP = 1000.0


def on_output_points(result):
    """The rows of the 1 s output points (fmpy also records both sides of an event)."""
    t = result["time"]
    last = {round(float(v), 9): i for i, v in enumerate(t) if abs(v - round(v)) < 1e-9}
    rows = [last[k] for k in sorted(last)]
    return result[rows]


def error_and_target(run, reference, rtol):
    assert len(run) == len(reference) == STOP + 1 and np.array_equal(run["time"], reference["time"])
    error = np.max(np.hypot(run["x"] - reference["x"], run["z"] - reference["z"]))
    distance = np.sum(np.hypot(np.diff(reference["x"]), np.diff(reference["z"])))
    return error, max(10 * rtol * distance, 1e-6)


@pytest.fixture(scope="module")
def held_reference(fmu):
    """Co-simulation at the output points, each input value held over its step (no rate), to 1e-12."""
    return {version: simulate_fmu(str(path), fmi_type="CoSimulation", stop_time=STOP, output_interval=1, input=RAMP,
                                  start_values={"tolerance": 1e-12}, output=["x", "z", "tank_mass"])
            for version, path in FMUS.items()}


@pytest.mark.parametrize("version", FMUS)
@pytest.mark.parametrize("rtol", [1e-4, 1e-7, 1e-10])
def test_the_ramp_in_fmpy_cvode_is_within_the_target_of_the_co_simulation(held_reference, version, rtol):
    run = on_output_points(simulate_fmu(str(FMUS[version]), fmi_type="ModelExchange", solver="CVode",
                                        relative_tolerance=rtol, stop_time=STOP, output_interval=1, input=RAMP,
                                        output=["x", "z", "tank_mass"]))
    reference = held_reference[version]
    error, target = error_and_target(run, reference, rtol)
    assert error <= target, (error, target)
    # the tank empties from the first point where the command fell (151 s), as in co-simulation
    first = lambda r: r["time"][np.argmax(r["tank_mass"] < 2.2 - 1e-9)]  # noqa: E731
    assert first(run) == first(reference) == 152.0


def test_a_master_that_gives_the_ramp_as_a_rate_flies_the_ramp_itself(fmu):
    """FMI 3.0: the input file's ballast_mass_rate column (the slope of each piece) makes fmpy set the rate
    with the value at every output point; the FMU ramps between them, and since each new value and rate
    continue the ramp, no event is asked for inside a piece. The reference is the co-simulation given
    the same rate, which flies the piecewise-linear command exactly."""
    rows = []
    for (t0, u0), (t1, u1) in zip(RAMP[:-1], RAMP[1:]):
        slope = (u1 - u0) / (t1 - t0)
        rows += [(t0, u0, slope), (t1, u1, slope)]
    ramp = np.array(rows, dtype=[("time", float), ("ballast_mass", float), ("ballast_mass_rate", float)])
    path, rtol = str(FMUS["fmi3"]), 1e-8
    reference = simulate_fmu(path, fmi_type="CoSimulation", stop_time=STOP, output_interval=1, input=ramp,
                             start_values={"tolerance": 1e-12}, output=["x", "z"])
    run = on_output_points(simulate_fmu(path, fmi_type="ModelExchange", relative_tolerance=rtol, stop_time=STOP,
                                        output_interval=1, input=ramp, output=["x", "z"]))
    error, target = error_and_target(run, reference, rtol)
    assert error <= target, (error, target)
    held = simulate_fmu(path, fmi_type="CoSimulation", stop_time=STOP, output_interval=1, input=RAMP,
                        start_values={"tolerance": 1e-12}, output=["x", "z"])
    assert error_and_target(held, reference, rtol)[0] > 0.1  # holding the ramp's values is another flight


@pytest.mark.parametrize("version", ["2.0", "3.0"])
@pytest.mark.parametrize("rtol", [1e-4, 1e-7, 1e-10])
def test_the_manoeuvre_out_of_the_plane_in_fmpy_cvode_is_within_the_target(fmu, version, rtol):
    """bench/model_exchange.py's manoeuvre (the paper's saw-tooth with the rudder at +-10 deg, the battery rolled
    +-0.2 rad and a 0.2 m/s cross current: it turns, rolls and drifts) in fmpy's CVODE against the co-simulation
    held as the master holds the inputs, x, y and z, within the same target as the ramp (at rtol 1e-8 it is
    not: docs/model-exchange.md)."""
    import sys
    sys.path.insert(0, str(REPO / "bench"))
    import model_exchange as bench
    reference = bench.held_reference(version, "manoeuvre")
    run = bench.fmpy_flight(version, "manoeuvre", "ModelExchange", solver="CVode", relative_tolerance=rtol,
                            record_events=False)
    assert np.ptp(reference[2]) > 300.0  # carried and turned across its start heading
    error, target = bench.error(run, reference), max(10 * rtol * bench.distance(reference), 1e-6)
    assert error <= target, (error, target)
