/*
 * What every FMU of this repository needs of the FMI 2.0 glue, whatever its model: the
 * instance states as bits, argument checks for fmi2Instantiate, and logging through the
 * host's callback with the categories of modelDescription.xml.
 */
#ifndef FMI2_SUPPORT_H
#define FMI2_SUPPORT_H

#include "fmi2Functions.h"

/* Instance states as bits, so that each entry point names the states it accepts. */
typedef enum {
    MODE_INSTANTIATED = 1 << 0,
    MODE_INITIALIZATION = 1 << 1,
    MODE_STEP_COMPLETE = 1 << 2,   /* CS */
    MODE_STEP_FAILED = 1 << 3,     /* CS: a doStep returned fmi2Discard */
    MODE_EVENT = 1 << 4,           /* ME */
    MODE_CONTINUOUS_TIME = 1 << 5, /* ME */
    MODE_TERMINATED = 1 << 6
} Mode;

#define ANY_MODE 0x7F

/* Log categories, as declared in each modelDescription.xml. */
enum { LOG_WARNING = 1 << 0, LOG_DISCARD = 1 << 1, LOG_ERROR = 1 << 2, LOG_ALL = 1 << 3 };

/* What an instance keeps of its host. */
typedef struct {
    unsigned long long magic;  /* FMU_HOST_MAGIC while the instance lives; cleared by fmu_free */
    char *instance_name;
    fmi2Type type;
    fmi2CallbackLogger logger;
    fmi2ComponentEnvironment environment;
    unsigned log_mask;  /* which categories of fmi2OK messages reach the logger; any other status always does */
} FmuHost;

/* fmi2Instantiate's checks and allocation: a zeroed instance of `size` bytes whose first member
 * is its FmuHost, or NULL after logging why. */
void *fmu_instantiate(size_t size, fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                      const char *expected_guid, int model_exchange_too, const fmi2CallbackFunctions *functions,
                      fmi2Boolean loggingOn);
void fmu_free(void *instance);

/* 1 if host is a live instance: not NULL and its magic number not cleared by fmu_free. A cheap
 * guard against a second fmi2FreeInstance or a call on a freed instance while its memory has not
 * been reused; the standard leaves such calls undefined, so this is a best effort, not a promise. */
int fmu_alive(const FmuHost *host);

void fmu_log(const FmuHost *host, fmi2Status status, unsigned category, const char *fmt, ...)
#if defined(__MINGW32__)
    __attribute__((format(gnu_printf, 4, 5))) /* C99 formats: fmi2_support.c uses mingw-w64's printf */
#elif defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* 1 (after logging "illegal call sequence") if mode is not in allowed. */
int fmu_bad_call(const FmuHost *host, Mode mode, const char *function, unsigned allowed);

fmi2Status fmu_set_debug_logging(FmuHost *host, fmi2Boolean loggingOn, size_t nCategories,
                                 const fmi2String categories[]);

#endif
