/*
 * Conformance and robustness driver for the FMI 3.0 glider, in C, without Python: the FMI 3.0 state
 * machine (instantiated, configuration mode, initialization mode, step mode, event and
 * continuous-time mode, terminated), FMI 3.0's own misuse (nValues, instantiationToken, calls in the
 * wrong mode), and the FMI 2.0 binary of the same model beside it: the same misuse refused with the
 * same message after the function's name, and the same flights bit for bit. Run under
 * AddressSanitizer + UBSan, under valgrind and under Wine by the tests (test_fmi3.py, test_windows.py).
 *
 * usage: fmi3_conformance Glider3.so Glider2.so [case ...]     (no case: all; "list": names)
 */
#include "portable_dl.h"
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "fmi3Functions.h"
#include "model_variables.h"

#define EXPECTED_ERROR fmi3Error
#define ERROR_NAME "an error"
#include "expect.h"

#define API3(X)                                                                                                  \
    X(fmi3GetVersion) X(fmi3SetDebugLogging) X(fmi3InstantiateModelExchange) X(fmi3InstantiateCoSimulation)       \
    X(fmi3InstantiateScheduledExecution) X(fmi3FreeInstance) X(fmi3EnterInitializationMode)                       \
    X(fmi3ExitInitializationMode) X(fmi3EnterEventMode) X(fmi3Terminate) X(fmi3Reset) X(fmi3GetFloat64)           \
    X(fmi3SetFloat64) X(fmi3GetInt32) X(fmi3SetBoolean) X(fmi3GetBinary) X(fmi3GetClock) X(fmi3GetFMUState)       \
    X(fmi3SetFMUState) X(fmi3FreeFMUState) X(fmi3SerializedFMUStateSize) X(fmi3SerializeFMUState)                 \
    X(fmi3DeserializeFMUState) X(fmi3GetDirectionalDerivative) X(fmi3EnterConfigurationMode)                       \
    X(fmi3ExitConfigurationMode) X(fmi3UpdateDiscreteStates) X(fmi3EnterContinuousTimeMode)                        \
    X(fmi3CompletedIntegratorStep) X(fmi3SetTime) X(fmi3SetContinuousStates) X(fmi3GetContinuousStateDerivatives) \
    X(fmi3GetEventIndicators) X(fmi3GetContinuousStates) X(fmi3GetNominalsOfContinuousStates)                     \
    X(fmi3GetNumberOfContinuousStates) X(fmi3EnterStepMode) X(fmi3GetOutputDerivatives) X(fmi3DoStep)

#define API2(X)                                                                                              \
    X(fmi2Instantiate) X(fmi2FreeInstance) X(fmi2SetupExperiment) X(fmi2EnterInitializationMode)              \
    X(fmi2ExitInitializationMode) X(fmi2GetReal) X(fmi2SetReal) X(fmi2DoStep) X(fmi2SetRealInputDerivatives) \
    X(fmi2EnterContinuousTimeMode) X(fmi2SetTime) X(fmi2SetContinuousStates) X(fmi2GetDerivatives)

static struct {
#define FIELD(name) name##TYPE *name;
    API3(FIELD) API2(FIELD)
#undef FIELD
} api;

/* ------------------------------------------------------------------ logging and expectations */


static void logger3(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    (void)env;
    snprintf(last_message, sizeof last_message, "%s", message ? message : "");
    snprintf(last_category, sizeof last_category, "%s", category ? category : "");
    last_status = (int)status;
    log_count++;
}

static void logger2(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                    fmi2String message, ...) {
    (void)env, (void)name;
    va_list args;
    va_start(args, message);
    vsnprintf(last_message, sizeof last_message, message, args);
    va_end(args);
    snprintf(last_category, sizeof last_category, "%s", category ? category : "");
    last_status = (int)status;
    log_count++;
}

static const fmi2CallbackFunctions callbacks2 = {logger2, NULL, NULL, NULL, NULL};


/* ------------------------------------------------------------------ helpers */

static fmi3Instance new_cs(const char *name) {
    return api.fmi3InstantiateCoSimulation(name, MODEL_GUID, NULL, fmi3False, fmi3False, fmi3False, fmi3False, NULL,
                                           0, NULL, logger3, NULL);
}

static fmi3Instance new_me(const char *name) {
    return api.fmi3InstantiateModelExchange(name, MODEL_GUID, NULL, fmi3False, fmi3False, NULL, logger3);
}

static fmi3Instance initialized_cs(const char *name) {
    fmi3Instance c = new_cs(name);
    if (!c) return NULL;
    if (api.fmi3EnterInitializationMode(c, fmi3False, 0, 0, fmi3False, 0) != fmi3OK ||
        api.fmi3ExitInitializationMode(c) != fmi3OK) {
        api.fmi3FreeInstance(c);
        return NULL;
    }
    return c;
}

static fmi2Component initialized_cs2(const char *name) {
    fmi2Component c = api.fmi2Instantiate(name, fmi2CoSimulation, MODEL_GUID, "", &callbacks2, fmi2False, fmi2False);
    if (!c) return NULL;
    api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
    api.fmi2EnterInitializationMode(c);
    api.fmi2ExitInitializationMode(c);
    return c;
}

static double get(fmi3Instance c, fmi3ValueReference vr) {
    double v = NAN;
    api.fmi3GetFloat64(c, &vr, 1, &v, 1);
    return v;
}

static fmi3Status set(fmi3Instance c, fmi3ValueReference vr, double value) {
    return api.fmi3SetFloat64(c, &vr, 1, &value, 1);
}

static fmi3Status step(fmi3Instance c, double t, double h) {
    fmi3Boolean event, terminate, early;
    fmi3Float64 last;
    return api.fmi3DoStep(c, t, h, fmi3True, &event, &terminate, &early, &last);
}

#define N_PROBES 6
static const fmi3ValueReference PROBES[N_PROBES] = {VR_x, VR_z, VR_theta, VR_U, VR_W, VR_tank_mass};

static int same_bits(const double *a, const double *b, int n) { return memcmp(a, b, sizeof(double) * (size_t)n) == 0; }

/* The message after "<function>: ". */
static const char *reason(const char *message) {
    const char *colon = strstr(message, ": ");
    return colon ? colon + 2 : message;
}

/* ------------------------------------------------------------------ cases */

static void case_null_instance(void) {
    fmi3Float64 r = 0;
    fmi3ValueReference vr = VR_x;
    fmi3FMUState s = NULL;
    EXPECT_STATUS(api.fmi3SetDebugLogging(NULL, fmi3True, 0, NULL), fmi3Error);
    EXPECT_STATUS(api.fmi3EnterInitializationMode(NULL, fmi3False, 0, 0, fmi3False, 0), fmi3Error);
    EXPECT_STATUS(api.fmi3ExitInitializationMode(NULL), fmi3Error);
    EXPECT_STATUS(api.fmi3EnterConfigurationMode(NULL), fmi3Error);
    EXPECT_STATUS(api.fmi3Terminate(NULL), fmi3Error);
    EXPECT_STATUS(api.fmi3Reset(NULL), fmi3Error);
    EXPECT_STATUS(api.fmi3GetFloat64(NULL, &vr, 1, &r, 1), fmi3Error);
    EXPECT_STATUS(api.fmi3SetFloat64(NULL, &vr, 1, &r, 1), fmi3Error);
    EXPECT_STATUS(step(NULL, 0, 1), fmi3Error);
    EXPECT_STATUS(api.fmi3GetFMUState(NULL, &s), fmi3Error);
    EXPECT_STATUS(api.fmi3GetContinuousStateDerivatives(NULL, &r, 1), fmi3Error);
    api.fmi3FreeInstance(NULL); /* must not crash */
    EXPECT(strcmp(api.fmi3GetVersion(), "3.0") == 0, "fmi3GetVersion is %s", api.fmi3GetVersion());
}

static void case_instantiate_rejects_bad_arguments(void) {
    int before = log_count;
    EXPECT(api.fmi3InstantiateCoSimulation("g", "{wrong}", NULL, 0, 0, 0, 0, NULL, 0, NULL, logger3, NULL) == NULL,
           "a wrong instantiationToken was accepted");
    EXPECT(log_count > before, "no message for a wrong instantiationToken");
    EXPECT_MESSAGE_CONTAINS("instantiationToken does not match");
    EXPECT(api.fmi3InstantiateModelExchange("g", "{wrong}", NULL, 0, 0, NULL, logger3) == NULL,
           "a wrong instantiationToken was accepted for model exchange");
    EXPECT(api.fmi3InstantiateCoSimulation("g", NULL, NULL, 0, 0, 0, 0, NULL, 0, NULL, logger3, NULL) == NULL,
           "a NULL instantiationToken was accepted");
    EXPECT(api.fmi3InstantiateCoSimulation("", MODEL_GUID, NULL, 0, 0, 0, 0, NULL, 0, NULL, logger3, NULL) == NULL,
           "an empty instance name was accepted");
    EXPECT(api.fmi3InstantiateCoSimulation(NULL, MODEL_GUID, NULL, 0, 0, 0, 0, NULL, 0, NULL, logger3, NULL) == NULL,
           "a NULL instance name was accepted");
    EXPECT(api.fmi3InstantiateCoSimulation("g", MODEL_GUID, NULL, 0, 0, fmi3True, 0, NULL, 0, NULL, logger3, NULL) ==
               NULL, "eventModeUsed was accepted by an FMU without event mode");
    EXPECT_MESSAGE_CONTAINS("hasEventMode");
    fmi3ValueReference vr = VR_x;
    EXPECT(api.fmi3InstantiateCoSimulation("g", MODEL_GUID, NULL, 0, 0, 0, 0, &vr, 1, NULL, logger3, NULL) == NULL,
           "intermediate variables were accepted");
    EXPECT(api.fmi3InstantiateScheduledExecution("g", MODEL_GUID, NULL, 0, 0, NULL, logger3, NULL, NULL, NULL) ==
               NULL, "scheduled execution was accepted");
    EXPECT(log_count >= before + 8, "not every rejected instantiation was logged");
    fmi3Instance c = api.fmi3InstantiateCoSimulation("g", MODEL_GUID, NULL, 0, 0, 0, 0, NULL, 0, NULL, NULL, NULL);
    EXPECT(c != NULL, "no logger and no resource path should still instantiate");
    if (c) {
        fmi3ValueReference bad = 999999;
        double v;
        EXPECT_STATUS(api.fmi3EnterInitializationMode(c, fmi3False, 0, 0, fmi3False, 0), fmi3OK);
        EXPECT_STATUS(api.fmi3GetFloat64(c, &bad, 1, &v, 1), fmi3Error); /* no logger: still no crash */
        api.fmi3FreeInstance(c);
    }
}

static void case_state_machine(void) {
    fmi3Instance c = new_cs("modes");
    double v;
    fmi3ValueReference vr = VR_x;
    /* instantiated */
    EXPECT_REJECTED(step(c, 0, 1));
    EXPECT_MESSAGE_CONTAINS("illegal call sequence");
    EXPECT_MESSAGE_CONTAINS("instantiated");
    EXPECT_REJECTED(api.fmi3GetFloat64(c, &vr, 1, &v, 1));
    EXPECT_REJECTED(api.fmi3ExitInitializationMode(c));
    EXPECT_REJECTED(api.fmi3ExitConfigurationMode(c));
    EXPECT_REJECTED(api.fmi3Terminate(c));
    /* configuration mode: entered and left; nothing is settable, nothing else is allowed */
    EXPECT_STATUS(api.fmi3EnterConfigurationMode(c), fmi3OK);
    EXPECT_REJECTED(api.fmi3EnterConfigurationMode(c));
    EXPECT_REJECTED(set(c, VR_m_h, 30.0));
    EXPECT_MESSAGE_CONTAINS("configuration mode");
    EXPECT_REJECTED(set(c, VR_ballast_mass, 1.0));
    EXPECT_REJECTED(api.fmi3EnterInitializationMode(c, fmi3False, 0, 0, fmi3False, 0));
    EXPECT_MESSAGE_CONTAINS("configuration mode");
    EXPECT_REJECTED(api.fmi3GetFloat64(c, &vr, 1, &v, 1));
    EXPECT_REJECTED(step(c, 0, 1));
    EXPECT_STATUS(api.fmi3ExitConfigurationMode(c), fmi3OK);
    /* initialization mode */
    EXPECT_STATUS(set(c, VR_m_h, 26.9), fmi3OK);
    EXPECT_STATUS(api.fmi3EnterInitializationMode(c, fmi3False, 0, 0, fmi3False, 0), fmi3OK);
    EXPECT_REJECTED(api.fmi3EnterInitializationMode(c, fmi3False, 0, 0, fmi3False, 0));
    EXPECT_REJECTED(api.fmi3EnterConfigurationMode(c));
    EXPECT_REJECTED(step(c, 0, 1));
    EXPECT_MESSAGE_CONTAINS("initialization mode");
    EXPECT_STATUS(api.fmi3GetFloat64(c, &vr, 1, &v, 1), fmi3OK);
    EXPECT_STATUS(api.fmi3ExitInitializationMode(c), fmi3OK);
    /* step mode */
    EXPECT_REJECTED(api.fmi3ExitInitializationMode(c));
    EXPECT_REJECTED(api.fmi3EnterConfigurationMode(c));
    EXPECT_MESSAGE_CONTAINS("step mode");
    EXPECT_REJECTED(set(c, VR_m_h, 30.0));
    EXPECT_MESSAGE_CONTAINS("fixed parameter");
    EXPECT_REJECTED(api.fmi3EnterEventMode(c)); /* no event mode in co-simulation */
    EXPECT_REJECTED(api.fmi3EnterStepMode(c));
    fmi3Float64 x[N_MODEL_STATES];
    fmi3Boolean b[6];
    fmi3Float64 next;
    EXPECT_REJECTED(api.fmi3UpdateDiscreteStates(c, &b[0], &b[1], &b[2], &b[3], &b[4], &next));
    EXPECT_REJECTED(api.fmi3EnterContinuousTimeMode(c));
    EXPECT_REJECTED(api.fmi3GetContinuousStateDerivatives(c, x, N_MODEL_STATES));
    EXPECT_REJECTED(api.fmi3SetTime(c, 1.0));
    EXPECT_REJECTED(api.fmi3GetOutputDerivatives(c, &vr, 1, (fmi3Int32[]){1}, &v, 1));
    EXPECT_MESSAGE_CONTAINS("maxOutputDerivativeOrder");
    EXPECT_REJECTED(api.fmi3GetDirectionalDerivative(c, &vr, 1, &vr, 1, &v, 1, &v, 1));
    EXPECT_REJECTED(api.fmi3GetClock(c, &vr, 1, b));
    /* the instance is unharmed */
    EXPECT_STATUS(step(c, 0, 1), fmi3OK);
    EXPECT(get(c, 1000) == 1.0, "time is %g after a 1 s step", get(c, 1000));
    EXPECT_STATUS(api.fmi3Terminate(c), fmi3OK);
    EXPECT_REJECTED(step(c, 1, 1));
    EXPECT_MESSAGE_CONTAINS("terminated");
    EXPECT_REJECTED(api.fmi3Terminate(c));
    EXPECT_STATUS(api.fmi3GetFloat64(c, &vr, 1, &v, 1), fmi3OK); /* values stay readable after terminate */
    EXPECT_STATUS(api.fmi3Reset(c), fmi3OK);                     /* and a reset starts again */
    EXPECT_STATUS(api.fmi3EnterConfigurationMode(c), fmi3OK);
    api.fmi3FreeInstance(c);
}

static void case_array_sizes_and_value_references(void) {
    fmi3Instance c = initialized_cs("arrays");
    fmi3ValueReference two[2] = {VR_x, VR_z};
    double out[2] = {-7.0, -7.0};
    EXPECT_REJECTED(api.fmi3GetFloat64(c, two, 2, out, 1));
    EXPECT_MESSAGE_CONTAINS("nValues = 1 does not match nValueReferences = 2");
    EXPECT_REJECTED(api.fmi3GetFloat64(c, two, 2, out, 3));
    EXPECT(out[0] == -7.0 && out[1] == -7.0, "a rejected fmi3GetFloat64 wrote into its output array");
    EXPECT_REJECTED(api.fmi3SetFloat64(c, (fmi3ValueReference[]){VR_ballast_mass}, 1, (double[]){1.0, 1.0}, 2));
    EXPECT(get(c, VR_ballast_mass) == 2.2, "a rejected set changed ballast_mass");
    EXPECT_REJECTED(api.fmi3GetInt32(c, two, 2, (fmi3Int32[2]){0, 0}, 1));
    EXPECT_REJECTED(api.fmi3GetInt32(c, two, 1, (fmi3Int32[1]){0}, 1));
    EXPECT_MESSAGE_CONTAINS("only Float64 variables");
    EXPECT_STATUS(api.fmi3GetInt32(c, NULL, 0, NULL, 0), fmi3OK);
    EXPECT_REJECTED(api.fmi3SetBoolean(c, two, 1, (fmi3Boolean[]){1}, 1));
    EXPECT_REJECTED(api.fmi3GetBinary(c, two, 1, NULL, (fmi3Binary[1]){NULL}, 1));
    fmi3ValueReference bad[2] = {VR_x, 999};
    EXPECT_REJECTED(api.fmi3GetFloat64(c, bad, 2, out, 2));
    EXPECT_MESSAGE_CONTAINS("unknown value reference 999");
    EXPECT_REJECTED(api.fmi3GetFloat64(c, NULL, 1, out, 1));
    EXPECT_REJECTED(api.fmi3GetFloat64(c, two, 1, NULL, 1));
    EXPECT_STATUS(api.fmi3GetFloat64(c, NULL, 0, NULL, 0), fmi3OK);
    EXPECT_REJECTED(set(c, 1000, 5.0)); /* time */
    EXPECT_MESSAGE_CONTAINS("independent variable");
    /* a mixed call with one bad entry changes nothing, rate inputs included */
    fmi3ValueReference mixed[3] = {VR_ballast_mass, 2000 + VR_ballast_mass, VR_x};
    EXPECT_REJECTED(api.fmi3SetFloat64(c, mixed, 3, (double[]){1.0, -0.01, 5.0}, 3));
    EXPECT(get(c, VR_ballast_mass) == 2.2 && get(c, 2000 + VR_ballast_mass) == 0.0,
           "a rejected set changed the ballast command or its rate");
    EXPECT_REJECTED(api.fmi3SetFloat64(c, mixed, 2, (double[]){1.0, NAN}, 2));
    EXPECT_MESSAGE_CONTAINS("ballast_mass_rate must be a finite number");
    EXPECT(get(c, VR_ballast_mass) == 2.2, "a rejected rate changed ballast_mass");
    EXPECT_STATUS(api.fmi3SetFloat64(c, mixed, 2, (double[]){1.0, -0.01}, 2), fmi3OK);
    EXPECT(get(c, VR_ballast_mass) == 1.0 && get(c, 2000 + VR_ballast_mass) == -0.01, "the ramp was not taken");
    EXPECT_STATUS(step(c, 0, 1), fmi3OK);
    api.fmi3FreeInstance(c);
}

/* Misuse refused by both FMUs with the same reason after the function's name. */
typedef struct {
    const char *what;
    fmi2ValueReference vr;
    double value;
    int initialized;
} BadSet;

static void case_same_refusals_as_fmi2(void) {
    static const BadSet BAD[] = {
        {"NaN parameter", VR_K_D0, NAN, 0},       {"infinite parameter", VR_K_D0, INFINITY, 0},
        {"below min", VR_m_h, -1.0, 0},           {"above max", VR_tolerance, 0.5, 0},
        {"NaN command", VR_ballast_mass, NAN, 0}, {"output", VR_x, 1.0, 1},
        {"fixed parameter", VR_m_h, 30.0, 1},     {"command clamped", VR_ballast_mass, 99.0, 1},
        {"negative command", VR_ballast_mass, -0.5, 1},
        {"non-positive density", VR_density_offset, -2000.0, 0},
    };
    char message2[1024];
    for (size_t i = 0; i < sizeof BAD / sizeof BAD[0]; i++) {
        const BadSet *b = &BAD[i];
        fmi2Component c2 = api.fmi2Instantiate("two", fmi2CoSimulation, MODEL_GUID, "", &callbacks2, 0, 0);
        fmi3Instance c3 = new_cs("three");
        api.fmi2SetupExperiment(c2, fmi2False, 0, 0, fmi2False, 0);
        api.fmi2EnterInitializationMode(c2);
        api.fmi3EnterInitializationMode(c3, fmi3False, 0, 0, fmi3False, 0);
        if (b->initialized) {
            api.fmi2ExitInitializationMode(c2);
            api.fmi3ExitInitializationMode(c3);
        }
        int s2 = (int)api.fmi2SetReal(c2, &b->vr, 1, &b->value);
        snprintf(message2, sizeof message2, "%s", last_message);
        int s3 = (int)set(c3, b->vr, b->value);
        EXPECT(s2 == s3 && s2 != fmi2OK, "%s: FMI 2.0 returned %d, FMI 3.0 %d", b->what, s2, s3);
        EXPECT(strncmp(message2, "fmi2SetReal: ", 13) == 0 && strncmp(last_message, "fmi3SetFloat64: ", 16) == 0 &&
                   strcmp(reason(message2), reason(last_message)) == 0,
               "%s: \"%s\" and \"%s\" differ", b->what, message2, last_message);
        api.fmi2FreeInstance(c2);
        api.fmi3FreeInstance(c3);
    }
    /* parameters that fail together, at the end of initialization */
    fmi2Component c2 = api.fmi2Instantiate("two", fmi2CoSimulation, MODEL_GUID, "", &callbacks2, 0, 0);
    fmi3Instance c3 = new_cs("three");
    api.fmi2SetupExperiment(c2, fmi2False, 0, 0, fmi2False, 0);
    api.fmi2EnterInitializationMode(c2);
    api.fmi3EnterInitializationMode(c3, fmi3False, 0, 0, fmi3False, 0);
    fmi2ValueReference v = VR_v;
    double zero = 0.0;
    api.fmi2SetReal(c2, &v, 1, &zero);
    set(c3, VR_v, 0.0);
    EXPECT_STATUS(api.fmi2ExitInitializationMode(c2), fmi2Error);
    snprintf(message2, sizeof message2, "%s", last_message);
    EXPECT_REJECTED(api.fmi3ExitInitializationMode(c3));
    EXPECT(strcmp(reason(message2), reason(last_message)) == 0, "\"%s\" and \"%s\" differ", message2, last_message);
    set(c3, VR_v, 0.0274);
    EXPECT_STATUS(api.fmi3ExitInitializationMode(c3), fmi3OK); /* repaired */
    api.fmi2FreeInstance(c2);
    api.fmi3FreeInstance(c3);
    /* the experiment: fmi2SetupExperiment's checks, in fmi3EnterInitializationMode */
    c3 = new_cs("experiment");
    EXPECT_REJECTED(api.fmi3EnterInitializationMode(c3, fmi3True, -1e-6, 0, fmi3False, 0));
    EXPECT_MESSAGE_CONTAINS("tolerance must be in");
    EXPECT_REJECTED(api.fmi3EnterInitializationMode(c3, fmi3False, 0, INFINITY, fmi3False, 0));
    EXPECT_REJECTED(api.fmi3EnterInitializationMode(c3, fmi3False, 0, 10, fmi3True, 5));
    EXPECT_MESSAGE_CONTAINS("stopTime must be finite and not before startTime");
    EXPECT_STATUS(api.fmi3EnterInitializationMode(c3, fmi3True, 1e-6, 0, fmi3True, 100), fmi3OK);
    EXPECT_STATUS(api.fmi3ExitInitializationMode(c3), fmi3OK);
    /* communication steps */
    EXPECT_REJECTED(step(c3, 0, 0.0));
    EXPECT_MESSAGE_CONTAINS("positive");
    EXPECT_REJECTED(step(c3, 0, NAN));
    EXPECT_REJECTED(step(c3, 5, 1.0));
    EXPECT_MESSAGE_CONTAINS("but the FMU is at");
    EXPECT_REJECTED(step(c3, 0, 150.0));
    EXPECT_MESSAGE_CONTAINS("stop time");
    fmi3Boolean e, t, early;
    EXPECT_REJECTED(api.fmi3DoStep(c3, 0, 1, fmi3True, &e, &t, &early, NULL));
    EXPECT_STATUS(step(c3, 0, 1), fmi3OK);
    api.fmi3FreeInstance(c3);
}

/* The paper's saw-tooth: FMI 3.0 co-simulation equals FMI 2.0 bit for bit. */
static void case_saw_tooth_equals_fmi2(void) {
    fmi2Component c2 = initialized_cs2("two");
    fmi3Instance c3 = initialized_cs("three");
    double a[N_PROBES], b[N_PROBES];
    int equal = 1;
    for (int i = 0; i < 2000; i++) {
        double t = (double)i, command = fmod(t, 400.0) < 200.0 ? 2.2 : 0.56;
        fmi2ValueReference vr = VR_ballast_mass;
        api.fmi2SetReal(c2, &vr, 1, &command);
        set(c3, VR_ballast_mass, command);
        EXPECT_STATUS(api.fmi2DoStep(c2, t, 1.0, fmi2True), fmi2OK);
        EXPECT_STATUS(step(c3, t, 1.0), fmi3OK);
        api.fmi2GetReal(c2, PROBES, N_PROBES, a);
        api.fmi3GetFloat64(c3, PROBES, N_PROBES, b, N_PROBES);
        if (!same_bits(a, b, N_PROBES)) equal = 0;
    }
    EXPECT(equal, "the FMI 3.0 flight left the FMI 2.0 one (last z %.17g vs %.17g)", b[1], a[1]);
    EXPECT(fabs(a[1]) > 1.0, "no flight: z = %g", a[1]);
    api.fmi2FreeInstance(c2);
    api.fmi3FreeInstance(c3);
}

/* The ramp given as ballast_mass_rate equals the ramp given by fmi2SetRealInputDerivatives. */
static void case_input_rates_equal_fmi2_input_derivatives(void) {
    const double rate = (0.56 - 2.2) / 50.0;
    fmi2Component c2 = initialized_cs2("two");
    fmi3Instance c3 = initialized_cs("three");
    fmi3Instance held = initialized_cs("held");
    fmi2ValueReference vr = VR_ballast_mass;
    fmi2Integer order = 1;
    for (int i = 0; i < 10; i++) {
        double t = 10.0 * i, value = t < 50 ? 2.2 + rate * t : 0.56, r = t < 50 ? rate : 0.0;
        api.fmi2SetReal(c2, &vr, 1, &value);
        api.fmi2SetRealInputDerivatives(c2, &vr, 1, &order, &r);
        api.fmi2DoStep(c2, t, 10.0, fmi2True);
        /* the rate first and the value second here: either order gives the same ramp */
        EXPECT_STATUS(set(c3, 2000 + VR_ballast_mass, r), fmi3OK);
        EXPECT_STATUS(set(c3, VR_ballast_mass, value), fmi3OK);
        EXPECT_STATUS(step(c3, t, 10.0), fmi3OK);
        set(held, VR_ballast_mass, value);
        step(held, t, 10.0);
    }
    double a[N_PROBES], b[N_PROBES], s[N_PROBES];
    api.fmi2GetReal(c2, PROBES, N_PROBES, a);
    api.fmi3GetFloat64(c3, PROBES, N_PROBES, b, N_PROBES);
    api.fmi3GetFloat64(held, PROBES, N_PROBES, s, N_PROBES);
    EXPECT(same_bits(a, b, N_PROBES), "the FMI 3.0 ramp differs from FMI 2.0's: z %.17g vs %.17g", b[1], a[1]);
    EXPECT(!same_bits(b, s, N_PROBES), "the rate changed nothing (the same as a staircase)");
    EXPECT(get(c3, 2000 + VR_ballast_mass) == 0.0, "the rate reads %g", get(c3, 2000 + VR_ballast_mass));
    api.fmi2FreeInstance(c2);
    api.fmi3FreeInstance(c3);
    api.fmi3FreeInstance(held);
}

static void case_discard_and_rollback(void) {
    fmi3Instance c = new_cs("diverge");
    api.fmi3EnterInitializationMode(c, fmi3False, 0, 0, fmi3False, 0);
    /* no pitch damping and a pitch moment that drives the angle of attack up a hundred times
     * stronger than Table 1's restores it: the flight blows up (as in the FMI 2.0 driver) */
    set(c, VR_K_Q, 0.0);
    set(c, VR_K_M, -1e5);
    api.fmi3ExitInitializationMode(c);
    fmi3FMUState saved = NULL;
    EXPECT_STATUS(api.fmi3GetFMUState(c, &saved), fmi3OK);
    fmi3Status status = fmi3OK;
    fmi3Boolean event = 1, terminate = 1, early = 1;
    fmi3Float64 last = -1;
    double t = 0;
    while (status == fmi3OK && t < 1000) {
        status = api.fmi3DoStep(c, t, 10.0, fmi3True, &event, &terminate, &early, &last);
        if (status == fmi3OK) t += 10.0;
    }
    EXPECT(status == fmi3Discard, "a diverging flight ended with status %d at t = %g", (int)status, t);
    EXPECT(last_status == fmi3Discard && strcmp(last_category, "logStatusDiscard") == 0, "no discard message");
    EXPECT_MESSAGE_CONTAINS("fmi3DoStep: stopped at");
    EXPECT(last >= t && last <= t + 10.0, "lastSuccessfulTime %g not in the failed step", last);
    EXPECT(!event && !terminate && !early, "doStep asked for an event, termination or early return");
    EXPECT_REJECTED(step(c, last, 1.0)); /* no stepping after a discard */
    EXPECT_STATUS(api.fmi3SetFMUState(c, saved), fmi3OK); /* but a rollback */
    EXPECT(get(c, 1000) == 0.0, "the rollback is at t = %g", get(c, 1000));
    set(c, VR_K_Q, 1.0); /* a fixed parameter cannot be set now */
    EXPECT_MESSAGE_CONTAINS("fixed parameter");
    /* serialize and deserialize: a bit-exact continuation */
    size_t size = 0;
    EXPECT_STATUS(api.fmi3SerializedFMUStateSize(c, saved, &size), fmi3OK);
    fmi3Byte *bytes = (fmi3Byte *)malloc(size);
    EXPECT_STATUS(api.fmi3SerializeFMUState(c, saved, bytes, size), fmi3OK);
    EXPECT_REJECTED(api.fmi3SerializeFMUState(c, saved, bytes, size - 1));
    fmi3FMUState copy = NULL;
    EXPECT_REJECTED(api.fmi3DeserializeFMUState(c, bytes, size - 1, &copy));
    bytes[0] ^= 1;
    EXPECT_REJECTED(api.fmi3DeserializeFMUState(c, bytes, size, &copy));
    bytes[0] ^= 1;
    EXPECT_STATUS(api.fmi3DeserializeFMUState(c, bytes, size, &copy), fmi3OK);
    double a[N_PROBES], b[N_PROBES];
    step(c, 0, 50.0);
    api.fmi3GetFloat64(c, PROBES, N_PROBES, a, N_PROBES);
    EXPECT_STATUS(api.fmi3SetFMUState(c, copy), fmi3OK);
    step(c, 0, 50.0);
    api.fmi3GetFloat64(c, PROBES, N_PROBES, b, N_PROBES);
    EXPECT(same_bits(a, b, N_PROBES), "the deserialized state did not continue bit for bit");
    EXPECT_STATUS(api.fmi3FreeFMUState(c, &copy), fmi3OK);
    EXPECT(copy == NULL, "fmi3FreeFMUState did not clear the pointer");
    EXPECT_REJECTED(api.fmi3SetFMUState(c, (fmi3FMUState)bytes));
    free(bytes);
    api.fmi3FreeInstance(c); /* frees `saved` too */
}

static void case_model_exchange(void) {
    fmi3Instance m = new_me("me");
    fmi2Component m2 = api.fmi2Instantiate("me2", fmi2ModelExchange, MODEL_GUID, "", &callbacks2, 0, 0);
    EXPECT(m != NULL && m2 != NULL, "model exchange did not instantiate");
    if (!m || !m2) return;
    double x[N_MODEL_STATES], dx[N_MODEL_STATES], dx2[N_MODEL_STATES];
    size_t n = 0;
    EXPECT_STATUS(api.fmi3GetNumberOfContinuousStates(m, &n), fmi3OK);
    EXPECT(n == N_MODEL_STATES, "%zu continuous states", n);
    EXPECT_REJECTED(api.fmi3GetContinuousStates(m, x, N_MODEL_STATES)); /* instantiated */
    EXPECT_STATUS(api.fmi3EnterInitializationMode(m, fmi3False, 0, 0, fmi3False, 0), fmi3OK);
    EXPECT_STATUS(api.fmi3GetContinuousStates(m, x, N_MODEL_STATES), fmi3OK);
    EXPECT_STATUS(api.fmi3ExitInitializationMode(m), fmi3OK);
    /* event mode */
    EXPECT_REJECTED(step(m, 0, 1));
    EXPECT_REJECTED(api.fmi3SetContinuousStates(m, x, N_MODEL_STATES)); /* not in event mode */
    fmi3Boolean b[5];
    fmi3Float64 next;
    EXPECT_STATUS(api.fmi3UpdateDiscreteStates(m, &b[0], &b[1], &b[2], &b[3], &b[4], &next), fmi3OK);
    EXPECT(!b[0] && !b[1] && !b[4], "the model asked for discrete updates or an event");
    EXPECT_REJECTED(api.fmi3EnterStepMode(m));
    EXPECT_STATUS(api.fmi3EnterContinuousTimeMode(m), fmi3OK);
    /* continuous-time mode */
    EXPECT_REJECTED(api.fmi3UpdateDiscreteStates(m, &b[0], &b[1], &b[2], &b[3], &b[4], &next));
    EXPECT_REJECTED(api.fmi3GetContinuousStateDerivatives(m, dx, N_MODEL_STATES - 1));
    EXPECT_MESSAGE_CONTAINS("continuous states, not");
    EXPECT_REJECTED(api.fmi3GetContinuousStateDerivatives(m, NULL, N_MODEL_STATES));
    EXPECT_REJECTED(api.fmi3GetEventIndicators(m, dx, 1));
    EXPECT_STATUS(api.fmi3GetEventIndicators(m, NULL, 0), fmi3OK);
    double bad[N_MODEL_STATES];
    memcpy(bad, x, sizeof bad);
    bad[2] = NAN;
    EXPECT_REJECTED(api.fmi3SetContinuousStates(m, bad, N_MODEL_STATES));
    EXPECT_MESSAGE_CONTAINS("is not finite");
    EXPECT_REJECTED(api.fmi3SetTime(m, NAN));
    /* derivatives equal FMI 2.0's, bit for bit, at a perturbed state and a later time */
    api.fmi2SetupExperiment(m2, fmi2False, 0, 0, fmi2False, 0);
    api.fmi2EnterInitializationMode(m2);
    api.fmi2ExitInitializationMode(m2);
    api.fmi2EnterContinuousTimeMode(m2);
    x[3] += 0.3;
    x[6] -= 0.1;
    EXPECT_STATUS(api.fmi3SetTime(m, 12.5), fmi3OK);
    EXPECT_STATUS(api.fmi3SetContinuousStates(m, x, N_MODEL_STATES), fmi3OK);
    api.fmi2SetTime(m2, 12.5);
    api.fmi2SetContinuousStates(m2, x, N_MODEL_STATES);
    EXPECT_STATUS(api.fmi3GetContinuousStateDerivatives(m, dx, N_MODEL_STATES), fmi3OK);
    api.fmi2GetDerivatives(m2, dx2, N_MODEL_STATES);
    EXPECT(same_bits(dx, dx2, N_MODEL_STATES), "FMI 3.0 derivatives differ from FMI 2.0's");
    /* inputs in continuous-time mode: the value and its rate */
    EXPECT_STATUS(set(m, VR_ballast_mass, 1.0), fmi3OK);
    EXPECT_STATUS(set(m, 2000 + VR_ballast_mass, 0.01), fmi3OK);
    EXPECT_REJECTED(set(m, VR_K_D0, 1.0));
    fmi3Boolean enter = 1, terminate = 1;
    EXPECT_STATUS(api.fmi3CompletedIntegratorStep(m, fmi3True, &enter, &terminate), fmi3OK);
    EXPECT(enter && !terminate, "completedIntegratorStep asked for no event after the inputs jumped");
    double nominal[N_MODEL_STATES];
    EXPECT_STATUS(api.fmi3GetNominalsOfContinuousStates(m, nominal, N_MODEL_STATES), fmi3OK);
    EXPECT_STATUS(api.fmi3EnterEventMode(m), fmi3OK);
    EXPECT_STATUS(api.fmi3Terminate(m), fmi3OK);
    api.fmi3FreeInstance(m);
    api.fmi2FreeInstance(m2);
}

/* As the FMI 2.0 driver's input_events: an input (or its rate) that jumped since the derivatives were
 * last evaluated makes fmi3CompletedIntegratorStep ask for event mode and fmi3UpdateDiscreteStates report
 * valuesOfContinuousStatesChanged once; a ramp whose value and rate a master sets again at a later point
 * (the ramp continued) is no jump. */
static void case_input_events(void) {
    fmi3Instance m = new_me("events");
    EXPECT(m != NULL, "model exchange did not instantiate");
    if (!m) return;
    api.fmi3EnterInitializationMode(m, fmi3False, 0, 0, fmi3False, 0);
    set(m, VR_ballast_mass, 2.0);
    api.fmi3ExitInitializationMode(m);
    fmi3Boolean b[5], enter = fmi3True, terminate = fmi3True;
    fmi3Float64 next;
    EXPECT_STATUS(api.fmi3UpdateDiscreteStates(m, &b[0], &b[1], &b[2], &b[3], &b[4], &next), fmi3OK);
    EXPECT(!b[3], "an event without an input change");
    api.fmi3EnterContinuousTimeMode(m);
    double x[N_MODEL_STATES], after[N_MODEL_STATES], dx[N_MODEL_STATES];
    api.fmi3GetContinuousStates(m, x, N_MODEL_STATES);
#define COMPLETED(expected, why)                                                                     \
    do {                                                                                             \
        enter = !(expected);                                                                         \
        EXPECT_STATUS(api.fmi3CompletedIntegratorStep(m, fmi3True, &enter, &terminate), fmi3OK);    \
        EXPECT(enter == (expected) && !terminate, "completedIntegratorStep: enterEventMode %d, %s", enter, why); \
    } while (0)
    COMPLETED(fmi3False, "nothing was set");
    api.fmi3GetContinuousStateDerivatives(m, dx, N_MODEL_STATES);
    set(m, VR_ballast_mass, nextafter(2.0, 3.0));
    COMPLETED(fmi3False, "a change of one ulp is no jump");
    set(m, 2000 + VR_ballast_mass, -0.01);
    COMPLETED(fmi3True, "the rate jumped");
    api.fmi3GetContinuousStateDerivatives(m, dx, N_MODEL_STATES);
    COMPLETED(fmi3False, "the derivatives have seen the ramp");
    /* 10 s later the master sets the ramp's value there and the same rate: the ramp goes on */
    api.fmi3SetTime(m, 10.0);
    set(m, VR_ballast_mass, nextafter(2.0, 3.0) - 0.1);
    set(m, 2000 + VR_ballast_mass, -0.01);
    COMPLETED(fmi3False, "the ramp was continued");
    set(m, 2000 + VR_ballast_mass, 0.0);
    COMPLETED(fmi3True, "the ramp ended");
    EXPECT_STATUS(api.fmi3EnterEventMode(m), fmi3OK);
    EXPECT_STATUS(api.fmi3UpdateDiscreteStates(m, &b[0], &b[1], &b[2], &b[3], &b[4], &next), fmi3OK);
    EXPECT(b[3] && !b[0] && !b[1] && !b[2] && !b[4], "no restart asked for at the jump");
    EXPECT_STATUS(api.fmi3UpdateDiscreteStates(m, &b[0], &b[1], &b[2], &b[3], &b[4], &next), fmi3OK);
    EXPECT(!b[3], "the restart was asked for twice");
    api.fmi3GetContinuousStates(m, after, N_MODEL_STATES);
    EXPECT(same_bits(x, after, N_MODEL_STATES), "the event changed the states");
    EXPECT_STATUS(api.fmi3EnterContinuousTimeMode(m), fmi3OK);
    COMPLETED(fmi3False, "the jump was handled in event mode");
#undef COMPLETED
    api.fmi3FreeInstance(m);
}

static void case_logging_categories(void) {
    fmi3Instance c = initialized_cs("log");
    int before = log_count;
    EXPECT_STATUS(set(c, VR_ballast_mass, 5.0), fmi3Warning); /* a warning with logging off still arrives */
    EXPECT(log_count == before + 1 && strcmp(last_category, "logStatusWarning") == 0, "no warning in logStatusWarning");
    EXPECT_STATUS(step(c, 0, 1), fmi3OK);
    EXPECT(log_count == before + 1, "logAll messages were logged without being asked for");
    EXPECT_STATUS(api.fmi3SetDebugLogging(c, fmi3True, 1, (fmi3String[]){"logAll"}), fmi3OK);
    EXPECT_STATUS(step(c, 1, 1), fmi3OK);
    EXPECT(log_count == before + 2 && strcmp(last_category, "logAll") == 0, "logAll did not log the step");
    EXPECT_MESSAGE_CONTAINS("fmi3DoStep: t = 2");
    EXPECT_REJECTED(api.fmi3SetDebugLogging(c, fmi3True, 1, (fmi3String[]){"logNoSuchThing"}));
    EXPECT_REJECTED(api.fmi3SetDebugLogging(c, fmi3True, 2, NULL));
    /* FMI 3.0's callback takes the text as it is: a '%' is not escaped */
    fmi3String odd = "%s%n";
    EXPECT_REJECTED(api.fmi3SetDebugLogging(c, fmi3True, 1, &odd));
    EXPECT_MESSAGE_CONTAINS("\"%s%n\"");
    api.fmi3FreeInstance(c);
}

/* ------------------------------------------------------------------ hostile random calls */

static unsigned long long rng = 0x9E3779B97F4A7C15ull;
static unsigned next_random(void) {
    rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;
    return (unsigned)(rng >> 16);
}
static int random_calls = 3000;

static double random_value(void) {
    static const double values[] = {0.0, 1.0, -1.0, 2.2, 0.56, 1e300, -1e300, NAN, INFINITY, 1e-300, 50.0};
    return values[next_random() % (sizeof values / sizeof values[0])];
}

static void case_random_call_sequences(void) {
    int counts[5] = {0, 0, 0, 0, 0};
    int done = 0;
    while (done < random_calls) {
        fmi3Instance c = (next_random() % 2) ? new_cs("random") : new_me("random");
        fmi3FMUState state = NULL;
        double t = 0.0, buffer[N_MODEL_STATES + 2];
        int length = 10 + (int)(next_random() % 200);
        for (int i = 0; i < length; i++, done++) {
            fmi3ValueReference vr = next_random() % 3 == 0 ? 2000 + VR_ballast_mass : next_random() % (N_VARIABLES + 2);
            double v = random_value();
            fmi3Boolean b[6];
            fmi3Float64 f;
            size_t n = next_random() % 3 == 0 ? N_MODEL_STATES + 1 : N_MODEL_STATES;
            int s;
            switch (next_random() % 16) {
                case 0: s = api.fmi3EnterInitializationMode(c, next_random() % 2, random_value(), 0, 0, 0); break;
                case 1: s = api.fmi3ExitInitializationMode(c); break;
                case 2: s = api.fmi3GetFloat64(c, &vr, 1, buffer, next_random() % 2 + 1); break;
                case 3: s = api.fmi3SetFloat64(c, &vr, 1, &v, 1); break;
                case 4:
                    s = api.fmi3DoStep(c, t, random_value(), 1, &b[0], &b[1], &b[2], &f);
                    if (s == fmi3OK) t = f;
                    break;
                case 5: s = api.fmi3EnterConfigurationMode(c); break;
                case 6: s = api.fmi3ExitConfigurationMode(c); break;
                case 7: s = api.fmi3Terminate(c); break;
                case 8: s = api.fmi3Reset(c); t = 0; break;
                case 9: s = api.fmi3GetFMUState(c, &state); break;
                case 10: s = state ? api.fmi3SetFMUState(c, state) : fmi3Error; break;
                case 11: s = api.fmi3EnterContinuousTimeMode(c); break;
                case 12: s = api.fmi3SetContinuousStates(c, buffer, n); break;
                case 13: s = api.fmi3GetContinuousStateDerivatives(c, buffer, n); break;
                case 14: s = api.fmi3SetTime(c, random_value()); break;
                default: s = api.fmi3UpdateDiscreteStates(c, &b[0], &b[1], &b[2], &b[3], &b[4], &f); break;
            }
            counts[s >= 0 && s <= 3 ? s : 4]++;
        }
        api.fmi3FreeInstance(c);
    }
    printf("    %d random calls: %d OK, %d warning, %d discard, %d error, %d other\n", done, counts[0], counts[1],
           counts[2], counts[3], counts[4]);
    EXPECT(counts[4] == 0, "a status outside the standard's set");
    EXPECT(counts[0] > random_calls / 20 && counts[3] > random_calls / 20,
           "the random calls did not reach both accepted and rejected paths");
}

/* ------------------------------------------------------------------ main */

static const Case CASES[] = {
    {"null_instance", case_null_instance},
    {"instantiate_rejects_bad_arguments", case_instantiate_rejects_bad_arguments},
    {"state_machine", case_state_machine},
    {"array_sizes_and_value_references", case_array_sizes_and_value_references},
    {"same_refusals_as_fmi2", case_same_refusals_as_fmi2},
    {"saw_tooth_equals_fmi2", case_saw_tooth_equals_fmi2},
    {"input_rates_equal_fmi2_input_derivatives", case_input_rates_equal_fmi2_input_derivatives},
    {"discard_and_rollback", case_discard_and_rollback},
    {"model_exchange", case_model_exchange},
    {"input_events", case_input_events},
    {"logging_categories", case_logging_categories},
    {"random_call_sequences", case_random_call_sequences},
};
#define N_CASES (sizeof CASES / sizeof CASES[0])

int main(int argc, char **argv) {
    if (argc < 3) {
        printf("usage: fmi3_conformance Glider3.so Glider2.so [case ...]\n");
        return 2;
    }
    if (getenv("RANDOM_CALLS")) random_calls = atoi(getenv("RANDOM_CALLS"));
    void *lib3 = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL), *lib2 = dlopen(argv[2], RTLD_NOW | RTLD_LOCAL);
    if (!lib3 || !lib2) {
        printf("dlopen failed: %s\n", dlerror());
        return 2;
    }
#define LOAD(lib, name)                           \
    api.name = (name##TYPE *)dlsym(lib, #name);   \
    if (!api.name) {                              \
        printf("missing symbol %s\n", #name);     \
        return 2;                                 \
    }
#define LOAD3(name) LOAD(lib3, name)
#define LOAD2(name) LOAD(lib2, name)
    API3(LOAD3)
    API2(LOAD2)
    int status = run_cases(CASES, N_CASES, argc, argv, 3);
    dlclose(lib3);
    dlclose(lib2);
    return status;
}
