"""Steady glide from a root solve of the force and moment balances.

Independent of the C code: in a steady glide (Q = 0, constant ballast, tank at
rest) the body-frame momenta are constant and the gyroscopic terms vanish, so
the external forces of eq. (3.4) must balance:

    -(M - rho v) g sin(theta) - D cos(alpha) + L sin(alpha) = 0
     (M - rho v) g cos(theta) - D sin(alpha) - L cos(alpha) = 0
    -M g (z_CM sin(theta) + x_CM cos(theta)) - K_M alpha V^2 + (m_W - m_U) U W = 0

with D = (K_D0 + K_D alpha^2) V^2, L = K_alpha alpha V^2, U = V cos(alpha),
W = V sin(alpha); the last term is the Munk moment of unequal added masses
(zero in the paper's model).
"""

from dataclasses import dataclass, asdict

import numpy as np
from scipy.optimize import fsolve

from .fmu import parameter_defaults


@dataclass
class SteadyGlide:
    ballast_mass: float
    speed: float
    alpha: float
    theta: float
    glide_path_angle: float
    horizontal_speed: float
    vertical_speed: float  # positive down, like z
    residual: float

    def as_dict(self):
        return asdict(self)


def mass_properties(p, ballast_mass):
    x_tank = p["x_CB_tank_empty"] + (p["x_CB_tank_full"] - p["x_CB_tank_empty"]) * ballast_mass / p["tank_capacity"]
    M = p["m_h"] + ballast_mass
    # The battery is part of m_h at offset 0: an offset b (the battery_position input, held) moves m_b b.
    battery_moment = p.get("battery_mass", 0.0) * p.get("battery_position", 0.0)
    x_cm = (p["m_h"] * p["x_CB_h"] + ballast_mass * x_tank + battery_moment) / M
    z_cm = (p["m_h"] * p["z_CB_h"] + ballast_mass * p["z_CB_tank"]) / M
    return M, x_cm, z_cm


def balance(p, ballast_mass, speed, alpha, theta):
    M, x_cm, z_cm = mass_properties(p, ballast_mass)
    net_weight = (M - p["rho"] * p["v"]) * p["g"]
    V2 = speed * speed
    D = (p["K_D0"] + p["K_D"] * alpha * alpha) * V2
    L = p["K_alpha"] * alpha * V2
    return np.array([
        -net_weight * np.sin(theta) - D * np.cos(alpha) + L * np.sin(alpha),
        net_weight * np.cos(theta) - D * np.sin(alpha) - L * np.cos(alpha),
        -M * p["g"] * (z_cm * np.sin(theta) + x_cm * np.cos(theta)) - p["K_M"] * alpha * V2
        + (p["added_mass_W"] - p["added_mass_U"]) * V2 * np.cos(alpha) * np.sin(alpha),
    ])


def steady_glide(ballast_mass, params=None):
    """The steady glide at a constant ballast mass; raises ValueError if there is none."""
    p = parameter_defaults()
    p.update(params or {})
    M, _, _ = mass_properties(p, ballast_mass)
    net_weight = (M - p["rho"] * p["v"]) * p["g"]
    if abs(net_weight) < 1e-9:
        raise ValueError("the glider is neutrally buoyant: it has no steady glide (it hovers)")
    sign = np.sign(net_weight)  # heavy dives (alpha > 0, theta < 0), light climbs
    best = None
    for alpha0 in (0.05, 0.15, 0.3):
        guess = [0.3, sign * alpha0, -sign * 0.2]
        solution, _, ier, _ = fsolve(lambda s: balance(p, ballast_mass, *s), guess, full_output=True, xtol=1e-13)
        residual = float(np.max(np.abs(balance(p, ballast_mass, *solution))))
        if ier == 1 and solution[0] > 0 and (best is None or residual < best[1]):
            best = (solution, residual)
    if best is None or best[1] > 1e-8:
        raise ValueError(f"no steady glide found for ballast_mass = {ballast_mass} kg")
    (speed, alpha, theta), residual = best
    gamma = theta - alpha
    return SteadyGlide(ballast_mass=ballast_mass, speed=float(speed), alpha=float(alpha), theta=float(theta),
                       glide_path_angle=float(gamma), horizontal_speed=float(speed * np.cos(gamma)),
                       vertical_speed=float(-speed * np.sin(gamma)), residual=residual)
