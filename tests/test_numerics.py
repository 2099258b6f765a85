"""The trajectory is the model's, not the integrator's or the master's."""

from pathlib import Path

import numpy as np
import pytest

from harness import fly, parameter_defaults


def staircase(t, outputs):
    """Ballast steps at multiples of 100 s, so that every communication grid below samples it alike."""
    return 2.2 if (t // 100) % 4 < 2 else 0.56


def position_error(run, reference, every=1):
    return max(np.max(np.abs(run["x"][::every] - reference["x"])), np.max(np.abs(run["z"][::every] - reference["z"])))


def test_error_converges_as_the_tolerance_shrinks(fmu):
    reference = fly(staircase, 1000, 100.0, dict(tolerance=1e-13), fmu)

    def error(tol):
        return position_error(fly(staircase, 1000, 100.0, dict(tolerance=tol), fmu), reference)

    # Halving the tolerance ten times, 1e-6 down to about 1e-9, gains two orders of magnitude.
    halvings = [error(1e-6 * 0.5 ** k) for k in range(11)]
    assert halvings[-1] < halvings[0] / 100, halvings
    # By decades the error falls every time, as tol^p with p near the 5/6 that error-per-step
    # control of a 5th-order method gives, and stays within a fixed multiple of the tolerance.
    decades = 10.0 ** -np.arange(5, 12)
    errors = np.array([error(tol) for tol in decades])
    assert np.all(np.diff(errors) < 0), errors
    slope = np.polyfit(np.log(decades), np.log(errors), 1)[0]
    assert 0.6 < slope < 1.2, (slope, errors)
    assert np.all(errors < 1000 * decades), errors / decades  # metres over 1000 s of flight


DEFAULT_TOLERANCE = parameter_defaults()["tolerance"]


@pytest.mark.parametrize("tolerance", [DEFAULT_TOLERANCE, 1e-8])
def test_communication_steps_from_10_ms_to_100_s_agree(fmu, tolerance):
    """Within the tolerance: positions to tolerance x distance flown, angles and speed to 10 x tolerance."""
    runs = {h: fly(staircase, 1000, h, dict(tolerance=tolerance), fmu) for h in (0.01, 1.0, 100.0)}
    coarse = runs[100.0]
    distance = np.max(np.abs(coarse["x"]))
    for h, run in runs.items():
        every = int(round(100.0 / h))
        assert position_error(run, coarse, every) < tolerance * distance, h
        for name in ("theta", "speed", "tank_mass"):
            assert np.max(np.abs(run[name][::every] - coarse[name])) < 10 * tolerance, (h, name)


def test_a_single_long_communication_step_works(fmu):
    one_step = fly(lambda t, o: 2.2, 1000, 1000.0, fmu=fmu)
    fine = fly(lambda t, o: 2.2, 1000, 1.0, fmu=fmu)
    assert abs(one_step["x"][-1] - fine["x"][-1]) < 2e-5
    assert abs(one_step["z"][-1] - fine["z"][-1]) < 2e-5


@pytest.mark.parametrize("tolerance", [DEFAULT_TOLERANCE, 1e-8])
def test_ramps_passed_as_input_derivatives_make_the_paper_flight_independent_of_the_step(fmu, tolerance):
    from harness.schedules import PaperSchedule
    runs = {h: fly(PaperSchedule(), 2000, h, dict(tolerance=tolerance), fmu) for h in (0.1, 1.0, 10.0)}
    distance = np.max(np.abs(runs[10.0]["x"]))
    for h in (0.1, 1.0):
        every = int(round(10.0 / h))
        assert position_error(runs[h], runs[10.0], every) < tolerance * distance, h
    # while the same schedule as a staircase of 10 s steps is a different flight
    staircase = PaperSchedule()
    held = fly(lambda t, outputs: staircase(t), 2000, 10.0, dict(tolerance=tolerance), fmu)
    assert position_error(held, runs[10.0]) > 0.1


def test_the_saturating_trapezoid_is_as_exact_as_the_tolerance(fmu):
    """30 s ramps of 1.64 kg that the 0.05 kg/s pump cannot follow: the tank's flow has a kink where
    it saturates and where it leaves saturation, and the ramp's corners are corners of the input.
    With the kinks located the position error is proportional to the tolerance (it fell only like
    tol^0.4 while steps straddled them), against a reference integrated piecewise between the kinks."""
    import sys
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "bench"))
    import scipy_baseline
    from harness.schedules import PaperSchedule

    trapezoid = PaperSchedule(dive_hold=150, climb_hold=150, ramp=30)
    _, reference = scipy_baseline.fly_kinks_located(trapezoid, 1000, trapezoid_corners(trapezoid, 1000))
    tolerances = 10.0 ** -np.arange(5, 10)
    errors = []
    for tol in tolerances:
        run = fly(trapezoid, 1000, 1.0, dict(tolerance=tol), fmu)
        errors.append(max(np.max(np.abs(run["x"] - reference[:, 0])), np.max(np.abs(run["z"] - reference[:, 1]))))
    errors = np.array(errors)
    slope = np.polyfit(np.log(tolerances), np.log(errors), 1)[0]
    ratios = errors / tolerances  # metres over 1000 s of flight, per unit of tolerance
    assert 0.85 < slope < 1.3, (slope, errors)
    assert np.all(ratios < 1) and ratios.max() / ratios.min() < 15, ratios
    default = fly(trapezoid, 1000, 1.0, fmu=fmu)
    assert max(np.max(np.abs(default["x"] - reference[:, 0])), np.max(np.abs(default["z"] - reference[:, 1]))) <= 1e-6


def trapezoid_corners(schedule, stop_time):
    """The times where the schedule's slope jumps."""
    return [t for t, _ in schedule.corners(stop_time)]


def test_the_integrator_lands_on_every_kink_of_two_rate_limits(tmp_path):
    """tests/c/ode_kinks.c: two lags behind ramps too steep for their rate limits (four switching
    functions, as the pump's and a second limit of the same kind give) against the exact solution.
    With the kinks located the error follows the tolerance; stepping across them it does not."""
    import subprocess
    repo = Path(__file__).resolve().parent.parent
    exe = tmp_path / "ode_kinks"
    subprocess.run(["cc", "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-DODE_N_SWITCHES=4", "-DODE_SUB_SWITCHES=2",
                    "-I", str(repo / "fmu_src/glider"), str(repo / "tests/c/ode_kinks.c"), str(repo / "fmu_src/glider/ode.c"),
                    "-o", str(exe), "-lm"], check=True)

    def run(tol, *mode):
        error, kinks, evaluations = subprocess.run([str(exe), repr(tol), *mode], capture_output=True, text=True,
                                                   check=True).stdout.split()
        return float(error), int(kinks)

    for tol in (1e-6, 1e-8, 1e-10):
        error, kinks = run(tol)
        assert kinks == 4 and error < 10 * tol, (tol, error, kinks)
        plain, _ = run(tol, "plain")
        assert plain > 20 * error, (tol, plain, error)


def test_a_turns_track_is_integrated_by_quadrature_in_long_steps(tmp_path):
    """tests/c/ode_quadrature.c: a heading turned at a held rate (two arcs, a corner between them), the
    track x' = V cos(psi), y' = V sin(psi) beside a stiff decay that hands the flight to the Rosenbrock
    method, against the exact arcs. The heading and the track are quadrature unknowns (no other rate
    depends on them): Lobatto's rule over each Rosenbrock step, held to the absolute tolerance, keeps
    the track within a hundredth of the tolerance in metres, in steps of seconds. ode.c before the
    quadrature measured 2.8e-7 m at 1e-6 (the track's relative scale, 1e-6 of its size) in 1675 steps;
    with it 3.2e-10 m in 204."""
    import subprocess
    repo = Path(__file__).resolve().parent.parent
    exe = tmp_path / "ode_quadrature"
    subprocess.run(["cc", "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-I", str(repo / "fmu_src/glider"),
                    str(repo / "tests/c/ode_quadrature.c"), str(repo / "fmu_src/glider/ode.c"), "-o", str(exe), "-lm"],
                   check=True)
    for tol, most_steps in ((1e-5, 300), (1e-6, 400), (1e-7, 600), (1e-8, 800)):
        out = subprocess.run([str(exe), repr(tol)], capture_output=True, text=True, check=True).stdout.split()
        position, heading, steps, rosenbrock = float(out[0]), float(out[1]), int(out[2]), int(out[3])
        assert position < 0.01 * tol and heading < 1e-12, (tol, out)
        assert steps < most_steps and rosenbrock > steps / 2, (tol, out)


def test_a_call_confined_to_the_subspace_takes_the_full_calls_steps_to_the_bit(tmp_path):
    """tests/c/ode_kinks.c subspace: the components from ODE_SUB_DIM on at 0 (their derivatives exact
    zeros), the second lag at rest (its switching functions keep their signs), the rest decaying
    stiffly so that the Rosenbrock method and its Jacobians fly too: calls confined to the subspace
    (ode_integrate's `reduced`, as the glider's vertical plane) give the full calls' flight to the bit
    at every call's end, in the same steps, with fewer evaluations (Jacobians of the subspace's
    columns), and the flight is the exact solution's to the tolerance."""
    import subprocess
    repo = Path(__file__).resolve().parent.parent
    exe = tmp_path / "ode_kinks"
    subprocess.run(["cc", "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-DODE_N_SWITCHES=4", "-DODE_SUB_SWITCHES=2",
                    "-I", str(repo / "fmu_src/glider"), str(repo / "tests/c/ode_kinks.c"), str(repo / "fmu_src/glider/ode.c"),
                    "-o", str(exe), "-lm"], check=True)
    for tol in (1e-6, 1e-8, 1e-10):
        out = subprocess.run([str(exe), repr(tol), "subspace"], capture_output=True, text=True, check=True).stdout.split()
        error, same, steps, steps_reduced, evaluations, evaluations_reduced = float(out[0]), *map(int, out[1:])
        assert same == 1 and steps == steps_reduced, (tol, out)
        assert evaluations_reduced < evaluations, (tol, out)
        assert error < 10 * tol, (tol, out)


@pytest.mark.parametrize("version", [2, 3])
def test_a_rollback_in_a_turn_continues_the_flight_to_the_bit(fmu, version):
    """Out of the plane the integrator keeps more between calls (a Rosenbrock step that ran past the
    communication point, the track's quadrature polynomial, the damping count): an FMU state taken in a turn,
    set again, or serialized into another instance, must continue exactly as the uninterrupted flight."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    from fmpy.fmi3 import FMU3Slave
    from harness.fmu import BUILDS
    path = str(BUILDS[version])
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outputs = [v.valueReference for v in md.modelVariables if v.causality == "output"]
    folder = extract(path)

    def started(name):
        slave = (FMU2Slave if version == 2 else FMU3Slave)(guid=md.guid, unzipDirectory=folder,
                                                            modelIdentifier="Glider", instanceName=name)
        slave.instantiate()
        if version == 2:
            slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        commands = [vr["rudder_angle"], vr["battery_roll"], vr["current_east"]]
        (slave.setReal if version == 2 else slave.setFloat64)(commands, [0.17, 0.2, 0.2])
        return slave

    def flown(slave, start, stop):
        get = slave.getReal if version == 2 else slave.getFloat64
        rows = []
        for t in np.arange(start, stop, 1.0):
            slave.doStep(float(t), 1.0)
            rows.append(get(outputs))
        return np.array(rows)

    get_state = "getFMUstate" if version == 2 else "getFMUState"
    set_state = "setFMUstate" if version == 2 else "setFMUState"
    serialize = "serializeFMUstate" if version == 2 else "serializeFMUState"
    deserialize = "deSerializeFMUstate" if version == 2 else "deserializeFMUState"
    whole, first, other = started("whole"), started("first"), started("other")
    try:
        reference = flown(whole, 0, 300)
        heading = [k for k, r in enumerate(outputs) if r == vr["heading"]][0]
        assert abs(reference[-1, heading] - reference[0, heading]) > 2.0  # it turned by more than 100 degrees
        flown(first, 0, 150)
        saved = getattr(first, get_state)()
        np.testing.assert_array_equal(flown(first, 150, 300), reference[150:])
        getattr(first, set_state)(saved)
        np.testing.assert_array_equal(flown(first, 150, 300), reference[150:])
        getattr(other, set_state)(getattr(other, deserialize)(getattr(first, serialize)(saved)))
        np.testing.assert_array_equal(flown(other, 150, 300), reference[150:])
    finally:
        for slave in (whole, first, other):
            slave.terminate()
            slave.freeInstance()
