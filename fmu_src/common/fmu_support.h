/*
 * What the FMI layers and the models share, whatever the FMI version: the status codes, the
 * instance's host (its name, its interface type, its log callback behind a version's adapter)
 * and logging with the categories of modelDescription.xml.
 */
#ifndef FMU_SUPPORT_H
#define FMU_SUPPORT_H

#include <stddef.h>

/* The statuses a model returns: the same numbers as fmi2Status and fmi3Status, so that each layer
 * passes them on by a cast. */
typedef enum { FMU_OK = 0, FMU_WARNING = 1, FMU_DISCARD = 2, FMU_ERROR = 3 } FmuStatus;

/* Log categories, as declared in each modelDescription.xml. */
enum { LOG_WARNING = 1 << 0, LOG_DISCARD = 1 << 1, LOG_ERROR = 1 << 2, LOG_ALL = 1 << 3 };
#define LOG_EVERY_CATEGORY (LOG_WARNING | LOG_DISCARD | LOG_ERROR | LOG_ALL)

struct FmuHost;
/* A layer's adapter to its standard's log callback: the category name and the finished text. */
typedef void (*FmuEmit)(const struct FmuHost *host, FmuStatus status, const char *category, const char *text);

/* What an instance keeps of its host; the first member of each layer's instance. */
typedef struct FmuHost {
    unsigned long long magic; /* FMU_HOST_MAGIC while the instance lives; cleared by fmu_host_free */
    char *instance_name;
    int model_exchange;       /* 1 for a model-exchange instance, 0 for co-simulation */
    FmuEmit emit;             /* NULL: the host gave no logger */
    unsigned log_mask;        /* which categories of FMU_OK messages reach the logger; any other status always does */
} FmuHost;

/* A zeroed instance of `size` bytes whose first member is its FmuHost, named, alive; NULL if out
 * of memory. */
void *fmu_host_new(size_t size, const char *instance_name, int model_exchange, FmuEmit emit, int logging_on);
void fmu_host_free(void *instance);

/* 1 if host is a live instance: not NULL and its magic number not cleared by fmu_host_free. A cheap
 * guard against a second free or a call on a freed instance while its memory has not been reused;
 * the standards leave such calls undefined, so this is a best effort, not a promise. */
int fmu_alive(const FmuHost *host);

void fmu_log(const FmuHost *host, FmuStatus status, unsigned category, const char *fmt, ...)
#if defined(__MINGW32__)
    __attribute__((format(gnu_printf, 4, 5))) /* C99 formats: fmu_support.c uses mingw-w64's printf */
#elif defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* The name of a category bit (LOG_WARNING ...), as in modelDescription.xml. */
const char *fmu_category_name(unsigned category);

/* fmiXSetDebugLogging: categories named by the host switched on or off (all of them if none named). */
FmuStatus fmu_set_debug_logging(FmuHost *host, const char *function, int logging_on, size_t n_categories,
                                const char *const categories[]);

#endif
