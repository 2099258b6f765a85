"""The pitch battery: a point mass sliding along e1 inside the hull, the FMU's second input."""

import math

import numpy as np

from harness import fly, parameter_defaults, steady_glide

NO_HYDRODYNAMICS = dict(K_D0=0.0, K_D=0.0, K_alpha=0.0, K_M=0.0, K_Q=0.0)
P = parameter_defaults()
BATTERY = dict(battery_mass=9.0, battery_x=0.1, battery_z=0.04)


def constant(value):
    return lambda t, outputs: value


def test_sliding_the_battery_conserves_momentum_without_external_force(fmu):
    params = dict(NO_HYDRODYNAMICS, **BATTERY, g=0.0, x_CB_h=0.05, z_CB_tank=0.03, x_CB_tank_empty=-0.1,
                  x_CB_tank_full=0.2, Q0=0.1, added_mass_U=2.0, added_mass_W=20.0, added_inertia_Q=1.0,
                  battery_speed=0.01)
    battery = lambda t, o: 0.05 if t < 30 else (-0.04 if t < 70 else 0.02)
    ballast = lambda t, o: 2.2 if t < 50 else 1.0
    drifts = []
    for tolerance in (1e-8, 1e-10):
        r = fly(ballast, 120, 0.5, dict(params, tolerance=tolerance), fmu, battery=battery)
        # The battery really slid, at its speed limit, and the hull answered it.
        assert np.ptp(r["battery_offset"]) > 0.08
        assert np.max(np.abs(r["battery_rate"])) == params["battery_speed"]
        assert np.ptp(r["Q"]) > 0.01
        linear = math.hypot(r["momentum_x"][0], r["momentum_z"][0])
        lever = np.max(np.hypot(r["x"], r["z"]))
        drifts.append([np.max(np.abs(r[name] - r[name][0])) / scale for name, scale in
                       (("momentum_x", linear), ("momentum_z", linear), ("angular_momentum", linear * lever))])
    drifts = np.array(drifts)
    assert np.all(drifts[0] < 1e-7), drifts
    assert np.all(drifts[1] < drifts[0] / 10), drifts


def test_energy_is_conserved_with_the_battery_at_rest_off_centre(fmu):
    params = dict(NO_HYDRODYNAMICS, **BATTERY, battery_position=0.06, x_CB_h=0.02, theta0=0.3, U0=0.2, W0=0.0,
                  added_mass_U=2.0, added_mass_W=20.0, added_inertia_Q=1.0)
    drifts = []
    for tolerance in (1e-8, 1e-10):
        r = fly(constant(1.5), 100, 0.5, dict(params, tolerance=tolerance), fmu)
        assert np.all(r["battery_offset"] == 0.06) and np.all(r["battery_rate"] == 0.0)
        kinetic_scale = 0.5 * (P["m_h"] + 1.5) * np.max(r["speed"]) ** 2
        assert kinetic_scale > 500 and np.ptp(r["theta"]) > 0.5
        drifts.append(np.max(np.abs(r["mechanical_energy"] - r["mechanical_energy"][0])) / kinetic_scale)
    assert drifts[0] < 1e-6, drifts
    assert drifts[1] < drifts[0] / 10, drifts  # what drift there is, is the integrator's


def battery_for_angle_of_attack(alpha, ballast_mass, p):
    """Closed form: the lift/drag balance gives the glide (gamma, V) of an angle of attack, and the
    moment balance M g (z_CM sin(theta) + x_CM cos(theta)) = -K_M alpha V^2 the x_CM, hence the
    battery offset, that holds it."""
    M = p["m_h"] + ballast_mass
    net_weight = (M - p["rho"] * p["v"]) * p["g"]
    gamma = -math.atan((p["K_D0"] + p["K_D"] * alpha ** 2) / (p["K_alpha"] * alpha))
    V2 = net_weight * math.cos(gamma) / (p["K_alpha"] * alpha)
    theta = gamma + alpha
    z_cm = (p["m_h"] * p["z_CB_h"] + ballast_mass * p["z_CB_tank"]) / M
    x_cm = (-p["K_M"] * alpha * V2 / (M * p["g"]) - z_cm * math.sin(theta)) / math.cos(theta)
    x_tank = p["x_CB_tank_empty"] + (p["x_CB_tank_full"] - p["x_CB_tank_empty"]) * ballast_mass / p["tank_capacity"]
    offset = (M * x_cm - p["m_h"] * p["x_CB_h"] - ballast_mass * x_tank) / p["battery_mass"]
    return offset, theta, math.sqrt(V2)


def test_steady_pitch_follows_the_battery_as_the_moment_balance_says(fmu):
    p = dict(P, **BATTERY)
    thetas = []
    for alpha in (0.03, 0.06, 0.12):
        offset, theta, speed = battery_for_angle_of_attack(alpha, 2.2, p)
        assert abs(offset) < 0.15  # a battery travel a real glider has
        r = fly(constant(2.2), 600, 5.0, dict(BATTERY, battery_position=offset), fmu)
        assert abs(r["theta"][-1] - theta) < 1e-6, (alpha, r["theta"][-1], theta)
        assert abs(r["alpha"][-1] - alpha) < 1e-6, (alpha, r["alpha"][-1])
        assert abs(r["speed"][-1] - speed) < 1e-6 * speed
        # trim, with the battery in its mass properties, finds the same glide
        trim = steady_glide(2.2, dict(BATTERY, battery_position=offset))
        assert abs(trim.theta - theta) < 1e-9 and abs(trim.alpha - alpha) < 1e-9
        thetas.append(theta)
    assert abs(thetas[0] - thetas[-1]) > 0.1  # the battery moved the pitch by more than 5 degrees


def test_trim_moves_with_the_battery(fmu):
    level = steady_glide(2.2, BATTERY)
    forward = steady_glide(2.2, dict(BATTERY, battery_position=0.02))
    assert forward.theta < level.theta - 0.01  # battery forward: nose down
    r = fly(constant(2.2), 600, 5.0, dict(BATTERY, battery_position=0.02), fmu)
    assert abs(r["theta"][-1] - forward.theta) < 1e-6


class Ramp:
    def __init__(self, slope):
        self.slope = slope

    def __call__(self, t, outputs):
        return self.slope * t

    def rate(self, t):
        return self.slope


def test_battery_follows_its_command_at_its_speed_and_ramps_given_as_input_derivatives(fmu):
    params = dict(BATTERY, battery_speed=0.004, battery_time_constant=2.0)
    step = fly(constant(2.2), 40, 1.0, params, fmu, battery=lambda t, o: 0.0 if t < 1 else 0.05)
    # Rate-limited while far from the command (until 0.05 - offset = tau * speed), then the
    # first-order approach.
    limited = slice(1, 11)
    np.testing.assert_allclose(step["battery_offset"][limited], 0.004 * (step["time"][limited] - 1), rtol=0, atol=1e-9)
    assert abs(step["battery_offset"][-1] - 0.05) < 1e-4
    # A ramp passed as an input derivative is followed exactly: the lag of a first-order
    # follower is tau * slope, whatever the communication step.
    for h in (1.0, 10.0):
        r = fly(constant(2.2), 100, h, params, fmu, battery=Ramp(0.001))
        late = r["time"] >= 60
        np.testing.assert_allclose(r["battery_offset"][late], 0.001 * (r["time"][late] - 2.0), rtol=0, atol=1e-9)


def fly_battery_trapezoid(fmu, tolerance, stop_time=300.0):
    """A dive at constant ballast while the battery is commanded along a trapezoid whose 2 s ramps
    (0.01 m/s) saturate battery_speed (0.005 m/s): the command set at each 1 s point with its slope as
    input derivative, as a master gives a ramp. Returns x and z at every second."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    corners = np.array([(0, 0.0), (40, 0.0), (42, 0.02), (120, 0.02), (124, -0.02), (200, -0.02), (202, 0.0),
                        (stop_time, 0.0)])
    folder = extract(str(fmu))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=folder, modelIdentifier=md.coSimulation.modelIdentifier)
    slave.instantiate()
    slave.setReal([vr[n] for n in ("battery_mass", "battery_x", "tolerance")], [9.0, 0.1, tolerance])
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    track = []
    for t in np.arange(0.0, stop_time):
        command = np.interp(t, corners[:, 0], corners[:, 1])
        k = np.searchsorted(corners[:, 0], t, side="right") - 1  # the segment [t, t + 1] lies in
        slope = (corners[k + 1, 1] - corners[k, 1]) / (corners[k + 1, 0] - corners[k, 0])
        slave.setReal([vr["battery_position"]], [command])
        slave.setRealInputDerivatives([vr["battery_position"]], [1], [slope])
        assert slave.doStep(currentCommunicationPoint=t, communicationStepSize=1.0) is None
        track.append(slave.getReal([vr["x"], vr["z"], vr["battery_rate"]]))
    slave.terminate()
    slave.freeInstance()
    return np.array(track)


def test_the_battery_speed_limit_is_landed_on_so_the_error_is_proportional_to_the_tolerance(fmu):
    """The battery's clamp has kinks like the pump's; the integrator lands on them (switching
    functions 3 and 4), so the position error falls in proportion to the tolerance (tol^0.4 if it
    stepped across them). Reference: the same FMU at 1e-12, itself converged."""
    reference = fly_battery_trapezoid(fmu, 1e-12)
    assert np.max(np.abs(reference[:, 2])) == 0.005  # the limit was reached
    assert np.max(np.abs(fly_battery_trapezoid(fmu, 1e-11)[:, :2] - reference[:, :2])) < 1e-9
    tolerances = np.array([1e-5, 1e-6, 1e-7, 1e-8])
    errors = np.array([np.max(np.abs(fly_battery_trapezoid(fmu, tol)[:, :2] - reference[:, :2]))
                       for tol in tolerances])
    # measured: 1.2e-5, 1.7e-7, 1.2e-8, 6.3e-10 m (slope 1.4); stepping across the kinks gives a slope
    # near 0.4 and tens of tolerances at 1e-6
    slope = np.polyfit(np.log10(tolerances), np.log10(errors), 1)[0]
    assert slope > 0.8, (slope, errors)
    assert np.all(errors < 5 * tolerances), errors
    assert errors[1] < 1e-6, errors
