/*
 * The glider as a model of the FMI layers (fmu_model.h): its variables by value reference, the
 * checks on what is set, initialization, the communication step on the integrator, derivatives
 * for model exchange, and its state as plain bytes. No FMI version in here.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_model.h"
#include "glider_physics.h"
#include "ode.h"

/* Compile-time check: modelDescription.xml and glider_physics.h agree on the continuous states. */
typedef char model_description_has_the_physics_states[(N_MODEL_STATES == GLIDER_N_STATES) ? 1 : -1];

static const unsigned STATE_VRS[GLIDER_N_STATES] = MODEL_STATE_VRS;
static const unsigned DERIVATIVE_VRS[GLIDER_N_STATES] = MODEL_DERIVATIVE_VRS;
static const unsigned INPUT_VRS[N_MODEL_INPUTS] = MODEL_INPUT_VRS;

/* Everything that an FMU state saves: the simulation, and nothing of the host's. */
typedef struct {
    double values[N_VARIABLES];      /* every variable, indexed by value reference */
    double state[GLIDER_N_STATES];
    OdeSolver solver;
    double time;
    double stop_time;
    double experiment_tolerance;     /* from the experiment set-up, 0 if not given */
    /* Each input between communication points: values[INPUT_VRS[j]] + rate[j] * (t - since[j]). */
    double rate[N_MODEL_INPUTS];
    double since[N_MODEL_INPUTS];
    /* Each input's integral from the start to since[j]: the water's displacement, for the currents. */
    double integral[N_MODEL_INPUTS];
    int stop_time_defined;
    int outputs_stale;               /* values[] of outputs need recomputing */
    int input_changed;               /* an input's function changed since the last step */
    /* the input functions the last step flew (co-simulation) or the last derivatives saw (model exchange) */
    double integrated_value[N_MODEL_INPUTS], integrated_rate[N_MODEL_INPUTS], integrated_time[N_MODEL_INPUTS];
} Core;

struct Model {
    const FmuHost *host;
    Core core;
    GliderParams params;             /* derived from core.values */
    int in_plane;                    /* the integration call under way stays in the vertical plane */
};

#define log_message(m, ...) fmu_log((m)->host, __VA_ARGS__)
#define LOG_ERROR_MSG(m, ...) fmu_log((m)->host, FMU_ERROR, LOG_ERROR, __VA_ARGS__)

/* ------------------------------------------------------------------ model glue */

static void params_from_values(Model *m) {
    const double *v = m->core.values;
    GliderParams *p = &m->params;
    p->m_h = v[VR_m_h];
    p->x_CB_h = v[VR_x_CB_h];
    p->z_CB_h = v[VR_z_CB_h];
    p->I_CM_h = v[VR_I_CM_h];
    p->I_CM_h_roll = v[VR_I_CM_h_roll];
    p->I_CM_h_yaw = v[VR_I_CM_h_yaw];
    p->z_CB_tank = v[VR_z_CB_tank];
    p->x_CB_tank_empty = v[VR_x_CB_tank_empty];
    p->x_CB_tank_full = v[VR_x_CB_tank_full];
    p->tank_capacity = v[VR_tank_capacity];
    p->pump_rate = v[VR_pump_rate];
    p->pump_time_constant = v[VR_pump_time_constant];
    p->g = v[VR_g];
    p->v = v[VR_v];
    p->rho = v[VR_rho];
    p->K_D0 = v[VR_K_D0];
    p->K_D = v[VR_K_D];
    p->K_alpha = v[VR_K_alpha];
    p->K_M = v[VR_K_M];
    p->K_Q = v[VR_K_Q];
    p->K_beta = v[VR_K_beta];
    p->K_MR = v[VR_K_MR];
    p->K_P = v[VR_K_P];
    p->K_MY = v[VR_K_MY];
    p->K_R = v[VR_K_R];
    p->K_delta = v[VR_K_delta];
    p->K_MY_delta = v[VR_K_MY_delta];
    p->K_MR_delta = v[VR_K_MR_delta];
    p->K_MR_alpha = v[VR_K_MR_alpha];
    p->K_MY_alpha = v[VR_K_MY_alpha];
    p->K_P_linear = v[VR_K_P_linear];
    p->K_Q_linear = v[VR_K_Q_linear];
    p->K_R_linear = v[VR_K_R_linear];
    p->added_mass_U = v[VR_added_mass_U];
    p->added_mass_W = v[VR_added_mass_W];
    p->added_inertia_Q = v[VR_added_inertia_Q];
    p->added_mass_V = v[VR_added_mass_V];
    p->added_inertia_P = v[VR_added_inertia_P];
    p->added_inertia_R = v[VR_added_inertia_R];
    p->battery_mass = v[VR_battery_mass];
    p->battery_x = v[VR_battery_x];
    p->battery_z = v[VR_battery_z];
    p->battery_speed = v[VR_battery_speed];
    p->battery_time_constant = v[VR_battery_time_constant];
    p->battery_roll_limit = v[VR_battery_roll_limit];
    p->battery_roll_speed = v[VR_battery_roll_speed];
    p->battery_roll_time_constant = v[VR_battery_roll_time_constant];
    p->rudder_limit = v[VR_rudder_limit];
    p->heading0 = v[VR_heading0];
    p->surface_z = v[VR_surface_z];
    p->hull_height = v[VR_hull_height];
    p->hull_length = v[VR_hull_length];
    p->current_pressure_gradient = v[VR_current_pressure_gradient];
    glider_derive(p);
}

/* The commands a servo stops at the end of: the ballast within [0, tank_capacity], the rudder within
 * +-rudder_limit, the battery's roll within +-battery_roll_limit. */
typedef struct {
    unsigned vr, limit_vr;
    int symmetric;  /* [-limit, limit], else [0, limit] */
    const char *unit;
} ClampedInput;

static const ClampedInput CLAMPED[] = {{VR_ballast_mass, VR_tank_capacity, 0, "kg"},
                                       {VR_rudder_angle, VR_rudder_limit, 1, "rad"},
                                       {VR_battery_roll, VR_battery_roll_limit, 1, "rad"}};

static int is_clamped_input(unsigned vr) {
    for (unsigned i = 0; i < sizeof CLAMPED / sizeof CLAMPED[0]; i++)
        if (CLAMPED[i].vr == vr) return 1;
    return 0;
}

/* The command x of input vr within its range (the limits from values); a limit that is not (yet) valid
 * does not clamp (the parameter check refuses it). */
static double clamped(const double *values, unsigned vr, double x) {
    for (unsigned i = 0; i < sizeof CLAMPED / sizeof CLAMPED[0]; i++) {
        const ClampedInput *c = &CLAMPED[i];
        double limit = values[c->limit_vr];
        if (c->vr != vr) continue;
        if (c->symmetric) return limit >= 0.0 ? (x < -limit ? -limit : x > limit ? limit : x) : x;
        return x < 0.0 ? 0.0 : (limit > 0.0 && x > limit) ? limit : x;
    }
    return x;
}

/* 1 if the command x of input vr is beyond its servo's end, with the warning logged. The command is kept
 * as it is: the physics clamps it wherever it is evaluated (a ramp that starts beyond an end comes back
 * within it where the command itself does, at a located kink, whatever the communication points). */
static int warn_if_clamped(const Model *m, const char *function, const double *values, unsigned vr, double x) {
    for (unsigned i = 0; i < sizeof CLAMPED / sizeof CLAMPED[0]; i++) {
        const ClampedInput *c = &CLAMPED[i];
        double limit = values[c->limit_vr], lo = c->symmetric ? -limit : 0.0, flown = clamped(values, vr, x);
        if (c->vr != vr || flown == x) continue;
        if (c->symmetric)
            log_message(m, FMU_WARNING, LOG_WARNING, "%s: %s %g %s is outside [-%s, %s] = [%g, %g] %s; clamped to %g %s",
                        function, VARIABLES[vr].name, x, c->unit, VARIABLES[c->limit_vr].name,
                        VARIABLES[c->limit_vr].name, lo, limit, c->unit, flown, c->unit);
        else
            log_message(m, FMU_WARNING, LOG_WARNING, "%s: %s %g %s is outside [0, %s = %g %s]; clamped to %g %s",
                        function, VARIABLES[vr].name, x, c->unit, VARIABLES[c->limit_vr].name, limit, c->unit, flown,
                        c->unit);
        return 1;
    }
    return 0;
}

/* -1, or the index of vr among the inputs. */
static int input_index(unsigned vr) {
    for (int j = 0; j < N_MODEL_INPUTS; j++)
        if (INPUT_VRS[j] == vr) return j;
    return -1;
}

/* Input j at time t: the value set, plus its ramp. A ballast ramp may run past the tank's ends
 * between communication points: the physics clamps it there, as a located kink. */
static double input_at(const Model *m, int j, double t) {
    const Core *k = &m->core;
    return k->values[INPUT_VRS[j]] + k->rate[j] * (t - k->since[j]);
}

/* The integral of input j from the start to time t (at or after since[j]): exact for the ramps. */
static double input_integral(const Core *k, int j, double t) {
    double dt = t - k->since[j];
    return k->integral[j] + (k->values[INPUT_VRS[j]] + 0.5 * k->rate[j] * dt) * dt;
}

/* Input j gets a new value or rate now: its integral so far is kept, and its ramp starts again now. */
static void restart_input(Core *k, int j) {
    k->integral[j] = input_integral(k, j, k->time);
    k->since[j] = k->time;
}

/* Every input at time t, as the physics takes them, and the currents' rates. */
static GliderInputs inputs_at(const Model *m, double t) {
    const double *rate = m->core.rate;
    GliderInputs in = {input_at(m, INPUT_ballast_mass, t), input_at(m, INPUT_battery_position, t),
                       input_at(m, INPUT_density_offset, t), input_at(m, INPUT_rudder_angle, t),
                       input_at(m, INPUT_battery_roll, t), input_at(m, INPUT_current_north, t),
                       input_at(m, INPUT_current_east, t), input_at(m, INPUT_current_down, t),
                       rate[INPUT_current_north], rate[INPUT_current_east], rate[INPUT_current_down]};
    return in;
}

/* The same in an integration call that stays in the vertical plane, where the rudder's, the battery
 * roll's and the currents' inputs are 0 and held (stays_in_plane): the plane's three. */
static GliderInputs plane_inputs_at(const Model *m, double t) {
    GliderInputs in = {input_at(m, INPUT_ballast_mass, t), input_at(m, INPUT_battery_position, t),
                       input_at(m, INPUT_density_offset, t), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    return in;
}

/* An angle wrapped into [0, 2 pi). */
static double wrap_angle(double angle) {
    const double two_pi = 6.283185307179586;
    double wrapped = fmod(angle, two_pi);
    if (wrapped < 0.0) wrapped += two_pi;
    return wrapped < two_pi ? wrapped : 0.0;
}

/* 1 if every input now continues the function last integrated (co-simulation) or last evaluated
 * (model exchange): the same rate, and the same value now to rounding (a master's interpolation
 * of a held value may differ in the last bits). */
static int inputs_continue(const Core *k) {
    for (int j = 0; j < N_MODEL_INPUTS; j++) {
        double now = k->values[INPUT_VRS[j]] + k->rate[j] * (k->time - k->since[j]);
        double before = k->integrated_value[j] + k->integrated_rate[j] * (k->time - k->integrated_time[j]);
        if (k->rate[j] != k->integrated_rate[j] || !(fabs(now - before) <= 4 * DBL_EPSILON * fmax(1.0, fabs(before))))
            return 0;
    }
    return 1;
}

/* The input functions now are the ones integrated (or evaluated). */
static void inputs_integrated(Core *k) {
    for (int j = 0; j < N_MODEL_INPUTS; j++) {
        k->integrated_value[j] = k->values[INPUT_VRS[j]];
        k->integrated_rate[j] = k->rate[j];
        k->integrated_time[j] = k->since[j];
    }
}

static void compute_outputs(Model *m) {
    Core *k = &m->core;
    GliderPoint pt;
    GliderInvariants inv;
    double ds[GLIDER_N_STATES];
    double *v = k->values;
    const double *s = k->state;
    GliderInputs in = inputs_at(m, k->time);
    glider_evaluate(&m->params, s, &in, &pt);
    glider_invariants(&m->params, s, &pt, &inv);
    glider_derivatives(&m->params, s, &in, ds);
    for (int i = 0; i < GLIDER_N_STATES; i++) {
        v[STATE_VRS[i]] = s[i];
        v[DERIVATIVE_VRS[i]] = ds[i];
    }
    const GliderParams *p = &m->params;
    v[VR_U] = pt.U;
    v[VR_V] = pt.V;
    v[VR_W] = pt.W;
    v[VR_P] = pt.P;
    v[VR_Q] = pt.Q;
    v[VR_R] = pt.R;
    v[VR_speed] = pt.speed;
    v[VR_alpha] = pt.alpha;
    v[VR_side_slip] = pt.side_slip;
    /* the velocity through the water, in the start frame: its angle above the horizontal */
    double through_water[3];
    for (int i = 0; i < 3; i++) through_water[i] = pt.rot[i][0] * pt.U + pt.rot[i][2] * pt.W + pt.rot[i][1] * pt.V;
    /* the horizontal part in a level frame on the glider's heading, so that no yaw enters it */
    double level_x = pt.cos_theta * pt.U + pt.sin_theta * (pt.sin_phi * pt.V + pt.cos_phi * pt.W);
    double level_y = pt.cos_phi * pt.V - pt.sin_phi * pt.W;
    v[VR_glide_path_angle] = atan2(-through_water[2], hypot(level_x, level_y));
    v[VR_heading] = wrap_angle(p->heading0 + s[STATE_PSI]);
    v[VR_north] = s[STATE_X] * p->cos_heading0 - s[STATE_Y] * p->sin_heading0;
    v[VR_east] = s[STATE_X] * p->sin_heading0 + s[STATE_Y] * p->cos_heading0;
    /* through the water: less the water's own displacement, as a speed log and a compass would add it up */
    v[VR_water_north] = v[VR_north] - input_integral(k, INPUT_current_north, k->time);
    v[VR_water_east] = v[VR_east] - input_integral(k, INPUT_current_east, k->time);
    v[VR_north_rate] = through_water[0] * p->cos_heading0 - through_water[1] * p->sin_heading0 + in.current_north;
    v[VR_east_rate] = through_water[0] * p->sin_heading0 + through_water[1] * p->cos_heading0 + in.current_east;
    v[VR_x_CB_tank] = pt.x_CB_tank;
    v[VR_x_CB_CM] = pt.x_CB_CM;
    v[VR_y_CB_CM] = pt.y_CB_CM;
    v[VR_z_CB_CM] = pt.z_CB_CM;
    v[VR_net_buoyancy] = (pt.density * m->params.v * pt.displaced_fraction - pt.M) * m->params.g;
    v[VR_displaced_volume] = m->params.v * pt.displaced_fraction;
    v[VR_momentum_x] = inv.momentum[0];
    v[VR_momentum_y] = inv.momentum[1];
    v[VR_momentum_z] = inv.momentum[2];
    v[VR_angular_momentum_x] = inv.angular_momentum[0];
    v[VR_angular_momentum] = inv.angular_momentum[1];
    v[VR_angular_momentum_z] = inv.angular_momentum[2];
    v[VR_mechanical_energy] = inv.mechanical_energy;
    v[VR_integrator_steps] = (double)k->solver.steps;
    v[VR_rhs_evaluations] = (double)k->solver.rhs_evals;
    v[VR_stiff_steps] = (double)k->solver.stiff_steps;
    k->outputs_stale = 0;
}

/* The initial state: the tank holds the commanded mass, the battery sits at its commanded offset and
 * roll, velocities from U0, V0, W0, P0, Q0, R0, attitude roll0, theta0 and yaw 0 (the start frame is
 * the glider's heading heading0). */
static void initial_state(Model *m) {
    const double *v = m->core.values;
    params_from_values(m);
    GliderInputs in = inputs_at(m, m->core.time);
    in.ballast_mass = clamped(v, VR_ballast_mass, in.ballast_mass);
    in.battery_roll = clamped(v, VR_battery_roll, in.battery_roll);
    const double nu[6] = {v[VR_U0], v[VR_V0], v[VR_W0], v[VR_P0], v[VR_Q0], v[VR_R0]};
    glider_state_from_velocities(&m->params, v[VR_x0], v[VR_y0], v[VR_z0], v[VR_roll0], v[VR_theta0], 0.0, nu,
                                 in.ballast_mass, in.battery_position, in.battery_roll, &in, m->core.state);
    m->core.outputs_stale = 1;
}

static void rhs(void *context, const signed char *side, double t, const double *y, double *dydt) {
    const Model *m = (const Model *)context;
    GliderInputs in = m->in_plane ? plane_inputs_at(m, t) : inputs_at(m, t);
    glider_derivatives_on_branch(&m->params, y, &in, side, m->in_plane, dydt);
}

static void switching(void *context, double t, const double *y, int n, double *g) {
    const Model *m = (const Model *)context;
    GliderInputs in = m->in_plane ? plane_inputs_at(m, t) : inputs_at(m, t);
    glider_switching_functions(&m->params, y, &in, n, g);
}

/* The flight stays in the vertical plane over the step: there (glider_in_plane) and the rudder's and
 * the battery roll's commands held (the currents' rates are the physics' to check), so that the
 * integrator leaves the third dimension out (it would add exact zeros). */
static int stays_in_plane(const Model *m) {
    GliderInputs in = inputs_at(m, m->core.time);
    return m->core.rate[INPUT_rudder_angle] == 0.0 && m->core.rate[INPUT_battery_roll] == 0.0 &&
           glider_in_plane(&m->params, m->core.state, &in);
}

/* Why a flight stopped, where its state says it:
 * - at the vertical attitude: within 1e-3 of cos(theta) = 0 with roll or yaw motion, the Euler angle rates grow
 *   without bound;
 * - with the flow from abeam (within 1e-6 of the body's e2): the lift's and the side force's directions in the
 *   plane of symmetry, (W, 0, -U) / V_uw, turn by 180 deg as the flow crosses e2, and an integrator chatters on
 *   that discontinuity until its steps run out. */
static const char *const VERTICAL = "pitch reached the vertical (|theta| = 90 deg) with roll or yaw motion, where "
                                    "roll-pitch-yaw angles are singular";
static const char *const ABEAM = "the flow came from abeam (side-slip +-90 deg, U = W = 0), where the lift's direction "
                                 "in the plane of symmetry is undefined and the forces jump";

static const char *why_stopped(const Model *m, const char *otherwise) {
    GliderPoint pt;
    GliderInputs in = inputs_at(m, m->core.time);
    glider_evaluate(&m->params, m->core.state, &in, &pt);
    if (glider_attitude_singular(&pt, 1e-3)) return VERTICAL;
    if (pt.speed > 0.0 && pt.speed_uw <= 1e-6 * pt.speed) return ABEAM;
    return otherwise;
}

/* A value the model cannot give at these states (finite states far outside the model's range):
 * an error in model exchange, a discard in co-simulation (the master may roll back). */
static FmuStatus not_finite(Model *m, const char *function, const char *name, double value) {
    FmuStatus status = m->host->model_exchange ? FMU_ERROR : FMU_DISCARD;
    log_message(m, status, status == FMU_ERROR ? LOG_ERROR : LOG_DISCARD, "%s: %s is %g at t = %.17g s: %s", function,
                name, value, m->core.time,
                why_stopped(m, "the states and parameters are outside the range the model can evaluate"));
    return status;
}

/* ------------------------------------------------------------------ the contract */

void model_reset(Model *m) {
    Core *k = &m->core;
    memset(k, 0, sizeof *k);
    for (int i = 0; i < N_VARIABLES; i++) k->values[i] = VARIABLES[i].start;
    initial_state(m);
    compute_outputs(m);
}

Model *model_new(const FmuHost *host) {
    Model *m = (Model *)calloc(1, sizeof *m);
    if (!m) return NULL;
    m->host = host;
    model_reset(m);
    return m;
}

void model_free(Model *m) { free(m); }

double model_time(const Model *m) { return m->core.time; }

FmuStatus model_setup_experiment(Model *m, const char *function, int tolerance_defined, double tolerance,
                                 double start_time, int stop_time_defined, double stop_time) {
    if (!isfinite(start_time)) {
        LOG_ERROR_MSG(m, "%s: startTime must be finite (got %g)", function, start_time);
        return FMU_ERROR;
    }
    if (stop_time_defined && !(isfinite(stop_time) && stop_time >= start_time)) {
        LOG_ERROR_MSG(m, "%s: stopTime must be finite and not before startTime (got %g)", function, stop_time);
        return FMU_ERROR;
    }
    const VariableInfo *tol = &VARIABLES[VR_tolerance]; /* the same bounds as the parameter's */
    if (tolerance_defined && !(isfinite(tolerance) && tolerance >= tol->min && tolerance <= tol->max)) {
        LOG_ERROR_MSG(m, "%s: tolerance must be in [%g, %g] (got %g)", function, tol->min, tol->max, tolerance);
        return FMU_ERROR;
    }
    Core *k = &m->core;
    k->time = start_time;
    for (int j = 0; j < N_MODEL_INPUTS; j++) k->since[j] = start_time, k->integral[j] = 0.0;
    k->stop_time_defined = stop_time_defined ? 1 : 0;
    k->stop_time = stop_time;
    k->experiment_tolerance = tolerance_defined ? tolerance : 0.0;
    return FMU_OK;
}

FmuStatus model_exit_initialization(Model *m, const char *function) {
    Core *k = &m->core;
    params_from_values(m);
    const char *problem = glider_check_params(&m->params);
    if (problem) {
        LOG_ERROR_MSG(m, "%s: %s", function, problem);
        return FMU_ERROR;
    }
    /* the commands against their servos' final limits (in initialization a limit may be set after its command) */
    FmuStatus status = FMU_OK;
    for (unsigned i = 0; i < sizeof CLAMPED / sizeof CLAMPED[0]; i++)
        if (warn_if_clamped(m, function, k->values, CLAMPED[i].vr, k->values[CLAMPED[i].vr])) status = FMU_WARNING;
    /* A master's tolerance is taken only when it is tighter than the FMU's `tolerance` parameter:
     * masters pass a tolerance whatever their user configured (0.1 and 1e-4 are common defaults),
     * and a looser one would degrade the flight silently. A user who wants a looser tolerance sets
     * the parameter. */
    double rtol = k->values[VR_tolerance];
    if (k->experiment_tolerance > 0.0 && k->experiment_tolerance < rtol) {
        rtol = k->experiment_tolerance;
    } else if (k->experiment_tolerance > rtol) {
        log_message(m, FMU_WARNING, LOG_WARNING,
                    "%s: the master's tolerance %g is looser than the FMU's tolerance "
                    "parameter %g; integrating at %g (set the parameter to loosen it)",
                    function, k->experiment_tolerance, rtol, rtol);
    }
    /* The error norm is the root of the summed squares over all states divided by the 2-D model's
     * eight (ODE_NORM_DIM, ode.h); of those eight the battery offset has no error while the battery
     * rests, and the third dimension's states none in the vertical plane. Scaled so, the tolerance
     * keeps meaning the RMS over the seven states of the paper's model, and the paper's flights do not
     * change (to the bit: the arithmetic is the 2-D model's). */
    double rms_share = sqrt((double)(GLIDER_PLANE_STATES - 1) / GLIDER_PLANE_STATES);
    ode_init(&k->solver, rtol * rms_share, rtol * rms_share);
    initial_state(m);
    if (m->host->model_exchange) inputs_integrated(k); /* the master's solver starts on these */
    log_message(m, FMU_OK, LOG_ALL, "initialized at t = %g s with tolerance %g", k->time, rtol);
    return status;
}

FmuStatus model_get(Model *m, const char *function, int initializing, const unsigned vr[], size_t n,
                    double value[]) {
    if (initializing) initial_state(m); /* follow the values set so far */
    if (m->core.outputs_stale) compute_outputs(m);
    for (size_t i = 0; i < n; i++) value[i] = m->core.values[vr[i]];
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(value[i])) return not_finite(m, function, VARIABLES[vr[i]].name, value[i]);
    }
    return FMU_OK;
}

FmuStatus model_set(Model *m, const char *function, VariablePhase phase, const unsigned vr[], size_t n,
                    const double value[], int keep_rates) {
    Core *k = &m->core;
    /* Check every value first, so that a rejected call changes nothing. */
    for (size_t i = 0; i < n; i++) {
        const VariableInfo *info = &VARIABLES[vr[i]];
        const char *why = variable_why_not_settable(vr[i], phase);
        if (why) {
            LOG_ERROR_MSG(m, "%s: cannot set %s: %s", function, info->name, why);
            return FMU_ERROR;
        }
        if (!isfinite(value[i])) {
            LOG_ERROR_MSG(m, "%s: %s must be a finite number (got %g); the value is not changed", function,
                          info->name, value[i]);
            return FMU_ERROR;
        }
        if (vr[i] == VR_density_offset && !(value[i] > -k->values[VR_rho])) {
            LOG_ERROR_MSG(m, "%s: density_offset = %g kg/m3 would make the water's density rho + "
                             "density_offset not positive; the value is not changed", function, value[i]);
            return FMU_ERROR;
        }
        if (!is_clamped_input(vr[i]) && (value[i] < info->min || value[i] > info->max)) {
            LOG_ERROR_MSG(m, "%s: %s = %g is outside its range [%g, %g]; the value is not changed", function,
                          info->name, value[i], info->min, info->max);
            return FMU_ERROR;
        }
    }
    FmuStatus status = FMU_OK;
    for (size_t i = 0; i < n; i++) {
        double x = value[i];
        /* in initialization its limit may still change: model_exit_initialization warns against the final one */
        if (phase != PHASE_BEFORE_INITIALIZED && warn_if_clamped(m, function, k->values, vr[i], x)) status = FMU_WARNING;
        int j = input_index(vr[i]);
        if (j >= 0) {
            /* A new value starts a new staircase step, or a new ramp. */
            double rate = keep_rates ? k->rate[j] : 0.0;
            if (x != input_at(m, j, k->time) || k->rate[j] != rate) k->input_changed = 1;
            restart_input(k, j);
            k->rate[j] = rate;
        }
        k->values[vr[i]] = x;
    }
    k->outputs_stale = 1;
    return status;
}

FmuStatus model_set_input_rate(Model *m, const char *function, int input, double rate) {
    (void)function;
    Core *k = &m->core;
    /* The ramp starts from the input's value set last, now. */
    if (rate != k->rate[input]) k->input_changed = 1;
    restart_input(k, input);
    k->rate[input] = rate;
    k->outputs_stale = 1;
    return FMU_OK;
}

double model_input_rate(const Model *m, int input) { return m->core.rate[input]; }

FmuStatus model_do_step(Model *m, const char *function, double t, double h) {
    Core *k = &m->core;
    double t_end = t + h;
    if (!(t_end > k->time)) {
        LOG_ERROR_MSG(m, "%s: h = %g is too small to advance time from %.17g s", function, h, k->time);
        return FMU_ERROR;
    }
    if (k->stop_time_defined && t_end > k->stop_time + 1e-9 * fmax(1.0, fabs(k->stop_time))) {
        LOG_ERROR_MSG(m, "%s: the step would end at %.17g s, after the stop time %.17g s", function, t_end,
                      k->stop_time);
        return FMU_ERROR;
    }
    /* set values are checked when set; a ramp could still take the water's density through zero
     * inside the step (it is linear, so its end tells) */
    double density_end = k->values[VR_rho] + input_at(m, INPUT_density_offset, t_end);
    if (!(density_end > 0.0)) {
        LOG_ERROR_MSG(m, "%s: the density_offset ramp (%g kg/m3/s) would make the water's density rho + "
                         "density_offset %g kg/m3 by the end of the step at %.17g s; it must stay positive",
                      function, k->rate[INPUT_density_offset], density_end, t_end);
        return FMU_ERROR;
    }
#ifdef GLIDER_BENCH_NULL_STEP
    /* bench/run.py builds this variant to measure the importer's own cost: no physics at all. */
    k->time = t_end;
    return FMU_OK;
#endif
    /* A master that sets each ramp's value and slope again at every point (the harness, the C bench)
     * has not changed the inputs: keep the integrator's last evaluation then. */
    int inputs_constant = 1;
    for (int j = 0; j < N_MODEL_INPUTS; j++)
        if (k->rate[j] != 0.0) inputs_constant = 0;
    if (k->input_changed && inputs_continue(k)) k->input_changed = 0;
    inputs_integrated(k);
    double t_reached = k->time;
    long max_steps = (long)k->values[VR_max_integrator_steps]; /* bounded, so that no call can hang */
    m->in_plane = stays_in_plane(m);
    OdeStatus result = ode_integrate(&k->solver, rhs, switching, m, &t_reached, k->state, t_end, max_steps,
                                     !k->input_changed, inputs_constant, m->in_plane);
    k->input_changed = 0;
    k->outputs_stale = 1;
    if (result != ODE_OK) {
        k->time = t_reached;
        log_message(m, FMU_DISCARD, LOG_DISCARD, "%s: stopped at t = %.17g s: %s", function, t_reached,
                    why_stopped(m, ode_status_message(result)));
        return FMU_DISCARD;
    }
    k->time = t_end;
    log_message(m, FMU_OK, LOG_ALL, "%s: t = %.17g s, %ld steps (%ld rejected), %ld evaluations so far", function,
                t_end, k->solver.steps, k->solver.rejected, k->solver.rhs_evals);
    return FMU_OK;
}

/* ------------------------------------------------------------------ model exchange */

FmuStatus model_set_time(Model *m, const char *function, double time) {
    (void)function;
    m->core.time = time;
    m->core.outputs_stale = 1;
    return FMU_OK;
}

FmuStatus model_set_states(Model *m, const char *function, const double x[]) {
    for (int i = 0; i < GLIDER_N_STATES; i++) {
        if (!isfinite(x[i])) {
            LOG_ERROR_MSG(m, "%s: state %s is not finite (got %g); the states are not changed", function,
                          VARIABLES[STATE_VRS[i]].name, x[i]);
            return FMU_ERROR;
        }
    }
    memcpy(m->core.state, x, sizeof m->core.state);
    m->core.outputs_stale = 1;
    return FMU_OK;
}

void model_get_states(Model *m, int initializing, double x[]) {
    if (initializing) initial_state(m);
    memcpy(x, m->core.state, sizeof m->core.state);
}

FmuStatus model_get_derivatives(Model *m, const char *function, int initializing, double dx[]) {
    if (initializing) initial_state(m);
    inputs_integrated(&m->core);
    GliderInputs in = inputs_at(m, m->core.time);
    glider_derivatives(&m->params, m->core.state, &in, dx);
    for (int i = 0; i < GLIDER_N_STATES; i++) {
        if (!isfinite(dx[i])) return not_finite(m, function, VARIABLES[DERIVATIVE_VRS[i]].name, dx[i]);
    }
    return FMU_OK;
}

int model_inputs_jumped(const Model *m) { return !inputs_continue(&m->core); }

int model_event_update(Model *m) {
    int jumped = model_inputs_jumped(m);
    inputs_integrated(&m->core);
    return jumped;
}

/* ------------------------------------------------------------------ FMU state */

size_t model_state_size(void) { return sizeof(Core); }

void model_save_state(const Model *m, void *bytes) { memcpy(bytes, &m->core, sizeof(Core)); }

void model_restore_state(Model *m, const void *bytes) {
    memcpy(&m->core, bytes, sizeof(Core));
    params_from_values(m);
}

const char *model_invalid_state(const void *bytes) {
    Core core;
    memcpy(&core, bytes, sizeof core);
    const Core *k = &core;
    for (int i = 0; i < N_VARIABLES; i++)
        if (!isfinite(k->values[i])) return "it holds a non-finite value";
    for (int i = 0; i < GLIDER_N_STATES; i++)
        if (!isfinite(k->state[i])) return "it holds a non-finite state";
    if (!isfinite(k->time) || !isfinite(k->solver.h)) return "it holds a non-finite time";
    for (int j = 0; j < N_MODEL_INPUTS; j++)
        if (!isfinite(k->rate[j]) || !isfinite(k->since[j]) || !isfinite(k->integrated_value[j]) ||
            !isfinite(k->integrated_rate[j]) || !isfinite(k->integrated_time[j]))
            return "it holds a non-finite time";
    for (int j = 0; j < N_MODEL_INPUTS; j++)
        if (!isfinite(k->integral[j])) return "it holds a non-finite input integral";
    if (k->solver.ahead && !(k->solver.t_ahead > k->time)) return "its integrator memory is not finite";
    return ode_invalid(&k->solver);
}
