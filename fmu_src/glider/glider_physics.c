#if defined(__GLIBC__) || defined(__linux__)
#define _GNU_SOURCE /* sincos: one call for both, where libm has it */
#endif
#include "glider_physics.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

/* The terms of the third dimension, out of line: a compiler that inlines them computes some of them in
 * the plane too, ahead of the test that skips them. */
#if defined(__GNUC__)
#define OUT_OF_LINE __attribute__((noinline))
#else
#define OUT_OF_LINE
#endif

static void sin_cos(double angle, double *s, double *c) {
#ifdef _GNU_SOURCE
    sincos(angle, s, c);
#else
    *s = sin(angle);
    *c = cos(angle);
#endif
}

/* An angle that is exactly 0 in the plane needs no libm call: sin 0 = 0 and cos 0 = 1 exactly. */
static void sin_cos_or_zero(double angle, double *s, double *c) {
    if (angle == 0.0) {
        *s = 0.0;
        *c = 1.0;
    } else {
        sin_cos(angle, s, c);
    }
}

void glider_derive(GliderParams *p) {
    p->tank_x_per_kg = (p->x_CB_tank_full - p->x_CB_tank_empty) / p->tank_capacity;
    p->inv_pump_time_constant = 1.0 / p->pump_time_constant;
    p->inv_battery_time_constant = 1.0 / p->battery_time_constant;
    p->inv_battery_roll_time_constant = 1.0 / p->battery_roll_time_constant;
    p->inv_hull_height = 1.0 / p->hull_height;
    p->hull_moment_x = p->m_h * p->x_CB_h;
    p->hull_moment_z = p->m_h * p->z_CB_h;
    p->hull_inertia_offset = p->m_h * (p->x_CB_h * p->x_CB_h + p->z_CB_h * p->z_CB_h);
    sin_cos(p->heading0, &p->sin_heading0, &p->cos_heading0);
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

/* The commanded battery roll and rudder, within their limits (switching functions 8, 9 and 10, 11):
 * a servo stops at its end. */
static double roll_command(const GliderParams *p, const GliderInputs *in, const signed char *side) {
    return limited(in->battery_roll, -p->battery_roll_limit, p->battery_roll_limit, side ? side + 8 : NULL);
}

static double rudder_command(const GliderParams *p, const GliderInputs *in, const signed char *side) {
    return limited(in->rudder_angle, -p->rudder_limit, p->rudder_limit, side ? side + 10 : NULL);
}

/* What the pump and the battery laws ask for before their rate limits: the first-order approach
 * to the command. The laws below and their switching functions share these. */
static double pump_demand(const GliderParams *p, double tank_mass, const GliderInputs *in, const signed char *side) {
    return (tank_command(p, in, side) - tank_mass) * p->inv_pump_time_constant;
}

static double battery_demand(const GliderParams *p, double offset, const GliderInputs *in) {
    return (in->battery_position - offset) * p->inv_battery_time_constant;
}

static double roll_demand(const GliderParams *p, double roll, const GliderInputs *in, const signed char *side) {
    return (roll_command(p, in, side) - roll) * p->inv_battery_roll_time_constant;
}

void glider_switching_functions(const GliderParams *p, const double *state, const GliderInputs *in, int n,
                                double out[GLIDER_N_SWITCHES]) {
    double flow = pump_demand(p, state[STATE_TANK_MASS], in, NULL);
    double speed = battery_demand(p, state[STATE_BATTERY], in);
    out[0] = flow - p->pump_rate;
    out[1] = flow + p->pump_rate;
    out[2] = speed - p->battery_speed;
    out[3] = speed + p->battery_speed;
    out[4] = in->ballast_mass - p->tank_capacity;
    out[5] = in->ballast_mass;
    if (n <= GLIDER_PLANE_SWITCHES) return;
    double turn = roll_demand(p, state[STATE_BATTERY_ROLL], in, NULL);
    out[6] = turn - p->battery_roll_speed;
    out[7] = turn + p->battery_roll_speed;
    out[8] = in->battery_roll - p->battery_roll_limit;
    out[9] = in->battery_roll + p->battery_roll_limit;
    out[10] = in->rudder_angle - p->rudder_limit;
    out[11] = in->rudder_angle + p->rudder_limit;
}

int glider_in_plane(const GliderParams *p, const double *s, const GliderInputs *in) {
    return p->K_MR_alpha == 0.0 && p->K_MY_alpha == 0.0 && s[STATE_PHI] == 0.0 && s[STATE_PSI] == 0.0 && s[STATE_P_V] == 0.0 && s[STATE_H_P] == 0.0 &&
           s[STATE_H_R] == 0.0 && s[STATE_BATTERY_ROLL] == 0.0 && in->rudder_angle == 0.0 && in->battery_roll == 0.0 &&
           in->current_north == 0.0 && in->current_east == 0.0 && in->current_down == 0.0 &&
           in->current_north_rate == 0.0 && in->current_east_rate == 0.0 && in->current_down_rate == 0.0;
}

/* Quintic smoothstep in xi = (z - surface_z) / hull_height + 1/2, the immersed share of the
 * hull's height: 0 with the hull out of the water, 1 under it, twice differentiable. */
double glider_displaced_fraction(const GliderParams *p, double z) {
    double xi = (z - p->surface_z) * p->inv_hull_height + 0.5;
    if (xi >= 1.0) return 1.0;
    if (xi <= 0.0) return 0.0;
    return xi * xi * xi * (10.0 + xi * (-15.0 + 6.0 * xi));
}

/* The smooth law's potential deficit D(xi) = xi - 1/2 - int_0^xi f: D' = 1 - f, 0 under water. */
static double deficit(double xi) {
    if (xi >= 1.0) return 0.0;
    if (xi <= 0.0) return xi - 0.5;
    return xi - 0.5 - xi * xi * xi * xi * (2.5 + xi * (-3.0 + xi));
}

/* int_{t1}^{t2} t^j sum_k c[k] t^k dt */
static double polynomial_integral(const double *c, int degree, int j, double t1, double t2) {
    double sum = 0.0, p1 = t1, p2 = t2;
    for (int m = 0; m < j; m++) {
        p1 *= t1;
        p2 *= t2;
    }
    for (int k = 0; k <= degree; k++) {  /* p1, p2 = t^(j + k + 1) */
        sum += c[k] * (p2 - p1) / (double)(j + k + 1);
        p1 *= t1;
        p2 *= t2;
    }
    return sum;
}

/* The smooth law's integrals over the surface layer, in xi itself (0 <= xi <= 1, where they are well
 * conditioned): int f = F, int xi f = G, int F = H. */
static double layer_F(double x) { return x * x * x * x * (2.5 + x * (-3.0 + x)); }
static double layer_G(double x) { return x * x * x * x * x * (2.0 + x * (-2.5 + x * (6.0 / 7.0))); }
static double layer_H(double x) { return x * x * x * x * x * (0.5 + x * (-0.5 + x * (1.0 / 7.0))); }

/* The hull as a slender body of length L = hull_length along e1, centred on the CB: each section immersed by
 * the smooth law at its own depth, z + s R[2][0] = z - s sin(theta) (its roll does not change a round
 * section's immersion). Over the stretch [xi0 - a, xi0 + a] of xi that the sections span (a = |sin theta| L /
 * 2 h) the law's pieces are polynomials, integrated exactly and split at the kinks xi = 0 and 1: the mean
 * fraction (1/2a) int f, the arm (1/L) int s f ds = sign L / (4 a^2) int t f dt (t = xi - xi0) and the mean
 * deficit (1/2a) int D. The pieces out of the water and under it in t, the surface layer in xi: expanded about
 * an xi0 far from the layer (a thin layer under a long hull, hull_height 1e-4 m under 1.6 m: xi0 of some
 * thousands) its polynomials' Taylor coefficients lost every digit to cancellation (a negative volume). With
 * L = 0, a level hull, or a hull wholly under water (or out of it) they are the point law's at the CB,
 * exactly. */
void glider_immersion(const GliderParams *p, double z, double sin_theta, double *fraction, double *arm,
                      double *deficit_mean) {
    double xi = (z - p->surface_z) * p->inv_hull_height + 0.5;
    double a = 0.5 * p->hull_length * fabs(sin_theta) * p->inv_hull_height;
    *arm = 0.0;
    if (!(a > 0.0) || xi - a >= 1.0 || xi + a <= 0.0) {
        *fraction = glider_displaced_fraction(p, z);
        *deficit_mean = deficit(xi);
        return;
    }
    double above[2] = {xi - 0.5, 1.0}, one = 1.0;  /* the pieces xi <= 0 (D = xi - 1/2, f = 0) and xi >= 1 (f = 1, D = 0) */
    double integral_f = 0.0, integral_tf = 0.0, integral_d = 0.0;
    double lo = -a, hi = a, kink0 = -xi, kink1 = 1.0 - xi;
    if (lo < kink0) {  /* out of the water */
        double t2 = fmin(hi, kink0);
        integral_d += polynomial_integral(above, 1, 0, lo, t2);
        lo = t2;
    }
    if (lo < hi && lo < kink1) {  /* in the surface layer, f = 10 xi^3 - 15 xi^4 + 6 xi^5, D = xi - 1/2 - F */
        double t2 = fmin(hi, kink1);
        double x1 = lo == kink0 ? 0.0 : xi + lo, x2 = t2 == kink1 ? 1.0 : xi + t2;
        double f_12 = layer_F(x2) - layer_F(x1);
        integral_f += f_12;
        integral_tf += layer_G(x2) - layer_G(x1) - xi * f_12;
        integral_d += 0.5 * (x2 * x2 - x1 * x1) - 0.5 * (x2 - x1) - (layer_H(x2) - layer_H(x1));
        lo = t2;
    }
    if (lo < hi) {  /* under water */
        integral_f += polynomial_integral(&one, 0, 0, lo, hi);
        integral_tf += polynomial_integral(&one, 0, 1, lo, hi);
    }
    *fraction = integral_f / (2.0 * a);
    *deficit_mean = integral_d / (2.0 * a);
    /* s = t / kappa with kappa = -sin(theta) / h: the arm's sign is kappa's */
    *arm = (sin_theta > 0.0 ? -1.0 : 1.0) * p->hull_length * integral_tf / (4.0 * a * a);
}

/* Mass properties, eq. (3.1) and (3.3) in 3-D, and the rates of the tank and the battery. m_h and
 * the hull's CM and inertia include the battery at offset 0 and roll 0, at (battery_x, 0,
 * battery_z); the offset b and the roll gamma put it at (battery_x + b, battery_z sin gamma,
 * battery_z cos gamma): the roll swings it on a circle about e1, so its inertia about e1 does not
 * change. Each longitudinal quantity is the 2-D model's expression, the lateral terms added after. */
static void rolled_battery(const GliderParams *p, const double *s, const GliderInputs *in, const signed char *side,
                           GliderPoint *o);

static void mass_properties(const GliderParams *p, const double *s, const GliderInputs *in, const signed char *side,
                            int plane, GliderPoint *o) {
    double tank_mass = s[STATE_TANK_MASS], b = s[STATE_BATTERY];
    double x_t = glider_tank_x(p, tank_mass);
    double z_t = p->z_CB_tank;
    double m_b = p->battery_mass, z_b = p->battery_z;
    o->M = p->m_h + tank_mass;
    double inv_M = o->inv_M = 1.0 / o->M;
    o->x_CB_tank = x_t;
    o->x_CB_CM = (p->hull_moment_x + tank_mass * x_t + m_b * b) * inv_M;
    double hull_battery = m_b * b * (2.0 * p->battery_x + b);  /* m_b ((x_b + b)^2 - x_b^2) */
    o->I = p->I_CM_h + tank_mass * (x_t * x_t + z_t * z_t) + p->hull_inertia_offset + hull_battery;
    o->tank_mass_rate = limited(pump_demand(p, tank_mass, in, side), -p->pump_rate, p->pump_rate, side);
    o->x_CB_tank_rate = p->tank_x_per_kg * o->tank_mass_rate;
    o->battery_rate = limited(battery_demand(p, b, in), -p->battery_speed, p->battery_speed, side ? side + 2 : NULL);
    o->battery_y = o->y_CB_CM = o->J_xy = o->J_yz = o->battery_roll_rate = 0.0;
    o->battery_z = z_b;
    if (plane) o->z_CB_CM = (p->hull_moment_z + tank_mass * z_t) * inv_M;
    else rolled_battery(p, s, in, side, o);
}

/* The battery's roll: its offset from e1 turned by gamma (in the plane these terms are exact zeros). */
static OUT_OF_LINE void rolled_battery(const GliderParams *p, const double *s, const GliderInputs *in,
                                       const signed char *side, GliderPoint *o) {
    double tank_mass = s[STATE_TANK_MASS], b = s[STATE_BATTERY], inv_M = o->inv_M;
    double z_t = p->z_CB_tank, m_b = p->battery_mass, z_b = p->battery_z;
    double sg, cg, X = p->battery_x + b;
    sin_cos_or_zero(s[STATE_BATTERY_ROLL], &sg, &cg);
    double Y = o->battery_y = z_b * sg, Z = o->battery_z = z_b * cg;
    o->y_CB_CM = m_b * Y * inv_M;
    o->z_CB_CM = (p->hull_moment_z + tank_mass * z_t + m_b * (Z - z_b)) * inv_M;
    o->I -= m_b * Y * Y;
    o->J_xy = -m_b * X * Y;
    o->J_yz = -m_b * Y * Z;
    o->battery_roll_rate = limited(roll_demand(p, s[STATE_BATTERY_ROLL], in, side), -p->battery_roll_speed,
                                   p->battery_roll_speed, side ? side + 6 : NULL);
}

/* The rest of the inertia about the CB, for the lateral motion (mass_properties gives J_yy, J_xy, J_yz). */
static void lateral_inertia(const GliderParams *p, const double *s, GliderPoint *o) {
    double tank_mass = s[STATE_TANK_MASS], b = s[STATE_BATTERY], m_b = p->battery_mass;
    double x_t = o->x_CB_tank, z_t = p->z_CB_tank, X = p->battery_x + b, Y = o->battery_y, Z = o->battery_z;
    o->J_xx = p->I_CM_h_roll + p->m_h * p->z_CB_h * p->z_CB_h + tank_mass * z_t * z_t;
    o->J_zz = p->I_CM_h_yaw + p->m_h * p->x_CB_h * p->x_CB_h + tank_mass * x_t * x_t + m_b * b * (2.0 * p->battery_x + b)
            + m_b * Y * Y;
    o->J_xz = -(p->hull_moment_x * p->z_CB_h + tank_mass * x_t * z_t + m_b * (X * Z - p->battery_x * p->battery_z));
}

/* The longitudinal block A of the mass matrix (U, W, Q), in the 2-D model's closed form: rows 1-2
 * give U and W in terms of Q; row 3 then has a pivot that is the inertia about the glider's own CM
 * when there is no added mass, so positive. */
typedef struct {
    double Mx, Mz, inv_U, inv_W, pivot;
} LongitudinalBlock;

static void solve_longitudinal(const LongitudinalBlock *a, double p1, double p2, double p3, double out[3]) {
    double Q = (p3 - a->Mz * p1 * a->inv_U + a->Mx * p2 * a->inv_W) / a->pivot;
    out[0] = (p1 - a->Mz * Q) * a->inv_U;
    out[1] = (p2 + a->Mx * Q) * a->inv_W;
    out[2] = Q;
}

/* x = C^-1 b for a symmetric positive definite 3x3 C, by its adjugate. */
static void solve_symmetric3(double C[3][3], const double b[3], double x[3]) {
    double c00 = C[1][1] * C[2][2] - C[1][2] * C[1][2];
    double c01 = C[0][2] * C[1][2] - C[0][1] * C[2][2];
    double c02 = C[0][1] * C[1][2] - C[0][2] * C[1][1];
    double c11 = C[0][0] * C[2][2] - C[0][2] * C[0][2];
    double c12 = C[0][1] * C[0][2] - C[0][0] * C[1][2];
    double c22 = C[0][0] * C[1][1] - C[0][1] * C[0][1];
    double inv_det = 1.0 / (C[0][0] * c00 + C[0][1] * c01 + C[0][2] * c02);
    x[0] = (c00 * b[0] + c01 * b[1] + c02 * b[2]) * inv_det;
    x[1] = (c01 * b[0] + c11 * b[1] + c12 * b[2]) * inv_det;
    x[2] = (c02 * b[0] + c12 * b[1] + c22 * b[2]) * inv_det;
}

/* The lateral velocities (V, P, R) from the lateral momenta pt (less the internal motions' share),
 * and the longitudinal ones lon corrected for what a rolled battery couples in (B), through the
 * Schur complement C - B^T A^-1 B (with B = 0, C alone). */
static OUT_OF_LINE void lateral_velocities(const GliderParams *p, const double *s, const LongitudinalBlock *a,
                                           GliderPoint *o, double pt[3], double lon[3], double lat[3]) {
    double M = o->M, c_y = M * o->y_CB_CM;
    lateral_inertia(p, s, o);
    double C[3][3] = {{M + p->added_mass_V, -a->Mz, a->Mx},
                      {-a->Mz, o->J_xx + p->added_inertia_P, o->J_xz},
                      {a->Mx, o->J_xz, o->J_zz + p->added_inertia_R}};
    if (c_y == 0.0 && o->J_xy == 0.0 && o->J_yz == 0.0) {
        solve_symmetric3(C, pt, lat);
        return;
    }
    /* B's columns for P and R (its column for V is zero), through A^-1 */
    double bp[3] = {0.0, c_y, o->J_xy}, br[3] = {-c_y, 0.0, o->J_yz}, yp[3], yr[3];
    solve_longitudinal(a, bp[0], bp[1], bp[2], yp);
    solve_longitudinal(a, br[0], br[1], br[2], yr);
    C[1][1] -= bp[0] * yp[0] + bp[1] * yp[1] + bp[2] * yp[2];
    C[1][2] -= bp[0] * yr[0] + bp[1] * yr[1] + bp[2] * yr[2];
    C[2][2] -= br[0] * yr[0] + br[1] * yr[1] + br[2] * yr[2];
    C[2][1] = C[1][2];
    pt[1] -= bp[0] * lon[0] + bp[1] * lon[1] + bp[2] * lon[2];
    pt[2] -= br[0] * lon[0] + br[1] * lon[1] + br[2] * lon[2];
    solve_symmetric3(C, pt, lat);
    for (int i = 0; i < 3; i++) lon[i] -= yp[i] * lat[1] + yr[i] * lat[2];
}

/*
 * (U, W, Q; V, P, R) from the momenta. With c = M r_CM the first moment and J the inertia about
 * the CB, P = M v - c x omega + m_t xdot_t + m_b rdot_b (+ the added mass) and H = c x v + J omega
 * + m_b r_b x rdot_b + m_t r_t x xdot_t: the mass matrix [[A, B], [B^T, C]] in the blocks
 * longitudinal (U, W, Q) and lateral (V, P, R). B holds only what a rolled battery adds (c_y,
 * J_xy, J_yz). A is solved in the 2-D closed form; in the plane the lateral momenta, the internal
 * motions' lateral share and B are 0, and so are V, P, R.
 */
static void velocities_from_momenta(const GliderParams *p, const double *s, GliderPoint *o) {
    double m_t = s[STATE_TANK_MASS];
    double M = o->M, xc = o->x_CB_CM, zc = o->z_CB_CM;
    double m_U = M + p->added_mass_U, m_W = M + p->added_mass_W;
    double m_b = p->battery_mass, Y = o->battery_y, Z = o->battery_z, X = p->battery_x + s[STATE_BATTERY];
    double bdot = o->battery_rate, gdot = o->battery_roll_rate;
    /* momenta less what the internal motions carry: the battery's velocity in the hull is
     * (bdot, Z gdot, -Y gdot) and its r x rdot is (-(Y^2 + Z^2) gdot, Z bdot + X Y gdot, X Z gdot - Y bdot)
     * (the terms in Y and gdot are exact zeros in the plane) */
    double p1 = s[STATE_P_U] - m_t * o->x_CB_tank_rate - m_b * bdot;
    double p2 = s[STATE_P_W];
    double p3 = s[STATE_H_Q] - m_t * p->z_CB_tank * o->x_CB_tank_rate - m_b * Z * bdot;
    if (!o->in_plane) {
        p2 += m_b * Y * gdot;
        p3 -= m_b * X * Y * gdot;
    }
    LongitudinalBlock a;
    a.Mz = M * zc;
    a.Mx = M * xc;
    /* without added mass m_U = m_W = M exactly: no more divisions */
    a.inv_U = p->added_mass_U != 0.0 ? 1.0 / m_U : o->inv_M;
    a.inv_W = p->added_mass_W != 0.0 ? 1.0 / m_W : o->inv_M;
    a.pivot = o->I + p->added_inertia_Q - a.Mz * a.Mz * a.inv_U - a.Mx * a.Mx * a.inv_W;
    double lon[3], lat[3] = {0.0, 0.0, 0.0};
    solve_longitudinal(&a, p1, p2, p3, lon);
    if (!o->in_plane) {
        double pt[3] = {s[STATE_P_V] - m_b * Z * gdot, s[STATE_H_P] + m_b * p->battery_z * p->battery_z * gdot,
                        s[STATE_H_R] - m_b * (X * Z * gdot - Y * bdot)};
        lateral_velocities(p, s, &a, o, pt, lon, lat);
    }
    o->U = lon[0];
    o->W = lon[1];
    o->Q = lon[2];
    o->V = lat[0];
    o->P = lat[1];
    o->R = lat[2];
}

/* The body-to-start-frame rotation R = Rz(psi) Ry(theta) Rx(phi), written so that in the plane
 * (phi = psi = 0) the entries are exactly cos and sin of theta, 0 and 1. */
static void rotation(GliderPoint *o) {
    double st = o->sin_theta, ct = o->cos_theta, sf = o->sin_phi, cf = o->cos_phi, sp = o->sin_psi, cp = o->cos_psi;
    if (sf == 0.0 && sp == 0.0) {  /* level and on the start heading: the general entries' values, fewer products */
        double planar[3][3] = {{ct, 0.0, st}, {0.0, 1.0, 0.0}, {-st, 0.0, ct}};
        memcpy(o->rot, planar, sizeof planar);
        return;
    }
    o->rot[0][0] = cp * ct;
    o->rot[0][1] = cp * (st * sf) - sp * cf;
    o->rot[0][2] = cp * (st * cf) + sp * sf;
    o->rot[1][0] = sp * ct;
    o->rot[1][1] = cp * cf + sp * (st * sf);
    o->rot[1][2] = sp * (st * cf) - cp * sf;
    o->rot[2][0] = -st;
    o->rot[2][1] = ct * sf;
    o->rot[2][2] = ct * cf;
}

/* V / V_uw, the lift's scale out of the plane (see external_forces). */
static OUT_OF_LINE double lift_scale_of(const GliderPoint *o) {
    return o->V == 0.0 ? 1.0 : o->speed_uw > 0.0 ? o->speed / o->speed_uw : 0.0;
}

static void lateral_forces(const GliderParams *p, const GliderInputs *in, const signed char *side, GliderPoint *o,
                           double net_mass, double drag_coeff, double fu, double fw, double mq);

/* External generalized forces Q*, eq. (3.4) in 3-D, in the body frame about the CB. */
static void external_forces(const GliderParams *p, const GliderInputs *in, const signed char *side, GliderPoint *o) {
    /* weight minus buoyancy, along inertial z; buoyancy at the CB, of the volume under water */
    double net_mass = o->M - o->density * p->v * o->displaced_fraction;
    double net_weight = net_mass * p->g;
    double U = o->U, W = o->W, V = o->speed, a = o->alpha;
    /* inertial z in the body frame (the rotation's last row; in the plane (-sin, 0, cos) of theta) */
    double k1 = -o->sin_theta, k3 = o->cos_theta;
    if (!o->in_plane) k1 = o->rot[2][0], k3 = o->rot[2][2];
    /* Weight at the CM, buoyancy at the CB. */
    double fu = net_weight * k1;
    double fw = net_weight * k3;
    /* Moment of weight about the CB, r_CM x (M g k); the printed third row of (3.4)_2 is not this
     * (see the README). */
    double mq = -o->M * p->g * (o->z_CB_CM * o->sin_theta + o->x_CB_CM * k3);
    /* Drag D along -(U, V, W)/V and lift L along (W, 0, -U)/V_uw (V_uw = sqrt(U^2 + W^2)), both
     * V^2-scaled, so that D cos(a) = D U / V and no division by V is needed; lift_scale = V / V_uw,
     * exactly 1 in the plane. */
    double drag_coeff = p->K_D0 + p->K_D * a * a;
    double lift_scale = o->in_plane ? 1.0 : lift_scale_of(o);
    fu += V * (-drag_coeff * U + p->K_alpha * a * W * lift_scale);
    fw += V * (-drag_coeff * W - p->K_alpha * a * U * lift_scale);
    mq += -(p->K_M * a + p->K_Q * o->Q) * V * V;
    /* buoyancy spread along a hull at the surface: its first moment about the CB, (0, k3, -k2) rho v g arm */
    double buoyancy_moment = o->buoyancy_arm != 0.0 ? o->density * p->v * p->g * o->buoyancy_arm : 0.0;
    if (buoyancy_moment != 0.0) mq += buoyancy_moment * k3;
    /* damping linear in the rate (not in the paper): what holds a glider at rest, where V^2 vanishes */
    if (p->K_Q_linear != 0.0) mq -= p->K_Q_linear * o->Q;
    o->force[0] = fu;
    o->force[2] = fw;
    o->moment[1] = mq;
    o->force[1] = o->moment[0] = o->moment[2] = o->rudder = 0.0;
    if (!o->in_plane) lateral_forces(p, in, side, o, net_mass, drag_coeff, fu, fw, mq);  /* exact zeros in the plane */
}

/* The lateral forces and moments, and what the third dimension adds to fu, fw, mq (the longitudinal
 * ones external_forces computed): weight off the plane of symmetry, side-slip, rudder, the
 * rates, the water frame's acceleration. */
static OUT_OF_LINE void lateral_forces(const GliderParams *p, const GliderInputs *in, const signed char *side,
                                       GliderPoint *o, double net_mass, double drag_coeff, double fu, double fw,
                                       double mq) {
    double U = o->U, W = o->W, V = o->speed, net_weight = net_mass * p->g;
    double k1 = o->rot[2][0], k2 = o->rot[2][1], k3 = o->rot[2][2];
    double fv = net_weight * k2;
    double mp = o->M * p->g * (o->y_CB_CM * k3 - o->z_CB_CM * k2);
    double mr = o->M * p->g * (o->x_CB_CM * k2 - o->y_CB_CM * k1);
    /* the lateral hydrodynamics: drag of the sway, and the side forces along -e2 of the flow frame,
     * (U V / V_uw, -V_uw, W V / V_uw) / V in the body: the side-slip's K_beta beta V^2 and the rudder's lift
     * K_delta delta V^2. Both are lifts, across the flow, and do no work: a rudder's force along the body's e2
     * would push the glider along its path when it side-slips against the rudder (at a side-slip of some 40 deg
     * and the rudder at its limit, harder than the drag holds it back: the glider would speed up without end) */
    double beta = o->side_slip, delta = o->rudder = rudder_command(p, in, side);
    fv += -drag_coeff * V * o->V;
    double side_force = (p->K_beta * beta + p->K_delta * delta) * V;
    if (side_force != 0.0) {
        double uw = o->speed_uw;
        if (uw > 0.0) {
            fu += side_force * U * o->V / uw;
            fw += side_force * W * o->V / uw;
        } else {
            fu += side_force * o->V;
        }
        fv -= side_force * uw;
    }
    double q = V * V;
    mp += (-(p->K_MR * beta + p->K_P * o->P) + p->K_MR_delta * delta) * q;
    mr += (p->K_MY * beta - p->K_R * o->R + p->K_MY_delta * delta) * q;
    /* an asymmetric glider's lift (a twisted wing, a wing or fin set at an incidence) rolls and yaws it
     * in proportion to the angle of attack: opposite ways in a dive and a climb */
    if (p->K_MR_alpha != 0.0 || p->K_MY_alpha != 0.0) {
        mp += p->K_MR_alpha * o->alpha * q;
        mr += p->K_MY_alpha * o->alpha * q;
    }
    mp -= p->K_P_linear * o->P;
    mr -= p->K_R_linear * o->R;
    if (o->buoyancy_arm != 0.0) mr -= o->density * p->v * p->g * o->buoyancy_arm * k2;  /* (0, k3, -k2) rho v g arm */
    /* A water frame that accelerates (a current that changes in time) adds the apparent gravity
     * -a_c to g: a force -(M - rho v f) a_c and a moment -(M r_CM) x a_c, in body axes (the force's
     * buoyancy share scaled by current_pressure_gradient, below). */
    if (in->current_north_rate != 0.0 || in->current_east_rate != 0.0 || in->current_down_rate != 0.0) {
        double ax = in->current_north_rate * p->cos_heading0 + in->current_east_rate * p->sin_heading0;
        double ay = in->current_east_rate * p->cos_heading0 - in->current_north_rate * p->sin_heading0;
        double az = in->current_down_rate, b[3];
        for (int i = 0; i < 3; i++) b[i] = o->rot[0][i] * ax + o->rot[1][i] * ay + o->rot[2][i] * az;
        /* The pressure gradient that accelerates the water pushes the displaced volume as it pushes the water
         * (the buoyancy's share, rho v f); a steady current that varies in space has none, and the glider crossing
         * it feels the change along its path on its own mass alone (current_pressure_gradient 0). */
        double pushed = o->M - p->current_pressure_gradient * o->density * p->v * o->displaced_fraction;  /* 1: net_mass */
        fu -= pushed * b[0];
        fv -= pushed * b[1];
        fw -= pushed * b[2];
        double cx = o->M * o->x_CB_CM, cy = o->M * o->y_CB_CM, cz = o->M * o->z_CB_CM;
        mp -= cy * b[2] - cz * b[1];
        mq -= cz * b[0] - cx * b[2];
        mr -= cx * b[1] - cy * b[0];
    }
    o->force[0] = fu;
    o->force[1] = fv;
    o->force[2] = fw;
    o->moment[0] = mp;
    o->moment[1] = mq;
    o->moment[2] = mr;
}

/* Side-slip, roll, yaw and the current, out of the plane. */
static OUT_OF_LINE void out_of_plane(const GliderParams *p, const double *s, const GliderInputs *in, GliderPoint *o) {
    /* asin(V / speed); by atan where the flow has a component in the plane of symmetry (as alpha) */
    o->side_slip = o->V == 0.0 ? 0.0 : o->speed_uw > 0.0 ? atan(o->V / o->speed_uw) : atan2(o->V, o->speed_uw);
    sin_cos_or_zero(s[STATE_PHI], &o->sin_phi, &o->cos_phi);
    sin_cos_or_zero(s[STATE_PSI], &o->sin_psi, &o->cos_psi);
    o->current[0] = in->current_north * p->cos_heading0 + in->current_east * p->sin_heading0;
    o->current[1] = in->current_east * p->cos_heading0 - in->current_north * p->sin_heading0;
    o->current[2] = in->current_down;
    rotation(o);
}

/* plane: glider_in_plane(p, s, in), and the sides held (if any) those of the plane's commands: the lateral
 * terms, exact zeros there, are not computed (every longitudinal quantity is computed alike either way). */
static void evaluate(const GliderParams *p, const double *s, const GliderInputs *in, const signed char *side,
                     int plane, GliderPoint *o) {
    o->in_plane = plane;
    mass_properties(p, s, in, side, plane, o);
    o->density = p->rho + in->density_offset;
    velocities_from_momenta(p, s, o);
    double uw2 = o->U * o->U + o->W * o->W;
    o->speed_uw = sqrt(uw2);
    o->speed = plane ? o->speed_uw : sqrt(uw2 + o->V * o->V);
    /* atan2 by atan where the flow comes from ahead (U > 0, every glide): the same angle, for half
     * the cost of libm's atan2. At rest: no flow, no angle. */
    o->alpha = o->U > 0.0 ? atan(o->W / o->U) : (uw2 > 0.0) ? atan2(o->W, o->U) : 0.0;
    sin_cos(s[STATE_THETA], &o->sin_theta, &o->cos_theta);
    glider_immersion(p, s[STATE_Z], o->sin_theta, &o->displaced_fraction, &o->buoyancy_arm, &o->buoyancy_deficit);
    o->side_slip = o->sin_phi = o->sin_psi = 0.0;
    o->cos_phi = o->cos_psi = 1.0;
    o->current[0] = o->current[1] = o->current[2] = 0.0;
    if (!plane) out_of_plane(p, s, in, o);
    external_forces(p, in, side, o);
}

void glider_evaluate(const GliderParams *p, const double *s, const GliderInputs *in, GliderPoint *o) {
    evaluate(p, s, in, NULL, glider_in_plane(p, s, in), o);
    /* for the outputs and the invariants, whether the flight needed them or not */
    rotation(o);
    lateral_inertia(p, s, o);
}

int glider_attitude_singular(const GliderPoint *o, double margin) {
    return fabs(o->cos_theta) < margin && o->Q * o->sin_phi + o->R * o->cos_phi != 0.0;
}

static void kinematics(const GliderPoint *o, double position_rate[3], double angle_rate[3]) {
    /* over ground: R v through the water, then the current; the plane's terms first (2-D order) */
    if (o->in_plane) {  /* the rotation about e2 by theta, the 2-D model's kinematics */
        position_rate[0] = o->cos_theta * o->U + o->sin_theta * o->W;
        position_rate[2] = -o->sin_theta * o->U + o->cos_theta * o->W;
        position_rate[1] = angle_rate[0] = angle_rate[2] = 0.0;
        angle_rate[1] = o->Q;
        return;
    }
    for (int i = 0; i < 3; i++) position_rate[i] = o->rot[i][0] * o->U + o->rot[i][2] * o->W;
    for (int i = 0; i < 3; i++) position_rate[i] += o->rot[i][1] * o->V + o->current[i];
    /* Euler angle rates (Fossen 2.29); the 2-D theta' = Q exactly in the plane */
    double turning = o->Q * o->sin_phi + o->R * o->cos_phi;
    double yaw_rate = turning != 0.0 ? turning / o->cos_theta : 0.0;  /* cos(theta) of a double is never 0 */
    angle_rate[0] = o->P + yaw_rate * o->sin_theta;
    angle_rate[1] = o->Q * o->cos_phi - o->R * o->sin_phi;
    angle_rate[2] = yaw_rate;
}

void glider_kinematics(const GliderPoint *o, double position_rate[3], double angle_rate[3]) {
    kinematics(o, position_rate, angle_rate);
}

void glider_derivatives_on_branch(const GliderParams *p, const double *s, const GliderInputs *in,
                                  const signed char side[GLIDER_N_SWITCHES], int in_plane, double *ds) {
    GliderPoint o;
    evaluate(p, s, in, side, in_plane, &o);
    double pu = s[STATE_P_U], pv = s[STATE_P_V], pw = s[STATE_P_W];
    double hp = s[STATE_H_P], hq = s[STATE_H_Q], hr = s[STATE_H_R];
    double position_rate[3], angle_rate[3];
    kinematics(&o, position_rate, angle_rate);
    ds[STATE_X] = position_rate[0];
    ds[STATE_Y] = position_rate[1];
    ds[STATE_Z] = position_rate[2];
    ds[STATE_PHI] = angle_rate[0];
    ds[STATE_THETA] = angle_rate[1];
    ds[STATE_PSI] = angle_rate[2];
    /* Kirchhoff: P' = P x omega + F, H' = H x omega + P x v + M (omega = (P, Q, R), v = (U, V, W));
     * the 2-D model's terms first, in its order */
    ds[STATE_P_U] = o.force[0] - o.Q * pw;
    ds[STATE_P_W] = o.force[2] + o.Q * pu;
    ds[STATE_H_Q] = o.moment[1] + o.U * pw - o.W * pu;
    ds[STATE_P_V] = ds[STATE_H_P] = ds[STATE_H_R] = 0.0;
    if (!o.in_plane) {
        ds[STATE_P_U] += pv * o.R;
        ds[STATE_P_W] -= pv * o.P;
        ds[STATE_H_Q] += hr * o.P - hp * o.R;
        ds[STATE_P_V] = pw * o.P - pu * o.R + o.force[1];
        ds[STATE_H_P] = hq * o.R - hr * o.Q + (pv * o.W - pw * o.V) + o.moment[0];
        ds[STATE_H_R] = hp * o.Q - hq * o.P + (pu * o.V - pv * o.U) + o.moment[2];
    }
    ds[STATE_TANK_MASS] = o.tank_mass_rate;
    ds[STATE_BATTERY] = o.battery_rate;
    ds[STATE_BATTERY_ROLL] = o.battery_roll_rate;
}

void glider_derivatives(const GliderParams *p, const double *s, const GliderInputs *in, double *ds) {
    glider_derivatives_on_branch(p, s, in, NULL, glider_in_plane(p, s, in), ds);
}

void glider_state_from_velocities(const GliderParams *p, double x, double y, double z, double roll, double theta,
                                  double psi, const double nu[6], double tank_mass, double battery_offset,
                                  double battery_roll, const GliderInputs *in, double *s) {
    GliderPoint o;
    s[STATE_TANK_MASS] = tank_mass;
    s[STATE_BATTERY] = battery_offset;
    s[STATE_BATTERY_ROLL] = battery_roll;
    mass_properties(p, s, in, NULL, 0, &o);
    lateral_inertia(p, s, &o);
    double U = nu[0], V = nu[1], W = nu[2], P = nu[3], Q = nu[4], R = nu[5];
    double xdot_t = o.x_CB_tank_rate;
    double m_b = p->battery_mass, bdot = o.battery_rate, gdot = o.battery_roll_rate;
    double X = p->battery_x + battery_offset, Y = o.battery_y, Z = o.battery_z;
    double Mx = o.M * o.x_CB_CM, Mz = o.M * o.z_CB_CM, c_y = o.M * o.y_CB_CM;
    s[STATE_X] = x;
    s[STATE_Y] = y;
    s[STATE_Z] = z;
    s[STATE_PHI] = roll;
    s[STATE_THETA] = theta;
    s[STATE_PSI] = psi;
    s[STATE_P_U] = (o.M + p->added_mass_U) * U + o.M * o.z_CB_CM * Q + tank_mass * xdot_t + m_b * bdot - c_y * R;
    s[STATE_P_W] = (o.M + p->added_mass_W) * W - o.M * o.x_CB_CM * Q + c_y * P - m_b * Y * gdot;
    s[STATE_H_Q] = o.M * o.z_CB_CM * U - o.M * o.x_CB_CM * W + (o.I + p->added_inertia_Q) * Q
                 + tank_mass * p->z_CB_tank * xdot_t + m_b * Z * bdot + o.J_xy * P + o.J_yz * R + m_b * X * Y * gdot;
    s[STATE_P_V] = (o.M + p->added_mass_V) * V - Mz * P + Mx * R + m_b * Z * gdot;
    s[STATE_H_P] = -Mz * V + (o.J_xx + p->added_inertia_P) * P + o.J_xz * R + c_y * W + o.J_xy * Q
                 - m_b * p->battery_z * p->battery_z * gdot;
    s[STATE_H_R] = Mx * V + o.J_xz * P + (o.J_zz + p->added_inertia_R) * R - c_y * U + o.J_yz * Q
                 + m_b * (X * Z * gdot - Y * bdot);
}

void glider_invariants(const GliderParams *p, const double *s, const GliderPoint *o, GliderInvariants *out) {
    const double (*r)[3] = o->rot;
    double pu = s[STATE_P_U], pv = s[STATE_P_V], pw = s[STATE_P_W];
    double hp = s[STATE_H_P], hq = s[STATE_H_Q], hr = s[STATE_H_R];
    double x = s[STATE_X], y = s[STATE_Y], z = s[STATE_Z];
    double m_t = s[STATE_TANK_MASS];
    double *L = out->momentum, *H = out->angular_momentum;
    for (int i = 0; i < 3; i++) L[i] = r[i][0] * pu + r[i][2] * pw + r[i][1] * pv;
    /* L_O = R h_CB + r_CB x p; the 2-D model's y component first, h_Q + z p_x - x p_z */
    H[1] = r[1][1] * hq + (r[1][0] * hp + r[1][2] * hr) + z * L[0] - x * L[2];
    H[0] = r[0][0] * hp + r[0][1] * hq + r[0][2] * hr + y * L[2] - z * L[1];
    H[2] = r[2][0] * hp + r[2][1] * hq + r[2][2] * hr + x * L[1] - y * L[0];
    /* T = w^T M w / 2 with w = (U, W, Q, V, P, R, xdot_t, bdot, gdot): the 2-D model's terms, then the
     * lateral ones (the battery's velocity in the hull is (bdot, Z gdot, -Y gdot)) */
    double U = o->U, W = o->W, Q = o->Q, V = o->V, P = o->P, R = o->R;
    double xt = o->x_CB_tank_rate, bt = o->battery_rate, gt = o->battery_roll_rate, m_b = p->battery_mass;
    double X = p->battery_x + s[STATE_BATTERY], Y = o->battery_y, Z = o->battery_z;
    double Mx = o->M * o->x_CB_CM, Mz = o->M * o->z_CB_CM, c_y = o->M * o->y_CB_CM;
    double T = 0.5 * ((o->M + p->added_mass_U) * U * U + (o->M + p->added_mass_W) * W * W
                      + (o->I + p->added_inertia_Q) * Q * Q + m_t * xt * xt + m_b * bt * bt)
             + o->M * o->z_CB_CM * U * Q - o->M * o->x_CB_CM * W * Q
             + m_t * U * xt + m_t * p->z_CB_tank * Q * xt + m_b * U * bt + m_b * Z * Q * bt;
    T += 0.5 * ((o->M + p->added_mass_V) * V * V + (o->J_xx + p->added_inertia_P) * P * P
                + (o->J_zz + p->added_inertia_R) * R * R + m_b * p->battery_z * p->battery_z * gt * gt)
       - Mz * V * P + Mx * V * R + o->J_xz * P * R - c_y * U * R + c_y * W * P + o->J_xy * Q * P + o->J_yz * Q * R
       + m_b * (V * Z * gt - W * Y * gt - P * p->battery_z * p->battery_z * gt + Q * X * Y * gt + R * (X * Z * gt - Y * bt));
    /* inertial depth of the CM */
    double z_cm = z + r[2][0] * o->x_CB_CM + o->z_CB_CM * r[2][2] + r[2][1] * o->y_CB_CM;
    /* Buoyancy's potential rho v g (z - h D), D the hull's mean deficit (the point law's D(xi) with hull_length
     * 0), whose z-derivative is rho v g f and whose pitch derivative the buoyancy's moment: D = 0 under water. */
    out->mechanical_energy = T - o->M * p->g * z_cm + o->density * p->v * p->g * (z - p->hull_height * o->buoyancy_deficit);
}

const char *glider_check_params(const GliderParams *p) {
    const double all[] = {p->m_h, p->x_CB_h, p->z_CB_h, p->I_CM_h, p->I_CM_h_roll, p->I_CM_h_yaw, p->z_CB_tank,
                          p->x_CB_tank_empty, p->x_CB_tank_full, p->tank_capacity, p->pump_rate,
                          p->pump_time_constant, p->g, p->v, p->rho, p->K_D0, p->K_D, p->K_alpha, p->K_M, p->K_Q,
                          p->K_beta, p->K_MR, p->K_P, p->K_MY, p->K_R, p->K_delta, p->K_MY_delta, p->K_MR_delta,
                          p->K_MR_alpha, p->K_MY_alpha,
                          p->K_P_linear, p->K_Q_linear, p->K_R_linear,
                          p->added_mass_U, p->added_mass_W, p->added_inertia_Q, p->added_mass_V, p->added_inertia_P,
                          p->added_inertia_R, p->battery_mass, p->battery_x, p->battery_z, p->battery_speed,
                          p->battery_time_constant, p->battery_roll_limit, p->battery_roll_speed,
                          p->battery_roll_time_constant, p->rudder_limit, p->heading0, p->surface_z, p->hull_height, p->hull_length,
                          p->current_pressure_gradient};
    for (unsigned i = 0; i < sizeof all / sizeof all[0]; i++)
        if (!isfinite(all[i])) return "every parameter must be a finite number";
    if (!(p->m_h > 0.0)) return "the hull mass m_h must be positive";
    if (!(p->I_CM_h > 0.0)) return "the hull inertia I_CM_h must be positive (the mass matrix is singular otherwise)";
    if (!(p->I_CM_h_roll > 0.0 && p->I_CM_h_yaw > 0.0))
        return "the hull inertias I_CM_h_roll and I_CM_h_yaw must be positive (the mass matrix is singular otherwise)";
    if (!(p->v > 0.0)) return "the volume v must be positive";
    if (!(p->rho > 0.0)) return "the water density rho must be positive";
    if (!(p->g >= 0.0)) return "gravity g must not be negative";
    if (!(p->tank_capacity > 0.0)) return "tank_capacity must be positive";
    if (!(p->pump_rate > 0.0)) return "pump_rate must be positive";
    if (!(p->pump_time_constant > 0.0)) return "pump_time_constant must be positive";
    if (!(p->added_mass_U >= 0.0 && p->added_mass_W >= 0.0 && p->added_inertia_Q >= 0.0 && p->added_mass_V >= 0.0 &&
          p->added_inertia_P >= 0.0 && p->added_inertia_R >= 0.0))
        return "added masses and added inertias must not be negative";
    if (!(p->K_P_linear >= 0.0 && p->K_Q_linear >= 0.0 && p->K_R_linear >= 0.0))
        return "the linear rate dampings K_P_linear, K_Q_linear and K_R_linear must not be negative";
    if (!(p->battery_mass >= 0.0 && p->battery_mass < p->m_h))
        return "battery_mass must be at least 0 and less than m_h (the hull's mass includes it)";
    if (!(p->battery_speed > 0.0)) return "battery_speed must be positive";
    if (!(p->battery_time_constant > 0.0)) return "battery_time_constant must be positive";
    if (!(p->battery_roll_speed > 0.0)) return "battery_roll_speed must be positive";
    if (!(p->battery_roll_time_constant > 0.0)) return "battery_roll_time_constant must be positive";
    if (!(p->battery_roll_limit >= 0.0 && p->rudder_limit >= 0.0)) return "battery_roll_limit and rudder_limit must not be negative";
    if (!(p->hull_height > 0.0)) return "hull_height must be positive";
    if (!(p->hull_length >= 0.0)) return "hull_length must not be negative";
    if (!(p->current_pressure_gradient >= 0.0 && p->current_pressure_gradient <= 1.0))
        return "current_pressure_gradient must be between 0 and 1 (the share of the current's rate that is the water's own acceleration)";
    return 0;
}
