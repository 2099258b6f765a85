/* MinGW: C99 formatting (%zu) from mingw-w64's own printf, linked in statically, not the msvcrt's. */
#if defined(__MINGW32__) && !defined(__USE_MINGW_ANSI_STDIO)
#define __USE_MINGW_ANSI_STDIO 1
#endif
#include "fmu_support.h"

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

const char *fmu_category_name(unsigned category) {
    int index = category == LOG_WARNING ? 0 : category == LOG_DISCARD ? 1 : category == LOG_ERROR ? 2 : 3;
    return CATEGORIES[index];
}

void fmu_log(const FmuHost *host, FmuStatus status, unsigned category, const char *fmt, ...) {
    if (!host || !host->emit) return;
    /* Every status but FMU_OK carries its reason to the user whatever the categories: a master that
     * shows only the status ("step failed") must not hide why. The categories gate the OK chatter. */
    if (status == FMU_OK && !(host->log_mask & category)) return;
    char text[512];
    va_list args;
    va_start(args, fmt);
    vsnprintf(text, sizeof text, fmt, args);
    va_end(args);
    host->emit(host, status, fmu_category_name(category), text);
}

void *fmu_host_new(size_t size, const char *instance_name, int model_exchange, FmuEmit emit, int logging_on) {
    FmuHost *host = (FmuHost *)calloc(1, size);
    if (host) host->instance_name = (char *)malloc(strlen(instance_name) + 1);
    if (!host || !host->instance_name) {
        free(host);
        return NULL;
    }
    strcpy(host->instance_name, instance_name);
    host->magic = FMU_HOST_MAGIC;
    host->model_exchange = model_exchange;
    host->emit = emit;
    host->log_mask = logging_on ? LOG_EVERY_CATEGORY : 0;
    return host;
}

void fmu_host_free(void *instance) {
    FmuHost *host = (FmuHost *)instance;
    if (!fmu_alive(host)) return;  /* NULL, or freed already: a second free must not reach libc */
    *(volatile unsigned long long *)&host->magic = 0;  /* volatile: a store before free() is otherwise dropped */
    free(host->instance_name);
    free(host);
}

int fmu_alive(const FmuHost *host) { return host && host->magic == FMU_HOST_MAGIC; }

FmuStatus fmu_set_debug_logging(FmuHost *host, const char *function, int logging_on, size_t n_categories,
                                const char *const categories[]) {
    if (n_categories > 0 && !categories) {
        fmu_log(host, FMU_ERROR, LOG_ERROR, "%s: categories is NULL", function);
        return FMU_ERROR;
    }
    unsigned mask = 0;
    if (n_categories == 0) {
        mask = logging_on ? LOG_EVERY_CATEGORY : 0;
    } else {
        mask = host->log_mask;
        for (size_t i = 0; i < n_categories; i++) {
            int found = -1;
            for (int k = 0; k < N_CATEGORIES; k++)
                if (categories[i] && strcmp(categories[i], CATEGORIES[k]) == 0) found = k;
            if (found < 0) {
                fmu_log(host, FMU_ERROR, LOG_ERROR, "%s: unknown log category \"%.64s\"", function,
                        categories[i] ? categories[i] : "(null)");
                return FMU_ERROR;
            }
            if (logging_on) mask |= 1u << found;
            else mask &= ~(1u << found);
        }
    }
    host->log_mask = mask;
    return FMU_OK;
}
