"""Steady spiral from a root solve of the 3-D force and moment balances, independently of the C code.

In a steady turn the body velocities v = (U, V, W) and rates omega = (P, Q, R) are constant in the
body frame, the roll and the pitch are constant and the glider turns about the vertical at the
rate Omega, so omega = Omega R^T e_z = Omega (-sin theta, sin phi cos theta, cos phi cos theta).
The body momenta p = M v + omega x c and h = c x v + J omega (the 6x6 mass matrix of hull, tank water
and battery, with the added masses) are constant, so the momentum equations
p' = p x omega + F and h' = h x omega + p x v + M (docs/three-dimensions.md) become six balances

    0 = p x omega + F(v, omega, phi, theta),    0 = h x omega + p x v + M(v, omega, phi, theta)

in six unknowns (U, V, W, phi, theta, Omega) for a given ballast mass, rudder angle and battery roll.
The forces are built here as the documentation writes them, from the flow frame's rotation
R_BC(alpha, beta): drag, side force, lift and the rudder's lift in the flow frame, the moments in the
body frame, weight at the CM and buoyancy at the CB.

The root is continued from the steady glide in the vertical plane (harness.trim.steady_glide, Omega
= 0) in small steps of the rudder and the roll. turning_first_order solves the same balances to first
order in the turn (a regular perturbation in the turn rate, as Mahmoudian, Geisbert and Woolsey 2010
approximate the turning conditions), by hand-derived linear equations: an independent estimate for
small turns.
"""

import math
from dataclasses import asdict, dataclass

import numpy as np
from scipy.optimize import root

from .errors import HarnessError
from .fmu import DEFAULT_FMU, parameter_defaults
from .trim import plane_params, steady_glide, water_density

CONTINUATION_STEPS = 8  # rudder, roll and asymmetry reached in this many steps from the glide in the plane
ASYMMETRY = ("K_MR_alpha", "K_MY_alpha")  # the lift's roll and yaw moments: a glider that turns with its rudder amidships


class NoSpiral(HarnessError):
    """The balances have no steady spiral near the glide in the plane."""


@dataclass
class SteadySpiral:
    ballast_mass: float
    rudder_angle: float
    battery_roll: float
    speed: float           # through the water
    alpha: float
    side_slip: float
    roll: float
    pitch: float
    turn_rate: float       # Omega, the heading's rate: positive turns to starboard
    turn_radius: float     # of the CB's horizontal circle (through the water)
    descent_rate: float    # positive down, through the water
    horizontal_speed: float
    body_velocity: tuple   # (U, V, W)
    body_rates: tuple      # (P, Q, R)
    residual: float

    # the names of a glide in the plane (harness.trim.SteadyGlide), so that a summary compares either alike
    @property
    def theta(self):
        return self.pitch

    @property
    def glide_path_angle(self):
        """The angle of the velocity through the water above the horizontal (the FMU's glide_path_angle)."""
        return math.atan2(-self.descent_rate, self.horizontal_speed)

    @property
    def kind(self):
        return "dive" if self.descent_rate > 0 else "climb"

    @property
    def upside_down(self):
        return abs(math.remainder(self.pitch, 2 * math.pi)) > math.pi / 2

    def as_dict(self):
        """For JSON, which has no infinity: a spiral that does not turn has turn_radius None."""
        radius = self.turn_radius if math.isfinite(self.turn_radius) else None
        return dict(asdict(self), turn_radius=radius, theta=self.theta, glide_path_angle=self.glide_path_angle)


def _params(params):
    p = parameter_defaults()
    p.update(params or {})
    return p


def skew(a):
    """S(a) with S(a) b = a x b."""
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def mass_matrix(p, ballast_mass, battery_offset=0.0, battery_roll=0.0):
    """(M, c, 6x6 mass matrix) about the CB in (U, V, W, P, Q, R) order: the hull (m_h at its CM with
    its principal inertias, the battery inside it at offset 0 and roll 0), the tank water and the
    battery as point masses, the added masses on the diagonal."""
    capacity = p["tank_capacity"]
    x_tank = p["x_CB_tank_empty"] + (p["x_CB_tank_full"] - p["x_CB_tank_empty"]) * ballast_mass / capacity
    m_b, z_b = p["battery_mass"], p["battery_z"]
    points = [(p["m_h"], np.array([p["x_CB_h"], 0.0, p["z_CB_h"]])),
              (ballast_mass, np.array([x_tank, 0.0, p["z_CB_tank"]])),
              (-m_b, np.array([p["battery_x"], 0.0, z_b])),  # the battery's place in the hull's figures ...
              (m_b, np.array([p["battery_x"] + battery_offset, z_b * math.sin(battery_roll),
                              z_b * math.cos(battery_roll)]))]  # ... and where it is
    M = sum(m for m, _ in points)
    c = sum(m * r for m, r in points)
    J = np.diag([p["I_CM_h_roll"], p["I_CM_h"], p["I_CM_h_yaw"]]).astype(float)
    for m, r in points:
        J += m * (r @ r * np.eye(3) - np.outer(r, r))
    mm = np.zeros((6, 6))
    mm[:3, :3] = M * np.eye(3) + np.diag([p["added_mass_U"], p["added_mass_V"], p["added_mass_W"]])
    mm[:3, 3:] = -skew(c)
    mm[3:, :3] = skew(c)
    mm[3:, 3:] = J + np.diag([p["added_inertia_P"], p["added_inertia_Q"], p["added_inertia_R"]])
    return M, c, mm


def flow_to_body(alpha, beta):
    """R_BC: the flow frame (e1 along the velocity through the water) to the body frame."""
    ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
    return np.array([[ca * cb, -ca * sb, -sa], [sb, cb, 0.0], [sa * cb, -sa * sb, ca]])


def loads(p, M, c, velocity, rates, roll, pitch, rudder):
    """Force and moment about the CB, in the body frame: weight at the CM, buoyancy at the CB, the
    hydrodynamics of docs/three-dimensions.md and the rate dampings linear in the rates (no surface, uniform
    water of density rho + density_offset)."""
    down = np.array([-math.sin(pitch), math.sin(roll) * math.cos(pitch), math.cos(roll) * math.cos(pitch)])
    g = p["g"]
    force = (M - water_density(p) * p["v"]) * g * down
    moment = np.cross(c, g * down)
    speed = float(np.linalg.norm(velocity))
    if speed > 0:
        alpha = math.atan2(velocity[2], velocity[0])
        beta = math.asin(velocity[1] / speed)
        q = speed * speed
        drag = (p["K_D0"] + p["K_D"] * alpha ** 2) * q
        side = -(p["K_beta"] * beta + p["K_delta"] * rudder) * q  # the side-slip's and the rudder's lift, across the flow
        force = force + flow_to_body(alpha, beta) @ np.array([-drag, side, -p["K_alpha"] * alpha * q])
        moment = moment + q * np.array([-(p["K_MR"] * beta + p["K_P"] * rates[0]) + p["K_MR_delta"] * rudder
                                        + p["K_MR_alpha"] * alpha,
                                        -(p["K_M"] * alpha + p["K_Q"] * rates[1]),
                                        p["K_MY"] * beta - p["K_R"] * rates[2] + p["K_MY_delta"] * rudder
                                        + p["K_MY_alpha"] * alpha])
    moment = moment - np.array([p["K_P_linear"], p["K_Q_linear"], p["K_R_linear"]]) * np.asarray(rates)
    return force, moment


def momentum_rates(p, mass, velocity, rates, roll, pitch, rudder):
    """(p', h') = (p x omega + F, h x omega + p x v + M) with the internal masses at rest: the momentum
    equations (Kirchhoff; Leonard and Graver 2001) in the body frame about the CB."""
    M, c, mm = mass
    momenta = mm @ np.concatenate([velocity, rates])
    force, moment = loads(p, M, c, velocity, rates, roll, pitch, rudder)
    return np.concatenate([np.cross(momenta[:3], rates) + force,
                           np.cross(momenta[3:], rates) + np.cross(momenta[:3], velocity) + moment])


def balances(p, ballast_mass, rudder, battery_roll, unknowns, mass=None):
    """The six steady balances at unknowns (U, V, W, roll, pitch, Omega): the momenta's rates, which a
    steady turn holds at zero."""
    mass = mass if mass is not None else mass_matrix(p, ballast_mass, p.get("battery_position", 0.0), battery_roll)
    U, V, W, roll, pitch, turn = unknowns
    rates = turn * np.array([-math.sin(pitch), math.sin(roll) * math.cos(pitch), math.cos(roll) * math.cos(pitch)])
    return momentum_rates(p, mass, np.array([U, V, W]), rates, roll, pitch, rudder)


def attitude_and_momentum_rates(p, mass, roll, pitch, momenta, rudder=0.0):
    """d/dt of (roll, pitch, p, h) for a glider with its internal masses at rest: the velocities from the
    momenta through the mass matrix, the Euler angle rates (roll, pitch: Fossen's ZYX kinematics) and
    the momentum equations. Its Jacobian gives the glider's modes apart from the C code."""
    velocities = np.linalg.solve(mass[2], momenta)
    v, (P, Q, R) = velocities[:3], velocities[3:]
    angle_rates = [P + (Q * math.sin(roll) + R * math.cos(roll)) * math.tan(pitch), Q * math.cos(roll) - R * math.sin(roll)]
    return np.concatenate([angle_rates, momentum_rates(p, mass, v, velocities[3:], roll, pitch, rudder)])


def steady_spiral(ballast_mass, rudder_angle=0.0, battery_roll=0.0, params=None, fmu=DEFAULT_FMU):
    """The steady spiral at a constant ballast mass, rudder angle and battery roll (the battery's
    offset at the parameter battery_position), continued from the steady glide in the plane (the one
    the glider settles into, by the stability of fmu's linearized motion); with the commands and the
    glider's asymmetry (K_MR_alpha, K_MY_alpha: it turns with the rudder amidships) scaled up together."""
    p = _params(params)
    glide = steady_glide(ballast_mass, plane_params(params), fmu)  # refuses a mass the tank cannot hold, or no glide
    x = np.array([glide.speed * math.cos(glide.alpha), 0.0, glide.speed * math.sin(glide.alpha), 0.0, glide.theta, 0.0])
    scale = max(1.0, abs((p["m_h"] + ballast_mass - p["rho"] * p["v"]) * p["g"]))
    # Commands that move nothing which turns the glider (a battery of no mass rolled, a rudder of no
    # coefficients) leave the glide in the plane a root of the turn's balances: it is the spiral, exactly (a
    # solve would turn at a rate of round-off, a radius of 1e42 m)
    untouched = np.max(np.abs(balances(p, ballast_mass, rudder_angle, battery_roll, x))) < 1e-11 * scale
    steps = 0 if untouched else CONTINUATION_STEPS
    for k in range(1, steps + 1):
        rudder, roll = rudder_angle * k / CONTINUATION_STEPS, battery_roll * k / CONTINUATION_STEPS
        pk = dict(p, **{name: p[name] * k / CONTINUATION_STEPS for name in ASYMMETRY})
        mass = mass_matrix(p, ballast_mass, p.get("battery_position", 0.0), roll)
        solution = root(lambda u: balances(pk, ballast_mass, rudder, roll, u, mass) / scale, x, method="hybr",
                        options=dict(xtol=1e-14))
        # hybr reports "no good progress" once it is at the root to round-off: the residual decides
        if not np.max(np.abs(solution.fun)) < 1e-11:
            raise NoSpiral(f"no steady spiral at rudder {rudder:g} rad, battery roll {roll:g} rad: {solution.message}")
        x = solution.x
    residual = float(np.max(np.abs(balances(p, ballast_mass, rudder_angle, battery_roll, x))))
    if not residual < 1e-11 * scale:
        raise NoSpiral(f"the spiral's balances leave a residual of {residual:g}")
    return _describe(p, ballast_mass, rudder_angle, battery_roll, x, residual)


def _describe(p, ballast_mass, rudder_angle, battery_roll, x, residual):
    U, V, W, roll, pitch, turn = (float(v) for v in x)
    speed = math.sqrt(U * U + V * V + W * W)
    rates = turn * np.array([-math.sin(pitch), math.sin(roll) * math.cos(pitch), math.cos(roll) * math.cos(pitch)])
    # the velocity through the water in a frame with the glider's heading (yaw 0)
    cf, sf, ct, st = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    body_to_level = np.array([[ct, st * sf, st * cf], [0.0, cf, -sf], [-st, ct * sf, ct * cf]])
    level = body_to_level @ np.array([U, V, W])
    horizontal = float(math.hypot(level[0], level[1]))
    return SteadySpiral(ballast_mass=ballast_mass, rudder_angle=rudder_angle, battery_roll=battery_roll, speed=speed,
                        alpha=math.atan2(W, U), side_slip=math.asin(V / speed), roll=roll, pitch=pitch,
                        turn_rate=turn, turn_radius=horizontal / abs(turn) if turn != 0 else math.inf,
                        descent_rate=float(level[2]), horizontal_speed=horizontal, body_velocity=(U, V, W),
                        body_rates=tuple(float(r) for r in rates), residual=residual)


def turning_first_order(ballast_mass, params=None):
    """(dV/d delta, d roll/d delta, d Omega/d delta) of the small turn a rudder angle delta gives, to
    first order in the turn, the battery unrolled: the glide in the plane (U0, W0, theta0) is the
    zeroth order; to first order the longitudinal balances do not change, and the three lateral ones
    (side force, roll and yaw moments) are linear in V, roll and Omega, with P = -Omega sin theta0,
    R = Omega cos theta0, Q = 0, beta = V / V0. Written out from the balances by hand, apart from
    balances() above. For a symmetric glider (its glide in the plane the zeroth order)."""
    p = _params(params)
    if any(p[name] != 0.0 for name in ASYMMETRY):
        raise HarnessError(f"turning_first_order is about a glide in the plane: {' and '.join(ASYMMETRY)} turn the "
                           f"glider out of it with the rudder amidships")
    glide = steady_glide(ballast_mass, plane_params(params))
    M, c, mm = mass_matrix(p, ballast_mass, p.get("battery_position", 0.0), 0.0)
    V0, a0, t0 = glide.speed, glide.alpha, glide.theta
    U0, W0 = V0 * math.cos(a0), V0 * math.sin(a0)
    st, ct = math.sin(t0), math.cos(t0)
    Mx, Mz = c[0], c[2]
    m_U, m_V, m_W = mm[0, 0], mm[1, 1], mm[2, 2]
    P_U0, P_W0 = m_U * U0, m_W * W0            # zeroth-order momenta (Q = 0, V = 0)
    H_Q0 = Mz * U0 - Mx * W0
    q = V0 * V0
    cd = p["K_D0"] + p["K_D"] * a0 * a0
    net_weight = (M - water_density(p) * p["v"]) * p["g"]
    # the first-order lateral momentum P_V = m_V V - Mz P + Mx R, with P = -Omega st and R = Omega ct, as
    # coefficients of (V, roll, Omega); H_P and H_R enter only at second order (through Q)
    pv = np.array([m_V, 0.0, Mz * st + Mx * ct])
    # side force:  P_W0 P - P_U0 R + F_V = 0, F_V = net_weight roll ct - cd V0 V - K_beta q V / V0 - K_delta q delta
    side = np.array([-cd * V0 - p["K_beta"] * V0, net_weight * ct, -P_W0 * st - P_U0 * ct])
    # roll moment: H_Q0 R + P_V W0 - P_W0 V + M_P = 0, M_P = -M g z_CM roll ct - (K_MR V / V0 + K_P P) q
    #   - K_P_linear P + K_MR_delta q delta
    roll = pv * W0 + np.array([-P_W0 - p["K_MR"] * V0, -p["g"] * Mz * ct,
                               H_Q0 * ct + (p["K_P"] * q + p["K_P_linear"]) * st])
    # yaw moment: -H_Q0 P + P_U0 V - P_V U0 + M_R = 0, M_R = M g x_CM roll ct + (K_MY V / V0 - K_R R) q
    #   - K_R_linear R + K_MY_delta q delta
    yaw = -pv * U0 + np.array([P_U0 + p["K_MY"] * V0, p["g"] * Mx * ct,
                               H_Q0 * st - (p["K_R"] * q + p["K_R_linear"]) * ct])
    A = np.array([side, roll, yaw])
    b = -np.array([-p["K_delta"] * q, p["K_MR_delta"] * q, p["K_MY_delta"] * q])
    return tuple(float(v) for v in np.linalg.solve(A, b))
