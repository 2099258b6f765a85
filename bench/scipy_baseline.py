"""The glider as a researcher would write it without our FMU: numpy + scipy.integrate.solve_ivp.

The same equations as fmu_src/glider/glider_physics.c (momentum form of eq. 2.12, forces of eq. 3.4 with
the derived weight moment), written independently in Python, with Table 1's parameters taken from
modelDescription.xml. The benchmark checks that it flies the same trajectory as the FMU.
"""

import numpy as np
from scipy.integrate import solve_ivp

from harness.fmu import parameter_defaults


def make_rhs(schedule, params=None, pump_regime=None):
    """pump_regime None: the pump law with its clamp; -1, 0, +1: the one smooth branch of it
    (saturated out, proportional, saturated in), for integrating piecewise between its kinks."""
    p = parameter_defaults()
    p.update(params or {})
    m_h, x_h, z_h, I_h = p["m_h"], p["x_CB_h"], p["z_CB_h"], p["I_CM_h"]
    z_t, x_e, x_f, cap = p["z_CB_tank"], p["x_CB_tank_empty"], p["x_CB_tank_full"], p["tank_capacity"]
    rate, tau, g, rho_v = p["pump_rate"], p["pump_time_constant"], p["g"], p["rho"] * p["v"]
    KD0, KD, Ka, KM, KQ = p["K_D0"], p["K_D"], p["K_alpha"], p["K_M"], p["K_Q"]
    aU, aW, aQ = p["added_mass_U"], p["added_mass_W"], p["added_inertia_Q"]

    def rhs(t, y):
        x, z, theta, pu, pw, hq, m = y
        mdot = (np.clip((schedule(t) - m) / tau, -rate, rate) if pump_regime is None
                else (schedule(t) - m) / tau if pump_regime == 0 else pump_regime * rate)
        x_t = x_e + (x_f - x_e) * m / cap
        xdot_t = (x_f - x_e) / cap * mdot
        M = m_h + m
        x_cm = (m_h * x_h + m * x_t) / M
        z_cm = (m_h * z_h + m * z_t) / M
        I = I_h + m * (x_t ** 2 + z_t ** 2) + m_h * (x_h ** 2 + z_h ** 2)
        # momenta -> velocities: solve the 3x3 block of the mass matrix
        A = np.array([[M + aU, 0.0, M * z_cm], [0.0, M + aW, -M * x_cm], [M * z_cm, -M * x_cm, I + aQ]])
        U, W, Q = np.linalg.solve(A, [pu - m * xdot_t, pw, hq - m * z_t * xdot_t])
        V = np.hypot(U, W)
        alpha = np.arctan2(W, U) if V > 0 else 0.0
        st, ct = np.sin(theta), np.cos(theta)
        net = (M - rho_v) * g
        D = (KD0 + KD * alpha ** 2) * V ** 2
        L = Ka * alpha * V ** 2
        ca, sa = (U / V, W / V) if V > 0 else (1.0, 0.0)
        fu = -net * st - D * ca + L * sa
        fw = net * ct - D * sa - L * ca
        mq = -M * g * (z_cm * st + x_cm * ct) - (KM * alpha + KQ * Q) * V ** 2
        return [ct * U + st * W, -st * U + ct * W, Q,
                fu - Q * pw, fw + Q * pu, mq + U * pw - W * pu, mdot]

    return rhs, p


def initial_state(p, ballast):
    """Momenta from Section 4's initial velocities (Q0 = 0, tank at rest)."""
    M = p["m_h"] + ballast
    x_t = p["x_CB_tank_empty"] + (p["x_CB_tank_full"] - p["x_CB_tank_empty"]) * ballast / p["tank_capacity"]
    x_cm = (p["m_h"] * p["x_CB_h"] + ballast * x_t) / M
    z_cm = (p["m_h"] * p["z_CB_h"] + ballast * p["z_CB_tank"]) / M
    U, W = p["U0"], p["W0"]
    return [p["x0"], p["z0"], p["theta0"], (M + p["added_mass_U"]) * U, (M + p["added_mass_W"]) * W,
            M * z_cm * U - M * x_cm * W, ballast]


def fly(schedule, stop_time, method="DOP853", rtol=1e-8, atol=1e-8, output_step=1.0, params=None):
    rhs, p = make_rhs(schedule, params)
    t_eval = np.arange(0.0, stop_time + output_step / 2, output_step)
    return solve_ivp(rhs, (0.0, stop_time), initial_state(p, schedule(0.0)), method=method, rtol=rtol, atol=atol,
                     t_eval=t_eval)


def fly_kinks_located(schedule, stop_time, corners, rtol=1e-12, atol=1e-12, output_step=1.0, params=None):
    """A reference that never steps across a kink: integrated piece by piece between the schedule's
    corners (`corners`, the times where the command's slope jumps) and, inside each piece, up to
    the pump's switching points, located as events of the switching functions
    (command - m)/tau -+ pump_rate, each branch of the pump law integrated with its own smooth
    right-hand side. Returns (t, y) at every output_step."""
    p = parameter_defaults()
    p.update(params or {})
    tau, rate = p["pump_time_constant"], p["pump_rate"]
    y = np.array(initial_state(p, schedule(0.0)), dtype=float)
    t_out = np.arange(0.0, stop_time + output_step / 2, output_step)
    out = np.empty((len(t_out), len(y)))
    out[0] = y
    bounds = sorted({0.0, stop_time, *[c for c in corners if 0.0 < c < stop_time]})

    def flow(t, m):
        return (schedule(t) - m) / tau

    for a, b in zip(bounds[:-1], bounds[1:]):
        t = a
        # the branch at the start of the piece: judged just after the corner, where the command's slope is new
        probe = min(b, a + 1e-9)
        raw = flow(probe, y[6] + (probe - a) * float(np.clip(flow(a, y[6]), -rate, rate)))
        regime = 1 if raw > rate else -1 if raw < -rate else 0
        while t < b:
            if regime == 0:
                up = lambda t_, y_: flow(t_, y_[6]) - rate  # noqa: E731
                up.terminal, up.direction = True, 1
                down = lambda t_, y_: flow(t_, y_[6]) + rate  # noqa: E731
                down.terminal, down.direction = True, -1
                events = [up, down]
            else:
                leave = lambda t_, y_, r=regime: flow(t_, y_[6]) - r * rate  # noqa: E731
                leave.terminal, leave.direction = True, -regime
                events = [leave]
            rhs, _ = make_rhs(schedule, params, pump_regime=regime)
            sol = solve_ivp(rhs, (t, b), y, method="DOP853", rtol=rtol, atol=atol, events=events, dense_output=True)
            if not sol.success:
                raise RuntimeError(sol.message)
            t_end = sol.t[-1]
            inside = (t_out > t) & (t_out <= t_end)
            if inside.any():
                out[inside] = sol.sol(t_out[inside]).T
            y = sol.y[:, -1].copy()
            if sol.status == 1:  # a switching point: the other branch from here
                fired = next(i for i, e in enumerate(sol.t_events) if len(e))
                regime = (1 if fired == 0 else -1) if regime == 0 else 0
            t = t_end
    return t_out, out
