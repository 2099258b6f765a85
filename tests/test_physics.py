"""Physical claims of the model, each checked against something the C code does not compute."""

import math

import numpy as np
import pytest

from harness import fly, parameter_defaults, steady_glide

NO_HYDRODYNAMICS = dict(K_D0=0.0, K_D=0.0, K_alpha=0.0, K_M=0.0, K_Q=0.0)
P = parameter_defaults()
NEUTRAL = P["rho"] * P["v"] - P["m_h"]  # water mass at which weight equals buoyancy


def constant(mass):
    return lambda t, outputs: mass


def test_momentum_is_conserved_without_external_force_while_ballast_changes(fmu):
    # Every offset non-zero, so that every coupling term of the mass matrix is exercised.
    params = dict(NO_HYDRODYNAMICS, g=0.0, x_CB_h=0.05, z_CB_tank=0.03, x_CB_tank_empty=-0.1,
                  x_CB_tank_full=0.2, Q0=0.1, added_mass_U=2.0, added_mass_W=20.0, added_inertia_Q=1.0)
    schedule = lambda t, o: 2.2 if t < 20 else (0.3 if t < 80 else 1.8)
    drifts = []
    for tolerance in (1e-8, 1e-10):
        r = fly(schedule, 150, 0.5, dict(params, tolerance=tolerance), fmu)
        # The ballast really moved, and the glider's velocity answered it.
        assert r["tank_mass"].max() - r["tank_mass"].min() > 1.5
        assert np.ptp(r["speed"]) > 0.01
        linear = math.hypot(r["momentum_x"][0], r["momentum_z"][0])
        lever = np.max(np.hypot(r["x"], r["z"]))
        drifts.append([np.max(np.abs(r[name] - r[name][0])) / scale for name, scale in
                       (("momentum_x", linear), ("momentum_z", linear), ("angular_momentum", linear * lever))])
    drifts = np.array(drifts)
    assert np.all(drifts[0] < 1e-7), drifts
    assert np.all(drifts[1] < drifts[0] / 10), drifts  # what drift there is, is the integrator's


def test_mechanical_energy_is_conserved_without_dissipation(fmu):
    params = dict(NO_HYDRODYNAMICS, x_CB_h=0.02, theta0=0.3, U0=0.2, W0=0.0,
                  added_mass_U=2.0, added_mass_W=20.0, added_inertia_Q=1.0)
    drifts = []
    for tolerance in (1e-8, 1e-10):
        r = fly(constant(1.5), 100, 0.5, dict(params, tolerance=tolerance), fmu)
        # It sinks, speeds up and pitches: energy moves between kinetic and potential.
        kinetic_scale = 0.5 * (P["m_h"] + 1.5) * np.max(r["speed"]) ** 2
        assert kinetic_scale > 500 and np.ptp(r["theta"]) > 0.5
        drifts.append(np.max(np.abs(r["mechanical_energy"] - r["mechanical_energy"][0])) / kinetic_scale)
    assert drifts[0] < 1e-7, drifts
    assert drifts[1] < drifts[0] / 10, drifts  # and the drift is the integrator's: it shrinks with the tolerance


def small_pitch_release(z_CB_h, stop_time, step=0.05):
    """Neutrally buoyant glider at rest, pitched 0.01 rad, no hydrodynamics, CM straight below/above the CB."""
    params = dict(NO_HYDRODYNAMICS, z_CB_h=z_CB_h, x_CB_h=0.0, x_CB_tank_empty=0.0, x_CB_tank_full=0.0,
                  theta0=0.01, U0=0.0, W0=0.0, Q0=0.0)
    return fly(constant(NEUTRAL), stop_time, step, params)


def test_centre_of_mass_below_the_buoyancy_centre_restores_pitch(fmu):
    below = small_pitch_release(+0.1, 10)
    assert below["Q"][1] < 0  # the nose-up pitch is pushed back down ...
    assert below["theta"].min() < -0.009  # ... and swings through level to the other side
    above = small_pitch_release(-0.1, 10)
    assert above["Q"][1] > 0 and above["theta"][-1] > 0.1  # CM above the CB: it capsizes


def test_pitch_pendulum_period_matches_the_rigid_body_formula(fmu):
    """Weight and buoyancy form a couple M g z_CM sin(theta) about the CM, so the small
    oscillation has period 2 pi sqrt(I_CM / (M g z_CM)), I_CM the inertia about the CM."""
    r = small_pitch_release(0.1, 60, step=0.01)
    m_h, m_t = P["m_h"], NEUTRAL
    M = m_h + m_t
    z_cm = m_h * 0.1 / M
    I_cm = P["I_CM_h"] + m_h * (0.1 - z_cm) ** 2 + m_t * z_cm ** 2
    expected = 2 * math.pi * math.sqrt(I_cm / (M * P["g"] * z_cm))
    theta, t = r["theta"], r["time"]
    crossings = []  # downward zero crossings, linearly interpolated
    for i in range(len(t) - 1):
        if theta[i] > 0 >= theta[i + 1]:
            crossings.append(t[i] + (t[i + 1] - t[i]) * theta[i] / (theta[i] - theta[i + 1]))
    periods = np.diff(crossings)
    assert len(periods) >= 3
    assert np.allclose(periods, expected, rtol=1e-4), (periods, expected)


@pytest.mark.parametrize("ballast,params", [
    (2.2, {}),
    (0.56, {}),
    (1.8, dict(x_CB_tank_empty=0.0, x_CB_tank_full=0.0)),  # Table 1 read literally: tank CM at the CB
    (0.9, dict(x_CB_h=-0.01, z_CB_tank=0.05)),
    (2.2, dict(added_mass_U=1.5, added_mass_W=25.0, added_inertia_Q=2.0)),  # with a Munk moment
])
def test_constant_ballast_converges_to_the_steady_glide_of_the_force_balance(fmu, ballast, params):
    trim = steady_glide(ballast, params)
    r = fly(constant(ballast), 1200, 1.0, dict(params, tolerance=1e-10), fmu)  # physics, not numerics
    end = r[-1]
    assert end["speed"] == pytest.approx(trim.speed, abs=1e-7)
    assert end["alpha"] == pytest.approx(trim.alpha, abs=1e-7)
    assert end["theta"] == pytest.approx(trim.theta, abs=1e-7)
    assert end["glide_path_angle"] == pytest.approx(trim.glide_path_angle, abs=1e-7)
    assert abs(end["Q"]) < 1e-9
    # heavy dives nose down, light climbs nose up with the default tank
    if not params:
        assert np.sign(trim.glide_path_angle) == np.sign(trim.theta) == -np.sign(ballast - NEUTRAL)


def test_tank_follows_the_command_at_the_pump_rate(fmu):
    r = fly(lambda t, o: 2.2 if t < 10 else 0.56, 80, 0.5, fmu=fmu)
    rate = np.diff(r["tank_mass"]) / 0.5
    assert rate.min() == pytest.approx(-P["pump_rate"], rel=1e-9)  # saturated in the middle of the change
    assert r["tank_mass"][-1] == pytest.approx(0.56, abs=1e-9)
    assert np.all(r["tank_mass"] >= 0.56 - 1e-12)  # first-order approach: no overshoot
    x_tank = P["x_CB_tank_empty"] + (P["x_CB_tank_full"] - P["x_CB_tank_empty"]) * r["tank_mass"] / P["tank_capacity"]
    np.testing.assert_allclose(r["x_CB_tank"], x_tank, atol=1e-12)


def test_net_buoyancy_sign(fmu):
    r = fly(lambda t, o: 2.2 if t < 100 else 0.56, 200, 1.0, fmu=fmu)
    assert r["net_buoyancy"][50] == pytest.approx((P["rho"] * P["v"] - P["m_h"] - 2.2) * P["g"], rel=1e-9)
    assert r["net_buoyancy"][50] < 0 < r["net_buoyancy"][-1]
