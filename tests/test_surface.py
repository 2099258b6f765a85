"""The sea surface: near surface_z the displaced volume shrinks over hull_height, so a glider floats."""

import math

import numpy as np
from scipy.optimize import brentq

from harness import fly, parameter_defaults
from harness.schedules import PaperSchedule, LIGHT

P = parameter_defaults()
NO_HYDRODYNAMICS = dict(K_D0=0.0, K_D=0.0, K_alpha=0.0, K_M=0.0, K_Q=0.0)


def constant(value):
    return lambda t, outputs: value


def floating_equilibrium(ballast_mass, surface_z, p=P):
    """Depth and pitch at rest: buoyancy rho v f(xi) equals the weight, f the quintic smoothstep of
    xi = (z - surface_z) / hull_height + 1/2, and the CM straight below the CB."""
    M = p["m_h"] + ballast_mass
    share = M / (p["rho"] * p["v"])
    xi = brentq(lambda x: x ** 3 * (10 - 15 * x + 6 * x ** 2) - share, 0.0, 1.0, xtol=1e-15)
    x_tank = p["x_CB_tank_empty"] + (p["x_CB_tank_full"] - p["x_CB_tank_empty"]) * ballast_mass / p["tank_capacity"]
    x_cm = (p["m_h"] * p["x_CB_h"] + ballast_mass * x_tank) / M
    z_cm = (p["m_h"] * p["z_CB_h"] + ballast_mass * p["z_CB_tank"]) / M
    return surface_z + p["hull_height"] * (xi - 0.5), -math.atan2(x_cm, z_cm)


def test_the_paper_flight_floats_at_a_surface_instead_of_flying_out_of_the_water(fmu):
    surface_z = -0.2
    free = fly(PaperSchedule(), 1000, 1.0, fmu=fmu)
    assert free["z"].min() < surface_z - P["hull_height"] / 2  # without a surface it leaves the water
    floating = fly(PaperSchedule(), 1000, 1.0, dict(surface_z=surface_z), fmu)
    # Deep, the flight is the paper's (far below the tolerance: the integrator's long steps through
    # a hold may reach the surface before the glider does, and choose their sizes by it; measured
    # 1.5e-10 m); near the surface the hull stays in the water and rises to the depth at which it floats.
    deep = floating["time"] < 400
    for name in ("x", "z", "theta", "speed"):
        np.testing.assert_allclose(floating[name][deep], free[name][deep], rtol=0, atol=1e-8, err_msg=name)
    assert floating["displaced_volume"].min() > 0.9 * P["v"]
    z_rest, _ = floating_equilibrium(LIGHT, surface_z)
    # Not quite settled in the half-minute before the pump turns it heavy again: rising to z_rest.
    assert z_rest <= floating["z"].min() < z_rest + 5e-3, (floating["z"].min(), z_rest)


def test_a_light_glider_comes_to_rest_at_the_floating_equilibrium(fmu):
    surface_z = -3.0
    r = fly(constant(LIGHT), 1500, 1.0, dict(surface_z=surface_z), fmu)
    z_rest, theta_rest = floating_equilibrium(LIGHT, surface_z)
    assert r["z"][0] - z_rest > 2.5  # it came up from below
    assert abs(r["z"][-1] - z_rest) < 1e-5, (r["z"][-1], z_rest)
    assert abs(r["theta"][-1] - theta_rest) < 1e-5, (r["theta"][-1], theta_rest)
    assert np.max(np.abs(r["z_rate"][-100:])) < 1e-4
    assert abs(r["net_buoyancy"][-1]) < 1e-3  # N: buoyancy of what is under water holds the weight


def test_energy_is_conserved_while_bobbing_through_the_surface(fmu):
    params = dict(NO_HYDRODYNAMICS, surface_z=-1.0, theta0=0.0, U0=0.0, W0=0.0)
    drifts = []
    for tolerance in (1e-8, 1e-10):
        r = fly(constant(LIGHT), 60, 0.1, dict(params, tolerance=tolerance), fmu)
        assert np.ptp(r["displaced_volume"]) > 0.1 * P["v"]  # it really went through the surface
        scale = 0.5 * (P["m_h"] + LIGHT) * np.max(r["speed"]) ** 2
        drifts.append(np.max(np.abs(r["mechanical_energy"] - r["mechanical_energy"][0])) / scale)
    assert drifts[0] < 1e-5, drifts
    assert drifts[1] < drifts[0] / 10, drifts  # the integrator's drift: the surface force is conservative


def test_density_offset_is_water_of_that_much_higher_density(fmu):
    denser = fly(constant(2.2), 300, 1.0, dict(density_offset=10.0), fmu)
    same = fly(constant(2.2), 300, 1.0, dict(rho=P["rho"] + 10.0), fmu)
    for name in ("z", "theta", "speed", "net_buoyancy", "mechanical_energy"):
        np.testing.assert_allclose(denser[name], same[name], rtol=1e-12, atol=1e-12, err_msg=name)
    paper = fly(constant(2.2), 300, 1.0, fmu=fmu)
    assert denser["z"][-1] < paper["z"][-1] - 1.0  # 0.27 kg more buoyancy: it sinks less
