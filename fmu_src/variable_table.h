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

#endif
