/*
 * The variable table, indexed by value reference, expanded from the generated
 * model_variables.h (itself generated from modelDescription.xml).
 */
#ifndef VARIABLE_TABLE_H
#define VARIABLE_TABLE_H

#include <math.h>

#include "model_variables.h"

enum Causality {
    CAUSALITY_PARAMETER, CAUSALITY_CALCULATEDPARAMETER, CAUSALITY_INPUT,
    CAUSALITY_OUTPUT, CAUSALITY_LOCAL, CAUSALITY_INDEPENDENT
};
enum Variability {
    VARIABILITY_CONSTANT, VARIABILITY_FIXED, VARIABILITY_TUNABLE,
    VARIABILITY_DISCRETE, VARIABILITY_CONTINUOUS
};

typedef struct {
    const char *name;
    enum Causality causality;
    enum Variability variability;
    int has_start;
    double start, min, max;
} VariableInfo;

#define VARIABLE_ROW(name, vr, causality, variability, has_start, start, min, max) \
    {#name, causality, variability, has_start, start, min, max},

static const VariableInfo VARIABLES[N_VARIABLES] = {MODEL_VARIABLES(VARIABLE_ROW)};

/* When a value is set, as every FMI version's states map onto it. */
typedef enum {
    PHASE_BEFORE_INITIALIZED, /* instantiated, initialization mode: anything but constants */
    PHASE_AT_EVENT,           /* CS step complete / step mode, ME event mode: inputs and tunable parameters */
    PHASE_CONTINUOUS          /* ME continuous-time mode: inputs */
} VariablePhase;

/* Why variable vr may not be set in phase, or NULL if it may. */
static inline const char *variable_why_not_settable(unsigned vr, VariablePhase phase) {
    const VariableInfo *info = &VARIABLES[vr];
    if (info->causality != CAUSALITY_PARAMETER && info->causality != CAUSALITY_INPUT)
        return "it is not an input or a parameter";
    if (info->variability == VARIABILITY_CONSTANT) return "it is a constant";
    if (phase == PHASE_BEFORE_INITIALIZED) return NULL;
    if (info->causality == CAUSALITY_INPUT) return NULL;
    if (info->variability == VARIABILITY_TUNABLE && phase == PHASE_AT_EVENT) return NULL;
    return "it is a fixed parameter and the instance is initialized";
}

#endif
