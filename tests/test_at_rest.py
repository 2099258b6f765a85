"""A glider at rest: the rate dampings that remain there (K_P_linear, K_Q_linear, K_R_linear: the power they take,
the steady spiral with them) and the hull's buoyancy spread along its length at the surface (hull_length: the
floating equilibrium solved apart from the C code, energy conserved while it bobs and pitches through the
waterline)."""

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import fsolve

from harness.engine import ModelExchange
from harness.spiral import steady_spiral
from harness.fmu import parameter_defaults
from test_three_d import SPIRAL_OUTPUTS, spiral_of_flight
from three_d import NO_HYDRODYNAMICS, flight

LINEAR = dict(K_P_linear=0.8, K_Q_linear=3.0, K_R_linear=1.5)


def test_the_linear_dampings_take_exactly_their_power(fmu):
    """With no other dissipation, d(energy)/dt = -(K_P_linear P^2 + K_Q_linear Q^2 + K_R_linear R^2): the energy
    lost between two points is the integral of that power (a fine trapezoid), while the glider rolls, pitches and
    yaws without any hydrodynamics."""
    params = dict(NO_HYDRODYNAMICS, **LINEAR, x_CB_h=0.02, battery_mass=9.0, battery_x=0.1, battery_z=0.04,
                  battery_position=0.03, battery_roll=0.3, added_mass_U=2.0, added_mass_V=15.0, added_mass_W=20.0,
                  added_inertia_P=0.3, added_inertia_Q=1.0, added_inertia_R=1.5, theta0=0.3, roll0=0.4, U0=0.2,
                  W0=0.0, P0=0.3, R0=0.1, tolerance=1e-11)
    r = flight(fmu, 60, 0.01, params, None, ("mechanical_energy", "P", "Q", "R", "roll", "yaw"))
    power = LINEAR["K_P_linear"] * r["P"] ** 2 + LINEAR["K_Q_linear"] * r["Q"] ** 2 + LINEAR["K_R_linear"] * r["R"] ** 2
    lost = r["mechanical_energy"][0] - r["mechanical_energy"]
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(r["time"]))])
    assert lost[-1] > 0.05 and np.ptp(r["roll"]) > 0.3 and np.ptp(r["yaw"]) > 0.3  # it damps a real motion
    assert np.max(np.abs(lost - integral)) < 1e-4 * lost[-1], np.max(np.abs(lost - integral)) / lost[-1]
    again = flight(fmu, 60, 0.5, dict(params, K_P_linear=0.0, K_Q_linear=0.0, K_R_linear=0.0), None,
                   ("mechanical_energy",))
    assert np.ptp(again["mechanical_energy"]) < 1e-7 * lost[-1] * 1e3  # without them nothing is lost


@pytest.mark.parametrize("ballast, rudder", [(2.2, 0.2), (0.56, -0.3)])
def test_the_spiral_with_linear_damping_is_the_flights(fmu, ballast, rudder):
    """harness/spiral.py's balances take the linear dampings as the FMU does: a long flight settles onto them."""
    spiral = steady_spiral(ballast, rudder, 0.0, LINEAR)
    plain = steady_spiral(ballast, rudder, 0.0)
    assert abs(spiral.turn_rate) < 0.99 * abs(plain.turn_rate)  # the damping slows the turn
    r = flight(fmu, 1500, 10.0, dict(LINEAR, tolerance=1e-10), dict(ballast_mass=ballast, rudder_angle=rudder),
               SPIRAL_OUTPUTS)
    for name, value in spiral_of_flight(r).items():
        assert value == pytest.approx(getattr(spiral, name), rel=1e-6), name


# the shallow Slocum's hull at the surface, its pump out: light, floating; its battery forward pitches it nose down
AFLOAT = dict(surface_z=0.0, hull_height=0.213, hull_length=1.5, x_CB_h=0.004, z_CB_h=0.006, m_h=51.3,
              v=0.0515, battery_mass=9.0)


def smooth(xi):
    xi = min(max(xi, 0.0), 1.0)
    return xi ** 3 * (10 - 15 * xi + 6 * xi ** 2)


def floating(p, tank):
    """(z, theta) where a glider at rest floats: weight = buoyancy of its sections (each immersed at its own depth)
    and the weight's moment about the CB = the buoyancy's, solved with quadrature (not the FMU's closed form)."""
    L, h, M = p["hull_length"], p["hull_height"], p["m_h"] + tank
    x_cm = (p["m_h"] * p["x_CB_h"] + tank * p["x_CB_tank_empty"]) / M  # tank at x_CB_tank_empty = x_CB_tank_full
    z_cm = p["m_h"] * p["z_CB_h"] / M

    def balances(u):
        z, theta = u
        f = lambda s: smooth((z - s * math.sin(theta) - p["surface_z"]) / h + 0.5)  # noqa: E731
        fraction = quad(f, -L / 2, L / 2, epsabs=1e-13, epsrel=1e-12, points=[0.0])[0] / L
        arm = quad(lambda s: s * f(s), -L / 2, L / 2, epsabs=1e-13, epsrel=1e-12)[0] / L
        weight = M - p["rho"] * p["v"] * fraction
        moment = -M * (z_cm * math.sin(theta) + x_cm * math.cos(theta)) + p["rho"] * p["v"] * arm * math.cos(theta)
        return [weight, moment]
    return fsolve(balances, [0.0, -0.05], xtol=1e-13)


@pytest.mark.parametrize("tank, x_cb_h", [(0.5, 0.004), (1.2, -0.01)])
def test_a_hull_at_the_surface_floats_where_its_sections_balance_it(fmu, tank, x_cb_h):
    """At the floating position solved above the FMU's derivatives vanish (model exchange); the point law
    (hull_length 0) would not hold it there: it pitches until its CM is under the CB."""
    p = dict(parameter_defaults(), **dict(AFLOAT, x_CB_h=x_cb_h), x_CB_tank_empty=0.6, x_CB_tank_full=0.6)
    z, theta = floating(p, tank)
    assert -0.1 < z < 0.25 and 0.002 < abs(theta) < 0.3  # in the waterline, pitched a little
    start = dict(p, z0=z, theta0=theta, U0=0.0, W0=0.0, Q0=0.0)
    scale = (p["m_h"] + tank) * p["g"]
    with ModelExchange(fmu, start, {"ballast_mass": tank}) as model:
        rates = dict(zip(model.fmu.states, model.derivatives()))
    for name in ("momentum_U", "momentum_W", "angular_momentum_CB"):
        assert abs(rates[name]) < 1e-9 * scale, (name, rates[name])
    with ModelExchange(fmu, dict(start, hull_length=0.0), {"ballast_mass": tank}) as model:
        point = dict(zip(model.fmu.states, model.derivatives()))
    assert abs(point["angular_momentum_CB"]) > 1e-3 * scale


def test_energy_is_conserved_while_a_long_hull_bobs_and_pitches_through_the_waterline(fmu):
    params = dict(NO_HYDRODYNAMICS, **AFLOAT, x_CB_tank_empty=0.6, x_CB_tank_full=0.6, z0=0.2, theta0=0.35, U0=0.0,
                  W0=-0.8, Q0=0.3, roll0=0.1, P0=0.05, R0=0.02)
    drifts = []
    for tolerance in (1e-9, 1e-11):
        r = flight(fmu, 40, 0.05, dict(params, tolerance=tolerance), dict(ballast_mass=0.8),
                   ("mechanical_energy", "displaced_volume", "theta", "z", "speed"))
        assert np.ptp(r["displaced_volume"]) > 0.3 * params["v"] and np.ptp(r["theta"]) > 0.2  # through the waterline
        scale = 0.5 * (params["m_h"] + 0.8) * 0.8 ** 2
        drifts.append(np.max(np.abs(r["mechanical_energy"] - r["mechanical_energy"][0])) / scale)
    assert drifts[0] < 1e-6 and drifts[1] < drifts[0] / 10, drifts


@pytest.mark.parametrize("hull_height", [0.213, 1e-2, 1e-3, 1e-4, 1e-5])
def test_the_spread_buoyancy_keeps_its_digits_in_a_thin_surface_layer(fmu, hull_height):
    """The buoyancy and its moment of a 1.5 m hull pitched through the waterline, from the FMU's derivatives at
    rest (weight less buoyancy along z, and the moment about the CB), against quadrature over its sections, for a
    surface layer from the hull's height down to 10 microns. Integrated about the CB's own xi (thousands of layer
    heights away from the layer), the layer's polynomials once lost every digit: at 1e-4 m a negative volume."""
    tank, z, theta = 0.5, 0.1, 0.4
    p = dict(parameter_defaults(), **dict(AFLOAT, hull_height=hull_height), x_CB_tank_empty=0.6, x_CB_tank_full=0.6)
    L, M = p["hull_length"], p["m_h"] + tank
    waterline = (z - p["surface_z"]) / math.sin(theta)  # the section in the middle of the layer
    edges = [waterline - hull_height / (2 * math.sin(theta)), waterline, waterline + hull_height / (2 * math.sin(theta))]
    f = lambda s: smooth((z - s * math.sin(theta) - p["surface_z"]) / hull_height + 0.5)  # noqa: E731
    fraction = quad(f, -L / 2, L / 2, points=edges, epsabs=1e-14, epsrel=1e-13, limit=200)[0] / L
    arm = quad(lambda s: s * f(s), -L / 2, L / 2, points=edges, epsabs=1e-14, epsrel=1e-13, limit=200)[0] / L
    assert 0.3 < fraction < 0.9  # through the waterline
    x_cm = (p["m_h"] * p["x_CB_h"] + tank * p["x_CB_tank_empty"]) / M
    z_cm = p["m_h"] * p["z_CB_h"] / M
    start = dict(p, z0=z, theta0=theta, U0=0.0, W0=0.0, Q0=0.0)
    with ModelExchange(fmu, start, {"ballast_mass": tank}) as model:
        rates = dict(zip(model.fmu.states, model.derivatives()))
    g, buoyancy = p["g"], p["rho"] * p["v"]
    assert rates["momentum_W"] == pytest.approx((M - buoyancy * fraction) * g * math.cos(theta), rel=1e-11, abs=1e-11)
    moment = -M * g * (z_cm * math.sin(theta) + x_cm * math.cos(theta)) + buoyancy * g * arm * math.cos(theta)
    assert rates["angular_momentum_CB"] == pytest.approx(moment, rel=1e-10, abs=1e-11)
