/*
 * Conformance and robustness driver for the glider FMU, in C, without Python.
 * It dlopens the FMU binary and calls it the way masters do, and the ways they
 * should not: every case asserts the returned status and, for a rejected call,
 * that the logger got a message. Run under AddressSanitizer + UBSan and under
 * valgrind by tests/test_conformance.py.
 *
 * usage: fmi_conformance Glider.so [case ...]     (no case: all; "list": names)
 */
#include "portable_dl.h"
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "model_variables.h"

#define EXPECTED_ERROR fmi2Error
#define ERROR_NAME "fmi2Error"
#include "expect.h"

/* ------------------------------------------------------------------ the API, loaded */

#define API_FUNCTIONS(X)                                                                                         \
    X(fmi2GetTypesPlatform) X(fmi2GetVersion) X(fmi2SetDebugLogging) X(fmi2Instantiate) X(fmi2FreeInstance)     \
    X(fmi2SetupExperiment) X(fmi2EnterInitializationMode) X(fmi2ExitInitializationMode) X(fmi2Terminate)        \
    X(fmi2Reset) X(fmi2GetReal) X(fmi2GetInteger) X(fmi2GetBoolean) X(fmi2GetString) X(fmi2SetReal)             \
    X(fmi2SetInteger) X(fmi2SetBoolean) X(fmi2SetString) X(fmi2GetFMUstate) X(fmi2SetFMUstate)                  \
    X(fmi2FreeFMUstate) X(fmi2SerializedFMUstateSize) X(fmi2SerializeFMUstate) X(fmi2DeSerializeFMUstate)       \
    X(fmi2GetDirectionalDerivative) X(fmi2SetRealInputDerivatives) X(fmi2GetRealOutputDerivatives)              \
    X(fmi2DoStep) X(fmi2CancelStep) X(fmi2GetStatus) X(fmi2GetRealStatus) X(fmi2GetIntegerStatus)               \
    X(fmi2GetBooleanStatus) X(fmi2GetStringStatus) X(fmi2EnterEventMode) X(fmi2NewDiscreteStates)               \
    X(fmi2EnterContinuousTimeMode) X(fmi2CompletedIntegratorStep) X(fmi2SetTime) X(fmi2SetContinuousStates)     \
    X(fmi2GetDerivatives) X(fmi2GetEventIndicators) X(fmi2GetContinuousStates) X(fmi2GetNominalsOfContinuousStates)

typedef struct {
#define FIELD(name) name##TYPE *name;
    API_FUNCTIONS(FIELD)
#undef FIELD
} Api;

static Api api;

/* ------------------------------------------------------------------ logging and expectations */

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    (void)env;
    (void)name;
    va_list args;
    va_start(args, message);
    vsnprintf(last_message, sizeof last_message, message, args);
    va_end(args);
    snprintf(last_category, sizeof last_category, "%s", category ? category : "");
    last_status = (int)status;
    log_count++;
}

static void silent_logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                          fmi2String message, ...) {
    (void)env, (void)name, (void)status, (void)category, (void)message;
}

static const fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, NULL};
static const fmi2CallbackFunctions silent_callbacks = {silent_logger, NULL, NULL, NULL, NULL};


/* ------------------------------------------------------------------ helpers */

static fmi2Component new_instance(const char *name, fmi2Type type, const fmi2CallbackFunctions *cb) {
    return api.fmi2Instantiate(name, type, MODEL_GUID, "file:///tmp", cb, fmi2False, fmi2False);
}

static fmi2Component initialized_cs(const char *name) {
    fmi2Component c = new_instance(name, fmi2CoSimulation, &callbacks);
    if (!c) return NULL;
    if (api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) != fmi2OK ||
        api.fmi2EnterInitializationMode(c) != fmi2OK || api.fmi2ExitInitializationMode(c) != fmi2OK) {
        api.fmi2FreeInstance(c);
        return NULL;
    }
    return c;
}

static double get(fmi2Component c, fmi2ValueReference vr) {
    double v = NAN;
    api.fmi2GetReal(c, &vr, 1, &v);
    return v;
}

static fmi2Status set(fmi2Component c, fmi2ValueReference vr, double value) {
    return api.fmi2SetReal(c, &vr, 1, &value);
}

/* Fly n steps of h from t0 with a saw-tooth-like command; returns the status of the last step. */
static fmi2Status fly(fmi2Component c, double t0, int n, double h) {
    fmi2Status status = fmi2OK;
    for (int i = 0; i < n && status == fmi2OK; i++) {
        double t = t0 + i * h;
        set(c, VR_ballast_mass, fmod(t, 400.0) < 200.0 ? 2.2 : 0.56);
        status = api.fmi2DoStep(c, t, h, fmi2True);
    }
    return status;
}

#define N_PROBES 6
static const fmi2ValueReference PROBES[N_PROBES] = {VR_x, VR_z, VR_theta, VR_U, VR_W, VR_tank_mass};

static void probe(fmi2Component c, double out[N_PROBES]) { api.fmi2GetReal(c, PROBES, N_PROBES, out); }

static int same_bits(const double *a, const double *b, int n) { return memcmp(a, b, sizeof(double) * (size_t)n) == 0; }

/* ------------------------------------------------------------------ cases */

static void case_null_instance(void) {
    fmi2Real r = 0;
    fmi2ValueReference vr = VR_x;
    fmi2FMUstate s = NULL;
    fmi2Status st;
    fmi2Boolean b;
    fmi2EventInfo info;
    EXPECT_STATUS(api.fmi2SetDebugLogging(NULL, fmi2True, 0, NULL), fmi2Error);
    EXPECT_STATUS(api.fmi2SetupExperiment(NULL, fmi2False, 0, 0, fmi2False, 0), fmi2Error);
    EXPECT_STATUS(api.fmi2EnterInitializationMode(NULL), fmi2Error);
    EXPECT_STATUS(api.fmi2ExitInitializationMode(NULL), fmi2Error);
    EXPECT_STATUS(api.fmi2Terminate(NULL), fmi2Error);
    EXPECT_STATUS(api.fmi2Reset(NULL), fmi2Error);
    EXPECT_STATUS(api.fmi2GetReal(NULL, &vr, 1, &r), fmi2Error);
    EXPECT_STATUS(api.fmi2SetReal(NULL, &vr, 1, &r), fmi2Error);
    EXPECT_STATUS(api.fmi2DoStep(NULL, 0, 1, fmi2True), fmi2Error);
    EXPECT_STATUS(api.fmi2GetFMUstate(NULL, &s), fmi2Error);
    EXPECT_STATUS(api.fmi2SetFMUstate(NULL, s), fmi2Error);
    EXPECT_STATUS(api.fmi2GetStatus(NULL, fmi2DoStepStatus, &st), fmi2Error);
    EXPECT_STATUS(api.fmi2GetBooleanStatus(NULL, fmi2Terminated, &b), fmi2Error);
    EXPECT_STATUS(api.fmi2NewDiscreteStates(NULL, &info), fmi2Error);
    EXPECT_STATUS(api.fmi2GetDerivatives(NULL, &r, 1), fmi2Error);
    api.fmi2FreeInstance(NULL);  /* must not crash */
    EXPECT(strcmp(api.fmi2GetVersion(), "2.0") == 0, "fmi2GetVersion is %s", api.fmi2GetVersion());
    EXPECT(strcmp(api.fmi2GetTypesPlatform(), "default") == 0, "fmi2GetTypesPlatform is %s", api.fmi2GetTypesPlatform());
}

static void case_instantiate_rejects_bad_arguments(void) {
    int before = log_count;
    EXPECT(api.fmi2Instantiate("g", fmi2CoSimulation, "{wrong}", "", &callbacks, fmi2False, fmi2False) == NULL,
           "a wrong GUID was accepted");
    EXPECT(log_count > before, "no message for a wrong GUID");
    EXPECT_MESSAGE_CONTAINS("GUID");
    before = log_count;
    EXPECT(api.fmi2Instantiate("", fmi2CoSimulation, MODEL_GUID, "", &callbacks, fmi2False, fmi2False) == NULL,
           "an empty instance name was accepted");
    EXPECT(api.fmi2Instantiate(NULL, fmi2CoSimulation, MODEL_GUID, "", &callbacks, fmi2False, fmi2False) == NULL,
           "a NULL instance name was accepted");
    EXPECT(api.fmi2Instantiate("g", (fmi2Type)7, MODEL_GUID, "", &callbacks, fmi2False, fmi2False) == NULL,
           "an unknown fmuType was accepted");
    EXPECT(api.fmi2Instantiate("g", fmi2CoSimulation, NULL, "", &callbacks, fmi2False, fmi2False) == NULL,
           "a NULL GUID was accepted");
    EXPECT(log_count >= before + 4, "not every rejected instantiation was logged");
    EXPECT(api.fmi2Instantiate("g", fmi2CoSimulation, "{wrong}", "", NULL, fmi2False, fmi2False) == NULL,
           "NULL callbacks and a wrong GUID were accepted");
    fmi2Component c = api.fmi2Instantiate("g", fmi2CoSimulation, MODEL_GUID, NULL, NULL, fmi2False, fmi2False);
    EXPECT(c != NULL, "NULL callbacks and resource location should still instantiate");
    if (c) {
        fmi2ValueReference vr = 999999;
        double v;
        EXPECT_STATUS(api.fmi2GetReal(c, &vr, 1, &v), fmi2Error);  /* no logger: still no crash */
        api.fmi2FreeInstance(c);
    }
}

static void case_illegal_call_sequences(void) {
    fmi2Component c = new_instance("seq", fmi2CoSimulation, &callbacks);
    double v;
    fmi2ValueReference vr = VR_x;
    EXPECT_REJECTED(api.fmi2DoStep(c, 0, 1, fmi2True));
    EXPECT_MESSAGE_CONTAINS("illegal call sequence");
    EXPECT_REJECTED(api.fmi2GetReal(c, &vr, 1, &v));
    EXPECT_REJECTED(api.fmi2ExitInitializationMode(c));
    EXPECT_REJECTED(api.fmi2Terminate(c));
    EXPECT_STATUS(api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0), fmi2OK);
    EXPECT_STATUS(api.fmi2EnterInitializationMode(c), fmi2OK);
    EXPECT_REJECTED(api.fmi2EnterInitializationMode(c));
    EXPECT_REJECTED(api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0));
    EXPECT_REJECTED(api.fmi2DoStep(c, 0, 1, fmi2True));
    EXPECT_STATUS(api.fmi2ExitInitializationMode(c), fmi2OK);
    /* model-exchange functions on a co-simulation instance */
    fmi2EventInfo info;
    fmi2Real x[N_MODEL_STATES];
    EXPECT_REJECTED(api.fmi2NewDiscreteStates(c, &info));
    EXPECT_REJECTED(api.fmi2EnterContinuousTimeMode(c));
    EXPECT_REJECTED(api.fmi2GetDerivatives(c, x, N_MODEL_STATES));
    EXPECT_REJECTED(api.fmi2SetTime(c, 1.0));
    EXPECT_REJECTED(api.fmi2CancelStep(c));
    EXPECT_REJECTED(api.fmi2GetRealOutputDerivatives(c, &vr, 1, (fmi2Integer[]){1}, &v));
    EXPECT_REJECTED(api.fmi2GetDirectionalDerivative(c, &vr, 1, &vr, 1, &v, &v));
    /* the instance is unharmed: a legal step still works */
    EXPECT_STATUS(api.fmi2DoStep(c, 0, 1, fmi2True), fmi2OK);
    EXPECT_STATUS(api.fmi2Terminate(c), fmi2OK);
    EXPECT_REJECTED(api.fmi2DoStep(c, 1, 1, fmi2True));
    EXPECT_REJECTED(api.fmi2Terminate(c));
    EXPECT_STATUS(api.fmi2GetReal(c, &vr, 1, &v), fmi2OK);  /* values stay readable after terminate */
    api.fmi2FreeInstance(c);
}

static void case_value_references_and_arrays(void) {
    fmi2Component c = initialized_cs("vr");
    fmi2ValueReference bad[2] = {VR_x, N_VARIABLES};
    double out[2] = {-7.0, -7.0};
    EXPECT_REJECTED(api.fmi2GetReal(c, bad, 2, out));
    EXPECT_MESSAGE_CONTAINS("unknown value reference");
    EXPECT(out[0] == -7.0 && out[1] == -7.0, "a rejected fmi2GetReal wrote into its output array");
    fmi2ValueReference huge = 0xFFFFFFFFu;
    EXPECT_REJECTED(api.fmi2GetReal(c, &huge, 1, out));
    EXPECT_REJECTED(api.fmi2GetReal(c, NULL, 1, out));
    EXPECT_REJECTED(api.fmi2GetReal(c, bad, 1, NULL));
    EXPECT_STATUS(api.fmi2GetReal(c, NULL, 0, NULL), fmi2OK);  /* nothing asked, nothing to check */
    EXPECT_REJECTED(set(c, VR_x, 1.0));  /* an output */
    EXPECT_MESSAGE_CONTAINS("not an input or a parameter");
    EXPECT_REJECTED(set(c, VR_m_h, 30.0));  /* a fixed parameter after initialization */
    EXPECT_MESSAGE_CONTAINS("fixed parameter");
    EXPECT(get(c, VR_m_h) == 26.9, "a rejected set changed m_h");
    /* a mixed call with one bad entry changes nothing */
    fmi2ValueReference mixed[2] = {VR_ballast_mass, VR_x};
    double values[2] = {1.0, 5.0};
    EXPECT_REJECTED(api.fmi2SetReal(c, mixed, 2, values));
    EXPECT(get(c, VR_ballast_mass) == 2.2, "a rejected set changed ballast_mass");
    fmi2Integer i = 0;
    fmi2Boolean b = 0;
    fmi2String s = NULL;
    fmi2ValueReference vr = VR_x;
    EXPECT_REJECTED(api.fmi2GetInteger(c, &vr, 1, &i));
    EXPECT_REJECTED(api.fmi2GetBoolean(c, &vr, 1, &b));
    EXPECT_REJECTED(api.fmi2GetString(c, &vr, 1, &s));
    EXPECT_REJECTED(api.fmi2SetInteger(c, &vr, 1, &i));
    EXPECT_REJECTED(api.fmi2SetBoolean(c, &vr, 1, &b));
    EXPECT_REJECTED(api.fmi2SetString(c, &vr, 1, &s));
    EXPECT_STATUS(api.fmi2GetInteger(c, NULL, 0, NULL), fmi2OK);
    EXPECT_STATUS(api.fmi2DoStep(c, 0, 1, fmi2True), fmi2OK);
    api.fmi2FreeInstance(c);
}

static void case_bad_values(void) {
    fmi2Component c = new_instance("values", fmi2CoSimulation, &callbacks);
    api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
    api.fmi2EnterInitializationMode(c);
    EXPECT_REJECTED(set(c, VR_K_D0, NAN));
    EXPECT_MESSAGE_CONTAINS("finite");
    EXPECT_REJECTED(set(c, VR_K_D0, INFINITY));
    EXPECT(get(c, VR_K_D0) == 7.19, "a rejected NaN changed K_D0");
    EXPECT_REJECTED(set(c, VR_m_h, -1.0));  /* below its min */
    EXPECT_MESSAGE_CONTAINS("outside its range");
    EXPECT_REJECTED(set(c, VR_tolerance, 0.5));  /* above its max */
    EXPECT_REJECTED(set(c, VR_ballast_mass, NAN));
    EXPECT(get(c, VR_ballast_mass) == 2.2, "a rejected NaN changed the command");
    /* out-of-range commands are kept as set, and the servo stops at its end; in initialization, where the
     * limit may still be set after the command, the warning comes when it ends (below) */
    EXPECT_STATUS(set(c, VR_ballast_mass, -0.5), fmi2OK);
    EXPECT(get(c, VR_ballast_mass) == -0.5, "a command did not read back as it was set");
    /* parameters that only fail together are caught at the end of initialization, and can be fixed */
    EXPECT_STATUS(set(c, VR_v, 0.0), fmi2OK);
    EXPECT_REJECTED(api.fmi2ExitInitializationMode(c));
    EXPECT_MESSAGE_CONTAINS("volume");
    set(c, VR_v, 0.0274);
    set(c, VR_rho, 0.0);
    EXPECT_REJECTED(api.fmi2ExitInitializationMode(c));
    EXPECT_MESSAGE_CONTAINS("density");
    set(c, VR_rho, 1023.6);
    set(c, VR_battery_mass, 30.0);  /* heavier than the hull that includes it */
    EXPECT_REJECTED(api.fmi2ExitInitializationMode(c));
    EXPECT_MESSAGE_CONTAINS("battery_mass");
    set(c, VR_battery_mass, 0.0);
    set(c, VR_tank_capacity, 0.0);
    EXPECT_REJECTED(api.fmi2ExitInitializationMode(c));
    set(c, VR_tank_capacity, 2.5);
    set(c, VR_ballast_mass, 99.0);
    /* the command against its final limit, with a warning, logged with logging off */
    int before = log_count;
    EXPECT_STATUS(api.fmi2ExitInitializationMode(c), fmi2Warning);
    EXPECT(log_count > before && last_status == fmi2Warning, "no warning for an over-capacity ballast");
    EXPECT_MESSAGE_CONTAINS("clamped");
    EXPECT(get(c, VR_tank_mass) == 2.5, "an over-capacity command did not fill the tank to its capacity");
    EXPECT_STATUS(api.fmi2DoStep(c, 0, 10, fmi2True), fmi2OK);
    EXPECT(isfinite(get(c, VR_x)), "the repaired instance did not fly");
    EXPECT(get(c, VR_tank_mass) == 2.5, "the tank left its capacity under an over-capacity command");
    /* during the flight the warning comes when the command is set */
    EXPECT_REJECTED(set(c, VR_ballast_mass, -INFINITY));
    EXPECT_STATUS(set(c, VR_ballast_mass, 3.0), fmi2Warning);
    EXPECT(get(c, VR_ballast_mass) == 3.0, "a command did not read back as it was set");
    EXPECT_STATUS(api.fmi2DoStep(c, 10, 10, fmi2True), fmi2OK);
    api.fmi2FreeInstance(c);
}

static void case_bad_communication_steps(void) {
    fmi2Component c = new_instance("steps", fmi2CoSimulation, &callbacks);
    api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2True, 100.0);
    api.fmi2EnterInitializationMode(c);
    api.fmi2ExitInitializationMode(c);
    double before[N_PROBES], after[N_PROBES];
    probe(c, before);
    EXPECT_REJECTED(api.fmi2DoStep(c, 0, 0.0, fmi2True));
    EXPECT_MESSAGE_CONTAINS("positive");
    EXPECT_REJECTED(api.fmi2DoStep(c, 0, -1.0, fmi2True));
    EXPECT_REJECTED(api.fmi2DoStep(c, 0, NAN, fmi2True));
    EXPECT_REJECTED(api.fmi2DoStep(c, 0, INFINITY, fmi2True));
    EXPECT_REJECTED(api.fmi2DoStep(c, NAN, 1.0, fmi2True));
    EXPECT_REJECTED(api.fmi2DoStep(c, 5.0, 1.0, fmi2True));  /* not where the FMU is */
    EXPECT_MESSAGE_CONTAINS("but the FMU is at");
    EXPECT_REJECTED(api.fmi2DoStep(c, 0, 150.0, fmi2True));  /* past the stop time */
    EXPECT_MESSAGE_CONTAINS("stop time");
    probe(c, after);
    EXPECT(same_bits(before, after, N_PROBES), "a rejected doStep changed the state");
    EXPECT_STATUS(api.fmi2DoStep(c, 0, 1e-300, fmi2True), fmi2OK);  /* tiny, but it advances time */
    EXPECT_STATUS(api.fmi2DoStep(c, 1e-300, 1.0 - 1e-300, fmi2True), fmi2OK);  /* and the next step is normal */
    EXPECT_REJECTED(api.fmi2DoStep(c, 1.0, 1e-17, fmi2True));  /* 1 + 1e-17 == 1: no progress */
    EXPECT_MESSAGE_CONTAINS("too small");
    fmi2Real t = -1;
    EXPECT_STATUS(api.fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &t), fmi2OK);
    EXPECT(t == 1.0, "last successful time %g", t);
    EXPECT_STATUS(api.fmi2DoStep(c, 1.0, 99.0, fmi2True), fmi2OK);  /* exactly to the stop time */
    EXPECT_REJECTED(api.fmi2SetupExperiment(c, fmi2True, NAN, 0, fmi2False, 0));
    api.fmi2FreeInstance(c);
    c = new_instance("setup", fmi2CoSimulation, &callbacks);
    EXPECT_REJECTED(api.fmi2SetupExperiment(c, fmi2True, -1e-6, 0, fmi2False, 0));
    EXPECT_REJECTED(api.fmi2SetupExperiment(c, fmi2False, 0, INFINITY, fmi2False, 0));
    EXPECT_REJECTED(api.fmi2SetupExperiment(c, fmi2False, 0, 10, fmi2True, 5));
    EXPECT_STATUS(api.fmi2SetupExperiment(c, fmi2True, 1e-6, 10, fmi2True, 20), fmi2OK);
    api.fmi2FreeInstance(c);
}

static void case_divergence_ends_with_discard(void) {
    fmi2Component c = new_instance("diverge", fmi2CoSimulation, &callbacks);
    api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
    api.fmi2EnterInitializationMode(c);
    /* no pitch damping and a pitch moment that drives the angle of attack up a hundred times
     * stronger than Table 1's restores it: the flight blows up */
    set(c, VR_K_Q, 0.0);
    set(c, VR_K_M, -1e5);
    api.fmi2ExitInitializationMode(c);
    api.fmi2SetDebugLogging(c, fmi2True, 1, (fmi2String[]){"logStatusDiscard"});
    fmi2Status status = fmi2OK;
    double t = 0;
    while (status == fmi2OK && t < 1000) {
        status = api.fmi2DoStep(c, t, 10.0, fmi2True);
        if (status == fmi2OK) t += 10.0;
    }
    EXPECT(status == fmi2Discard, "a diverging flight ended with status %d at t = %g", (int)status, t);
    EXPECT(last_status == fmi2Discard, "no discard message was logged");
    EXPECT_MESSAGE_CONTAINS("stopped at");
    fmi2Status step_status = fmi2OK;
    EXPECT_STATUS(api.fmi2GetStatus(c, fmi2DoStepStatus, &step_status), fmi2OK);
    EXPECT(step_status == fmi2Discard, "fmi2GetStatus says %d after a discarded step", (int)step_status);
    fmi2Real last = -1;
    EXPECT_STATUS(api.fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &last), fmi2OK);
    EXPECT(last >= t && last <= t + 10.0, "last successful time %g not in the failed step [%g, %g]", last, t, t + 10);
    EXPECT_REJECTED(api.fmi2DoStep(c, last, 1.0, fmi2True));  /* no stepping after a discard */
    double v[N_PROBES];
    EXPECT_STATUS(api.fmi2GetReal(c, PROBES, N_PROBES, v), fmi2OK);
    EXPECT_STATUS(api.fmi2Terminate(c), fmi2OK);
    api.fmi2FreeInstance(c);
}

static void case_logging_categories(void) {
    fmi2Component c = initialized_cs("log");
    int before = log_count;
    /* every status but OK reaches the logger whatever the categories: here with logging off */
    EXPECT_STATUS(set(c, VR_ballast_mass, 5.0), fmi2Warning);
    EXPECT(log_count == before + 1 && last_status == fmi2Warning && strcmp(last_category, "logStatusWarning") == 0,
           "a warning with logging off did not reach the logger in logStatusWarning (%s)", last_category);
    EXPECT_STATUS(api.fmi2DoStep(c, 0, 1, fmi2True), fmi2OK);
    EXPECT(log_count == before + 1, "logAll messages were logged without being asked for");
    EXPECT_STATUS(api.fmi2SetDebugLogging(c, fmi2True, 1, (fmi2String[]){"logAll"}), fmi2OK);
    EXPECT_STATUS(api.fmi2DoStep(c, 1, 1, fmi2True), fmi2OK);
    EXPECT(log_count == before + 2 && strcmp(last_category, "logAll") == 0, "logAll did not log the step");
    EXPECT_STATUS(api.fmi2SetDebugLogging(c, fmi2False, 0, NULL), fmi2OK);
    EXPECT_STATUS(api.fmi2DoStep(c, 2, 1, fmi2True), fmi2OK);
    EXPECT(log_count == before + 2, "logging off still logged an OK step");
    EXPECT_REJECTED(api.fmi2SetDebugLogging(c, fmi2True, 1, (fmi2String[]){"logNoSuchThing"}));
    EXPECT_REJECTED(api.fmi2SetDebugLogging(c, fmi2True, 1, (fmi2String[]){NULL}));
    EXPECT_REJECTED(api.fmi2SetDebugLogging(c, fmi2True, 2, NULL));
    /* errors always get through */
    EXPECT_REJECTED(api.fmi2DoStep(c, 0, 1, fmi2True));
    EXPECT(strcmp(last_category, "logStatusError") == 0, "an error was logged in %s", last_category);
    /* a message with '%' in it is escaped, not interpreted */
    fmi2String odd = "%s%n%s";
    EXPECT_REJECTED(api.fmi2SetDebugLogging(c, fmi2True, 1, &odd));
    EXPECT_MESSAGE_CONTAINS("%s%n%s");
    api.fmi2FreeInstance(c);
}

/* A discard says why with logging off: a step that cannot finish within max_integrator_steps. */
static void case_discard_reason_is_logged_with_logging_off(void) {
    fmi2Component c = new_instance("discard", fmi2CoSimulation, &callbacks);
    api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
    api.fmi2EnterInitializationMode(c);
    set(c, VR_max_integrator_steps, 3);
    EXPECT_STATUS(api.fmi2ExitInitializationMode(c), fmi2OK);
    int before = log_count;
    EXPECT_STATUS(api.fmi2DoStep(c, 0, 10, fmi2True), fmi2Discard);
    EXPECT(log_count == before + 1 && last_status == fmi2Discard && strcmp(last_category, "logStatusDiscard") == 0,
           "the discard was not logged in logStatusDiscard with logging off (%s)", last_category);
    EXPECT_MESSAGE_CONTAINS("more steps than allowed");
    api.fmi2FreeInstance(c);
}

/* Finite but absurd states: the derivatives (ME, fmi2Error) or outputs (CS, fmi2Discard) that cannot
 * be evaluated are refused with a message naming the variable, never handed out as NaN. */
static void case_non_finite_values_are_refused(void) {
    fmi2Component c = new_instance("absurd", fmi2ModelExchange, &callbacks);
    api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
    api.fmi2EnterInitializationMode(c);
    api.fmi2ExitInitializationMode(c);
    api.fmi2EnterContinuousTimeMode(c);
    fmi2Real x[N_MODEL_STATES], dx[N_MODEL_STATES];
    for (int i = 0; i < N_MODEL_STATES; i++) x[i] = 1e300;
    EXPECT_STATUS(api.fmi2SetContinuousStates(c, x, N_MODEL_STATES), fmi2OK);  /* finite: accepted */
    EXPECT_REJECTED(api.fmi2GetDerivatives(c, dx, N_MODEL_STATES));
    EXPECT_MESSAGE_CONTAINS("outside the range");
    double v = 0;
    fmi2ValueReference vr = VR_speed;
    EXPECT_REJECTED(api.fmi2GetReal(c, &vr, 1, &v));
    EXPECT_MESSAGE_CONTAINS("speed");
    api.fmi2FreeInstance(c);
    c = new_instance("absurd_cs", fmi2CoSimulation, &callbacks);
    api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
    api.fmi2EnterInitializationMode(c);
    set(c, VR_m_h, 1e300);
    int before = log_count;
    EXPECT_STATUS(api.fmi2GetReal(c, &vr, 1, &v), fmi2Discard);
    EXPECT(log_count == before + 1 && last_status == fmi2Discard, "the discarded output was not logged");
    EXPECT_MESSAGE_CONTAINS("speed");
    api.fmi2FreeInstance(c);
}

/* tolerance has the bounds of fmi2SetupExperiment: [min, max] of modelDescription.xml. */
static void case_tolerance_bounds(void) {
    fmi2Component c = new_instance("tol", fmi2CoSimulation, &callbacks);
    EXPECT_REJECTED(api.fmi2SetupExperiment(c, fmi2True, 0.0, 0, fmi2False, 0));
    EXPECT_MESSAGE_CONTAINS("tolerance must be in");
    EXPECT_REJECTED(api.fmi2SetupExperiment(c, fmi2True, 0.5, 0, fmi2False, 0));
    EXPECT_REJECTED(api.fmi2SetupExperiment(c, fmi2True, 1e-14, 0, fmi2False, 0));
    EXPECT_STATUS(api.fmi2SetupExperiment(c, fmi2True, 1e-13, 0, fmi2False, 0), fmi2OK);
    api.fmi2EnterInitializationMode(c);
    EXPECT_REJECTED(set(c, VR_tolerance, 0.0));
    EXPECT_MESSAGE_CONTAINS("outside its range");
    EXPECT_REJECTED(set(c, VR_tolerance, 1e-14));
    EXPECT_STATUS(set(c, VR_tolerance, 1e-13), fmi2OK);
    EXPECT_STATUS(set(c, VR_tolerance, 0.1), fmi2OK);
    api.fmi2FreeInstance(c);
}

/* Evaluations of a 200 s flight with a master's tolerance (0: none) and the tolerance parameter. */
static double evaluations_with(double master, double parameter, int *warnings) {
    fmi2Component c = new_instance("policy", fmi2CoSimulation, &callbacks);
    api.fmi2SetupExperiment(c, master > 0, master, 0, fmi2False, 0);
    api.fmi2EnterInitializationMode(c);
    set(c, VR_tolerance, parameter);
    int before = log_count;
    EXPECT(api.fmi2ExitInitializationMode(c) == fmi2OK, "initialization failed");
    *warnings = log_count - before;
    fly(c, 0, 200, 1.0);
    double evaluations = get(c, VR_rhs_evaluations);
    api.fmi2FreeInstance(c);
    return evaluations;
}

/* A master's tolerance is taken only when tighter than the parameter; a looser one is ignored with
 * one warning that names both values. */
static void case_master_tolerance_never_loosens(void) {
    int warnings;
    double own = evaluations_with(0, 1e-6, &warnings);
    EXPECT(warnings == 0, "a flight without a master's tolerance logged %d messages", warnings);
    EXPECT(evaluations_with(0.1, 1e-6, &warnings) == own, "Maestro's 0.1 changed the flight");
    EXPECT(warnings == 1 && last_status == fmi2Warning, "a looser master tolerance logged %d messages", warnings);
    EXPECT_MESSAGE_CONTAINS("0.1");
    EXPECT_MESSAGE_CONTAINS("1e-06");
    EXPECT(evaluations_with(1e-4, 1e-6, &warnings) == own && warnings == 1, "OMSimulator's 1e-4 changed the flight");
    double tight = evaluations_with(1e-9, 1e-6, &warnings);
    EXPECT(warnings == 0, "a tighter master tolerance logged %d messages", warnings);
    EXPECT(tight == evaluations_with(0, 1e-9, &warnings) && tight > 1.5 * own,
           "a tighter master tolerance was not used (%g evaluations, %g at 1e-6)", tight, own);
    EXPECT(evaluations_with(1e-6, 1e-6, &warnings) == own && warnings == 0, "an equal master tolerance changed things");
}

/* fmi2FreeInstance clears the instance's magic number: a second free, or a call on the freed
 * instance, is refused instead of reaching libc (while the memory has not been reused). Reading
 * freed memory is what this guards, so the sanitizer and valgrind runs leave this case out. */
static void case_freed_instance_is_refused(void) {
    fmi2Component c = initialized_cs("freed");
    api.fmi2FreeInstance(c);
    api.fmi2FreeInstance(c);  /* must not abort in libc */
    EXPECT_STATUS(api.fmi2DoStep(c, 0, 1, fmi2True), fmi2Error);
    double v;
    fmi2ValueReference vr = VR_x;
    EXPECT_STATUS(api.fmi2GetReal(c, &vr, 1, &v), fmi2Error);
}

static void case_reset_returns_to_instantiated(void) {
    fmi2Component fresh = initialized_cs("fresh");
    fmi2Component c = initialized_cs("reset");
    fly(c, 0, 50, 2.0);
    EXPECT_STATUS(api.fmi2Reset(c), fmi2OK);
    double v;
    fmi2ValueReference vr = VR_x;
    EXPECT_REJECTED(api.fmi2GetReal(c, &vr, 1, &v));  /* instantiated again */
    EXPECT_STATUS(api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0), fmi2OK);
    EXPECT_STATUS(api.fmi2EnterInitializationMode(c), fmi2OK);
    EXPECT_STATUS(api.fmi2ExitInitializationMode(c), fmi2OK);
    fly(c, 0, 100, 1.0);
    fly(fresh, 0, 100, 1.0);
    double a[N_PROBES], b[N_PROBES];
    probe(c, a);
    probe(fresh, b);
    EXPECT(same_bits(a, b, N_PROBES), "a reset instance does not fly like a fresh one");
    api.fmi2FreeInstance(c);
    api.fmi2FreeInstance(fresh);
}

static void case_fmu_state_rollback_is_bit_exact(void) {
    fmi2Component c = initialized_cs("state");
    fly(c, 0, 100, 1.0);
    fmi2FMUstate saved = NULL;
    EXPECT_STATUS(api.fmi2GetFMUstate(c, &saved), fmi2OK);
    fly(c, 100, 100, 1.0);
    double first[N_PROBES], again[N_PROBES], restored[N_PROBES];
    probe(c, first);
    EXPECT_STATUS(api.fmi2SetFMUstate(c, saved), fmi2OK);
    fly(c, 100, 100, 1.0);
    probe(c, again);
    EXPECT(same_bits(first, again, N_PROBES), "the continuation after fmi2SetFMUstate differs");
    /* serialize, free, deserialize into another instance */
    size_t size = 0;
    EXPECT_STATUS(api.fmi2SerializedFMUstateSize(c, saved, &size), fmi2OK);
    fmi2Byte *bytes = (fmi2Byte *)malloc(size);
    EXPECT_STATUS(api.fmi2SerializeFMUstate(c, saved, bytes, size), fmi2OK);
    EXPECT_REJECTED(api.fmi2SerializeFMUstate(c, saved, bytes, size - 1));
    EXPECT_STATUS(api.fmi2FreeFMUstate(c, &saved), fmi2OK);
    EXPECT(saved == NULL, "fmi2FreeFMUstate did not clear the pointer");
    fmi2Component other = initialized_cs("other");
    fmi2FMUstate loaded = NULL;
    EXPECT_STATUS(api.fmi2DeSerializeFMUstate(other, bytes, size, &loaded), fmi2OK);
    EXPECT_STATUS(api.fmi2SetFMUstate(other, loaded), fmi2OK);
    fly(other, 100, 100, 1.0);
    probe(other, restored);
    EXPECT(same_bits(first, restored, N_PROBES), "a deserialized state does not continue identically");
    /* hostile states */
    EXPECT_REJECTED(api.fmi2DeSerializeFMUstate(other, bytes, size - 8, &loaded));
    bytes[0] ^= 0xFF;
    EXPECT_REJECTED(api.fmi2DeSerializeFMUstate(other, bytes, size, &loaded));
    bytes[0] ^= 0xFF;
    memset(bytes + size - 64, 0xFF, 64);  /* NaN patterns in the state */
    fmi2FMUstate corrupt = NULL;
    EXPECT_REJECTED(api.fmi2DeSerializeFMUstate(other, bytes, size, &corrupt));
    double garbage[64] = {0};
    EXPECT_REJECTED(api.fmi2SetFMUstate(other, (fmi2FMUstate)garbage));
    EXPECT_REJECTED(api.fmi2SetFMUstate(other, NULL));
    fmi2FMUstate foreign = (fmi2FMUstate)garbage;
    EXPECT_REJECTED(api.fmi2FreeFMUstate(other, &foreign));
    EXPECT_REJECTED(api.fmi2SetFMUstate(c, loaded));  /* a state of another instance */
    fmi2FMUstate none = NULL;
    EXPECT_STATUS(api.fmi2FreeFMUstate(other, &none), fmi2OK);
    /* rollback after a discarded step */
    free(bytes);
    EXPECT_STATUS(api.fmi2FreeFMUstate(other, &loaded), fmi2OK);
    api.fmi2FreeInstance(other);
    fmi2FMUstate leftover = NULL;
    api.fmi2GetFMUstate(c, &leftover);  /* freed with the instance */
    api.fmi2FreeInstance(c);
}

static void case_rollback_after_discard(void) {
    fmi2Component c = new_instance("rollback", fmi2CoSimulation, &callbacks);
    api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
    api.fmi2EnterInitializationMode(c);
    set(c, VR_max_integrator_steps, 50.0);
    api.fmi2ExitInitializationMode(c);
    fly(c, 0, 10, 1.0);
    fmi2FMUstate saved = NULL;
    api.fmi2GetFMUstate(c, &saved);
    api.fmi2SetDebugLogging(c, fmi2True, 1, (fmi2String[]){"logStatusDiscard"});
    /* An inflection is a transient that takes more than 50 integrator steps in 100 s: the step
     * fails on its budget, the master rolls back and takes shorter ones. */
    set(c, VR_ballast_mass, 0.56);
    fmi2Status status = api.fmi2DoStep(c, 10, 100.0, fmi2False);
    EXPECT(status == fmi2Discard, "an over-budget step returned %d", (int)status);
    EXPECT_MESSAGE_CONTAINS("more steps than allowed");
    EXPECT_STATUS(api.fmi2SetFMUstate(c, saved), fmi2OK);
    EXPECT_STATUS(api.fmi2DoStep(c, 10, 1.0, fmi2False), fmi2OK);
    api.fmi2FreeInstance(c);
}

static void case_input_derivatives(void) {
    /* The ballast ramps from 2.2 to 0.56 kg in 50 s. A reference with 0.05 s staircase steps, the
     * same ramp given as one value plus its rate every 10 s, and a plain 10 s staircase. */
    const double rate = (0.56 - 2.2) / 50.0;
    double ref[N_PROBES], ramp[N_PROBES], stairs[N_PROBES];
    fmi2Component c = initialized_cs("reference");
    for (int i = 0; i < 2000; i++) {
        double t = 0.05 * i;
        double mid = t + 0.025;  /* each staircase step takes the ramp's value at its middle */
        set(c, VR_ballast_mass, mid < 50.0 ? 2.2 + rate * mid : 0.56);
        api.fmi2DoStep(c, t, 0.05, fmi2True);
    }
    probe(c, ref);
    api.fmi2FreeInstance(c);
    c = initialized_cs("ramp");
    fmi2ValueReference vr = VR_ballast_mass;
    fmi2Integer order = 1;
    for (int i = 0; i < 10; i++) {
        double t = 10.0 * i;
        set(c, VR_ballast_mass, t < 50 ? 2.2 + rate * t : 0.56);
        double r = t < 50 ? rate : 0.0;
        EXPECT_STATUS(api.fmi2SetRealInputDerivatives(c, &vr, 1, &order, &r), fmi2OK);
        api.fmi2DoStep(c, t, 10.0, fmi2True);
    }
    probe(c, ramp);
    EXPECT_REJECTED(api.fmi2SetRealInputDerivatives(c, &vr, 1, (fmi2Integer[]){2}, (fmi2Real[]){0.0}));
    EXPECT_REJECTED(api.fmi2SetRealInputDerivatives(c, &vr, 1, (fmi2Integer[]){0}, (fmi2Real[]){0.0}));
    EXPECT_REJECTED(api.fmi2SetRealInputDerivatives(c, (fmi2ValueReference[]){VR_m_h}, 1, &order, (fmi2Real[]){1.0}));
    EXPECT_REJECTED(api.fmi2SetRealInputDerivatives(c, &vr, 1, &order, (fmi2Real[]){NAN}));
    EXPECT_REJECTED(api.fmi2SetRealInputDerivatives(c, &vr, 1, NULL, (fmi2Real[]){0.0}));
    api.fmi2FreeInstance(c);
    c = initialized_cs("stairs");
    for (int i = 0; i < 10; i++) {
        double t = 10.0 * i;
        set(c, VR_ballast_mass, t < 50 ? 2.2 + rate * t : 0.56);
        api.fmi2DoStep(c, t, 10.0, fmi2True);
    }
    probe(c, stairs);
    api.fmi2FreeInstance(c);
    double ramp_error = fabs(ramp[0] - ref[0]) + fabs(ramp[1] - ref[1]);
    double stairs_error = fabs(stairs[0] - ref[0]) + fabs(stairs[1] - ref[1]);
    EXPECT(ramp_error < 1e-3 && ramp_error < stairs_error / 20,
           "the interpolated input is off the reference by %g m (the staircase by %g m)", ramp_error, stairs_error);
}

#define N_THREADS 4
typedef struct {
    double result[N_PROBES];
    int ok;
} ThreadRun;

static void *thread_flight(void *arg) {
    ThreadRun *run = (ThreadRun *)arg;
    fmi2Component c = new_instance("thread", fmi2CoSimulation, &silent_callbacks);
    run->ok = c && api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) == fmi2OK &&
              api.fmi2EnterInitializationMode(c) == fmi2OK && api.fmi2ExitInitializationMode(c) == fmi2OK &&
              fly(c, 0, 400, 1.0) == fmi2OK;
    if (c) api.fmi2GetReal(c, PROBES, N_PROBES, run->result);
    api.fmi2FreeInstance(c);
    return NULL;
}

static void case_instances_in_threads_agree(void) {
    ThreadRun single, runs[N_THREADS];
    thread_flight(&single);
    pthread_t threads[N_THREADS];
    for (int i = 0; i < N_THREADS; i++) pthread_create(&threads[i], NULL, thread_flight, &runs[i]);
    for (int i = 0; i < N_THREADS; i++) pthread_join(threads[i], NULL);
    EXPECT(single.ok, "the single-thread flight failed");
    for (int i = 0; i < N_THREADS; i++) {
        EXPECT(runs[i].ok, "the flight in thread %d failed", i);
        EXPECT(same_bits(runs[i].result, single.result, N_PROBES), "thread %d flew differently", i);
    }
}

static void case_thousand_instantiate_free_cycles(void) {
    for (int i = 0; i < 1000; i++) {
        fmi2Component c = initialized_cs("cycle");
        EXPECT(c != NULL, "instantiation %d failed", i);
        if (!c) return;
        fmi2FMUstate s = NULL;
        api.fmi2GetFMUstate(c, &s);
        api.fmi2DoStep(c, 0, 1.0, fmi2True);
        if (i % 2) api.fmi2FreeFMUstate(c, &s);  /* the other half are freed with the instance */
        api.fmi2Terminate(c);
        api.fmi2FreeInstance(c);
    }
}

static void case_model_exchange(void) {
    fmi2Component c = new_instance("me", fmi2ModelExchange, &callbacks);
    EXPECT(c != NULL, "model exchange instantiation failed");
    if (!c) return;
    fmi2Real x[N_MODEL_STATES], dx[N_MODEL_STATES], nominal[N_MODEL_STATES];
    fmi2EventInfo info;
    EXPECT_REJECTED(api.fmi2DoStep(c, 0, 1, fmi2True));
    EXPECT_STATUS(api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0), fmi2OK);
    EXPECT_STATUS(api.fmi2EnterInitializationMode(c), fmi2OK);
    EXPECT_STATUS(api.fmi2ExitInitializationMode(c), fmi2OK);
    EXPECT_STATUS(api.fmi2NewDiscreteStates(c, &info), fmi2OK);
    EXPECT(!info.newDiscreteStatesNeeded && !info.terminateSimulation && !info.nextEventTimeDefined,
           "unexpected event info");
    EXPECT_REJECTED(api.fmi2NewDiscreteStates(c, NULL));
    EXPECT_REJECTED(api.fmi2SetContinuousStates(c, x, N_MODEL_STATES));  /* event mode */
    EXPECT_STATUS(api.fmi2EnterContinuousTimeMode(c), fmi2OK);
    EXPECT_STATUS(api.fmi2GetContinuousStates(c, x, N_MODEL_STATES), fmi2OK);
    EXPECT_REJECTED(api.fmi2GetContinuousStates(c, x, N_MODEL_STATES - 1));
    EXPECT_REJECTED(api.fmi2GetDerivatives(c, dx, N_MODEL_STATES + 1));
    EXPECT_REJECTED(api.fmi2GetDerivatives(c, NULL, N_MODEL_STATES));
    EXPECT_STATUS(api.fmi2GetNominalsOfContinuousStates(c, nominal, N_MODEL_STATES), fmi2OK);
    EXPECT_STATUS(api.fmi2GetEventIndicators(c, NULL, 0), fmi2OK);
    EXPECT_REJECTED(api.fmi2GetEventIndicators(c, dx, 1));
    EXPECT_REJECTED(api.fmi2SetTime(c, NAN));
    EXPECT_REJECTED(api.fmi2DoStep(c, 0, 1, fmi2True));
    EXPECT_REJECTED(api.fmi2SetRealInputDerivatives(c, (fmi2ValueReference[]){VR_ballast_mass}, 1,
                                                    (fmi2Integer[]){1}, (fmi2Real[]){0.0}));
    /* Classical RK4 by hand over 100 s against the co-simulation interface. */
    double t = 0, h = 0.01, k[4][N_MODEL_STATES], y0[N_MODEL_STATES], yt[N_MODEL_STATES];
    for (int step = 0; step < 10000; step++) {
        memcpy(y0, x, sizeof x);
        for (int stage = 0; stage < 4; stage++) {
            double a = stage == 0 ? 0 : stage == 3 ? 1 : 0.5;
            for (int i = 0; i < N_MODEL_STATES; i++) yt[i] = y0[i] + (stage ? a * h * k[stage - 1][i] : 0);
            api.fmi2SetTime(c, t + a * h);
            api.fmi2SetContinuousStates(c, yt, N_MODEL_STATES);
            api.fmi2GetDerivatives(c, k[stage], N_MODEL_STATES);
        }
        for (int i = 0; i < N_MODEL_STATES; i++)
            x[i] = y0[i] + h / 6 * (k[0][i] + 2 * k[1][i] + 2 * k[2][i] + k[3][i]);
        t += h;
        fmi2Boolean enter = fmi2True, stop = fmi2True;
        api.fmi2SetTime(c, t);
        api.fmi2SetContinuousStates(c, x, N_MODEL_STATES);
        EXPECT_STATUS(api.fmi2CompletedIntegratorStep(c, fmi2True, &enter, &stop), fmi2OK);
        if (enter || stop) break;
    }
    double me[N_PROBES], cs[N_PROBES];
    probe(c, me);
    fmi2Real bad[N_MODEL_STATES];
    memcpy(bad, x, sizeof x);
    bad[2] = NAN;
    EXPECT_REJECTED(api.fmi2SetContinuousStates(c, bad, N_MODEL_STATES));
    probe(c, cs);
    EXPECT(same_bits(me, cs, N_PROBES), "rejected states changed the instance");
    EXPECT_STATUS(api.fmi2EnterEventMode(c), fmi2OK);
    EXPECT_STATUS(api.fmi2Terminate(c), fmi2OK);
    api.fmi2FreeInstance(c);
    fmi2Component s = new_instance("cs", fmi2CoSimulation, &callbacks);
    api.fmi2SetupExperiment(s, fmi2True, 1e-10, 0, fmi2False, 0);  /* a reference for the hand-made RK4 */
    api.fmi2EnterInitializationMode(s);
    api.fmi2ExitInitializationMode(s);
    api.fmi2DoStep(s, 0, 100, fmi2True);
    probe(s, cs);
    api.fmi2FreeInstance(s);
    for (int i = 0; i < N_PROBES; i++)
        EXPECT(fabs(me[i] - cs[i]) < 1e-6, "probe %d: model exchange %.9g, co-simulation %.9g", i, me[i], cs[i]);
}

/* A master that sets its inputs at output points only, while its solver steps past them (fmpy's and
 * fmusim's CVODE): an input that jumped since the derivatives were last evaluated makes
 * fmi2CompletedIntegratorStep ask for event mode, and fmi2NewDiscreteStates report
 * valuesOfContinuousStatesChanged once, so that the master restarts its solver there. The states and
 * derivatives are the same whether a master follows it or not. */
static void case_input_events(void) {
    fmi2Component c = new_instance("events", fmi2ModelExchange, &callbacks);
    fmi2Component plain = new_instance("plain", fmi2ModelExchange, &callbacks); /* never enters event mode */
    EXPECT(c && plain, "model exchange instantiation failed");
    if (!c || !plain) return;
    fmi2Component both[2] = {c, plain};
    fmi2EventInfo info;
    for (int i = 0; i < 2; i++) {
        api.fmi2SetupExperiment(both[i], fmi2False, 0, 0, fmi2False, 0);
        api.fmi2EnterInitializationMode(both[i]);
        set(both[i], VR_ballast_mass, 2.0); /* the inputs of the initialization are the ones the solver starts on */
        api.fmi2ExitInitializationMode(both[i]);
    }
    EXPECT_STATUS(api.fmi2NewDiscreteStates(c, &info), fmi2OK);
    EXPECT(!info.valuesOfContinuousStatesChanged && !info.newDiscreteStatesNeeded, "an event without an input change");
    for (int i = 0; i < 2; i++) api.fmi2EnterContinuousTimeMode(both[i]);
    fmi2Real x[N_MODEL_STATES], after[N_MODEL_STATES], dx[N_MODEL_STATES], dx_plain[N_MODEL_STATES];
    api.fmi2GetContinuousStates(c, x, N_MODEL_STATES);
    fmi2Boolean enter = fmi2True, stop = fmi2True;
#define COMPLETED(expected, why)                                                                   \
    do {                                                                                           \
        enter = !(expected);                                                                       \
        EXPECT_STATUS(api.fmi2CompletedIntegratorStep(c, fmi2True, &enter, &stop), fmi2OK);       \
        EXPECT(enter == (expected) && !stop, "completedIntegratorStep: enterEventMode %d, %s", enter, why); \
    } while (0)
    COMPLETED(fmi2False, "nothing was set");
    api.fmi2SetTime(c, 5.0);
    COMPLETED(fmi2False, "time alone moved (the input is held)");
    api.fmi2GetDerivatives(c, dx, N_MODEL_STATES);
    set(c, VR_ballast_mass, 2.0);
    COMPLETED(fmi2False, "the same value was set again");
    set(c, VR_ballast_mass, nextafter(2.0, 3.0));
    COMPLETED(fmi2False, "a change of one ulp (a master's interpolation of a held value) is no jump");
    set(c, VR_ballast_mass, 1.0);
    COMPLETED(fmi2True, "the input jumped after the last derivatives");
    COMPLETED(fmi2True, "asking again changes nothing");
    api.fmi2GetDerivatives(c, dx, N_MODEL_STATES);
    COMPLETED(fmi2False, "the derivatives have seen the new input (a master that ignored the event)");
    set(c, VR_ballast_mass, 0.56);
    COMPLETED(fmi2True, "the input jumped again");
    EXPECT_STATUS(api.fmi2EnterEventMode(c), fmi2OK);
    EXPECT_STATUS(api.fmi2NewDiscreteStates(c, &info), fmi2OK);
    EXPECT(info.valuesOfContinuousStatesChanged && !info.newDiscreteStatesNeeded && !info.terminateSimulation &&
           !info.nominalsOfContinuousStatesChanged && !info.nextEventTimeDefined, "no restart asked for at the jump");
    EXPECT_STATUS(api.fmi2NewDiscreteStates(c, &info), fmi2OK);
    EXPECT(!info.valuesOfContinuousStatesChanged, "the restart was asked for twice");
    api.fmi2GetContinuousStates(c, after, N_MODEL_STATES);
    EXPECT(same_bits(x, after, N_MODEL_STATES), "the event changed the states");
    EXPECT_STATUS(api.fmi2EnterContinuousTimeMode(c), fmi2OK);
    COMPLETED(fmi2False, "the jump was handled in event mode");
    /* the same calls without event mode give the same derivatives, bit for bit */
    api.fmi2SetTime(plain, 5.0);
    set(plain, VR_ballast_mass, 0.56);
    api.fmi2GetDerivatives(c, dx, N_MODEL_STATES);
    api.fmi2GetDerivatives(plain, dx_plain, N_MODEL_STATES);
    EXPECT(same_bits(dx, dx_plain, N_MODEL_STATES), "the events changed the derivatives");
#undef COMPLETED
    api.fmi2FreeInstance(c);
    api.fmi2FreeInstance(plain);
}

/* ------------------------------------------------------------------ random call sequences */

static uint64_t rng = 0x9E3779B97F4A7C15ull;

static uint64_t next_random(void) {  /* xorshift64* */
    rng ^= rng >> 12;
    rng ^= rng << 25;
    rng ^= rng >> 27;
    return rng * 2685821657736338717ull;
}

static double hostile_double(void) {
    static const double special[] = {0.0, -0.0, 1.0, -1.0, 1e-320, 1e308, -1e308, 2.2, 0.56, 1e12, -5.0};
    switch (next_random() % 6) {
        case 0: return NAN;
        case 1: return (next_random() & 1) ? INFINITY : -INFINITY;
        case 2: return special[next_random() % (sizeof special / sizeof special[0])];
        default: return ((double)(next_random() % 2000000) - 1000000.0) / 1000.0;
    }
}

static fmi2ValueReference hostile_vr(void) {
    switch (next_random() % 4) {
        case 0: return (fmi2ValueReference)(next_random() % (N_VARIABLES + 5));
        case 1: return 0xFFFFFFFFu;
        default: return (fmi2ValueReference)(next_random() % N_VARIABLES);
    }
}

static int valid_status(fmi2Status s) { return s == fmi2OK || s == fmi2Warning || s == fmi2Discard || s == fmi2Error; }

static void random_session(int calls, int *counts) {
    fmi2Type type = (next_random() & 1) ? fmi2CoSimulation : fmi2ModelExchange;
    fmi2Component c = new_instance("random", type, &silent_callbacks);
    if (!c) {
        failures++;
        return;
    }
    fmi2FMUstate states[4] = {NULL, NULL, NULL, NULL};
    double t = 0;
    for (int i = 0; i < calls; i++) {
        fmi2ValueReference vr[3] = {hostile_vr(), hostile_vr(), hostile_vr()};
        double values[3] = {hostile_double(), hostile_double(), hostile_double()};
        double x[N_MODEL_STATES];
        for (int k = 0; k < N_MODEL_STATES; k++) x[k] = (next_random() % 4) ? 1.0 : hostile_double();
        size_t n = (size_t)(next_random() % 4);
        fmi2Status s = fmi2OK;
        fmi2Boolean b1, b2;
        fmi2EventInfo info;
        fmi2Status st;
        fmi2Real r;
        size_t size;
        int which = (int)(next_random() % 24);
        switch (which) {
            case 0: s = api.fmi2SetupExperiment(c, next_random() & 1, hostile_double(), hostile_double(), next_random() & 1, hostile_double()); break;
            case 1: s = api.fmi2EnterInitializationMode(c); break;
            case 2: s = api.fmi2ExitInitializationMode(c); break;
            case 3: s = api.fmi2SetReal(c, vr, n, values); break;
            case 4: s = api.fmi2GetReal(c, vr, n, values); break;
            case 5: s = api.fmi2DoStep(c, (next_random() % 3) ? t : hostile_double(), (next_random() % 3) ? 1.0 : hostile_double(), fmi2True);
                    if (s == fmi2OK) api.fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &t);
                    break;
            case 6: s = api.fmi2Terminate(c); break;
            case 7: s = (next_random() % 8) ? api.fmi2DoStep(c, t, 0.5, fmi2True) : api.fmi2Reset(c);
                    if (s == fmi2OK) api.fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &t);
                    break;
            case 8: { int k = (int)(next_random() % 4); s = api.fmi2GetFMUstate(c, &states[k]); break; }
            case 9: { int k = (int)(next_random() % 4); s = api.fmi2SetFMUstate(c, states[k]);
                      if (s == fmi2OK) api.fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &t);
                      break; }
            case 10: { int k = (int)(next_random() % 4); s = api.fmi2FreeFMUstate(c, &states[k]); break; }
            case 11: { int k = (int)(next_random() % 4);
                       s = api.fmi2SerializedFMUstateSize(c, states[k], &size);
                       if (s == fmi2OK) {
                           fmi2Byte *bytes = (fmi2Byte *)malloc(size);
                           s = api.fmi2SerializeFMUstate(c, states[k], bytes, size);
                           if (s == fmi2OK && (next_random() & 1)) bytes[next_random() % size] ^= (fmi2Byte)(1u << (next_random() % 8));
                           fmi2FMUstate copy = NULL;
                           fmi2Status d = api.fmi2DeSerializeFMUstate(c, bytes, size, &copy);
                           EXPECT(valid_status(d), "deserialize returned %d", (int)d);
                           if (d == fmi2OK && (next_random() & 1)) {
                               /* a state that passed the checks, flipped bit and all, must fly or be
                                  refused, never crash (the integrator's indices are checked too) */
                               fmi2Status r = api.fmi2SetFMUstate(c, copy);
                               EXPECT(valid_status(r), "set of a deserialized state returned %d", (int)r);
                               if (r == fmi2OK) {
                                   api.fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &t);
                                   r = api.fmi2DoStep(c, t, 0.5, fmi2True);
                                   EXPECT(valid_status(r), "doStep after a deserialized state returned %d", (int)r);
                               }
                           }
                           if (d == fmi2OK) api.fmi2FreeFMUstate(c, &copy);
                           free(bytes);
                       }
                       break; }
            case 12: s = api.fmi2SetRealInputDerivatives(c, vr, n, (fmi2Integer[]){1, 1, 2}, values); break;
            case 13: s = api.fmi2SetDebugLogging(c, next_random() & 1, n > 1 ? 1 : 0, (fmi2String[]){"logAll"}); break;
            case 14: s = api.fmi2EnterEventMode(c); break;
            case 15: s = api.fmi2NewDiscreteStates(c, &info); break;
            case 16: s = api.fmi2EnterContinuousTimeMode(c); break;
            case 17: s = api.fmi2SetTime(c, hostile_double()); break;
            case 18: s = api.fmi2SetContinuousStates(c, x, (next_random() % 4) ? N_MODEL_STATES : n); break;
            case 19: s = api.fmi2GetDerivatives(c, x, (next_random() % 4) ? N_MODEL_STATES : n); break;
            case 20: s = api.fmi2CompletedIntegratorStep(c, fmi2True, &b1, &b2); break;
            case 21: s = api.fmi2GetStatus(c, (fmi2StatusKind)(next_random() % 5), &st); break;
            case 22: s = api.fmi2GetRealStatus(c, (fmi2StatusKind)(next_random() % 5), &r); break;
            case 23: s = api.fmi2GetContinuousStates(c, x, (next_random() % 4) ? N_MODEL_STATES : n); break;
        }
        EXPECT(valid_status(s), "call %d (kind %d) returned status %d", i, which, (int)s);
        counts[s >= 0 && s <= 3 ? s : 4]++;
    }
    api.fmi2FreeInstance(c);  /* frees whatever states are left */
}

static int random_calls = 200000;

static void case_random_call_sequences(void) {
    int counts[5] = {0, 0, 0, 0, 0}, sessions = 0, done = 0;
    while (done < random_calls) {  /* sequences of 10 to 400 calls, each on a fresh instance */
        int length = 10 + (int)(next_random() % 391);
        random_session(length, counts);
        done += length;
        sessions++;
    }
    printf("    %d random calls in %d sequences: %d OK, %d warning, %d discard, %d error, %d other\n", done,
           sessions, counts[0], counts[1], counts[2], counts[3], counts[4]);
    EXPECT(counts[0] > random_calls / 20 && counts[3] > random_calls / 20,
           "the random calls did not reach both accepted and rejected paths");
}

/* ------------------------------------------------------------------ main */

static const Case CASES[] = {
    {"null_instance", case_null_instance},
    {"instantiate_rejects_bad_arguments", case_instantiate_rejects_bad_arguments},
    {"illegal_call_sequences", case_illegal_call_sequences},
    {"value_references_and_arrays", case_value_references_and_arrays},
    {"bad_values", case_bad_values},
    {"bad_communication_steps", case_bad_communication_steps},
    {"divergence_ends_with_discard", case_divergence_ends_with_discard},
    {"logging_categories", case_logging_categories},
    {"discard_reason_is_logged_with_logging_off", case_discard_reason_is_logged_with_logging_off},
    {"non_finite_values_are_refused", case_non_finite_values_are_refused},
    {"tolerance_bounds", case_tolerance_bounds},
    {"master_tolerance_never_loosens", case_master_tolerance_never_loosens},
    {"reset_returns_to_instantiated", case_reset_returns_to_instantiated},
    {"fmu_state_rollback_is_bit_exact", case_fmu_state_rollback_is_bit_exact},
    {"rollback_after_discard", case_rollback_after_discard},
    {"input_derivatives", case_input_derivatives},
    {"instances_in_threads_agree", case_instances_in_threads_agree},
    {"thousand_instantiate_free_cycles", case_thousand_instantiate_free_cycles},
    {"model_exchange", case_model_exchange},
    {"input_events", case_input_events},
    {"random_call_sequences", case_random_call_sequences},
    {"freed_instance_is_refused", case_freed_instance_is_refused},
};
#define N_CASES (sizeof CASES / sizeof CASES[0])

int main(int argc, char **argv) {
    if (argc < 2) {
        printf("usage: fmi_conformance Glider.so [case ...]\n");
        return 2;
    }
    if (getenv("RANDOM_CALLS")) random_calls = atoi(getenv("RANDOM_CALLS"));
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        printf("dlopen failed: %s\n", dlerror());
        return 2;
    }
#define LOAD(name)                                                   \
    api.name = (name##TYPE *)dlsym(lib, #name);                      \
    if (!api.name) {                                                 \
        printf("missing symbol %s\n", #name);                        \
        return 2;                                                    \
    }
    API_FUNCTIONS(LOAD)
#undef LOAD
    int status = run_cases(CASES, N_CASES, argc, argv, 2);
    dlclose(lib);
    return status;
}
