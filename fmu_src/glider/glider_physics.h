/*
 * The hull + ballast-tank glider of Kostka and Jarzebowska (JTAM 62(4), 2024), Section 3, in three
 * dimensions: the momentum form of their eq. (2.12) for the full rigid body with internal masses
 * (Leonard and Graver, IEEE J. Oceanic Eng. 26(4), 2001; Graver, Princeton 2005). No FMI in here;
 * docs/three-dimensions.md derives every equation.
 *
 * Frames: the inertial frame is that of the start, x along heading0, y to starboard, z down; the
 * body frame at the centre of buoyancy (CB), e1 forward, e2 to starboard, e3 down. Orientation by
 * Euler angles roll phi, pitch theta (nose up positive), yaw psi (ZYX, Fossen's marine convention),
 * psi from the start frame's x axis. In the vertical plane (phi = psi = 0, no sway, roll or yaw
 * motion) every longitudinal quantity is computed with the 2-D model's operations in its order and
 * the lateral terms are added after, as exact zeros: the paper's flight is the 2-D model's to the bit.
 *
 * The state holds the body-frame momenta P = dT/dv and H = dT/domega (about the CB) instead of the
 * velocities: P' = P x omega + F, H' = H x omega + P x v + M, so that the mass matrix's time
 * derivative is never formed. The velocities come from the momenta by block elimination of the
 * 6x6 mass matrix, which is the 2-D closed form in the plane.
 */
#ifndef GLIDER_PHYSICS_H
#define GLIDER_PHYSICS_H

enum GliderState {
    /* the 2-D model's states, in its order */
    STATE_X,            /* x of the CB, m */
    STATE_Z,            /* z (depth) of the CB, m */
    STATE_THETA,        /* pitch, rad */
    STATE_P_U,          /* body momentum along e1 (dT/dU), kg m/s */
    STATE_P_W,          /* body momentum along e3 (dT/dW), kg m/s */
    STATE_H_Q,          /* angular momentum about the CB along e2 (dT/dQ), kg m^2/s */
    STATE_TANK_MASS,    /* water in the tank, kg */
    STATE_BATTERY,      /* battery offset along e1 from battery_x, m */
    /* the third dimension */
    STATE_Y,            /* y of the CB, m */
    STATE_PHI,          /* roll, rad, starboard down positive */
    STATE_PSI,          /* yaw from the start frame's x axis, rad, clockwise seen from above */
    STATE_P_V,          /* body momentum along e2 (dT/dV), kg m/s */
    STATE_H_P,          /* angular momentum about the CB along e1 (dT/dP), kg m^2/s */
    STATE_H_R,          /* angular momentum about the CB along e3 (dT/dR), kg m^2/s */
    STATE_BATTERY_ROLL, /* battery's turn about e1, rad, its mass to starboard positive */
    GLIDER_N_STATES
};

/* The 2-D model's count of states: the integrator's error norm keeps its scale (see ode.h). */
#define GLIDER_PLANE_STATES 8

/* Which of the integrator's Jacobian columns are central differences: the third dimension's states
 * change sign in the mirror image of a flight (y -> -y), and a central difference in them is the
 * mirror image of the mirrored flight's, so that mirrored flights take the same steps and fly
 * mirrored to the bit; the plane's states keep the 2-D model's forward differences (and the paper's
 * flight its steps: in the plane the lateral columns multiply zeros). */
#define GLIDER_CENTRAL_DIFFERENCE(j) ((j) >= GLIDER_PLANE_STATES)

typedef struct {
    double m_h, x_CB_h, z_CB_h, I_CM_h;                 /* hull (Table 1); I_CM_h about e2 */
    double I_CM_h_roll, I_CM_h_yaw;                     /* the hull's inertia about e1 and e3 through its CM */
    double z_CB_tank, x_CB_tank_empty, x_CB_tank_full;  /* tank geometry */
    double tank_capacity, pump_rate, pump_time_constant;
    double g, v, rho;                                   /* environment */
    double K_D0, K_D, K_alpha, K_M, K_Q;                /* hydrodynamics, vertical plane (Table 1) */
    double K_beta, K_MR, K_P, K_MY, K_R;                /* side-slip and roll and yaw rate (3-D) */
    double K_delta, K_MY_delta, K_MR_delta;             /* the rudder */
    double K_MR_alpha, K_MY_alpha;                      /* roll and yaw moments of the lift (asymmetry: 0) */
    double K_P_linear, K_Q_linear, K_R_linear;          /* rate damping at any speed (not in the paper: 0) */
    double added_mass_U, added_mass_W, added_inertia_Q; /* not in the paper: 0 by default */
    double added_mass_V, added_inertia_P, added_inertia_R;
    /* pitch battery (not in the paper: battery_mass 0 by default); part of m_h at offset 0, roll 0 */
    double battery_mass, battery_x, battery_z, battery_speed, battery_time_constant;
    double battery_roll_limit, battery_roll_speed, battery_roll_time_constant;
    double rudder_limit;
    double heading0;                                    /* compass heading of the start frame's x axis */
    double surface_z, hull_height;                      /* sea surface (not in the paper) */
    double hull_length;                                 /* 0: buoyancy at the CB; else spread along e1 at the surface */
    double current_pressure_gradient;                   /* the current rate's share that the water's pressure gradient drives (1) */
    /* derived by glider_derive(), so that the right-hand side does not divide by constants */
    double tank_x_per_kg, inv_pump_time_constant, inv_battery_time_constant, inv_hull_height;
    double inv_battery_roll_time_constant;
    double hull_moment_x, hull_moment_z;  /* m_h x_CB_h and m_h z_CB_h */
    double hull_inertia_offset;           /* m_h (x_CB_h^2 + z_CB_h^2): the hull's CM inertia moved to the CB */
    double sin_heading0, cos_heading0;
} GliderParams;

/* Fill the derived fields of p; call after setting the parameters. */
void glider_derive(GliderParams *p);

/* The commands: the inputs, and the rates of the currents (the water frame's acceleration). */
typedef struct {
    double ballast_mass;      /* kg of water commanded in the tank; the physics clamps it into [0, tank_capacity] */
    double battery_position;  /* m: commanded battery offset along e1 */
    double density_offset;    /* kg/m3: in-situ water density minus rho (0: the paper's water) */
    double rudder_angle;      /* rad: commanded rudder; the physics clamps it into +-rudder_limit */
    double battery_roll;      /* rad: commanded battery roll; clamped into +-battery_roll_limit */
    double current_north, current_east, current_down;  /* m/s: the water's velocity (uniform), NED */
    double current_north_rate, current_east_rate, current_down_rate;  /* m/s2: its rates */
} GliderInputs;

/* Everything that follows from one state and the commands. */
typedef struct {
    double M, inv_M;            /* total mass, eq. (3.1), and 1/M */
    double x_CB_tank;           /* tank water CM along e1 */
    double x_CB_CM, y_CB_CM, z_CB_CM;  /* glider CM from the CB, eq. (3.3)_1 */
    double I;                   /* pitch inertia about the CB, eq. (3.3)_2 (J_yy) */
    double J_xx, J_zz, J_xz, J_xy, J_yz;  /* the rest of the inertia matrix about the CB */
    double battery_y, battery_z;  /* the battery's CM off the long axis (its roll moves it on a circle) */
    double tank_mass_rate;      /* pump flow, kg/s */
    double x_CB_tank_rate;      /* d(x_CB_tank)/dt */
    double battery_rate;        /* battery velocity along e1, d(offset)/dt */
    double battery_roll_rate;   /* d(battery roll)/dt */
    double rudder;              /* the rudder angle flown: the command within +-rudder_limit */
    int in_plane;               /* glider_in_plane: the lateral terms left out, as the exact zeros they are */
    double displaced_fraction;  /* of the volume v under water: 1 away from the surface */
    double buoyancy_arm;        /* (1/L) int s f ds over the hull's length: the buoyancy's first moment along e1, m */
    double buoyancy_deficit;    /* the hull's mean D(xi), for the buoyancy's potential */
    double density;             /* of the water around the glider, rho + density_offset */
    double U, V, W, P, Q, R;    /* body velocities through the water and rates */
    double speed, alpha, side_slip;  /* speed through the water, atan(W/U), asin(V/speed) */
    double speed_uw;            /* sqrt(U^2 + W^2): the speed in the body's plane of symmetry */
    double sin_theta, cos_theta, sin_phi, cos_phi, sin_psi, cos_psi;
    double rot[3][3];           /* body to start frame (rows: x, y, z of the start frame) */
    double current[3];          /* the water's velocity in the start frame */
    double force[3], moment[3]; /* gravity + buoyancy + hydrodynamics (+ the water frame's acceleration), body frame, about the CB */
} GliderPoint;

/* Tank CM law: linear in the fill between the empty and full positions. */
double glider_tank_x(const GliderParams *p, double tank_mass);

/* The right-hand side's kinks. Each rate limit of the form clamp(u, -limit, +limit) is smooth
 * except where u crosses +-limit; its two switching functions u - limit and u + limit are smooth
 * functions of the state and the commands, and the integrator lands on their zeros instead of
 * stepping across them. The pump gives the first two, the battery the next two, then the clamp of
 * the ballast command into [0, tank_capacity] (u - tank_capacity and u, functions of the inputs
 * alone), the battery roll's rate limit, the clamp of the roll command into +-battery_roll_limit,
 * and the clamp of the rudder command into +-rudder_limit. */
#define GLIDER_N_SWITCHES 12
/* The vertical plane's: the pump's, the battery's and the ballast command's (the 2-D model's six). */
#define GLIDER_PLANE_SWITCHES 6
/* The first n of them into out. */
void glider_switching_functions(const GliderParams *p, const double *state, const GliderInputs *in, int n,
                                double out[GLIDER_N_SWITCHES]);

/* 1 if the flight is in the vertical plane and stays there while the commands are these: a symmetric
 * glider (no roll or yaw moment of the lift, K_MR_alpha = K_MY_alpha = 0), level, on the start heading,
 * no sway, roll or yaw momentum, the battery unrolled (every state of the third dimension after y
 * exactly 0), the rudder amidships, no battery roll commanded and still water (the caller also holds
 * the rudder's and the roll's commands constant). The third dimension's derivatives are then exact
 * zeros (y's included: y may have any value), and stay so. */
int glider_in_plane(const GliderParams *p, const double *state, const GliderInputs *in);

/* dstate/dt with every rate limit held on one branch between switching points: side[i] (+1 or -1)
 * is the side of switching function i's zero to evaluate the law on, continued smoothly past the
 * zero (a step never sees a kink; the integrator lands on the zero and changes side there).
 * side NULL: the plain laws, as glider_derivatives. in_plane: glider_in_plane(p, state, in), with the
 * sides (if any) those of the plane's commands, which the caller knows for a whole integration call
 * (1 leaves out the lateral terms, which are exact zeros there; 0 computes them, as zeros or not). */
void glider_derivatives_on_branch(const GliderParams *p, const double *state, const GliderInputs *in,
                                  const signed char side[GLIDER_N_SWITCHES], int in_plane, double *dstate);

/* Fraction of the volume under water with the CB at depth z (smooth law, see the README). */
double glider_displaced_fraction(const GliderParams *p, double z);
/* The hull at the surface: its immersed fraction, the first moment of its buoyancy along e1 (m) and the mean
 * deficit of its potential, at the CB's depth z with sin(pitch) sin_theta. */
void glider_immersion(const GliderParams *p, double z, double sin_theta, double *fraction, double *arm, double *deficit);

void glider_evaluate(const GliderParams *p, const double *state, const GliderInputs *in, GliderPoint *out);

/* dstate/dt. */
void glider_derivatives(const GliderParams *p, const double *state, const GliderInputs *in, double *dstate);

/* 1 if the attitude at pt is within |cos(theta)| < margin of the vertical and the glider turns about
 * an axis that changes roll or yaw there (Q sin(phi) + R cos(phi) != 0): where roll-pitch-yaw angles
 * are singular and their rates grow as 1 / cos(theta). In the vertical plane that axis is e2 and
 * the rates stay finite (0 / cos(theta) = 0): the plane's flights go through the vertical. */
int glider_attitude_singular(const GliderPoint *pt, double margin);

/* The initial state: P and H from the velocities (the mass matrix with the tank, the battery and its
 * roll moving at their rates), the attitude roll, pitch, yaw. nu = (U, V, W, P, Q, R). */
void glider_state_from_velocities(const GliderParams *p, double x, double y, double z, double roll, double theta,
                                  double psi, const double nu[6], double tank_mass, double battery_offset,
                                  double battery_roll, const GliderInputs *in, double *state);

/* Invariants (for tests and users' checks), in the start frame, relative to the water. */
typedef struct {
    double momentum[3];          /* linear momentum */
    double angular_momentum[3];  /* about the start frame's origin */
    double mechanical_energy;    /* T + potential of weight and buoyancy */
} GliderInvariants;

void glider_invariants(const GliderParams *p, const double *state, const GliderPoint *pt, GliderInvariants *out);

/* Position rates over ground (start frame) and the Euler angle rates (roll, pitch, yaw), from pt. */
void glider_kinematics(const GliderPoint *pt, double position_rate[3], double angle_rate[3]);

/* NULL when the parameters describe a glider we can simulate, else why not. */
const char *glider_check_params(const GliderParams *p);

#endif
