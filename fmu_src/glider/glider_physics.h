/*
 * Longitudinal dynamics of the hull + ballast-tank glider of Kostka and
 * Jarzebowska (JTAM 62(4), 2024), Section 3. No FMI in here.
 *
 * Frames: inertial x horizontal, z down; body frame at the centre of buoyancy
 * (CB), e1 forward, e3 down; pitch theta nose up positive.
 *
 * The state holds the body-frame momenta P = dT/dw of eq. (2.12) instead of
 * the quasi-velocities w = (U, W, Q): since M w' + M' w = d(M w)/dt, the
 * variable-mass equations become P' + G(w) P = Q*, and M' never has to be
 * formed. w is recovered from P by a closed-form 3x3 solve.
 */
#ifndef GLIDER_PHYSICS_H
#define GLIDER_PHYSICS_H

enum GliderState {
    STATE_X,          /* x of the CB, m */
    STATE_Z,          /* z (depth) of the CB, m */
    STATE_THETA,      /* pitch, rad */
    STATE_P_U,        /* body momentum along e1 (dT/dU), kg m/s */
    STATE_P_W,        /* body momentum along e3 (dT/dW), kg m/s */
    STATE_H_Q,        /* angular momentum about the CB (dT/dQ), kg m^2/s */
    STATE_TANK_MASS,  /* water in the tank, kg */
    STATE_BATTERY,    /* battery offset along e1 from battery_x, m */
    GLIDER_N_STATES
};

typedef struct {
    double m_h, x_CB_h, z_CB_h, I_CM_h;                 /* hull (Table 1) */
    double z_CB_tank, x_CB_tank_empty, x_CB_tank_full;  /* tank geometry */
    double tank_capacity, pump_rate, pump_time_constant;
    double g, v, rho;                                   /* environment */
    double K_D0, K_D, K_alpha, K_M, K_Q;                /* hydrodynamics */
    double added_mass_U, added_mass_W, added_inertia_Q; /* not in the paper: 0 by default */
    /* pitch battery (not in the paper: battery_mass 0 by default); part of m_h at offset 0 */
    double battery_mass, battery_x, battery_z, battery_speed, battery_time_constant;
    double surface_z, hull_height;                      /* sea surface (not in the paper) */
    /* derived by glider_derive(), so that the right-hand side does not divide by constants */
    double tank_x_per_kg, inv_pump_time_constant, inv_battery_time_constant, inv_hull_height;
    double hull_moment_x, hull_moment_z;  /* m_h x_CB_h and m_h z_CB_h */
    double hull_inertia_offset;           /* m_h (x_CB_h^2 + z_CB_h^2): the hull's CM inertia moved to the CB */
} GliderParams;

/* Fill the derived fields of p; call after setting the parameters. */
void glider_derive(GliderParams *p);

/* The commands: the two inputs. */
typedef struct {
    double ballast_mass;      /* kg of water commanded in the tank; the physics clamps it into [0, tank_capacity] */
    double battery_position;  /* m: commanded battery offset along e1 */
    double density_offset;    /* kg/m3: in-situ water density minus rho (0: the paper's water) */
} GliderInputs;

/* Everything that follows from one state and the commands. */
typedef struct {
    double M, inv_M;            /* total mass, eq. (3.1), and 1/M */
    double x_CB_tank;           /* tank water CM along e1 */
    double x_CB_CM, z_CB_CM;    /* glider CM from the CB, eq. (3.3)_1 */
    double I;                   /* pitch inertia about the CB, eq. (3.3)_2 */
    double tank_mass_rate;      /* pump flow, kg/s */
    double x_CB_tank_rate;      /* 4th quasi-velocity, d(x_CB_tank)/dt */
    double battery_rate;        /* battery velocity along e1, d(offset)/dt */
    double displaced_fraction;  /* of the volume v under water: 1 away from the surface */
    double density;             /* of the water around the glider, rho + density_offset */
    double U, W, Q;             /* quasi-velocities */
    double speed, alpha;        /* eq. (3.5) */
    double sin_theta, cos_theta;
    double force_U, force_W, moment_Q;  /* Q* of eq. (3.4): gravity + buoyancy + hydrodynamics */
} GliderPoint;

/* Tank CM law: linear in the fill between the empty and full positions. */
double glider_tank_x(const GliderParams *p, double tank_mass);

/* The pump law (GliderPoint.tank_mass_rate): a first-order approach to the command clamped into
 * [0, tank_capacity], limited to +-pump_rate; the battery's (battery_rate) alike, limited to
 * +-battery_speed. */

/* The right-hand side's kinks. Each rate limit of the form clamp(u, -limit, +limit) is smooth
 * except where u crosses +-limit; its two switching functions u - limit and u + limit are smooth
 * functions of the state and the commands, and the integrator lands on their zeros instead of
 * stepping across them. The pump gives the first two, the battery the next two; the last two are
 * the clamp of the ballast command into [0, tank_capacity] (u - tank_capacity and u), functions of
 * the inputs alone. */
#define GLIDER_N_SWITCHES 6
void glider_switching_functions(const GliderParams *p, const double *state, const GliderInputs *in,
                                double out[GLIDER_N_SWITCHES]);

/* dstate/dt with every rate limit held on one branch between switching points: side[i] (+1 or -1)
 * is the side of switching function i's zero to evaluate the law on, continued smoothly past the
 * zero (a step never sees a kink; the integrator lands on the zero and changes side there).
 * side[i] = 0: the plain law, as glider_derivatives. */
void glider_derivatives_on_branch(const GliderParams *p, const double *state, const GliderInputs *in,
                                  const signed char side[GLIDER_N_SWITCHES], double *dstate);

/* Fraction of the volume under water with the CB at depth z (smooth law, see the README). */
double glider_displaced_fraction(const GliderParams *p, double z);

void glider_evaluate(const GliderParams *p, const double *state, const GliderInputs *in, GliderPoint *out);

/* dstate/dt. */
void glider_derivatives(const GliderParams *p, const double *state, const GliderInputs *in, double *dstate);

/* Initial state from velocities: P = M w with the tank and the battery moving at their rates. */
void glider_state_from_velocities(const GliderParams *p, double x, double z, double theta,
                                  double U, double W, double Q, double tank_mass, double battery_offset,
                                  const GliderInputs *in, double *state);

/* Invariants in the inertial frame (for tests and users' checks). */
typedef struct {
    double momentum_x, momentum_z;  /* linear momentum */
    double angular_momentum;        /* about the inertial origin, y component */
    double mechanical_energy;       /* T + potential of weight and buoyancy */
} GliderInvariants;

void glider_invariants(const GliderParams *p, const double *state, const GliderPoint *pt,
                       GliderInvariants *out);

/* NULL when the parameters describe a glider we can simulate, else why not. */
const char *glider_check_params(const GliderParams *p);

#endif
