"""The benchmark measures the real model: its C driver flies the same mission as fmpy, and its
SciPy baseline is the same equations. (Timing is measured in bench/run.py, never asserted here.)"""

import json
import subprocess
import sys

import numpy as np
import pytest

from conftest import FMI_HEADERS, REPO
from harness import fly
from harness.schedules import PaperSchedule

sys.path.insert(0, str(REPO / "bench"))
import scipy_baseline  # noqa: E402


@pytest.fixture(scope="module")
def c_driver(fmu, tmp_path_factory):
    exe = tmp_path_factory.mktemp("bench") / "c_driver"
    subprocess.run(["cc", "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-D_POSIX_C_SOURCE=200809L",
                    "-I", FMI_HEADERS, "-I", str(REPO / "build/fmu/sources"), str(REPO / "bench/c_driver.c"),
                    "-o", str(exe), "-ldl", "-lm"], check=True)
    return exe


SCHEDULES = {"paper": PaperSchedule(), "trapezoid": PaperSchedule(dive_hold=150, climb_hold=150, ramp=30)}


@pytest.mark.parametrize("step, schedule", [(1.0, "paper"), (10.0, "paper"), (1.0, "trapezoid")])
def test_c_driver_flies_the_same_mission_as_fmpy(c_driver, step, schedule):
    run = subprocess.run([str(c_driver), str(REPO / "build/fmu/binaries/linux64/Glider.so"), "--stop-time", "3600",
                          "--step", str(step), "--repeat", "1", "--schedule", schedule],
                         capture_output=True, text=True, check=True)
    c = json.loads(run.stdout)
    ours = fly(SCHEDULES[schedule], 3600, step)
    for name in ("x", "z", "theta", "speed", "integrator_steps", "rhs_evaluations", "stiff_steps"):
        assert c[name] == ours[name][-1], name  # the same binary, the same calls: bit for bit
    assert c["x"] > 1000 and c["rhs_evaluations"] > 0


def test_scipy_baseline_is_the_same_model(fmu):
    schedule = PaperSchedule()
    ours = fly(schedule, 1200, 1.0, dict(tolerance=1e-11))
    theirs = scipy_baseline.fly(schedule, 1200, method="DOP853", rtol=1e-11, atol=1e-11, output_step=1.0)
    assert theirs.success
    for i, name in enumerate(("x", "z", "theta")):
        np.testing.assert_allclose(theirs.y[i], ours[name], rtol=0, atol=1e-7, err_msg=name)
    # solve_ivp steps across the pump's switching points (the clip's kinks): its tank is off by a few 1e-9 kg
    # there, by how much depending on SciPy's version; the reference that locates them is not
    np.testing.assert_allclose(theirs.y[6], ours["tank_mass"], rtol=0, atol=1e-8)
    _, located = scipy_baseline.fly_kinks_located(schedule, 1200, [t for t, _ in schedule.corners(1200)],
                                                  rtol=1e-11, atol=1e-11)
    for i, name in enumerate(("x", "z", "theta")):
        np.testing.assert_allclose(located[:, i], ours[name], rtol=0, atol=1e-9, err_msg=name)
    np.testing.assert_allclose(located[:, 6], ours["tank_mass"], rtol=0, atol=1e-11)


def test_the_kinks_located_reference_is_the_same_model_and_converged(fmu):
    """The benchmark's references (scipy, piecewise between the kinks) agree with the FMU at a tight
    tolerance and with themselves at a looser one."""
    trapezoid = SCHEDULES["trapezoid"]
    corners = [t for t, _ in trapezoid.corners(600)]
    _, tight = scipy_baseline.fly_kinks_located(trapezoid, 600, corners, rtol=1e-12, atol=1e-12)
    _, loose = scipy_baseline.fly_kinks_located(trapezoid, 600, corners, rtol=1e-10, atol=1e-10)
    ours = fly(trapezoid, 600, 1.0, dict(tolerance=1e-11))
    assert np.max(np.abs(tight[:, :2] - loose[:, :2])) < 1e-8
    for i, name in enumerate(("x", "z", "theta")):
        np.testing.assert_allclose(tight[:, i], ours[name], rtol=0, atol=1e-9, err_msg=name)
    np.testing.assert_allclose(tight[:, 6], ours["tank_mass"], rtol=0, atol=1e-10)


def test_c_drivers_manoeuvring_hour_is_the_3d_flight_fmpy_flies(c_driver):
    """bench/c_driver.c --manoeuvre on: on the paper schedule, the rudder at +10 deg on the dives and
    -10 deg on the climbs, the battery rolled to +0.2 and -0.2 rad, both ramping with the ballast, a
    0.2 m/s current across the start heading; the same through fmpy. It turns both ways, rolls, and
    drifts across its heading. Its battery, commanded to rest at offset 0, stays there exactly: the round-off
    of the Rosenbrock method's factors once left it at 1e-26 m, which its law decayed into subnormal numbers
    that made every evaluation three times slower in wall time (bench/run.py)."""
    import math
    from three_d import flight
    run = subprocess.run([str(c_driver), str(REPO / "build/fmu/binaries/linux64/Glider.so"), "--stop-time", "3600",
                          "--repeat", "1", "--manoeuvre", "on"], capture_output=True, text=True, check=True)
    c = json.loads(run.stdout)
    paper = PaperSchedule()
    rudder, roll = PaperSchedule(heavy=0.17453292519943295, light=-0.17453292519943295), PaperSchedule(heavy=0.2, light=-0.2)
    names = ("x", "z", "theta", "speed", "integrator_steps", "rhs_evaluations", "stiff_steps", "yaw", "roll", "y",
             "battery_offset")
    ours = flight(REPO / "build" / "Glider.fmu", 3600, 1.0, dict(battery_mass=9.0, battery_z=0.05),
                  dict(ballast_mass=lambda t: (paper(t), paper.rate(t)), rudder_angle=lambda t: (rudder(t), rudder.rate(t)),
                       battery_roll=lambda t: (roll(t), roll.rate(t)), current_east=0.2), names)
    for name in names[:7]:
        assert c[name] == ours[name][-1], name
    yaw = ours["yaw"]
    assert yaw.max() - yaw.min() > 1.0 and np.ptp(ours["roll"]) > 0.05, (np.ptp(yaw), np.ptp(ours["roll"]))
    assert ours["y"][-1] > 100.0  # carried across its start heading
    assert np.all(ours["battery_offset"] == 0.0)


def test_the_3d_less_2d_comparison_tells_a_worse_model_from_the_same_one():
    """bench/validate_3d.py's paired block bootstrap: the same flight twice is a zero difference with a zero
    interval; a flight with an error added where the other has none is worse, its interval clear of zero; the
    difference is the two RMS' difference, in cm/s and degrees."""
    import validate_3d

    class Record:
        pitch = np.radians(np.full(400, -25.0))

        def depth_rate(self):
            return np.full(400, 0.15)

    rng = np.random.default_rng(3)
    two = dict(depth_rate=0.15 + 0.01 * rng.standard_normal(400), theta=np.radians(-25.0 + rng.standard_normal(400)))
    same = validate_3d.three_minus_two(Record(), two, two, np.ones(400, bool))
    assert all(v == (0.0, 0.0, 0.0) for v in same.values())
    three = dict(depth_rate=two["depth_rate"] + 0.02, theta=two["theta"] + np.radians(2.0))
    worse = validate_3d.three_minus_two(Record(), three, two, np.ones(400, bool))
    depth, low, high = worse["depth_rate_cm_s"]
    expected = 100 * (np.sqrt(np.mean((two["depth_rate"] + 0.02 - 0.15) ** 2)) - np.sqrt(np.mean((two["depth_rate"] - 0.15) ** 2)))
    assert depth == pytest.approx(expected) and 0.0 < low < depth < high
    assert 0.0 < worse["pitch_deg"][1] < worse["pitch_deg"][0] < worse["pitch_deg"][2]
