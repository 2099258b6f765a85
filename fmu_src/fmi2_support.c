/* MinGW: C99 formatting (%zu) from mingw-w64's own printf, linked in statically, not the msvcrt's. */
#if defined(__MINGW32__) && !defined(__USE_MINGW_ANSI_STDIO)
#define __USE_MINGW_ANSI_STDIO 1
#endif
#include "fmi2_support.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if defined(__MINGW32__)
/* mingw-w64's own pow, exp and log (libmingwex) work in x87 extended precision, so their last bits
 * depend on the calling thread's x87 precision control, which hosts set differently: the same flight
 * would not be bit for bit the same in every thread. The C runtime DLL's (SSE2) depend on no such
 * state. (sin, cos, atan2 and sqrt are not affected.) */
extern double (*__MINGW_IMP_SYMBOL(pow))(double, double);
extern double (*__MINGW_IMP_SYMBOL(exp))(double);
extern double (*__MINGW_IMP_SYMBOL(log))(double);
double pow(double x, double y) { return __MINGW_IMP_SYMBOL(pow)(x, y); }
double exp(double x) { return __MINGW_IMP_SYMBOL(exp)(x); }
double log(double x) { return __MINGW_IMP_SYMBOL(log)(x); }
#endif

static const char *const CATEGORIES[] = {"logStatusWarning", "logStatusDiscard", "logStatusError", "logAll"};
#define N_CATEGORIES 4
#define FMU_HOST_MAGIC 0x464d55484f535431ull /* "FMUHOST1" */

static void deliver(fmi2CallbackLogger logger, fmi2ComponentEnvironment env, const char *name, fmi2Status status,
                    unsigned category, const char *text) {
    /* The host may treat the message as a printf format: escape '%'. */
    char escaped[1024];
    size_t j = 0;
    for (size_t i = 0; text[i] && j + 2 < sizeof escaped; i++) {
        if (text[i] == '%') escaped[j++] = '%';
        escaped[j++] = text[i];
    }
    escaped[j] = '\0';
    int index = category == LOG_WARNING ? 0 : category == LOG_DISCARD ? 1 : category == LOG_ERROR ? 2 : 3;
    logger(env, name, status, CATEGORIES[index], escaped);
}

void fmu_log(const FmuHost *host, fmi2Status status, unsigned category, const char *fmt, ...) {
    if (!host || !host->logger) return;
    /* Every status but fmi2OK carries its reason to the user whatever the categories: a master that
     * shows only the status ("step failed") must not hide why. The categories gate the OK chatter. */
    if (status == fmi2OK && !(host->log_mask & category)) return;
    char text[512];
    va_list args;
    va_start(args, fmt);
    vsnprintf(text, sizeof text, fmt, args);
    va_end(args);
    deliver(host->logger, host->environment, host->instance_name, status, category, text);
}

void *fmu_instantiate(size_t size, fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                      const char *expected_guid, int model_exchange_too, const fmi2CallbackFunctions *functions,
                      fmi2Boolean loggingOn) {
    fmi2CallbackLogger logger = functions ? functions->logger : NULL;
    fmi2ComponentEnvironment env = functions ? functions->componentEnvironment : NULL;
    const char *problem = NULL;
    char text[256];
    FmuHost *host = NULL;
    if (!instanceName || !instanceName[0]) problem = "fmi2Instantiate: instanceName must be a non-empty string";
    else if (fmuType != fmi2CoSimulation && !(model_exchange_too && fmuType == fmi2ModelExchange))
        problem = model_exchange_too ? "fmi2Instantiate: unknown fmuType" : "fmi2Instantiate: this FMU implements co-simulation only";
    else if (!fmuGUID || strcmp(fmuGUID, expected_guid) != 0) {
        snprintf(text, sizeof text, "fmi2Instantiate: the GUID does not match this FMU's modelDescription.xml (%s)",
                 expected_guid);
        problem = text;
    }
    if (!problem) {
        host = (FmuHost *)calloc(1, size);
        if (host) host->instance_name = (char *)malloc(strlen(instanceName) + 1);
        if (!host || !host->instance_name) {
            free(host);
            problem = "fmi2Instantiate: out of memory";
        }
    }
    if (problem) {
        if (logger) deliver(logger, env, instanceName ? instanceName : "(null)", fmi2Error, LOG_ERROR, problem);
        return NULL;
    }
    strcpy(host->instance_name, instanceName);
    host->magic = FMU_HOST_MAGIC;
    host->type = fmuType;
    host->logger = logger;
    host->environment = env;
    host->log_mask = loggingOn ? (LOG_WARNING | LOG_DISCARD | LOG_ERROR | LOG_ALL) : 0;
    return host;
}

void fmu_free(void *instance) {
    FmuHost *host = (FmuHost *)instance;
    if (!fmu_alive(host)) return;  /* NULL, or freed already: a second free must not reach libc */
    *(volatile unsigned long long *)&host->magic = 0;  /* volatile: a store before free() is otherwise dropped */
    free(host->instance_name);
    free(host);
}

int fmu_alive(const FmuHost *host) { return host && host->magic == FMU_HOST_MAGIC; }

static const char *mode_name(Mode mode) {
    switch (mode) {
        case MODE_INSTANTIATED: return "instantiated";
        case MODE_INITIALIZATION: return "initialization mode";
        case MODE_STEP_COMPLETE: return "step complete";
        case MODE_STEP_FAILED: return "step failed";
        case MODE_EVENT: return "event mode";
        case MODE_CONTINUOUS_TIME: return "continuous-time mode";
        case MODE_TERMINATED: return "terminated";
    }
    return "unknown";
}

int fmu_bad_call(const FmuHost *host, Mode mode, const char *function, unsigned allowed) {
    if (mode & allowed) return 0;
    fmu_log(host, fmi2Error, LOG_ERROR, "%s: illegal call sequence: not allowed when the %s instance is in %s", function,
            host->type == fmi2CoSimulation ? "co-simulation" : "model-exchange", mode_name(mode));
    return 1;
}

fmi2Status fmu_set_debug_logging(FmuHost *host, fmi2Boolean loggingOn, size_t nCategories,
                                 const fmi2String categories[]) {
    if (nCategories > 0 && !categories) {
        fmu_log(host, fmi2Error, LOG_ERROR, "fmi2SetDebugLogging: categories is NULL");
        return fmi2Error;
    }
    unsigned mask = 0;
    if (nCategories == 0) {
        mask = loggingOn ? (LOG_WARNING | LOG_DISCARD | LOG_ERROR | LOG_ALL) : 0;
    } else {
        mask = host->log_mask;
        for (size_t i = 0; i < nCategories; i++) {
            int found = -1;
            for (int k = 0; k < N_CATEGORIES; k++)
                if (categories[i] && strcmp(categories[i], CATEGORIES[k]) == 0) found = k;
            if (found < 0) {
                fmu_log(host, fmi2Error, LOG_ERROR, "fmi2SetDebugLogging: unknown log category \"%.64s\"",
                        categories[i] ? categories[i] : "(null)");
                return fmi2Error;
            }
            if (loggingOn) mask |= 1u << found;
            else mask &= ~(1u << found);
        }
    }
    host->log_mask = mask;
    return fmi2OK;
}
