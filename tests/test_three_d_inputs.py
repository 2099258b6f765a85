"""The third dimension's inputs through FMI: clamps at the servos' ends (logged, located as kinks inside
a step), refused non-finite values, ramps as FMI 2.0 input derivatives and as FMI 3.0 rate inputs, and
the guard at the vertical attitude."""

import math

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from conftest import REPO
from harness.engine import fmi2_callbacks as _callbacks
from three_d import P, STATES, flight, ramp

FMI3 = REPO / "build" / "fmi3" / "Glider.fmu"
NEW_INPUTS = ("rudder_angle", "battery_roll", "current_north", "current_east", "current_down")
BATTERY = dict(battery_mass=9.0, battery_z=0.05)


@pytest.fixture
def slave(fmu, tmp_path):
    folder = extract(str(fmu), str(tmp_path / "fmu"))
    md = read_model_description(str(tmp_path / "fmu" / "modelDescription.xml"))
    messages = []
    s = FMU2Slave(guid=md.guid, unzipDirectory=folder, modelIdentifier="Glider", instanceName="inputs")
    s.instantiate(loggingOn=False, callbacks=_callbacks(messages))
    s.vr = {v.name: v.valueReference for v in md.modelVariables}
    s.messages = messages
    yield s
    s.freeInstance()


def test_commands_beyond_the_servos_ends_are_clamped_with_a_logged_warning(slave):
    """The command stays as it was set (an input reads back its value); the servo stops at its end, and the
    warning says where."""
    s = slave
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setReal([s.vr["rudder_angle"]], [0.7])  # a start value beyond the end: warned of when leaving initialization
    assert s.messages == []  # (its limit may still be set after it)
    s.exitInitializationMode()
    assert s.getReal([s.vr["rudder_angle"]]) == [0.7]
    assert any("rudder_angle 0.7 rad is outside [-rudder_limit, rudder_limit] = [-0.45, 0.45] rad; clamped to 0.45 rad"
               in m and m.startswith("[WARNING]") for m in s.messages), s.messages
    s.setReal([s.vr["battery_roll"]], [-1.0])  # fmi2Warning: fmpy does not raise
    assert s.getReal([s.vr["battery_roll"]]) == [-1.0]
    assert "battery_roll -1 rad is outside [-battery_roll_limit, battery_roll_limit] = [-0.52, 0.52] rad; clamped to " \
           "-0.52 rad" in s.messages[-1]
    said = len(s.messages)
    s.setReal([s.vr["rudder_angle"]], [-0.2])  # within: taken as it is, without a word
    assert s.getReal([s.vr["rudder_angle"]]) == [-0.2] and len(s.messages) == said
    s.doStep(0.0, 10.0)
    assert np.isfinite(s.getReal([s.vr["y"]])[0])


def test_a_command_beyond_its_end_flies_as_the_end(fmu):
    for name, beyond, end, params in (("rudder_angle", 0.7, P["rudder_limit"], {}),
                                      ("battery_roll", -1.0, -P["battery_roll_limit"], BATTERY)):
        clamped = flight(fmu, 100, 10.0, params, {name: beyond, "ballast_mass": 2.2})
        at_the_end = flight(fmu, 100, 10.0, params, {name: end, "ballast_mass": 2.2})
        assert abs(clamped["yaw"][-1]) > 0.1 and all(np.array_equal(clamped[n], at_the_end[n]) for n in STATES), name


@pytest.mark.parametrize("name, start, slope, params", [
    ("rudder_angle", -0.6, 0.002, {}),
    ("battery_roll", -0.9, 0.004, BATTERY),
    ("ballast_mass", -1.0, 0.01, {}),
])
def test_a_ramp_from_beyond_a_servos_end_flies_alike_at_any_communication_step(fmu, name, start, slope, params):
    """A command ramped from beyond its end (value and slope at every point) comes back within it where the
    command itself does, whatever the points: the FMU once stored the command clamped and kept its slope, so
    that the ramp started again from the end at every point (the rudder's flight 81 m apart in y between 0.5 s
    and 300 s steps)."""
    command = {name: ramp(start, slope)}
    if name != "ballast_mass":
        command["ballast_mass"] = 2.2
    params = dict(params, tolerance=1e-9)
    flights = [flight(fmu, 300, step, params, command, STATES)[-1] for step in (0.5, 5.0, 50.0, 300.0)]
    for n in ("x", "y", "z", "yaw", "roll", "tank_mass"):
        values = [f[n] for f in flights]
        assert max(values) - min(values) < 1e-6, (n, values)


def test_a_command_set_before_its_limit_in_initialization_flies_against_the_limit_set_after(fmu, tmp_path):
    """In initialization a master sets values in any order (fmpy sets the inputs before the parameters): the
    command is held to the limit in force when the flight starts."""
    folder = extract(str(fmu), str(tmp_path / "fmu"))
    md = read_model_description(str(tmp_path / "fmu" / "modelDescription.xml"))
    vr = {v.name: v.valueReference for v in md.modelVariables}

    def fly(order):
        messages = []
        s = FMU2Slave(guid=md.guid, unzipDirectory=folder, modelIdentifier="Glider", instanceName="order")
        s.instantiate(loggingOn=False, callbacks=_callbacks(messages))
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        for name, value in order:
            s.setReal([vr[name]], [value])
        s.exitInitializationMode()
        s.doStep(0.0, 200.0)
        result = s.getReal([vr["yaw"], vr["tank_mass"], vr["battery_roll_angle"]])
        s.terminate()
        s.freeInstance()
        return result, messages

    commands = [("rudder_angle", 0.8), ("battery_roll", 0.8), ("ballast_mass", 3.0)]
    limits = [("rudder_limit", 1.0), ("battery_roll_limit", 1.0), ("tank_capacity", 4.0), ("battery_mass", 9.0),
              ("battery_z", 0.05)]
    after, said_after = fly(commands + limits)
    before, said_before = fly(limits + commands)
    assert after == before and said_after == said_before == []
    assert before[1] == pytest.approx(3.0, abs=1e-6) and before[2] == pytest.approx(0.8, abs=1e-9)


def test_non_finite_new_inputs_and_rates_are_refused_and_change_nothing(slave):
    s = slave
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    for name, value in (("rudder_angle", float("nan")), ("battery_roll", float("inf")), ("current_east", -float("inf")),
                        ("current_north", float("nan"))):
        with pytest.raises(Exception):
            s.setReal([s.vr[name]], [value])
        assert f"{name} must be a finite number" in s.messages[-1]
    for name in NEW_INPUTS:
        with pytest.raises(Exception):
            s.setRealInputDerivatives([s.vr[name]], [1], [float("nan")])
        assert f"the derivative of {name} must be finite" in s.messages[-1]
    assert list(s.getReal([s.vr[n] for n in NEW_INPUTS])) == [0.0] * 5
    s.doStep(0.0, 10.0)
    assert s.getReal([s.vr["y"], s.vr["roll"]]) == [0.0, 0.0]  # still in the plane: nothing was taken


def ramp_past_the_end(name, start, slope, limit):
    """A command ramped from 0 at start with slope: at each point the value and the slope, or, once it
    is beyond its end, the end and slope 0 (a master that knows the servo stops)."""
    def command(t):
        raw = slope * max(t - start, 0.0)
        if abs(raw) >= limit - 1e-12:
            return math.copysign(limit, slope), 0.0
        return raw, slope if t >= start else 0.0
    return command


@pytest.mark.parametrize("name, slope, params", [
    ("rudder_angle", 0.01, {}),
    ("battery_roll", -0.012, BATTERY),  # slower than battery_roll_speed: the command's clamp is the kink
])
def test_a_ramp_past_a_servos_end_is_clamped_on_its_kink(fmu, name, slope, params):
    """Ramped by input derivatives at 10 s points, a command that runs past its limit inside a step
    stops there on a located kink (switching functions 8-11): the flight equals the one whose master
    adds the crossing as a point, to within the tolerance."""
    limit = P["rudder_limit" if name == "rudder_angle" else "battery_roll_limit"]
    start = 20.0
    crossing = start + limit / abs(slope)
    tens = np.arange(0.0, 300.0 + 1, 10.0)
    assert crossing % 10 > 1  # inside a step
    for tolerance in (1e-6, 1e-9):
        inputs = {name: ramp_past_the_end(name, start, slope, limit), "ballast_mass": 2.2}
        across = flight(fmu, 300, 10.0, dict(params, tolerance=tolerance), inputs, STATES, points=tens)
        on_point = flight(fmu, 300, 10.0, dict(params, tolerance=tolerance), inputs, STATES,
                          points=np.union1d(tens, [crossing]))
        on_point = on_point[np.isin(on_point["time"], tens)]
        assert np.max(np.abs(across["yaw"])) > 0.05 or np.max(np.abs(across["roll"])) > 0.01  # it steered
        for n in ("x", "y", "z", "roll", "yaw"):
            assert np.max(np.abs(across[n] - on_point[n])) < tolerance, (tolerance, n)


def test_the_battery_roll_follows_its_command_at_the_rate_limit_then_first_order(fmu):
    r = flight(fmu, 40, 0.25, BATTERY, dict(ballast_mass=2.2, battery_roll=lambda t: (0.5 if t > 0 else 0.0, 0.0)),
               ("battery_roll_angle", "battery_roll_angle_rate"))
    rate = r["battery_roll_angle_rate"]
    assert np.max(rate) == P["battery_roll_speed"]  # saturated while far from the command
    assert r["battery_roll_angle"][-1] == pytest.approx(0.5, abs=1e-9) and np.all(r["battery_roll_angle"] <= 0.5)
    tail = r[(r["battery_roll_angle"] > 0.5 - 0.5 * P["battery_roll_speed"] * P["battery_roll_time_constant"])]
    np.testing.assert_allclose(tail["battery_roll_angle_rate"],
                               (0.5 - tail["battery_roll_angle"]) / P["battery_roll_time_constant"], atol=1e-9)


@pytest.mark.parametrize("name, slope", [("rudder_angle", 0.003), ("battery_roll", 0.004), ("current_north", 0.002),
                                          ("current_east", -0.003), ("current_down", 0.0005)])
def test_a_ramp_given_as_input_derivative_is_the_same_in_one_step_as_in_many(fmu, name, slope):
    params = dict(BATTERY, tolerance=1e-10)
    one = flight(fmu, 100, 100.0, params, {name: ramp(0.0, slope)}, STATES)
    many = flight(fmu, 100, 1.0, params, {name: ramp(0.0, slope)}, STATES)
    held = flight(fmu, 100, 100.0, params, {name: (0.0 if name.startswith("current") else slope * 50)}, STATES)
    for n in STATES:
        assert abs(one[n][-1] - many[n][-1]) < 1e-7, n
    assert max(abs(one[n][-1] - held[n][-1]) for n in STATES) > 1e-4  # the ramp flew


def test_the_fmi3_rate_inputs_fly_the_fmi2_input_derivatives_bit_for_bit(fmu):
    """FMI 3.0 declares each input's rate as an input of its own (`<input>_rate`, value reference 2000 +
    the input's): the five new ones ramp their inputs exactly as fmi2SetRealInputDerivatives does."""
    from fmpy.fmi3 import FMU3Slave
    slopes = dict(rudder_angle=0.003, battery_roll=-0.004, current_north=0.002, current_east=-0.003,
                  current_down=0.0005)
    flights = []
    for path in (fmu, FMI3):
        md = read_model_description(str(path))
        vr = {v.name: v.valueReference for v in md.modelVariables}
        slave = (FMU2Slave if path == fmu else FMU3Slave)(guid=md.guid, unzipDirectory=extract(str(path)),
                                                           modelIdentifier="Glider")
        slave.instantiate()
        if path == fmu:
            slave.setupExperiment(startTime=0.0)
            slave.enterInitializationMode()
            slave.setReal([vr[n] for n in BATTERY], list(BATTERY.values()))
            slave.exitInitializationMode()
            slave.setRealInputDerivatives([vr[n] for n in slopes], [1] * len(slopes), list(slopes.values()))
            get = slave.getReal
        else:
            assert all(vr[f"{n}_rate"] == 2000 + vr[n] for n in slopes)
            slave.enterInitializationMode(startTime=0.0)
            slave.setFloat64([vr[n] for n in BATTERY], list(BATTERY.values()))
            slave.exitInitializationMode()
            slave.setFloat64([vr[f"{n}_rate"] for n in slopes], list(slopes.values()))
            get = slave.getFloat64
        rows = []
        for k in range(11):
            rows.append(get([vr[n] for n in STATES]))
            if k < 10:
                slave.doStep(currentCommunicationPoint=20.0 * k, communicationStepSize=20.0)
        slave.terminate()
        slave.freeInstance()
        flights.append(np.array(rows))
    np.testing.assert_array_equal(flights[1], flights[0])
    assert np.max(np.abs(flights[0][:, STATES.index("yaw")])) > 0.01  # it turned


def test_pitch_at_the_vertical_with_yaw_motion_is_refused_with_its_reason(fmu):
    """Roll-pitch-yaw angles are singular at |theta| = 90 deg: with a yaw (or roll) motion there, their
    rates have no bound and the step cannot be taken; the FMU says why (fmi2Discard). In the vertical
    plane the rates stay finite, and the flight goes through the vertical (a capsizing glider)."""
    messages = []
    with pytest.raises(Exception):
        flight(fmu, 10, 1.0, dict(theta0=math.pi / 2, R0=0.05), dict(ballast_mass=2.2), ("theta",), messages=messages)
    assert any(m.startswith("[DISCARD]") and "pitch reached the vertical (|theta| = 90 deg) with roll or yaw motion, "
               "where roll-pitch-yaw angles are singular" in m for m in messages), messages
    through = flight(fmu, 60, 1.0, dict(z_CB_h=-0.1, theta0=1.0), dict(ballast_mass=2.2), ("theta", "roll", "yaw"))
    assert np.max(np.abs(through["theta"])) > math.pi / 2 and np.all(through["roll"] == 0) and np.all(through["yaw"] == 0)


def test_a_flight_stopped_with_the_flow_from_abeam_says_so(fmu):
    """Found by random flights: a rudder's side force with nothing to hold the side-slip (K_beta 0) turns the flow
    to abeam (U = W = 0), where the lift's direction in the plane of symmetry turns by 180 deg as the flow
    crosses e2; the integrator chatters there until its steps run out, and the FMU now says why (it said "the
    integrator needed more steps than allowed")."""
    messages = []
    params = dict(K_beta=0.0, K_delta=500.0, tolerance=1e-8, max_integrator_steps=5000)
    with pytest.raises(Exception):
        flight(fmu, 2, 2.0, params, dict(ballast_mass=2.2, rudder_angle=0.45), ("side_slip",), messages=messages)
    assert any(m.startswith("[DISCARD]") and "the flow came from abeam (side-slip +-90 deg, U = W = 0)" in m
               for m in messages), messages


def test_a_ramp_set_again_at_every_point_flies_as_the_ramp_set_once(fmu, tmp_path):
    """Found by a helper's flights: a master that sets a rudder ramp's value and rate again at every communication
    point (as masters do; the value its ramp already had, to rounding) made the turn take 438 integrator steps
    in 500 s instead of 255: the rebased ramp left the last call's rates and this call's in their last bits apart,
    which made the track's unknowns look active to the Jacobian's pattern and ended their quadrature. Now both take
    the same steps and fly the same turn to the tolerance."""
    folder = extract(str(fmu), str(tmp_path / "fmu"))
    md = read_model_description(str(tmp_path / "fmu" / "modelDescription.xml"))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    names = ("integrator_steps", "x", "y", "yaw")

    def fly(again):
        s = FMU2Slave(guid=md.guid, unzipDirectory=folder, modelIdentifier="Glider", instanceName="again")
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.setReal([vr["rudder_angle"]], [-0.3])
        s.exitInitializationMode()
        s.setRealInputDerivatives([vr["rudder_angle"]], [1], [0.001])
        for t in range(500):
            if again:
                s.setReal([vr["rudder_angle"]], [-0.3 + 0.001 * t])
                s.setRealInputDerivatives([vr["rudder_angle"]], [1], [0.001])
            s.doStep(float(t), 1.0)
        out = dict(zip(names, s.getReal([vr[n] for n in names])))
        s.terminate()
        s.freeInstance()
        return out

    once, again = fly(False), fly(True)
    assert again["integrator_steps"] == once["integrator_steps"], (once, again)
    assert abs(once["yaw"]) > 0.5 and all(abs(once[n] - again[n]) < 1e-6 for n in ("x", "y", "yaw")), (once, again)


def test_a_kink_just_ahead_while_the_handover_damps_does_not_stop_the_flight(fmu):
    """Found by random flights: the battery roll and the rudder commanded beyond their limits and ramping
    (clamped, each a kink ahead), on a stiff, roll-unstable glider at a loose tolerance. A step cut short to land
    on a kink 6e-15 s ahead was counted as the last of the damping steps before the hand-over to the Rosenbrock
    method, whose first step, 0.4 of that step, was below the minimum: the flight stopped at 0.65 s, reported as
    diverging. Landing steps are not counted now, and the flight goes on."""
    params = dict(battery_roll_limit=0.8355958897902959, battery_z=0.028221546529621527, K_MR=-34.118898504470074,
                  K_P=467.60595819773704, K_beta=402.52372744382194, hull_length=0.4869957884122471,
                  K_MY_alpha=-7.990861824656474, tolerance=0.0008314148973502624)
    messages = []
    r = flight(fmu, 30, 0.05, params, dict(ballast_mass=2.0, battery_roll=ramp(-1.5, -0.01), rudder_angle=ramp(-1.25, 0.04)),
               ("battery_roll_angle", "speed"), messages=messages)
    assert r["time"][-1] == 30 and np.all(np.isfinite(r["speed"]))
    assert np.all(r["battery_roll_angle"][-10:] == -params["battery_roll_limit"])  # held at its limit
    assert not any("DISCARD" in m or "ERROR" in m for m in messages), messages[-1:]


# The random flights' gliders: lateral coefficients of either sign (a roll-unstable one too), an asymmetry, a
# 9 kg battery off the axis, the servos' limits.
RANDOM_GLIDER = dict(K_MR=(-40.0, 60.0), K_MY=(0.0, 100.0), K_beta=(0.0, 400.0), K_P=(0.0, 500.0), K_R=(0.0, 400.0),
                     K_MY_delta=(0.0, 50.0), K_MY_alpha=(-8.0, 8.0), battery_z=(-0.05, 0.05), rudder_limit=(0.2, 0.9),
                     battery_roll_limit=(0.1, 1.5))


def random_glider(rng, **more):
    """Parameters drawn uniformly from RANDOM_GLIDER's ranges and then more's, in that order."""
    params = {name: float(rng.uniform(lo, hi)) for name, (lo, hi) in {**RANDOM_GLIDER, **more}.items()}
    return dict(params, battery_mass=9.0)


@pytest.mark.parametrize("seed", range(8))
def test_random_flights_fly_on_or_stop_with_a_reason(fmu, seed):
    """Random 3-D flights, as a master might fly them: commands within and beyond the servos' limits, ramping;
    currents of up to 2 m/s; lateral coefficients of either sign (a roll-unstable glider too). Each flies its
    200 s with finite outputs and a glider's speed through the water, or stops with a logged reason. (A longer
    campaign of such flights found a rudder that pushed a side-slipping glider to 58 m/s and a landing step that
    stopped a flight as if it diverged; those two are tests of their own, in test_three_d.py and above.)"""
    rng = np.random.default_rng(1600 + seed)
    params = random_glider(rng, tolerance=(1e-9, 1e-3))
    inputs = dict(ballast_mass=ramp(float(rng.uniform(-0.5, 3.0)), float(rng.uniform(-0.02, 0.02))),
                  rudder_angle=ramp(float(rng.uniform(-1.2, 1.2)), float(rng.uniform(-0.02, 0.02))),
                  battery_roll=ramp(float(rng.uniform(-2.0, 2.0)), float(rng.uniform(-0.02, 0.02))),
                  current_north=float(rng.uniform(-2.0, 2.0)), current_east=float(rng.uniform(-2.0, 2.0)))
    messages = []
    try:
        r = flight(fmu, 200, float(rng.choice([0.1, 1.0, 7.3])), params, inputs, ("speed", "x", "y", "z", "roll"),
                   messages=messages)
    except Exception:
        assert messages and ("DISCARD" in messages[-1] or "ERROR" in messages[-1]) and " at t = " in messages[-1], messages[-3:]
        return
    assert all(np.all(np.isfinite(r[n])) for n in r.dtype.names)
    assert np.max(r["speed"]) < 1.5, (params, np.max(r["speed"]))


@pytest.mark.parametrize("fmi", [2, 3])
@pytest.mark.parametrize("seed", range(3))
def test_random_flights_in_model_exchange_fly_on(fmu, fmi, seed):
    """The same kind of random 3-D flight, in model exchange under fmpy's CVODE (FMI 2.0 and 3.0, the inputs set
    at every evaluation): each flies its 200 s with finite outputs and a glider's speed."""
    from fmpy import simulate_fmu
    rng = np.random.default_rng(2600 + seed)
    params = random_glider(rng)
    names = ("ballast_mass", "rudder_angle", "battery_roll", "current_north", "current_east")
    start = [rng.uniform(-0.5, 3.0), rng.uniform(-1.2, 1.2), rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0)]
    end = [v + rng.uniform(-4.0, 4.0) * (i < 3) for i, v in enumerate(start)]  # the commands ramp, the currents hold
    signal = np.array([(0.0, *start), (200.0, *end)], dtype=[("time", float)] + [(n, float) for n in names])
    path = fmu if fmi == 2 else fmu.parent / "fmi3" / "Glider.fmu"
    r = simulate_fmu(str(path), fmi_type="ModelExchange", stop_time=200.0, output_interval=1.0, start_values=params,
                     input=signal, output=["speed", "x", "y", "z", "roll", "heading"])  # no logger= (see harness.engine)
    assert r["time"][-1] == 200.0 and all(np.all(np.isfinite(r[n])) for n in r.dtype.names)
    assert np.max(r["speed"]) < 1.5, np.max(r["speed"])
