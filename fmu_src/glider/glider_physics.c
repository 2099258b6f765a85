#if defined(__GLIBC__) || defined(__linux__)
#define _GNU_SOURCE /* sincos: one call for both, where libm has it */
#endif
#include "glider_physics.h"

#include <math.h>
#include <stddef.h>

static void sin_cos(double angle, double *s, double *c) {
#ifdef _GNU_SOURCE
    sincos(angle, s, c);
#else
    *s = sin(angle);
    *c = cos(angle);
#endif
}

void glider_derive(GliderParams *p) {
    p->tank_x_per_kg = (p->x_CB_tank_full - p->x_CB_tank_empty) / p->tank_capacity;
    p->inv_pump_time_constant = 1.0 / p->pump_time_constant;
}

double glider_tank_x(const GliderParams *p, double tank_mass) {
    return p->x_CB_tank_empty + p->tank_x_per_kg * tank_mass;
}

double glider_pump_flow(const GliderParams *p, double tank_mass, double command) {
    double flow = (command - tank_mass) * p->inv_pump_time_constant;
    if (flow > p->pump_rate) return p->pump_rate;
    if (flow < -p->pump_rate) return -p->pump_rate;
    return flow;
}

void glider_switching_functions(const GliderParams *p, const double *state, double command,
                                double out[GLIDER_N_SWITCHES]) {
    double flow = (command - state[STATE_TANK_MASS]) * p->inv_pump_time_constant;  /* as in glider_pump_flow */
    out[0] = flow - p->pump_rate;
    out[1] = flow + p->pump_rate;
}

/* The pump law on one branch of its clamp (see glider_derivatives_on_branch). */
static double pump_flow_on_branch(const GliderParams *p, double tank_mass, double command, const signed char *side) {
    if (!side || !side[0] || !side[1]) return glider_pump_flow(p, tank_mass, command);
    if (side[0] > 0) return p->pump_rate;   /* (command - m)/tau above +pump_rate */
    if (side[1] < 0) return -p->pump_rate;  /* below -pump_rate */
    return (command - tank_mass) * p->inv_pump_time_constant;
}

/* Mass properties, eq. (3.1) and (3.3), and the tank's rates. */
static void mass_properties(const GliderParams *p, double tank_mass, double command, const signed char *side,
                            GliderPoint *o) {
    double x_t = glider_tank_x(p, tank_mass);
    double z_t = p->z_CB_tank;
    o->M = p->m_h + tank_mass;
    double inv_M = 1.0 / o->M;
    o->x_CB_tank = x_t;
    o->x_CB_CM = (p->m_h * p->x_CB_h + tank_mass * x_t) * inv_M;
    o->z_CB_CM = (p->m_h * p->z_CB_h + tank_mass * z_t) * inv_M;
    o->I = p->I_CM_h + tank_mass * (x_t * x_t + z_t * z_t)
         + p->m_h * (p->x_CB_h * p->x_CB_h + p->z_CB_h * p->z_CB_h);
    o->tank_mass_rate = pump_flow_on_branch(p, tank_mass, command, side);
    o->x_CB_tank_rate = p->tank_x_per_kg * o->tank_mass_rate;
}

/*
 * w = (U, W, Q) from P = A w + b xdot_t, with A the upper 3x3 block of the
 * mass matrix of eq. (3.3)_4 (plus the added mass of the water on the
 * diagonal, zero in the paper) and b = (m_t, 0, m_t z_t) its tank column.
 * Rows 1-2 give U and W in terms of Q; row 3 then has a pivot that is the
 * inertia about the glider's own CM when there is no added mass, so positive.
 */
static void velocities_from_momenta(const GliderParams *p, const double *s, GliderPoint *o) {
    double m_t = s[STATE_TANK_MASS];
    double M = o->M, xc = o->x_CB_CM, zc = o->z_CB_CM;
    double m_U = M + p->added_mass_U, m_W = M + p->added_mass_W;
    double p1 = s[STATE_P_U] - m_t * o->x_CB_tank_rate;
    double p2 = s[STATE_P_W];
    double p3 = s[STATE_H_Q] - m_t * p->z_CB_tank * o->x_CB_tank_rate;
    double Mz = M * zc, Mx = M * xc;
    double inv_U = 1.0 / m_U, inv_W = 1.0 / m_W;
    double pivot = o->I + p->added_inertia_Q - Mz * Mz * inv_U - Mx * Mx * inv_W;
    o->Q = (p3 - Mz * p1 * inv_U + Mx * p2 * inv_W) / pivot;
    o->U = (p1 - Mz * o->Q) * inv_U;
    o->W = (p2 + Mx * o->Q) * inv_W;
}

/* External generalized forces Q*, eq. (3.4), in the body frame about the CB. */
static void external_forces(const GliderParams *p, GliderPoint *o) {
    double net_weight = (o->M - p->rho * p->v) * p->g;  /* weight minus buoyancy, along inertial z */
    double U = o->U, W = o->W, V = o->speed, a = o->alpha;
    /* Weight at the CM, buoyancy at the CB; inertial z is (-sin, cos) in the body frame. */
    double fu = -net_weight * o->sin_theta;
    double fw = net_weight * o->cos_theta;
    /* Moment of weight about the CB: (r_CM x F)_y = z F_1 - x F_3 with F = M g (-sin, cos).
     * The printed third row of (3.4)_2 is not this; see the README. */
    double mq = -o->M * p->g * (o->z_CB_CM * o->sin_theta + o->x_CB_CM * o->cos_theta);
    /* Drag D along -(U, W)/V and lift L along (W, -U)/V, both V^2-scaled, so that
     * D cos(a) = D U / V and no division by V is needed. */
    double drag_coeff = p->K_D0 + p->K_D * a * a;
    fu += V * (-drag_coeff * U + p->K_alpha * a * W);
    fw += V * (-drag_coeff * W - p->K_alpha * a * U);
    mq += -(p->K_M * a + p->K_Q * o->Q) * V * V;
    o->force_U = fu;
    o->force_W = fw;
    o->moment_Q = mq;
}

static void evaluate(const GliderParams *p, const double *s, double command, const signed char *side, GliderPoint *o) {
    mass_properties(p, s[STATE_TANK_MASS], command, side, o);
    velocities_from_momenta(p, s, o);
    o->speed = sqrt(o->U * o->U + o->W * o->W);
    o->alpha = (o->speed > 0.0) ? atan2(o->W, o->U) : 0.0;  /* at rest: no flow, no angle */
    sin_cos(s[STATE_THETA], &o->sin_theta, &o->cos_theta);
    external_forces(p, o);
}

void glider_evaluate(const GliderParams *p, const double *s, double command, GliderPoint *o) {
    evaluate(p, s, command, NULL, o);
}

void glider_derivatives_on_branch(const GliderParams *p, const double *s, double command,
                                  const signed char side[GLIDER_N_SWITCHES], double *ds) {
    GliderPoint o;
    evaluate(p, s, command, side, &o);
    double pu = s[STATE_P_U], pw = s[STATE_P_W];
    /* Kinematics, inverse of eq. (3.2). */
    ds[STATE_X] = o.cos_theta * o.U + o.sin_theta * o.W;
    ds[STATE_Z] = -o.sin_theta * o.U + o.cos_theta * o.W;
    ds[STATE_THETA] = o.Q;
    /* P' = Q* - G(w) P: w x p for the forces, w x h + v x p for the moment (omega = Q e2). */
    ds[STATE_P_U] = o.force_U - o.Q * pw;
    ds[STATE_P_W] = o.force_W + o.Q * pu;
    ds[STATE_H_Q] = o.moment_Q + o.U * pw - o.W * pu;
    ds[STATE_TANK_MASS] = o.tank_mass_rate;
}

void glider_derivatives(const GliderParams *p, const double *s, double command, double *ds) {
    glider_derivatives_on_branch(p, s, command, NULL, ds);
}

void glider_state_from_velocities(const GliderParams *p, double x, double z, double theta,
                                  double U, double W, double Q, double tank_mass, double command,
                                  double *s) {
    GliderPoint o;
    mass_properties(p, tank_mass, command, NULL, &o);
    double xdot_t = o.x_CB_tank_rate;
    s[STATE_X] = x;
    s[STATE_Z] = z;
    s[STATE_THETA] = theta;
    s[STATE_P_U] = (o.M + p->added_mass_U) * U + o.M * o.z_CB_CM * Q + tank_mass * xdot_t;
    s[STATE_P_W] = (o.M + p->added_mass_W) * W - o.M * o.x_CB_CM * Q;
    s[STATE_H_Q] = o.M * o.z_CB_CM * U - o.M * o.x_CB_CM * W + (o.I + p->added_inertia_Q) * Q
                 + tank_mass * p->z_CB_tank * xdot_t;
    s[STATE_TANK_MASS] = tank_mass;
}

void glider_invariants(const GliderParams *p, const double *s, const GliderPoint *o, GliderInvariants *out) {
    double st = o->sin_theta, ct = o->cos_theta;
    double pu = s[STATE_P_U], pw = s[STATE_P_W];
    double x = s[STATE_X], z = s[STATE_Z];
    double m_t = s[STATE_TANK_MASS];
    out->momentum_x = ct * pu + st * pw;
    out->momentum_z = -st * pu + ct * pw;
    /* L_O = h_CB + (r_CB x p)_y, and (a x b)_y = a_z b_x - a_x b_z. */
    out->angular_momentum = s[STATE_H_Q] + z * out->momentum_x - x * out->momentum_z;
    /* T = w^T M w / 2 with w = (U, W, Q, xdot_t) and M of eq. (3.3)_4. */
    double U = o->U, W = o->W, Q = o->Q, xt = o->x_CB_tank_rate;
    double T = 0.5 * ((o->M + p->added_mass_U) * U * U + (o->M + p->added_mass_W) * W * W
                      + (o->I + p->added_inertia_Q) * Q * Q + m_t * xt * xt)
             + o->M * o->z_CB_CM * U * Q - o->M * o->x_CB_CM * W * Q
             + m_t * U * xt + m_t * p->z_CB_tank * Q * xt;
    double z_cm = z - o->x_CB_CM * st + o->z_CB_CM * ct;  /* inertial depth of the CM */
    out->mechanical_energy = T - o->M * p->g * z_cm + p->rho * p->v * p->g * z;
}

const char *glider_check_params(const GliderParams *p) {
    const double all[] = {p->m_h, p->x_CB_h, p->z_CB_h, p->I_CM_h, p->z_CB_tank, p->x_CB_tank_empty,
                          p->x_CB_tank_full, p->tank_capacity, p->pump_rate, p->pump_time_constant,
                          p->g, p->v, p->rho, p->K_D0, p->K_D, p->K_alpha, p->K_M, p->K_Q,
                          p->added_mass_U, p->added_mass_W, p->added_inertia_Q};
    for (unsigned i = 0; i < sizeof all / sizeof all[0]; i++)
        if (!isfinite(all[i])) return "every parameter must be a finite number";
    if (!(p->m_h > 0.0)) return "the hull mass m_h must be positive";
    if (!(p->I_CM_h > 0.0)) return "the hull inertia I_CM_h must be positive (the mass matrix is singular otherwise)";
    if (!(p->v > 0.0)) return "the volume v must be positive";
    if (!(p->rho > 0.0)) return "the water density rho must be positive";
    if (!(p->g >= 0.0)) return "gravity g must not be negative";
    if (!(p->tank_capacity > 0.0)) return "tank_capacity must be positive";
    if (!(p->pump_rate > 0.0)) return "pump_rate must be positive";
    if (!(p->pump_time_constant > 0.0)) return "pump_time_constant must be positive";
    if (!(p->added_mass_U >= 0.0 && p->added_mass_W >= 0.0 && p->added_inertia_Q >= 0.0))
        return "added masses and added inertia must not be negative";
    return 0;
}
