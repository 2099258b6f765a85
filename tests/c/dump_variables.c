/* Print the compiled variable table, one variable a line, for comparison with modelDescription.xml. */
#include <stdio.h>

#include "variable_table.h"

static const char *const CAUSALITY_NAMES[] = {"parameter", "calculatedParameter", "input", "output", "local", "independent"};
static const char *const VARIABILITY_NAMES[] = {"constant", "fixed", "tunable", "discrete", "continuous"};

int main(void) {
    printf("%s\t%s\n", MODEL_IDENTIFIER_STRING, MODEL_GUID);
    for (int vr = 0; vr < N_VARIABLES; vr++) {
        const VariableInfo *v = &VARIABLES[vr];
        printf("%d\t%s\t%s\t%s\t%d\t%.17g\t%.17g\t%.17g\n", vr, v->name, CAUSALITY_NAMES[v->causality],
               VARIABILITY_NAMES[v->variability], v->has_start, v->start, v->min, v->max);
    }
    return 0;
}
