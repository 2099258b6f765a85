"""Steady glides from a root solve of the force and moment balances, and their stability.

Independent of the C code: in a steady glide (Q = 0, constant ballast, tank at
rest) the body-frame momenta are constant and the gyroscopic terms vanish, so
the external forces of eq. (3.4) must balance:

    -(M - rho v) g sin(theta) - D cos(alpha) + L sin(alpha) = 0
     (M - rho v) g cos(theta) - D sin(alpha) - L cos(alpha) = 0
    -M g (z_CM sin(theta) + x_CM cos(theta)) - K_M alpha V^2 + (m_W - m_U) U W = 0

with D = (K_D0 + K_D alpha^2) V^2, L = K_alpha alpha V^2, U = V cos(alpha),
W = V sin(alpha), rho the water's density (the parameter rho plus the held input
density_offset); the last term is the Munk moment of unequal added masses (zero
in the paper's model).

For a given alpha the two force balances fix V^2 and theta, so a glide is a root
of the moment balance in alpha alone. The lift and drag laws are small-angle
fits, so only roots with |alpha| <= ALPHA_RANGE count (steady_glides gives every
one). The balances may have more than one there: a glider can also glide upside
down, or at another angle of attack. Which of them the glider settles into comes
from the eigenvalues of the motion linearized about each (trim: the FMU's own
right-hand side, model exchange, central differences, at a depth clear of the
sea surface): the stable upright root, else a stable one, else none.
"""

import functools
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from .errors import HarnessError, UsageError
from .fmu import DEFAULT_FMU, parameter_defaults
from .validate import number

ALPHA_RANGE = math.radians(20.0)  # rad: where a linear lift and a quadratic drag law can hold (a hull stalls beyond)
GRID = 2001  # angles of attack where the moment balance is evaluated to bracket its roots
CLEARANCE = 1.0  # hull heights below the sea surface where a glide is linearized (fully under water from 0.5)


class NoTrim(HarnessError):
    """The balances have no root in the range the lift model covers, or none the glider settles into."""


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

    @property
    def upside_down(self):
        return abs(math.remainder(self.theta, 2 * math.pi)) > math.pi / 2

    @property
    def kind(self):
        return "dive" if self.vertical_speed > 0 else "climb"


def water_density(p):
    """The water's density: the parameter rho and the held input density_offset (uniform water)."""
    return p["rho"] + p.get("density_offset", 0.0)


def mass_properties(p, ballast_mass):
    """Total mass and the CM's position from the CB (x forward, z down) of hull plus tank water.
    The one place the harness computes them (trim's balances and everything built on them)."""
    capacity = p["tank_capacity"]
    fill = ballast_mass / capacity if capacity > 0 else 0.0
    x_tank = p["x_CB_tank_empty"] + (p["x_CB_tank_full"] - p["x_CB_tank_empty"]) * fill
    M = p["m_h"] + ballast_mass
    # The battery is part of m_h at offset 0: an offset b (the battery_position input, held) moves m_b b.
    battery_moment = p.get("battery_mass", 0.0) * p.get("battery_position", 0.0)
    x_cm = (p["m_h"] * p["x_CB_h"] + ballast_mass * x_tank + battery_moment) / M
    z_cm = (p["m_h"] * p["z_CB_h"] + ballast_mass * p["z_CB_tank"]) / M
    return M, x_cm, z_cm


def net_weight(p, ballast_mass):
    """Weight less buoyancy, N (positive: the glider sinks)."""
    return (p["m_h"] + ballast_mass - water_density(p) * p["v"]) * p["g"]


def balance(p, ballast_mass, speed, alpha, theta):
    """The residuals of the two force balances and the moment balance (arrays of alpha and theta work too)."""
    M, x_cm, z_cm = mass_properties(p, ballast_mass)
    weight = net_weight(p, ballast_mass)
    V2 = speed * speed
    D = (p["K_D0"] + p["K_D"] * alpha * alpha) * V2
    L = p["K_alpha"] * alpha * V2
    return np.array([
        -weight * np.sin(theta) - D * np.cos(alpha) + L * np.sin(alpha),
        weight * np.cos(theta) - D * np.sin(alpha) - L * np.cos(alpha),
        -M * p["g"] * (z_cm * np.sin(theta) + x_cm * np.cos(theta)) - p["K_M"] * alpha * V2
        + (p["added_mass_W"] - p["added_mass_U"]) * V2 * np.cos(alpha) * np.sin(alpha),
    ])


def _force_balance(p, weight, alpha):
    """(V^2, theta) that balance the two forces at this alpha (or array of them)."""
    cd = p["K_D0"] + p["K_D"] * alpha * alpha
    cl = p["K_alpha"] * alpha
    a = -cd * np.cos(alpha) + cl * np.sin(alpha)  # W sin(theta) = V^2 a
    b = cd * np.sin(alpha) + cl * np.cos(alpha)   # W cos(theta) = V^2 b
    s = np.sign(weight)
    theta = np.arctan2(s * a, s * b)
    with np.errstate(divide="ignore", invalid="ignore"):
        v2 = abs(weight) / np.hypot(a, b)
    return v2, theta


def _parameters(params):
    p = parameter_defaults()
    p.update(params or {})
    return p


def steady_glides(ballast_mass, params=None):
    """Every steady glide at a constant ballast mass with |alpha| <= ALPHA_RANGE, the gentlest first
    (none: an empty list). UsageError for a mass the tank cannot hold, NoTrim for a glider that hovers."""
    p = _parameters(params)
    ballast_mass = float(ballast_mass) + 0.0  # -0.0 is 0
    if not (math.isfinite(ballast_mass) and 0 <= ballast_mass <= p["tank_capacity"]):
        raise UsageError(f"ballast_mass {number(ballast_mass)} kg is outside [0, tank_capacity = "
                         f"{number(p['tank_capacity'])} kg]")
    weight = net_weight(p, ballast_mass)
    if abs(weight) < 1e-9:
        raise NoTrim("the glider is neutrally buoyant: it has no steady glide (it hovers)")

    def moment(alpha):
        v2, theta = _force_balance(p, weight, alpha)
        return balance(p, ballast_mass, np.sqrt(v2), alpha, theta)[2]

    grid = np.linspace(-ALPHA_RANGE, ALPHA_RANGE, GRID)
    grid = grid[grid != 0.0]  # with K_D0 = 0 the forces vanish there
    with np.errstate(invalid="ignore", over="ignore"):
        values = moment(grid)
    glides = []
    for i in np.flatnonzero(np.sign(values[:-1]) * np.sign(values[1:]) <= 0):
        if not (np.isfinite(values[i]) and np.isfinite(values[i + 1])):
            continue
        alpha = brentq(lambda a: float(moment(a)), grid[i], grid[i + 1], xtol=1e-15, rtol=4 * np.finfo(float).eps)
        v2, theta = _force_balance(p, weight, alpha)
        speed = math.sqrt(v2)
        residual = float(np.max(np.abs(balance(p, ballast_mass, speed, alpha, theta))))
        if not (np.isfinite(speed) and speed > 0 and residual < 1e-8 * max(1.0, abs(weight))):
            continue  # a jump of theta across +-pi is no root
        gamma = theta - alpha
        glide = SteadyGlide(ballast_mass=ballast_mass, speed=float(speed), alpha=float(alpha), theta=float(theta),
                            glide_path_angle=float(gamma), horizontal_speed=float(speed * np.cos(gamma)),
                            vertical_speed=float(-speed * np.sin(gamma)), residual=residual)
        if not any(abs(g.alpha - glide.alpha) < 1e-12 for g in glides):  # a root on a grid point is found twice
            glides.append(glide)
    return sorted(glides, key=lambda g: abs(g.alpha))


@dataclass
class Stability:
    eigenvalues: list  # of the pitch, surge and heave motion (states theta and the three momenta)

    @property
    def stable(self):
        return all(e.real < 0 for e in self.eigenvalues)

    def describe(self):
        return ", ".join(f"{e.real:+.4g}{e.imag:+.4g}j" if abs(e.imag) > 0 else f"{e.real:+.4g}"
                         for e in self.eigenvalues) + " 1/s"


def linearization_depth(params=None):
    """Where a glide is linearized: z0, or deeper where that is not clear of the sea surface (the balances
    hold for a hull under water; at the waterline its buoyancy changes with depth): a hull height and half
    the hull's length (hull_length, over which its buoyancy is spread at the surface) below it."""
    p = _parameters(params)
    return max(p["z0"], p["surface_z"] + CLEARANCE * p["hull_height"] + 0.5 * p.get("hull_length", 0.0))


PLANE_STATES = ("theta", "momentum_U", "momentum_W", "angular_momentum_CB", "battery_offset")
# A steady spiral's: every state but the position, the heading (neither acts back under water in uniform
# water) and the tank (at rest at its command): constant in the body frame through the turn
SPIRAL_STATES = ("roll", "theta", "momentum_U", "momentum_V", "momentum_W", "angular_momentum_CB_x",
                 "angular_momentum_CB", "angular_momentum_CB_z", "battery_offset", "battery_roll_angle")
STEERING = ("rudder_angle", "battery_roll")  # the held inputs that turn the glider out of its plane
ASYMMETRY = ("K_MR_alpha", "K_MY_alpha")  # and the parameters that turn it with the rudder amidships (the lift's moments)


def turns(params):
    """Whether the glider of params (with its held commands) leaves the vertical plane: a rudder or battery roll,
    or an asymmetric glider (harness.spiral.steady_spiral is then its steady motion)."""
    return any(float((params or {}).get(name, 0.0)) != 0.0 for name in STEERING + ASYMMETRY)


def plane_params(params):
    """params without the rudder and the battery roll: the glider in its vertical plane."""
    return {k: v for k, v in (params or {}).items() if k not in STEERING}


def _stability(start, inputs, keep, fmu, what):
    """Eigenvalues of the FMU's own derivatives (model exchange, central differences) at the state its start
    values give, kept to the states `keep` (the others do not act back on them)."""
    from .engine import ModelExchange
    with ModelExchange(fmu, start, inputs, what=what) as model:
        x0 = model.states()
        n = len(x0)
        jacobian = np.zeros((n, n))
        for j in range(n):
            h = 1e-6 * max(1.0, abs(x0[j]))
            columns = []
            for sign in (1, -1):
                x = x0.copy()
                x[j] += sign * h
                columns.append(model.derivatives(x))
            jacobian[:, j] = (columns[0] - columns[1]) / (2 * h)
    index = [i for i, name in enumerate(model.fmu.states) if name in keep]
    return Stability(sorted(np.linalg.eigvals(jacobian[np.ix_(index, index)]).tolist(), key=lambda e: (e.real, e.imag)))


def linear_stability(glide, params=None, fmu=DEFAULT_FMU):
    """Eigenvalues of the glider's motion linearized about the steady glide, from the FMU's own
    derivatives (model exchange) at linearization_depth (held inputs among the params are set with them).
    x and z do not act back on the motion under water and the tank is at rest, so the block of theta, the
    momenta and the battery's offset decides: stable when every real part is negative."""
    start = plane_params(params)
    # every start value of the motion the glide's (a user's roll0 or V0 would linearize another state)
    start.update(theta0=glide.theta, U0=glide.speed * math.cos(glide.alpha),
                 W0=glide.speed * math.sin(glide.alpha), Q0=0.0, z0=linearization_depth(params),
                 roll0=0.0, V0=0.0, P0=0.0, R0=0.0)
    # the vertical plane's motion: the third dimension's states do not act on it to first order about a
    # glide in the plane (the 3-D glider's lateral modes are apart: tests/test_three_d.py)
    return _stability(start, {"ballast_mass": glide.ballast_mass}, PLANE_STATES, fmu,
                      "the FMU could not linearize the glide")


def spiral_stability(spiral, params=None, fmu=DEFAULT_FMU):
    """Eigenvalues of the glider's motion linearized about a steady spiral (harness.spiral.SteadySpiral), from
    the FMU's own derivatives at linearization_depth, started at the spiral's attitude, body velocities and
    rates with its commands: the block of SPIRAL_STATES, coupled in a turn, decides."""
    start = plane_params(params)
    (U, V, W), (P, Q, R) = spiral.body_velocity, spiral.body_rates
    start.update(roll0=spiral.roll, theta0=spiral.pitch, U0=U, V0=V, W0=W, P0=P, Q0=Q, R0=R,
                 z0=linearization_depth(params))
    inputs = dict(ballast_mass=spiral.ballast_mass, rudder_angle=spiral.rudder_angle, battery_roll=spiral.battery_roll)
    return _stability(start, inputs, SPIRAL_STATES, fmu, "the FMU could not linearize the spiral")


@dataclass
class Trim:
    """Every steady glide at a ballast mass with its stability, and the one the glider settles into."""
    ballast_mass: float
    roots: list = field(default_factory=list)  # [(SteadyGlide, Stability)], the gentlest first
    depth: float = 0.0  # m: where the roots were linearized

    @property
    def glide(self):
        """The stable upright root, else a stable one (a capsized glider flies upside down), else None."""
        stable = [g for g, s in self.roots if s.stable]
        upright = [g for g in stable if not g.upside_down]
        return (upright or stable or [None])[0]

    def stability(self, glide):
        return next(s for g, s in self.roots if g is glide)


def trim(ballast_mass, params=None, fmu=DEFAULT_FMU):
    """Trim: every steady glide at the ballast mass and its stability (NoTrim when there is none)."""
    from .fmu import require_fmu
    params = dict(params or {})
    fmu = Path(require_fmu(fmu))
    return _trim(float(ballast_mass) + 0.0, tuple(sorted(params.items())), str(fmu), fmu.stat().st_mtime_ns)


@functools.lru_cache(maxsize=256)
def _trim(ballast_mass, params, fmu, mtime):
    params = dict(params)
    glides = steady_glides(ballast_mass, params)
    if not glides:
        raise NoTrim(f"no steady glide at ballast_mass = {number(ballast_mass)} kg with |angle of attack| <= "
                     f"{math.degrees(ALPHA_RANGE):g} deg, the range the lift and drag laws cover")
    return Trim(ballast_mass, [(g, linear_stability(g, params, fmu)) for g in glides], linearization_depth(params))


def steady_glide(ballast_mass, params=None, fmu=DEFAULT_FMU):
    """The steady glide the glider settles into at a constant ballast mass (Trim.glide). UsageError for a
    mass the tank cannot hold, NoTrim when the balances have no root or none is stable."""
    found = trim(ballast_mass, params, fmu)
    if found.glide is None:
        raise NoTrim(f"no stable steady glide at ballast_mass = {number(ballast_mass)} kg: the balances' "
                     f"{len(found.roots)} root(s) with |angle of attack| <= {math.degrees(ALPHA_RANGE):g} deg "
                     f"are unstable (see trim)")
    return found.glide


def steady_state(ballast_mass, params=None, fmu=DEFAULT_FMU):
    """The steady motion at a constant ballast mass with the commands held among params: the steady glide
    in the plane (steady_glide) with the rudder amidships, the battery unrolled and a symmetric glider, else the
    steady spiral
    (harness.spiral.steady_spiral at the held rudder_angle and battery_roll), which has the glide's names
    (speed, alpha, theta, glide_path_angle)."""
    params = dict(params or {})
    rudder, roll = (float(params.get(name, 0.0)) for name in STEERING)
    if not turns(params):
        return steady_glide(ballast_mass, params, fmu)
    from .fmu import require_fmu
    fmu = Path(require_fmu(fmu))
    return _steady_spiral(float(ballast_mass) + 0.0, rudder, roll, tuple(sorted(plane_params(params).items())),
                          str(fmu), fmu.stat().st_mtime_ns)


@functools.lru_cache(maxsize=256)
def _steady_spiral(ballast_mass, rudder, roll, params, fmu, mtime):
    from .spiral import steady_spiral
    return steady_spiral(ballast_mass, rudder, roll, dict(params), fmu)
