/*
 * FMI 2.0 interface of the glider, co-simulation and model exchange. Every
 * entry point checks the instance, the call sequence and its arguments before
 * it touches anything; a rejected call logs why, returns fmi2Error and leaves
 * the instance as it was, so a master may go on where the standard allows it.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "fmi2_support.h"
#include "glider_physics.h"
#include "ode.h"
#include "variable_table.h"

/* Compile-time check: modelDescription.xml and glider_physics.h agree on the continuous states. */
typedef char model_description_has_the_physics_states[(N_MODEL_STATES == GLIDER_N_STATES) ? 1 : -1];

#define AFTER_INIT (MODE_STEP_COMPLETE | MODE_STEP_FAILED | MODE_EVENT | MODE_CONTINUOUS_TIME | MODE_TERMINATED)
#define SETTABLE (MODE_INSTANTIATED | MODE_INITIALIZATION | MODE_STEP_COMPLETE | MODE_EVENT | MODE_CONTINUOUS_TIME)


static const fmi2ValueReference STATE_VRS[GLIDER_N_STATES] = MODEL_STATE_VRS;
static const fmi2ValueReference DERIVATIVE_VRS[GLIDER_N_STATES] = MODEL_DERIVATIVE_VRS;

/* The inputs, each a value plus a ramp from fmi2SetRealInputDerivatives. */
enum { INPUT_BALLAST, INPUT_BATTERY, INPUT_DENSITY, N_INPUTS };
static const fmi2ValueReference INPUT_VRS[N_INPUTS] = {VR_ballast_mass, VR_battery_position, VR_density_offset};

/* Everything that fmi2GetFMUstate saves: the simulation, and nothing of the host's. */
typedef struct {
    double values[N_VARIABLES];      /* every variable, indexed by value reference */
    double state[GLIDER_N_STATES];
    OdeSolver solver;
    double time;
    double stop_time;
    double experiment_tolerance;     /* from fmi2SetupExperiment, 0 if not given */
    double input_rate[N_INPUTS];     /* d(input)/dt from fmi2SetRealInputDerivatives */
    double input_time[N_INPUTS];     /* when each input was set: its ramp starts there */
    int stop_time_defined;
    int outputs_stale;               /* values[] of outputs need recomputing */
    int input_changed;               /* the command function changed since the last doStep */
    double integrated_value[N_INPUTS], integrated_rate[N_INPUTS], integrated_time[N_INPUTS]; /* the input
                                      functions the last doStep flew */
    Mode mode;
} Core;

typedef struct SavedState {
    uint64_t magic;
    struct SavedState *next;         /* the instance's list of live states */
    Core core;
} SavedState;

typedef struct {
    FmuHost host;  /* first: fmu_instantiate allocates the instance around it */
    Core core;
    GliderParams params;             /* derived from core.values */
    SavedState *saved;               /* states handed out by fmi2GetFMUstate */
} Instance;

#define STATE_MAGIC 0x474c494445525331ull /* "GLIDERS1" */

/* ------------------------------------------------------------------ logging */

#define log_message(inst, ...) fmu_log(&(inst)->host, __VA_ARGS__)
#define LOG_ERROR_MSG(inst, ...) fmu_log(&(inst)->host, fmi2Error, LOG_ERROR, __VA_ARGS__)
#define bad_call(inst, function, allowed) fmu_bad_call(&(inst)->host, (inst)->core.mode, function, allowed)

#define ENTER(function, allowed)                            \
    Instance *inst = (Instance *)c;                         \
    if (!fmu_alive((const FmuHost *)c)) return fmi2Error;  \
    if (bad_call(inst, function, allowed)) return fmi2Error;

#define CS_ONLY(function)                                                                        \
    if (inst->host.type != fmi2CoSimulation) {                                                        \
        LOG_ERROR_MSG(inst, "%s: only for co-simulation instances", function);                  \
        return fmi2Error;                                                                        \
    }

#define ME_ONLY(function)                                                                        \
    if (inst->host.type != fmi2ModelExchange) {                                                       \
        LOG_ERROR_MSG(inst, "%s: only for model-exchange instances", function);                  \
        return fmi2Error;                                                                        \
    }

#define NOT_NULL(function, pointer, count)                                                       \
    if ((count) > 0 && !(pointer)) {                                                             \
        LOG_ERROR_MSG(inst, "%s: %s is NULL", function, #pointer);                               \
        return fmi2Error;                                                                        \
    }

/* ------------------------------------------------------------------ model glue */

static void params_from_values(Instance *inst) {
    const double *v = inst->core.values;
    GliderParams *p = &inst->params;
    p->m_h = v[VR_m_h];
    p->x_CB_h = v[VR_x_CB_h];
    p->z_CB_h = v[VR_z_CB_h];
    p->I_CM_h = v[VR_I_CM_h];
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
    p->added_mass_U = v[VR_added_mass_U];
    p->added_mass_W = v[VR_added_mass_W];
    p->added_inertia_Q = v[VR_added_inertia_Q];
    p->battery_mass = v[VR_battery_mass];
    p->battery_x = v[VR_battery_x];
    p->battery_z = v[VR_battery_z];
    p->battery_speed = v[VR_battery_speed];
    p->battery_time_constant = v[VR_battery_time_constant];
    p->surface_z = v[VR_surface_z];
    p->hull_height = v[VR_hull_height];
    glider_derive(p);
}

/* Clamp a ballast command into [0, capacity]; 1 if it had to be clamped. */
static int clamp_command(double capacity, double *command) {
    if (*command < 0.0) { *command = 0.0; return 1; }
    if (capacity > 0.0 && *command > capacity) { *command = capacity; return 1; }
    return 0;
}

/* Input j at time t: the value set, plus the ramp set by fmi2SetRealInputDerivatives. */
static double input_at(const Instance *inst, int j, double t) {
    const Core *k = &inst->core;
    return k->values[INPUT_VRS[j]] + k->input_rate[j] * (t - k->input_time[j]);
}

/* The ballast command at time t, clamped into the tank. */
static double command_at(const Instance *inst, double t) {
    double command = input_at(inst, INPUT_BALLAST, t);
    clamp_command(inst->params.tank_capacity, &command);
    return command;
}

/* Every input at time t. */
static GliderInputs inputs_at(const Instance *inst, double t) {
    GliderInputs in = {command_at(inst, t), input_at(inst, INPUT_BATTERY, t), input_at(inst, INPUT_DENSITY, t)};
    return in;
}

/* -1, or which input vr is. */
static int input_index(fmi2ValueReference vr) {
    for (int j = 0; j < N_INPUTS; j++)
        if (vr == INPUT_VRS[j]) return j;
    return -1;
}

/* 1 if every input is constant in time (the Rosenbrock method then needs no df/dt). */
static int inputs_constant(const Core *k) {
    for (int j = 0; j < N_INPUTS; j++)
        if (k->input_rate[j] != 0.0) return 0;
    return 1;
}

static void compute_outputs(Instance *inst) {
    Core *k = &inst->core;
    GliderPoint pt;
    GliderInvariants inv;
    double ds[GLIDER_N_STATES];
    double *v = k->values;
    const double *s = k->state;
    GliderInputs in = inputs_at(inst, k->time);
    glider_evaluate(&inst->params, s, &in, &pt);
    glider_invariants(&inst->params, s, &pt, &inv);
    glider_derivatives(&inst->params, s, &in, ds);
    for (int i = 0; i < GLIDER_N_STATES; i++) {
        v[STATE_VRS[i]] = s[i];
        v[DERIVATIVE_VRS[i]] = ds[i];
    }
    v[VR_U] = pt.U;
    v[VR_W] = pt.W;
    v[VR_speed] = pt.speed;
    v[VR_alpha] = pt.alpha;
    v[VR_glide_path_angle] = s[STATE_THETA] - pt.alpha;
    v[VR_x_CB_tank] = pt.x_CB_tank;
    v[VR_x_CB_CM] = pt.x_CB_CM;
    v[VR_z_CB_CM] = pt.z_CB_CM;
    v[VR_net_buoyancy] = (pt.density * inst->params.v * pt.displaced_fraction - pt.M) * inst->params.g;
    v[VR_displaced_volume] = inst->params.v * pt.displaced_fraction;
    v[VR_momentum_x] = inv.momentum_x;
    v[VR_momentum_z] = inv.momentum_z;
    v[VR_angular_momentum] = inv.angular_momentum;
    v[VR_mechanical_energy] = inv.mechanical_energy;
    v[VR_integrator_steps] = (double)k->solver.steps;
    v[VR_rhs_evaluations] = (double)k->solver.rhs_evals;
    v[VR_stiff_steps] = (double)k->solver.stiff_steps;
    k->outputs_stale = 0;
}

/* The initial state: the tank holds the commanded mass, the battery sits at its commanded offset,
 * velocities from U0, W0, Q0. */
static void initial_state(Instance *inst) {
    const double *v = inst->core.values;
    params_from_values(inst);
    GliderInputs in = {v[VR_ballast_mass], v[VR_battery_position], v[VR_density_offset]};
    clamp_command(inst->params.tank_capacity, &in.ballast_mass);
    glider_state_from_velocities(&inst->params, v[VR_x0], v[VR_z0], v[VR_theta0], v[VR_U0], v[VR_W0],
                                 v[VR_Q0], in.ballast_mass, in.battery_position, &in, inst->core.state);
    inst->core.outputs_stale = 1;
}

static void rhs(void *context, const signed char *side, double t, const double *y, double *dydt) {
    const Instance *inst = (const Instance *)context;
    GliderInputs in = inputs_at(inst, t);
    glider_derivatives_on_branch(&inst->params, y, &in, side, dydt);
}

static void switching(void *context, double t, const double *y, double *g) {
    const Instance *inst = (const Instance *)context;
    GliderInputs in = inputs_at(inst, t);
    glider_switching_functions(&inst->params, y, &in, g);
}

static void reset_instance(Instance *inst) {
    Core *k = &inst->core;
    memset(k, 0, sizeof *k);
    for (int i = 0; i < N_VARIABLES; i++) k->values[i] = VARIABLES[i].start;
    k->mode = MODE_INSTANTIATED;
    initial_state(inst);
    compute_outputs(inst);
}

/* ------------------------------------------------------------------ common functions */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }

const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    ENTER("fmi2SetDebugLogging", ANY_MODE)
    return fmu_set_debug_logging(&inst->host, loggingOn, nCategories, categories);
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)fmuResourceLocation;
    (void)visible;
    Instance *inst = (Instance *)fmu_instantiate(sizeof(Instance), instanceName, fmuType, fmuGUID, MODEL_GUID, 1,
                                                 functions, loggingOn);
    if (!inst) return NULL;
    reset_instance(inst);
    return inst;
}

void fmi2FreeInstance(fmi2Component c) {
    Instance *inst = (Instance *)c;
    if (!fmu_alive((const FmuHost *)c)) return;  /* NULL, or freed already (while its memory is not reused) */
    for (SavedState *s = inst->saved, *next; s; s = next) {
        next = s->next;
        s->magic = 0;
        free(s);
    }
    fmu_free(inst);  /* the instance begins with its FmuHost */
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    ENTER("fmi2SetupExperiment", MODE_INSTANTIATED)
    if (!isfinite(startTime)) {
        LOG_ERROR_MSG(inst, "fmi2SetupExperiment: startTime must be finite (got %g)", startTime);
        return fmi2Error;
    }
    if (stopTimeDefined && !(isfinite(stopTime) && stopTime >= startTime)) {
        LOG_ERROR_MSG(inst, "fmi2SetupExperiment: stopTime must be finite and not before startTime (got %g)", stopTime);
        return fmi2Error;
    }
    const VariableInfo *tol = &VARIABLES[VR_tolerance];  /* the same bounds as the parameter's */
    if (toleranceDefined && !(isfinite(tolerance) && tolerance >= tol->min && tolerance <= tol->max)) {
        LOG_ERROR_MSG(inst, "fmi2SetupExperiment: tolerance must be in [%g, %g] (got %g)", tol->min, tol->max,
                      tolerance);
        return fmi2Error;
    }
    Core *k = &inst->core;
    k->time = startTime;
    for (int j = 0; j < N_INPUTS; j++) k->input_time[j] = startTime;
    k->stop_time_defined = stopTimeDefined ? 1 : 0;
    k->stop_time = stopTime;
    k->experiment_tolerance = toleranceDefined ? tolerance : 0.0;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    ENTER("fmi2EnterInitializationMode", MODE_INSTANTIATED)
    inst->core.mode = MODE_INITIALIZATION;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    ENTER("fmi2ExitInitializationMode", MODE_INITIALIZATION)
    Core *k = &inst->core;
    params_from_values(inst);
    const char *problem = glider_check_params(&inst->params);
    if (problem) {
        LOG_ERROR_MSG(inst, "fmi2ExitInitializationMode: %s", problem);
        return fmi2Error;  /* still in initialization mode: the master may fix it */
    }
    fmi2Status status = fmi2OK;
    double command = k->values[VR_ballast_mass];
    if (clamp_command(inst->params.tank_capacity, &command)) {
        log_message(inst, fmi2Warning, LOG_WARNING,
                    "fmi2ExitInitializationMode: ballast_mass %g kg is outside [0, tank_capacity = %g kg]; clamped to %g kg",
                    k->values[VR_ballast_mass], inst->params.tank_capacity, command);
        k->values[VR_ballast_mass] = command;
        status = fmi2Warning;
    }
    /* A master's tolerance is taken only when it is tighter than the FMU's `tolerance` parameter:
     * masters pass a tolerance whatever their user configured (0.1 and 1e-4 are common defaults),
     * and a looser one would degrade the flight silently. A user who wants a looser tolerance sets
     * the parameter. */
    double rtol = k->values[VR_tolerance];
    if (k->experiment_tolerance > 0.0 && k->experiment_tolerance < rtol) {
        rtol = k->experiment_tolerance;
    } else if (k->experiment_tolerance > rtol) {
        log_message(inst, fmi2Warning, LOG_WARNING,
                    "fmi2ExitInitializationMode: the master's tolerance %g is looser than the FMU's tolerance "
                    "parameter %g; integrating at %g (set the parameter to loosen it)",
                    k->experiment_tolerance, rtol, rtol);
    }
    /* The error norm is the RMS over all GLIDER_N_STATES states; the battery offset is the eighth,
     * with no error while the battery rests. Scaled so, the tolerance keeps meaning the RMS over the
     * seven states of the paper's model, and the paper's flights do not change. */
    double rms_share = sqrt((double)(GLIDER_N_STATES - 1) / GLIDER_N_STATES);
    ode_init(&k->solver, rtol * rms_share, rtol * rms_share);
    initial_state(inst);
    k->mode = inst->host.type == fmi2CoSimulation ? MODE_STEP_COMPLETE : MODE_EVENT;
    log_message(inst, fmi2OK, LOG_ALL, "initialized at t = %g s with tolerance %g", k->time, rtol);
    return status;
}

fmi2Status fmi2Terminate(fmi2Component c) {
    ENTER("fmi2Terminate", MODE_STEP_COMPLETE | MODE_STEP_FAILED | MODE_EVENT | MODE_CONTINUOUS_TIME)
    inst->core.mode = MODE_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    ENTER("fmi2Reset", ANY_MODE)
    reset_instance(inst);  /* log settings and saved FMU states stay */
    return fmi2OK;
}

/* ------------------------------------------------------------------ getters and setters */

/* A value the model cannot give at these states (finite states far outside the model's range):
 * fmi2Error in model exchange, fmi2Discard in co-simulation (the master may roll back). */
static fmi2Status not_finite(Instance *inst, const char *function, const char *name, double value) {
    fmi2Status status = inst->host.type == fmi2ModelExchange ? fmi2Error : fmi2Discard;
    log_message(inst, status, status == fmi2Error ? LOG_ERROR : LOG_DISCARD,
                "%s: %s is %g at t = %.17g s: the states and parameters are outside the range the model can evaluate", function,
                name, value, inst->core.time);
    return status;
}

static int check_vrs(Instance *inst, const char *function, const fmi2ValueReference vr[], size_t nvr) {
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] >= N_VARIABLES) {
            LOG_ERROR_MSG(inst, "%s: unknown value reference %u", function, (unsigned)vr[i]);
            return 1;
        }
    }
    return 0;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    ENTER("fmi2GetReal", MODE_INITIALIZATION | AFTER_INIT)
    NOT_NULL("fmi2GetReal", vr, nvr)
    NOT_NULL("fmi2GetReal", value, nvr)
    if (check_vrs(inst, "fmi2GetReal", vr, nvr)) return fmi2Error;
    if (inst->core.mode == MODE_INITIALIZATION) initial_state(inst);  /* follow the values set so far */
    if (inst->core.outputs_stale) compute_outputs(inst);
    for (size_t i = 0; i < nvr; i++) value[i] = inst->core.values[vr[i]];
    for (size_t i = 0; i < nvr; i++) {
        if (!isfinite(value[i])) return not_finite(inst, "fmi2GetReal", VARIABLES[vr[i]].name, value[i]);
    }
    return fmi2OK;
}

/* Why variable vr may not be set now, or NULL if it may. */
static const char *why_not_settable(const Instance *inst, fmi2ValueReference vr) {
    const VariableInfo *info = &VARIABLES[vr];
    Mode mode = inst->core.mode;
    if (info->causality != CAUSALITY_PARAMETER && info->causality != CAUSALITY_INPUT)
        return "it is not an input or a parameter";
    if (info->variability == VARIABILITY_CONSTANT) return "it is a constant";
    if (mode & (MODE_INSTANTIATED | MODE_INITIALIZATION)) return NULL;
    if (info->causality == CAUSALITY_INPUT) return NULL;
    if (info->variability == VARIABILITY_TUNABLE && (mode & (MODE_STEP_COMPLETE | MODE_EVENT))) return NULL;
    return "it is a fixed parameter and the instance is initialized";
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    ENTER("fmi2SetReal", SETTABLE)
    NOT_NULL("fmi2SetReal", vr, nvr)
    NOT_NULL("fmi2SetReal", value, nvr)
    if (check_vrs(inst, "fmi2SetReal", vr, nvr)) return fmi2Error;
    Core *k = &inst->core;
    /* Check every value first, so that a rejected call changes nothing. */
    for (size_t i = 0; i < nvr; i++) {
        const VariableInfo *info = &VARIABLES[vr[i]];
        const char *why = why_not_settable(inst, vr[i]);
        if (why) {
            LOG_ERROR_MSG(inst, "fmi2SetReal: cannot set %s: %s", info->name, why);
            return fmi2Error;
        }
        if (!isfinite(value[i])) {
            LOG_ERROR_MSG(inst, "fmi2SetReal: %s must be a finite number (got %g); the value is not changed",
                          info->name, value[i]);
            return fmi2Error;
        }
        if (vr[i] == VR_density_offset && !(value[i] > -k->values[VR_rho])) {
            LOG_ERROR_MSG(inst, "fmi2SetReal: density_offset = %g kg/m3 would make the water's density rho + "
                                "density_offset not positive; the value is not changed", value[i]);
            return fmi2Error;
        }
        if (vr[i] != VR_ballast_mass && (value[i] < info->min || value[i] > info->max)) {
            LOG_ERROR_MSG(inst, "fmi2SetReal: %s = %g is outside its range [%g, %g]; the value is not changed",
                          info->name, value[i], info->min, info->max);
            return fmi2Error;
        }
    }
    fmi2Status status = fmi2OK;
    for (size_t i = 0; i < nvr; i++) {
        double x = value[i];
        if (vr[i] == VR_ballast_mass) {
            if (clamp_command(k->values[VR_tank_capacity], &x)) {
                log_message(inst, fmi2Warning, LOG_WARNING,
                            "fmi2SetReal: ballast_mass %g kg is outside [0, tank_capacity = %g kg]; clamped to %g kg",
                            value[i], k->values[VR_tank_capacity], x);
                status = fmi2Warning;
            }
        }
        int j = input_index(vr[i]);
        if (j >= 0) {
            /* A new value starts a new staircase step, or a new ramp. */
            double now = j == INPUT_BALLAST ? command_at(inst, k->time) : input_at(inst, j, k->time);
            if (x != now || k->input_rate[j] != 0.0) k->input_changed = 1;
            k->input_rate[j] = 0.0;
            k->input_time[j] = k->time;
        }
        k->values[vr[i]] = x;
    }
    k->outputs_stale = 1;
    return status;
}

static fmi2Status no_variables_of_type(Instance *inst, const char *function, size_t nvr,
                                       const fmi2ValueReference *vr, const void *value) {
    NOT_NULL(function, vr, nvr)
    NOT_NULL(function, value, nvr)
    if (nvr == 0) return fmi2OK;
    LOG_ERROR_MSG(inst, "%s: value reference %u is not a variable of this type (the model has only Real variables)",
                  function, (unsigned)vr[0]);
    return fmi2Error;
}

#define NO_VARIABLES_OF_TYPE(function, allowed, value_type)                                          \
    fmi2Status function(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, value_type value) { \
        ENTER(#function, allowed)                                                                     \
        return no_variables_of_type(inst, #function, nvr, vr, value);                                 \
    }

NO_VARIABLES_OF_TYPE(fmi2GetInteger, MODE_INITIALIZATION | AFTER_INIT, fmi2Integer *)
NO_VARIABLES_OF_TYPE(fmi2GetBoolean, MODE_INITIALIZATION | AFTER_INIT, fmi2Boolean *)
NO_VARIABLES_OF_TYPE(fmi2GetString, MODE_INITIALIZATION | AFTER_INIT, fmi2String *)
NO_VARIABLES_OF_TYPE(fmi2SetInteger, SETTABLE, const fmi2Integer *)
NO_VARIABLES_OF_TYPE(fmi2SetBoolean, SETTABLE, const fmi2Boolean *)
NO_VARIABLES_OF_TYPE(fmi2SetString, SETTABLE, const fmi2String *)

/* ------------------------------------------------------------------ FMU state */

static SavedState **find_saved(Instance *inst, const SavedState *state) {
    for (SavedState **link = &inst->saved; *link; link = &(*link)->next)
        if (*link == state) return link;
    return NULL;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    ENTER("fmi2GetFMUstate", ANY_MODE)
    NOT_NULL("fmi2GetFMUstate", FMUstate, 1)
    SavedState *s = (SavedState *)*FMUstate;
    if (s) {  /* the standard lets the host pass a state to overwrite */
        if (!find_saved(inst, s)) {
            LOG_ERROR_MSG(inst, "fmi2GetFMUstate: *FMUstate is not a state of this instance (pass NULL for a new one)");
            return fmi2Error;
        }
    } else {
        s = (SavedState *)calloc(1, sizeof *s);
        if (!s) {
            LOG_ERROR_MSG(inst, "fmi2GetFMUstate: out of memory");
            return fmi2Error;
        }
        s->magic = STATE_MAGIC;
        s->next = inst->saved;
        inst->saved = s;
    }
    s->core = inst->core;
    *FMUstate = s;
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    ENTER("fmi2SetFMUstate", ANY_MODE)
    SavedState *s = (SavedState *)FMUstate;
    if (!s || !find_saved(inst, s)) {
        LOG_ERROR_MSG(inst, "fmi2SetFMUstate: FMUstate is not a live state of this instance");
        return fmi2Error;
    }
    inst->core = s->core;
    params_from_values(inst);
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    ENTER("fmi2FreeFMUstate", ANY_MODE)
    NOT_NULL("fmi2FreeFMUstate", FMUstate, 1)
    if (!*FMUstate) return fmi2OK;  /* freeing nothing is allowed */
    SavedState **link = find_saved(inst, (SavedState *)*FMUstate);
    if (!link) {
        LOG_ERROR_MSG(inst, "fmi2FreeFMUstate: FMUstate is not a live state of this instance");
        return fmi2Error;
    }
    SavedState *s = *link;
    *link = s->next;
    s->magic = 0;
    free(s);
    *FMUstate = NULL;
    return fmi2OK;
}

/* Serialized form: magic, GUID, the size of Core, then Core's bytes (for this build of the FMU). */
typedef struct {
    uint64_t magic;
    char guid[40];
    uint64_t core_size;
} SerialHeader;

#define SERIAL_SIZE (sizeof(SerialHeader) + sizeof(Core))

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size) {
    ENTER("fmi2SerializedFMUstateSize", ANY_MODE)
    NOT_NULL("fmi2SerializedFMUstateSize", size, 1)
    if (!FMUstate || !find_saved(inst, (SavedState *)FMUstate)) {
        LOG_ERROR_MSG(inst, "fmi2SerializedFMUstateSize: FMUstate is not a live state of this instance");
        return fmi2Error;
    }
    *size = SERIAL_SIZE;
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[], size_t size) {
    ENTER("fmi2SerializeFMUstate", ANY_MODE)
    NOT_NULL("fmi2SerializeFMUstate", serializedState, 1)
    SavedState *s = (SavedState *)FMUstate;
    if (!s || !find_saved(inst, s)) {
        LOG_ERROR_MSG(inst, "fmi2SerializeFMUstate: FMUstate is not a live state of this instance");
        return fmi2Error;
    }
    if (size < SERIAL_SIZE) {
        LOG_ERROR_MSG(inst, "fmi2SerializeFMUstate: the buffer holds %zu bytes, %zu are needed", size, SERIAL_SIZE);
        return fmi2Error;
    }
    SerialHeader header;
    memset(&header, 0, sizeof header);
    header.magic = STATE_MAGIC;
    strncpy(header.guid, MODEL_GUID, sizeof header.guid - 1);
    header.core_size = sizeof(Core);
    memcpy(serializedState, &header, sizeof header);
    memcpy(serializedState + sizeof header, &s->core, sizeof(Core));
    return fmi2OK;
}

static const char *invalid_core(const Instance *inst, const Core *k) {
    const unsigned allowed_modes = inst->host.type == fmi2CoSimulation
        ? (MODE_INSTANTIATED | MODE_INITIALIZATION | MODE_STEP_COMPLETE | MODE_STEP_FAILED | MODE_TERMINATED)
        : (MODE_INSTANTIATED | MODE_INITIALIZATION | MODE_EVENT | MODE_CONTINUOUS_TIME | MODE_TERMINATED);
    unsigned mode = (unsigned)k->mode;
    if (!(mode & allowed_modes) || (mode & (mode - 1))) return "its instance state is not one of this interface type";
    if ((k->solver.dim != 0 && k->solver.dim != GLIDER_N_STATES) ||
        (k->solver.method != ODE_DOPRI5 && k->solver.method != ODE_ROS34PW2))
        return "its integrator is not this model's";
    for (int i = 0; i < N_VARIABLES; i++)
        if (!isfinite(k->values[i])) return "it holds a non-finite value";
    for (int i = 0; i < GLIDER_N_STATES; i++)
        if (!isfinite(k->state[i])) return "it holds a non-finite state";
    int finite_inputs = 1;
    for (int j = 0; j < N_INPUTS; j++)
        finite_inputs = finite_inputs && isfinite(k->input_rate[j]) && isfinite(k->input_time[j]) &&
                        isfinite(k->integrated_value[j]) && isfinite(k->integrated_rate[j]) &&
                        isfinite(k->integrated_time[j]);
    if (!isfinite(k->time) || !isfinite(k->solver.h) || !finite_inputs)
        return "it holds a non-finite time";
    const OdeSolver *s = &k->solver;
    if (!isfinite(s->err_old) || !isfinite(s->err_old_beta) || !isfinite(s->h_stiff) || !isfinite(s->fsal_t))
        return "its integrator memory is not finite";
    for (int i = 0; i < ODE_N_SWITCHES; i++)
        if (s->side[i] < -1 || s->side[i] > 1) return "its integrator memory is not this model's";
    if (!isfinite(s->w_h) || !isfinite(s->t_ahead) || !isfinite(s->dense_t0) || !isfinite(s->dense_h) ||
        (s->ahead && !(s->dense_h > 0.0 && s->t_ahead > k->time)))
        return "its integrator memory is not finite";
    for (int i = 0; i < GLIDER_N_STATES; i++) {
        if (!isfinite(s->y_ahead[i])) return "its integrator memory is not finite";
        for (int j = 0; j < 5; j++)
            if (!isfinite(s->dense[j][i])) return "its integrator memory is not finite";
    }
    for (int i = 0; i < GLIDER_N_STATES; i++)
        for (int j = 0; j < GLIDER_N_STATES; j++)
            if (!isfinite(s->w_inverse[i][j])) return "its integrator memory is not finite";
    for (int i = 0; i < GLIDER_N_STATES; i++) {
        if (!isfinite(s->fsal[i])) return "its integrator memory is not finite";
        for (int j = 0; j < GLIDER_N_STATES; j++)
            if (!isfinite(s->jacobian[i][j])) return "its integrator memory is not finite";
    }
    return NULL;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate) {
    ENTER("fmi2DeSerializeFMUstate", ANY_MODE)
    NOT_NULL("fmi2DeSerializeFMUstate", serializedState, 1)
    NOT_NULL("fmi2DeSerializeFMUstate", FMUstate, 1)
    SerialHeader header;
    if (size != SERIAL_SIZE) {
        LOG_ERROR_MSG(inst, "fmi2DeSerializeFMUstate: expected %zu bytes, got %zu", SERIAL_SIZE, size);
        return fmi2Error;
    }
    memcpy(&header, serializedState, sizeof header);
    if (header.magic != STATE_MAGIC || header.core_size != sizeof(Core) ||
        strncmp(header.guid, MODEL_GUID, sizeof header.guid) != 0) {
        LOG_ERROR_MSG(inst, "fmi2DeSerializeFMUstate: the bytes are not a state serialized by this FMU");
        return fmi2Error;
    }
    Core core;
    memcpy(&core, serializedState + sizeof header, sizeof core);
    const char *why = invalid_core(inst, &core);
    if (why) {
        LOG_ERROR_MSG(inst, "fmi2DeSerializeFMUstate: the serialized state is corrupt: %s", why);
        return fmi2Error;
    }
    fmi2FMUstate state = NULL;
    fmi2Status status = fmi2GetFMUstate(c, &state);  /* a new slot in this instance's list */
    if (status != fmi2OK) return status;
    ((SavedState *)state)->core = core;
    *FMUstate = state;
    return fmi2OK;
}

/* ------------------------------------------------------------------ capabilities not offered */

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[]) {
    ENTER("fmi2GetDirectionalDerivative", ANY_MODE)
    LOG_ERROR_MSG(inst, "fmi2GetDirectionalDerivative: not supported (providesDirectionalDerivative is false)");
    return fmi2Error;
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
    ENTER("fmi2GetRealOutputDerivatives", ANY_MODE)
    LOG_ERROR_MSG(inst, "fmi2GetRealOutputDerivatives: not supported (maxOutputDerivativeOrder is 0)");
    return fmi2Error;
}
#pragma GCC diagnostic pop

fmi2Status fmi2CancelStep(fmi2Component c) {
    ENTER("fmi2CancelStep", ANY_MODE)
    LOG_ERROR_MSG(inst, "fmi2CancelStep: doStep never runs asynchronously, so there is nothing to cancel");
    return fmi2Error;
}

/* ------------------------------------------------------------------ co-simulation */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    ENTER("fmi2SetRealInputDerivatives", MODE_INSTANTIATED | MODE_INITIALIZATION | MODE_STEP_COMPLETE)
    CS_ONLY("fmi2SetRealInputDerivatives")
    NOT_NULL("fmi2SetRealInputDerivatives", vr, nvr)
    NOT_NULL("fmi2SetRealInputDerivatives", order, nvr)
    NOT_NULL("fmi2SetRealInputDerivatives", value, nvr)
    for (size_t i = 0; i < nvr; i++) {
        if (input_index(vr[i]) < 0) {
            LOG_ERROR_MSG(inst, "fmi2SetRealInputDerivatives: value reference %u is not a real input", (unsigned)vr[i]);
            return fmi2Error;
        }
        if (order[i] != 1) {
            LOG_ERROR_MSG(inst, "fmi2SetRealInputDerivatives: order %d is not supported (only 1: the ramp rate)",
                          (int)order[i]);
            return fmi2Error;
        }
        if (!isfinite(value[i])) {
            LOG_ERROR_MSG(inst, "fmi2SetRealInputDerivatives: the derivative of %s must be finite (got %g)",
                          VARIABLES[vr[i]].name, value[i]);
            return fmi2Error;
        }
    }
    Core *k = &inst->core;
    for (size_t i = 0; i < nvr; i++) {
        /* Each input's ramp starts from its value set last, now. */
        int j = input_index(vr[i]);
        if (value[i] != k->input_rate[j]) k->input_changed = 1;
        k->input_rate[j] = value[i];
        k->input_time[j] = k->time;
    }
    inst->core.outputs_stale = 1;
    return fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    ENTER("fmi2DoStep", MODE_STEP_COMPLETE)
    Core *k = &inst->core;
    double t = currentCommunicationPoint, h = communicationStepSize;
    if (!isfinite(t) || !isfinite(h) || !(h > 0.0)) {
        LOG_ERROR_MSG(inst, "fmi2DoStep: the communication step must be a positive finite number "
                            "from a finite time (got t = %g, h = %g)", t, h);
        return fmi2Error;
    }
    double slack = 1e-9 * fmax(1.0, fabs(k->time));
    if (fabs(t - k->time) > slack) {
        LOG_ERROR_MSG(inst, "fmi2DoStep: the step starts at t = %.17g s but the FMU is at t = %.17g s", t, k->time);
        return fmi2Error;
    }
    double t_end = t + h;
    if (!(t_end > k->time)) {
        LOG_ERROR_MSG(inst, "fmi2DoStep: h = %g is too small to advance time from %.17g s", h, k->time);
        return fmi2Error;
    }
    if (k->stop_time_defined && t_end > k->stop_time + 1e-9 * fmax(1.0, fabs(k->stop_time))) {
        LOG_ERROR_MSG(inst, "fmi2DoStep: the step would end at %.17g s, after the stop time %.17g s", t_end, k->stop_time);
        return fmi2Error;
    }
#ifdef GLIDER_BENCH_NULL_STEP
    /* bench/run.py builds this variant to measure the importer's own cost: no physics at all. */
    k->time = t_end;
    return fmi2OK;
#endif
    /* A master that sets the ramps' values and slopes again at every point (the harness, the C bench)
     * has not changed the inputs: keep the integrator's last evaluation then. */
    if (k->input_changed) {
        int same = 1;
        for (int j = 0; j < N_INPUTS && same; j++) {
            double now = input_at(inst, j, k->time);
            double before = k->integrated_value[j] + k->integrated_rate[j] * (k->time - k->integrated_time[j]);
            same = k->input_rate[j] == k->integrated_rate[j] &&
                   fabs(now - before) <= 4 * DBL_EPSILON * fmax(1.0, fabs(before));
        }
        if (same) k->input_changed = 0;
    }
    for (int j = 0; j < N_INPUTS; j++) {
        k->integrated_value[j] = k->values[INPUT_VRS[j]];
        k->integrated_rate[j] = k->input_rate[j];
        k->integrated_time[j] = k->input_time[j];
    }
    double t_reached = k->time;
    long max_steps = (long)k->values[VR_max_integrator_steps];  /* bounded, so that no call can hang */
    OdeStatus result = ode_integrate(&k->solver, rhs, switching, inst, &t_reached, k->state, t_end, max_steps,
                                     !k->input_changed, inputs_constant(k));
    k->input_changed = 0;
    k->outputs_stale = 1;
    if (result != ODE_OK) {
        k->time = t_reached;
        k->mode = MODE_STEP_FAILED;
        log_message(inst, fmi2Discard, LOG_DISCARD, "fmi2DoStep: stopped at t = %.17g s: %s", t_reached,
                    ode_status_message(result));
        return fmi2Discard;
    }
    k->time = t_end;
    log_message(inst, fmi2OK, LOG_ALL, "fmi2DoStep: t = %.17g s, %ld steps (%ld rejected), %ld evaluations so far",
                t_end, k->solver.steps, k->solver.rejected, k->solver.rhs_evals);
    return fmi2OK;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    ENTER("fmi2GetStatus", MODE_STEP_COMPLETE | MODE_STEP_FAILED | MODE_TERMINATED)
    CS_ONLY("fmi2GetStatus")
    NOT_NULL("fmi2GetStatus", value, 1)
    if (s == fmi2DoStepStatus) {
        /* doStep never runs asynchronously, so a step is never pending */
        *value = inst->core.mode == MODE_STEP_FAILED ? fmi2Discard : fmi2OK;
        return fmi2OK;
    }
    LOG_ERROR_MSG(inst, "fmi2GetStatus: status kind %d is not available", (int)s);
    return fmi2Discard;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    ENTER("fmi2GetRealStatus", MODE_STEP_COMPLETE | MODE_STEP_FAILED | MODE_TERMINATED)
    CS_ONLY("fmi2GetRealStatus")
    NOT_NULL("fmi2GetRealStatus", value, 1)
    if (s == fmi2LastSuccessfulTime) {
        *value = inst->core.time;
        return fmi2OK;
    }
    LOG_ERROR_MSG(inst, "fmi2GetRealStatus: status kind %d is not available", (int)s);
    return fmi2Discard;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    (void)value;
    ENTER("fmi2GetIntegerStatus", MODE_STEP_COMPLETE | MODE_STEP_FAILED | MODE_TERMINATED)
    CS_ONLY("fmi2GetIntegerStatus")
    LOG_ERROR_MSG(inst, "fmi2GetIntegerStatus: status kind %d is not available", (int)s);
    return fmi2Discard;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    ENTER("fmi2GetBooleanStatus", MODE_STEP_COMPLETE | MODE_STEP_FAILED | MODE_TERMINATED)
    CS_ONLY("fmi2GetBooleanStatus")
    NOT_NULL("fmi2GetBooleanStatus", value, 1)
    if (s == fmi2Terminated) {
        *value = fmi2False;  /* the model never asks to end the simulation */
        return fmi2OK;
    }
    LOG_ERROR_MSG(inst, "fmi2GetBooleanStatus: status kind %d is not available", (int)s);
    return fmi2Discard;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    (void)value;
    ENTER("fmi2GetStringStatus", MODE_STEP_COMPLETE | MODE_STEP_FAILED | MODE_TERMINATED)
    CS_ONLY("fmi2GetStringStatus")
    LOG_ERROR_MSG(inst, "fmi2GetStringStatus: status kind %d is not available", (int)s);
    return fmi2Discard;
}

/* ------------------------------------------------------------------ model exchange */

fmi2Status fmi2EnterEventMode(fmi2Component c) {
    ENTER("fmi2EnterEventMode", MODE_EVENT | MODE_CONTINUOUS_TIME)
    ME_ONLY("fmi2EnterEventMode")
    inst->core.mode = MODE_EVENT;
    return fmi2OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *eventInfo) {
    ENTER("fmi2NewDiscreteStates", MODE_EVENT)
    ME_ONLY("fmi2NewDiscreteStates")
    NOT_NULL("fmi2NewDiscreteStates", eventInfo, 1)
    /* The model has no discrete states and no events of its own. */
    eventInfo->newDiscreteStatesNeeded = fmi2False;
    eventInfo->terminateSimulation = fmi2False;
    eventInfo->nominalsOfContinuousStatesChanged = fmi2False;
    eventInfo->valuesOfContinuousStatesChanged = fmi2False;
    eventInfo->nextEventTimeDefined = fmi2False;
    eventInfo->nextEventTime = 0.0;
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
    ENTER("fmi2EnterContinuousTimeMode", MODE_EVENT)
    ME_ONLY("fmi2EnterContinuousTimeMode")
    inst->core.mode = MODE_CONTINUOUS_TIME;
    return fmi2OK;
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint;
    ENTER("fmi2CompletedIntegratorStep", MODE_CONTINUOUS_TIME)
    ME_ONLY("fmi2CompletedIntegratorStep")
    NOT_NULL("fmi2CompletedIntegratorStep", enterEventMode, 1)
    NOT_NULL("fmi2CompletedIntegratorStep", terminateSimulation, 1)
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
    ENTER("fmi2SetTime", MODE_EVENT | MODE_CONTINUOUS_TIME)
    ME_ONLY("fmi2SetTime")
    if (!isfinite(time)) {
        LOG_ERROR_MSG(inst, "fmi2SetTime: time must be finite (got %g)", time);
        return fmi2Error;
    }
    inst->core.time = time;
    inst->core.outputs_stale = 1;
    return fmi2OK;
}

static int bad_state_count(Instance *inst, const char *function, size_t n) {
    if (n == GLIDER_N_STATES) return 0;
    LOG_ERROR_MSG(inst, "%s: the model has %d continuous states, not %zu", function, GLIDER_N_STATES, n);
    return 1;
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    ENTER("fmi2SetContinuousStates", MODE_CONTINUOUS_TIME)
    ME_ONLY("fmi2SetContinuousStates")
    if (bad_state_count(inst, "fmi2SetContinuousStates", nx)) return fmi2Error;
    NOT_NULL("fmi2SetContinuousStates", x, nx)
    for (size_t i = 0; i < nx; i++) {
        if (!isfinite(x[i])) {
            LOG_ERROR_MSG(inst, "fmi2SetContinuousStates: state %s is not finite (got %g); the states are not changed",
                          VARIABLES[STATE_VRS[i]].name, x[i]);
            return fmi2Error;
        }
    }
    memcpy(inst->core.state, x, sizeof inst->core.state);
    inst->core.outputs_stale = 1;
    return fmi2OK;
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx) {
    ENTER("fmi2GetDerivatives", MODE_INITIALIZATION | MODE_EVENT | MODE_CONTINUOUS_TIME | MODE_TERMINATED)
    ME_ONLY("fmi2GetDerivatives")
    if (bad_state_count(inst, "fmi2GetDerivatives", nx)) return fmi2Error;
    NOT_NULL("fmi2GetDerivatives", derivatives, nx)
    if (inst->core.mode == MODE_INITIALIZATION) initial_state(inst);
    GliderInputs in = inputs_at(inst, inst->core.time);
    glider_derivatives(&inst->params, inst->core.state, &in, derivatives);
    for (size_t i = 0; i < nx; i++) {
        if (!isfinite(derivatives[i]))
            return not_finite(inst, "fmi2GetDerivatives", VARIABLES[DERIVATIVE_VRS[i]].name, derivatives[i]);
    }
    return fmi2OK;
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni) {
    (void)eventIndicators;
    ENTER("fmi2GetEventIndicators", MODE_INITIALIZATION | MODE_EVENT | MODE_CONTINUOUS_TIME | MODE_TERMINATED)
    ME_ONLY("fmi2GetEventIndicators")
    if (ni != 0) {
        LOG_ERROR_MSG(inst, "fmi2GetEventIndicators: the model has no event indicators, not %zu", ni);
        return fmi2Error;
    }
    return fmi2OK;
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    ENTER("fmi2GetContinuousStates", MODE_INITIALIZATION | MODE_EVENT | MODE_CONTINUOUS_TIME | MODE_TERMINATED)
    ME_ONLY("fmi2GetContinuousStates")
    if (bad_state_count(inst, "fmi2GetContinuousStates", nx)) return fmi2Error;
    NOT_NULL("fmi2GetContinuousStates", x, nx)
    if (inst->core.mode == MODE_INITIALIZATION) initial_state(inst);
    memcpy(x, inst->core.state, sizeof inst->core.state);
    return fmi2OK;
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx) {
    ENTER("fmi2GetNominalsOfContinuousStates", ANY_MODE)
    ME_ONLY("fmi2GetNominalsOfContinuousStates")
    if (bad_state_count(inst, "fmi2GetNominalsOfContinuousStates", nx)) return fmi2Error;
    NOT_NULL("fmi2GetNominalsOfContinuousStates", x_nominal, nx)
    for (size_t i = 0; i < nx; i++) x_nominal[i] = 1.0;
    return fmi2OK;
}
