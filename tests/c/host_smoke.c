/* A minimal C co-simulation host: dlopen the FMU binary with RTLD_NOW (every
 * symbol must resolve from the FMU's own dependencies), fly 600 s, print the end. */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>

#include "fmi2Functions.h"
#include "model_variables.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    (void)env;
    va_list args;
    va_start(args, message);
    printf("[%s %d %s] ", name, (int)status, category);
    vprintf(message, args);
    printf("\n");
    va_end(args);
}

#define LOAD(name)                                                 \
    name##TYPE *name = (name##TYPE *)dlsym(lib, #name);             \
    if (!name) { printf("missing symbol %s\n", #name); return 1; }

int main(int argc, char **argv) {
    if (argc != 2) { printf("usage: host_smoke Glider.so\n"); return 2; }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { printf("dlopen failed: %s\n", dlerror()); return 1; }
    LOAD(fmi2Instantiate) LOAD(fmi2SetupExperiment) LOAD(fmi2EnterInitializationMode)
    LOAD(fmi2ExitInitializationMode) LOAD(fmi2DoStep) LOAD(fmi2GetReal) LOAD(fmi2SetReal)
    LOAD(fmi2Terminate) LOAD(fmi2FreeInstance)
    fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, NULL};
    fmi2Component c = fmi2Instantiate("host", fmi2CoSimulation, MODEL_GUID, "", &callbacks, fmi2False, fmi2False);
    if (!c) { printf("instantiate failed\n"); return 1; }
    if (fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) != fmi2OK) return 1;
    if (fmi2EnterInitializationMode(c) != fmi2OK || fmi2ExitInitializationMode(c) != fmi2OK) return 1;
    const fmi2ValueReference out[] = {VR_x, VR_z, VR_theta, VR_speed};
    fmi2Real v[4];
    for (int i = 0; i < 600; i++) {
        fmi2Real command = i < 300 ? 2.2 : 0.56;
        fmi2ValueReference in = VR_ballast_mass;
        if (fmi2SetReal(c, &in, 1, &command) != fmi2OK) return 1;
        if (fmi2DoStep(c, i, 1.0, fmi2True) != fmi2OK) return 1;
    }
    if (fmi2GetReal(c, out, 4, v) != fmi2OK) return 1;
    printf("flew 600 s: x = %.6f m, z = %.6f m, theta = %.6f rad, speed = %.6f m/s\n", v[0], v[1], v[2], v[3]);
    fmi2Terminate(c);
    fmi2FreeInstance(c);
    dlclose(lib);
    return 0;
}
