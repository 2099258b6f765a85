"""An asymmetric glider: the lift's roll and yaw moments K_MR_alpha alpha V^2 and K_MY_alpha alpha V^2 (a twisted
wing, a wing or fin set at a small incidence). Both 0 by default: the symmetric glider of the paper, whose flight
stays in its plane bit for bit; either nonzero turns every flight out of it, a dive and a climb opposite ways."""

import math

import numpy as np
import pytest

from conftest import REPO, harness
from harness import fly, steady_glide
from harness.schedules import PaperSchedule
from harness.spiral import steady_spiral
from harness.trim import SPIRAL_STATES, spiral_stability
from test_three_d import LATERAL, SPIRAL_OUTPUTS, spiral_of_flight
from three_d import flight

DIVE, CLIMB = 2.2, 0.56


def test_zero_asymmetry_given_is_the_paper_hour_in_the_plane_bit_for_bit(fmu):
    """K_MR_alpha = K_MY_alpha = 0 set explicitly: the 2-D model's hour to the bit (tests/data/plane_reference.csv),
    every lateral output exactly 0 (the integrator confined to the plane, as with the defaults)."""
    reference = np.genfromtxt(REPO / "tests/data/plane_reference.csv", delimiter=",", names=True, skip_header=1)
    r = fly(PaperSchedule(), 3600.0, 1.0, params=dict(K_MR_alpha=0.0, K_MY_alpha=-0.0), fmu=fmu)[::10]
    for name in ("x", "z", "theta", "U", "W", "Q", "tank_mass"):
        np.testing.assert_array_equal(r[name], reference[name], err_msg=name)
    for name in LATERAL:
        assert np.all(r[name] == 0.0), name


@pytest.mark.parametrize("name", ["K_MR_alpha", "K_MY_alpha"])
def test_an_asymmetric_glider_started_in_the_plane_leaves_it(fmu, name):
    """Started on the glide in the plane (level, on its heading, no sway, roll or yaw), with the rudder amidships:
    a glider whose lift rolls or yaws it does not stay there (glider_in_plane must not confine it)."""
    glide = steady_glide(DIVE)
    start = dict(theta0=glide.theta, U0=glide.speed * math.cos(glide.alpha), W0=glide.speed * math.sin(glide.alpha),
                 z0=20.0)
    inputs = dict(ballast_mass=DIVE)
    names = ("roll", "yaw", "y", "z")
    symmetric = flight(fmu, 100, 10.0, start, inputs, names)
    assert np.all(symmetric["roll"] == 0.0) and np.all(symmetric["yaw"] == 0.0) and np.all(symmetric["y"] == 0.0)
    turned = flight(fmu, 100, 10.0, dict(start, **{name: 2.0}), inputs, names)
    assert abs(turned["roll"][-1]) > 1e-4 and abs(turned["yaw"][-1]) > 1e-4 and abs(turned["y"][-1]) > 1e-3
    np.testing.assert_allclose(turned["z"], symmetric["z"], rtol=1e-3)  # still the glide, to first order


@pytest.mark.parametrize("name, angle", [("K_MR_alpha", "roll"), ("K_MY_alpha", "turn_rate")])
def test_positive_asymmetry_rolls_and_turns_a_dive_one_way_and_a_climb_the_other(name, angle):
    """A positive coefficient acts along +e1 (starboard down) or +e3 (to starboard) at a positive angle of attack:
    the dive (alpha > 0) rolls starboard down or turns to starboard, the climb (alpha < 0) the other way; a
    negative coefficient mirrors both."""
    for sign in (1.0, -1.0):
        dive, climb = (steady_spiral(m, params={name: sign * 2.0}) for m in (DIVE, CLIMB))
        assert dive.alpha > 0 > climb.alpha
        assert sign * getattr(dive, angle) > 1e-5 and sign * getattr(climb, angle) < -1e-5, (sign, dive, climb)


@pytest.mark.parametrize("ballast, rudder, params", [
    (DIVE, 0.0, dict(K_MR_alpha=5.0)),
    (CLIMB, 0.0, dict(K_MY_alpha=-2.0)),
    (DIVE, 0.2, dict(K_MR_alpha=-4.0, K_MY_alpha=1.5)),
    (CLIMB, -0.3, dict(K_MR_alpha=3.0, K_MY_alpha=1.0)),
])
def test_the_asymmetric_spiral_is_an_equilibrium_of_the_fmus_own_derivatives(fmu, ballast, rudder, params):
    """harness/spiral.py's balances with the lift's moments, solved apart from the C code: the FMU's derivatives of
    the turn's states vanish there and its yaw rate is the spiral's turn rate; trim finds it stable."""
    from harness.engine import ModelExchange
    spiral = steady_spiral(ballast, rudder, params=params)
    assert abs(spiral.turn_rate) > 1e-5 and abs(spiral.roll) > 1e-5
    (U, V, W), (P, Q, R) = spiral.body_velocity, spiral.body_rates
    start = dict(params, roll0=spiral.roll, theta0=spiral.pitch, U0=U, V0=V, W0=W, P0=P, Q0=Q, R0=R, z0=5.0)
    with ModelExchange(fmu, start, dict(ballast_mass=ballast, rudder_angle=rudder)) as model:
        rates = dict(zip(model.fmu.states, model.derivatives()))
    assert max(abs(rates[name]) for name in SPIRAL_STATES) < 1e-14
    assert rates["yaw"] == pytest.approx(spiral.turn_rate, rel=1e-12)
    assert spiral_stability(spiral, params, fmu=fmu).stable


@pytest.mark.parametrize("ballast, params", [(DIVE, dict(K_MR_alpha=5.0, K_MY_alpha=-1.0)),
                                             (CLIMB, dict(K_MR_alpha=-5.0, K_MY_alpha=2.0))])
def test_a_long_flight_of_an_asymmetric_glider_settles_onto_its_spiral(fmu, ballast, params):
    """The rudder amidships, the battery unrolled: the glider turns by its asymmetry alone, onto the spiral."""
    spiral = steady_spiral(ballast, params=params)
    r = flight(fmu, 1500, 10.0, dict(params, tolerance=1e-10), dict(ballast_mass=ballast), SPIRAL_OUTPUTS)
    flown = spiral_of_flight(r)
    for name, value in flown.items():
        assert value == pytest.approx(getattr(spiral, name), rel=1e-6), (name, value, getattr(spiral, name))


def test_trim_of_an_asymmetric_glider_with_the_rudder_amidships_is_its_spiral(fmu):
    """trim reports the steady spiral, not the glide in the plane, when the glider's lift turns it."""
    run = harness("trim", "--ballast-mass", DIVE, "--param", "K_MY_alpha=-2")
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith("stable steady spiral (dive, turning to port")
    spiral = steady_spiral(DIVE, params=dict(K_MY_alpha=-2.0))
    line = next(line for line in run.stdout.splitlines() if line.strip().startswith("turn rate"))
    assert float(line.split()[2]) == pytest.approx(spiral.turn_rate, rel=1e-5)
