/*
 * BallastController: the depth-inflection logic of a glider mission as an FMI 2.0 co-simulation
 * FMU, the same logic as harness/schedules.py's DepthSchedule. At each communication point it
 * reads the depth, inflects when the dive reaches target_depth or the climb reaches
 * surface_depth, and holds its command over the step. Checks as in the glider's FMI layer: every
 * rejected call logs why, returns fmi2Error and changes nothing.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "fmi2_support.h"
#include "variable_table.h"

typedef struct {
    FmuHost host;  /* first: fmu_instantiate allocates the instance around it */
    Mode mode;
    double values[N_VARIABLES];
    double time;
    int diving;
    int completed;
} Instance;

#define LOG_ERROR_MSG(inst, ...) fmu_log(&(inst)->host, fmi2Error, LOG_ERROR, __VA_ARGS__)

#define ENTER(function, allowed)                                          \
    Instance *inst = (Instance *)c;                                       \
    if (!fmu_alive((const FmuHost *)c)) return fmi2Error;                 \
    if (fmu_bad_call(&inst->host, inst->mode, function, allowed)) return fmi2Error;

#define NOT_NULL(function, pointer, count)                                \
    if ((count) > 0 && !(pointer)) {                                      \
        LOG_ERROR_MSG(inst, "%s: %s is NULL", function, #pointer);       \
        return fmi2Error;                                                 \
    }

#define AFTER_INIT (MODE_STEP_COMPLETE | MODE_TERMINATED)
#define SETTABLE (MODE_INSTANTIATED | MODE_INITIALIZATION | MODE_STEP_COMPLETE)

static void update_outputs(Instance *inst) {
    double *v = inst->values;
    int finished = v[VR_cycles] > 0 && inst->completed >= v[VR_cycles];
    v[VR_ballast_command] = (inst->diving && !finished) ? v[VR_heavy_mass] : v[VR_light_mass];
    v[VR_diving] = inst->diving && !finished;
    v[VR_cycles_completed] = inst->completed;
}

/* The inflection logic, on the depth at the start of a step. */
static void inflect(Instance *inst) {
    const double *v = inst->values;
    int finished = v[VR_cycles] > 0 && inst->completed >= v[VR_cycles];
    if (inst->diving && v[VR_depth] >= v[VR_target_depth]) {
        inst->diving = 0;
        fmu_log(&inst->host, fmi2OK, LOG_ALL, "t = %g s: depth %g m, climbing", inst->time, v[VR_depth]);
    } else if (!inst->diving && !finished && v[VR_depth] <= v[VR_surface_depth]) {
        inst->completed++;
        inst->diving = !(v[VR_cycles] > 0 && inst->completed >= v[VR_cycles]);
        fmu_log(&inst->host, fmi2OK, LOG_ALL, "t = %g s: depth %g m, cycle %d done", inst->time, v[VR_depth],
                inst->completed);
    }
    update_outputs(inst);
}

static void reset(Instance *inst) {
    for (int i = 0; i < N_VARIABLES; i++) inst->values[i] = VARIABLES[i].start;
    inst->mode = MODE_INSTANTIATED;
    inst->time = 0.0;
    inst->diving = 1;
    inst->completed = 0;
    update_outputs(inst);
}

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
    Instance *inst = (Instance *)fmu_instantiate(sizeof(Instance), instanceName, fmuType, fmuGUID, MODEL_GUID, 0,
                                                 functions, loggingOn);
    if (!inst) return NULL;
    reset(inst);
    return inst;
}

void fmi2FreeInstance(fmi2Component c) {
    fmu_free(c);  /* ignores NULL and an instance freed already (see fmu_alive) */  /* the instance begins with its FmuHost */
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    (void)toleranceDefined, (void)tolerance, (void)stopTimeDefined, (void)stopTime;
    ENTER("fmi2SetupExperiment", MODE_INSTANTIATED)
    if (!isfinite(startTime)) {
        LOG_ERROR_MSG(inst, "fmi2SetupExperiment: startTime must be finite (got %g)", startTime);
        return fmi2Error;
    }
    inst->time = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    ENTER("fmi2EnterInitializationMode", MODE_INSTANTIATED)
    inst->mode = MODE_INITIALIZATION;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    ENTER("fmi2ExitInitializationMode", MODE_INITIALIZATION)
    const double *v = inst->values;
    if (!(v[VR_target_depth] > v[VR_surface_depth])) {
        LOG_ERROR_MSG(inst, "fmi2ExitInitializationMode: target_depth %g m must be deeper than surface_depth %g m",
                      v[VR_target_depth], v[VR_surface_depth]);
        return fmi2Error;  /* still in initialization mode: the master may fix it */
    }
    if (floor(v[VR_cycles]) != v[VR_cycles]) {
        LOG_ERROR_MSG(inst, "fmi2ExitInitializationMode: cycles must be a whole number (got %g)", v[VR_cycles]);
        return fmi2Error;
    }
    update_outputs(inst);
    inst->mode = MODE_STEP_COMPLETE;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) {
    ENTER("fmi2Terminate", MODE_STEP_COMPLETE)
    inst->mode = MODE_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    ENTER("fmi2Reset", ANY_MODE)
    reset(inst);
    return fmi2OK;
}

static int bad_vrs(Instance *inst, const char *function, const fmi2ValueReference vr[], size_t nvr) {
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
    if (bad_vrs(inst, "fmi2GetReal", vr, nvr)) return fmi2Error;
    if (inst->mode == MODE_INITIALIZATION) update_outputs(inst);
    for (size_t i = 0; i < nvr; i++) value[i] = inst->values[vr[i]];
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    ENTER("fmi2SetReal", SETTABLE)
    NOT_NULL("fmi2SetReal", vr, nvr)
    NOT_NULL("fmi2SetReal", value, nvr)
    if (bad_vrs(inst, "fmi2SetReal", vr, nvr)) return fmi2Error;
    for (size_t i = 0; i < nvr; i++) {  /* check all first: a rejected call changes nothing */
        const VariableInfo *info = &VARIABLES[vr[i]];
        if (info->causality != CAUSALITY_PARAMETER && info->causality != CAUSALITY_INPUT) {
            LOG_ERROR_MSG(inst, "fmi2SetReal: cannot set %s: it is not an input or a parameter", info->name);
            return fmi2Error;
        }
        if (info->causality == CAUSALITY_PARAMETER && inst->mode == MODE_STEP_COMPLETE) {
            LOG_ERROR_MSG(inst, "fmi2SetReal: cannot set %s: it is a fixed parameter and the instance is initialized",
                          info->name);
            return fmi2Error;
        }
        if (!isfinite(value[i]) || value[i] < info->min || value[i] > info->max) {
            LOG_ERROR_MSG(inst, "fmi2SetReal: %s = %g is not a finite number in [%g, %g]; the value is not changed",
                          info->name, value[i], info->min, info->max);
            return fmi2Error;
        }
    }
    for (size_t i = 0; i < nvr; i++) inst->values[vr[i]] = value[i];
    return fmi2OK;
}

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
    if (fabs(t - inst->time) > 1e-9 * fmax(1.0, fabs(inst->time))) {
        LOG_ERROR_MSG(inst, "fmi2DoStep: the step starts at t = %.17g s but the FMU is at t = %.17g s", t, inst->time);
        return fmi2Error;
    }
    inflect(inst);
    inst->time = t + h;
    return fmi2OK;
}

/* ------------------------------------------------------------------ what this FMU does not offer */

#define REFUSE(function, reason)                      \
    {                                                 \
        ENTER(#function, ANY_MODE)                    \
        LOG_ERROR_MSG(inst, #function ": " reason);   \
        return fmi2Error;                             \
    }

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[])
    REFUSE(fmi2GetInteger, "the model has only Real variables")
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[])
    REFUSE(fmi2GetBoolean, "the model has only Real variables")
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[])
    REFUSE(fmi2GetString, "the model has only Real variables")
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[])
    REFUSE(fmi2SetInteger, "the model has only Real variables")
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[])
    REFUSE(fmi2SetBoolean, "the model has only Real variables")
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[])
    REFUSE(fmi2SetString, "the model has only Real variables")
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
    REFUSE(fmi2GetFMUstate, "not supported (canGetAndSetFMUstate is false)")
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate)
    REFUSE(fmi2SetFMUstate, "not supported (canGetAndSetFMUstate is false)")
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
    REFUSE(fmi2FreeFMUstate, "not supported (canGetAndSetFMUstate is false)")
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size)
    REFUSE(fmi2SerializedFMUstateSize, "not supported (canSerializeFMUstate is false)")
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[], size_t size)
    REFUSE(fmi2SerializeFMUstate, "not supported (canSerializeFMUstate is false)")
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate)
    REFUSE(fmi2DeSerializeFMUstate, "not supported (canSerializeFMUstate is false)")
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[])
    REFUSE(fmi2GetDirectionalDerivative, "not supported")
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
    REFUSE(fmi2SetRealInputDerivatives, "not supported (canInterpolateInputs is false)")
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[])
    REFUSE(fmi2GetRealOutputDerivatives, "not supported (maxOutputDerivativeOrder is 0)")
fmi2Status fmi2CancelStep(fmi2Component c)
    REFUSE(fmi2CancelStep, "doStep never runs asynchronously")
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
    REFUSE(fmi2GetIntegerStatus, "no integer status is available")
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
    REFUSE(fmi2GetStringStatus, "no string status is available")
#pragma GCC diagnostic pop

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    ENTER("fmi2GetStatus", AFTER_INIT)
    NOT_NULL("fmi2GetStatus", value, 1)
    if (s != fmi2DoStepStatus) {
        LOG_ERROR_MSG(inst, "fmi2GetStatus: status kind %d is not available", (int)s);
        return fmi2Discard;
    }
    *value = fmi2OK;
    return fmi2OK;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    ENTER("fmi2GetRealStatus", AFTER_INIT)
    NOT_NULL("fmi2GetRealStatus", value, 1)
    if (s != fmi2LastSuccessfulTime) {
        LOG_ERROR_MSG(inst, "fmi2GetRealStatus: status kind %d is not available", (int)s);
        return fmi2Discard;
    }
    *value = inst->time;
    return fmi2OK;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    ENTER("fmi2GetBooleanStatus", AFTER_INIT)
    NOT_NULL("fmi2GetBooleanStatus", value, 1)
    if (s != fmi2Terminated) {
        LOG_ERROR_MSG(inst, "fmi2GetBooleanStatus: status kind %d is not available", (int)s);
        return fmi2Discard;
    }
    *value = fmi2False;
    return fmi2OK;
}
