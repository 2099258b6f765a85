/*
 * FMI 2.0 co-simulation interface of the glider. Every entry point checks the
 * instance, the call sequence and its arguments before it touches anything;
 * a rejected call logs why, returns fmi2Error and leaves the instance as it was.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "glider_physics.h"
#include "ode_dopri5.h"
#include "variable_table.h"

/* Instance states as bits, so that each entry point names the states it accepts. */
typedef enum {
    MODE_INSTANTIATED = 1 << 0,
    MODE_INITIALIZATION = 1 << 1,
    MODE_STEP_COMPLETE = 1 << 2,
    MODE_STEP_FAILED = 1 << 3,  /* a doStep returned fmi2Discard */
    MODE_TERMINATED = 1 << 4,
    MODE_ERROR = 1 << 5
} Mode;

#define ANY_MODE (MODE_INSTANTIATED | MODE_INITIALIZATION | MODE_STEP_COMPLETE | MODE_STEP_FAILED | MODE_TERMINATED | MODE_ERROR)
#define AFTER_INIT (MODE_STEP_COMPLETE | MODE_STEP_FAILED | MODE_TERMINATED)

enum { LOG_WARNING = 1 << 0, LOG_DISCARD = 1 << 1, LOG_ERROR = 1 << 2, LOG_ALL = 1 << 3 };
static const char *const LOG_CATEGORIES[] = {"logStatusWarning", "logStatusDiscard", "logStatusError", "logAll"};
#define N_LOG_CATEGORIES 4

/* Bound on integrator steps per doStep, so that no call can hang (about a minute of work). */
#define MAX_STEPS_PER_DO_STEP 100000000L

typedef struct {
    double values[N_VARIABLES];      /* every variable, indexed by value reference */
    double state[GLIDER_N_STATES];
    GliderParams params;
    OdeSolver solver;
    double time;
    double stop_time;
    int stop_time_defined;
    double experiment_tolerance;     /* from fmi2SetupExperiment, 0 if not given */
    Mode mode;
    unsigned log_mask;               /* which categories reach the logger */
    char *instance_name;
    fmi2CallbackLogger logger;
    fmi2ComponentEnvironment environment;
} Instance;

/* ------------------------------------------------------------------ logging */

static void log_message(const Instance *inst, fmi2Status status, unsigned category, const char *fmt, ...) {
    if (!inst || !inst->logger) return;
    /* Errors always reach the host; everything else only when asked for. */
    if (status != fmi2Error && status != fmi2Fatal && !(inst->log_mask & category)) return;
    char text[512], escaped[1024];
    va_list args;
    va_start(args, fmt);
    vsnprintf(text, sizeof text, fmt, args);
    va_end(args);
    /* The host may treat the message as a printf format: escape '%'. */
    size_t j = 0;
    for (size_t i = 0; text[i] && j + 2 < sizeof escaped; i++) {
        if (text[i] == '%') escaped[j++] = '%';
        escaped[j++] = text[i];
    }
    escaped[j] = '\0';
    int index = category == LOG_WARNING ? 0 : category == LOG_DISCARD ? 1 : category == LOG_ERROR ? 2 : 3;
    inst->logger(inst->environment, inst->instance_name, status, LOG_CATEGORIES[index], escaped);
}

#define LOG_ERROR_MSG(inst, ...) log_message(inst, fmi2Error, LOG_ERROR, __VA_ARGS__)

/* Reject a call made in a state that does not allow it. */
static int bad_call(Instance *inst, const char *function, unsigned allowed) {
    if (!inst) return 1;
    if (inst->mode & allowed) return 0;
    LOG_ERROR_MSG(inst, "%s: illegal call sequence (not allowed in the instance's current state)", function);
    return 1;
}

#define ENTER(function, allowed)                            \
    Instance *inst = (Instance *)c;                         \
    if (!inst) return fmi2Error;                            \
    if (bad_call(inst, function, allowed)) return fmi2Error;

/* ------------------------------------------------------------------ model glue */

static void params_from_values(Instance *inst) {
    const double *v = inst->values;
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
}

static void compute_outputs(Instance *inst) {
    GliderPoint pt;
    GliderInvariants inv;
    double *v = inst->values;
    const double *s = inst->state;
    glider_evaluate(&inst->params, s, v[VR_ballast_mass], &pt);
    glider_invariants(&inst->params, s, &pt, &inv);
    v[VR_x] = s[STATE_X];
    v[VR_z] = s[STATE_Z];
    v[VR_theta] = s[STATE_THETA];
    v[VR_U] = pt.U;
    v[VR_W] = pt.W;
    v[VR_Q] = pt.Q;
    v[VR_speed] = pt.speed;
    v[VR_alpha] = pt.alpha;
    v[VR_glide_path_angle] = s[STATE_THETA] - pt.alpha;
    v[VR_tank_mass] = s[STATE_TANK_MASS];
    v[VR_tank_mass_rate] = pt.tank_mass_rate;
    v[VR_x_CB_tank] = pt.x_CB_tank;
    v[VR_x_CB_CM] = pt.x_CB_CM;
    v[VR_z_CB_CM] = pt.z_CB_CM;
    v[VR_net_buoyancy] = (inst->params.rho * inst->params.v - pt.M) * inst->params.g;
    v[VR_momentum_x] = inv.momentum_x;
    v[VR_momentum_z] = inv.momentum_z;
    v[VR_angular_momentum] = inv.angular_momentum;
    v[VR_mechanical_energy] = inv.mechanical_energy;
}

/* Clamp a ballast command into [0, capacity]; 1 if it had to be clamped. */
static int clamp_command(Instance *inst, double *command) {
    double capacity = inst->values[VR_tank_capacity];
    if (*command < 0.0) { *command = 0.0; return 1; }
    if (capacity > 0.0 && *command > capacity) { *command = capacity; return 1; }
    return 0;
}

/* The initial state: the tank holds the commanded mass, velocities from U0, W0, Q0. */
static void initial_state(Instance *inst) {
    const double *v = inst->values;
    params_from_values(inst);
    glider_state_from_velocities(&inst->params, v[VR_x0], v[VR_z0], v[VR_theta0], v[VR_U0], v[VR_W0],
                                 v[VR_Q0], v[VR_ballast_mass], v[VR_ballast_mass], inst->state);
}

static void rhs(void *context, double t, const double *y, double *dydt) {
    (void)t;  /* the command is held over a communication step */
    const Instance *inst = (const Instance *)context;
    glider_derivatives(&inst->params, y, inst->values[VR_ballast_mass], dydt);
}

static void reset_instance(Instance *inst) {
    for (int i = 0; i < N_VARIABLES; i++) inst->values[i] = VARIABLES[i].start;
    memset(inst->state, 0, sizeof inst->state);
    inst->time = 0.0;
    inst->stop_time = 0.0;
    inst->stop_time_defined = 0;
    inst->experiment_tolerance = 0.0;
    inst->mode = MODE_INSTANTIATED;
    params_from_values(inst);
    initial_state(inst);
    compute_outputs(inst);
}

/* ------------------------------------------------------------------ common functions */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }

const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    ENTER("fmi2SetDebugLogging", ANY_MODE)
    if (nCategories > 0 && !categories) {
        LOG_ERROR_MSG(inst, "fmi2SetDebugLogging: categories is NULL but nCategories is %zu", nCategories);
        return fmi2Error;
    }
    unsigned mask = 0;
    if (nCategories == 0) {
        mask = loggingOn ? (LOG_WARNING | LOG_DISCARD | LOG_ERROR | LOG_ALL) : 0;
    } else {
        mask = inst->log_mask;
        for (size_t i = 0; i < nCategories; i++) {
            int found = -1;
            for (int k = 0; k < N_LOG_CATEGORIES; k++)
                if (categories[i] && strcmp(categories[i], LOG_CATEGORIES[k]) == 0) found = k;
            if (found < 0) {
                LOG_ERROR_MSG(inst, "fmi2SetDebugLogging: unknown log category \"%s\"",
                              categories[i] ? categories[i] : "(null)");
                return fmi2Error;
            }
            if (loggingOn) mask |= 1u << found;
            else mask &= ~(1u << found);
        }
    }
    inst->log_mask = mask;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)fmuResourceLocation;
    (void)visible;
    fmi2CallbackLogger logger = functions ? functions->logger : NULL;
    fmi2ComponentEnvironment env = functions ? functions->componentEnvironment : NULL;
    const char *name = instanceName ? instanceName : "(null)";
#define FAIL_INSTANTIATE(...)                                                     \
    do {                                                                          \
        if (logger) {                                                             \
            char text_[256];                                                      \
            snprintf(text_, sizeof text_, __VA_ARGS__);                           \
            logger(env, name, fmi2Error, "logStatusError", text_);               \
        }                                                                         \
        return NULL;                                                              \
    } while (0)
    if (!instanceName || !instanceName[0]) FAIL_INSTANTIATE("fmi2Instantiate: instanceName must be a non-empty string");
    if (fmuType != fmi2CoSimulation) FAIL_INSTANTIATE("fmi2Instantiate: this FMU implements co-simulation only");
    if (!fmuGUID || strcmp(fmuGUID, MODEL_GUID) != 0)
        FAIL_INSTANTIATE("fmi2Instantiate: the GUID does not match this FMU's modelDescription.xml (%s)", MODEL_GUID);
    Instance *inst = (Instance *)calloc(1, sizeof(Instance));
    if (!inst) FAIL_INSTANTIATE("fmi2Instantiate: out of memory");
    inst->instance_name = (char *)malloc(strlen(instanceName) + 1);
    if (!inst->instance_name) {
        free(inst);
        FAIL_INSTANTIATE("fmi2Instantiate: out of memory");
    }
    strcpy(inst->instance_name, instanceName);
#undef FAIL_INSTANTIATE
    inst->logger = logger;
    inst->environment = env;
    inst->log_mask = loggingOn ? (LOG_WARNING | LOG_DISCARD | LOG_ERROR | LOG_ALL) : 0;
    reset_instance(inst);
    return inst;
}

void fmi2FreeInstance(fmi2Component c) {
    Instance *inst = (Instance *)c;
    if (!inst) return;
    free(inst->instance_name);
    free(inst);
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
    if (toleranceDefined && !(isfinite(tolerance) && tolerance > 0.0 && tolerance <= 0.1)) {
        LOG_ERROR_MSG(inst, "fmi2SetupExperiment: tolerance must be in (0, 0.1] (got %g)", tolerance);
        return fmi2Error;
    }
    inst->time = startTime;
    inst->stop_time_defined = stopTimeDefined ? 1 : 0;
    inst->stop_time = stopTime;
    inst->experiment_tolerance = toleranceDefined ? tolerance : 0.0;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    ENTER("fmi2EnterInitializationMode", MODE_INSTANTIATED)
    inst->mode = MODE_INITIALIZATION;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    ENTER("fmi2ExitInitializationMode", MODE_INITIALIZATION)
    params_from_values(inst);
    const char *problem = glider_check_params(&inst->params);
    if (problem) {
        LOG_ERROR_MSG(inst, "fmi2ExitInitializationMode: %s", problem);
        return fmi2Error;  /* still in initialization mode: the master may fix it */
    }
    fmi2Status status = fmi2OK;
    double command = inst->values[VR_ballast_mass];
    if (clamp_command(inst, &command)) {
        log_message(inst, fmi2Warning, LOG_WARNING,
                    "fmi2ExitInitializationMode: ballast_mass %g kg is outside [0, tank_capacity = %g kg]; clamped to %g kg",
                    inst->values[VR_ballast_mass], inst->values[VR_tank_capacity], command);
        inst->values[VR_ballast_mass] = command;
        status = fmi2Warning;
    }
    double rtol = inst->experiment_tolerance > 0.0 ? inst->experiment_tolerance : inst->values[VR_tolerance];
    ode_init(&inst->solver, GLIDER_N_STATES, rtol, rtol);
    initial_state(inst);
    compute_outputs(inst);
    inst->mode = MODE_STEP_COMPLETE;
    log_message(inst, fmi2OK, LOG_ALL, "initialized at t = %g s with tolerance %g", inst->time, rtol);
    return status;
}

fmi2Status fmi2Terminate(fmi2Component c) {
    ENTER("fmi2Terminate", MODE_STEP_COMPLETE | MODE_STEP_FAILED)
    inst->mode = MODE_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    ENTER("fmi2Reset", ANY_MODE)
    unsigned mask = inst->log_mask;
    reset_instance(inst);
    inst->log_mask = mask;
    return fmi2OK;
}

/* ------------------------------------------------------------------ getters and setters */

static int check_vr_array(Instance *inst, const char *function, const fmi2ValueReference vr[], size_t nvr,
                          const void *values) {
    if (nvr > 0 && (!vr || !values)) {
        LOG_ERROR_MSG(inst, "%s: vr or value is NULL with nvr = %zu", function, nvr);
        return 1;
    }
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] >= N_VARIABLES) {
            LOG_ERROR_MSG(inst, "%s: unknown value reference %u", function, (unsigned)vr[i]);
            return 1;
        }
    }
    return 0;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    ENTER("fmi2GetReal", MODE_INITIALIZATION | AFTER_INIT | MODE_ERROR)
    if (check_vr_array(inst, "fmi2GetReal", vr, nvr, value)) return fmi2Error;
    if (inst->mode == MODE_INITIALIZATION) {
        /* Outputs follow the parameters and inputs set so far. */
        initial_state(inst);
        compute_outputs(inst);
    }
    for (size_t i = 0; i < nvr; i++) value[i] = inst->values[vr[i]];
    return fmi2OK;
}

/* Whether variable vr may be set in the instance's current state. */
static const char *why_not_settable(const Instance *inst, fmi2ValueReference vr) {
    const VariableInfo *info = &VARIABLES[vr];
    if (info->causality == CAUSALITY_OUTPUT || info->causality == CAUSALITY_CALCULATEDPARAMETER ||
        info->variability == VARIABILITY_CONSTANT)
        return "it is not an input or a parameter";
    if (inst->mode & (MODE_INSTANTIATED | MODE_INITIALIZATION)) return NULL;
    if (inst->mode == MODE_STEP_COMPLETE) {
        if (info->causality == CAUSALITY_INPUT) return NULL;
        if (info->variability == VARIABILITY_TUNABLE) return NULL;
        return "it is a fixed parameter and the FMU is initialized";
    }
    return "the instance is not in a state that accepts values";
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    ENTER("fmi2SetReal", MODE_INSTANTIATED | MODE_INITIALIZATION | MODE_STEP_COMPLETE)
    if (check_vr_array(inst, "fmi2SetReal", vr, nvr, value)) return fmi2Error;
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
        if (vr[i] != VR_ballast_mass && (value[i] < info->min || value[i] > info->max)) {
            LOG_ERROR_MSG(inst, "fmi2SetReal: %s = %g is outside its range [%g, %g]; the value is not changed",
                          info->name, value[i], info->min, info->max);
            return fmi2Error;
        }
    }
    fmi2Status status = fmi2OK;
    for (size_t i = 0; i < nvr; i++) {
        double x = value[i];
        if (vr[i] == VR_ballast_mass && clamp_command(inst, &x)) {
            log_message(inst, fmi2Warning, LOG_WARNING,
                        "fmi2SetReal: ballast_mass %g kg is outside [0, tank_capacity = %g kg]; clamped to %g kg",
                        value[i], inst->values[VR_tank_capacity], x);
            status = fmi2Warning;
        }
        inst->values[vr[i]] = x;
    }
    return status;
}

static fmi2Status no_variables_of_type(Instance *inst, const char *function, size_t nvr, const void *vr,
                                       const void *value) {
    if (nvr == 0) return fmi2OK;
    if (!vr || !value) {
        LOG_ERROR_MSG(inst, "%s: vr or value is NULL with nvr = %zu", function, nvr);
        return fmi2Error;
    }
    LOG_ERROR_MSG(inst, "%s: value reference %u is not a variable of this type (the model has only Real variables)",
                  function, (unsigned)((const fmi2ValueReference *)vr)[0]);
    return fmi2Error;
}

#define NO_VARIABLES_OF_TYPE(function, allowed, value_type)                                          \
    fmi2Status function(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, value_type value) { \
        ENTER(#function, allowed)                                                                     \
        return no_variables_of_type(inst, #function, nvr, vr, value);                                 \
    }

NO_VARIABLES_OF_TYPE(fmi2GetInteger, MODE_INITIALIZATION | AFTER_INIT | MODE_ERROR, fmi2Integer *)
NO_VARIABLES_OF_TYPE(fmi2GetBoolean, MODE_INITIALIZATION | AFTER_INIT | MODE_ERROR, fmi2Boolean *)
NO_VARIABLES_OF_TYPE(fmi2GetString, MODE_INITIALIZATION | AFTER_INIT | MODE_ERROR, fmi2String *)
NO_VARIABLES_OF_TYPE(fmi2SetInteger, MODE_INSTANTIATED | MODE_INITIALIZATION | MODE_STEP_COMPLETE, const fmi2Integer *)
NO_VARIABLES_OF_TYPE(fmi2SetBoolean, MODE_INSTANTIATED | MODE_INITIALIZATION | MODE_STEP_COMPLETE, const fmi2Boolean *)
NO_VARIABLES_OF_TYPE(fmi2SetString, MODE_INSTANTIATED | MODE_INITIALIZATION | MODE_STEP_COMPLETE, const fmi2String *)

/* ------------------------------------------------------------------ capabilities not offered */

#define NOT_SUPPORTED(function, ...)                                                         \
    fmi2Status function(__VA_ARGS__) {                                                       \
        Instance *inst = (Instance *)c;                                                      \
        if (!inst) return fmi2Error;                                                         \
        LOG_ERROR_MSG(inst, #function ": not supported (see the capability flags in modelDescription.xml)"); \
        return fmi2Error;                                                                    \
    }

/* These functions only refuse, so their parameters go unused. */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
NOT_SUPPORTED(fmi2GetFMUstate, fmi2Component c, fmi2FMUstate *FMUstate)
NOT_SUPPORTED(fmi2SetFMUstate, fmi2Component c, fmi2FMUstate FMUstate)
NOT_SUPPORTED(fmi2FreeFMUstate, fmi2Component c, fmi2FMUstate *FMUstate)
NOT_SUPPORTED(fmi2SerializedFMUstateSize, fmi2Component c, fmi2FMUstate FMUstate, size_t *size)
NOT_SUPPORTED(fmi2SerializeFMUstate, fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[], size_t size)
NOT_SUPPORTED(fmi2DeSerializeFMUstate, fmi2Component c, const fmi2Byte serializedState[], size_t size, fmi2FMUstate *FMUstate)
NOT_SUPPORTED(fmi2GetDirectionalDerivative, fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
              const fmi2ValueReference vKnown_ref[], size_t nKnown, const fmi2Real dvKnown[], fmi2Real dvUnknown[])
NOT_SUPPORTED(fmi2SetRealInputDerivatives, fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
              const fmi2Integer order[], const fmi2Real value[])
NOT_SUPPORTED(fmi2GetRealOutputDerivatives, fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
              const fmi2Integer order[], fmi2Real value[])
NOT_SUPPORTED(fmi2CancelStep, fmi2Component c)
#pragma GCC diagnostic pop

/* ------------------------------------------------------------------ co-simulation */

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    ENTER("fmi2DoStep", MODE_STEP_COMPLETE)
    double t = currentCommunicationPoint, h = communicationStepSize;
    if (!isfinite(t) || !isfinite(h) || !(h > 0.0)) {
        LOG_ERROR_MSG(inst, "fmi2DoStep: the communication step must be a positive finite number "
                            "from a finite time (got t = %g, h = %g)", t, h);
        return fmi2Error;
    }
    double slack = 1e-9 * fmax(1.0, fabs(inst->time));
    if (fabs(t - inst->time) > slack) {
        LOG_ERROR_MSG(inst, "fmi2DoStep: the step starts at t = %.17g s but the FMU is at t = %.17g s", t, inst->time);
        return fmi2Error;
    }
    double t_end = t + h;
    if (!(t_end > inst->time)) {
        LOG_ERROR_MSG(inst, "fmi2DoStep: h = %g is too small to advance time from %.17g s", h, inst->time);
        return fmi2Error;
    }
    if (inst->stop_time_defined && t_end > inst->stop_time + 1e-9 * fmax(1.0, fabs(inst->stop_time))) {
        LOG_ERROR_MSG(inst, "fmi2DoStep: the step would end at %.17g s, after the stop time %.17g s", t_end, inst->stop_time);
        return fmi2Error;
    }
    double t_reached = inst->time;
    OdeStatus result = ode_integrate(&inst->solver, rhs, inst, &t_reached, inst->state, t_end, MAX_STEPS_PER_DO_STEP);
    if (result != ODE_OK) {
        inst->time = t_reached;
        compute_outputs(inst);
        inst->mode = MODE_STEP_FAILED;
        log_message(inst, fmi2Discard, LOG_DISCARD, "fmi2DoStep: stopped at t = %.17g s: %s", t_reached,
                    ode_status_message(result));
        return fmi2Discard;
    }
    inst->time = t_end;
    compute_outputs(inst);
    log_message(inst, fmi2OK, LOG_ALL, "fmi2DoStep: t = %.17g s, %ld steps (%ld rejected), %ld evaluations so far",
                t_end, inst->solver.steps, inst->solver.rejected, inst->solver.rhs_evals);
    return fmi2OK;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    ENTER("fmi2GetStatus", AFTER_INIT)
    if (!value) {
        LOG_ERROR_MSG(inst, "fmi2GetStatus: value is NULL");
        return fmi2Error;
    }
    if (s == fmi2DoStepStatus) {
        /* doStep never runs asynchronously, so there is never a pending step */
        *value = inst->mode == MODE_STEP_FAILED ? fmi2Discard : fmi2OK;
        return fmi2OK;
    }
    LOG_ERROR_MSG(inst, "fmi2GetStatus: status kind %d is not available", (int)s);
    return fmi2Discard;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    ENTER("fmi2GetRealStatus", AFTER_INIT)
    if (!value) {
        LOG_ERROR_MSG(inst, "fmi2GetRealStatus: value is NULL");
        return fmi2Error;
    }
    if (s == fmi2LastSuccessfulTime) {
        *value = inst->time;
        return fmi2OK;
    }
    LOG_ERROR_MSG(inst, "fmi2GetRealStatus: status kind %d is not available", (int)s);
    return fmi2Discard;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    (void)s;
    (void)value;
    ENTER("fmi2GetIntegerStatus", AFTER_INIT)
    LOG_ERROR_MSG(inst, "fmi2GetIntegerStatus: no integer status is available");
    return fmi2Discard;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    ENTER("fmi2GetBooleanStatus", AFTER_INIT)
    if (!value) {
        LOG_ERROR_MSG(inst, "fmi2GetBooleanStatus: value is NULL");
        return fmi2Error;
    }
    if (s == fmi2Terminated) {
        /* The model never asks to end the simulation on its own. */
        *value = fmi2False;
        return fmi2OK;
    }
    LOG_ERROR_MSG(inst, "fmi2GetBooleanStatus: status kind %d is not available", (int)s);
    return fmi2Discard;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    (void)s;
    (void)value;
    ENTER("fmi2GetStringStatus", AFTER_INIT)
    LOG_ERROR_MSG(inst, "fmi2GetStringStatus: no string status is available");
    return fmi2Discard;
}
