/*
 * C-level benchmark driver: dlopen the packaged FMU binary and fly the paper's saw-tooth
 * through the FMI 2.0 co-simulation API, as a C master would, with nothing else in the loop.
 *
 * usage: c_driver Glider.so [--stop-time S] [--step H] [--tolerance TOL] [--repeat N] [--trajectory FILE]
 *                          [--schedule paper|trapezoid] [--manoeuvre on|off]
 * prints one JSON object: the best wall time of N flights, the integrator's counts, the final
 * state and the peak resident memory of the process; --trajectory writes t, x, y, z of the last
 * flight at every communication point (outside the timing).
 */
#include "../tests/c/portable_dl.h" /* dlopen, or LoadLibrary on Windows */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fmi2Functions.h"
#include "model_variables.h"

/* The schedules of harness/schedules.py's PaperSchedule: the paper's (hold 2.2 kg 140 s, ramp 50 s,
 * hold 0.56 kg 260 s, ramp 50 s) and the saturating trapezoid (150 s holds, 30 s ramps, which the
 * 0.05 kg/s pump cannot follow). */
static double dive = 140, ramp = 50, climb = 260;

/* The schedule between heavy (on the dives) and light (on the climbs): the ballast's 2.2 and 0.56 kg. */
static void schedule_between(double t, double heavy, double light, double *value, double *rate) {
    const double period = dive + climb + 2 * ramp;
    double phase = fmod(t, period);
    if (phase < dive) { *value = heavy; *rate = 0; return; }
    phase -= dive;
    /* the same arithmetic as PaperSchedule, so that both fly bit-identical missions */
    if (phase < ramp) { *rate = (light - heavy) / ramp; *value = heavy + (light - heavy) * phase / ramp; return; }
    phase -= ramp;
    if (phase < climb) { *value = light; *rate = 0; return; }
    phase -= climb;
    *rate = (heavy - light) / ramp;
    *value = light + (heavy - light) * phase / ramp;
}

static void schedule(double t, double *value, double *rate) { schedule_between(t, 2.2, 0.56, value, rate); }

/* The manoeuvring hour's other inputs (--manoeuvre on), on the ballast's schedule: the rudder at +10 deg
 * on every dive and -10 deg on every climb, the battery (9 kg, 5 cm below the axis) rolled to +0.2 rad on
 * the dives and -0.2 rad on the climbs, both ramping with the ballast; a 0.2 m/s current across the
 * start heading. */
static const double RUDDER = 0.17453292519943295, ROLL = 0.2, CROSS_CURRENT = 0.2;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    (void)env, (void)category;
    fprintf(stderr, "[%s %d] %s\n", name, (int)status, message);
}

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: c_driver Glider.so [--stop-time S] [--step H] [--tolerance TOL] [--repeat N] [--schedule paper|trapezoid]\n");
        return 2;
    }
    double stop_time = 3600, step = 1.0, tolerance = 0;
    int repeat = 5, manoeuvre = 0;
    const char *trajectory = NULL;
    for (int i = 2; i + 1 < argc; i += 2) {
        if (!strcmp(argv[i], "--stop-time")) stop_time = atof(argv[i + 1]);
        else if (!strcmp(argv[i], "--step")) step = atof(argv[i + 1]);
        else if (!strcmp(argv[i], "--tolerance")) tolerance = atof(argv[i + 1]);
        else if (!strcmp(argv[i], "--repeat")) repeat = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--trajectory")) trajectory = argv[i + 1];
        else if (!strcmp(argv[i], "--schedule") && !strcmp(argv[i + 1], "trapezoid")) dive = 150, ramp = 30, climb = 150;
        else if (!strcmp(argv[i], "--schedule") && !strcmp(argv[i + 1], "paper")) dive = 140, ramp = 50, climb = 260;
        else if (!strcmp(argv[i], "--manoeuvre")) manoeuvre = !strcmp(argv[i + 1], "on");
        else { fprintf(stderr, "unknown option %s\n", argv[i]); return 2; }
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "dlopen: %s\n", dlerror()); return 1; }
#define LOAD(name) name##TYPE *name = (name##TYPE *)dlsym(lib, #name); if (!name) return 1;
    LOAD(fmi2Instantiate) LOAD(fmi2SetupExperiment) LOAD(fmi2EnterInitializationMode)
    LOAD(fmi2ExitInitializationMode) LOAD(fmi2DoStep) LOAD(fmi2GetReal) LOAD(fmi2SetReal)
    LOAD(fmi2SetRealInputDerivatives) LOAD(fmi2FreeInstance)
    fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, NULL};
    const fmi2ValueReference out[] = {VR_x, VR_z, VR_theta, VR_speed, VR_integrator_steps, VR_rhs_evaluations,
                                      VR_stiff_steps};
    const fmi2ValueReference in = VR_ballast_mass, tol_vr = VR_tolerance;
    const fmi2ValueReference battery_vrs[2] = {VR_battery_mass, VR_battery_z}, steer_vrs[3] = {VR_rudder_angle,
                                                                                                VR_battery_roll, VR_current_east};
    const fmi2Integer orders[3] = {1, 1, 1};
    const double battery[2] = {9.0, 0.05};
    const fmi2Integer order = 1;
    long n = lround(stop_time / step);
    double best = INFINITY, result[7] = {0};
    const fmi2ValueReference position[] = {VR_x, VR_y, VR_z};
    double *track = trajectory ? (double *)calloc(3 * (size_t)(n + 1), sizeof(double)) : NULL;
    for (int r = 0; r < repeat; r++) {
        int record = track && r == repeat - 1;
        double elapsed_outside = 0;
        double start = now();
        fmi2Component c = fmi2Instantiate("bench", fmi2CoSimulation, MODEL_GUID, "", &callbacks, fmi2False, fmi2False);
        if (!c || fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) != fmi2OK) return 1;
        fmi2EnterInitializationMode(c);
        if (tolerance > 0) fmi2SetReal(c, &tol_vr, 1, &tolerance);
        double value, rate, steer[3] = {0, 0, CROSS_CURRENT}, steer_rates[3] = {0, 0, 0};
        schedule(0, &value, &rate);
        fmi2SetReal(c, &in, 1, &value);
        if (manoeuvre) {
            fmi2SetReal(c, battery_vrs, 2, battery);
            schedule_between(0, RUDDER, -RUDDER, &steer[0], &steer_rates[0]);
            schedule_between(0, ROLL, -ROLL, &steer[1], &steer_rates[1]);
            fmi2SetReal(c, steer_vrs, 3, steer);
        }
        if (fmi2ExitInitializationMode(c) != fmi2OK) return 1;
        if (record) {
            double t0 = now();
            fmi2GetReal(c, position, 3, track);
            elapsed_outside += now() - t0;
        }
        for (long i = 0; i < n; i++) {
            double t = i * step;
            schedule(t, &value, &rate);
            fmi2SetReal(c, &in, 1, &value);
            fmi2SetRealInputDerivatives(c, &in, 1, &order, &rate);
            if (manoeuvre) {
                schedule_between(t, RUDDER, -RUDDER, &steer[0], &steer_rates[0]);
                schedule_between(t, ROLL, -ROLL, &steer[1], &steer_rates[1]);
                fmi2SetReal(c, steer_vrs, 3, steer);
                fmi2SetRealInputDerivatives(c, steer_vrs, 3, orders, steer_rates);
            }
            if (fmi2DoStep(c, t, step, fmi2True) != fmi2OK) { fprintf(stderr, "doStep failed at %g\n", t); return 1; }
            if (record) {
                double t0 = now();
                fmi2GetReal(c, position, 3, track + 3 * (i + 1));
                elapsed_outside += now() - t0;
            }
        }
        fmi2GetReal(c, out, 7, result);
        fmi2FreeInstance(c);
        double elapsed = now() - start - elapsed_outside;
        if (elapsed < best) best = elapsed;
    }
    if (track) {
        FILE *file = fopen(trajectory, "w");
        if (!file) return 1;
        fprintf(file, "time,x,y,z\n");
        for (long i = 0; i <= n; i++)
            fprintf(file, "%.17g,%.17g,%.17g,%.17g\n", i * step, track[3 * i], track[3 * i + 1], track[3 * i + 2]);
        fclose(file);
        free(track);
    }
    /* Peak resident memory of this process image: VmHWM (getrusage's ru_maxrss would include
     * what the parent process had before exec). */
    long peak_kib = -1;
    FILE *status = fopen("/proc/self/status", "r");
    char line[256];
    while (status && fgets(line, sizeof line, status))
        if (sscanf(line, "VmHWM: %ld kB", &peak_kib) == 1) break;
    if (status) fclose(status);
    printf("{\"stop_time\": %.17g, \"step\": %.17g, \"tolerance\": %.17g, \"repeat\": %d, \"wall_time\": %.9g, "
           "\"x\": %.17g, \"z\": %.17g, \"theta\": %.17g, \"speed\": %.17g, \"integrator_steps\": %.0f, "
           "\"rhs_evaluations\": %.0f, \"stiff_steps\": %.0f, \"max_rss_kib\": %ld}\n",
           stop_time, step, tolerance, repeat, best, result[0], result[1], result[2], result[3], result[4], result[5],
           result[6], peak_kib);
    dlclose(lib);
    return 0;
}
