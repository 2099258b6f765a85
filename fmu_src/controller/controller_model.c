/*
 * BallastController: the depth-inflection logic of a glider mission as a model of the FMI layers
 * (fmu_model.h), the same logic as harness/schedules.py's DepthSchedule. At each communication
 * point it reads the depth, inflects when the dive reaches target_depth or the climb reaches
 * surface_depth, and holds its command over the step. It offers co-simulation only, and no FMU
 * state (its modelDescription.xml says so, and the layers refuse those calls).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_model.h"

struct Model {
    const FmuHost *host;
    double values[N_VARIABLES];
    double time;
    int diving;
    int completed;
};

#define LOG_ERROR_MSG(m, ...) fmu_log((m)->host, FMU_ERROR, LOG_ERROR, __VA_ARGS__)

static void update_outputs(Model *m) {
    double *v = m->values;
    int finished = v[VR_cycles] > 0 && m->completed >= v[VR_cycles];
    v[VR_ballast_command] = (m->diving && !finished) ? v[VR_heavy_mass] : v[VR_light_mass];
    v[VR_diving] = m->diving && !finished;
    v[VR_cycles_completed] = m->completed;
}

/* The inflection logic, on the depth at the start of a step. */
static void inflect(Model *m) {
    const double *v = m->values;
    int finished = v[VR_cycles] > 0 && m->completed >= v[VR_cycles];
    if (m->diving && v[VR_depth] >= v[VR_target_depth]) {
        m->diving = 0;
        fmu_log(m->host, FMU_OK, LOG_ALL, "t = %g s: depth %g m, climbing", m->time, v[VR_depth]);
    } else if (!m->diving && !finished && v[VR_depth] <= v[VR_surface_depth]) {
        m->completed++;
        m->diving = !(v[VR_cycles] > 0 && m->completed >= v[VR_cycles]);
        fmu_log(m->host, FMU_OK, LOG_ALL, "t = %g s: depth %g m, cycle %d done", m->time, v[VR_depth], m->completed);
    }
    update_outputs(m);
}

void model_reset(Model *m) {
    for (int i = 0; i < N_VARIABLES; i++) m->values[i] = VARIABLES[i].start;
    m->time = 0.0;
    m->diving = 1;
    m->completed = 0;
    update_outputs(m);
}

Model *model_new(const FmuHost *host) {
    Model *m = (Model *)calloc(1, sizeof *m);
    if (!m) return NULL;
    m->host = host;
    model_reset(m);
    return m;
}

void model_free(Model *m) { free(m); }

double model_time(const Model *m) { return m->time; }

FmuStatus model_setup_experiment(Model *m, const char *function, int tolerance_defined, double tolerance,
                                 double start_time, int stop_time_defined, double stop_time) {
    (void)tolerance_defined, (void)tolerance, (void)stop_time_defined, (void)stop_time;
    if (!isfinite(start_time)) {
        LOG_ERROR_MSG(m, "%s: startTime must be finite (got %g)", function, start_time);
        return FMU_ERROR;
    }
    m->time = start_time;
    return FMU_OK;
}

FmuStatus model_exit_initialization(Model *m, const char *function) {
    const double *v = m->values;
    if (!(v[VR_target_depth] > v[VR_surface_depth])) {
        LOG_ERROR_MSG(m, "%s: target_depth %g m must be deeper than surface_depth %g m", function,
                      v[VR_target_depth], v[VR_surface_depth]);
        return FMU_ERROR;
    }
    if (floor(v[VR_cycles]) != v[VR_cycles]) {
        LOG_ERROR_MSG(m, "%s: cycles must be a whole number (got %g)", function, v[VR_cycles]);
        return FMU_ERROR;
    }
    update_outputs(m);
    return FMU_OK;
}

FmuStatus model_get(Model *m, const char *function, int initializing, const unsigned vr[], size_t n,
                    double value[]) {
    (void)function;
    if (initializing) update_outputs(m);
    for (size_t i = 0; i < n; i++) value[i] = m->values[vr[i]];
    return FMU_OK;
}

FmuStatus model_set(Model *m, const char *function, VariablePhase phase, const unsigned vr[], size_t n,
                    const double value[], int keep_rates) {
    (void)keep_rates; /* the controller takes no input rates */
    for (size_t i = 0; i < n; i++) { /* check all first: a rejected call changes nothing */
        const VariableInfo *info = &VARIABLES[vr[i]];
        const char *why = variable_why_not_settable(vr[i], phase);
        if (why) {
            LOG_ERROR_MSG(m, "%s: cannot set %s: %s", function, info->name, why);
            return FMU_ERROR;
        }
        if (!isfinite(value[i]) || value[i] < info->min || value[i] > info->max) {
            LOG_ERROR_MSG(m, "%s: %s = %g is not a finite number in [%g, %g]; the value is not changed", function,
                          info->name, value[i], info->min, info->max);
            return FMU_ERROR;
        }
    }
    for (size_t i = 0; i < n; i++) m->values[vr[i]] = value[i];
    return FMU_OK;
}

FmuStatus model_set_input_rate(Model *m, const char *function, int input, double rate) {
    (void)input, (void)rate;
    LOG_ERROR_MSG(m, "%s: not supported (canInterpolateInputs is false)", function);
    return FMU_ERROR;
}

double model_input_rate(const Model *m, int input) {
    (void)m, (void)input;
    return 0.0;
}

FmuStatus model_do_step(Model *m, const char *function, double t, double h) {
    (void)function;
    inflect(m);
    m->time = t + h;
    return FMU_OK;
}
