"""The glider in three dimensions: each physical claim against something the C code does not compute
(the 2-D model's flight, invariants, symmetry, the steady spiral solved in Python)."""

import math

import numpy as np
import pytest

from conftest import REPO
from harness import fly, steady_glide
from harness.schedules import PaperSchedule
from harness.spiral import steady_spiral, turning_first_order
from three_d import NEUTRAL, NO_HYDRODYNAMICS, P, flight, model_exchange_at, ramp, wrapped

LATERAL = ("y", "roll", "yaw", "V", "P", "R", "battery_roll_angle", "side_slip", "turn_rate", "roll_rate")


def test_the_paper_hour_in_the_plane_is_the_2d_flight_bit_for_bit(fmu):
    """tests/data/plane_reference.csv was flown by the 2-D FMU (its first line names the commit): the
    3-D model in the plane computes every longitudinal quantity with the 2-D operations in their order,
    and its integrator's error norm keeps the 2-D scale, so the hour is the same to the last bit."""
    reference = np.genfromtxt(REPO / "tests/data/plane_reference.csv", delimiter=",", names=True, skip_header=1)
    r = fly(PaperSchedule(), 3600.0, 1.0, fmu=fmu)[::10]
    assert len(r) == len(reference) == 361
    for name in ("x", "z", "theta", "U", "W", "Q", "tank_mass"):
        np.testing.assert_array_equal(r[name], reference[name], err_msg=name)
    for name in LATERAL:
        assert np.all(r[name] == 0.0), name
    assert np.all(r["heading"] == 0.0) and np.all(r["pitch_rate"] == r["Q"])


def test_the_steady_spiral_without_rudder_is_the_glide_in_the_plane():
    for ballast in (2.2, 0.56):
        glide, spiral = steady_glide(ballast), steady_spiral(ballast)
        assert spiral.turn_rate == 0.0 and spiral.roll == 0.0 and spiral.side_slip == 0.0
        assert spiral.speed == pytest.approx(glide.speed, rel=1e-12)
        assert spiral.pitch == pytest.approx(glide.theta, abs=1e-12)


# every offset, every added mass and a tumbling start, so that every coupling term is exercised
TUMBLING = dict(NO_HYDRODYNAMICS, g=0.0, x_CB_h=0.05, z_CB_tank=0.03, x_CB_tank_empty=-0.1, x_CB_tank_full=0.2,
                battery_mass=9.0, battery_x=0.1, battery_z=0.04, battery_speed=0.01, battery_roll_speed=0.2,
                added_mass_U=2.0, added_mass_V=15.0, added_mass_W=20.0, added_inertia_P=0.3, added_inertia_Q=1.0,
                added_inertia_R=1.5, U0=0.3, V0=0.05, W0=0.1, P0=0.2, Q0=0.1, R0=-0.15, roll0=0.2, theta0=0.3,
                heading0=1.0)
INVARIANTS = ("momentum_x", "momentum_y", "momentum_z", "angular_momentum_x", "angular_momentum",
              "angular_momentum_z")


def test_momentum_is_conserved_while_the_tank_pumps_and_the_battery_slides_and_rolls(fmu):
    inputs = dict(ballast_mass=lambda t: (2.2 if t < 20 else (0.3 if t < 60 else 1.8), 0.0),
                  battery_position=lambda t: (0.05 if t < 30 else -0.04, 0.0),
                  battery_roll=lambda t: (0.4 if t < 25 else (-0.3 if t < 70 else 0.1), 0.0))
    drifts = []
    for tolerance in (1e-9, 1e-11):
        r = flight(fmu, 120, 0.5, dict(TUMBLING, tolerance=tolerance), inputs,
                   INVARIANTS + ("x", "y", "z", "roll", "theta", "yaw", "tank_mass", "battery_offset",
                                 "battery_roll_angle", "battery_roll_angle_rate", "speed"))
        # it tumbles about every axis while the internal masses move
        assert r["tank_mass"].max() - r["tank_mass"].min() > 1.5
        assert np.ptp(r["battery_offset"]) > 0.08 and np.ptp(r["battery_roll_angle"]) > 0.6
        assert np.max(np.abs(r["battery_roll_angle_rate"])) == TUMBLING["battery_roll_speed"]
        assert min(np.ptp(r["roll"]), np.ptp(r["theta"]), np.ptp(r["yaw"])) > 0.5
        linear = np.sqrt(r["momentum_x"][0] ** 2 + r["momentum_y"][0] ** 2 + r["momentum_z"][0] ** 2)
        lever = np.max(np.sqrt(r["x"] ** 2 + r["y"] ** 2 + r["z"] ** 2))
        drifts.append([np.max(np.abs(r[n] - r[n][0])) / (linear if n.startswith("momentum") else linear * lever)
                       for n in INVARIANTS])
    drifts = np.array(drifts)
    assert np.all(drifts[0] < 1e-7), drifts
    assert np.all(drifts[1] < drifts[0] / 10), drifts  # what drift there is, is the integrator's


def test_energy_is_conserved_without_dissipation_while_the_glider_rolls_pitches_and_yaws(fmu):
    params = dict(NO_HYDRODYNAMICS, x_CB_h=0.02, battery_mass=9.0, battery_x=0.1, battery_z=0.04, battery_position=0.03,
                  battery_roll=0.3, added_mass_U=2.0, added_mass_V=15.0, added_mass_W=20.0, added_inertia_P=0.3,
                  added_inertia_Q=1.0, added_inertia_R=1.5, theta0=0.3, roll0=0.4, U0=0.2, W0=0.0, P0=0.3, R0=0.1)
    drifts = []
    for tolerance in (1e-9, 1e-11):  # measured at 1e-8: 1.4e-7, at 1e-10: 2.7e-9
        r = flight(fmu, 100, 0.5, dict(params, tolerance=tolerance), None,
                   ("mechanical_energy", "speed", "roll", "theta", "yaw", "battery_roll_angle", "battery_roll_angle_rate"))
        assert np.all(r["battery_roll_angle"] == 0.3) and np.all(r["battery_roll_angle_rate"] == 0.0)
        kinetic_scale = 0.5 * (P["m_h"] + 2.2) * np.max(r["speed"]) ** 2
        assert kinetic_scale > 100 and min(np.ptp(r["roll"]), np.ptp(r["theta"]), np.ptp(r["yaw"])) > 0.5
        drifts.append(np.max(np.abs(r["mechanical_energy"] - r["mechanical_energy"][0])) / kinetic_scale)
    assert drifts[0] < 1e-7, drifts
    assert drifts[1] < drifts[0] / 10, drifts


def test_the_lifts_do_no_work_even_side_slipping_against_the_rudder(fmu):
    """The lift, the side-slip's side force and the rudder's lift are across the flow: with no drag, no moments
    and no weight, a glider side-slipping at some 40 deg against its rudder at the limit keeps its energy. (A
    rudder force along the body's e2, as the FMU had it, pushed such a glider along its path: 24 % more energy in
    the first second, 61 % in three; with drag weaker than that push, a glider that sped up without end.)"""
    params = dict(NO_HYDRODYNAMICS, g=0.0, K_alpha=440.99, K_beta=115.65, K_delta=31.5, U0=0.5, V0=-0.4, W0=0.05,
                  P0=0.1, R0=-0.05)
    drifts = []
    for tolerance in (1e-9, 1e-11):
        r = flight(fmu, 3, 0.25, dict(params, tolerance=tolerance), dict(rudder_angle=0.45),
                   ("mechanical_energy", "speed", "side_slip"))
        assert r["side_slip"][0] < -0.6 and np.ptp(r["side_slip"]) > 0.2
        drifts.append(np.max(np.abs(r["mechanical_energy"] - r["mechanical_energy"][0])) / r["mechanical_energy"][0])
    assert drifts[0] < 1e-7, drifts
    assert drifts[1] < drifts[0] / 10, drifts


def test_a_glider_side_slipping_against_its_rudder_flies_on_at_a_gliders_speed(fmu):
    """Found by random flights of the FMU: a roll-unstable glider (K_MR < 0) with its rudder hard over side-slips
    at some 36 deg. With the rudder's force along the body's e2 its push along the path outgrew the drag, and the
    flight diverged (the integrator gave up at 31 s); across the flow it glides on at about its glide's speed."""
    for rudder in (0.45, -0.45):
        r = flight(fmu, 200, 1.0, dict(K_MR=-15.0, K_MY_delta=12.5, K_R=126.0, K_beta=14.8),
                   dict(rudder_angle=rudder, ballast_mass=2.1), ("speed", "side_slip"))
        assert np.max(np.abs(r["side_slip"])) > 0.5 and np.all(np.isfinite(r["speed"]))
        assert np.max(r["speed"]) < 0.6, np.max(r["speed"])


MIRRORED = ("y", "roll", "yaw", "V", "P", "R", "side_slip", "turn_rate", "roll_rate", "y_CB_CM", "battery_roll_angle")
SAME = ("x", "z", "theta", "U", "W", "Q", "speed", "alpha", "tank_mass", "mechanical_energy", "z_rate")


@pytest.mark.parametrize("name, value, params", [
    ("rudder_angle", 0.3, {}),
    ("battery_roll", 0.4, dict(battery_mass=9.0, battery_z=0.05, battery_roll_limit=0.6)),
])
def test_mirrored_commands_fly_mirrored_tracks(fmu, name, value, params):
    """The glider is symmetric about its e1-e3 plane: a command and its opposite fly tracks that are
    mirror images (y, roll, yaw and the lateral rates change sign, the rest is the same), to the bit:
    the physics is odd in the lateral quantities, and the integrator's Jacobian perturbs the lateral
    states away from zero (GLIDER_JACOBIAN_DIRECTION), so that mirrored flights take the same steps."""
    schedule = dict(ballast_mass=lambda t: (2.2 if t < 400 else 0.56, 0.0))
    plus, minus = (flight(fmu, 900, 5.0, params, dict(schedule, **{name: s * value}), MIRRORED + SAME)
                   for s in (1, -1))
    assert np.max(np.abs(plus["yaw"])) > 0.3 and np.max(np.abs(plus["roll"])) > 0.005  # it turned and rolled
    for n in MIRRORED:
        np.testing.assert_array_equal(minus[n], -plus[n], err_msg=n)
    for n in SAME:
        np.testing.assert_array_equal(minus[n], plus[n], err_msg=n)


OVER_GROUND = ("x", "y", "z", "north", "east", "x_rate", "y_rate", "z_rate", "north_rate", "east_rate",
               "angular_momentum_x", "angular_momentum", "angular_momentum_z", "mechanical_energy")
THROUGH_WATER = ("theta", "roll", "yaw", "heading", "U", "V", "W", "P", "Q", "R", "speed", "alpha", "side_slip",
                 "glide_path_angle", "turn_rate", "tank_mass", "momentum_x", "momentum_y", "momentum_z")


def test_a_uniform_constant_current_adds_itself_to_the_position_rates_and_nothing_else(fmu):
    """Model exchange, at a state out of the plane (rolled, yawed, turning, heading0 off north): with a
    constant current the derivatives of x, y, z gain the current rotated into the start frame, and
    every other derivative and output that is not a position over ground is the same to the bit."""
    from ctypes import POINTER, c_double
    model, md, vr = model_exchange_at(fmu, dict(heading0=0.6, roll0=0.3, V0=0.05, P0=0.02, R0=-0.03, rudder_angle=0.2),
                                      "c")
    n = len(md.derivatives)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]

    def observe():
        dx = np.zeros(n)
        model.getDerivatives(dx.ctypes.data_as(POINTER(c_double)), n)
        return dx, dict(zip(outputs, model.getReal([vr[o] for o in outputs])))

    still_dx, still = observe()
    north, east, down = 0.12, -0.2, 0.01
    model.setReal([vr["current_north"], vr["current_east"], vr["current_down"]], [north, east, down])
    carried_dx, carried = observe()
    model.terminate()
    model.freeInstance()
    c0, s0 = math.cos(0.6), math.sin(0.6)
    states = [u.variable.derivative.name for u in md.derivatives]
    shift = dict(x=north * c0 + east * s0, y=east * c0 - north * s0, z=down)
    for i, state in enumerate(states):
        if state in shift:
            assert carried_dx[i] - still_dx[i] == pytest.approx(shift[state], abs=1e-15), state
        else:
            assert carried_dx[i] == still_dx[i], state
    over_ground = dict(x_rate=shift["x"], y_rate=shift["y"], z_rate=down, north_rate=north, east_rate=east)
    for name in outputs:
        if name in over_ground:
            assert carried[name] - still[name] == pytest.approx(over_ground[name], abs=1e-15), name
        else:
            assert carried[name] == still[name], name


def test_a_uniform_constant_current_shifts_the_track_by_current_times_time(fmu):
    """Flown with and without a current (heading0 off north, a turning glider), the track moves by the
    current times the time and the flight through the water is the same, to within the integrator's
    tolerance: the position states enter Dormand-Prince's relative error scale, so the two flights take
    slightly different steps (measured with the default lateral added masses: at 1e-8 6.0e-10 in the
    heave momentum relative to its size, 1.4e-10 or less in the rest; at 1e-12 9.6e-12 rad/s in the roll
    rate P, 2.3e-12 or less in the rest: the difference shrinks with the tolerance, the integrator's)."""
    north, east, down = 0.12, -0.2, 0.01
    c0, s0 = math.cos(0.6), math.sin(0.6)
    for tolerance in (1e-8, 1e-12):
        params = dict(heading0=0.6, tolerance=tolerance)
        commands = dict(ballast_mass=lambda t: (2.2 if t < 300 else 0.56, 0.0), rudder_angle=0.2)
        still = flight(fmu, 600, 2.0, params, commands, OVER_GROUND + THROUGH_WATER)
        carried = flight(fmu, 600, 2.0, params, dict(commands, current_north=north, current_east=east,
                                                      current_down=down), OVER_GROUND + THROUGH_WATER)
        t = still["time"]
        shift = dict(north=north * t, east=east * t, x=(north * c0 + east * s0) * t, y=(east * c0 - north * s0) * t,
                     z=down * t)
        errors = [np.max(np.abs(carried[n] - still[n] - d)) for n, d in shift.items()]
        errors += [np.max(np.abs(carried[n] - still[n])) / max(1.0, np.max(np.abs(still[n]))) for n in THROUGH_WATER]
        # the rates of roll, the momentum's error through the small roll inertia about the CM, carry the most
        assert max(errors) < 50 * tolerance, (tolerance, errors)


def test_an_accelerating_current_carries_a_neutral_glider_and_tilts_its_pendulum(fmu):
    """In a water frame that accelerates at a, weight and buoyancy feel the apparent gravity g e_z - a.
    A neutrally buoyant glider with its CM at the CB is carried with the water (x = a t^2 / 2, at rest
    in it); with its CM below the CB it hangs along the apparent gravity: started pitched by
    -atan(a / g), at rest in the water, it stays so (any other pitch swings about it, undamped, since
    the hydrodynamics vanish at rest)."""
    a = 0.002
    level = dict(x_CB_h=0.0, z_CB_h=0.0, x_CB_tank_empty=0.0, x_CB_tank_full=0.0, U0=0.0, W0=0.0, theta0=0.0)
    current = dict(ballast_mass=NEUTRAL, current_north=ramp(0.0, a))
    r = flight(fmu, 200, 10.0, level, current, ("x", "y", "z", "speed", "theta"))
    np.testing.assert_allclose(r["x"], 0.5 * a * r["time"] ** 2, rtol=0, atol=1e-9)
    assert np.max(r["speed"]) < 1e-9 and np.max(np.abs(r["y"])) < 1e-12 and np.max(np.abs(r["theta"])) < 1e-12
    tilt = -math.atan(a / P["g"])
    # undamped, the pendulum keeps what error the integrator leaves: fly it tight
    hanging = flight(fmu, 600, 10.0, dict(level, z_CB_h=0.1, theta0=tilt, tolerance=1e-12), current,
                     ("theta", "speed"))
    assert np.max(np.abs(hanging["theta"] - tilt)) < 1e-10 and np.max(hanging["speed"]) < 1e-9
    swinging = flight(fmu, 600, 1.0, dict(level, z_CB_h=0.1, tolerance=1e-12), current, ("theta",))
    assert swinging["theta"].min() == pytest.approx(2 * tilt, rel=1e-2)  # from 0 to twice the tilt and back
    assert swinging["theta"].max() < 1e-9


@pytest.mark.parametrize("share", [0.0, 0.5, 1.0])
def test_a_current_crossed_in_space_pushes_only_what_its_pressure_gradient_share_says(fmu, share):
    """current_pressure_gradient s: the share of the current's rate that is the water's own acceleration, whose
    pressure gradient pushes the displaced volume too (1: a uniform current changing in time; 0: a steady current
    that varies in space, crossed by the glider). A neutrally buoyant glider at rest, its CM at the CB, without
    hydrodynamics, under a current ramped at a: over ground it moves s a t^2 / 2 and through the water it falls
    behind at (1 - s) a t (s = 0: Newton's first law, no force acts on it over ground). With an added mass m_a
    along the current, the water's share of the push is the glider's: x = (s + (1 - s) m_a / (M + m_a)) a t^2 / 2."""
    a = 0.002
    level = dict(NO_HYDRODYNAMICS, x_CB_h=0.0, z_CB_h=0.0, x_CB_tank_empty=0.0, x_CB_tank_full=0.0, U0=0.0, W0=0.0,
                 theta0=0.0, current_pressure_gradient=share)
    current = dict(ballast_mass=NEUTRAL, current_north=ramp(0.0, a))
    r = flight(fmu, 200, 10.0, level, current, ("x", "y", "z", "speed", "U", "theta"))
    t = r["time"]
    np.testing.assert_allclose(r["x"], share * 0.5 * a * t ** 2, rtol=0, atol=1e-9)
    np.testing.assert_allclose(r["U"], -(1.0 - share) * a * t, rtol=0, atol=1e-12)
    assert np.max(np.abs(r["y"])) < 1e-12 and np.max(np.abs(r["theta"])) < 1e-12 and np.max(np.abs(r["z"])) < 1e-9
    added = 20.0
    M = P["m_h"] + NEUTRAL
    dragged = flight(fmu, 200, 10.0, dict(level, added_mass_U=added), current, ("x",))
    np.testing.assert_allclose(dragged["x"], (share + (1.0 - share) * added / (M + added)) * 0.5 * a * t ** 2,
                               rtol=0, atol=1e-9)


def test_signs_nosed_down_it_dives_positive_rudder_turns_to_starboard_battery_roll_rolls_starboard_down(fmu):
    dive = flight(fmu, 30, 1.0, dict(theta0=-0.3, U0=0.3, W0=0.0), dict(ballast_mass=NEUTRAL), ("z", "x"))
    assert np.all(np.diff(dive["z"]) > 0) and dive["x"][-1] > 1.0
    turn = flight(fmu, 200, 5.0, {}, dict(ballast_mass=2.2, rudder_angle=0.2),
                  ("heading", "turn_rate", "y", "roll", "east"))
    assert np.all(turn["turn_rate"][1:] > 0) and 0 < turn["heading"][-1] < math.pi  # clockwise from north
    assert turn["y"][-1] > 1.0 and turn["east"][-1] > 1.0  # heading0 = 0: to starboard is east
    rolled = flight(fmu, 300, 5.0, dict(battery_mass=9.0, battery_z=0.05), dict(ballast_mass=2.2, battery_roll=0.3),
                    ("roll", "y_CB_CM", "turn_rate"))
    assert rolled["y_CB_CM"][-1] > 0 and rolled["roll"][-1] > 0.01  # the mass to starboard, starboard down
    # and it turns, the way harness/spiral.py's steady spiral (solved apart from the C code) turns: with the
    # default sway added mass its Munk moment outweighs the weathercock's, and it turns slowly to port
    # (radius 530 m); without it, to starboard (radius 1370 m)
    from harness.spiral import steady_spiral
    for added_mass_V in (P["added_mass_V"], 0.0):
        params = dict(battery_mass=9.0, battery_z=0.05, added_mass_V=added_mass_V)
        turning = flight(fmu, 300, 5.0, params, dict(ballast_mass=2.2, battery_roll=0.3), ("turn_rate",))["turn_rate"][-1]
        spiral = steady_spiral(2.2, 0.0, 0.3, params=params).turn_rate
        assert turning * spiral > 0 and abs(turning - spiral) < 0.05 * abs(spiral), (added_mass_V, turning, spiral)
    released = flight(fmu, 2, 0.1, dict(NO_HYDRODYNAMICS, roll0=0.1, U0=0.0, W0=0.0), dict(ballast_mass=NEUTRAL),
                      ("P", "roll"))
    assert released["P"][1] < 0 and released["roll"][1] < 0.1  # the CM below the CB rights it


def spiral_of_flight(r):
    """The steady turn the flight ends in, from its outputs (no current: through the water is over ground)."""
    e = r[-1]
    horizontal = math.hypot(e["north_rate"], e["east_rate"])
    return dict(speed=e["speed"], alpha=e["alpha"], side_slip=e["side_slip"], roll=e["roll"], pitch=e["theta"],
                turn_rate=e["turn_rate"], descent_rate=e["z_rate"], turn_radius=horizontal / abs(e["turn_rate"]))


SPIRAL_OUTPUTS = ("speed", "alpha", "side_slip", "roll", "theta", "turn_rate", "z_rate", "north_rate", "east_rate")


@pytest.mark.parametrize("ballast, rudder, roll, params", [
    (2.2, 0.2, 0.0, {}),
    (0.56, -0.3, 0.0, {}),
    (2.2, 0.0, 0.3, dict(battery_mass=9.0, battery_z=0.05)),
    (0.56, 0.0, -0.2, dict(battery_mass=9.0, battery_z=0.05, battery_position=-0.01)),
])
def test_a_long_flight_at_constant_commands_settles_onto_the_steady_spiral(fmu, ballast, rudder, roll, params):
    spiral = steady_spiral(ballast, rudder, roll, params)
    r = flight(fmu, 1500, 10.0, dict(params, tolerance=1e-10),
               dict(ballast_mass=ballast, rudder_angle=rudder, battery_roll=roll), SPIRAL_OUTPUTS)
    flown = spiral_of_flight(r)
    for name, value in flown.items():
        assert value == pytest.approx(getattr(spiral, name), rel=1e-6), (name, value, getattr(spiral, name))
    assert abs(flown["turn_rate"]) > 3e-4 and abs(flown["roll"]) > 5e-3  # a real turn


def test_small_turns_agree_with_the_first_order_turning_conditions():
    """Mahmoudian, Geisbert and Woolsey (2010) approximate the steady turn by a regular perturbation in
    the turn rate; turning_first_order writes its first order out by hand. The lateral quantities are odd
    in the rudder angle, so the first order's relative error falls as the angle squared."""
    for ballast in (2.2, 0.56):
        first = np.array(turning_first_order(ballast))
        errors = []
        for delta in (0.04, 0.02, 0.01):
            s = steady_spiral(ballast, delta)
            exact = np.array([s.body_velocity[1], s.roll, s.turn_rate]) / delta
            errors.append(np.max(np.abs(exact - first) / np.abs(first)))
        assert errors[-1] < 1e-3, errors
        assert errors[0] / errors[1] > 3.5 and errors[1] / errors[2] > 3.5, errors


LATERAL_STATES = ("roll", "momentum_V", "angular_momentum_CB_x", "angular_momentum_CB_z")


def fmu_lateral_eigenvalues(fmu, glide):
    """Eigenvalues of the lateral block (roll, P_V, H_P, H_R) of the FMU's own derivatives at a glide in
    the plane (model exchange, central differences): heading and y do not act back, and in the plane
    the longitudinal and lateral blocks are apart."""
    from ctypes import POINTER, c_double
    start = dict(theta0=glide.theta, U0=glide.speed * math.cos(glide.alpha), W0=glide.speed * math.sin(glide.alpha),
                 ballast_mass=glide.ballast_mass)
    model, md, vr = model_exchange_at(fmu, start, "lat")
    names = [u.variable.derivative.name for u in md.derivatives]
    n = len(names)
    x0 = np.zeros(n)
    model.getContinuousStates(x0.ctypes.data_as(POINTER(c_double)), n)
    keep = [names.index(s) for s in LATERAL_STATES]
    J = np.zeros((4, 4))
    for col, j in enumerate(keep):
        h = 1e-6 * max(1.0, abs(x0[j]))
        sides = []
        for sign in (1, -1):
            x = x0.copy()
            x[j] += sign * h
            model.setContinuousStates(x.ctypes.data_as(POINTER(c_double)), n)
            dx = np.zeros(n)
            model.getDerivatives(dx.ctypes.data_as(POINTER(c_double)), n)
            sides.append(dx[keep])
        J[:, col] = (sides[0] - sides[1]) / (2 * h)
    model.terminate()
    model.freeInstance()
    return np.sort_complex(np.linalg.eigvals(J))


def python_lateral_eigenvalues(glide):
    """The same from harness/spiral.py's momentum equations, written apart from the C code."""
    from harness.spiral import _params, attitude_and_momentum_rates, mass_matrix
    p = _params(None)
    mass = mass_matrix(p, glide.ballast_mass)
    U, W = glide.speed * math.cos(glide.alpha), glide.speed * math.sin(glide.alpha)
    momenta0 = mass[2] @ np.array([U, 0.0, W, 0.0, 0.0, 0.0])
    # the lateral unknowns: roll and the momenta along e2, about e1 and e3 (indices 1, 3, 5 of p, h)
    def rates(z):
        momenta = momenta0.copy()
        momenta[[1, 3, 5]] = z[1:]
        d = attitude_and_momentum_rates(p, mass, z[0], glide.theta, momenta)
        return np.array([d[0], d[2 + 1], d[2 + 3], d[2 + 5]])
    J = np.zeros((4, 4))
    for j in range(4):
        h = 1e-6
        e = np.zeros(4)
        e[j] = h
        J[:, j] = (rates(e) - rates(-e)) / (2 * h)
    return np.sort_complex(np.linalg.eigvals(J))


@pytest.mark.parametrize("ballast", [2.2, 0.56])
def test_the_default_gliders_lateral_modes_are_stable_and_those_of_the_equations(fmu, ballast):
    """Measured, default parameters: dive (2.2 kg) -6.61, -2.29 +- 4.02i, -1.30 per second; climb
    (0.56 kg) -1.61, -0.78 +- 4.74i, -0.56: laterally stable (the heading and y are neutral: a glider
    holds no heading by itself). Without the wings' added roll inertia and the hull's sway and yaw
    added mass the dive's fastest mode was -72.5 per second."""
    glide = steady_glide(ballast)
    flown, written = fmu_lateral_eigenvalues(fmu, glide), python_lateral_eigenvalues(glide)
    np.testing.assert_allclose(flown, written, rtol=1e-6)
    assert np.all(flown.real < 0), flown


def test_the_lateral_defaults_are_the_slender_body_and_strip_theory_of_the_papers_glider():
    """docs/three-dimensions.md derives them from Table 1: the hull a uniform solid cylinder of the
    hull's mass, displaced volume and pitch inertia (1.620 m long, 0.147 m across); its roll inertia
    m a^2 / 2 and yaw inertia equal to the pitch one; slender-body theory, the sway added mass
    rho pi a^2 per metre (rho v in all) and the yaw added inertia rho v L^2 / 12; strip theory for a
    Slocum-size wing pair (gliderflight's S = 0.1 m2, aspect ratio 7, each half from the hull outward),
    a flat plate's rho pi c^2 / 4 per metre of span at the arm s, integrated as s^2 ds."""
    from scipy.optimize import brentq
    m, v, I, rho = P["m_h"], P["v"], P["I_CM_h"], P["rho"]
    L = brentq(lambda L: m * (3 * v / (math.pi * L) + L * L) / 12 - I, 0.5, 3.0)
    a = math.sqrt(v / (math.pi * L))
    assert (round(L, 3), round(2 * a, 3)) == (1.620, 0.147)
    span = math.sqrt(7 * 0.1)
    chord = 0.1 / span
    wings = 2 * rho * math.pi * chord ** 2 / 4 * ((a + span / 2) ** 3 - a ** 3) / 3
    derived = dict(I_CM_h_roll=m * a * a / 2, I_CM_h_yaw=I, added_mass_V=rho * v, added_inertia_R=rho * v * L * L / 12,
                   added_inertia_P=wings)
    for name, value in derived.items():
        assert P[name] == pytest.approx(value, rel=2e-3), (name, P[name], value)
