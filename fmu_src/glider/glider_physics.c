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
    p->inv_battery_time_constant = 1.0 / p->battery_time_constant;
    p->inv_hull_height = 1.0 / p->hull_height;
    p->hull_moment_x = p->m_h * p->x_CB_h;
    p->hull_moment_z = p->m_h * p->z_CB_h;
    p->hull_inertia_offset = p->m_h * (p->x_CB_h * p->x_CB_h + p->z_CB_h * p->z_CB_h);
}

double glider_tank_x(const GliderParams *p, double tank_mass) {
    return p->x_CB_tank_empty + p->tank_x_per_kg * tank_mass;
}

/* A limit clamp(u, lo, hi) on one branch: side = (sign of u - hi, sign of u - lo) holds it on that
 * branch, continued past the kink (see glider_derivatives_on_branch); side NULL or 0: the plain clamp. */
static double limited(double u, double lo, double hi, const signed char *side) {
    if (side && side[0] && side[1]) {
        if (side[0] > 0) return hi;
        if (side[1] < 0) return lo;
        return u;
    }
    if (u > hi) return hi;
    if (u < lo) return lo;
    return u;
}

/* The commanded tank mass, within [0, tank_capacity]: a ramp set by the master may run past either
 * end between communication points, and the clamp is a kink there (switching functions 4 and 5). */
static double tank_command(const GliderParams *p, const GliderInputs *in, const signed char *side) {
    return limited(in->ballast_mass, 0.0, p->tank_capacity, side ? side + 4 : NULL);
}

/* What the pump and the battery laws ask for before their rate limits: the first-order approach
 * to the command. The laws below and their switching functions share these. */
static double pump_demand(const GliderParams *p, double tank_mass, const GliderInputs *in, const signed char *side) {
    return (tank_command(p, in, side) - tank_mass) * p->inv_pump_time_constant;
}

static double battery_demand(const GliderParams *p, double offset, const GliderInputs *in) {
    return (in->battery_position - offset) * p->inv_battery_time_constant;
}

void glider_switching_functions(const GliderParams *p, const double *state, const GliderInputs *in,
                                double out[GLIDER_N_SWITCHES]) {
    double flow = pump_demand(p, state[STATE_TANK_MASS], in, NULL);
    double speed = battery_demand(p, state[STATE_BATTERY], in);
    out[0] = flow - p->pump_rate;
    out[1] = flow + p->pump_rate;
    out[2] = speed - p->battery_speed;
    out[3] = speed + p->battery_speed;
    out[4] = in->ballast_mass - p->tank_capacity;
    out[5] = in->ballast_mass;
}

/* Quintic smoothstep in xi = (z - surface_z) / hull_height + 1/2, the immersed share of the
 * hull's height: 0 with the hull out of the water, 1 under it, twice differentiable. */
double glider_displaced_fraction(const GliderParams *p, double z) {
    double xi = (z - p->surface_z) * p->inv_hull_height + 0.5;
    if (xi >= 1.0) return 1.0;
    if (xi <= 0.0) return 0.0;
    return xi * xi * xi * (10.0 + xi * (-15.0 + 6.0 * xi));
}

/* Mass properties, eq. (3.1) and (3.3), and the rates of the tank and the battery. m_h and the
 * hull's CM and inertia include the battery at offset 0, so the offset b moves m_b b along e1
 * and adds m_b ((x_b + b)^2 - x_b^2) to the inertia about the CB. */
static void mass_properties(const GliderParams *p, double tank_mass, double b, const GliderInputs *in,
                            const signed char *side, GliderPoint *o) {
    double x_t = glider_tank_x(p, tank_mass);
    double z_t = p->z_CB_tank;
    o->M = p->m_h + tank_mass;
    double inv_M = o->inv_M = 1.0 / o->M;
    o->x_CB_tank = x_t;
    o->x_CB_CM = (p->hull_moment_x + tank_mass * x_t + p->battery_mass * b) * inv_M;
    o->z_CB_CM = (p->hull_moment_z + tank_mass * z_t) * inv_M;
    o->I = p->I_CM_h + tank_mass * (x_t * x_t + z_t * z_t) + p->hull_inertia_offset
         + p->battery_mass * b * (2.0 * p->battery_x + b);
    o->tank_mass_rate = limited(pump_demand(p, tank_mass, in, side), -p->pump_rate, p->pump_rate, side);
    o->x_CB_tank_rate = p->tank_x_per_kg * o->tank_mass_rate;
    o->battery_rate = limited(battery_demand(p, b, in), -p->battery_speed, p->battery_speed, side ? side + 2 : NULL);
}

/*
 * w = (U, W, Q) from P = A w + b xdot_t + c bdot, with A the upper 3x3 block of the
 * mass matrix of eq. (3.3)_4 (plus the added mass of the water on the
 * diagonal, zero in the paper), b = (m_t, 0, m_t z_t) its tank column and
 * c = (m_b, 0, m_b z_b) the battery's, the same kind of prescribed internal motion.
 * Rows 1-2 give U and W in terms of Q; row 3 then has a pivot that is the
 * inertia about the glider's own CM when there is no added mass, so positive.
 */
static void velocities_from_momenta(const GliderParams *p, const double *s, GliderPoint *o) {
    double m_t = s[STATE_TANK_MASS];
    double M = o->M, xc = o->x_CB_CM, zc = o->z_CB_CM;
    double m_U = M + p->added_mass_U, m_W = M + p->added_mass_W;
    double m_b = p->battery_mass;
    double p1 = s[STATE_P_U] - m_t * o->x_CB_tank_rate - m_b * o->battery_rate;
    double p2 = s[STATE_P_W];
    double p3 = s[STATE_H_Q] - m_t * p->z_CB_tank * o->x_CB_tank_rate - m_b * p->battery_z * o->battery_rate;
    double Mz = M * zc, Mx = M * xc;
    /* without added mass m_U = m_W = M exactly: no more divisions */
    double inv_U = p->added_mass_U != 0.0 ? 1.0 / m_U : o->inv_M, inv_W = p->added_mass_W != 0.0 ? 1.0 / m_W : o->inv_M;
    double pivot = o->I + p->added_inertia_Q - Mz * Mz * inv_U - Mx * Mx * inv_W;
    o->Q = (p3 - Mz * p1 * inv_U + Mx * p2 * inv_W) / pivot;
    o->U = (p1 - Mz * o->Q) * inv_U;
    o->W = (p2 + Mx * o->Q) * inv_W;
}

/* External generalized forces Q*, eq. (3.4), in the body frame about the CB. */
static void external_forces(const GliderParams *p, GliderPoint *o) {
    /* weight minus buoyancy, along inertial z; buoyancy at the CB, of the volume under water */
    double net_weight = (o->M - o->density * p->v * o->displaced_fraction) * p->g;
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

static void evaluate(const GliderParams *p, const double *s, const GliderInputs *in, const signed char *side,
                     GliderPoint *o) {
    mass_properties(p, s[STATE_TANK_MASS], s[STATE_BATTERY], in, side, o);
    o->displaced_fraction = glider_displaced_fraction(p, s[STATE_Z]);
    o->density = p->rho + in->density_offset;
    velocities_from_momenta(p, s, o);
    o->speed = sqrt(o->U * o->U + o->W * o->W);
    /* atan2 by atan where the flow comes from ahead (U > 0, every glide): the same angle, for half
     * the cost of libm's atan2. At rest: no flow, no angle. */
    o->alpha = o->U > 0.0 ? atan(o->W / o->U) : (o->speed > 0.0) ? atan2(o->W, o->U) : 0.0;
    sin_cos(s[STATE_THETA], &o->sin_theta, &o->cos_theta);
    external_forces(p, o);
}

void glider_evaluate(const GliderParams *p, const double *s, const GliderInputs *in, GliderPoint *o) {
    evaluate(p, s, in, NULL, o);
}

void glider_derivatives_on_branch(const GliderParams *p, const double *s, const GliderInputs *in,
                                  const signed char side[GLIDER_N_SWITCHES], double *ds) {
    GliderPoint o;
    evaluate(p, s, in, side, &o);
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
    ds[STATE_BATTERY] = o.battery_rate;
}

void glider_derivatives(const GliderParams *p, const double *s, const GliderInputs *in, double *ds) {
    glider_derivatives_on_branch(p, s, in, NULL, ds);
}

void glider_state_from_velocities(const GliderParams *p, double x, double z, double theta,
                                  double U, double W, double Q, double tank_mass, double battery_offset,
                                  const GliderInputs *in, double *s) {
    GliderPoint o;
    mass_properties(p, tank_mass, battery_offset, in, NULL, &o);
    double xdot_t = o.x_CB_tank_rate;
    double m_b = p->battery_mass, bdot = o.battery_rate;
    s[STATE_X] = x;
    s[STATE_Z] = z;
    s[STATE_THETA] = theta;
    s[STATE_P_U] = (o.M + p->added_mass_U) * U + o.M * o.z_CB_CM * Q + tank_mass * xdot_t + m_b * bdot;
    s[STATE_P_W] = (o.M + p->added_mass_W) * W - o.M * o.x_CB_CM * Q;
    s[STATE_H_Q] = o.M * o.z_CB_CM * U - o.M * o.x_CB_CM * W + (o.I + p->added_inertia_Q) * Q
                 + tank_mass * p->z_CB_tank * xdot_t + m_b * p->battery_z * bdot;
    s[STATE_TANK_MASS] = tank_mass;
    s[STATE_BATTERY] = battery_offset;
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
    /* T = w^T M w / 2 with w = (U, W, Q, xdot_t, bdot) and M of eq. (3.3)_4 with the battery. */
    double U = o->U, W = o->W, Q = o->Q, xt = o->x_CB_tank_rate, bt = o->battery_rate, m_b = p->battery_mass;
    double T = 0.5 * ((o->M + p->added_mass_U) * U * U + (o->M + p->added_mass_W) * W * W
                      + (o->I + p->added_inertia_Q) * Q * Q + m_t * xt * xt + m_b * bt * bt)
             + o->M * o->z_CB_CM * U * Q - o->M * o->x_CB_CM * W * Q
             + m_t * U * xt + m_t * p->z_CB_tank * Q * xt + m_b * U * bt + m_b * p->battery_z * Q * bt;
    double z_cm = z - o->x_CB_CM * st + o->z_CB_CM * ct;  /* inertial depth of the CM */
    /* Buoyancy's potential rho v g (z - h D(xi)), whose z-derivative is rho v g f(xi): D = 0 under water. */
    double xi = (z - p->surface_z) * p->inv_hull_height + 0.5, D = 0.0;
    if (xi <= 0.0) D = xi - 0.5;
    else if (xi < 1.0) D = xi - 0.5 - xi * xi * xi * xi * (2.5 + xi * (-3.0 + xi));
    out->mechanical_energy = T - o->M * p->g * z_cm + o->density * p->v * p->g * (z - p->hull_height * D);
}

const char *glider_check_params(const GliderParams *p) {
    const double all[] = {p->m_h, p->x_CB_h, p->z_CB_h, p->I_CM_h, p->z_CB_tank, p->x_CB_tank_empty,
                          p->x_CB_tank_full, p->tank_capacity, p->pump_rate, p->pump_time_constant,
                          p->g, p->v, p->rho, p->K_D0, p->K_D, p->K_alpha, p->K_M, p->K_Q,
                          p->added_mass_U, p->added_mass_W, p->added_inertia_Q, p->battery_mass, p->battery_x,
                          p->battery_z, p->battery_speed, p->battery_time_constant, p->surface_z, p->hull_height};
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
    if (!(p->battery_mass >= 0.0 && p->battery_mass < p->m_h))
        return "battery_mass must be at least 0 and less than m_h (the hull's mass includes it)";
    if (!(p->battery_speed > 0.0)) return "battery_speed must be positive";
    if (!(p->battery_time_constant > 0.0)) return "battery_time_constant must be positive";
    if (!(p->hull_height > 0.0)) return "hull_height must be positive";
    return 0;
}
