/*
 * The BallastController FMU from C: its rules, then random calls with hostile values. Run by
 * tests/test_system.py plainly, under AddressSanitizer + UBSan and under valgrind.
 * usage: controller_check BallastController.so
 */
#include "portable_dl.h"
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "fmi2Functions.h"
#include "model_variables.h"

static int failures, log_count;
static const double PI = 3.14159265358979323846;
static fmi2Status last_status;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    (void)env, (void)name, (void)category, (void)message;
    last_status = status;
    log_count++;
}

#define EXPECT(cond, what)                                        \
    do {                                                          \
        if (!(cond)) {                                            \
            printf("    line %d: %s\n", __LINE__, what);          \
            failures++;                                           \
        }                                                         \
    } while (0)

#define EXPECT_REJECTED(call)                                                       \
    do {                                                                            \
        int before_ = log_count;                                                    \
        EXPECT((call) == fmi2Error, #call " was not rejected");                    \
        EXPECT(log_count > before_ && last_status == fmi2Error, #call " logged no error"); \
    } while (0)

#define F(name) static name##TYPE *p_##name;
F(fmi2Instantiate) F(fmi2FreeInstance) F(fmi2SetupExperiment) F(fmi2EnterInitializationMode)
F(fmi2ExitInitializationMode) F(fmi2DoStep) F(fmi2GetReal) F(fmi2SetReal) F(fmi2Terminate) F(fmi2Reset)
F(fmi2GetFMUstate) F(fmi2GetInteger) F(fmi2SetDebugLogging) F(fmi2GetStatus)
#undef F

static const fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, NULL};

static double get(fmi2Component c, fmi2ValueReference vr) {
    double v = NAN;
    p_fmi2GetReal(c, &vr, 1, &v);
    return v;
}

static fmi2Status set(fmi2Component c, fmi2ValueReference vr, double v) { return p_fmi2SetReal(c, &vr, 1, &v); }

static uint64_t rng = 88172645463325252ull;
static uint64_t next_random(void) {
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}

static double hostile(void) {
    static const double values[] = {NAN, INFINITY, -INFINITY, 0.0, -1.0, 1e308, 5.0, 30.0, 2.2, -1e-300, 1e9, 3.5, 1.0};
    return values[next_random() % 13];
}

int main(int argc, char **argv) {
    if (argc != 2) return 2;
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { printf("dlopen: %s\n", dlerror()); return 2; }
#define L(name) p_##name = (name##TYPE *)dlsym(lib, #name); if (!p_##name) { printf("no %s\n", #name); return 2; }
    L(fmi2Instantiate) L(fmi2FreeInstance) L(fmi2SetupExperiment) L(fmi2EnterInitializationMode)
    L(fmi2ExitInitializationMode) L(fmi2DoStep) L(fmi2GetReal) L(fmi2SetReal) L(fmi2Terminate) L(fmi2Reset)
    L(fmi2GetFMUstate) L(fmi2GetInteger) L(fmi2SetDebugLogging) L(fmi2GetStatus)

    EXPECT(p_fmi2Instantiate("c", fmi2ModelExchange, MODEL_GUID, "", &callbacks, 0, 0) == NULL, "ME accepted");
    EXPECT(p_fmi2Instantiate("c", fmi2CoSimulation, "{bad}", "", &callbacks, 0, 0) == NULL, "bad GUID accepted");
    EXPECT(p_fmi2DoStep(NULL, 0, 1, fmi2True) == fmi2Error, "NULL instance");
    p_fmi2FreeInstance(NULL);

    fmi2Component c = p_fmi2Instantiate("c", fmi2CoSimulation, MODEL_GUID, "", &callbacks, 0, 0);
    EXPECT(c != NULL, "instantiation failed");
    EXPECT_REJECTED(p_fmi2DoStep(c, 0, 1, fmi2True));
    EXPECT_REJECTED(p_fmi2GetReal(c, (fmi2ValueReference[]){VR_ballast_command}, 1, (fmi2Real[1]){0}));
    p_fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
    p_fmi2EnterInitializationMode(c);
    EXPECT_REJECTED(set(c, VR_depth, NAN));
    EXPECT_REJECTED(set(c, VR_heavy_mass, -1.0));
    EXPECT_REJECTED(set(c, VR_ballast_command, 1.0));
    EXPECT_REJECTED(p_fmi2GetReal(c, (fmi2ValueReference[]){N_VARIABLES}, 1, (fmi2Real[1]){0}));
    EXPECT_REJECTED(p_fmi2GetReal(c, NULL, 1, (fmi2Real[1]){0}));
    EXPECT_REJECTED(p_fmi2GetInteger(c, (fmi2ValueReference[]){0}, 1, (fmi2Integer[1]){0}));
    EXPECT_REJECTED(p_fmi2GetFMUstate(c, (fmi2FMUstate[1]){NULL}));
    set(c, VR_cycles, 1.5);
    EXPECT_REJECTED(p_fmi2ExitInitializationMode(c));
    set(c, VR_cycles, 1.0);
    set(c, VR_surface_depth, 31.0);
    EXPECT_REJECTED(p_fmi2ExitInitializationMode(c));
    set(c, VR_surface_depth, 5.0);
    EXPECT(p_fmi2ExitInitializationMode(c) == fmi2OK, "repaired initialization failed");
    EXPECT(get(c, VR_ballast_command) == 2.2, "does not start heavy");
    EXPECT_REJECTED(set(c, VR_target_depth, 20.0));
    EXPECT_REJECTED(p_fmi2DoStep(c, 0, 0.0, fmi2True));
    EXPECT_REJECTED(p_fmi2DoStep(c, 3, 1.0, fmi2True));
    /* one cycle: dive to 30 m, climb to 5 m, then light for good */
    const double depths[] = {10, 29.9, 30.0, 20, 5.1, 5.0, 20, 40, 2};
    const double expect[] = {2.2, 2.2, 0.56, 0.56, 0.56, 0.56, 0.56, 0.56, 0.56};
    for (int i = 0; i < 9; i++) {
        set(c, VR_depth, depths[i]);
        EXPECT(p_fmi2DoStep(c, i, 1.0, fmi2True) == fmi2OK, "step failed");
        if (get(c, VR_ballast_command) != expect[i]) {
            printf("    step %d: command %g, expected %g\n", i, get(c, VR_ballast_command), expect[i]);
            failures++;
        }
    }
    EXPECT(get(c, VR_cycles_completed) == 1.0, "the cycle was not counted");
    EXPECT(p_fmi2Terminate(c) == fmi2OK, "terminate failed");
    EXPECT_REJECTED(p_fmi2DoStep(c, 9, 1.0, fmi2True));
    p_fmi2FreeInstance(c);

    /* the mission controller's rules: its switches, counts, radii and rudder rate are checked on exit */
    c = p_fmi2Instantiate("m", fmi2CoSimulation, MODEL_GUID, "", &callbacks, 0, 0);
    p_fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
    p_fmi2EnterInitializationMode(c);
    EXPECT_REJECTED(set(c, VR_gps_north, 2e9));      /* beyond any glider's range */
    EXPECT_REJECTED(set(c, VR_waypoint_count, 17.0));
    EXPECT_REJECTED(set(c, VR_waypoint_radius_3, -1.0));
    EXPECT_REJECTED(set(c, VR_rudder_speed, NAN));
    const struct { fmi2ValueReference vr; double bad, good; } rules[] = {
        {VR_waypoint_count, 2.5, 1.0}, {VR_heading_hold, 0.5, 1.0}, {VR_current_correction, 2.0, 1.0},
        {VR_yos_per_segment, 0.1, 1.0}, {VR_rudder_speed, 0.0, 0.0981}, {VR_waypoint_radius_1, 0.0, 30.0},
        {VR_line_of_sight, 0.5, 0.0}, {VR_lookahead, 0.0, 100.0}};
    EXPECT_REJECTED(set(c, VR_lookahead, -5.0));
    EXPECT_REJECTED(set(c, VR_line_of_sight, 2.0));
    set(c, VR_waypoint_count, 1.0);
    for (int i = 0; i < 8; i++) {
        set(c, rules[i].vr, rules[i].bad);
        EXPECT_REJECTED(p_fmi2ExitInitializationMode(c));
        set(c, rules[i].vr, rules[i].good);
    }
    set(c, VR_waypoint_count, 0.0);
    set(c, VR_heading_setpoint, 1.0); /* heading_hold 1: steer to 1 rad from a heading of 0 */
    EXPECT(p_fmi2ExitInitializationMode(c) == fmi2OK, "repaired mission initialization failed");
    double rudder = 0.0;
    for (int i = 0; i < 12; i++) {
        EXPECT(p_fmi2DoStep(c, i, 1.0, fmi2True) == fmi2OK, "steering step failed");
        double next = get(c, VR_rudder_command);
        EXPECT(next > rudder || next == 0.43, "the rudder does not turn the glider to starboard, to its limit");
        EXPECT(next - rudder <= 0.0981 + 1e-12, "the rudder moved faster than rudder_speed");
        rudder = next;
    }
    EXPECT(rudder == 0.43 && get(c, VR_heading_command) == 1.0, "the rudder is not hard over to starboard");
    set(c, VR_heading, 1.0 - 0.05); /* within the deadband, turning slowly: the rudder is held */
    set(c, VR_heading_rate, 0.005);
    p_fmi2DoStep(c, 12, 1.0, fmi2True);
    EXPECT(get(c, VR_rudder_command) == 0.43, "the rudder moved inside the deadband");
    set(c, VR_heading, 1.2); /* past the setpoint: the rudder comes back at its rate */
    p_fmi2DoStep(c, 13, 1.0, fmi2True);
    EXPECT(get(c, VR_rudder_command) == 0.43 - 0.0981, "the rudder did not come back at its rate");
    p_fmi2FreeInstance(c);

    /* one yo to the surface in a current of 0.2 m/s north: the fix sees it */
    c = p_fmi2Instantiate("f", fmi2CoSimulation, MODEL_GUID, "", &callbacks, 0, 0);
    p_fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
    p_fmi2EnterInitializationMode(c);
    set(c, VR_yos_per_segment, 1.0);
    set(c, VR_gps_north, 7.0); /* the first fix, at the first step */
    p_fmi2ExitInitializationMode(c);
    for (int i = 0; i <= 60; i++) { /* down to 30 m and back up to the surface in 60 s, 1 m/s east through the water */
        set(c, VR_depth, i <= 30 ? i : 60 - i);
        set(c, VR_water_east, i);
        set(c, VR_gps_east, i);
        set(c, VR_gps_north, 7.0 + 0.2 * i);
        EXPECT(p_fmi2DoStep(c, i, 1.0, fmi2True) == fmi2OK, "yo step failed");
    }
    EXPECT(get(c, VR_mode) == 0.0 && get(c, VR_surfacings) == 1.0, "the glider did not surface for its fix");
    EXPECT(fabs(get(c, VR_current_north_estimate) - 0.2) < 1e-12 && get(c, VR_current_east_estimate) == 0.0,
           "the fix did not estimate the current");
    EXPECT(fabs(get(c, VR_fix_error_north) - 12.0) < 1e-12, "the dead reckoning's error at the fix is not 60 s of current");
    EXPECT(get(c, VR_ballast_command) == 0.56 && get(c, VR_rudder_command) == 0.0, "not light and amidships at the surface");
    p_fmi2FreeInstance(c);

    /* the course to a waypoint 1000 m east of the launch fix, from dead-reckoned positions off the line: homing
     * steers for the waypoint, line of sight (lookahead 100 m) for the point 100 m ahead on the line (Fossen's
     * a + atan(-e / lookahead)), and for the waypoint within the lookahead of it; the cross-track error is
     * positive to starboard of the leg (south of it, going east) */
    const struct { double north, east, homing, line_of_sight, cross_track; } courses[] = {
        {40.0, 200.0, atan2(800.0, -40.0), 0.5 * PI + atan(40.0 / 100.0), -40.0},
        {-25.0, 500.0, atan2(500.0, 25.0), 0.5 * PI - atan(25.0 / 100.0), 25.0},
        {10.0, 950.0, atan2(50.0, -10.0), atan2(50.0, -10.0), -10.0},
        {-10.0, 1020.0, 2.0 * PI + atan2(-20.0, 10.0), 2.0 * PI + atan2(-20.0, 10.0), 10.0}};
    for (int mode = 0; mode <= 1; mode++) {
        c = p_fmi2Instantiate("l", fmi2CoSimulation, MODEL_GUID, "", &callbacks, 0, 0);
        p_fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
        p_fmi2EnterInitializationMode(c);
        set(c, VR_waypoint_count, 1.0);
        set(c, VR_waypoint_east_1, 1000.0);
        set(c, VR_waypoint_radius_1, 5.0);
        set(c, VR_line_of_sight, mode);
        set(c, VR_lookahead, 100.0);
        set(c, VR_depth, 10.0);
        p_fmi2ExitInitializationMode(c);
        p_fmi2DoStep(c, 0, 1.0, fmi2True); /* the launch fix at (0, 0) */
        for (int i = 0; i < 4; i++) {
            set(c, VR_water_north, courses[i].north);
            set(c, VR_water_east, courses[i].east);
            EXPECT(p_fmi2DoStep(c, 1 + i, 1.0, fmi2True) == fmi2OK, "guidance step failed");
            double expected = mode ? courses[i].line_of_sight : courses[i].homing;
            if (fabs(get(c, VR_heading_command) - expected) > 1e-12 ||
                fabs(get(c, VR_cross_track_error) - courses[i].cross_track) > 1e-12) {
                printf("    %s at (%g, %g): course %.15g, expected %.15g; cross track %g, expected %g\n",
                       mode ? "line of sight" : "homing", courses[i].north, courses[i].east,
                       get(c, VR_heading_command), expected, get(c, VR_cross_track_error), courses[i].cross_track);
                failures++;
            }
        }
        p_fmi2FreeInstance(c);
    }

    /* a step that would end at an infinite time is refused */
    c = p_fmi2Instantiate("t", fmi2CoSimulation, MODEL_GUID, "", &callbacks, 0, 0);
    p_fmi2SetupExperiment(c, fmi2False, 0, 1e308, fmi2False, 0);
    p_fmi2EnterInitializationMode(c);
    p_fmi2ExitInitializationMode(c);
    EXPECT_REJECTED(p_fmi2DoStep(c, 1e308, 1e308, fmi2True));
    p_fmi2FreeInstance(c);

    /* random calls with hostile values: only the standard's statuses, no crash, no leak */
    int calls = 0;
    for (int session = 0; session < 500; session++) {
        c = p_fmi2Instantiate("r", fmi2CoSimulation, MODEL_GUID, "", &callbacks, 0, 0);
        double t = 0;
        for (int i = 0; i < 40; i++, calls++) {
            fmi2ValueReference vr = (fmi2ValueReference)(next_random() % (N_VARIABLES + 3));
            double v = hostile(), out = 0;
            fmi2Status s = fmi2OK, st;
            switch (next_random() % 9) {
                case 0: s = p_fmi2SetupExperiment(c, 0, 0, hostile(), 0, 0); break;
                case 1: s = p_fmi2EnterInitializationMode(c); break;
                case 2: s = p_fmi2ExitInitializationMode(c); break;
                case 3: s = p_fmi2SetReal(c, &vr, next_random() % 2, &v); break;
                case 4: s = p_fmi2GetReal(c, &vr, next_random() % 2, &out); break;
                case 5: s = p_fmi2DoStep(c, (next_random() % 3) ? t : hostile(), (next_random() % 3) ? 1.0 : hostile(), 1);
                        if (s == fmi2OK) t += 1.0;
                        break;
                case 6: s = p_fmi2Terminate(c); break;
                case 7: s = (next_random() % 4) ? p_fmi2GetStatus(c, (fmi2StatusKind)(next_random() % 5), &st) : p_fmi2Reset(c);
                        break;
                case 8: s = p_fmi2SetDebugLogging(c, 1, next_random() % 2, (fmi2String[]){"logAll"}); break;
            }
            EXPECT(s == fmi2OK || s == fmi2Warning || s == fmi2Discard || s == fmi2Error, "status out of the standard's set");
        }
        p_fmi2FreeInstance(c);
    }
    printf("%d random calls\n", calls);
    dlclose(lib);
    printf("%d passed, %d failed\n", failures ? 0 : 1, failures ? 1 : 0);
    return failures ? 1 : 0;
}
